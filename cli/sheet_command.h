// `kaiten sheet marks|labels -o FILE.png`: the reference sheets of renderer/draw/sheets.h.
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {

void add_sheet_command(CLI::App& app);

}  // namespace kaiten::cli
