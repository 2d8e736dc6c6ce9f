// Reference sheets: every mark and every text style kaiten draws, on one page each. They
// are how a person checks the figure machinery by eye, and they are goldens of the test
// suite. `kaiten sheet marks|labels -o FILE.png` writes them.
#pragma once

#include "renderer/io/image.h"

namespace CLI {
class App;
}

namespace kaiten::cli {

Image mark_sheet();
// With Japanese lines when a CJK font is installed (and `japanese` is true).
Image label_sheet(bool japanese = true);

void add_sheet_command(CLI::App& app);

}  // namespace kaiten::cli
