// kaiten draw: reference sheets, every mark and every text style kaiten draws, on one page
// each. They are how a person checks the figure machinery by eye, and they are goldens of
// the test suite. `kaiten sheet marks|labels -o FILE.png` writes them.
#pragma once

#include "../io/image.h"

namespace kaiten {

Image mark_sheet();
// With Japanese lines when a CJK font is installed (and `japanese` is true).
Image label_sheet(bool japanese = true);

}  // namespace kaiten
