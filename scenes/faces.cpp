// kaiten scenes, the axis cube's face names: each written upright on the screen over its face.
// A letter turned with its face lies sideways or shrinks to a smear; upright, sized to the face
// as it is seen, it reads at a glance. Two steps: before the marks, the places on each face a
// name may go, with the face as shaded there (its ink is chosen against that); after them,
// the largest of those places no mark crossed (a line in front of the face crosses it, often
// at its centre: a cube's own axes leave it there). The names are texts of the layout, so the
// labels placed after them keep clear of them: a label over a name hides which face it is.
#include <algorithm>
#include <cmath>
#include <span>

#include "detail/frame_impl.h"
#include "models.h"

namespace kaiten::scenes {

using namespace detail;

namespace {

// A face turned further from the eye than this (the cosine of the angle between its normal
// and the direction to the eye) shows no name. Beyond 78° its outline on the screen is under
// a fifth of its area face-on, a sliver beside the faces the reader sees: a name there would
// read as the neighbour's. (Most faces turned that far have too little room for a name
// anyway: kMinSize.)
constexpr float kMinFacing = 0.2f;
// A name spans at most this much of the room its face leaves round its place on the screen,
// so it stays clear of the face's dark edge and its neighbours.
constexpr float kFill = 0.55f;
// The names' sizes in pixels at scale 1: under 13 the strokes of "+" and "−" are thinner than
// a pixel and grey out; over 40 a name outweighs the figure's own labels.
constexpr float kMinSize = 13, kMaxSize = 40;
// The ink: the one of these with the higher contrast against the face as it is shaded there.
// WCAG 2.x asks 4.5:1 of text; black and white give at least 4.58:1 on any colour (they
// change places at a luminance of 0.179), and nothing less dark than black does: near-black
// at 0.004 leaves faces from 0.18 to 0.19 with neither. A halo of the other ink keeps the
// rare name whose face, as shaded under it, spans that middle.
constexpr Vec3f kDarkInk{0, 0, 0}, kLightInk{1, 1, 1};
constexpr float kContrast = 4.6f;  // 4.5 and a margin for the 8-bit rounding of the image
// The most of a name's patch marks may cover for it still to be written there, cutting them:
// a dot or a stroke's tip is a few hundredths; a line of 2 or 3 pixels across a small name a
// sixth or more.
constexpr float kMostCrossed = 0.06f;
// Where on its face a name may go, first to last: its centre, then 0.4 of the way to each
// edge's middle, then to each corner.
constexpr float kSpotReach = 0.4f;

// Where face k of an axis cube is on the screen: its outline, its centre, and how squarely it
// faces the eye (kMinFacing).
struct SeenFace {
  Vec3f world[4], world_centre, towards;  // towards: the unit direction to the eye
  Vec2f corners[4];
  float facing = 0, half_width = 0;
};

std::optional<SeenFace> seen_face(const View& view, const Mesh& cube, const Mat4f& world_from_model, int k) {
  SeenFace f;
  Vec3f* corners = f.world;
  Vec3f centre{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    corners[i] = transform_point(world_from_model, cube.positions[std::size_t(4 * k + i)]);
    centre = centre + corners[i] * 0.25f;
    const auto p = view.project(corners[i]);
    if (!p) return std::nullopt;
    f.corners[i] = p->canvas;
  }
  const Vec3f outward = normalize(cross(corners[1] - corners[0], corners[3] - corners[0]));  // counter-clockwise from outside
  // Towards the eye: from the face to the eye, or along the view axis when orthographic (its
  // projection's last row is (0, 0, 0, 1), a perspective's (0, 0, -1, 0)).
  const Mat4f& v = view.camera.view_from_world;
  const Vec3f back{v(2, 0), v(2, 1), v(2, 2)};  // the camera's +Z in the world: it looks down -Z
  const bool orthographic = view.camera.clip_from_view(3, 2) == 0;
  const Vec3f towards = orthographic ? back : normalize(view.camera.eye - centre);
  f.facing = dot(outward, towards);
  f.world_centre = centre, f.towards = towards, f.half_width = length(corners[1] - corners[0]) / 2;
  return f;
}

// The largest s for which a box of half extents (a s, b s) about `at` lies inside the face's
// outline: each edge's distance from `at` over the box's reach towards that edge.
float room(const SeenFace& f, Vec2f at, float a, float b) {
  float s = 1e30f;
  for (int i = 0; i < 4; ++i) {
    const Vec2f p = f.corners[i], q = f.corners[(i + 1) % 4];
    const Vec2f e = q - p;
    if (!(length(e) > 1e-6f)) continue;
    const Vec2f n = normalize(Vec2f{-e.y, e.x});
    const float d = std::abs(dot(at - p, n));
    s = std::min(s, d / (a * std::abs(n.x) + b * std::abs(n.y)));
  }
  return s;
}

// The pixels of a patch of the canvas, row by row.
std::vector<Vec3f> pixels_in(const Canvas& canvas, const Canvas::Clip& r) {
  std::vector<Vec3f> px;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) px.push_back(canvas.pixel(x, y));
  return px;
}

// Dark or light ink, whichever keeps the higher worst contrast over the face's pixels as they
// are shaded, with a halo of the other where neither reaches kContrast.
void ink_over(const std::vector<Vec3f>& face, TextStyle& style, float halo) {
  float darkest = 1, lightest = 0;
  for (const Vec3f& c : face) darkest = std::min(darkest, relative_luminance(c)), lightest = std::max(lightest, relative_luminance(c));
  const float dark = contrast_ratio(relative_luminance(kDarkInk), darkest), light = contrast_ratio(relative_luminance(kLightInk), lightest);
  const bool use_dark = dark >= light;
  style.paint = {use_dark ? kDarkInk : kLightInk, 1};
  if (std::max(dark, light) < kContrast) style.halo = halo, style.halo_color = use_dark ? kLightInk : kDarkInk;
}

TextStyle name_style(float size) {
  TextStyle style;
  style.markup = false, style.halign = HAlign::Center, style.valign = VAlign::Middle, style.size = size;
  return style;
}

// A place on face f for its name: as large as the face leaves room for there (within [lo, hi]
// pixels, whole pixels so the glyph cache stays small over an animation), inside the panel and
// not behind another object; none where the room is under lo. `unit`: the name's ink at size
// 100 about its anchor.
std::optional<FaceName::Spot> spot_on(const Canvas& canvas, const Typesetter& text, std::span<const View> views, const SeenFace& f,
                                      const Vec3f& where, const char* name, const TextRecord& unit, float lo, float hi) {
  const View& view = views.front();
  const auto p = view.project(where);
  if (!p) return std::nullopt;
  // Not behind another object: tested a tenth of the face's half width off it towards the eye,
  // since a face seen at a slant changes depth by pixels within a pixel.
  const auto lifted = view.project(where + f.towards * (0.1f * f.half_width));
  for (const View& v : views)
    if (!lifted || !v.visible(int(std::floor(lifted->canvas.x)), int(std::floor(lifted->canvas.y)), lifted->depth)) return std::nullopt;
  FaceName::Spot s;
  s.style = name_style(100);
  const float w = (unit.x1 - unit.x0) / 100, h = (unit.y1 - unit.y0) / 100;
  if (!(w > 0 && h > 0)) return std::nullopt;
  s.style.size = std::min(hi, std::floor(kFill * room(f, p->canvas, w / 2, h / 2)));
  if (s.style.size < lo) return std::nullopt;
  // Anchored so that the ink's own centre is on the spot (the anchor is the line's middle).
  s.at = p->canvas - Vec2f{(unit.x0 + unit.x1) / 200, (unit.y0 + unit.y1) / 200} * s.style.size;
  const TextRecord ink = text.ink_box(s.at, name, s.style);
  const float halo = std::max(1.0f, s.style.size / 12);
  s.patch = {int(std::floor(ink.x0 - halo)), int(std::floor(ink.y0 - halo)), int(std::ceil(ink.x1 + halo)), int(std::ceil(ink.y1 + halo))};
  if (s.patch.x0 < view.x || s.patch.y0 < view.y || s.patch.x1 > view.x + view.width || s.patch.y1 > view.y + view.height) return std::nullopt;
  s.face = pixels_in(canvas, s.patch);
  ink_over(s.face, s.style, halo);
  return s;
}

}  // namespace

// Where the names of an axis cube placed by `world_from_model` may go, over the faces that
// face the eye and are in view in every one of `views` (the first the one it is seen
// through), and the faces there as shaded: read before the marks. `opacity` fades them (a ghost's).
void FrameRenderer::Impl::plan_cube_names(const Canvas& canvas, std::span<const View> views, const Mesh& cube, const Mat4f& world_from_model, float opacity) {
  const View& view = views.front();
  for (int k = 0; k < 6; ++k) {
    const auto f = seen_face(view, cube, world_from_model, k);
    if (!f || f->facing < kMinFacing) continue;  // turned away, or seen too nearly edge-on
    FaceName n;
    n.name = axis_cube_face_name(k);
    n.clip = {view.x, view.y, view.x + view.width, view.y + view.height};
    std::vector<Vec3f> wheres{f->world_centre};
    for (int e = 0; e < 4; ++e) wheres.push_back(lerp(f->world_centre, (f->world[e] + f->world[(e + 1) % 4]) * 0.5f, kSpotReach));
    for (int e = 0; e < 4; ++e) wheres.push_back(lerp(f->world_centre, f->world[e], kSpotReach));
    const TextRecord unit = text.ink_box({0, 0}, n.name, name_style(100));
    for (const Vec3f& w : wheres)
      if (auto s = spot_on(canvas, text, views, *f, w, n.name, unit, px(kMinSize), px(kMaxSize))) {
        s->style.paint.opacity = opacity;
        if (opacity < 1) s->style.halo = 0;  // a ghost's names are as faint as it is
        n.spots.push_back(std::move(*s));
      }
    if (!n.spots.empty()) face_names.push_back(std::move(n));
  }
}

// The names of panel p's axis cubes as the frame has them.
void FrameRenderer::Impl::plan_face_names(const Canvas& canvas, std::size_t p, const View& view, const std::vector<Mat4d>& world) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (const Object& o = scene.objects[i]; o.panel == int(p) && o.axis_cube && o.mesh) plan_cube_names(canvas, std::span(&view, 1), *o.mesh, to_f(world[i]), 1);
}

// Each planned name at the largest of its places no mark has crossed since (the first of
// equals: its centre before the others). Where every place was crossed, at the least crossed
// with a band of its face's colour that cuts the marks round its letters (as a label's halo
// does), if that is a little (kMostCrossed); else none: a name printed over a line is not read.
void FrameRenderer::Impl::draw_face_names(Canvas& canvas) {
  for (const FaceName& n : face_names) {
    const FaceName::Spot* best = nullptr;
    float least = 2;
    for (const FaceName::Spot& s : n.spots) {
      const std::vector<Vec3f> now = pixels_in(canvas, s.patch);
      std::size_t crossed = 0;
      for (std::size_t j = 0; j < now.size(); ++j) {  // a mark over the face
        const Vec3f d = now[j] - s.face[j];
        crossed += std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > 0.02f;
      }
      const float part = float(crossed) / float(std::max<std::size_t>(1, now.size()));
      if (part < least || (part == 0 && s.style.size > best->style.size)) best = &s, least = part;  // of the clear ones, the largest
    }
    if (!best || least > kMostCrossed) continue;
    TextStyle style = best->style;
    if (least > 0 && style.halo == 0) {
      Vec3f mean{0, 0, 0};
      for (const Vec3f& c : best->face) mean = mean + c / float(best->face.size());
      style.halo = std::max(1.0f, style.size / 12), style.halo_color = mean;
    }
    canvas.set_clip(n.clip.x0, n.clip.y0, n.clip.x1, n.clip.y1);
    // Part of its face, as a letter printed on it: a ring or a trail in front of the cube
    // crosses the name as it crosses the face, no mark of the layout's to keep off.
    canvas.set_owner({"", "", {}, true});
    text.draw(canvas, best->at, n.name, style);
    canvas.clear_owner();
  }
  canvas.reset_clip();
  face_names.clear();
}

}  // namespace kaiten::scenes
