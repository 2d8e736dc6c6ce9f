// `kaiten diff A B`: compare two images in idiff's language (see compare/compare.h for
// the rules), and `kaiten verify`: a folder of renders against a folder of goldens.
//
// Exit codes, as idiff's: 0 pass, 1 warning, 2 failure, 3 sizes or channel counts differ,
// 4 a file cannot be read (or an asked-for output written). A bad command line exits 64.
// Every output is checked before the work (files.h): `diff A B -o A` is refused, not run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare_flags.h"
#include "renderer/io/json.h"

namespace CLI {
class App;
}

namespace kaiten::cli {

enum ExitCode : int { kPass = 0, kWarn = 1, kFail = 2, kSizeMismatch = 3, kUnreadable = 4, kUsage = 64 };

void add_diff_command(CLI::App& app, int& exit_code);
void add_verify_command(CLI::App& app, int& exit_code);

}  // namespace kaiten::cli
