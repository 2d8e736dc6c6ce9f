// What kaiten prints: each line one line, whatever the names in it hold. A file named
// "x\nverify: 3 passed" must not print a summary of its own, nor an escape sequence that
// rewrites the terminal: everything the command prints goes through printable().
#pragma once

#include <string>
#include <string_view>

namespace kaiten::cli {

// The text with every byte that could break or forge a line written as \xNN: the control
// characters (C0, DEL, and C1 as UTF-8: U+0085 NEL among them), the line and paragraph
// separators U+2028 and U+2029, the bidirectional overrides and isolates (U+202A-U+202E,
// U+2066-U+2069, which reorder what a terminal shows), and bytes that are not UTF-8 (an
// 8-bit terminal reads 0x9b as the start of an escape sequence). Other UTF-8 is kept.
std::string printable(std::string_view text);

// A number as %g writes it (0.01, 1e-06, 255): the thresholds and errors diff and verify print.
std::string short_number(double v);

}  // namespace kaiten::cli
