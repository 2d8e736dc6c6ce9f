// The tutorial's words: one term per concept in each language (scenes/tutorial/style/
// glossary.toml) and every symbol defined where it is used (scenes/tutorial/style/
// symbols.toml). The texts are those kaiten's loader takes from each scene in each language,
// so an include, an override or a text table of the wrong language is seen as a reader sees it.
#include <filesystem>
#include <regex>
#include <set>
#include <toml++/toml.h>

#include "scenes/load.h"
#include "test_support.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

const std::filesystem::path kTutorial = std::filesystem::path(KAITEN_TEST_DATA_DIR) / ".." / "scenes" / "tutorial";
const char* const kLanguages[] = {"en", "ja"};

std::vector<std::filesystem::path> tutorial_scenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(kTutorial))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every text of a scene that is printed in its image, as written (markup and placeholders kept).
std::vector<std::string> image_texts(const Scene& s) {
  std::vector<std::string> t = {s.figure.title, s.figure.article, s.figure.takeaway, s.caption};
  for (const Panel& p : s.panels) {
    t.insert(t.end(), {p.title, p.plot_x_label, p.plot_y_label, p.plane.x_label, p.plane.y_label});
    for (const DataSeries& d : p.data) t.push_back(d.label);
    for (const PlotLine& l : p.lines) t.push_back(l.line.label);
    for (const PlotAxis* axis : {&p.plot_x, &p.plot_y})
      for (const Tick& tick : axis->ticks) t.push_back(tick.label);
  }
  for (const Object& o : s.objects) t.push_back(o.label);
  for (const Overlay& o : s.overlays) t.push_back(o.text);
  std::erase_if(t, [](const std::string& x) { return x.empty(); });
  // Placeholders are not read: {metric:nlerp:speed_ratio:.1} prints a number, not "nlerp".
  static const std::regex placeholder("\\{[a-z_]+:[^{}]*\\}");
  for (std::string& x : t) x = std::regex_replace(x, placeholder, "#");
  return t;
}

std::vector<std::string> strings(const toml::node* n) {
  std::vector<std::string> out;
  if (const auto* a = n ? n->as_array() : nullptr)
    for (const auto& e : *a)
      if (e.is_string()) out.push_back(e.as_string()->get());
  return out;
}

// How many times `what` appears in `text` outside the `allowed` strings that contain it.
int occurrences(std::string text, const std::string& what, const std::vector<std::string>& allowed) {
  for (const std::string& a : allowed)
    for (std::size_t at; (at = text.find(a)) != std::string::npos;) text.replace(at, a.size(), "\x01");
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

struct Variant {
  std::string avoid, term;
  std::vector<std::string> allowed;
};

std::vector<Variant> glossary_variants(const std::string& lang) {
  const toml::table glossary = toml::parse_file((kTutorial / "style" / "glossary.toml").string());
  std::vector<Variant> out;
  for (const auto& entry : *glossary["term"].as_array()) {
    const toml::table& term = *entry.as_table();
    for (const std::string& v : strings(term["avoid"][lang].node()))
      out.push_back({v, term[lang].value_or(std::string("?")), strings(term["allow"][lang].node())});
  }
  return out;
}

std::u32string code_points(const std::string& utf8) {
  std::u32string out;
  for (std::size_t i = 0; i < utf8.size();) {
    const unsigned char c = static_cast<unsigned char>(utf8[i]);
    const int n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    char32_t cp = n == 1 ? c : c & (0xFF >> (n + 1));
    for (int k = 1; k < n && i + std::size_t(k) < utf8.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(utf8[i + std::size_t(k)]) & 0x3F);
    out.push_back(cp);
    i += std::size_t(n);
  }
  return out;
}

// Kana, kanji and Japanese punctuation: the typesetter spaces them from Latin text itself.
bool japanese(char32_t c) { return (c >= 0x3000 && c <= 0x30FF) || (c >= 0x3400 && c <= 0x9FFF) || (c >= 0xFF01 && c <= 0xFF60); }

// Where a Japanese text writes a space beside a Japanese character (empty: nowhere).
std::string space_beside_japanese(const std::string& text) {
  const std::u32string cps = code_points(text);
  for (std::size_t i = 0; i < cps.size(); ++i)
    if (cps[i] == U' ' && ((i > 0 && japanese(cps[i - 1])) || (i + 1 < cps.size() && japanese(cps[i + 1])))) return "at character " + std::to_string(i);
  return {};
}

// Does a text write a product with a space, "i j" or "q p q̄" (q, p, q̄, q⁻¹, q_{2}, q₁ ... side
// by side)? The article writes products solid: ij = k, qpq⁻¹.
bool spaced_product(const std::string& text) {
  static const std::regex units("(^|[^A-Za-z_])[ijk] [ijk]([^A-Za-z_]|$)");
  static const std::regex quaternions("(^|[^A-Za-z_{(])(q(_\\{[a-z0-9]+\\}|₁|₂|₃|[0-9])?(\xCC\x84)?(⁻¹|\\^\\{−1\\})?|p|r) (q|p|r)([^A-Za-z(]|$)");
  return std::regex_search(text, units) || std::regex_search(text, quaternions);
}

}  // namespace

TEST_CASE("wording: the glossary is read as written", "[wording]") {
  CHECK(space_beside_japanese("(0, a)(0, b) は") == "at character 12");
  CHECK(space_beside_japanese("q = (w, x, y, z)：正規化") == "");
  CHECK(spaced_product("so q p q̄ turns"));
  CHECK(spaced_product("i j = k"));
  CHECK(spaced_product("q_{2} q_{1}"));
  CHECK(spaced_product("is q2 q1, then"));
  CHECK(spaced_product("r′ = q r q̄"));
  CHECK_FALSE(spaced_product("qpq̄ = L(q) R(q̄) p, with p = (0, r)"));
  // A glossary that lists nothing, or a language it forgot, would pass every scene.
  for (const char* lang : kLanguages) CHECK(glossary_variants(lang).size() >= 6);
  CHECK(occurrences("球面線形補間（slerp）とslerp", "slerp", {"（slerp）"}) == 1);
  CHECK(occurrences("slerp slerp", "slerp", {}) == 2);
  CHECK(tutorial_scenes().size() == 19);
}

TEST_CASE("wording: every tutorial scene uses one term per concept", "[wording][figures]") {
  for (const char* lang : kLanguages) {
    const std::vector<Variant> variants = glossary_variants(lang);
    for (const auto& file : tutorial_scenes()) {
      const Scene s = load_scene(file, {}, lang);
      std::vector<std::string> texts = image_texts(s);
      texts.push_back(s.figure.summary);  // the gallery's sentence is read too (it has no placeholders)
      for (const std::string& text : texts) {
        for (const Variant& v : variants) {
          INFO(s.name << " (" << lang << "): \"" << text << "\" writes \"" << v.avoid << "\": the glossary's term is \"" << v.term << "\"");
          CHECK(occurrences(text, v.avoid, v.allowed) == 0);
        }
        // Japanese is set without spaces beside it: the typesetter puts JIS X 4051's quarter em
        // between Japanese and Latin text, and a space would double it.
        if (std::string(lang) == "ja") {
          INFO(s.name << " (ja): \"" << text << "\" writes a space beside Japanese");
          CHECK(space_beside_japanese(text).empty());
          // One mark for a list: 、 throughout, never the full-width comma beside it.
          INFO(s.name << " (ja): \"" << text << "\" lists with ， where the figures use 、");
          CHECK(text.find("\uFF0C") == std::string::npos);
        }
        // A product is written solid, as the article writes it: ij = k and qpq̄, never "i j" or
        // "q p q̄" (q, p, q̄, q⁻¹, q_{2}, q₁ ... side by side with a space).
        INFO(s.name << " (" << lang << "): \"" << text << "\" writes a product with a space");
        CHECK_FALSE(spaced_product(text));
      }
      // A figure's article line is a caption's prefix, not a note about the article.
      INFO(s.name << " (" << lang << "): article = \"" << s.figure.article << "\"");
      CHECK(s.figure.article.rfind("The article's", 0) == std::string::npos);
      CHECK(s.figure.article.rfind("記事の", 0) == std::string::npos);
    }
  }
}

TEST_CASE("wording: every symbol a figure uses is defined in the figure", "[wording][figures]") {
  const toml::table table = toml::parse_file((kTutorial / "style" / "symbols.toml").string());
  const toml::array& symbols = *table["symbol"].as_array();
  REQUIRE(symbols.size() >= 6);
  int uses = 0;
  for (const char* lang : kLanguages)
    for (const auto& file : tutorial_scenes()) {
      const Scene s = load_scene(file, {}, lang);
      const std::vector<std::string> texts = image_texts(s);
      const auto any_has = [&](const std::vector<std::string>& needles) {
        for (const std::string& t : texts)
          for (const std::string& n : needles)
            if (t.find(n) != std::string::npos) return true;
        return false;
      };
      for (const auto& entry : symbols) {
        const toml::table& symbol = *entry.as_table();
        if (!any_has(strings(symbol["uses"].node()))) continue;
        ++uses;
        const std::vector<std::string> defined = strings(symbol["defined"][lang].node());
        INFO(s.name << " (" << lang << ") uses " << symbol["name"].value_or(std::string("?")) << " without defining it: write one of its `defined` texts ("
                    << (defined.empty() ? std::string("none listed") : defined.front()) << ", ...) in a title, label, note or caption");
        CHECK(any_has(defined));
      }
    }
  CHECK(uses >= 8);  // nlerp, sinc, q̄, ... are used: a check that finds no use checks nothing
}

TEST_CASE("wording: every trail, arc, ring and dashed line of a figure is keyed or named", "[wording][figures]") {
  // A mark a reader must name: what moves (trails), turns (arcs), the gimbal's rings, and what
  // is drawn dashed. It is keyed (a `key`, listed in its panel's key with its own stroke), or a
  // label or text names it (`for`), or names a mark of the same object in the same panel (the
  // route's label names the plane flying it).
  int marks = 0;
  for (const char* lang : kLanguages)
    for (const auto& file : tutorial_scenes()) {
      const Scene s = load_scene(file, {}, lang);
      const auto named = [&](const Overlay& mark) {
        for (const Overlay& words : s.overlays)
          for (const std::string& n : words.for_marks) {
            if (n == mark.name) return true;
            for (const Overlay& other : s.overlays)
              if (other.name == n && mark.object >= 0 && other.object == mark.object && other.panel == mark.panel) return true;
          }
        return false;
      };
      for (const Overlay& ov : s.overlays) {
        const bool dashed = (ov.kind == OverlayKind::Line || ov.kind == OverlayKind::Arrow) && !ov.stroke.dash.empty();
        if (!(ov.kind == OverlayKind::Trail || ov.kind == OverlayKind::Arc || ov.kind == OverlayKind::Gimbal || dashed)) continue;
        ++marks;
        INFO(s.name << " (" << lang << "): the mark " << ov.name << " (" << ov.at_source << ") has no key and no label names it: give it a `key`, or name it in a label's `for`");
        CHECK((!ov.key.empty() || named(ov)));
      }
    }
  CHECK(marks >= 60);  // both languages: a check that finds no marks checks nothing
}
