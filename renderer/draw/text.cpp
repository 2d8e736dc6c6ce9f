#include "text.h"

#include <cstdlib>
#include <new>

// stb_truetype compiled here, every function static to this file (so no symbol meets Debian's
// libstb), with an allocator that throws: the library's own asserts a failed malloc
// (stbtt__new_active), which under a memory limit ended a render by SIGABRT; now it is the
// render's "out of memory" (faults: memory_limits). What a glyph had allocated when it
// throws is not freed: the command is ending.
namespace kaiten {
namespace {
void* stbtt_allocate(std::size_t bytes) {
  if (void* p = std::malloc(bytes)) return p;
  throw std::bad_alloc();
}
}  // namespace
}  // namespace kaiten
#define STBTT_malloc(bytes, user) ((void)(user), kaiten::stbtt_allocate(bytes))
#define STBTT_free(p, user) ((void)(user), std::free(p))
#define STBTT_DEF static
#define STB_TRUETYPE_IMPLEMENTATION
#include <stb_truetype.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "../io/files.h"
#include "../io/html.h"
#include "../io/json.h"
#include "math/scalar.h"

namespace kaiten {

struct Font::Impl {
  std::vector<std::uint8_t> bytes;
  stbtt_fontinfo info{};
  float units_per_em = 0;
  int ascent = 0, descent = 0;
  struct Glyph {
    int x0 = 0, y0 = 0, w = 0, h = 0;  // bitmap box relative to the pen, y down
    std::vector<std::uint8_t> alpha;
  };
  mutable std::mutex mutex;
  mutable std::map<std::tuple<int, int, int>, Glyph> cache;  // (glyph, size in 1/64 px, x phase in 1/4 px)

  float scale(float size) const { return size / units_per_em; }
  const Glyph& glyph(int index, float size, int phase) const {
    const auto key = std::tuple{index, int(std::lround(size * 64)), phase};
    std::lock_guard lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Glyph g;
    const float s = scale(size), shift = float(phase) / 4;
    int x1, y1;
    stbtt_GetGlyphBitmapBoxSubpixel(&info, index, s, s, shift, 0, &g.x0, &g.y0, &x1, &y1);
    g.w = std::max(0, x1 - g.x0), g.h = std::max(0, y1 - g.y0);
    g.alpha.resize(std::size_t(g.w) * std::size_t(g.h));
    if (g.w > 0 && g.h > 0) stbtt_MakeGlyphBitmapSubpixel(&info, g.alpha.data(), g.w, g.h, g.w, s, s, shift, 0, index);
    return cache.emplace(key, std::move(g)).first->second;
  }
};

Font::Font(const std::filesystem::path& path) : path_(path), impl_(std::make_unique<Impl>()) {
  try {
    impl_->bytes = read_file(path, "font", std::uint64_t(64) << 20).bytes;  // the largest CJK fonts are ~30 MB
  } catch (const FileError& e) {
    throw FontError(e.what());
  }
  const int offset = stbtt_GetFontOffsetForIndex(impl_->bytes.data(), 0);
  if (impl_->bytes.size() < 12 || offset < 0 || !stbtt_InitFont(&impl_->info, impl_->bytes.data(), offset))
    throw FontError(path.string() + ": not a TrueType font stb_truetype can read");
  int line_gap;
  stbtt_GetFontVMetrics(&impl_->info, &impl_->ascent, &impl_->descent, &line_gap);
  impl_->units_per_em = 1.0f / stbtt_ScaleForMappingEmToPixels(&impl_->info, 1.0f);
}

Font::~Font() = default;

bool Font::has_glyph(char32_t c) const { return stbtt_FindGlyphIndex(&impl_->info, int(c)) != 0; }

std::filesystem::path default_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }
std::filesystem::path bold_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"; }

std::filesystem::path japanese_font_path() {
  for (const char* p : {"/usr/share/fonts/opentype/ipafont-gothic/ipag.ttf", "/usr/share/fonts/truetype/fonts-japanese-gothic.ttf"}) {
    std::error_code ec;
    if (std::filesystem::exists(p, ec)) return p;
  }
  return {};
}

std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + std::size_t(extra) >= s.size() + (extra == 0 ? 1 : 0))
      throw FontError("text is not valid UTF-8 at byte " + std::to_string(i));
    char32_t cp = extra == 0 ? c : (c & (0x3F >> extra));
    for (int k = 1; k <= extra; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + std::size_t(k)]);
      if ((cc >> 6) != 2) throw FontError("text is not valid UTF-8 at byte " + std::to_string(i));
      cp = (cp << 6) | (cc & 0x3F);
    }
    out.push_back(cp);
    i += std::size_t(extra) + 1;
  }
  return out;
}

struct Typesetter::Run {
  std::u32string text;
  float size;
  float rise;         // baseline offset, positive up
  bool bold = false;  // a vector: \vec{v}
};

namespace {

const std::map<std::string, char32_t>& symbols() {
  static const std::map<std::string, char32_t> m = {
      {"alpha", U'α'}, {"beta", U'β'}, {"gamma", U'γ'}, {"delta", U'δ'}, {"epsilon", U'ε'}, {"zeta", U'ζ'},
      {"eta", U'η'}, {"theta", U'θ'}, {"iota", U'ι'}, {"kappa", U'κ'}, {"lambda", U'λ'}, {"mu", U'μ'},
      {"nu", U'ν'}, {"xi", U'ξ'}, {"pi", U'π'}, {"rho", U'ρ'}, {"sigma", U'σ'}, {"tau", U'τ'},
      {"upsilon", U'υ'}, {"phi", U'φ'}, {"chi", U'χ'}, {"psi", U'ψ'}, {"omega", U'ω'},
      {"Gamma", U'Γ'}, {"Delta", U'Δ'}, {"Theta", U'Θ'}, {"Lambda", U'Λ'}, {"Pi", U'Π'}, {"Sigma", U'Σ'},
      {"Phi", U'Φ'}, {"Psi", U'Ψ'}, {"Omega", U'Ω'},
      {"parallel", U'∥'}, {"perp", U'⊥'}, {"times", U'×'}, {"cdot", U'·'}, {"circ", U'°'}, {"to", U'→'},
      {"pm", U'±'}, {"approx", U'≈'}, {"le", U'≤'}, {"ge", U'≥'}, {"infty", U'∞'}, {"sqrt", U'√'},
  };
  return m;
}

}  // namespace

std::string markup_symbol(std::string_view name) {
  const auto it = symbols().find(std::string(name));
  if (it == symbols().end()) return {};
  const char32_t c = it->second;  // all in the Basic Multilingual Plane: two or three bytes
  std::string out;
  if (c < 0x800) {
    out += char(0xC0 | (c >> 6)), out += char(0x80 | (c & 0x3F));
  } else {
    out += char(0xE0 | (c >> 12)), out += char(0x80 | ((c >> 6) & 0x3F)), out += char(0x80 | (c & 0x3F));
  }
  return out;
}

Typesetter::Typesetter(std::shared_ptr<const Font> primary, std::shared_ptr<const Font> fallback, std::shared_ptr<const Font> bold)
    : primary_(std::move(primary)), fallback_(std::move(fallback)), bold_(std::move(bold)) {
  if (!primary_) throw FontError("a typesetter needs a font");
}

Typesetter Typesetter::standard() {
  // DejaVu is a dependency (fonts-dejavu-core): missing, it is named with its package.
  const auto dejavu = [](const std::filesystem::path& p) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      throw FontError(p.string() + " is missing: install DejaVu Sans (apt-get install fonts-dejavu-core)");
    return std::make_shared<const Font>(p);
  };
  static const std::shared_ptr<const Font> sans = dejavu(default_font_path());
  static const std::shared_ptr<const Font> japanese = [] {
    const auto p = japanese_font_path();
    return p.empty() ? nullptr : std::make_shared<const Font>(p);
  }();
  static const std::shared_ptr<const Font> bold = dejavu(bold_font_path());
  return Typesetter(sans, japanese, bold);
}

std::vector<Typesetter::Run> Typesetter::layout(std::string_view utf8, const TextStyle& style) const {
  const std::u32string text = decode_utf8(utf8);
  for (char32_t c : text)  // a text is one line: a tab or a newline would draw as a box
    if (c < 0x20 || (c >= 0x7f && c < 0xa0)) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "U+%04X", unsigned(c));
      throw FontError(std::string("text holds the control character ") + buf + "; a text is one line, without tabs");
    }
  std::vector<Run> runs{{{}, style.size, 0}};
  if (!style.markup) {
    runs[0].text = text;
    return runs;
  }
  const float small = style.size * 0.7f;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char32_t c = text[i];
    const auto symbol_at = [&](std::size_t& j) -> char32_t {  // after a backslash at j
      std::string name;
      std::size_t k = j + 1;
      while (k < text.size() && ((text[k] >= 'a' && text[k] <= 'z') || (text[k] >= 'A' && text[k] <= 'Z'))) name += char(text[k++]);
      if (name.empty() && k < text.size()) return j = k, text[k];  // \_ \^ \\ and the like
      const auto it = symbols().find(name);
      if (name == "vec") throw FontError("\\vec takes its letters in braces: \\vec{v}");
      if (it == symbols().end()) throw FontError("unknown symbol \\" + name + " in text");
      j = k - 1;
      return it->second;
    };
    if (c == '\\' && text.compare(i + 1, 4, U"vec{") == 0) {  // a vector, in bold: \vec{v}, \vec{e}_{x}
      Run r{{}, style.size, 0, true};
      std::size_t j = i + 5;
      for (; j < text.size() && text[j] != '}'; ++j) {
        if (text[j] == '{' || text[j] == '_' || text[j] == '^') throw FontError("\\vec{...} holds letters and symbols only: \\vec{r}_{\\perp}, not \\vec{r_{\\perp}}");
        r.text += text[j] == '\\' ? symbol_at(j) : text[j];
      }
      if (j >= text.size()) throw FontError("unclosed { in text markup");
      if (r.text.empty()) throw FontError("\\vec{} holds no letter: \\vec{v}");
      i = j;
      runs.push_back(std::move(r));
      runs.push_back({{}, style.size, 0});
    } else if (c == '\\') {
      runs.back().text += symbol_at(i);
    } else if ((c == '_' || c == '^') && i + 1 < text.size()) {
      Run r{{}, small, c == '_' ? -0.22f * style.size : 0.38f * style.size};
      std::size_t j = i + 1;
      if (text[j] == '{') {
        for (++j; j < text.size() && text[j] != '}'; ++j) {
          if (text[j] == '{') throw FontError("markup groups do not nest: x^{2} is one, x^{a^{b}} is not");
          r.text += text[j] == '\\' ? symbol_at(j) : text[j];
        }
        if (j >= text.size()) throw FontError("unclosed { in text markup");
      } else {
        r.text += text[j] == '\\' ? symbol_at(j) : text[j];
      }
      i = j;
      runs.push_back(std::move(r));
      runs.push_back({{}, style.size, 0});
    } else {
      runs.back().text += c;
    }
  }
  return runs;
}

const Font& Typesetter::font_for(char32_t c, bool bold) const {
  if (bold && bold_ && (bold_->has_glyph(c) || c <= ' ')) return *bold_;
  if (primary_->has_glyph(c) || c <= ' ') return *primary_;
  if (fallback_ && fallback_->has_glyph(c)) return *fallback_;
  if (c >= 0x3000 && !fallback_)
    throw FontError("Japanese text needs a CJK font: install fonts-ipafont-gothic (apt-get install fonts-ipafont-gothic)");
  char buf[16];
  std::snprintf(buf, sizeof buf, "U+%04X", unsigned(c));
  throw FontError(std::string("no font has the character ") + buf);
}

namespace {

// Kana and kanji (和字 in JIS X 4051), not Japanese punctuation, which carries its own space.
bool wa(char32_t c) {
  return (c >= 0x3041 && c <= 0x30FF && c != 0x30FB) || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x4E00 && c <= 0x9FFF) ||
         c == 0x3005 || (c >= 0xFF66 && c <= 0xFF9F);
}
// Latin letters, digits, Greek and the signs that stand in formulas (欧字): with their
// superscript and subscript digits (|q|², q₁), combining accents (q̄) and ASCII brackets (L(q)).
bool latin(char32_t c) {
  return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= 0xC0 && c <= 0x24F && c != 0xD7 && c != 0xF7) ||
         (c >= 0x391 && c <= 0x3C9) || c == 0xB0 || c == 0xD7 || c == 0x2212 || c == 0x2032 || c == 0x2016 || c == 0x22A5 || c == '|' ||
         c == 0xB2 || c == 0xB3 || c == 0xB9 || (c >= 0x2070 && c <= 0x209F) || (c >= 0x300 && c <= 0x36F) || c == '(' || c == ')' ||
         c == '[' || c == ']' || c == 0x27E9 || c == 0x2225;
}

// The characters of a number and its unit sign: set solid against Japanese, as the article
// and Japanese books set numerals with their counters (1つ, 2倍, 4分の1, 90°回す).
bool numeral(char32_t c) { return (c >= '0' && c <= '9') || c == '.' || c == 0xB0 || c == '%' || c == 0x2032; }

}  // namespace

// Between Japanese and Latin text a quarter em of space, as JIS X 4051 sets 和欧文間 (the
// scene writes no space there): "q₁の" is set "q₁ の" with a quarter em, not a word space.
// Numerals are the exception: "4°離れた" and "2倍" are set solid.
template <class F> float Typesetter::walk(const std::vector<Run>& runs, F&& f) const {
  float pen = 0;
  char32_t before = 0;        // the previous character, across runs
  bool before_number = false;  // ... a numeral on the baseline (x^{2}'s 2 is a formula's)
  for (const Run& r : runs) {
    int prev = -1;
    const Font* prev_font = nullptr;
    for (char32_t c : r.text) {
      const bool number = numeral(c) && r.rise == 0;
      if (before && ((wa(before) && latin(c) && !number) || (latin(before) && !before_number && wa(c)))) pen += 0.25f * r.size;
      before = c, before_number = number;
      const Font& font = font_for(c, r.bold);
      const auto& fi = *font.impl_;
      const int g = stbtt_FindGlyphIndex(&fi.info, int(c));
      if (prev >= 0 && prev_font == &font) pen += float(stbtt_GetGlyphKernAdvance(&fi.info, prev, g)) * fi.scale(r.size);
      f(fi, g, pen, r);
      int advance, lsb;
      stbtt_GetGlyphHMetrics(&fi.info, g, &advance, &lsb);
      pen += float(advance) * fi.scale(r.size);
      prev = g, prev_font = &font;
    }
  }
  return pen;
}

TextExtent Typesetter::measure(std::string_view utf8, const TextStyle& style) const { return extent(layout(utf8, style)); }

TextExtent Typesetter::extent(const std::vector<Run>& runs) const {
  TextExtent e;
  e.width = walk(runs, [](const Font::Impl&, int, float, const Run&) {});
  const auto& pi = *primary_->impl_;
  for (const Run& r : runs) {
    e.ascent = std::max(e.ascent, float(pi.ascent) * pi.scale(r.size) + r.rise);
    e.descent = std::max(e.descent, -float(pi.descent) * pi.scale(r.size) - r.rise);
  }
  return e;
}

// The glyphs of a text laid out in an upright coverage buffer, with the buffer point that
// sits on the anchor and the bounds of the ink in the buffer.
struct Typesetter::Inked {
  std::vector<float> cov;
  int bw = 0, bh = 0, pad = 0;
  float bx = 0, by = 0;                // the anchor, in buffer pixels
  int ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;  // ink bounds (coverage above kInk), empty when ix1 <= ix0
  static constexpr float kInk = 0.1f;  // fainter antialiased fringes are no ink a reader sees
};

Typesetter::Inked Typesetter::ink(std::string_view utf8, const TextStyle& style) const {
  const std::vector<Run> runs = layout(utf8, style);  // laid out once, measured and drawn
  const TextExtent e = extent(runs);
  Inked k;
  // The anchor's offset from the start of the baseline, in the text's own frame.
  const float ax = style.halign == HAlign::Left ? 0 : (style.halign == HAlign::Center ? e.width / 2 : e.width);
  const float ay = style.valign == VAlign::Baseline ? 0
                   : style.valign == VAlign::Top    ? -e.ascent
                   : style.valign == VAlign::Bottom ? e.descent
                                                    : (e.descent - e.ascent) / 2;
  const bool halo = style.halo > 0 && style.angle == 0;
  k.pad = 2 + (halo ? int(std::ceil(style.halo)) + 1 : 0);
  k.bw = int(std::ceil(e.width)) + 2 * k.pad, k.bh = int(std::ceil(e.ascent + e.descent)) + 2 * k.pad;
  if (k.bw <= 2 * k.pad || k.bh <= 2 * k.pad) return k;
  k.cov.assign(std::size_t(k.bw) * std::size_t(k.bh), 0.0f);
  const float baseline = float(k.pad) + std::ceil(e.ascent);
  walk(runs, [&](const Font::Impl& fi, int g, float x, const Run& r) {
    const float pen = float(k.pad) + x;
    const float origin = std::floor(pen);
    const int phase = std::clamp(int(std::lround((pen - origin) * 4)), 0, 3);  // quarter-pixel positions
    const auto& glyph = fi.glyph(g, r.size, phase);
    const int gx = int(origin) + glyph.x0, gy = int(std::lround(baseline - r.rise)) + glyph.y0;
    for (int y = 0; y < glyph.h; ++y)
      for (int xx = 0; xx < glyph.w; ++xx) {
        const int px = gx + xx, py = gy + y;
        if (px < 0 || py < 0 || px >= k.bw || py >= k.bh) continue;
        float& dst = k.cov[std::size_t(py) * std::size_t(k.bw) + std::size_t(px)];
        dst = std::min(1.0f, dst + glyph.alpha[std::size_t(y) * std::size_t(glyph.w) + std::size_t(xx)] / 255.0f);
      }
  });
  k.ix0 = k.bw, k.iy0 = k.bh;
  for (int y = 0; y < k.bh; ++y)
    for (int x = 0; x < k.bw; ++x)
      if (k.cov[std::size_t(y) * std::size_t(k.bw) + std::size_t(x)] > Inked::kInk)
        k.ix0 = std::min(k.ix0, x), k.iy0 = std::min(k.iy0, y), k.ix1 = std::max(k.ix1, x + 1), k.iy1 = std::max(k.iy1, y + 1);
  k.bx = float(k.pad) + ax, k.by = baseline + ay;
  return k;
}

// Where a laid-out text's ink lands on the canvas with its anchor at `at`: upright, whole
// pixels; rotated, the bounds of the turned ink rectangle.
static TextRecord ink_record(const Typesetter::Inked& k, Vec2f at, const TextStyle& style) {
  TextRecord r;
  if (k.ix1 <= k.ix0) return r;
  if (style.angle == 0) {
    const int ox = int(std::lround(at.x - k.bx)), oy = int(std::lround(at.y - k.by));
    r.x0 = float(ox + k.ix0), r.y0 = float(oy + k.iy0), r.x1 = float(ox + k.ix1), r.y1 = float(oy + k.iy1);
    r.halo = std::max(style.halo, style.room);
    return r;
  }
  const float ca = std::cos(style.angle), sa = std::sin(style.angle);
  r.x0 = r.y0 = 1e30f, r.x1 = r.y1 = -1e30f;
  for (const auto& [u, v] : {std::pair{k.ix0, k.iy0}, {k.ix1, k.iy0}, {k.ix0, k.iy1}, {k.ix1, k.iy1}}) {
    // The inverse of the sampling below: buffer (u, v) to canvas.
    const float du = float(u) - k.bx, dv = float(v) - k.by;
    const float x = at.x + ca * du + sa * dv, y = at.y - sa * du + ca * dv;
    r.x0 = std::min(r.x0, x), r.y0 = std::min(r.y0, y), r.x1 = std::max(r.x1, x), r.y1 = std::max(r.y1, y);
  }
  return r;
}

TextRecord Typesetter::ink_box(Vec2f at, std::string_view utf8, const TextStyle& style) const {
  TextRecord r = ink_record(ink(utf8, style), at, style);
  r.text = std::string(utf8);
  return r;
}

// The contrast of a text's ink against what it is drawn on (WCAG 2's ratio): its halo's
// colour where it has one, else the canvas under its ink box before it is drawn, taken as
// the median luminance of those pixels (a thin line through the box is not its background),
// read on a grid of at most about 256 of them, so that every text drawn costs little.
// An ink of opacity below 1 is first blended over that background, as it is drawn.
static float ink_contrast(const Canvas& canvas, const TextRecord& r, const TextStyle& style) {
  float under = 0;
  if (style.halo > 0 && style.angle == 0) {
    under = relative_luminance(style.halo_color);
  } else {
    const int xa = std::max(0, int(std::floor(r.x0))), ya = std::max(0, int(std::floor(r.y0)));
    const int xb = std::min(canvas.width(), int(std::ceil(r.x1))), yb = std::min(canvas.height(), int(std::ceil(r.y1)));
    if (xb <= xa || yb <= ya) return 0;
    const int step = std::max(1, int(std::sqrt(double(xb - xa) * double(yb - ya) / 256)));
    std::vector<float> luminance;
    for (int y = ya; y < yb; y += step)
      for (int x = xa; x < xb; x += step) luminance.push_back(relative_luminance(canvas.pixel(x, y)));
    const auto middle = luminance.begin() + std::ptrdiff_t(luminance.size() / 2);
    std::nth_element(luminance.begin(), middle, luminance.end());
    under = *middle;
  }
  const float a = std::clamp(style.paint.opacity, 0.0f, 1.0f);
  return contrast_ratio(relative_luminance(style.paint.color) * a + under * (1 - a), under);
}

void Typesetter::draw(Canvas& canvas, Vec2f at, std::string_view utf8, const TextStyle& style) const {
  const Inked k = ink(utf8, style);
  if (k.cov.empty()) return;
  {
    TextRecord record = ink_record(k, at, style);
    record.contrast = ink_contrast(canvas, record, style);
    const Canvas::Clip c = canvas.clip();
    record.clip_x0 = c.x0, record.clip_y0 = c.y0, record.clip_x1 = c.x1, record.clip_y1 = c.y1;
    record.text = std::string(utf8);
    canvas.note_text(std::move(record));
  }
  const int bw = k.bw, bh = k.bh;
  const std::vector<float>& cov = k.cov;
  const float bx = k.bx, by = k.by;
  const bool halo = style.halo > 0 && style.angle == 0;
  const float ca = std::cos(style.angle), sa = std::sin(style.angle);
  if (style.angle == 0) {  // upright: place whole pixels, no resampling
    const int ox = int(std::lround(at.x - bx)), oy = int(std::lround(at.y - by));
    if (halo) {  // the coverage dilated by a disc of radius halo, its rim antialiased
      const float r = style.halo;
      const int reach = int(std::ceil(r)) + 1, side = 2 * reach + 1;
      std::vector<float> disc(std::size_t(side) * std::size_t(side));  // the disc's weight at each offset, once
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx)
          disc[std::size_t(dy + reach) * std::size_t(side) + std::size_t(dx + reach)] = std::clamp(r + 1 - std::hypot(float(dx), float(dy)), 0.0f, 1.0f);
      // Which pixels have ink within reach at all (a box max, rows then columns): the
      // others have no halo, and blend_pixel would draw nothing there.
      std::vector<std::uint8_t> row_near(std::size_t(bw) * std::size_t(bh)), near(row_near.size());
      for (int y = 0; y < bh; ++y) {
        const float* row = &cov[std::size_t(y) * std::size_t(bw)];
        int last = -(1 << 20);  // the last inked x seen, scanning right; then left
        for (int x = 0; x < bw + reach; ++x) {
          if (x < bw && row[x] > 0) last = x;
          if (x - reach >= 0 && x - reach < bw && x - last <= 2 * reach) row_near[std::size_t(y) * std::size_t(bw) + std::size_t(x - reach)] = 1;
        }
      }
      for (int x = 0; x < bw; ++x) {
        int last = -(1 << 20);
        for (int y = 0; y < bh + reach; ++y) {
          if (y < bh && row_near[std::size_t(y) * std::size_t(bw) + std::size_t(x)]) last = y;
          if (y - reach >= 0 && y - reach < bh && y - last <= 2 * reach) near[std::size_t(y - reach) * std::size_t(bw) + std::size_t(x)] = 1;
        }
      }
      for (int y = 0; y < bh; ++y)
        for (int x = 0; x < bw; ++x) {
          if (!near[std::size_t(y) * std::size_t(bw) + std::size_t(x)]) continue;
          float h = 0;
          for (int dy = -reach; dy <= reach && h < 1; ++dy) {
            const int sy = y + dy;
            if (sy < 0 || sy >= bh) continue;
            const float* row = &cov[std::size_t(sy) * std::size_t(bw)];
            const float* weight = &disc[std::size_t(dy + reach) * std::size_t(side)];
            // Coverage and weights are >= 0, so un-inked pixels add nothing: no branch.
            for (int dx = std::max(-reach, -x); dx <= std::min(reach, bw - 1 - x); ++dx)
              h = std::max(h, row[x + dx] * weight[dx + reach]);
          }
          canvas.blend_pixel(ox + x, oy + y, style.halo_color, h * style.paint.opacity);
        }
    }
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x)
        canvas.blend_pixel(ox + x, oy + y, style.paint.color, cov[std::size_t(y) * std::size_t(bw) + std::size_t(x)] * style.paint.opacity);
    return;
  }
  // Rotated: each canvas pixel samples the upright buffer (bilinear), a quarter turn exactly.
  const float reach = std::hypot(float(bw), float(bh));
  for (int y = int(std::floor(at.y - reach)); y <= int(std::ceil(at.y + reach)); ++y)
    for (int x = int(std::floor(at.x - reach)); x <= int(std::ceil(at.x + reach)); ++x) {
      if (x < 0 || y < 0 || x >= canvas.width() || y >= canvas.height()) continue;
      const float dx = float(x) + 0.5f - at.x, dy = float(y) + 0.5f - at.y;
      // Screen y points down, so counter-clockwise on screen is (cos, -sin).
      const float u = ca * dx - sa * dy + bx - 0.5f, v = sa * dx + ca * dy + by - 0.5f;
      const int u0 = int(std::floor(u)), v0 = int(std::floor(v));
      if (u0 < -1 || v0 < -1 || u0 >= bw || v0 >= bh) continue;
      const float fu = u - float(u0), fv = v - float(v0);
      const auto tap = [&](int i, int j) {
        return (i < 0 || j < 0 || i >= bw || j >= bh) ? 0.0f : cov[std::size_t(j) * std::size_t(bw) + std::size_t(i)];
      };
      const float c = (tap(u0, v0) * (1 - fu) + tap(u0 + 1, v0) * fu) * (1 - fv) +
                      (tap(u0, v0 + 1) * (1 - fu) + tap(u0 + 1, v0 + 1) * fu) * fv;
      canvas.blend_pixel(x, y, style.paint.color, c * style.paint.opacity);
    }
}

// The bytes of the character at text[i]: its UTF-8 sequence, or the one byte of a broken one
// (passed on as it is: the typesetter refuses it).
namespace {
std::size_t char_length(const std::string& text, std::size_t i) { return std::max<std::size_t>(1, utf8_length(text, i)); }
}  // namespace

std::string markup_html(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '_' || c == '^') && i + 1 < text.size()) {
      std::string inner;
      if (text[i + 1] == '{') {
        const std::size_t end = text.find('}', i + 2);
        inner = text.substr(i + 2, end == std::string::npos ? std::string::npos : end - i - 2);
        i = end == std::string::npos ? text.size() : end;
      } else {  // one character, however many bytes it takes (q_é), or one symbol (q_\theta, q_\_)
        std::size_t n = char_length(text, i + 1);
        if (text[i + 1] == '\\' && i + 2 < text.size()) {
          std::size_t k = i + 2;
          while (k < text.size() && std::isalpha(static_cast<unsigned char>(text[k]))) ++k;
          n = k > i + 2 ? k - i - 1 : 1 + char_length(text, i + 2);
        }
        inner = text.substr(i + 1, n), i += n;
      }
      const char* tag = c == '_' ? "sub" : "sup";
      out += std::string("<") + tag + ">" + markup_html(inner) + "</" + tag + ">";
    } else if (c == '\\' && text.compare(i + 1, 4, "vec{") == 0) {  // a vector: bold, as the typesetter sets it
      const std::size_t end = text.find('}', i + 5);
      out += "<b>" + markup_html(text.substr(i + 5, end == std::string::npos ? std::string::npos : end - i - 5)) + "</b>";
      i = end == std::string::npos ? text.size() : end;
    } else if (c == '\\' && i + 1 < text.size()) {
      std::size_t k = i + 1;
      while (k < text.size() && std::isalpha(static_cast<unsigned char>(text[k]))) ++k;
      const std::string name = text.substr(i + 1, k - i - 1);
      if (name.empty()) {  // \_ \^ \\ and the like: the character itself, whole
        const std::size_t n = char_length(text, i + 1);
        out += html_escape(text.substr(i + 1, n)), i += n;
        continue;
      }
      const std::string symbol = markup_symbol(name);  // the typesetter's own table
      out += symbol.empty() ? html_escape(name) : symbol;
      i = k - 1;
    } else {
      out += html_escape(std::string(1, c));
    }
  }
  return out;
}


}  // namespace kaiten
