#include "json.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace kaiten::cli {

Json& Json::set(const std::string& key, Json v) {
  auto* obj = std::get_if<Object>(&value_);
  if (!obj) throw std::logic_error("Json::set on a value that is not an object");
  for (auto& [k, existing] : *obj)
    if (k == key) return existing = std::move(v), *this;
  obj->emplace_back(key, std::move(v));
  return *this;
}

Json& Json::push(Json v) {
  auto* arr = std::get_if<Array>(&value_);
  if (!arr) throw std::logic_error("Json::push on a value that is not an array");
  arr->push_back(std::move(v));
  return *this;
}

std::string Json::dump() const {
  std::string out;
  dump_to(out, 0);
  return out;
}

namespace {

void append_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          static const char* hex = "0123456789abcdef";
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 15];
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

void append_number(std::string& out, double d) {
  if (!std::isfinite(d)) {
    out += "null";
    return;
  }
  if (d == 0) d = 0;  // no "-0"
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, d);  // shortest round-trip form
  out.append(buf, res.ptr);
}

void indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth) * 2, ' '); }

}  // namespace

void Json::dump_to(std::string& out, int depth) const {
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::nullptr_t>) {
          out += "null";
        } else if constexpr (std::is_same_v<V, bool>) {
          out += v ? "true" : "false";
        } else if constexpr (std::is_same_v<V, double>) {
          append_number(out, v);
        } else if constexpr (std::is_same_v<V, std::string>) {
          append_string(out, v);
        } else if constexpr (std::is_same_v<V, Array>) {
          // Arrays of plain numbers stay on one line: vectors and matrix rows read better.
          bool flat = true;
          for (const Json& e : v) flat = flat && std::holds_alternative<double>(e.value_);
          out += '[';
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out += flat ? ", " : ",";
            if (!flat) out += '\n', indent(out, depth + 1);
            v[i].dump_to(out, depth + 1);
          }
          if (!flat && !v.empty()) out += '\n', indent(out, depth);
          out += ']';
        } else {
          out += '{';
          for (std::size_t i = 0; i < v.size(); ++i) {
            out += i ? ",\n" : "\n";
            indent(out, depth + 1);
            append_string(out, v[i].first);
            out += ": ";
            v[i].second.dump_to(out, depth + 1);
          }
          if (!v.empty()) out += '\n', indent(out, depth);
          out += '}';
        }
      },
      value_);
}

}  // namespace kaiten::cli
