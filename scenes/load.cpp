#include "load.h"

#include <cstring>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "renderer/io/files.h"
#include "renderer/draw/text.h"
#include "assimp_model.h"
#include "framing.h"
#include "gltf.h"
#include "keys.h"
#include "models.h"
#include "tracks.h"

namespace kaiten::scenes {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kMaxSceneBytes = 16 << 20;  // a scene is text: 16 MiB is far past any real one
constexpr int kMaxFrames = 1000000;
constexpr int kMaxSegments = 4096;
constexpr double kMaxSegmentProduct = 1 << 21;            // 4 million triangles a primitive
constexpr std::size_t kMaxSceneTriangles = std::size_t(1) << 25;  // 33 million in a scene
// A plot panel's given numbers: far more than a plot a few thousand pixels wide can show.
constexpr std::size_t kMaxPlotPoints = 100000, kMaxPlotSeries = 64, kMaxPlotLines = 64, kMaxPlotTicks = 200, kMaxTickLines = 4;
constexpr std::size_t kMaxPlotValues = 1000;  // values written in a plot: each is placed clear of all the others
constexpr double kMaxPlotValue = 1e15;

// A value from `--set KEY=VALUE` is parsed as "value = VALUE" in a source named after the
// option: its line and column would count that hidden prefix, so the option names it alone.
constexpr std::string_view kSetSource = "--set ";

std::string where(const toml::source_region& r, const fs::path& fallback) {
  const std::string file = r.path ? *r.path : fallback.string();
  if (file.rfind(kSetSource, 0) == 0) return file;
  return file + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

std::string shown(double v) {  // 33554432, not 3.35544e+07; 0.1, not 0.100000
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// One TOML table of the scene: its keys are taken one by one, and whatever is left when
// the table is done is an unknown key, reported where it stands.
class Fields {
 public:
  Fields(const toml::table& table, std::string path, const fs::path& file) : t_(table), path_(std::move(path)), file_(file) {}
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;

  [[noreturn]] void fail(const toml::node& at, const std::string& why) const { throw SceneError(where(at.source(), file_) + ": " + why); }
  [[noreturn]] void fail_here(const std::string& why) const { throw SceneError(where(t_.source(), file_) + ": " + why); }
  std::string name(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }
  const std::string& path() const { return path_; }
  // Named from here on by the key --set reaches it with ("object.wuson"), once its name is
  // read and is a bare TOML key; else it keeps its index ("object[1]").
  void name_by(const std::string& array, const std::string& name) {
    if (!name.empty() && name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") == std::string::npos &&
        name.find_first_not_of("0123456789") != std::string::npos)
      path_ = array + "." + name;
  }
  const fs::path& file() const { return file_; }
  // A file a string key names: relative to the file that wrote it (a style file's model sits
  // beside the style), or to the current folder when it comes from --set, as command-line
  // paths do.
  fs::path path_named(const toml::node& n, std::string_view key) const {
    const std::string named_in = n.source().path ? *n.source().path : file_.string();
    const fs::path base = named_in.rfind(kSetSource, 0) == 0 ? fs::path() : fs::path(named_in).parent_path();
    const std::string name = string(n, key);
    if (name.find('\0') != std::string::npos) fail(n, this->name(key) + " holds a NUL, which no file's name can: the system would read the name only up to it");
    return base / name;
  }

  const toml::node* get(std::string_view key) {
    if (spec_ && !spec_of(key))
      throw std::logic_error("the scene reader reads " + name(key) + ", which scenes/keys.cpp does not list in its table \"" + std::string(spec_->name) + "\"");
    used_.insert(std::string(key));
    return t_.get(key);
  }
  // The key's entry in the table, or null. Its kind must be `kind` (or Any, which the reader
  // reads its own way); a Choice may be read as a string and compared.
  const KeySpec* spec_of(std::string_view key) const {
    if (!spec_) return nullptr;
    for (const KeySpec& k : spec_->keys)
      if (k.name == key) return &k;
    return nullptr;
  }
  void read_as(std::string_view key, KeyKind kind) const {
    const KeySpec* k = spec_of(key);
    if (!k || k->kind == KeyKind::Any || k->kind == kind || (k->kind == KeyKind::Choice && kind == KeyKind::String) ||
        (k->kind == KeyKind::TableOf && kind == KeyKind::Table))
      return;
    throw std::logic_error("the scene reader reads " + name(key) + " otherwise than scenes/keys.cpp lists it in table \"" + std::string(spec_->name) + "\"");
  }
  // A choice's words are the table's: the schema offers an editor what the reader takes.
  template <class E> void read_choice(std::string_view key, std::initializer_list<std::pair<const char*, E>> words) const {
    read_as(key, KeyKind::Choice);
    const KeySpec* k = spec_of(key);
    if (!k || k->kind != KeyKind::Choice) return;
    std::vector<std::string_view> read, listed = k->words;
    for (const auto& w : words) read.emplace_back(w.first);
    std::sort(read.begin(), read.end()), std::sort(listed.begin(), listed.end());
    if (read != listed)
      throw std::logic_error("the scene reader takes other words for " + name(key) + " than scenes/keys.cpp lists in table \"" + std::string(spec_->name) + "\"");
  }
  bool has(std::string_view key) const { return t_.contains(key); }
  const toml::node& require(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) fail_here(name(key) + " is required");
    return *n;
  }

  double number(const toml::node& n, std::string_view key, double lo, double hi) const {
    double v = 0;
    if (const auto* i = n.as_integer()) v = double(i->get());
    else if (const auto* f = n.as_floating_point()) v = f->get();
    else fail(n, name(key) + " must be a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(n, name(key) + " must be a finite number, got " + shown(v));
    if (v < lo || v > hi) fail(n, name(key) + " must be from " + shown(lo) + " to " + shown(hi) + ", got " + shown(v));
    return v;
  }
  double number(std::string_view key, double fallback, double lo, double hi) {
    read_as(key, KeyKind::Number);
    const toml::node* n = get(key);
    return n ? number(*n, key, lo, hi) : fallback;
  }
  int integer(const toml::node& n, std::string_view key, long lo, long hi) const {
    const auto* i = n.as_integer();
    if (const auto* f = n.as_floating_point(); !i && f) fail(n, name(key) + " must be a whole number, got " + shown(f->get()));
    if (!i) fail(n, name(key) + " must be a whole number, got " + type_name(n));
    if (i->get() < lo || i->get() > hi)
      fail(n, name(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + std::to_string(i->get()));
    return int(i->get());
  }
  int integer(std::string_view key, int fallback, long lo, long hi) {
    read_as(key, KeyKind::Integer);
    const toml::node* n = get(key);
    return n ? integer(*n, key, lo, hi) : fallback;
  }
  std::string string(const toml::node& n, std::string_view key) const {
    const auto* s = n.as_string();
    if (!s) fail(n, name(key) + " must be a string, got " + type_name(n));
    return s->get();
  }
  std::string string(std::string_view key, const std::string& fallback) {
    read_as(key, KeyKind::String);
    const toml::node* n = get(key);
    return n ? string(*n, key) : fallback;
  }
  // A text a reader sees: a string, or one per language ({ en = "angle", ja = "回転角" }),
  // of which the scene's language is taken.
  std::string text(std::string_view key, const std::string& fallback) {
    read_as(key, KeyKind::Text);
    const toml::node* n = get(key);
    return n ? text(*n, key) : fallback;
  }
  std::string text(const toml::node& node, std::string_view key) const {
    const toml::node* n = &node;
    const auto* t = n->as_table();
    if (!t) return string(*n, key);
    std::string have;
    for (auto&& [k, v] : *t) {
      if (!v.is_string()) fail(v, name(key) + "." + std::string(k.str()) + " must be a string, got " + type_name(v));
      if (k.str().size() != 2 || !std::islower(static_cast<unsigned char>(k.str()[0])) || !std::islower(static_cast<unsigned char>(k.str()[1])))
        fail(v, name(key) + ": \"" + std::string(k.str()) + "\" is not a language code (two letters: en, ja)");
      have += (have.empty() ? "" : ", ") + std::string(k.str());
    }
    const toml::node* chosen = t->get(scene_language);
    if (!chosen) fail(*n, name(key) + " has no \"" + scene_language + "\" text (it has " + have + ")");
    return chosen->as_string()->get();
  }
  static inline thread_local std::string scene_language = "en";  // set by parse_scene for the scene it reads
  bool boolean(std::string_view key, bool fallback) {
    read_as(key, KeyKind::Boolean);
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto* b = n->as_boolean();
    if (!b) fail(*n, name(key) + " must be true or false, got " + type_name(*n));
    return b->get();
  }
  // One of a fixed set of words.
  template <class E> E choice(std::string_view key, E fallback, std::initializer_list<std::pair<const char*, E>> words) {
    read_choice(key, words);
    const toml::node* n = get(key);
    if (!n) return fallback;
    const std::string s = string(*n, key);
    std::string list;
    for (const auto& [w, e] : words) {
      if (s == w) return e;
      list += (list.empty() ? "" : ", ") + std::string("\"") + w + "\"";
    }
    fail(*n, name(key) + " must be one of " + list + ", got \"" + s + "\"");
  }
  std::vector<double> numbers(const toml::node& n, std::string_view key, std::size_t count, double lo, double hi) const {
    const auto* a = n.as_array();
    if (!a || a->size() != count)
      fail(n, name(key) + " must be an array of " + std::to_string(count) + " numbers, got " +
                  (a ? "an array of " + std::to_string(a->size()) : type_name(n)));
    std::vector<double> v;
    for (const toml::node& e : *a) v.push_back(number(e, key, lo, hi));
    return v;
  }
  Vec3d vec3(std::string_view key, Vec3d fallback, double lo = -1e9, double hi = 1e9) {
    read_as(key, KeyKind::Numbers);
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto v = numbers(*n, key, 3, lo, hi);
    return {v[0], v[1], v[2]};
  }
  // A direction: three numbers, not all zero (normalized later by whoever uses it).
  Vec3d direction(std::string_view key, Vec3d fallback) {
    read_as(key, KeyKind::Numbers);
    const toml::node* n = get(key);
    if (!n) return fallback;
    const auto v = numbers(*n, key, 3, -1e9, 1e9);
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) fail(*n, name(key) + " must not be the zero vector: it has no direction");
    // Scaled so its largest part is 1: [1e-300, 0, 0] would square to zero when normalized.
    const double big = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
    return {v[0] / big, v[1] / big, v[2] / big};
  }
  // "#rrggbb" (sRGB, as colour pickers give) or [r, g, b] in linear light on [0, 1].
  // The words a colour key also takes, as the messages list them: `, "transparent"`.
  std::string also_words(std::string_view key) const {
    std::string out;
    if (const KeySpec* k = spec_of(key))
      for (std::string_view w : k->words) out += ", \"" + std::string(w) + "\"";
    return out;
  }
  Vec3f color(std::string_view key, Vec3f fallback) {
    read_as(key, KeyKind::Color);
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (const auto* s = n->as_string()) {
      const std::string& h = s->get();
      const bool hex = h.size() == 7 && h[0] == '#' && h.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
      if (!hex) fail(*n, name(key) + " must be \"#rrggbb\"" + also_words(key) + " or [r, g, b], got \"" + h + "\"");
      const auto channel = [&](int i) { return srgb_to_linear(float(std::stoi(h.substr(std::size_t(1 + 2 * i), 2), nullptr, 16)) / 255.0f); };
      return {channel(0), channel(1), channel(2)};
    }
    if (!n->is_array()) fail(*n, name(key) + " must be \"#rrggbb\"" + also_words(key) + " or [r, g, b], got " + type_name(*n));
    const auto v = numbers(*n, key, 3, 0, 1);
    return {float(v[0]), float(v[1]), float(v[2])};
  }
  const toml::table* table(std::string_view key) {
    read_as(key, KeyKind::Table);
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, name(key) + " must be a table, got " + type_name(*n));
    return n->as_table();
  }
  // An array of tables ([[object]], or inline: series = [{ ... }]), possibly absent; form,
  // if given, is how one is written, for the messages.
  std::vector<const toml::table*> tables(std::string_view key, const std::string& form = "") {
    read_as(key, KeyKind::Tables);
    std::vector<const toml::table*> out;
    const toml::node* n = get(key);
    if (!n) return out;
    const auto* a = n->as_array();
    const std::string shape = form.empty() ? "[[" + std::string(key) + "]]" : form;
    if (!a) fail(*n, name(key) + " must be an array of tables (" + shape + "), got " + type_name(*n));
    for (const toml::node& e : *a) {
      if (!e.is_table()) fail(e, name(key) + " must hold tables" + (form.empty() ? "" : " (" + form + ")") + ", got " + type_name(e));
      out.push_back(e.as_table());
    }
    return out;
  }

  // Every key not taken is unknown.
  void done() const {
    for (auto&& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw SceneError(where(k.source().begin.line ? k.source() : v.source(), file_) + ": unknown key " + name(k.str()) + expected());  // a key --set added has no place of its own
  }
  // The table's keys, from the one list of them (keys.h): the reader reads no other (get()
  // checks) and reads each as the kind listed (a logic_error otherwise: a bug of the reader).
  void expect(std::string_view table) {
    spec_ = &table_spec(table);
    known_ = key_names(table);
  }

 private:
  std::string expected() const {
    if (known_.empty()) return "";
    std::string s = " (expected ";
    for (std::size_t i = 0; i < known_.size(); ++i) s += (i ? ", " : "") + known_[i];
    return s + ")";
  }
  const toml::table& t_;
  std::string path_;
  fs::path file_;
  std::set<std::string> used_;
  std::vector<std::string> known_;
  const TableSpec* spec_ = nullptr;
};

// Overlay `over` onto `base`: tables merge key by key, anything else is replaced. The
// nodes are moved, not copied: toml++ keeps a node's place in its file only through a move.
void merge(toml::table& base, toml::table&& over) {
  for (auto&& [k, v] : over) {
    if (auto* bt = base.get_as<toml::table>(k.str()); bt && v.is_table()) {
      merge(*bt, std::move(*v.as_table()));
    } else {
      base.insert_or_assign(k, std::move(v));
    }
  }
}

// toml++ 3.3 recurses once per part of a dotted key (`a.b.c = 1`, `[a.b.c]`), so 50,000
// parts overflow the stack before it reports anything: count them first. A light scan that
// knows strings, comments and where keys stand (line starts, headers, inline tables).
constexpr int kMaxKeyParts = 64;

void check_key_depth(const std::string& text, const fs::path& file) {
  enum class Context : std::uint8_t { Array, Inline };
  std::vector<Context> nesting;  // open [ and { of values
  bool in_key = true;            // where a key may stand: a line's start, a header, after { or , in an inline table
  int dots = 0, line = 1, column = 0;
  for (std::size_t i = 0; i < text.size(); ++i, ++column) {
    const char c = text[i];
    if (c == '\n') {
      ++line, column = 0;
      if (nesting.empty()) in_key = true, dots = 0;
      continue;
    }
    if (c == '#') {  // a comment, to the line's end
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {  // a string, basic or literal, one line or multi-line
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      for (i += multi ? 3 : 1; i < text.size(); ++i) {
        if (text[i] == '\n') ++line, column = 0;
        if (c == '"' && text[i] == '\\') { ++i; continue; }
        if (multi ? text.compare(i, 3, std::string(3, c)) == 0 : text[i] == c) break;
      }
      if (multi) i += 2;
      continue;
    }
    if (in_key) {
      if (c == '.' && ++dots >= kMaxKeyParts)
        throw SceneError(file.string() + ":" + std::to_string(line) + ":" + std::to_string(column + 1) + ": a dotted key of more than " +
                         std::to_string(kMaxKeyParts) + " parts; a scene nests far less deep");
      if (c == '=') in_key = false, dots = 0;
      else if (c == ']' && nesting.empty()) dots = 0;
      continue;
    }
    if (c == '[') nesting.push_back(Context::Array);
    else if (c == '{') nesting.push_back(Context::Inline), in_key = true, dots = 0;
    else if ((c == ']' || c == '}') && !nesting.empty()) nesting.pop_back();
    else if (c == ',' && !nesting.empty() && nesting.back() == Context::Inline) in_key = true, dots = 0;
  }
}

toml::table parse_toml(const std::string& text, const fs::path& file) {
  check_key_depth(text, file);
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw SceneError(where(e.source(), file) + ": " + std::string(e.description()));
  }
}

std::string read_text(const fs::path& file, const std::string& what) {
  FileBytes f;
  try {
    f = read_file(file, what, kMaxSceneBytes);
  } catch (const FileError& e) {
    throw SceneError(e.what());
  }
  return {f.bytes.begin(), f.bytes.end()};
}

// The scene's table with its includes merged under it (a style first, the scene over it).
constexpr std::size_t kMaxIncludeDepth = 16, kMaxIncludes = 256;

toml::table with_includes(toml::table table, const fs::path& file, std::vector<fs::path>& chain, std::vector<fs::path>& sources) {
  const toml::node* inc = table.get("include");
  if (!inc) return table;
  std::vector<const toml::node*> names;
  if (const auto* a = inc->as_array())
    for (const toml::node& e : *a) names.push_back(&e);
  else
    names.push_back(inc);
  toml::table base;
  for (const toml::node* n : names) {
    const auto* s = n->as_string();
    if (!s) throw SceneError(where(n->source(), file) + ": include must be a file name or an array of them, got " + type_name(*n));
    const fs::path path = file.parent_path() / s->get();
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
      throw SceneError(where(n->source(), file) + ": include \"" + s->get() + "\" includes itself (a cycle)");
    if (sources.size() >= kMaxIncludes)
      throw SceneError(where(n->source(), file) + ": more than " + std::to_string(kMaxIncludes) + " included files in all");
    if (!s->get().empty()) sources.push_back(path);  // tried, even when it is missing: a watch waits for it
    if (path_kind(path) != PathKind::RegularFile)
      throw SceneError(where(n->source(), file) + ": include \"" + s->get() + "\": " +
                       (s->get().empty() ? std::string("an empty name") : path.string() + " is " + describe_path(path)));
    if (chain.size() >= kMaxIncludeDepth)
      throw SceneError(where(n->source(), file) + ": include \"" + s->get() + "\" nests " + std::to_string(chain.size()) +
                       " files deep; kaiten follows at most " + std::to_string(kMaxIncludeDepth));
    chain.push_back(canonical);
    toml::table included = with_includes(parse_toml(read_text(path, "scene"), path), path, chain, sources);
    chain.pop_back();
    merge(base, std::move(included));
  }
  table.erase("include");
  merge(base, std::move(table));
  return base;
}

void apply_override(toml::table& root, const Override& o) {
  // Named "--set ..." (or the option it stands for) wherever its values land in messages.
  const fs::path source = std::string(kSetSource) + o.key + "=" + o.value + (o.origin.empty() ? "" : " (" + o.origin + ")");
  toml::table parsed;
  try {
    check_key_depth("value = " + o.value, source);
    parsed = toml::parse("value = " + o.value, source.string());
  } catch (const toml::parse_error& e) {
    // In kaiten's words first, the TOML reader's after. A bare word is no TOML value: most
    // often a string the shell took the quotes off.
    const std::string reader = " (the TOML reader: " + std::string(e.description()) + ")";
    const bool bare = !o.value.empty() && o.value.find_first_of("\"'[{") == std::string::npos &&
                      std::string_view("0123456789+-.").find(o.value[0]) == std::string_view::npos;
    if (!bare) throw SceneError(source.string() + ": VALUE is not one TOML value" + reader);
    throw SceneError(source.string() + ": " + o.value + " is no TOML value; a string needs quotes that reach kaiten, so quote them for the shell too: --set '" +
                     o.key + "=\"" + o.value + "\"'" + reader);
  }
  if (parsed.size() != 1)  // "8\n[timeline]\nframes = 9" would smuggle in a table of its own
    throw SceneError(source.string() + ": VALUE must be one TOML value (a number, a string, an array or an inline table)");
  if (o.key == "include" || o.key.rfind("include.", 0) == 0)
    throw SceneError(source.string() + ": include is read with the file; name the style in the scene, not with --set");
  if (std::count(o.key.begin(), o.key.end(), '.') >= kMaxKeyParts)
    throw SceneError(source.string() + ": a key of more than " + std::to_string(kMaxKeyParts) + " parts");
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = o.key.find('.', start);
    parts.push_back(o.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.empty()) throw SceneError(source.string() + ": the key has an empty part");
    toml::node* n = t->get(p);
    if (!n) {
      // A table parsed from the option's own source, so an unknown key inside names the option.
      toml::table empty = parse_toml("value = {}", source);
      t = t->insert_or_assign(p, std::move(*empty.get("value"))).first->second.as_table();
    } else if (n->is_table()) {
      t = n->as_table();
    } else if (auto* a = n->as_array(); a && i + 1 < parts.size()) {
      // An element of an array of tables: by its name, or by its index.
      const std::string& sel = parts[++i];
      toml::table* found = nullptr;
      for (toml::node& e : *a)
        if (auto* et = e.as_table(); et && et->get_as<std::string>("name") && et->get_as<std::string>("name")->get() == sel) found = et;
      if (!found && !sel.empty() && sel.size() <= 9 && sel.find_first_not_of("0123456789") == std::string::npos && std::stoul(sel) < a->size())
        found = (*a)[std::stoul(sel)].as_table();
      if (!found) throw SceneError(source.string() + ": no " + p + " named or numbered '" + sel + "'");
      t = found;
      if (i + 1 == parts.size()) throw SceneError(source.string() + ": name a key of " + p + " " + sel);
    } else {
      throw SceneError(source.string() + ": " + p + " is not a table");
    }
  }
  // A timeline takes frames or duration: setting one replaces the other the file gave.
  if (parts.size() == 2 && parts[0] == "timeline" && (parts[1] == "frames" || parts[1] == "duration")) t->erase(parts[1] == "frames" ? "duration" : "frames");
  t->insert_or_assign(parts.back(), std::move(*parsed.get("value")));  // moved: it keeps its place for messages
}

// ---- The parts of a scene ----

Quatd rotation_of(Fields& f, std::optional<Vec3d>* euler = nullptr, std::optional<EulerConvention>* convention = nullptr) {
  const bool q = f.has("quat"), aa = f.has("axis") || f.has("angle"), e = f.has("euler");
  if (int(q) + int(aa) + int(e) != 1)
    f.fail_here(f.path() + " needs exactly one of quat = [w, x, y, z], axis = [x, y, z] with angle (degrees), or euler = [a1, a2, a3] with convention");
  if (q) {
    const toml::node& n = f.require("quat");
    const auto v = f.numbers(n, "quat", 4, -1e9, 1e9);
    const Quatd r{v[0], v[1], v[2], v[3]};
    if (r == Quatd{0, 0, 0, 0}) f.fail(n, f.name("quat") + " is the zero quaternion, which is not a rotation");
    return normalize(r);
  }
  if (aa) {
    const Vec3d axis = f.direction("axis", {});
    if (!f.has("axis")) f.fail_here(f.path() + ".axis is required with angle");
    const toml::node& n = f.require("angle");
    const double angle = f.number(n, "angle", -1e300, 1e300);
    // fmod is exact: no drift for big angles; modulo 720, so q keeps the sign written (360° is q = -1)
    return Quatd::from_axis_angle(axis, radians(std::fmod(angle, 720.0)));
  }
  const toml::node& en = f.require("euler");
  const auto v = f.numbers(en, "euler", 3, -1e6, 1e6);
  if (!f.has("convention"))
    f.fail_here(f.path() + ".convention is required with euler (e.g. \"intrinsic-ZYX\"; there is no default order)");
  const toml::node& cn = f.require("convention");
  const auto c = EulerConvention::parse(f.string(cn, "convention"));
  if (!c)
    f.fail(cn, f.name("convention") + " must be intrinsic-ABC or extrinsic-ABC (A, B, C from X, Y, Z, no axis twice in a row), got \"" +
                   f.string(cn, "convention") + "\"");
  const Vec3d angles{radians(std::fmod(v[0], 720.0)), radians(std::fmod(v[1], 720.0)), radians(std::fmod(v[2], 720.0))};
  // Keep the angles as written (not reduced): Euler interpolation runs through them.
  if (euler) *euler = Vec3d{radians(v[0]), radians(v[1]), radians(v[2])};
  if (convention) *convention = *c;
  return from_euler(angles, *c);
}

Material material_of(Fields& f, Shading shading = Shading::Phong) {
  f.expect("material");
  Material m;
  m.shading = shading;  // the look's, unless the material says
  m.base_color = f.color("color", m.base_color);
  m.shading = f.choice("shading", m.shading, {{"unlit", Shading::Unlit}, {"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}});
  m.ambient = float(f.number("ambient", m.ambient, 0, 1));
  m.diffuse = float(f.number("diffuse", m.diffuse, 0, 1));
  m.specular = float(f.number("specular", m.specular, 0, 1));
  m.shininess = float(f.number("shininess", m.shininess, 1, 1000));
  m.vertex_colors = f.boolean("vertex_colors", m.vertex_colors);
  m.checker.scale = float(f.number("checker", 0, 0, 1000));
  m.checker.color = f.color("checker_color", m.checker.color);
  f.done();
  return m;
}

// A built-in shape or an OBJ file, refused before it is built when it would take the scene
// past `budget` more triangles.
enum class Normals : std::uint8_t { File, Recompute, Flip };

// A model from a file (shape "obj", "gltf" or "model"): read by the reader its format takes,
// turned up as `up` says, its normals as `normals` says, centred and sized; `sources` and
// `warnings` get the files it read and what was drawn otherwise.
Mesh model_mesh(Fields& f, const std::string& shape, std::vector<fs::path>& sources, std::vector<std::string>& warnings, std::size_t budget) {
  Mesh m;
  const toml::node& fn = f.require("file");
  const fs::path path = f.path_named(fn, "file");
  sources.push_back(path);  // tried, even when it fails: a watch waits for it to be mended
  // "model" takes any format: glTF and OBJ by kaiten's own readers, the rest through assimp.
  const std::string format = model_format_of(path);
  const bool gltf_file = format.rfind("a glTF", 0) == 0;
  std::string reader = shape, hint;
  if (shape == "model") {  // by the first bytes, then by the extension
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    const bool obj = format.empty() && (looks_like_obj(path) || ext == ".obj");
    reader = gltf_file || (format.empty() && !obj && (ext == ".gltf" || ext == ".glb")) ? "gltf" : obj ? "obj" : "assimp";
    hint = model_format_hint(format);  // assimp trusts the name's extension over the bytes: tell it what they are
  }
  try {
    if (reader == "gltf") {
      GltfModel g = load_gltf(path, budget);
      m = std::move(g.mesh);
      sources.insert(sources.end(), g.files.begin() + 1, g.files.end());  // its buffers, watched and hashed with it
      warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
    } else if (reader == "obj") {
      ObjNotes notes;
      m = load_obj(path, budget, &notes);
      sources.insert(sources.end(), notes.read.begin() + 1, notes.read.end());  // its material libraries, watched and hashed with it
      warnings.insert(warnings.end(), notes.warnings.begin(), notes.warnings.end());
    } else {
      assimp_model::Model a = assimp_model::load(path, budget, hint);
      m = std::move(a.mesh);
      warnings.insert(warnings.end(), a.warnings.begin(), a.warnings.end());
    }
  } catch (const MeshError& e) {
    // A model of another format says which, and which shape reads it.
    if (shape == "obj" && !format.empty())
      f.fail(fn, f.name("file") + ": " + path.string() + " is " + format + ", not an OBJ: shape = \"" + (gltf_file ? "gltf" : "model") + "\" reads it");
    if (shape == "gltf" && !format.empty() && !gltf_file)
      f.fail(fn, f.name("file") + ": " + path.string() + " is " + format + ", not glTF: shape = \"model\" reads it");
    if (shape == "gltf" && format.empty() && looks_like_obj(path))
      f.fail(fn, f.name("file") + ": " + path.string() + " is an OBJ file, not glTF: shape = \"obj\" or \"model\" reads it");
    f.fail(fn, f.name("file") + ": " + e.what());
  }
  // A model of no area draws nothing: said, not a blank picture (a PLY without x, y and z, an
  // STL of slivers, a glTF node scaled to zero).
  if (std::none_of(m.triangles.begin(), m.triangles.end(), [&](const std::array<std::uint32_t, 3>& t) {
        return length(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]])) > 0;
      }))
    f.fail(fn, f.name("file") + ": " + path.string() + ": " +
                   (m.triangles.size() == 1 ? std::string("its one triangle has no area (a point or a line)")
                                            : "its " + std::to_string(m.triangles.size()) + " triangles all have no area (each a point or a line)") +
                   ": nothing to draw");
  // A file made with +Z up (as CAD tools and 3D printers write STL, and Blender's own axes
  // are) stands up in kaiten's +Y-up world when the scene says so: its +Z turned onto +Y.
  if (f.choice("up", false, {{"y", false}, {"z", true}})) {
    for (Vec3f& p : m.positions) p = {p.x, p.z, -p.y};
    for (Vec3f& n : m.normals) n = {n.x, n.z, -n.y};
  }
  // Normals to trust: the file's, unless the scene says to recompute or flip them; most
  // of them against the winding is said, with what to give. An STL's are recomputed unless
  // the scene asks for the file's: its facet normals are often wrong (written for the other
  // winding, or zero), and Blender's reader makes its own from the faces too.
  const bool stl = format.find("STL") != std::string::npos;
  const Normals normals = f.choice("normals", stl ? Normals::Recompute : Normals::File, {{"file", Normals::File}, {"recompute", Normals::Recompute}, {"flip", Normals::Flip}});
  if (normals == Normals::Recompute) compute_normals(m);
  if (normals == Normals::Flip)
    for (Vec3f& n : m.normals) n = n * -1.0f;
  if (const double against = normals_against_winding(m); normals == Normals::File && against > 0.5)
    warnings.push_back(path.string() + ": " + std::to_string(int(std::lround(100 * against))) +
                       "% of its stored normals point against its faces' winding, so it renders dark: normals = \"recompute\" makes them from the faces, "
                       "normals = \"flip\" turns them over");
  // A model as its author left it sits anywhere, at any size: centred on its box, and its
  // longest side made `size`, it turns about its middle and fits where a primitive would.
  Vec3f lo = m.positions.empty() ? Vec3f{} : m.positions[0], hi = lo;
  for (const Vec3f& p : m.positions)
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  if (f.boolean("center", false)) {
    const Vec3f mid = (lo + hi) * 0.5f;
    for (Vec3f& p : m.positions) p = p - mid;
    lo = lo - mid, hi = hi - mid;
  }
  if (const toml::node* n = f.get("size")) {
    const double size = f.number(*n, "size", 1e-6, 1e6), extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    if (!(extent > 0)) f.fail(*n, f.name("size") + ": the model has no extent to scale (every vertex at one point)");
    for (Vec3f& p : m.positions) p = p * float(size / extent);
  }
  return m;
}

std::shared_ptr<const Mesh> mesh_of(Fields& f, std::vector<fs::path>& sources, std::vector<std::string>& warnings, std::size_t budget) {
  const toml::node& sn = f.require("shape");
  const std::string shape = f.string(sn, "shape");
  const auto afford = [&](double triangles) {  // an upper bound of what the shape will have
    if (triangles > double(budget))
      f.fail(sn, f.name("shape") + ": this " + shape + " has up to " + shown(triangles) + " triangles, more than the scene has left (" +
                     std::to_string(budget) + " of " + std::to_string(kMaxSceneTriangles) + ")");
  };
  const auto segments = [&](const char* key, int a, int b) -> std::array<int, 2> {
    const toml::node* n = f.get(key);
    if (!n) return {a, b};
    const auto v = f.numbers(*n, key, 2, 3, kMaxSegments);
    for (double d : v)
      if (d != std::floor(d)) f.fail(*n, f.name(key) + " must be whole numbers, got " + shown(d));
    if (v[0] * v[1] > kMaxSegmentProduct)
      f.fail(*n, f.name(key) + " makes " + shown(2 * v[0] * v[1]) + " triangles, more than a primitive may have (" +
                     shown(2.0 * kMaxSegmentProduct) + ")");
    return {int(v[0]), int(v[1])};
  };
  Mesh m;
  if (const toml::node* n = f.get("normals"); n && shape != "obj" && shape != "gltf" && shape != "model")
    f.fail(*n, f.name("normals") + " is for a model read from a file (shape = \"obj\", \"gltf\" or \"model\"): a " + shape + "'s normals are exact");
  if (const toml::node* n = f.get("up"); n && shape != "obj" && shape != "gltf" && shape != "model")
    f.fail(*n, f.name("up") + " is for a model read from a file (shape = \"obj\", \"gltf\" or \"model\"): a " + shape + " stands as kaiten's axes say");
  if (shape == "cube") {
    m = make_cube(float(f.number("size", 1, 1e-6, 1e6)) / 2);
  } else if (shape == "sphere") {
    const auto s = segments("segments", 48, 24);
    afford(2.0 * s[0] * s[1]);
    m = make_uv_sphere(float(f.number("radius", 1, 1e-6, 1e6)), s[0], s[1]);
  } else if (shape == "torus") {
    const auto s = segments("segments", 96, 48);
    const double major = f.number("radius", 1, 1e-6, 1e6), minor = f.number("tube", 0.35, 1e-6, 1e6);
    afford(2.0 * s[0] * s[1]);
    m = make_torus(float(major), float(minor), s[0], s[1]);
  } else if (shape == "cylinder" || shape == "cone") {
    const double r = f.number("radius", 0.5, 1e-6, 1e6), h = f.number("height", 1, 1e-6, 1e6);
    const int seg = f.integer("segments", 48, 3, kMaxSegments);
    afford(4.0 * seg);
    m = shape == "cylinder" ? make_cylinder(float(r), float(h), seg) : make_cone(float(r), float(h), seg);
  } else if (shape == "arrow") {
    const double len = f.number("length", 1, 1e-6, 1e6);
    const double shaft = f.number("shaft_radius", 0.03 * len, 1e-6, 1e6), head = f.number("head_radius", 0.08 * len, 1e-6, 1e6);
    const double head_len = f.number("head_length", 0.25 * len, 1e-6, len);
    if (head_len >= len) f.fail(*f.get("head_length"), f.name("head_length") + " must be shorter than the arrow's length (" + shown(len) + ")");
    if (head <= shaft)
      f.fail(f.has("head_radius") ? *f.get("head_radius") : *f.get("shaft_radius"),
             f.name("head_radius") + " (" + shown(head) + ") must be wider than shaft_radius (" + shown(shaft) + ")");
    const int seg = f.integer("segments", 32, 3, kMaxSegments);
    afford(8.0 * seg);
    m = make_arrow(float(len), float(shaft), float(head), float(head_len), seg);
  } else if (shape == "plane") {
    const double size = f.number("size", 2, 1e-6, 1e6);
    const int cells = f.integer("cells", 1, 1, 1448);  // 1448² cells: the primitive limit
    afford(2.0 * cells * cells);
    m = make_grid(float(size), cells);
  } else if (shape == "obj" || shape == "gltf" || shape == "model") {
    m = model_mesh(f, shape, sources, warnings, budget);
  } else {
    f.fail(sn, f.name("shape") + " must be one of \"cube\", \"axis_cube\", \"sphere\", \"torus\", \"cylinder\", \"cone\", \"arrow\", \"plane\", \"obj\", \"gltf\", \"model\", \"none\", got \"" + shape + "\"");
  }
  return std::make_shared<const Mesh>(std::move(m));
}

}  // namespace

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw SceneError("--set " + text + ": expected KEY=VALUE, e.g. canvas.samples=8");
  // Spaces round the = are the shell's way of writing it ('timeline.frames = 6'), not part of the key.
  const auto trim = [](std::string v) {
    const auto a = v.find_first_not_of(" \t"), b = v.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
  };
  const std::string key = trim(text.substr(0, eq)), value = trim(text.substr(eq + 1));
  if (key.empty() || value.empty()) throw SceneError("--set " + text + ": expected KEY=VALUE, e.g. canvas.samples=8");
  return {key, value, ""};
}

std::vector<fs::path> scene_files(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".toml" && !is_temporary_name(it->path().filename().native()) &&
        path_kind(it->path()) == PathKind::RegularFile)
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

Scene load_scene(const fs::path& file, const std::vector<Override>& overrides, const std::string& lang, std::vector<fs::path>* tried) {
  if (tried) *tried = {file};
  return parse_scene(read_text(file, "scene"), file, overrides, lang, tried);
}

namespace {

// A scene file read table by table (docs/reference/scenes.md has the format): one function a table,
// all through the one field reader (Fields), each taking the names the tables before it
// defined (panels, materials, tracks, objects). Members are the scene being filled, its file
// and its top-level table, and those names.
class SceneReader {
 public:
  SceneReader(Scene& scene, const toml::table& root, const fs::path& scene_file) : s(scene), file(scene_file), top(root, "", scene_file) {}
  void read() {
    top.expect("");
    if (const toml::table* t = top.table("figure")) read_figure(*t);
    if (const toml::table* t = top.table("canvas")) read_canvas(*t);
    if (const toml::table* t = top.table("timeline")) read_timeline(*t);
    if (const toml::table* t = top.table("layout")) read_layout(*t);
    read_panels();
    read_lights();
    read_materials();
    read_tracks();
    read_camera_motions();
    read_objects();
    add_grounds();
    if (const toml::table* t = top.table("marks")) read_marks(*t);
    for (const toml::table* t : top.tables("overlay")) read_overlay(*t);
    check_keys();
    read_stills();
    top.done();
  }

 private:
  struct PlotObject {
    int panel;
    std::string name, at;  // resolved once the objects are read
  };
  void read_figure(const toml::table& t);
  void read_canvas(const toml::table& t);
  void read_timeline(const toml::table& t);
  void read_layout(const toml::table& t);
  void read_panels();
  void read_panel(const toml::table& t);
  void read_plane(Fields& f, PlaneSpec& pl);
  void read_plot(Fields& f, Panel& p);
  void read_plot_axis(Fields& f, const std::string& axis, PlotAxis& a, bool timeline);
  void read_plot_series(Fields& f, Panel& p);
  void read_plot_lines(Fields& f, Panel& p);
  CameraSpec camera_of(const toml::table& t, const std::string& path, CameraSpec cam);
  int find_panel(Fields& f);
  void read_lights();
  void read_materials();
  void read_tracks();
  void read_gltf_track(Fields& f, const toml::node& file_node, Track& tr);
  void read_objects();
  std::string no_object_named(const std::string& name) const;
  void read_object(const toml::table& t);
  void check_shape_keys(Fields& f, const toml::table& t);
  void read_object_material(Fields& f, Object& o);
  void read_motion(Fields& f, Motion& m);
  void read_track_motion(Fields& f, Motion& m);
  void read_camera_motions();
  void add_grounds();
  std::string unused_object_name(const std::string& base) const;
  // A panel camera's table, read again for its track once the tracks are read.
  struct CameraMotion {
    int panel;
    const toml::table* table;
    std::string path;
  };
  std::vector<CameraMotion> camera_motions;
  void read_marks(const toml::table& t);
  void read_overlay(const toml::table& t);
  void read_overlay_text(Fields& f, Overlay& ov);
  void read_overlay_key(Fields& f, Overlay& ov);
  void read_overlay_names(Fields& f, Overlay& ov);
  void read_stills();
  void check_keys() const;
  void read_still(const toml::table& t, const std::string& path, int object);
  std::vector<int> moving_roots() const;

  // The composed still's tables, read once the objects they name are: [figure]'s, and each
  // [[object]]'s with the object's index.
  const toml::table* figure_still = nullptr;
  struct ObjectStill {
    const toml::table* table;
    int object;
    std::string path;  // "object.cube.still"
  };
  std::vector<ObjectStill> object_stills;

  Scene& s;
  const fs::path& file;
  Fields top;
  std::map<std::string, int> panel_index, track_index, object_index;
  std::vector<PlotObject> plot_objects, fit_objects;
  std::map<std::string, Material> materials;
  std::size_t triangles = 0;  // of every object so far, against kMaxSceneTriangles
  std::string look_at;        // "file:line:col" of canvas.look, for messages
  // The shading a material has unless it says: unlit in the flat look.
  Shading look_shading() const { return s.look == Scene::Look::Flat ? Shading::Unlit : Shading::Phong; }
};

// Each kind of mark takes its own keys (keys.h): another kind's key is an error, not silently
// unused.
void check_overlay_keys(Fields& f, const toml::table& t, std::string_view kind_name) {
  const auto has = [](const std::vector<std::string_view>& keys, std::string_view key) { return std::find(keys.begin(), keys.end(), key) != keys.end(); };
  const std::vector<std::string_view>* own = nullptr;
  for (const OverlayKeys& k : overlay_kind_keys())
    if (k.kind == kind_name) own = &k.keys;
  if (!own) return;  // the kind's own word was refused already
  for (auto&& [k, v] : t) {
    const std::string_view key = k.str();
    if (has(kOverlayCommonKeys, key) || has(*own, key)) continue;
    std::string owners;
    for (const OverlayKeys& other : overlay_kind_keys())
      if (has(other.keys, key)) owners += std::string(owners.empty() ? "" : ", ") + std::string(other.kind);
    if (!owners.empty())
      f.fail(v, f.name(key) + " belongs to " + owners + " overlays, not to " + (std::string("aeiou").find(kind_name[0]) != std::string::npos ? "an " : "a ") +
                    std::string(kind_name));
  }
}

// A mark's look: its length, colour (ink for text), width, opacity, dashes, dots, halo, offset.
void read_overlay_look(Fields& f, Overlay& ov) {
  ov.length = f.number("length", ov.length, 1e-6, 1e6);
  const bool words = ov.kind == OverlayKind::Text || ov.kind == OverlayKind::Label;
  ov.stroke.paint.color = f.color("color", words ? Vec3f{0.02f, 0.02f, 0.025f} : ov.stroke.paint.color);  // text: ink
  ov.stroke.width = float(f.number("width", ov.stroke.width, 0.1, 100));
  ov.stroke.paint.opacity = float(f.number("opacity", 1, 0, 1));
  ov.on_top = f.boolean("on_top", ov.on_top);
  if (const toml::node* n = f.get("dash")) {
    const auto* a = n->as_array();
    if (!a || a->size() != 2) f.fail(*n, f.name("dash") + " must be [on, off] in pixels");
    const auto v = f.numbers(*n, "dash", 2, 0.5, 1000);
    ov.stroke.dash = {float(v[0]), float(v[1])};
    ov.stroke.cap = Cap::Butt;
  }
  ov.dot = float(f.number("dot", ov.dot, 0.5, 200));
  ov.ring = float(f.number("ring", ov.ring, 0, 200));
  ov.halo = float(f.number("halo", ov.halo, 0, 20));
  ov.dots = f.boolean("dots", ov.dots);
  if (const toml::node* n = f.get("offset")) {
    const auto v = f.numbers(*n, "offset", 2, -1e4, 1e4);
    ov.offset = {float(v[0]), float(v[1])};
  }
  ov.leader = f.boolean("leader", ov.leader);
}

// [marks]: what the overlays do unless they say (a style's choice for every figure).
void SceneReader::read_marks(const toml::table& t) {
  Fields f(t, "marks", file);
  f.expect("marks");
  s.inside = f.choice("inside", s.inside, {{"as_hidden", Inside::AsHidden}, {"pierced", Inside::Pierced}});
  f.done();
}

// [figure]: what a gallery says of the scene.
void SceneReader::read_figure(const toml::table& t) {
  Fields f(t, "figure", file);
  f.expect("figure");
  s.figure.title = f.text("title", "");
  if (s.figure.title.empty()) f.fail_here("figure.title is required: the figure's name in a gallery");
  s.figure.summary = f.text("summary", "");
  s.figure.article = f.text("article", "");
  s.figure.poster = f.number("poster", s.figure.poster, 0, 1);
  figure_still = f.table("still");  // read with the objects it ghosts
  if (figure_still && figure_still->contains("at") && f.has("poster"))
    f.fail(*f.get("poster"), "figure.poster and figure.still.at both choose the still's moment: give one");
  s.figure.takeaway = f.text("takeaway", "");
  if (const toml::node* n = f.get("takeaway")) s.figure.takeaway_at = where(n->source(), file);
  f.done();
}

// [canvas]: size, background, samples, encoding.
void SceneReader::read_canvas(const toml::table& t) {
  Fields f(t, "canvas", file);
  f.expect("canvas");
  if (const toml::node* n = f.get("size")) {
    const auto v = f.numbers(*n, "size", 2, 1, FrameSettings::kMaxSize);
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1])) f.fail(*n, "canvas.size must be whole pixels");
    s.size_at = where(n->source(), file);
    s.width = int(v[0]), s.height = int(v[1]);
  }
  if (const toml::node* n = f.get("background"); n && n->value<std::string>() == "transparent") {
    s.transparent = true;
    f.read_as("background", KeyKind::Color);
  } else {
    s.background = f.color("background", s.background);
  }
  if (const toml::node* n = f.get("print")) {
    s.print_at = where(n->source(), file);
    const auto* w = n->as_string();
    if (!w) f.fail(*n, "canvas.print must be a width with its unit, e.g. \"80mm\", \"8cm\" or \"3.15in\", got " + type_name(*n));
    f.read_as("print", KeyKind::String);
    const std::optional<double> mm = length_mm(w->get());
    if (!mm) f.fail(*n, "canvas.print: \"" + w->get() + "\" is not a width with its unit, e.g. \"80mm\", \"8cm\" or \"3.15in\"");
    if (*mm > kMaxPrintMm) f.fail(*n, "canvas.print: \"" + w->get() + "\" is wider than a metre");
    s.print_width_mm = *mm;
  }
  s.print_dpi = f.number("dpi", 0, 10, 10000);
  s.shadows = f.boolean("shadows", false);
  if (s.print_dpi > 0 && s.print_width_mm == 0) f.fail(*f.get("dpi"), "canvas.dpi is the resolution canvas.print is printed at: give canvas.print too");
  if (const toml::node* n = f.get("samples")) {
    const auto* i = n->as_integer();
    if (!i) f.fail(*n, "canvas.samples must be a whole number, got " + type_name(*n));
    const std::int64_t v = i->get();  // compared whole: 4294967297 is not 1
    if (v != 1 && v != 4 && v != 8) f.fail(*n, "canvas.samples must be 1, 4 or 8, got " + std::to_string(v));
    s.samples = int(v);
  }
  s.encoding = f.choice("encoding", s.encoding, {{"srgb", Encoding::Srgb}, {"raw", Encoding::Raw}});
  s.look = f.choice("look", s.look, {{"technical", Scene::Look::Technical}, {"studio", Scene::Look::Studio}, {"flat", Scene::Look::Flat}});
  if (s.look != Scene::Look::Technical) look_at = where(f.get("look")->source(), file);
  f.done();
}

// [timeline]: frames or duration, and fps.
void SceneReader::read_timeline(const toml::table& t) {
  Fields f(t, "timeline", file);
  f.expect("timeline");
  s.fps = f.number("fps", s.fps, 1e-3, 1000);
  if (f.has("frames") && f.has("duration")) f.fail_here("timeline takes frames or duration, not both");
  s.frames = f.integer("frames", 1, 1, kMaxFrames);
  if (const toml::node* n = f.get("duration")) {
    const double d = f.number(*n, "duration", 1e-6, 1e6);
    const double frames = std::round(d * s.fps) + 1;  // both ends: 2 s at 30 fps is frames 0..60
    if (frames > kMaxFrames) f.fail(*n, "timeline.duration gives " + shown(frames) + " frames, more than " + std::to_string(kMaxFrames));
    s.frames = int(frames);
  }
  f.done();
}

// [layout]: the grid of panels and the caption under them.
void SceneReader::read_layout(const toml::table& t) {
  Fields f(t, "layout", file);
  f.expect("layout");
  s.rows = f.integer("rows", 1, 1, 16), s.cols = f.integer("cols", 1, 1, 16);
  s.caption = f.text("caption", "");
  if (const toml::node* n = f.get("caption")) s.caption_at = where(n->source(), file);
  f.done();
}

// [[panel]]: a 3D view each, with its camera, or a plot. None: one panel filling the canvas.
void SceneReader::read_panels() {
  for (const toml::table* t : top.tables("panel")) read_panel(*t);
  if (s.panels.empty()) s.panels.push_back({});
  if (int(s.panels.size()) > s.rows * s.cols)
    throw SceneError(where(top.tables("panel").back()->source(), file) + ": " + std::to_string(s.panels.size()) + " panels do not fit a layout of " + std::to_string(s.rows) + " x " +
                  std::to_string(s.cols) + " (set layout.rows and layout.cols)");
}

// One [[panel]]: a 3D view with its camera, a plot of objects' paths, or a 2D plane.
void SceneReader::read_panel(const toml::table& t) {
  Fields f(t, "panel[" + std::to_string(s.panels.size()) + "]", file);
  f.expect("panel");
  Panel p;
  p.name = f.string(f.require("name"), "name");
  if (panel_index.count(p.name)) f.fail(*f.get("name"), "a panel named \"" + p.name + "\" exists already");
  f.name_by("panel", p.name);  // named as --set reaches it: panel.view.camera, not panel[0].camera
  p.title = f.text("title", "");
  if (const toml::node* n = f.get("title")) p.title_at = where(n->source(), file);
  p.kind = f.choice("kind", PanelKind::View, {{"view", PanelKind::View}, {"plot", PanelKind::Plot}, {"plane", PanelKind::Plane}});
  p.key_corner = f.choice("key", Corner::TopLeft, {{"top-left", Corner::TopLeft}, {"top-right", Corner::TopRight}, {"bottom-left", Corner::BottomLeft}, {"bottom-right", Corner::BottomRight}});
  if (p.kind == PanelKind::Plot && f.has("key"))
    f.fail(*f.get("key"), f.name("key") + ": a plot's legend finds its own corner, clear of its curves; key places a view's or a plane's key");
  p.background = f.color("background", p.kind == PanelKind::Plot ? Vec3f{1, 1, 1} : p.background);  // a plot is on white
  const auto only_for = [&](PanelKind kind, std::initializer_list<const char*> keys, const char* what) {
    if (p.kind == kind) return;
    for (const char* k : keys)
      if (const toml::node* n = f.get(k)) f.fail(*n, f.name(k) + " belongs to a " + what);
  };
  only_for(PanelKind::Plot, {"quantity", "objects", "series", "lines", "x_scale", "y_scale", "x_range", "y_range", "x_ticks", "y_ticks"},
           "plot panel (kind = \"plot\")");
  only_for(PanelKind::Plane, {"range", "grid", "ticks", "axes", "unit_circle"}, "plane panel (kind = \"plane\")");
  if (p.kind == PanelKind::View)
    for (const char* k : {"x_label", "y_label"})
      if (const toml::node* n = f.get(k)) f.fail(*n, f.name(k) + " belongs to a plot or a plane panel");
  if (p.kind != PanelKind::View && f.has("camera"))
    f.fail(*f.get("camera"), f.name("camera") + ": only a view has a camera");
  if (p.kind == PanelKind::Plot) read_plot(f, p);
  if (p.kind == PanelKind::Plane) read_plane(f, p.plane);
  if (const toml::table* ct = f.table("camera")) p.camera = camera_of(*ct, f.path() + ".camera", p.camera);
  if (const toml::node* gn = f.get("ground")) {  // true, or { color, y }
    if (p.kind != PanelKind::View) f.fail(*gn, f.name("ground") + ": only a view has a ground");
    if (const auto* b = gn->as_boolean()) {
      p.ground = b->get();
    } else if (const auto* gt = gn->as_table()) {
      Fields g(*gt, f.path() + ".ground", file);
      g.expect("panel.ground");
      p.ground = true;
      p.ground_color = g.color("color", p.ground_color);
      if (g.has("y")) p.ground_y = g.number("y", 0, -1e9, 1e9);
      g.done();
    } else {
      f.fail(*gn, f.name("ground") + " must be true or a table { color, y }, got " + type_name(*gn));
    }
  }
  if (const toml::table* ct = f.table("still_camera")) {
    // The panel's camera with these keys changed, placed by hand: a fit frames the animation's
    // sweep, which is the camera's job; the still's is to show poses the animation never has.
    if (p.kind != PanelKind::View) f.fail(*f.get("still_camera"), f.name("still_camera") + ": only a view has a camera");
    for (const char* k : {"fit", "margin"})
      if (const toml::node* n = ct->get(k)) f.fail(*n, f.name("still_camera") + "." + k + ": the still's camera is placed by hand (eye or orbit, target, fov)");
    for (const char* k : {"track", "turn", "dolly", "interpolation", "convention", "arc", "easing"})
      if (const toml::node* n = ct->get(k)) f.fail(*n, f.name("still_camera") + "." + k + ": the still's camera stands where it is placed for its one moment; it does not move");
    CameraSpec still = p.camera;
    still.fit_scene = false, still.fit.clear();
    still.motion = {}, still.turn_angle = 0, still.dolly_from = still.dolly_to = 1;
    p.still_camera = camera_of(*ct, f.path() + ".still_camera", still);
  }
  f.done();
  panel_index[p.name] = int(s.panels.size());
  s.panels.push_back(p);
}

// A plot panel's keys: the objects whose quantity it draws along the timeline, series of given
// numbers, reference lines, and its axes (names, scales, ranges, ticks).
void SceneReader::read_plot(Fields& f, Panel& p) {
  const bool objects = f.has("objects");
  if (!objects && !f.has("series"))
    f.fail_here(f.path() + ".objects is required (the objects whose quantity is drawn), or series (given numbers)");
  if (objects) {
    p.quantity = f.choice("quantity", Quantity::AngularSpeed,
                          {{"angular_speed", Quantity::AngularSpeed}, {"angle_from_start", Quantity::AngleFromStart},
                           {"angle_to_end", Quantity::AngleToEnd}, {"deviation", Quantity::Deviation}, {"travelled", Quantity::Travelled}});
    const toml::node& on = f.require("objects");
    const auto* list = on.as_array();
    if (!list || list->empty()) f.fail(on, f.name("objects") + " must be an array of object names, at least one");
    for (const toml::node& e : *list) plot_objects.push_back({int(s.panels.size()), f.string(e, "objects"), where(e.source(), file)});
  } else if (const toml::node* n = f.get("quantity")) {
    f.fail(*n, f.name("quantity") + " is what each object's curve shows: it needs objects");
  }
  p.plot_x_label = f.text("x_label", "");
  p.plot_y_label = f.text("y_label", "");
  read_plot_axis(f, "x", p.plot_x, objects);
  read_plot_axis(f, "y", p.plot_y, false);
  if (objects && p.plot_y.scale == Scale::Log)
    f.fail(*f.get("y_scale"), f.name("y_scale") + " = \"log\" cannot show objects' curves, which start at 0; a log scale is for series of given numbers");
  read_plot_series(f, p);
  read_plot_lines(f, p);
}

// A number as a tick's default label: 0.33, 1e+06, with a true minus.
std::string tick_text(double v) {
  const std::string s = shown(v);
  return s[0] == '-' ? "\u2212" + s.substr(1) : s;
}
// A plot's dash: true (8 pixels on, 5 off), false (solid), or [on, off] pixels.
std::vector<float> dash_of(Fields& f, std::string_view key) {
  const toml::node* n = f.get(key);
  if (!n) return {};
  if (const auto* b = n->as_boolean()) return b->get() ? std::vector<float>{8, 5} : std::vector<float>{};
  const auto* a = n->as_array();
  if (!a || a->size() != 2)
    f.fail(*n, f.name(key) + " must be true, false or [on, off] in pixels, got " + (a ? "an array of " + std::to_string(a->size()) : type_name(*n)));
  const auto v = f.numbers(*n, key, 2, 0.5, 1000);
  return {float(v[0]), float(v[1])};
}

// A plot axis's scale (x_scale), range (x_range) and chosen ticks (x_ticks); `timeline`: x
// spans the timeline, [0, 1], unless a range is given.
void SceneReader::read_plot_axis(Fields& f, const std::string& axis, PlotAxis& a, bool timeline) {
  const std::string scale_key = axis + "_scale", range_key = axis + "_range", ticks_key = axis + "_ticks";
  a.scale = f.choice(scale_key, Scale::Linear, {{"linear", Scale::Linear}, {"log", Scale::Log}});
  const bool log = a.scale == Scale::Log;
  if (log && timeline)
    f.fail(*f.get(scale_key), f.name(scale_key) + " = \"log\" cannot show objects' curves, which start at t = 0; a log scale is for series of given numbers");
  if (const toml::node* n = f.get(range_key)) {
    const auto v = f.numbers(*n, range_key, 2, -kMaxPlotValue, kMaxPlotValue);
    if (!(v[1] > v[0])) f.fail(*n, f.name(range_key) + " must be [min, max] with max above min, got [" + shown(v[0]) + ", " + shown(v[1]) + "]");
    if (log && !(v[0] > 0)) f.fail(*n, f.name(range_key) + " must be positive with " + scale_key + " = \"log\", got [" + shown(v[0]) + ", " + shown(v[1]) + "]");
    a.range = std::array<double, 2>{v[0], v[1]};
  }
  const bool bounded = a.range || timeline;  // ticks must lie in the range, when there is one before the data
  const std::array<double, 2> span = a.range ? *a.range : std::array<double, 2>{0, 1};
  const toml::node* n = f.get(ticks_key);
  if (!n) return;
  const auto* list = n->as_array();
  const std::string form = axis + " or [" + axis + ", \"label\"]";
  if (!list || list->empty()) f.fail(*n, f.name(ticks_key) + " must be an array of ticks (" + form + "), at least one" + (list ? "" : ", got " + type_name(*n)));
  if (list->size() > kMaxPlotTicks) f.fail(*n, f.name(ticks_key) + " has " + std::to_string(list->size()) + " ticks; an axis takes at most " + std::to_string(kMaxPlotTicks));
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::node& e = *list->get(i);
    const std::string key = ticks_key + "[" + std::to_string(i) + "]";
    Tick t;
    std::string at = where(e.source(), file);
    if (const auto* pair = e.as_array()) {
      if (pair->size() != 2) f.fail(e, f.name(key) + " must be " + form + ", got an array of " + std::to_string(pair->size()));
      t.at = f.number(*pair->get(0), key, -kMaxPlotValue, kMaxPlotValue);
      t.label = f.text(*pair->get(1), key);
      at = where(pair->get(1)->source(), file);
      if (std::count(t.label.begin(), t.label.end(), '\n') >= std::ptrdiff_t(kMaxTickLines))
        f.fail(*pair->get(1), f.name(key) + ": a tick's label has at most " + std::to_string(kMaxTickLines) + " lines");
    } else if (e.is_number()) {
      t.at = f.number(e, key, -kMaxPlotValue, kMaxPlotValue);
      t.label = tick_text(t.at);
    } else {
      f.fail(e, f.name(key) + " must be " + form + ", got " + type_name(e));
    }
    if (log && !(t.at > 0)) f.fail(e, f.name(key) + " is at " + shown(t.at) + ", but " + scale_key + " = \"log\" shows positive numbers only");
    if (bounded && (t.at < span[0] || t.at > span[1]))
      f.fail(e, f.name(key) + " is at " + shown(t.at) + ", outside the axis's range [" + shown(span[0]) + ", " + shown(span[1]) + "]");
    a.ticks.push_back(std::move(t));
    a.ticks_at.push_back(at);
  }
}

// A plot's series = [{ label, points = [[x, y], ...], color, width, dash, marks, values, decimals }].
void SceneReader::read_plot_series(Fields& f, Panel& p) {
  const toml::node* n = f.get("series");
  if (!n) return;
  const std::string form = "{ label = \"...\", points = [[x, y], ...] }";
  const std::vector<const toml::table*> list = f.tables("series", form);
  if (list.empty()) f.fail(*n, f.name("series") + " must hold at least one series (" + form + ")");
  if (list.size() > kMaxPlotSeries) f.fail(*n, f.name("series") + " has " + std::to_string(list.size()) + " series; a plot takes at most " + std::to_string(kMaxPlotSeries));
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields sf(*list[i], f.path() + ".series[" + std::to_string(i) + "]", file);
    sf.expect("panel.series");
    DataSeries d;
    d.label = sf.text("label", "");
    if (const toml::node* ln = sf.get("label")) d.label_at = where(ln->source(), file);
    const toml::node& pn = sf.require("points");
    const auto* points = pn.as_array();
    if (!points) sf.fail(pn, sf.name("points") + " must be an array of points [x, y], got " + type_name(pn));
    if (points->empty()) sf.fail(pn, sf.name("points") + " must hold at least one point [x, y]");
    if (points->size() > kMaxPlotPoints)
      sf.fail(pn, sf.name("points") + " has " + std::to_string(points->size()) + " points; a series takes at most " + std::to_string(kMaxPlotPoints));
    for (std::size_t j = 0; j < points->size(); ++j) {
      const toml::node& pt = *points->get(j);
      const std::string key = "points[" + std::to_string(j) + "]";
      const auto v = sf.numbers(pt, key, 2, -kMaxPlotValue, kMaxPlotValue);
      for (int k = 0; k < 2; ++k)
        if ((k == 0 ? p.plot_x : p.plot_y).scale == Scale::Log && !(v[std::size_t(k)] > 0))
          sf.fail(pt, sf.name(key) + " has " + (k == 0 ? "x = " : "y = ") + shown(v[std::size_t(k)]) + ", but " + (k == 0 ? "x" : "y") +
                          "_scale = \"log\" shows positive numbers only");
      d.points.push_back({v[0], v[1]});
    }
    if (sf.has("color")) d.color = sf.color("color", {});
    d.width = float(sf.number("width", d.width, 0.1, 100));
    d.dash = dash_of(sf, "dash");
    d.marks = sf.boolean("marks", false);
    d.values = sf.boolean("values", false);
    std::size_t written = d.values ? d.points.size() : 0;
    for (const DataSeries& before : p.data) written += before.values ? before.points.size() : 0;
    if (written > kMaxPlotValues)
      sf.fail(*sf.get("values"), sf.name("values") + " would write " + std::to_string(written) + " values in the plot; it writes at most " +
                                     std::to_string(kMaxPlotValues) + " (more would print over each other)");
    if (const toml::node* dn = sf.get("decimals")) {
      d.decimals = sf.integer(*dn, "decimals", 0, 12);
      if (!d.values) sf.fail(*dn, sf.name("decimals") + " is how the values are written: it needs values = true");
    }
    sf.done();
    p.data.push_back(std::move(d));
  }
}

// A plot's lines = [{ y = 0.33, label = "goal", color, width, dash }] (or x = ... for a vertical one).
void SceneReader::read_plot_lines(Fields& f, Panel& p) {
  const toml::node* n = f.get("lines");
  if (!n) return;
  const std::string form = "{ y = ..., label = \"...\" } or { x = ... }";
  const std::vector<const toml::table*> list = f.tables("lines", form);
  if (list.empty()) f.fail(*n, f.name("lines") + " must hold at least one line (" + form + ")");
  if (list.size() > kMaxPlotLines) f.fail(*n, f.name("lines") + " has " + std::to_string(list.size()) + " lines; a plot takes at most " + std::to_string(kMaxPlotLines));
  for (std::size_t i = 0; i < list.size(); ++i) {
    Fields lf(*list[i], f.path() + ".lines[" + std::to_string(i) + "]", file);
    lf.expect("panel.lines");
    if (lf.has("x") == lf.has("y")) lf.fail_here(lf.path() + " needs exactly one of x = ... (a vertical line) or y = ... (a horizontal one)");
    PlotLine line;
    line.line.vertical = lf.has("x");
    const std::string key = line.line.vertical ? "x" : "y";
    const PlotAxis& axis = line.line.vertical ? p.plot_x : p.plot_y;
    const toml::node& vn = lf.require(key);
    line.line.at = lf.number(vn, key, -kMaxPlotValue, kMaxPlotValue);
    if (axis.scale == Scale::Log && !(line.line.at > 0))
      lf.fail(vn, lf.name(key) + " is " + shown(line.line.at) + ", but " + key + "_scale = \"log\" shows positive numbers only");
    const bool timeline = line.line.vertical && f.has("objects");  // objects' x is t, from 0 to 1 unless a range says
    const std::array<double, 2> span = axis.range ? *axis.range : std::array<double, 2>{0, 1};
    if ((axis.range || timeline) && (line.line.at < span[0] || line.line.at > span[1]))
      lf.fail(vn, lf.name(key) + " is " + shown(line.line.at) + ", outside the axis's range [" + shown(span[0]) + ", " + shown(span[1]) + "]");
    line.line.label = lf.text("label", "");
    if (const toml::node* ln = lf.get("label")) line.label_at = where(ln->source(), file);
    line.line.stroke = solid_stroke(float(lf.number("width", 2, 0.1, 100)), lf.color("color", {0.3f, 0.3f, 0.32f}));
    line.line.stroke.dash = dash_of(lf, "dash");
    if (!line.line.stroke.dash.empty()) line.line.stroke.cap = Cap::Butt;
    lf.done();
    p.lines.push_back(std::move(line));
  }
}

// A plane panel's keys: its range, grid (a round step unless given), labels and marks.
void SceneReader::read_plane(Fields& f, PlaneSpec& pl) {
  if (const toml::node* n = f.get("range")) {
    const auto v = f.numbers(*n, "range", 4, -1e6, 1e6);
    if (!(v[1] > v[0]) || !(v[3] > v[2])) f.fail(*n, f.name("range") + " must be [x_min, x_max, y_min, y_max] with each max above its min");
    if (v[1] - v[0] < 1e-6 || v[3] - v[2] < 1e-6) f.fail(*n, f.name("range") + " must span at least 1e-6 on each axis");
    pl.x0 = v[0], pl.x1 = v[1], pl.y0 = v[2], pl.y1 = v[3];
  }
  const double span = std::max(pl.x1 - pl.x0, pl.y1 - pl.y0);
  if (const toml::node* n = f.get("grid")) {
    pl.grid = f.number(*n, "grid", 0, 1e6);
    if (pl.grid > 0 && span / pl.grid > 200)
      f.fail(*n, f.name("grid") + " of " + shown(pl.grid) + " draws more than 200 lines across the range; make it larger (or 0 for none)");
  } else {  // a round step, 1, 2 or 5 times a power of ten, for 5 to 10 lines across
    const double raw = span / 10, mag = std::pow(10.0, std::floor(std::log10(raw)));
    pl.grid = mag * (raw <= mag ? 1 : raw <= 2 * mag ? 2 : raw <= 5 * mag ? 5 : 10);
  }
  pl.x_label = f.text("x_label", pl.x_label);
  pl.y_label = f.text("y_label", pl.y_label);
  pl.unit_circle = f.boolean("unit_circle", pl.unit_circle);
  pl.ticks = f.boolean("ticks", pl.ticks);
  pl.axes = f.boolean("axes", pl.axes);
}

// [panel.camera]: a perspective or orthographic camera, placed by eye or by orbit.
CameraSpec SceneReader::camera_of(const toml::table& t, const std::string& path, CameraSpec cam) {
  Fields c(t, path, file);
  c.expect("camera");
  if (const toml::node* gn = c.get("gltf")) {  // a camera a glTF file's node carries, placed by it
    for (const char* k : {"projection", "eye", "orbit", "target", "up", "fit", "margin", "track", "turn", "dolly", "interpolation", "convention", "arc", "easing"})
      if (const toml::node* kn = c.get(k)) c.fail(*kn, c.name(k) + ": the glTF camera is placed by its file; give fov, near or far to change it");
    const fs::path model = c.path_named(*gn, "gltf");
    s.sources.push_back(model);
    const toml::node& nn = c.require("node");
    GltfPick pick;
    if (nn.is_integer()) pick.index = c.integer(nn, "node", 0, 1000000);
    else pick.name = c.string(nn, "node");
    try {
      const GltfCamera g = load_gltf_camera(model, pick);
      cam.orthographic = g.orthographic, cam.eye = g.eye, cam.target = g.target, cam.up = g.up;
      cam.fov = g.yfov, cam.half_height = g.half_height, cam.near = g.near;
      if (g.far_given) cam.far = g.far;
      cam.depth_given = true;
    } catch (const MeshError& e) {
      c.fail(*gn, c.name("gltf") + ": " + e.what());
    }
    cam.fov = radians(c.number("fov", degrees(cam.fov), 1, 179));
    cam.near = c.number("near", cam.near, 1e-6, 1e6);
    cam.far = c.number("far", cam.far, 1e-6, 1e9);
    c.done();
    return cam;
  }
  if (const toml::node* nn = c.get("node")) c.fail(*nn, c.name("node") + " picks a glTF file's camera: it needs gltf = \"FILE\"");
  cam.orthographic = c.choice("projection", false, {{"perspective", false}, {"orthographic", true}});
  cam.target = c.vec3("target", cam.target);
  if (const toml::node* on = c.get("orbit")) {  // [distance, azimuth°, elevation°] around the target
    if (c.has("eye")) c.fail(*on, c.name("orbit") + " and eye both place the camera: give one");
    const auto v = c.numbers(*on, "orbit", 3, -1e6, 1e6);
    if (v[0] <= 0) c.fail(*on, c.name("orbit") + " distance must be positive, got " + shown(v[0]));
    const double az = radians(std::fmod(v[1], 360.0)), el = radians(std::fmod(v[2], 360.0));  // exactly reduced first
    cam.eye = cam.target + Vec3d{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)} * v[0];
  } else {
    cam.eye = c.vec3("eye", cam.eye);
  }
  cam.up = c.direction("up", cam.up);
  cam.fov = radians(c.number("fov", degrees(cam.fov), 1, 179));
  cam.half_height = c.number("half_height", cam.half_height, 1e-6, 1e6);
  cam.near = c.number("near", cam.near, 1e-6, 1e6);
  cam.far = c.number("far", cam.far, 1e-6, 1e9);
  cam.depth_given = c.has("near") || c.has("far");
  if (const toml::node* n = c.get("fit")) {  // true: every object of the panel; a name or names: those (resolved with the objects)
    if (const auto* b = n->as_boolean()) {
      cam.fit_scene = b->get();
    } else if (n->is_string()) {
      fit_objects.push_back({int(s.panels.size()), c.string(*n, "fit"), where(n->source(), file)});
    } else if (const auto* list = n->as_array(); list && !list->empty()) {
      for (const toml::node& e : *list) fit_objects.push_back({int(s.panels.size()), c.string(e, "fit"), where(e.source(), file)});
    } else if (list) {
      c.fail(*n, c.name("fit") + " names no object: give true (every object of the panel), a name, or names");
    } else {
      c.fail(*n, c.name("fit") + " must be true (every object of the panel), an object's name or an array of names, got " + type_name(*n));
    }
  }
  if (const toml::node* n = c.get("margin")) {
    if (!cam.fit_scene && (!c.has("fit") || c.get("fit")->is_boolean()))
      c.fail(*n, c.name("margin") + " is the room camera.fit leaves round what it frames: it needs fit");
    cam.margin = c.number("margin", cam.margin, 0, 10);
  }
  // The camera's move: its track is read once the tracks are (read_camera_motions).
  if (c.has("track")) {
    camera_motions.push_back({int(s.panels.size()), &t, path});
    for (const char* k : {"track", "interpolation", "convention", "arc", "easing"}) c.get(k);
  } else {
    for (const char* k : {"interpolation", "convention", "arc"})
      if (const toml::node* n = c.get(k)) c.fail(*n, c.name(k) + " needs a track to act on (camera.track)");
    if (const toml::node* n = c.get("easing"); n && !c.has("turn") && !c.has("dolly"))
      c.fail(*n, c.name("easing") + " eases a camera's move: it needs camera.track, turn or dolly");
    cam.motion.easing = c.choice("easing", Easing::Linear, {{"linear", Easing::Linear}, {"in", Easing::EaseIn}, {"out", Easing::EaseOut}, {"in-out", Easing::EaseInOut}});
  }
  if (const toml::table* tt = c.table("turn")) {
    Fields tf(*tt, c.path() + ".turn", file);
    tf.expect("camera.turn");
    const toml::node& an = tf.require("axis");
    const Vec3d axis = tf.direction("axis", {0, 1, 0});
    if (!(length(axis) > 0)) tf.fail(an, tf.name("axis") + " must not be zero");
    cam.turn_axis = normalize(axis);
    cam.turn_angle = radians(tf.number(tf.require("angle"), "angle", -1e6, 1e6));
    tf.done();
  }
  if (const toml::node* n = c.get("dolly")) {  // [at t = 0, at t = 1]: the distance to the target, times these
    const auto v = c.numbers(*n, "dolly", 2, 1e-3, 1e3);
    cam.dolly_from = v[0], cam.dolly_to = v[1];
  }
  if (cam.far <= cam.near) c.fail_here(c.path() + ".far must be beyond near");
  // The camera is built in float: nearer than 1e-6, the direction rounds to nothing.
  if (length(cam.target - cam.eye) < 1e-6)
    c.fail_here(c.path() + ": the eye is at the target (less than 1e-6 apart), so there is no view direction");
  if (length(cross(normalize(cam.target - cam.eye), normalize(cam.up))) < 1e-6)
    c.fail_here(c.path() + ": up is parallel to the view direction");
  c.done();
  return cam;
}

// An object's or a mark's panel, by name (default the first); a plot panel takes neither.
int SceneReader::find_panel(Fields& f) {
  const toml::node* n = f.get("panel");
  if (!n) return 0;
  const std::string name = f.string(*n, "panel");
  const auto it = panel_index.find(name);
  if (it == panel_index.end()) f.fail(*n, f.name("panel") + ": no panel is named \"" + name + "\"");
  if (s.panels[std::size_t(it->second)].plot()) f.fail(*n, f.name("panel") + ": \"" + name + "\" is a plot panel; objects and marks go in a view or a plane");
  return it->second;
}

// [[light]]: directional or point lights; none gives one directional light.
void SceneReader::read_lights() {
  for (const toml::table* t : top.tables("light")) {
    Fields f(*t, "light[" + std::to_string(s.lights.size()) + "]", file);
    f.expect("light");
    Light l;
    l.kind = f.choice("kind", Light::Kind::Directional, {{"directional", Light::Kind::Directional}, {"point", Light::Kind::Point}});
    l.follows_camera = f.choice("follow", false, {{"world", false}, {"camera", true}});
    const bool directional = l.kind == Light::Kind::Directional;
    if (const toml::node* n = f.get(directional ? "position" : "direction"))
      f.fail(*n, f.name(directional ? "position" : "direction") + (directional ? " places a point light (kind = \"point\"); a directional light has a direction"
                                                                                : " aims a directional light; a point light (kind = \"point\") has a position"));
    const Vec3d v = directional ? normalize(f.direction("direction", {0.4, 0.8, 0.6})) : f.vec3("position", {2, 3, 4});
    l.vector = {float(v.x), float(v.y), float(v.z)};
    l.color = f.color("color", l.color);
    l.shadow = f.boolean("shadow", s.shadows);
    f.done();
    s.lights.push_back(l);
  }
  if (s.look == Scene::Look::Studio) {  // a key light high on the left, a fill low on the right, a rim from behind: all round the camera
    if (!s.lights.empty())
      throw SceneError(look_at + ": canvas.look = \"studio\" brings its own lights, and the scene gives [[light]] too: give one (look = \"technical\" keeps the scene's lights)");
    const auto light = [](Vec3f towards, float strength, Vec3f tint) {
      Light l;
      l.follows_camera = true;
      l.vector = normalize(towards), l.color = tint * strength;
      return l;
    };
    s.lights = {light({-0.55f, 0.7f, 0.55f}, 0.85f, {1.0f, 0.97f, 0.92f}), light({0.75f, 0.1f, 0.65f}, 0.35f, {0.9f, 0.95f, 1.0f}),
                light({0.15f, 0.5f, -0.85f}, 0.45f, {1, 1, 1})};
    s.lights[0].shadow = s.shadows;  // the key casts them; a fill's and a rim's would muddy them
  }
  if (s.lights.empty()) {
    s.lights.push_back({});
    s.lights.back().shadow = s.shadows;
  }

}

// [material]: named materials objects refer to.
void SceneReader::read_materials() {
  if (const toml::table* t = top.table("material"))
    for (auto&& [k, v] : *t) {
      if (!v.is_table()) throw SceneError(where(v.source(), file) + ": material." + std::string(k.str()) + " must be a table, got " + type_name(v));
      Fields f(*v.as_table(), "material." + std::string(k.str()), file);
      materials[std::string(k.str())] = material_of(f, look_shading());
    }
}

// [[track]]: keyed orientations, each key later than the one before.
// A track from a glTF file: the rotation channel of `node` in `animation` (each a name or an
// index), its keys at t = time / its last time, so kaiten's other interpolations run
// through the same keys beside the file's own sampler.
void SceneReader::read_gltf_track(Fields& f, const toml::node& file_node, Track& tr) {
  const fs::path path = f.path_named(file_node, "gltf");
  s.sources.push_back(path);
  const auto pick = [&](const char* key) {
    const toml::node& n = f.require(key);
    GltfPick p;
    if (n.is_integer()) p.index = f.integer(n, key, 0, 1000000);
    else if (n.is_string()) p.name = f.string(n, key);
    else f.fail(n, f.name(key) + " must be a name or an index (from 0), got " + type_name(n));
    return p;
  };
  const GltfPick animation = pick("animation"), node = pick("node");
  GltfMotion motion;
  try {
    motion = load_gltf_motion(path, animation, node);
  } catch (const MeshError& e) {
    f.fail(file_node, f.name("gltf") + ": " + e.what());
  }
  if (motion.scale)  // sizes kaiten draws, as an object's scale takes them
    for (std::size_t k = 0; k < motion.scale->values.size(); ++k)
      for (const double v : {motion.scale->values[k].x, motion.scale->values[k].y, motion.scale->values[k].z})
        if (!(v >= 1e-6 && v <= 1e6))
          f.fail(file_node, f.name("gltf") + ": " + path.string() + ": " + motion.animation + "'s scale of " + motion.node + " at key " + std::to_string(k) + " is " +
                            shown(v) + ", where kaiten draws scales from 1e-6 to 1e6");
  if (motion.translation)  // places kaiten draws, as an object's position takes them
    for (std::size_t k = 0; k < motion.translation->values.size(); ++k)
      for (const Vec3d& v : {motion.translation->values[k], motion.translation->in_tangents.empty() ? Vec3d{} : motion.translation->in_tangents[k],
                             motion.translation->out_tangents.empty() ? Vec3d{} : motion.translation->out_tangents[k]})
        for (const double x : {v.x, v.y, v.z})
          if (!(std::abs(x) <= 1e9))
            f.fail(file_node, f.name("gltf") + ": " + path.string() + ": " + motion.animation + "'s translation of " + motion.node + " at key " + std::to_string(k) +
                                  " reaches " + shown(x) + ", where kaiten draws places within 1e9");
  if (motion.rotation)
    for (std::size_t k = 0; k < motion.rotation->in_tangents.size(); ++k)
      for (const Quatd& q : {motion.rotation->in_tangents[k], motion.rotation->out_tangents[k]})
        if (!(std::abs(q.w) <= 1e6 && std::abs(q.x) <= 1e6 && std::abs(q.y) <= 1e6 && std::abs(q.z) <= 1e6))
          f.fail(file_node, f.name("gltf") + ": " + path.string() + ": " + motion.animation + "'s rotation of " + motion.node + " at key " + std::to_string(k) +
                                " has a tangent past 1e6, which turns no rotation kaiten can draw");
  if (motion.rotation) {
    for (std::size_t k = 0; k < motion.rotation->times.size(); ++k) {
      Key key;
      key.t = motion.end > 0 ? motion.rotation->times[k] / motion.end : 0;
      key.rotation = motion.rotation->values[k];
      tr.keys.push_back(key);
    }
  } else {
    Key key;  // moved or sized only: turned as the node rests
    key.rotation = motion.rest_rotation;
    tr.keys.push_back(key);
  }
  tr.file = std::make_shared<const GltfMotion>(std::move(motion));
}

void SceneReader::read_tracks() {
  for (const toml::table* t : top.tables("track")) {
    Fields f(*t, "track[" + std::to_string(s.tracks.size()) + "]", file);
    f.expect("track");
    Track tr;
    tr.name = f.string(f.require("name"), "name");
    if (track_index.count(tr.name)) f.fail(*f.get("name"), "a track named \"" + tr.name + "\" exists already");
    if (const toml::node* gn = f.get("gltf")) {  // keys from a glTF animation's rotation channel
      if (f.has("keys")) f.fail(*f.get("keys"), f.name("keys") + ": a track takes keys or a gltf animation's, not both");
      read_gltf_track(f, *gn, tr);
      f.done();
      track_index[tr.name] = int(s.tracks.size());
      s.tracks.push_back(std::move(tr));
      continue;
    }
    for (const char* k : {"animation", "node"})
      if (const toml::node* an = f.get(k)) f.fail(*an, f.name(k) + " picks from a glTF file's animations: it needs gltf = \"FILE\"");
    const auto keys = f.tables("keys");
    if (keys.empty()) f.fail_here(f.path() + ".keys is required: at least one key (or gltf = \"FILE\", an animation and a node)");
    for (const toml::table* kt : keys) {
      Fields kf(*kt, "track " + tr.name + ".keys[" + std::to_string(tr.keys.size()) + "]", file);
      kf.expect("track.key");
      Key k;
      k.t = kf.number(kf.require("t"), "t", 0, 1);
      if (!tr.keys.empty() && k.t <= tr.keys.back().t)
        kf.fail(*kf.get("t"), kf.name("t") + " must be later than the key before (" + shown(tr.keys.back().t) + "), got " + shown(k.t));
      k.rotation = rotation_of(kf, &k.euler, &k.convention);
      kf.done();
      tr.keys.push_back(k);
    }
    f.done();
    track_index[tr.name] = int(s.tracks.size());
    s.tracks.push_back(std::move(tr));
  }
}

void SceneReader::read_objects() {
  for (const toml::table* t : top.tables("object")) read_object(*t);
  for (const PlotObject& po : plot_objects) {
    const auto it = object_index.find(po.name);
    if (it == object_index.end()) throw SceneError(po.at + ": panel " + s.panels[std::size_t(po.panel)].name + ": " + no_object_named(po.name));
    s.panels[std::size_t(po.panel)].series.push_back(it->second);
  }
  for (const PlotObject& fo : fit_objects) {
    const auto it = object_index.find(fo.name);
    if (it == object_index.end()) throw SceneError(fo.at + ": panel " + s.panels[std::size_t(fo.panel)].name + ": camera.fit: " + no_object_named(fo.name));
    if (const Object& o = s.objects[std::size_t(it->second)]; o.panel != fo.panel)
      throw SceneError(fo.at + ": panel " + s.panels[std::size_t(fo.panel)].name + ": camera.fit: " + o.name + " is drawn in panel " +
                       s.panels[std::size_t(o.panel)].name + ", not this one");
    s.panels[std::size_t(fo.panel)].camera.fit.push_back(it->second);
  }
}

// "no object is named "x" (the objects: a, b, c)": the names there are, so a typo shows.
std::string SceneReader::no_object_named(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < s.objects.size() && i < 12; ++i) names += (i ? ", " : "") + s.objects[i].name;
  if (s.objects.size() > 12) names += " and " + std::to_string(s.objects.size() - 12) + " more";
  return "no object is named \"" + name + "\"" + (names.empty() ? " (the scene has no objects)" : " (the objects: " + names + ")");
}

// One [[object]]: its shape or mesh, panel, placement, material, parent and motion.
void SceneReader::read_object(const toml::table& t) {
  Fields f(t, "object[" + std::to_string(s.objects.size()) + "]", file);
  f.expect("object");
  Object o;
  o.name = f.string(f.require("name"), "name");
  if (object_index.count(o.name)) f.fail(*f.get("name"), "an object named \"" + o.name + "\" exists already");
  f.name_by("object", o.name);
  check_shape_keys(f, t);
  o.panel = find_panel(f);
  const bool plane = s.panels[std::size_t(o.panel)].kind == PanelKind::Plane;
  if (const toml::node* n = f.get("shape"); n && n->is_string() && n->as_string()->get() == "none") {
    // A frame only: it carries children and overlays and draws nothing.
  } else if (plane) {
    f.fail(f.require("shape"), f.name("shape") + ": panel " + s.panels[std::size_t(o.panel)].name +
                                   " is a plane, which draws no meshes; give its objects shape = \"none\" and draw them with overlays");
  } else if (n && n->is_string() && n->as_string()->get() == "axis_cube") {
    o.mesh = std::make_shared<const Mesh>(make_axis_cube(float(f.number("size", 1, 1e-6, 1e6)) / 2));
    o.texture = axis_cube_colors();
    o.axis_cube = true;
  } else {
    o.mesh = mesh_of(f, s.sources, s.model_warnings, kMaxSceneTriangles - triangles);
  }
  // The closed shapes a line cannot pass through unseen (docs/reference/scenes.md, marks.inside); a
  // plane is open, and an OBJ file may be.
  if (const toml::node* n = f.get("shape"); n && n->is_string()) o.solid = o.mesh && n->as_string()->get() != "plane" && n->as_string()->get() != "obj" && n->as_string()->get() != "gltf" && n->as_string()->get() != "model";
  if (o.mesh) triangles += o.mesh->triangle_count();
  if (triangles > kMaxSceneTriangles)
    f.fail_here("the scene's objects have " + std::to_string(triangles) + " triangles so far, more than kaiten renders (" +
                std::to_string(kMaxSceneTriangles) + ")");
  o.label = f.text("label", "");
  o.position = f.vec3("position", o.position);
  if (const toml::node* n = f.get("scale")) {
    if (n->is_array()) {
      const auto v = f.numbers(*n, "scale", 3, 1e-6, 1e6);
      o.scale = {v[0], v[1], v[2]};
    } else {
      const double v = f.number(*n, "scale", 1e-6, 1e6);
      o.scale = {v, v, v};
    }
  }
  read_object_material(f, o);
  o.material.texture = o.texture.get();
  o.cull = f.choice("cull", o.cull, {{"back", Cull::Back}, {"front", Cull::Front}, {"none", Cull::None}});
  if (const toml::node* n = f.get("parent")) {
    const std::string parent = f.string(*n, "parent");
    if (parent == o.name) f.fail(*n, f.name("parent") + ": an object cannot be its own parent");
    const auto it = object_index.find(parent);
    if (it == object_index.end())
      f.fail(*n, f.name("parent") + ": no earlier object is named \"" + parent + "\" (a parent comes before its children, so there are no cycles)");
    o.parent = it->second;
  }
  read_motion(f, o.motion);
  if (const toml::table* still = f.table("still")) object_stills.push_back({still, int(s.objects.size()), f.name("still")});  // read with the overlays
  f.done();
  object_index[o.name] = int(s.objects.size());
  s.objects.push_back(std::move(o));
}

// Each shape takes its own keys: another shape's key is an error, not silently unused.
void SceneReader::check_shape_keys(Fields& f, const toml::table& t) {
  const toml::node* sn = f.get("shape");
  if (!sn || !sn->is_string()) return;
  static const std::map<std::string, std::set<std::string>> kKeys = {
      {"cube", {"size"}}, {"axis_cube", {"size"}}, {"sphere", {"radius", "segments"}}, {"torus", {"radius", "tube", "segments"}},
      {"cylinder", {"radius", "height", "segments"}}, {"cone", {"radius", "height", "segments"}},
      {"arrow", {"length", "shaft_radius", "head_radius", "head_length", "segments"}}, {"plane", {"size", "cells"}},
      {"obj", {"file", "center", "size"}}, {"gltf", {"file", "center", "size"}}, {"model", {"file", "center", "size"}}, {"none", {}},
  };
  static const std::set<std::string> kShapeKeys = {"file", "center", "size", "radius", "tube", "height", "segments", "length", "shaft_radius",
                                                   "head_radius", "head_length", "cells"};
  const std::string shape = sn->as_string()->get();
  if (const auto it = kKeys.find(shape); it != kKeys.end())
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if ((kShapeKeys.count(key) && !it->second.count(key)) || (shape == "none" && (key == "material" || key == "cull")))
        f.fail(v, f.name(key) + (shape == "none" ? " means nothing for shape \"none\", which draws nothing"
                                                  : " is not a key of shape \"" + shape + "\""));
    }
}

// An object's material: a [material] name, a table of its own, or (for the axis cube) the
// labels' own colours.
void SceneReader::read_object_material(Fields& f, Object& o) {
o.material.shading = look_shading();
if (const toml::node* n = f.get("material")) {
  if (const auto* name = n->as_string()) {
    const auto it = materials.find(name->get());
    if (it == materials.end()) f.fail(*n, f.name("material") + ": no material is named \"" + name->get() + "\"");
    o.material = it->second;
  } else if (const auto* mt = n->as_table()) {
    Fields mf(*mt, f.path() + ".material", file);
    o.material = material_of(mf, look_shading());
  } else {
    f.fail(*n, f.name("material") + " must be a material's name or a table, got " + type_name(*n));
  }
} else if (o.texture) {
  o.material.base_color = {1, 1, 1};  // the labels' own colours, and a highlight that leaves them legible
  o.material.specular = 0.12f;
} else if (const toml::node* sn = f.get("shape");
           sn && (sn->value_or(std::string()) == "gltf" || sn->value_or(std::string()) == "obj" || sn->value_or(std::string()) == "model") && o.mesh && !o.mesh->colors.empty()) {
  o.material.vertex_colors = true, o.material.base_color = {1, 1, 1};  // the file's own colours, where the scene names no material
}
}

// How an object turns: a fixed rotation, or a track with its interpolation, arc and easing.
// A name no object has: `base`, else "base 2", "base 3", ...
std::string SceneReader::unused_object_name(const std::string& base) const {
  std::string name = base;
  for (int k = 2; object_index.count(name); ++k) name = base + " " + std::to_string(k);
  return name;
}

// Each panel's ground: a square twelve times as wide as the sphere its objects sweep, centred
// under it, at their lowest point over the timeline (or at the y given), facing up.
void SceneReader::add_grounds() {
  for (std::size_t p = 0; p < s.panels.size(); ++p) {
    if (!s.panels[p].ground) continue;
    const std::optional<Sphere> sphere = swept_sphere(s, panel_objects(s, p));
    const Sphere where = sphere ? *sphere : Sphere{{0, 0, 0}, 1};
    Object g;
    g.name = unused_object_name("ground" + (s.panels[p].name.empty() ? std::string() : " " + s.panels[p].name));
    g.panel = int(p), g.ground = true;
    g.mesh = std::make_shared<Mesh>(make_grid(float(12 * where.radius), 1));
    g.position = {where.center.x, s.panels[p].ground_y ? *s.panels[p].ground_y : sphere ? lowest_point(s, panel_objects(s, p)) : 0.0, where.center.z};
    g.material.base_color = s.panels[p].ground_color, g.material.shading = Shading::Phong;
    g.material.specular = 0, g.material.ambient = 0.35f, g.material.diffuse = 0.65f;
    g.cull = Cull::None;
    object_index[g.name] = int(s.objects.size());
    s.objects.push_back(std::move(g));
  }
}

// The cameras' tracks, by name, once the tracks are read.
void SceneReader::read_camera_motions() {
  for (const CameraMotion& cm : camera_motions) {
    Fields f(*cm.table, cm.path, file);
    f.expect("camera");
    Panel& p = s.panels[std::size_t(cm.panel)];
    read_track_motion(f, p.camera.motion);  // a glTF animation's track: its rotation turns the rig (a rig is not moved or sized)
    if (const toml::node* n = f.get("convention"); n && p.camera.motion.interpolation != Interpolation::Euler)
      f.fail(*n, f.name("convention") + " names the Euler angles interpolation = \"euler\" runs through; this camera's track is interpolated otherwise");
  }
}

void SceneReader::read_motion(Fields& f, Motion& m) {
if (const toml::table* rt = f.table("rotation")) {
  if (f.has("track")) f.fail_here(f.path() + " takes a track or a fixed rotation, not both");
  Fields rf(*rt, f.path() + ".rotation", file);
  rf.expect("rotation");
  m.fixed = rotation_of(rf);
  rf.done();
}
read_track_motion(f, m);
}

// A motion's track and how it is followed (interpolation, convention, arc, easing): an
// object's, or a camera's.
void SceneReader::read_track_motion(Fields& f, Motion& m) {
if (const toml::node* n = f.get("track")) {
  const std::string name = f.string(*n, "track");
  const auto it = track_index.find(name);
  if (it == track_index.end()) f.fail(*n, f.name("track") + ": no track is named \"" + name + "\"");
  m.track = it->second;
  const bool from_file = s.tracks[std::size_t(m.track)].file != nullptr;  // a glTF animation's: its own sampler unless the scene says
  m.interpolation = f.choice("interpolation", from_file ? Interpolation::File : Interpolation::Slerp,
                             {{"slerp", Interpolation::Slerp}, {"nlerp", Interpolation::Nlerp}, {"squad", Interpolation::Squad},
                              {"euler", Interpolation::Euler}, {"file", Interpolation::File}});
  if (m.interpolation == Interpolation::File && !from_file)
    f.fail(*f.get("interpolation"), f.name("interpolation") + " = \"file\" samples a glTF animation as its file says; track " + name + " has keys of its own");
  if (m.interpolation == Interpolation::File)
    for (const char* k : {"arc", "easing"})
      if (const toml::node* an = f.get(k)) f.fail(*an, f.name(k) + ": a glTF animation is sampled as its file says (interpolation = \"file\"), which takes no " + k);
  if (m.interpolation == Interpolation::Euler) {
    if (!f.has("convention"))
      f.fail_here(f.path() + ".convention is required with interpolation = \"euler\" (e.g. \"intrinsic-ZYX\"; there is no default order)");
    const toml::node& cn = f.require("convention");
    const auto c = EulerConvention::parse(f.string(cn, "convention"));
    if (!c) f.fail(cn, f.name("convention") + " must be intrinsic-ABC or extrinsic-ABC, got \"" + f.string(cn, "convention") + "\"");
    m.convention = *c;
  }
  m.arc = f.choice("arc", Arc::Shortest, {{"short", Arc::Shortest}, {"long", Arc::Longest}});
  m.easing = f.choice("easing", Easing::Linear, {{"linear", Easing::Linear}, {"in", Easing::EaseIn}, {"out", Easing::EaseOut}, {"in-out", Easing::EaseInOut}});
} else {
  for (const char* k : {"interpolation", "convention", "arc", "easing"})
    if (const toml::node* n = f.get(k)) f.fail(*n, f.name(k) + " needs a track to act on");
}
}

// One [[overlay]]: a mark drawn over a panel (trail, axes, arrow, line, point, arc, gimbal,
// label) or a text on the canvas.
void SceneReader::read_overlay(const toml::table& t) {
  Fields f(t, "overlay[" + std::to_string(s.overlays.size()) + "]", file);
  f.expect("overlay");
  Overlay ov;
  ov.at_source = where(t.source(), file);
  ov.kind = f.choice("kind", OverlayKind::Text,
                     {{"trail", OverlayKind::Trail}, {"axes", OverlayKind::Axes}, {"arrow", OverlayKind::Arrow}, {"line", OverlayKind::Line},
                      {"point", OverlayKind::Point}, {"label", OverlayKind::Label}, {"text", OverlayKind::Text}, {"arc", OverlayKind::Arc},
                      {"gimbal", OverlayKind::Gimbal}, {"ghost", OverlayKind::Ghost}});
  if (!f.has("kind")) f.fail_here(f.path() + ".kind is required: trail, axes, arrow, line, point, arc, gimbal, ghost, label or text");
  ov.panel = f.has("panel") ? find_panel(f) : (ov.kind == OverlayKind::Text ? -1 : 0);
  ov.show = f.choice("show", Overlay::Show::Both, {{"both", Overlay::Show::Both}, {"still", Overlay::Show::Still}, {"frames", Overlay::Show::Frames}});
  if (ov.kind == OverlayKind::Ghost && ov.show != Overlay::Show::Both)
    f.fail(*f.get("show"), f.name("show") + ": a ghost overlay is the frames' own; a composed still's ghosts are given in its still table");
  ov.long_way = f.boolean("long", false);
  if (const toml::node* n = f.get("object")) {
    const std::string name = f.string(*n, "object");
    const auto it = object_index.find(name);
    if (it == object_index.end()) f.fail(*n, f.name("object") + ": " + no_object_named(name));
    ov.object = it->second;
    if (!f.has("panel")) ov.panel = s.objects[std::size_t(ov.object)].panel;
  } else if (ov.kind == OverlayKind::Trail || ov.kind == OverlayKind::Gimbal || ov.kind == OverlayKind::Ghost) {
    f.fail_here(f.path() + ".object is required: a " +
                (ov.kind == OverlayKind::Trail ? "trail follows a point" : ov.kind == OverlayKind::Gimbal ? "gimbal shows the rings" : "ghost shows a pose") +
                " of an object");
  }
  check_overlay_keys(f, t, f.string(f.require("kind"), "kind"));
  read_overlay_key(f, ov);
  read_overlay_names(f, ov);
  const bool plane = ov.panel >= 0 && s.panels[std::size_t(ov.panel)].kind == PanelKind::Plane;
  if (plane && (ov.kind == OverlayKind::Axes || ov.kind == OverlayKind::Gimbal || ov.kind == OverlayKind::Ghost))
    f.fail(*f.get("kind"), f.name("kind") + ": panel " + s.panels[std::size_t(ov.panel)].name + " is a plane" +
                               (ov.kind == OverlayKind::Axes ? ", which has its own axes; axes go"
                                : ov.kind == OverlayKind::Gimbal ? ", which has its own axes; a gimbal goes"
                                                                 : ", which shows no objects; a ghost goes") + " in a view");
  ov.radius = f.number("radius", ov.radius, 1e-6, 1e6);
  // What of a mark in a view the scene hides: dashed (lines; points and labels faded), faded, or not drawn.
  if (plane && f.has("hidden"))
    f.fail(*f.get("hidden"), f.name("hidden") + ": panel " + s.panels[std::size_t(ov.panel)].name + " is a plane, where nothing hides a mark");
  ov.hidden = f.choice("hidden", Hidden::Dashed, {{"dashed", Hidden::Dashed}, {"faded", Hidden::Faded}, {"hidden", Hidden::Dropped}});
  // The part of a line inside a solid: as the style's [marks] says, unless the overlay says.
  if (const toml::node* n = f.get("inside")) {
    if (plane) f.fail(*n, f.name("inside") + ": panel " + s.panels[std::size_t(ov.panel)].name + " is a plane, which has no solids to be inside");
    if (f.boolean("on_top", false)) f.fail(*n, f.name("inside") + " is for a depth-tested line: with on_top = true it is drawn whole over the scene");
  }
  ov.inside = f.choice("inside", s.inside, {{"as_hidden", Inside::AsHidden}, {"pierced", Inside::Pierced}});
  if (const toml::node* n = f.get("quaternion")) {
    if (!plane || ov.object < 0)
      f.fail(*n, f.name("quaternion") + " draws an object's quaternion as a point of a plane: it needs a plane panel and an object");
    ov.quaternion = f.choice("quaternion", 0, {{"wx", 1}, {"wy", 2}, {"wz", 3}});
  }
  if (const toml::node* n = f.get("map")) {
    if (!plane || ov.object < 0)
      f.fail(*n, f.name("map") + " draws where an object's point is on a globe as a latitude-longitude map: it needs a plane panel and an object");
    if (ov.quaternion) f.fail(*n, f.name("map") + " and quaternion are two readings of the object: give one");
    ov.lonlat = f.choice("map", false, {{"lonlat", true}});
  }
  ov.marks = f.integer("marks", 0, 2, 10000);
  ov.head = f.boolean("head", false);
  // A trail in a view fades towards its oldest point (its newest is whole); a plane's is drawn whole.
  if (plane && f.has("tail"))
    f.fail(*f.get("tail"), f.name("tail") + ": panel " + s.panels[std::size_t(ov.panel)].name + " is a plane, whose trails are drawn whole");
  ov.tail = float(f.number("tail", ov.tail, 0, 1));
  ov.one_color = ov.kind == OverlayKind::Axes && f.has("color");
  ov.when = f.number("t", 0, 0, 1);
  if (const toml::node* n = f.get("t"); n && ov.kind != OverlayKind::Ghost) {
    if (ov.object < 0) f.fail(*n, f.name("t") + " places a mark where its object is at that time: it needs an object");
    ov.pinned = true;
  }
  if (const toml::node* n = f.get("spokes")) {
    ov.spokes = f.boolean("spokes", false);
    if (ov.spokes && !f.boolean("dots", false)) f.fail(*n, f.name("spokes") + " joins a trail's dots to its object's origin: it needs dots = true");
  }
  if (const toml::node* n = f.get("ring"); n && ov.kind == OverlayKind::Trail && !f.boolean("dots", false))
    f.fail(*n, f.name("ring") + " draws a trail's dots as rings: it needs dots = true");
  if (ov.kind == OverlayKind::Gimbal) {
    if (!f.has("convention")) f.fail_here(f.path() + ".convention is required for a gimbal: the Euler sequence its rings turn in");
    const toml::node& cn = f.require("convention");
    const auto c = EulerConvention::parse(f.string(cn, "convention"));
    if (!c) f.fail(cn, f.name("convention") + " must be intrinsic-ABC or extrinsic-ABC, got \"" + f.string(cn, "convention") + "\"");
    ov.convention = *c;
    // Its rings from the angles interpolated where the object interpolates them in this
    // sequence, by itself (a parent's turn is not in its angles); else decomposed.
    const Object& o = s.objects[std::size_t(ov.object)];
    const Motion& m = o.motion;
    std::string why;
    if (m.track < 0) why = o.name + " has a fixed orientation";
    else if (m.interpolation != Interpolation::Euler) why = o.name + " is interpolated by " + (m.interpolation == Interpolation::Slerp ? "slerp" : m.interpolation == Interpolation::Nlerp ? "nlerp" : m.interpolation == Interpolation::File ? "its glTF file's sampler" : "squad");
    else if (!(m.convention == *c)) why = o.name + " interpolates the angles of " + m.convention.name() + ", not " + c->name();
    else if (o.parent >= 0) why = o.name + " turns with its parent, whose turn is in no angle of its own";
    ov.interpolated = f.choice("angles", why.empty(), {{"interpolated", true}, {"decomposed", false}});
    if (ov.interpolated && !why.empty())
      f.fail(*f.get("angles"), f.name("angles") + " = \"interpolated\" turns the rings by the Euler angles the object interpolates, but " + why +
                                   "; \"decomposed\" (the default here) decomposes its orientation");
  }
  // A plane's points are [x, y] (z = 0), or [x, y, z] turned by the object and seen from +Z.
  const auto point = [&](const char* key, Vec3d fallback) {
    const toml::node* n = f.get(key);
    if (!n) return fallback;
    const auto* a = n->as_array();
    if (plane && a && a->size() == 2) {
      const auto v = f.numbers(*n, key, 2, -1e9, 1e9);
      return Vec3d{v[0], v[1], 0};
    }
    if (plane && (!a || a->size() != 3)) f.fail(*n, f.name(key) + " must be [x, y] (or [x, y, z]) in a plane");
    const auto v = f.numbers(*n, key, 3, -1e9, 1e9);
    return Vec3d{v[0], v[1], v[2]};
  };
  ov.point = point("point", ov.point);
  if (ov.lonlat) {  // on the globe, in the object's frame: three numbers, away from its centre
    const toml::node* p = f.get("point");
    const auto* pa = p ? p->as_array() : nullptr;
    if (!pa || pa->size() != 3 || !(length(ov.point) > 0))
      f.fail(p ? *p : *f.get("map"), f.name("point") + " of a map overlay is a point of the globe in its object's frame, three numbers away from its centre: it has a longitude and a latitude");
  }
  ov.from = point("from", ov.from);
  ov.to = point("to", ov.to);
  ov.shift = point("shift", {0, 0, 0});
  // The normal of the plane a point is dropped onto, made unit.
  const auto onto = [&](const char* key) {
    const toml::node* n = f.get(key);
    if (!n) return Vec3d{0, 0, 0};
    const Vec3d v = point(key, {0, 0, 0});
    if (!(length(v) >= 1e-9)) f.fail(*n, f.name(key) + " is the normal of the plane the point is dropped onto: it must not be zero");
    return normalize(v);
  };
  ov.point_onto = onto("point_onto");
  ov.from_onto = onto("from_onto");
  ov.to_onto = onto("to_onto");
  if (ov.kind == OverlayKind::Arc) {
    if (length(ov.from) == 0 || length(ov.to) == 0) f.fail_here(f.path() + ": an arc turns between two directions: from and to must not be zero");
    const double turn = angle_between(normalize(ov.from), normalize(ov.to));
    if (turn < 1e-6 || turn > pi<double> - 1e-6)
      f.fail_here(f.path() + ": from and to are " + (turn < 1e-6 ? "the same direction" : "opposite directions") +
                  ", so the arc between them " + (turn < 1e-6 ? "is empty" : ov.long_way ? "is 180° both ways, neither the longer" : "has no one shorter way"));
  }
  if ((ov.kind == OverlayKind::Arrow || ov.kind == OverlayKind::Line) && ov.from == ov.to && ov.from_onto == ov.to_onto)
    f.fail_here(f.path() + ": from and to are the same point, so there is nothing to draw");
  read_overlay_look(f, ov);
  if (ov.kind == OverlayKind::Ghost && !f.has("opacity")) ov.stroke.paint.opacity = 0.35f;  // a ghost is faint unless asked
  read_overlay_text(f, ov);
  ov.samples = f.integer("samples", 0, 2, 100000);  // 0: one a frame
  f.done();
  s.overlays.push_back(std::move(ov));
}

// What a mark means, in its panel's key: a mark the reader meets without a word is a riddle.
// Words are their own key, and a ghost is the object it shows.
void SceneReader::read_overlay_key(Fields& f, Overlay& ov) {
  const toml::node* n = f.get("key");
  if (!n) return;
  if (ov.kind == OverlayKind::Label || ov.kind == OverlayKind::Text || ov.kind == OverlayKind::Ghost)
    f.fail(*n, f.name("key") + ": a " + std::string(ov.kind == OverlayKind::Ghost ? "ghost" : ov.kind == OverlayKind::Label ? "label" : "text") +
                   " is not listed in a key; give it to the mark it belongs to (a trail, axes, arrow, line, point, arc or gimbal)");
  ov.key = f.text("key", "");
  ov.key_at = where(n->source(), file);
  if (ov.key.empty()) f.fail(*n, f.name("key") + " is empty: leave it out, or say what the mark means");
  if (ov.key.size() > 200) f.fail(*n, f.name("key") + " is " + std::to_string(ov.key.size()) + " bytes; a key's line holds at most 200");
  if (ov.key.find('\n') != std::string::npos) f.fail(*n, f.name("key") + " holds a line break; a key's entry is one line");
  try {
    check_placeholders(ov.key, s);
  } catch (const std::invalid_argument& e) {
    f.fail(*n, f.name("key") + ": " + e.what());
  }
}

// The objects a [figure] still ghosts by default: each root whose pose, or the pose of an
// object under it, changes along the timeline (a stand that never moves has no other moment).
std::vector<int> SceneReader::moving_roots() const {
  std::vector<char> moves(s.objects.size(), 0);
  for (std::size_t i = s.objects.size(); i-- > 0;) {  // children come after their parents
    const Object& o = s.objects[i];
    if (o.motion.track >= 0) moves[i] = 1;
    if (o.parent >= 0 && moves[i]) moves[std::size_t(o.parent)] = 1;
  }
  std::vector<int> roots;
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].parent < 0 && moves[i]) roots.push_back(int(i));
  return roots;
}

// A panel's key lists at most kMaxKeyEntries marks: rows past what any panel holds would run
// out of it, and a reader does not take in more.
constexpr std::size_t kMaxKeyEntries = 16;
void SceneReader::check_keys() const {
  std::map<int, std::size_t> listed;
  for (const Overlay& ov : s.overlays)
    if (!ov.key.empty() && ++listed[ov.panel] > kMaxKeyEntries)
      throw SceneError(ov.key_at + ": panel " + s.panels[std::size_t(ov.panel)].name + " lists more than " + std::to_string(kMaxKeyEntries) +
                       " marks in its key; give a key to the marks a reader must tell apart, and name the rest with labels");
}

// The composed still: [figure]'s moments for the objects it names (or every moving root),
// then each [[object]]'s own; the ghosts become Ghost overlays drawn on the still only.
void SceneReader::read_stills() {
  if (figure_still) read_still(*figure_still, "figure.still", -1);
  for (const ObjectStill& o : object_stills) read_still(*o.table, o.path, o.object);
  if (!s.figure.still.caption.empty() && s.caption.empty())  // the strip is laid out for the frames, which have none
    throw SceneError(s.figure.still.caption_at + ": figure.still.caption takes the place of layout.caption, which the scene does not give: give both");
  for (std::size_t i = 0; i < s.overlays.size(); ++i)
    if (s.overlays[i].show != Overlay::Show::Both && !s.figure.still.composed)
      throw SceneError(s.overlays[i].at_source + ": overlay[" + std::to_string(i) + "].show: the scene composes no still ([figure] still or an object's still), so there is no still to tell from its frames");
  if (!s.figure.still.composed || !s.figure.still.caption.empty()) return;
  try {
    if (tells_the_moment(s.caption, s))
      throw SceneError(s.caption_at + ": layout.caption prints the frame's moment ({t} or {frame}), but the still shows several at once: "
                       "give figure.still.caption, the still's own caption");
  } catch (const std::invalid_argument&) {  // a bad placeholder: read_scene says so where it stands
  }
}

namespace {
// One ghost of a still as written: a time, or a table with a time, an own rotation, a shift
// and the colour of the turn that leads to it.
//
// Why a rotation, besides times: a sequence of turns (Fig 12b: X 30°, then Y 90°, then Z 45°)
// has poses between its turns that its animation never passes through when it slerps straight
// to the end, and a scene should not need a second animation only to have them. The rotation
// is the object's own (in its parent's frame, as its `rotation` key is), so a posed child still
// rides on its parent at the ghost's t, and the turn arrows compare world orientations: the
// pose before and this one, whatever made each. A list of turns to compose would say the same
// for a root object, but not for a child, and not where the scene's poses are given whole.
struct GhostSpec {
  double t = 0;
  std::optional<Quatd> pose;
  Vec3d shift{0, 0, 0};
  std::optional<Vec3f> color;
  std::string step, step_at;  // the words on the arrow of the step to it (with steps)
  bool flat = false;  // its shift is [x, y]: only in a plane
  std::string at;  // "file:line:col"
};

// A still's ghosts: [0, 0.5], or tables { t, rotation, shift, color, step } (rotation and color
// only in an [[object]]'s still, color only with its turns, step only with its steps).
std::vector<GhostSpec> ghost_specs(Fields& f, bool figure, bool turns, bool steps) {
  std::vector<GhostSpec> ghosts;
  const toml::node* n = f.get("ghosts");
  if (!n) return ghosts;
  const auto* a = n->as_array();
  if (!a) f.fail(*n, f.name("ghosts") + " must be an array of times ([0, 0.5]) or of tables ({ t = 0.5, shift = [2, 0, 0] }), got " + type_name(*n));
  if (a->empty()) f.fail(*n, f.name("ghosts") + " is empty: give the moments the still shows besides its own");
  if (a->size() > 20) f.fail(*n, f.name("ghosts") + " holds " + std::to_string(a->size()) + " ghosts; a still shows at most 20");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string key = "ghosts[" + std::to_string(i) + "]";
    GhostSpec g;
    g.at = where(e.source(), f.file());
    if (!e.is_table()) {
      g.t = f.number(e, key, 0, 1);
      ghosts.push_back(g);
      continue;
    }
    Fields gf(*e.as_table(), f.name(key), f.file());
    gf.expect("still.ghost");
    if (!gf.has("t") && !gf.has("rotation"))
      gf.fail_here(gf.path() + " needs t (a moment of the animation) or rotation (a pose of the object that no moment has)");
    g.t = gf.number("t", 0, 0, 1);
    if (const toml::table* rt = gf.table("rotation")) {
      if (figure) gf.fail(*gf.get("rotation"), gf.name("rotation") + " poses one object: give it in that [[object]]'s still");
      Fields rf(*rt, gf.name("rotation"), f.file());
      rf.expect("rotation");
      g.pose = rotation_of(rf);
      rf.done();
    }
    if (const toml::node* sn = gf.get("shift")) {
      const auto* sa = sn->as_array();
      const auto v = gf.numbers(*sn, "shift", sa && sa->size() == 2 ? 2 : 3, -1e6, 1e6);
      g.shift = {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
      g.flat = v.size() == 2;
    }
    if (gf.has("color") && !turns) gf.fail(*gf.get("color"), gf.name("color") + " colours the arrow of the turn to this ghost: it needs turns = true");
    if (gf.has("color")) g.color = gf.color("color", {});
    if (const toml::node* wn = gf.get("step")) {
      if (!steps) gf.fail(*wn, gf.name("step") + " writes words on the arrow of the step to this ghost: it needs steps = true");
      if (i == 0) gf.fail(*wn, gf.name("step") + ": the first ghost has no pose before it, so no step leads to it");
      g.step = gf.text("step", "");
      g.step_at = where(wn->source(), f.file());
      if (g.step.empty()) gf.fail(*wn, gf.name("step") + " is empty: leave it out, or say what the step does");
    }
    gf.done();
    for (std::size_t k = 0; k < ghosts.size(); ++k)
      if (!g.pose && !ghosts[k].pose && ghosts[k].t == g.t && length(ghosts[k].shift - g.shift) == 0)
        f.fail(e, f.name(key) + " is ghosts[" + std::to_string(k) + "] again: the same moment in the same place, drawn twice");
    ghosts.push_back(g);
  }
  return ghosts;
}
}  // namespace

// One still table: [figure]'s (object -1: at, caption, objects) or an [[object]]'s (turns,
// color). Both take ghosts, opacity and numbers.
void SceneReader::read_still(const toml::table& t, const std::string& path, int object) {
  Fields f(t, path, file);
  const bool figure = object < 0;
  if (figure) f.expect("figure.still");
  else f.expect("object.still");
  if (figure) {
    s.figure.poster = f.number("at", s.figure.poster, 0, 1);
    s.figure.still.caption = f.text("caption", "");
    if (const toml::node* n = f.get("caption")) {
      if (s.figure.still.caption.empty()) f.fail(*n, f.name("caption") + " is empty: leave it out, or say what the still shows");
      for (const char* moment : {"{t}", "{t:", "{frame}", "{frame:"})
        if (s.figure.still.caption.find(moment) != std::string::npos)
          f.fail(*n, f.name("caption") + " prints " + std::string(moment) + (moment[std::strlen(moment) - 1] == ':' ? "...}" : "") +
                         ", a moment of the animation: a still's caption says what the still shows, which is no one moment");
      s.figure.still.caption_at = where(n->source(), file);
      try {
        check_placeholders(s.figure.still.caption, s);
      } catch (const std::invalid_argument& e) {
        f.fail(*n, f.name("caption") + ": " + e.what());
      }
    }
  }
  const float opacity = float(f.number("opacity", 0.35, 0.02, 1));
  const bool numbers = f.boolean("numbers", true);
  const bool turns = !figure && f.boolean("turns", false);
  const std::optional<Vec3f> final_color = !figure && f.has("color") ? std::optional(f.color("color", {})) : std::nullopt;
  if (!figure && turns && s.panels[std::size_t(s.objects[std::size_t(object)].panel)].kind != PanelKind::View)
    f.fail(*f.get("turns"), f.name("turns") + ": " + s.objects[std::size_t(object)].name + " is in a plane; a turn's arrow round its axis goes in a view");
  if (final_color && !turns) f.fail(*f.get("color"), f.name("color") + " colours the turn's arrow to the final pose: it needs turns = true");
  const bool steps = f.boolean("steps", false);
  std::string final_step, final_step_at;  // the words on the step to the solid pose
  if (const toml::node* wn = f.get("step")) {
    if (!steps) f.fail(*wn, f.name("step") + " writes words on the arrow of the step to the solid pose: it needs steps = true");
    final_step = f.text("step", "");
    final_step_at = where(wn->source(), file);
    if (final_step.empty()) f.fail(*wn, f.name("step") + " is empty: leave it out, or say what the step does");
  }
  const std::vector<GhostSpec> ghosts = ghost_specs(f, figure, turns, steps);
  const auto check_words = [&](const std::string& words, const toml::node& at, const std::string& key) {
    try {
      check_placeholders(words, s);
    } catch (const std::invalid_argument& e) {
      f.fail(at, key + ": " + e.what());
    }
  };
  if (!final_step.empty()) check_words(final_step, *f.get("step"), f.name("step"));
  for (std::size_t i = 0; i < ghosts.size(); ++i)
    if (!ghosts[i].step.empty())
      check_words(ghosts[i].step, *f.get("ghosts")->as_array()->get(i)->as_table()->get("step"), f.name("ghosts[" + std::to_string(i) + "].step"));
  if (steps && ghosts.empty()) f.fail(*f.get("steps"), f.name("steps") + ": a still without ghosts has one pose, so no step between poses");
  if (!figure && ghosts.empty()) f.fail_here(path + ".ghosts is required: the poses the still shows besides the final one");
  // Whose ghosts: this object, or those [figure] names, or every root that moves (not those with a still of their own).
  std::vector<int> objects;
  if (!figure) objects = {object};
  else if (const toml::node* n = f.get("objects")) {
    const auto* a = n->as_array();
    if (!a || a->empty()) f.fail(*n, f.name("objects") + " must be an array of object names, got " + (a ? "an empty array" : type_name(*n)));
    const auto under = [&](int object, int root) {  // root itself or one of its ancestors' children
      for (int k = object; k >= 0; k = s.objects[std::size_t(k)].parent)
        if (k == root) return true;
      return false;
    };
    const auto related = [&](int a, int b) { return under(a, b) || under(b, a); };
    for (const toml::node& e : *a) {
      const std::string name = f.string(e, "objects");
      const auto it = object_index.find(name);
      if (it == object_index.end()) f.fail(e, f.name("objects") + ": " + no_object_named(name));
      const int o = it->second;
      if (std::find(objects.begin(), objects.end(), o) != objects.end()) f.fail(e, f.name("objects") + " names " + name + " twice");
      if (std::any_of(object_stills.begin(), object_stills.end(), [&](const ObjectStill& os) { return os.object == o; }))
        f.fail(e, f.name("objects") + ": " + name + " has a still of its own (object." + name + ".still), which gives its poses");
      bool moves = false;
      for (std::size_t k = 0; k < s.objects.size(); ++k) moves = moves || (s.objects[k].motion.track >= 0 && related(int(k), o));
      if (!moves) f.fail(e, f.name("objects") + ": " + name + " does not move along the timeline, so its ghosts would be the object itself");
      objects.push_back(o);
    }
  } else if (!ghosts.empty()) {
    for (int o : moving_roots())
      if (std::none_of(object_stills.begin(), object_stills.end(), [&](const ObjectStill& os) { return os.object == o; })) objects.push_back(o);
    if (objects.empty()) f.fail(*f.get("ghosts"), f.name("ghosts") + ": no object moves along the timeline, so there is no other moment to show");
  }
  if (!ghosts.empty() && s.frames < 2) f.fail(*f.get("ghosts"), f.name("ghosts") + ": the scene is one frame, so it has no other moment to show");
  for (int o : objects) {
    if (s.panels[std::size_t(s.objects[std::size_t(o)].panel)].kind == PanelKind::View)
      for (const GhostSpec& g : ghosts)
        if (g.flat) throw SceneError(g.at + ": " + f.name("ghosts") + ": a shift of [x, y] is for a plane; " + s.objects[std::size_t(o)].name + " is in a view: give [x, y, z]");
    int before = -1;
    for (std::size_t i = 0; i < ghosts.size(); ++i) {
      Overlay ov;
      ov.kind = OverlayKind::Ghost, ov.object = o, ov.panel = s.objects[std::size_t(o)].panel, ov.at_source = ghosts[i].at;
      ov.when = ghosts[i].t, ov.pose = ghosts[i].pose, ov.shift = ghosts[i].shift;
      ov.stroke.paint.opacity = opacity;
      ov.still = {.only = true, .number = numbers ? int(i) + 1 : 0, .turn = turns, .turn_color = ghosts[i].color, .before = before,
                  .step = steps && i > 0, .step_words = ghosts[i].step, .step_at = ghosts[i].step_at};
      before = int(s.overlays.size());
      s.overlays.push_back(std::move(ov));
    }
    if (!ghosts.empty())
      s.figure.still.finals.push_back({o, {.number = numbers ? int(ghosts.size()) + 1 : 0, .turn = turns, .turn_color = final_color, .before = before,
                                           .step = steps, .step_words = final_step, .step_at = final_step_at}});
  }
  // A still of one moment with a caption of its own is composed too: the caption is the still's.
  s.figure.still.composed = s.figure.still.composed || !ghosts.empty() || (figure && !s.figure.still.caption.empty());
  f.done();
}

// An overlay's name (unique among them) and, for a label or a text, the overlays it names
// with `for`: each defined above it, as every name in a scene is before its use.
void SceneReader::read_overlay_names(Fields& f, Overlay& ov) {
  const auto named = [&](const std::string& name) {
    return std::find_if(s.overlays.begin(), s.overlays.end(), [&](const Overlay& o) { return o.name == name; }) != s.overlays.end();
  };
  if (const toml::node* n = f.get("name")) {
    ov.name = f.string(*n, "name");
    if (ov.name.find_first_not_of(" \t") == std::string::npos) f.fail(*n, f.name("name") + " must not be empty or blank");
    for (const char c : ov.name)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) f.fail(*n, f.name("name") + " holds a control character; a name is printed in check-layout's lines");
    if (ov.name.size() > 200) f.fail(*n, f.name("name") + " is " + std::to_string(ov.name.size()) + " bytes; a name holds at most 200");
    if (ov.name.rfind("overlay[", 0) == 0) f.fail(*n, f.name("name") + ": names of the form overlay[N] are the unnamed overlays' own; choose another");
    if (named(ov.name)) f.fail(*n, f.name("name") + ": another overlay is already named \"" + ov.name + "\"");
  }
  const toml::node* n = f.get("for");
  if (!n) return;
  std::vector<const toml::node*> names;
  if (const auto* a = n->as_array()) {
    for (const toml::node& e : *a) names.push_back(&e);
    if (names.empty()) f.fail(*n, f.name("for") + " must name at least one overlay");
  } else {
    names.push_back(n);
  }
  // An unnamed overlay above is named by its place, overlay[N], as check-layout names it.
  const auto unnamed_above = [&](const std::string& name) {
    if (name.rfind("overlay[", 0) != 0 || name.back() != ']') return false;
    const std::string digits = name.substr(8, name.size() - 9);
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
    const std::size_t k = std::stoul(digits);
    return k < s.overlays.size() && s.overlays[k].name.empty();
  };
  for (const toml::node* e : names) {
    const std::string name = f.string(*e, "for");
    if (name.empty()) f.fail(*e, f.name("for") + " names an overlay: an empty name names none");
    if (!named(name) && !unnamed_above(name))
      f.fail(*e, f.name("for") + ": no overlay above this one is named \"" + name + "\" (the marks a label names are defined before it)");
    if (std::find(ov.for_marks.begin(), ov.for_marks.end(), name) != ov.for_marks.end()) f.fail(*e, f.name("for") + " names \"" + name + "\" twice");
    ov.for_marks.push_back(name);
  }
}

// A label's or a text's words (their placeholders checked against the scene), place, size, alignment.
void SceneReader::read_overlay_text(Fields& f, Overlay& ov) {
  ov.text = f.text("text", "");
  if (const toml::node* n = f.get("text")) ov.at_source = where(n->source(), file);
  if (ov.text.size() > 4096) f.fail(*f.get("text"), f.name("text") + " is " + std::to_string(ov.text.size()) + " bytes; a text overlay holds at most 4096");
  if ((ov.kind == OverlayKind::Text || ov.kind == OverlayKind::Label) && !f.has("text"))
    f.fail_here(f.path() + ".text is required for a " + (ov.kind == OverlayKind::Text ? "text" : "label"));
  if (const toml::node* n = f.get("text")) {
    try {
      check_placeholders(ov.text, s);
    } catch (const std::invalid_argument& e) {
      f.fail(*n, f.name("text") + ": " + e.what());
    }
  }
  if (const toml::node* n = f.get("at")) {
    const auto v = f.numbers(*n, "at", 2, -1e5, 1e5);
    ov.at = {float(v[0]), float(v[1])};
  }
  ov.size = float(f.number("size", ov.size, 4, 400));
  ov.halign = f.choice("align", ov.halign, {{"left", HAlign::Left}, {"center", HAlign::Center}, {"right", HAlign::Right}});
}

}  // namespace

std::vector<std::string> canonical_overrides(const std::vector<Override>& overrides, const std::vector<std::string>& recorded_apart) {
  std::map<std::string, std::string> last;
  for (const Override& o : overrides) {
    if (std::find(recorded_apart.begin(), recorded_apart.end(), o.key) != recorded_apart.end()) continue;
    std::string value = o.value;
    try {
      const toml::table parsed = parse_toml("value = " + o.value, std::string(kSetSource) + o.key);
      if (const toml::node* v = parsed.get("value")) {
        std::ostringstream text;
        text << toml::toml_formatter(*v, toml::format_flags::none);
        value = text.str();
      }
    } catch (const SceneError&) {  // not a TOML value: kept as typed (load refuses it)
    }
    last[o.key] = value;
  }
  std::vector<std::string> out;
  for (const auto& [key, value] : last) out.push_back(key + "=" + value);
  return out;
}

namespace {

void read_scene(Scene& s, const std::string& text, const fs::path& file, const std::vector<Override>& overrides, const std::string& lang) {
  if (lang.size() != 2 || !std::islower(static_cast<unsigned char>(lang[0])) || !std::islower(static_cast<unsigned char>(lang[1])))
    throw SceneError("language \"" + lang + "\": expected a two-letter code such as en or ja");
  struct Language {  // the texts of this scene in `lang`, whatever the thread read before
    std::string before = Fields::scene_language;
    explicit Language(const std::string& l) { Fields::scene_language = l; }
    ~Language() { Fields::scene_language = before; }
  } language(lang);
  std::vector<fs::path> chain;
  std::error_code ec;
  chain.push_back(fs::weakly_canonical(file, ec));
  s.sources.push_back(file);
  toml::table root = with_includes(parse_toml(text, file), file, chain, s.sources);
  // An empty file (0 bytes, or comments only) is a save that has not landed, or the wrong
  // file: never a blank frame rendered without a word, nor made a golden.
  if (root.empty())
    throw SceneError(file.string() + ": the scene file holds no tables and no keys (" + (text.empty() ? "it is empty" : "only comments and blank lines") +
                     "); a scene needs at least an [[object]] or a [[panel]]");
  for (const Override& o : overrides) apply_override(root, o);

  s.file = file;
  s.name = file.stem().string();
  // Frames are named after the scene: a name that is not a plain word would put them elsewhere.
  if (s.name.empty() || s.name == "." || s.name == ".." || s.name.rfind(".kaiten-", 0) == 0)
    throw SceneError(file.string() + ": the file's name \"" + s.name + "\" cannot name frames; rename the scene file");
  s.lang = lang;
  SceneReader(s, root, file).read();
  try {
    check_placeholders(s.caption, s);
  } catch (const std::invalid_argument& e) {
    throw SceneError(s.caption_at + ": layout.caption: " + e.what());
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const fs::path& file, const std::vector<Override>& overrides, const std::string& lang,
                  std::vector<fs::path>* tried) {
  Scene s;
  try {
    read_scene(s, text, file, overrides, lang);
  } catch (...) {
    if (tried) *tried = s.sources;  // what it read before the error, and the file it failed on
    throw;
  }
  if (tried) *tried = s.sources;
  return s;
}

}  // namespace kaiten::scenes
