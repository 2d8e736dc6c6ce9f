#include "print.h"

#include <cstdio>

#include "renderer/io/json.h"

namespace kaiten::cli {

namespace {

// The code point of the n-byte UTF-8 sequence at s[i] (utf8_length found it well formed).
char32_t code_point(const std::string& s, std::size_t i, std::size_t n) {
  static constexpr unsigned char kLead[] = {0, 0x7f, 0x1f, 0x0f, 0x07};
  char32_t c = static_cast<unsigned char>(s[i]) & kLead[n];
  for (std::size_t k = 1; k < n; ++k) c = c << 6 | (static_cast<unsigned char>(s[i + k]) & 0x3f);
  return c;
}

bool breaks_a_line(char32_t c) {
  return c < 0x20 || (c >= 0x7f && c < 0xa0) || c == 0x2028 || c == 0x2029 || (c >= 0x202a && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069);
}

}  // namespace

std::string printable(std::string_view text) {
  const std::string s(text);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);  // 0: a byte of another encoding
    if (n > 0 && !breaks_a_line(code_point(s, i, n))) {
      out.append(s, i, n);
      i += n;
      continue;
    }
    for (const std::size_t end = i + (n > 0 ? n : 1); i < end; ++i) {  // each byte of it
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(s[i]));
      out += buf;
    }
  }
  return out;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace kaiten::cli
