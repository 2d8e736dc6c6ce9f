// kaiten renderer: the 2D canvas that figures are drawn on, in linear light.
//
// Coordinates are pixels, x right, y down, pixel (i, j) the square [i, i+1) x [j, j+1).
// Shapes are anti-aliased by exact coverage: the area of the shape inside each pixel,
// computed by signed-area accumulation (the method of font-rs and stb_truetype's second
// rasterizer), which is exact for any simple polygon. A wide line is its rectangle, as the
// OpenGL specification defines a wide anti-aliased line; caps and joins are discs and
// wedges added to it. The segments' rectangles of one mark add up (clamped at full), so
// segments that abut share a pixel exactly; joins and caps combine by the larger coverage,
// so where they overlap the rectangles nothing darkens twice.
//
// Colours are linear RGB with an opacity; compositing is "over" in linear light. The
// canvas becomes an 8-bit image only at the end, in the encoding asked for. A transparent
// canvas (Canvas::transparent) keeps an alpha a pixel too: its colours are premultiplied
// while it is drawn on, so "over" is the same sum, and are divided out again when it becomes
// an image, whose alpha is straight as PNG's is.
#pragma once

#include <algorithm>

#include <span>
#include <string>
#include <vector>

#include "../io/color.h"
#include "../io/image.h"
#include "../../math/vec.h"

namespace kaiten {

struct Paint {
  Vec3f color{0, 0, 0};  // linear RGB
  float opacity = 1;
};

// The relative luminance of a linear RGB colour (WCAG 2.x: its sRGB decoding is our linear light).
inline float relative_luminance(Vec3f c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
// The WCAG 2.x contrast ratio of two luminances, 1 to 21: (lighter + 0.05) / (darker + 0.05).
inline float contrast_ratio(float a, float b) { return (std::max(a, b) + 0.05f) / (std::min(a, b) + 0.05f); }

enum class Cap : std::uint8_t { Butt, Round, Square };
enum class Join : std::uint8_t { Round, Miter, Bevel };

struct Stroke {
  float width = 2;  // pixels
  Paint paint;
  Cap cap = Cap::Round;
  Join join = Join::Round;
  std::vector<float> dash;  // on, off, on, off... lengths in pixels; empty = solid
  float dash_offset = 0;
};

inline Stroke solid_stroke(float width, Vec3f color, float opacity = 1, Cap cap = Cap::Round) {
  Stroke s;
  s.width = width, s.paint = {color, opacity}, s.cap = cap;
  return s;
}

// A coverage mask over a rectangle of the canvas: what a mark covers, before it is painted.
class Coverage {
 public:
  Coverage() = default;
  Coverage(int x0, int y0, int width, int height);
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return w_; }
  int height() const { return h_; }
  bool empty() const { return w_ <= 0 || h_ <= 0; }
  float at(int x, int y) const { return cov_[std::size_t(y - y0_) * std::size_t(w_) + std::size_t(x - x0_)]; }
  float& at(int x, int y) { return cov_[std::size_t(y - y0_) * std::size_t(w_) + std::size_t(x - x0_)]; }
  double total() const;  // the covered area in square pixels

  // How a polygon's coverage joins what is already there.
  enum class Combine : std::uint8_t {
    Max,  // the larger: for pieces that overlap (joins, caps, discs)
    Add,  // the sum, clamped at 1: for pieces that abut (the segments of one line)
  };
  // Add a polygon (any orientation) with exact coverage; `weight` scales it (a fading
  // trail, a hidden part of a 3D mark).
  void add_polygon(std::span<const Vec2f> points, float weight = 1, Combine combine = Combine::Max);
  // Combine another coverage (inside this one's rectangle) pixel by pixel.
  void combine(const Coverage& other, Combine how);

 private:
  int x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;
  std::vector<float> cov_;
  std::vector<float> acc_;  // scratch for the accumulation
};

// The pieces of a stroked polyline, convex polygons: the segments' rectangles (which abut)
// and the joins and caps (which overlap them). Dashes split the polyline first.
struct StrokePieces {
  std::vector<std::vector<Vec2f>> bodies, extras;
  bool empty() const { return bodies.empty() && extras.empty(); }
  void add_to(Coverage& coverage, float weight = 1) const;
};
// Where pieces can land, in pixels: dashes are made only inside it (a dashed line a million
// pixels long outside the canvas costs nothing), the pattern's phase kept as if they were all.
struct Window {
  float x0 = -1e30f, y0 = -1e30f, x1 = 1e30f, y1 = 1e30f;
};
StrokePieces stroke_pieces(std::span<const Vec2f> polyline, const Stroke& stroke, bool closed, const Window& window = {});
// A circle as a polygon fine enough that its area is within 1e-4 of the true one.
std::vector<Vec2f> circle_polygon(Vec2f centre, float radius);
// A disc of `radius` with a hole: its outer `width` pixels only (the whole disc where the
// width reaches the centre), as one polygon whose inner loop runs the other way round.
std::vector<Vec2f> ring_polygon(Vec2f centre, float radius, float width);

// A text as drawn on a canvas: the bounds of its ink (the pixels its glyphs cover), how far
// its halo reaches past them, and the clip it was drawn under, kept so a layout can be
// checked and labels placed clear of what is already written (renderer/draw/layout.h).
struct TextRecord {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // ink bounds, pixels; empty (x1 <= x0) for blank text
  float halo = 0;
  int clip_x0 = 0, clip_y0 = 0, clip_x1 = 0, clip_y1 = 0;
  std::string text;  // as written, markup included
  // The marks it may print over: its own overlay's (a label's leader, an axis's letter) and
  // those it names (a label's `for`); it is kept off every other (Canvas::MarkOwner).
  std::string owner;
  std::vector<std::string> names;
  // Written on a rendered surface (an axis cube's face name): the marks in front of the
  // surface cross it as they cross the surface, and it names them all.
  bool surface = false;
  // WCAG 2's contrast ratio of its ink against what it was drawn on (Typesetter::draw): its
  // halo's colour where it has one, else the canvas under it just before (0: not drawn).
  float contrast = 0;
  bool empty() const { return !(x1 > x0 && y1 > y0); }
};

// A mark as drawn on a canvas, noted so labels can be kept off it and a layout checked
// (renderer/draw/layout.h): the pixels one paint of it darkened clearly (see kInked), as a
// mask over their bounding rectangle, and the overlay it belongs to. The pixels themselves,
// not a stroke's outline, so what a mark really shows counts: dashes, a hidden part left
// out, a head, a fading tail only where it is still strong.
struct MarkRecord {
  std::string name;  // the overlay's: what a label names with `for`
  std::string kind;  // "line", "arrow", "arc", "trail", ...: for messages
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<std::uint8_t> inked;  // row by row, 1 where the mark shows
  // A pixel counts as the mark's where it paints at least this much of its colour: a faint
  // tail (a quarter) or a faded hidden part (a fifth) is background a label can sit on.
  static constexpr float kInked = 0.3f;
  bool at(int x, int y) const {
    return x >= x0 && y >= y0 && x < x0 + width && y < y0 + height && inked[std::size_t(y - y0) * std::size_t(width) + std::size_t(x - x0)];
  }
  // How many of its pixels lie in the rectangle [x0, x1) x [y0, y1) (rounded out to pixels).
  int count_in(float x0, float y0, float x1, float y1) const;
};

class Canvas {
 public:
  Canvas(int width, int height, Vec3f background = {1, 1, 1});
  // A canvas with nothing on it: alpha 0 everywhere. `background` is the colour it is taken
  // to lie over where a colour is asked of it (pixel(): a label's contrast, its halo).
  static Canvas transparent(int width, int height, Vec3f background);
  // The decoded pixels of an 8-bit image (e.g. a rendered scene) as a canvas. An image with
  // alpha lies over white, unless `keep_alpha`: then the canvas is transparent and keeps it
  // (lying over `background` where a colour is asked of it).
  static Canvas from_image(Image image, Encoding encoding, bool keep_alpha = false, Vec3f background = {1, 1, 1});

  int width() const { return w_; }
  int height() const { return h_; }
  bool is_transparent() const { return transparent_; }
  // The colour a pixel shows: on a transparent canvas, as it lies over its background colour.
  Vec3f pixel(int x, int y) const;

  // Paint a coverage mask: each pixel moves towards the colour by coverage x opacity.
  void paint(const Coverage& coverage, const Paint& paint);

  void fill_polygon(std::span<const Vec2f> points, const Paint& paint);
  void fill_rect(float x, float y, float width, float height, const Paint& paint);
  void fill_circle(Vec2f centre, float radius, const Paint& paint, float ring = 0);  // ring > 0: ring_polygon
  void stroke(std::span<const Vec2f> polyline, const Stroke& stroke, bool closed = false);
  // Paste an 8-bit image (a rendered panel), decoded from `encoding`; alpha blends.
  void blit(const Image& image, int x, int y, Encoding encoding);
  // Put an 8-bit image in place of what is under it, alpha and all (a transparent canvas's
  // rendered panel, whose clear background is to stay clear as an opaque one covers).
  void put(const Image& image, int x, int y, Encoding encoding);
  // Composite a linear RGB image with a coverage in [0, 1] per pixel (glyphs, ghosts).
  void blend_pixel(int x, int y, const Vec3f& color, float alpha);
  // Marks land only inside [x0, x1) x [y0, y1) (cut to the canvas) until the clip is reset:
  // a panel's marks stay in the panel. blit() ignores it.
  void set_clip(int x0, int y0, int x1, int y1);
  void reset_clip() { set_clip(0, 0, w_, h_); }
  struct Clip {
    int x0, y0, x1, y1;
  };
  Clip clip() const { return {clip_x0_, clip_y0_, clip_x1_, clip_y1_}; }

  // Every text drawn on the canvas, in order (Typesetter::draw notes each), with the
  // current owner's names.
  void note_text(TextRecord record);
  const std::vector<TextRecord>& texts() const { return texts_; }

  // Whose marks are drawn: while an owner with a name is set, every paint() notes a
  // MarkRecord of it, and every text noted takes its name and the names it gives (the
  // marks its texts may print over). A figure's overlays set it; what is drawn without one
  // (panels, a plane's axes and grid, a rendered view) is no mark.
  struct MarkOwner {
    std::string name, kind;
    std::vector<std::string> names;
    bool surface = false;  // its texts are written on a rendered surface (TextRecord::surface)
  };
  void set_owner(MarkOwner owner) { owner_ = std::move(owner); }
  void clear_owner() { owner_ = {}; }
  const MarkOwner& owner() const { return owner_; }
  const std::vector<MarkRecord>& marks() const { return marks_; }

  // The 8-bit image. A canvas made from an image decodes it lazily, block by block, where
  // marks are drawn; untouched blocks are copied back as they were (in the same encoding),
  // so marks cost in proportion to what they cover, not to the frame.
  Image to_image(Encoding encoding) const;
  // The same, reusing the source image's memory (the canvas is left without it).
  Image release_image(Encoding encoding);

 private:
  static constexpr int kBlock = 32;
  Vec3f& at(int x, int y);  // decodes the pixel's block first if need be
  std::vector<Vec3f>& block(int bx, int by) const;
  float& alpha_at(int x, int y);  // a transparent canvas's; the pixel's block decoded first
  void encode_into(Image& out, Encoding encoding, bool keep_untouched) const;
  void encode_straight(const std::vector<Vec3f>& block, const std::vector<float>& alpha, int bx, int by, Image& out, Encoding encoding) const;
  int w_, h_, blocks_x_ = 0;
  int clip_x0_ = 0, clip_y0_ = 0, clip_x1_, clip_y1_;  // the whole canvas unless set
  mutable std::vector<std::vector<Vec3f>> blocks_;  // kBlock x kBlock each; empty until decoded
  Image source_;                                    // the image a canvas was made from, if any
  Vec3f background_{1, 1, 1};                       // without one: the colour of untouched blocks
  Encoding source_encoding_ = Encoding::Srgb;
  bool source_opaque_ = true;
  bool transparent_ = false;
  mutable std::vector<std::vector<float>> alphas_;  // a transparent canvas's, block by block as blocks_
  std::vector<TextRecord> texts_;
  MarkOwner owner_;
  std::vector<MarkRecord> marks_;
  void note_mark(const Coverage& coverage, const Paint& paint);
};

// The bounding box of points, grown by `pad` and cut to the canvas: the coverage a mark needs.
Coverage coverage_for(std::span<const Vec2f> points, float pad, int canvas_width, int canvas_height);

}  // namespace kaiten
