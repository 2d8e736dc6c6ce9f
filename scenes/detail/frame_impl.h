// kaiten scenes, inside FrameRenderer: the state a scene's frames share (layout, a rasterizer a
// panel, plots' and trails' whole curves) and its parts, one file each:
//
//   frame.cpp      the layout, the texts checked, a frame: panels rendered and pasted, titles, caption
//   plots.cpp      a plot panel's curves, drawn up to the frame's t
//   overlays.cpp   marks and texts over the panels: in 3D, depth-tested, or in a plane
//   faces.cpp      the axis cubes' face names, upright over their faces
//   stills.cpp     the composed still: its ghosts' marks, the turns' arrows, the poses' numbers
//
// Internal: not installed, included only by those files.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "../frame.h"
#include "../load.h"
#include "renderer/draw/figure.h"
#include "renderer/draw/marks.h"

namespace kaiten::scenes {

namespace detail {

inline Vec3f to_f(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }
inline Mat4f to_f(const Mat4d& m) {
  Mat4f f;
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t r = 0; r < 4; ++r) f.cols[c][r] = float(m.cols[c][r]);
  return f;
}
inline Vec3d transform_point(const Mat4d& m, const Vec3d& p) {
  const Vec4d v = m * Vec4d{p.x, p.y, p.z, 1};
  return {v.x, v.y, v.z};
}

// A point of an overlay where its object puts it, then dropped onto the plane through the
// object's origin with unit normal `onto` (zero: left where it is).
inline Vec3d placed(const Mat4d& frame_of, const Vec3d& p, const Vec3d& onto) {
  const Vec3d w = transform_point(frame_of, p);
  if (onto == Vec3d{0, 0, 0}) return w;
  return w - onto * dot(w - transform_point(frame_of, {0, 0, 0}), onto);
}

inline Camera camera_for(const CameraSpec& c, float aspect) {
  return c.orthographic ? Camera::orthographic(to_f(c.eye), to_f(c.target), to_f(c.up), float(c.half_height), aspect, float(c.near), float(c.far))
                        : Camera::perspective(to_f(c.eye), to_f(c.target), to_f(c.up), float(c.fov), aspect, float(c.near), float(c.far));
}

// An axis cube's face name waiting for the frame's marks (faces.cpp).
struct FaceName {
  const char* name;
  Canvas::Clip clip;  // its panel
  struct Spot {
    Vec2f at;                 // the anchor
    TextStyle style;          // size and ink
    Canvas::Clip patch;       // the pixels its letters stand on
    std::vector<Vec3f> face;  // those pixels before the marks
  };
  std::vector<Spot> spots;  // where on its face it may go, best first
};

}  // namespace detail

struct FrameRenderer::Impl {
  const Scene& scene;
  Layout layout;
  bool bare = false;  // one untitled panel, no caption: it fills the canvas
  Typesetter text = Typesetter::standard();
  std::vector<Renderer> renderers;  // one a panel, sized to it
  std::vector<CameraSpec> cameras;  // one a panel, as it renders (scenes/framing.h)
  std::vector<CameraSpec> still_cameras;  // one a panel, as the composed still renders it
  std::vector<std::string> warnings;  // what the views' cameras get wrong, a line each
  std::vector<Image> panel_images;
  std::vector<TextRecord> last_texts;  // what the frame rendered last wrote, for its layout check
  std::vector<MarkRecord> last_marks;  // and the overlays' marks it drew
  // The letters of the axes overlays drawn so far in the frame, placed with the labels.
  std::vector<std::pair<const Overlay*, std::vector<LabelRequest>>> axis_letters;
  std::vector<std::optional<Plot>> plots;                                 // a plot panel's whole curves
  std::map<const Overlay*, std::vector<std::pair<double, Vec3f>>> trails;  // a trail's whole path, with t

  bool composing = false;  // drawing the composed still: its ghosts, turns, numbers and caption
  double now = 0;          // the t of the frame being drawn: where a moving camera is

  float px(float v) const { return float(v * scene.pixel_scale); }  // a size in pixels, at the scene's scale

  Impl(const Scene& s, int threads);  // the layout, a rasterizer a panel, the texts checked
  // The frame; with as_image false only drawn (its texts noted), and an empty Image returned.
  Image render(int frame, bool as_image = true);
  void draw_caption_strip(Canvas& canvas, int frame);

  // frame.cpp
  void check_text() const;
  std::string where(const TextRecord& r) const;
  View view_of(std::size_t panel) const;
  View render_panel(std::size_t p, const std::vector<Mat4d>& world);
  // A ghost's pose is fixed, and so is its panel's camera unless it moves: rendered once
  // (each frame, under a moving camera), with its depth.
  struct Ghost {
    Image image;
    std::vector<float> depth;
  };
  std::map<std::pair<const Overlay*, bool>, Ghost> ghosts;  // by the ghost and whether the still's camera saw it
  const Ghost& ghost_of(const Overlay& ov, std::size_t p, const View& view);
  bool in_ghost(const Overlay& ov, std::size_t object) const;
  bool has_still_ghosts(int object) const;
  void draw_ghosts(Canvas& canvas, std::size_t p, const View& view);
  // The ghost a mark stands by: the one whose marks are being drawn (carrying), else one of
  // its object's drawn now with the same shift as the mark's (none: null).
  const Overlay* carrying = nullptr;
  const Overlay* ghost_beside(const Overlay& ov) const;
  // A panel's view whose depth is the scene's and, nearer, that ghost's: a mark by a ghost is
  // hidden where the ghost hides it.
  std::vector<float> beside_depth;
  View view_beside(std::size_t panel, const Overlay* ghost);
  // faces.cpp: the axis cubes' face names, planned before the marks and drawn after them
  std::vector<detail::FaceName> face_names;  // the frame's, between plan_face_names and draw_face_names
  void plan_face_names(const Canvas& canvas, std::size_t p, const View& view, const std::vector<Mat4d>& world);
  void plan_cube_names(const Canvas& canvas, std::span<const View> views, const Mesh& cube, const Mat4f& world_from_model, float opacity);
  void draw_face_names(Canvas& canvas);
  // plots.cpp
  const Plot& full_plot(std::size_t p);
  void object_curves(const Panel& panel, Plot& plot, double& top);
  void draw_plot_panel(Canvas& canvas, std::size_t p, double t);
  // overlays.cpp
  void draw_overlays(Canvas& canvas, int frame, const std::vector<Mat4d>& world);
  // Each panel's key: the marks given a `key`, with samples of their strokes, in the corner
  // of the panel the scene chose, at body-text size.
  void draw_keys(Canvas& canvas, int frame);
  // at: the t of the pose `world` holds, when it is not the frame's (a ghost's marks)
  void draw_overlay(Canvas& canvas, const Overlay& source, int frame, const std::vector<Mat4d>& world, std::optional<double> at = {});
  void draw_plane_overlay(Canvas& canvas, const Overlay& ov, const Overlay& source, int frame, const Mat4d& frame_of, const TextStyle& style);
  const std::vector<std::pair<double, Vec3f>>& trail_path(const Overlay& ov);
  Mat4d frame_at(const Overlay& ov, double t, const std::vector<Mat4d>& world) const;
  Overlay scaled(const Overlay& o) const;
  std::vector<Solid> solids_in(std::size_t panel, const std::vector<Mat4d>& world) const;
  std::string mark_name(const Overlay& ov) const;
  void draw_axis_letters(Canvas& canvas);
  bool shown(const Overlay& ov) const;
  void draw_label(Canvas& canvas, std::size_t panel, Vec2f anchor, const std::string& words, const TextStyle& style, Vec2f offset,
                  bool leader = false);
  Frame2D plane_frame(std::size_t p) const;
  // stills.cpp
  struct StillPose {
    int object = -1;
    const Overlay* ghost = nullptr;  // null: the object's final pose, at the still's t
    const GhostStill* mark = nullptr;
  };
  std::vector<Mat4d> ghost_world(const Overlay& ghost) const;
  Quatd pose_orientation(int ghost, int object) const;
  void draw_ghost_marks(Canvas& canvas, const Overlay& ghost, int frame);
  std::vector<Vec3d> pose_points(int object, const std::vector<Mat4d>& world, bool tips) const;
  double pose_reach(int object, const std::vector<Mat4d>& world) const;
  Box pose_box(std::size_t panel, int object, const std::vector<Mat4d>& world) const;
  Box screen_box(std::size_t panel, const std::vector<Vec3d>& points) const;
  bool has_meshes(int object) const;
  std::optional<std::pair<Vec2f, Vec2f>> step_arrow(std::size_t panel, int object, const std::vector<Mat4d>& before, const std::vector<Mat4d>& now,
                                                    std::span<const Vec2f> before_turn, std::span<const Vec2f> now_turn) const;
  std::map<const GhostStill*, std::vector<Vec2f>> turn_outlines;  // the composed still's turn arrows on the screen, by pose
  void draw_step(Canvas& canvas, const StillPose& pose, const std::vector<Mat4d>& world, int frame, bool words);
  std::vector<Vec2f> draw_turn(Canvas& canvas, const View& view, const Vec3d& centre, const Quatd& from, const Quatd& to, double reach,
                 const std::optional<Vec3f>& color, const Vec3d& away);
  void draw_number(Canvas& canvas, std::size_t panel, const Box& box, int number, Vec3f disc, float side);  // side: +1 right, −1 left
  Vec3d pose_centre(const StillPose& pose, int frame) const;
  void draw_still_pose(Canvas& canvas, const StillPose& pose, int frame, bool words, const std::vector<Vec3d>& others);
  void draw_still_poses(Canvas& canvas, int frame, bool words);
};

}  // namespace kaiten::scenes
