// What the command prints, one line whatever a name holds (cli/print.h).
#include "cli/print.h"

#include "test_support.h"

using namespace kaiten::cli;

TEST_CASE("printable: control characters, line separators, direction overrides and bytes that are not UTF-8 are escaped", "[cli][print]") {
  CHECK(printable("x.png\nverify: 3 passed") == "x.png\\x0averify: 3 passed");
  CHECK(printable("a\rb\tc\x1b[2Kd\x7f") == "a\\x0db\\x09c\\x1b[2Kd\\x7f");
  CHECK(printable(std::string_view("a\0b", 3)) == "a\\x00b");
  CHECK(printable("\xc2\x85 \xc2\x9b") == "\\xc2\\x85 \\xc2\\x9b");               // NEL and CSI, C1 as UTF-8
  CHECK(printable("a\xe2\x80\xa8" "b\xe2\x80\xa9") == "a\\xe2\\x80\\xa8b\\xe2\\x80\\xa9");  // U+2028, U+2029
  CHECK(printable("\xe2\x80\xae" "gnp.exe") == "\\xe2\\x80\\xaegnp.exe");          // a right-to-left override
  CHECK(printable("\x9b" "2J \xff \xc3") == "\\x9b2J \\xff \\xc3");                 // not UTF-8 (a CSI byte, a cut sequence)
  CHECK(printable("\xc0\xaf") == "\\xc0\\xaf");                                   // an overlong slash
}

TEST_CASE("printable: other text, UTF-8 included, is kept as it is", "[cli][print]") {
  CHECK(printable("pass  fig 1/café クォータニオン 𝑞.png  matches") == "pass  fig 1/café クォータニオン 𝑞.png  matches");
  CHECK(printable("") == "");
  CHECK(printable("\\x0a") == "\\x0a");
}
