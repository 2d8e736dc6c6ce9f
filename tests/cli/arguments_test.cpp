// The command line's value readers (cli/arguments.h).
#include "cli/arguments.h"

#include "test_support.h"

using namespace kaiten;
using namespace kaiten::cli;

TEST_CASE("arguments: an empty word is the value of the option before it only if that option takes one", "[cli][errors]") {
  CHECK_THROWS_WITH(reject_empty_arguments({"kaiten", "diff", "--fail", "", "a.png"}, {"--json"}), "--fail: the value is empty");
  CHECK_THROWS_WITH(reject_empty_arguments({"kaiten", "quat", "mul", "--json", "", "i"}, {"--json"}),
                    Catch::StartsWith("argument 4 is empty"));
  CHECK_THROWS_WITH(reject_empty_arguments({"kaiten", "quat", "mul", "--t="}, {}), "--t: the value is empty");
  CHECK_NOTHROW(reject_empty_arguments({"kaiten", "quat", "mul", "--json", "i", "j"}, {"--json"}));
}
