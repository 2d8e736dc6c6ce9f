#include "json.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace kaiten {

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

std::size_t utf8_length(const std::string& s, std::size_t i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
  if (n == 0 || i + n > s.size() || (n == 2 && c < 0xc2)) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return 0;
  return n;
}

std::string valid_utf8(const std::string& text) {
  std::string s;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) s += "\xEF\xBF\xBD", ++i;
    else s.append(text, i, n), i += n;
  }
  return s;
}

namespace {

void append_string(std::string& out, const std::string& text) {
  out += '"';
  for (unsigned char c : valid_utf8(text)) {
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

namespace {

class JsonReader {
 public:
  explicit JsonReader(std::string_view text) : s_(text) {}
  Json document() {
    Json v = value();
    space();
    if (i_ != s_.size()) fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument("JSON at byte " + std::to_string(i_) + ": " + why);
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool take(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) return false;
    i_ += word.size();
    return true;
  }
  Json value() {
    if (++depth_ > 64) fail("nested too deeply");
    space();
    if (i_ >= s_.size()) fail("a value is missing");
    Json v;
    const char c = s_[i_];
    if (c == '{') v = object();
    else if (c == '[') v = list();
    else if (c == '"') v = Json(text());
    else if (take("true")) v = Json(true);
    else if (take("false")) v = Json(false);
    else if (take("null")) v = Json();
    else v = Json(number());
    --depth_;
    return v;
  }
  Json object() {
    ++i_;
    Json o = Json::object();
    space();
    if (take("}")) return o;
    for (;;) {
      space();
      if (i_ >= s_.size() || s_[i_] != '"') fail("a key in quotes is expected");
      const std::string key = text();
      space();
      if (!take(":")) fail("':' is expected after a key");
      o.set(key, value());
      space();
      if (take("}")) return o;
      if (!take(",")) fail("',' or '}' is expected");
    }
  }
  Json list() {
    ++i_;
    Json a = Json::array();
    space();
    if (take("]")) return a;
    for (;;) {
      a.push(value());
      space();
      if (take("]")) return a;
      if (!take(",")) fail("',' or ']' is expected");
    }
  }
  std::string text() {
    ++i_;  // the opening quote
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (static_cast<unsigned char>(c) < 0x20) fail("a control character in a string");
      if (c == '\\') {
        if (i_ >= s_.size()) break;
        const char e = s_[i_++];
        switch (e) {
          case '"': c = '"'; break;
          case '\\': c = '\\'; break;
          case '/': c = '/'; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case 'n': c = '\n'; break;
          case 'r': c = '\r'; break;
          case 't': c = '\t'; break;
          case 'u': {
            unsigned code = 0;
            if (i_ + 4 > s_.size() || std::from_chars(s_.data() + i_, s_.data() + i_ + 4, code, 16).ptr != s_.data() + i_ + 4)
              fail("a bad \\u escape");
            if (code >= 0x80) fail("\\u escapes beyond ASCII are not supported");
            c = char(code);
            i_ += 4;
            break;
          }
          default: fail("an unknown escape");
        }
      }
      out += c;
    }
    if (!take("\"")) fail("an unclosed string");
    return out;
  }
  double number() {
    double d = 0;
    const auto [ptr, ec] = std::from_chars(s_.data() + i_, s_.data() + s_.size(), d);
    if (ec != std::errc() || ptr == s_.data() + i_) fail("a value is expected");
    i_ = std::size_t(ptr - s_.data());
    return d;
  }
  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

Json Json::parse(std::string_view text) { return JsonReader(text).document(); }

const Json* Json::get(const std::string& key) const {
  const auto* obj = std::get_if<Object>(&value_);
  if (!obj) return nullptr;
  for (const auto& [k, v] : *obj)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace kaiten
