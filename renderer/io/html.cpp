#include "html.h"

namespace kaiten {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string percent_encode(std::string_view bytes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(bytes.size());
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    const bool unreserved = (b >= 'A' && b <= 'Z') || (b >= 'a' && b <= 'z') || (b >= '0' && b <= '9') || b == '-' || b == '.' ||
                            b == '_' || b == '~';
    if (unreserved || b == '/') {
      out += c;
    } else {
      out += '%';
      out += kHex[b >> 4];
      out += kHex[b & 15];
    }
  }
  return out;
}

std::string url_attribute(const std::filesystem::path& target) {
  const std::string path = target.generic_string();
  // An absolute path as a file: URL (RFC 8089), its runs of '/' made one: "//host/x" would
  // name a host, relative or after "file:".
  if (target.is_absolute()) {
    std::string single;
    for (const char c : path)
      if (c != '/' || single.empty() || single.back() != '/') single += c;
    return html_escape("file://" + percent_encode(single));
  }
  // A relative path never starts with '/' (that is an absolute one), so it never reads as
  // "//host"; its colons are encoded, so its first segment never reads as a scheme.
  return html_escape(percent_encode(path));
}

std::string id_attribute(std::string_view name) { return html_escape(percent_encode(name)); }

}  // namespace kaiten
