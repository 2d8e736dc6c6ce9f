// kaiten renderer: text, through stb_truetype.
//
// UTF-8 in; DejaVu Sans by default (fonts-dejavu-core, at its Debian path), with IPA
// Gothic (fonts-ipafont-gothic) as the fallback for what DejaVu lacks, such as Japanese.
// Sizes are in pixels (the em height); glyphs are rasterized once per size and quarter-
// pixel position and cached, kerned pairwise, and blended in linear light like every
// other mark.
//
// A small math markup, on unless turned off: x_1 or x_{tot} lowers a subscript, x^2 or
// x^{-1} raises a superscript, and \name gives a symbol: Greek letters (\theta, \phi,
// \pi, \Omega ...), \parallel (∥), \perp (⊥), \times, \cdot, \circ (°), \to (→). Write
// \_ , \^ and \\ for the characters themselves.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "canvas.h"

namespace kaiten {

struct FontError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One TrueType font file.
class Font {
 public:
  // Throws FontError naming the file.
  explicit Font(const std::filesystem::path& path);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool has_glyph(char32_t c) const;
  struct Impl;

 private:
  friend class Typesetter;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

// The fonts kaiten finds on a Debian machine.
std::filesystem::path default_font_path();   // DejaVu Sans
std::filesystem::path bold_font_path();      // DejaVu Sans Bold: vectors, \vec{v}
std::filesystem::path japanese_font_path();  // IPA Gothic; empty when not installed

enum class HAlign : std::uint8_t { Left, Center, Right };
enum class VAlign : std::uint8_t { Top, Middle, Baseline, Bottom };

struct TextStyle {
  float size = 16;  // pixels per em
  Paint paint{{0.02f, 0.02f, 0.02f}, 1};
  HAlign halign = HAlign::Left;
  VAlign valign = VAlign::Baseline;
  float angle = 0;  // radians, counter-clockwise as seen on the screen
  bool markup = true;
  // A band of this colour, `halo` pixels wide, drawn round the glyphs first, so a label stays
  // legible where it crosses a line or a mark (0: none; upright text only).
  float halo = 0;
  Vec3f halo_color{1, 1, 1};
  // Pixels round the ink kept clear of other texts, as a halo is, but with nothing drawn there
  // (what the caller draws under the text: a numbered disc); the noted halo is the larger.
  float room = 0;
};

struct TextExtent {
  float width = 0;    // advance width of the whole string, kerning included
  float ascent = 0;   // above the baseline (positive)
  float descent = 0;  // below the baseline (positive)
};

// Lays out and draws text with a primary font and an optional fallback.
class Typesetter {
 public:
  Typesetter(std::shared_ptr<const Font> primary, std::shared_ptr<const Font> fallback = nullptr, std::shared_ptr<const Font> bold = nullptr);
  // DejaVu Sans with IPA Gothic behind it when installed, and DejaVu Sans Bold for vectors
  // (markup \vec{v}, as the article means its v, r and n). Throws FontError when DejaVu is
  // missing (naming the package).
  static Typesetter standard();

  TextExtent measure(std::string_view utf8, const TextStyle& style) const;
  // Draw with the anchor at `at` (canvas pixels). Throws FontError when a character is in
  // neither font (for Japanese without IPA Gothic, naming the package to install).
  // The canvas notes it (Canvas::texts) with its ink bounds.
  void draw(Canvas& canvas, Vec2f at, std::string_view utf8, const TextStyle& style) const;
  // Where draw() would put the text's ink (its clip left empty): for placing labels.
  TextRecord ink_box(Vec2f at, std::string_view utf8, const TextStyle& style) const;

  struct Inked;  // a text's glyphs in an upright coverage buffer

  struct Run;  // a stretch of text at one size and baseline offset

 private:
  std::vector<Run> layout(std::string_view utf8, const TextStyle& style) const;
  Inked ink(std::string_view utf8, const TextStyle& style) const;
  TextExtent extent(const std::vector<Run>& runs) const;
  // The font that draws c: the primary (the bold one in a \vec{} group), else the fallback;
  // throws FontError when neither has it.
  const Font& font_for(char32_t c, bool bold = false) const;
  // Walk the glyphs of laid-out runs, kerned, calling f(font, glyph index, pen x, run) at
  // each glyph's origin; returns the total advance.
  template <class F> float walk(const std::vector<Run>& runs, F&& f) const;
  std::shared_ptr<const Font> primary_, fallback_, bold_;
};

// UTF-8 to code points; throws FontError on malformed input.
std::u32string decode_utf8(std::string_view text);

// The character a markup symbol stands for, as UTF-8 ("theta" gives "θ"); empty when the
// markup has no such symbol. For writing the same texts elsewhere (the gallery's HTML).
std::string markup_symbol(std::string_view name);
// kaiten's text markup as HTML: q_{1} and x^{2} as sub- and superscripts, \theta and its kin
// as the characters the typesetter draws for them (the figures' gallery).
std::string markup_html(const std::string& text);

}  // namespace kaiten
