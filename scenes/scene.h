// kaiten scenes: a scene as the loader leaves it — complete, checked, in the units of the
// code (radians, linear RGB, pixels). docs/reference/scenes.md documents the TOML it comes from.
//
// Time: t runs from 0 at the first frame to 1 at the last (frame i of n is t = i / (n - 1));
// key times are in the same t. A track's keys drive any number of objects, each with its
// own interpolation, which is how "Euler angles against slerp" is one scene.
//
// Objects form a hierarchy: world_from_model(object) = world_from_model(parent) *
// translate(position) * rotate(orientation at t) * scale(scale), so a fan's head turns with
// its stand and a gimbal's inner ring with the outer ones.
#pragma once

#include <algorithm>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../math/interpolate.h"
#include "../renderer/draw/figure.h"
#include "../renderer/raster/mesh.h"
#include "../renderer/raster/raster.h"
#include "../renderer/raster/texture.h"

namespace kaiten::scenes {

// "file:line:column: what is wrong, and what was expected".
struct SceneError : WholeMessage {
  using WholeMessage::WholeMessage;
};

enum class Interpolation : std::uint8_t {
  Euler,  // linear in the angles of a named convention: the path the article warns about
  Slerp,  // the great-circle arc (shortest unless `long`)
  Nlerp,  // the same arc at uneven speed
  Squad,  // Shoemake's spline through all the keys, C1 in the key index (so in t when keys are evenly spaced)
  File,   // as a glTF track's file samples its keys (STEP, LINEAR as slerp, CUBICSPLINE): gltf.h
};
enum class Easing : std::uint8_t { Linear, EaseIn, EaseOut, EaseInOut };

struct Key {
  double t = 0;
  Quatd rotation;                 // unit
  std::optional<Vec3d> euler;     // radians, when the key was written as Euler angles
  std::optional<EulerConvention> convention;
};

struct GltfMotion;
struct Track {
  std::string name;
  std::vector<Key> keys;  // at least one, in increasing t
  // A track read from a glTF animation's channels for one node: its rotation keys above at
  // t = time / the animation's last time (the node's rest rotation where it has none), and the
  // channels themselves, which Interpolation::File samples. Its translation and scale move
  // the object whatever the interpolation (scenes/tracks.h).
  std::shared_ptr<const GltfMotion> file;
};

// How one object follows a track.
struct Motion {
  int track = -1;  // index into Scene::tracks; -1 = a fixed orientation
  Quatd fixed;
  Interpolation interpolation = Interpolation::Slerp;
  EulerConvention convention;  // Interpolation::Euler: the angles interpolated
  Arc arc = Arc::Shortest;
  Easing easing = Easing::Linear;
};

struct CameraSpec {
  bool orthographic = false;
  Vec3d eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fov = radians(40.0);  // vertical, perspective
  double half_height = 2;      // orthographic
  double near = 0.1, far = 100;
  // camera.fit: placed to show these objects (and those under them) over the whole timeline,
  // or every object of its panel (fit_scene); the direction of view and up stay (scenes/framing.h).
  std::vector<int> fit;
  bool fit_scene = false;
  double margin = 0.1;       // fit: room round the fitted sphere, a fraction of its radius
  bool depth_given = false;  // near or far given: fit keeps them
  // The camera's move over the timeline, as a rig about the target: its eye and up turned
  // by the track's orientation at t (camera.track, with the object's interpolations), then by
  // camera.turn's angle times the eased t about its axis, and its distance to the target
  // scaled from dolly[0] at t = 0 to dolly[1] at t = 1 (scenes/tracks.h, camera_at).
  Motion motion;                   // track -1: none
  Vec3d turn_axis{0, 1, 0};
  double turn_angle = 0;           // radians over the whole timeline
  double dolly_from = 1, dolly_to = 1;
  // A fitted camera's planes, as fit set them round the sphere it framed: that sphere's radius
  // with the room they leave (0: the planes are as given, and a move keeps them).
  double fit_reach = 0;
  // The planes fit places round that sphere, seen from `distance`: fit_camera's, and a moving
  // fitted camera's at each distance of its move.
  void place_fitted_planes(double distance) { near = std::max({distance - fit_reach, 1e-3 * distance, 1e-6}), far = distance + fit_reach; }
  bool moves() const { return motion.track >= 0 || turn_angle != 0 || dolly_from != 1 || dolly_to != 1; }
};

// What a plot panel shows along the timeline, for each of its objects (degrees).
enum class Quantity : std::uint8_t {
  AngularSpeed,    // how fast the orientation turns, degrees per second
  AngleFromStart,  // the rotation angle from the orientation at t = 0
  AngleToEnd,      // the rotation angle still to go to the orientation at t = 1
  Deviation,       // the angle from slerp(orientation at 0, orientation at 1) at the same t
  Travelled,       // the angle turned so far, step by step (the path's arc length up to t)
};

enum class PanelKind : std::uint8_t {
  View,   // a 3D view of its objects through a camera
  Plot,   // a quantity of some objects along the timeline, and given numbers
  Plane,  // a 2D coordinate system: the world's XY plane seen from +Z, x right, y up
};

// A plane panel's coordinate system.
struct PlaneSpec {
  double x0 = -2, x1 = 2, y0 = -2, y1 = 2;  // the range shown (equal scales: circles stay round)
  double grid = 1;                           // grid lines and ticks every `grid` units (0: none)
  bool ticks = true;                         // numbers along the axes
  bool axes = true;                          // the x and y axes (false: a blank sheet for text and marks)
  std::string x_label = "x", y_label = "y";
  bool unit_circle = false;
};

// A plot panel's axis: how it spaces its numbers, what it spans, the ticks the scene chose.
struct PlotAxis {
  Scale scale = Scale::Linear;
  std::optional<std::array<double, 2>> range;  // none: the timeline (x, with objects), else the data's
  std::vector<Tick> ticks;                     // empty: round numbers
  std::vector<std::string> ticks_at;           // "file:line:col" of each tick's label, for messages about its text
};

// Given numbers in a plot panel, drawn whole on every frame (beside or instead of objects' curves).
struct DataSeries {
  std::string label, label_at;  // the legend's name (empty: not listed) and where it was written
  std::vector<std::array<double, 2>> points;
  std::optional<Vec3f> color;   // none: the plot's next colour
  float width = 2.5f;           // pixels (at scale 1)
  std::vector<float> dash;      // on, off pixels; empty: solid
  bool marks = false;           // a dot at each point
  bool values = false;          // each point's y written beside it
  int decimals = -1;            // of those values (-1: three significant digits of the largest)
};

// A horizontal (y = at) or vertical (x = at) line across a plot panel, listed in its legend.
struct PlotLine {
  ReferenceLine line;    // its stroke's width and dashes in pixels at scale 1
  std::string label_at;  // where its label was written
};

struct Panel {
  std::string name, title;
  std::string title_at;   // "file:line:col" of the title, for messages about its text
  PanelKind kind = PanelKind::View;
  CameraSpec camera;      // View
  std::optional<CameraSpec> still_camera;  // View: the composed still's, with room for its poses (none: `camera`)
  PlaneSpec plane;        // Plane
  Vec3f background{0.93f, 0.94f, 0.96f};
  Quantity quantity = Quantity::AngularSpeed;  // Plot
  std::vector<int> series;                     // Plot: the objects, one curve each
  std::string plot_x_label, plot_y_label;      // Plot: the axes' names (empty: "t" and the quantity's unit, with objects)
  PlotAxis plot_x, plot_y;                     // Plot: scales, ranges, chosen ticks
  std::vector<DataSeries> data;                // Plot: given numbers
  std::vector<PlotLine> lines;                 // Plot: reference lines
  Corner key_corner = Corner::TopLeft;         // View, Plane: where the key to its marks goes (overlays' `key`)
  // View: a ground under its objects (panel.ground), at their lowest point over the timeline
  // or at ground_y, with a contact shadow; its object is Object::ground.
  bool ground = false;
  std::optional<double> ground_y;
  Vec3f ground_color{0.80f, 0.81f, 0.83f};
  bool plot() const { return kind == PanelKind::Plot; }
};

struct Object {
  std::string name;
  std::string label;  // how a plot's legend names it (empty: by its name)
  int panel = 0;
  std::shared_ptr<const Mesh> mesh;        // null: shape "none", a frame that carries children and overlays
  std::shared_ptr<const Texture> texture;  // what material.texture points at (the axis cube's colours)
  bool axis_cube = false;                  // shape "axis_cube": its faces' names written over them (scenes/faces.cpp)
  bool solid = false;                      // a closed built-in shape, which marks.inside = "pierced" lines do not cross
  bool ground = false;                     // a panel's ground (Panel::ground): no fit frames it, it casts no shadow
  Vec3d position{0, 0, 0}, scale{1, 1, 1};
  Material material;
  Cull cull = Cull::Back;
  int parent = -1;  // index into Scene::objects, always earlier than this one
  Motion motion;
};

enum class OverlayKind : std::uint8_t { Trail, Axes, Arrow, Line, Point, Label, Text, Arc, Gimbal, Ghost };

// How the part of a mark in a view that lies behind the scene's objects is drawn.
enum class Hidden : std::uint8_t {
  Dashed,   // lines in dashes, as technical drawings draw hidden edges; points and labels faded
  Faded,    // faint
  Dropped,  // not at all
};

// What a line shows of the part of it that runs inside a solid (Object::solid) of its view.
enum class Inside : std::uint8_t {
  AsHidden,  // what any hidden part shows (Hidden): dashed or faded across the face in front of it
  Pierced,   // nothing: a dot where it passes through a face in view, and the inside left out
};

// What a ghost of a composed still adds (FigureInfo::still): a small circled number beside it,
// in the order of the still's moments, and the curved arrow of the turn that led to its pose.
struct GhostStill {
  bool only = false;   // drawn on the composed still, never on an animation's frames
  int number = 0;      // ① ② ③ ...: its place in the still's sequence (0: none)
  // The turn from the pose before (the one of the ghost before, or of the object at t = 0) to
  // this one, drawn as a short arc with a head round its axis through the object's centre.
  bool turn = false;
  std::optional<Vec3f> turn_color;  // none: by its axis, X red, Y green, Z blue (others violet)
  int before = -1;     // the overlay index of the ghost before (-1: the object at t = 0)
  // A storyboard's order: a straight arrow on the screen from the pose before (the ghost
  // before; none for the first) to this one, between the two, with these words on it (empty:
  // none), so poses that stand side by side read as one object turning, not as several moved.
  bool step = false;
  std::string step_words, step_at;  // step_at: "file:line:col", for messages about the words
};

struct Overlay {
  OverlayKind kind = OverlayKind::Text;
  // What labels name it by (`for`) and check-layout calls it; empty: "overlay[N]", its place
  // in the file. Its marks are noted on the canvas under it (Canvas::MarkOwner).
  std::string name;
  // Label, Text: the overlays whose marks it may print over (it names them: r⊥ beside its
  // arrow); it is kept off every other's, as off other texts.
  std::vector<std::string> for_marks;
  int panel = 0;          // Text: -1 = the whole canvas
  int object = -1;        // bound to this object's frame (Trail, Axes, Arrow, Label)
  Vec3d point{1, 0, 0};   // Trail: the point in the object's model space; Label: where
  Vec3d from{0, 0, 0}, to{1, 0, 0};  // Arrow, in the object's model space (or world)
  // Arrow, Line, Point, Label: a point, once turned and moved with its object, dropped
  // perpendicularly onto the plane through the object's origin with this unit normal (in the
  // world, or its parent's frame): a rotating vector's component in that plane. Zero: not
  // dropped. The components r⊥ cos θ and v sin θ of a turning vector are drawn so.
  Vec3d point_onto{0, 0, 0}, from_onto{0, 0, 0}, to_onto{0, 0, 0};
  double length = 1.5;    // Axes
  double radius = 1.2;    // Arc, Gimbal
  EulerConvention convention;  // Gimbal: the rings of this sequence
  // Gimbal: the rings turned by the angles the object's euler interpolation runs through (as
  // keyed), rather than by its orientation decomposed (where 200° reads 20°, and at lock a
  // turn of one ring may show as another's).
  bool interpolated = false;
  Stroke stroke = solid_stroke(3, {0.1f, 0.3f, 0.8f});
  bool on_top = false;    // drawn over the scene instead of depth-tested
  // Where it is drawn: on every frame and the still (Both), on the composed still alone (Still:
  // what only a still of several moments needs, such as the long way of Fig 10's −q), or on
  // the animation's frames alone (Frames: what the still draws otherwise).
  enum class Show : std::uint8_t { Both, Still, Frames } show = Show::Both;
  bool long_way = false;  // Arc: the other way round, past 180°
  Hidden hidden = Hidden::Dashed;  // depth-tested: what shows of the part behind the scene
  Inside inside = Inside::AsHidden;  // Axes, Arrow, Line, depth-tested: the part inside a solid (default: Scene::inside)
  // In a plane, with an object: its orientation quaternion as a point of the plane of 1 and
  // one of i, j, k (1 = the component of that axis: "wz" is 3). The object's frame there is
  // multiplication by the complex number w + (that component) i: [1, 0] lands on (w, z),
  // [0, 1] on (-z, w). A turn about z by φ is then the point at φ/2, and slerp and nlerp of
  // quaternions are those of 2D unit vectors (the article's Fig 13). 0: the object's own frame.
  int quaternion = 0;
  // Trail, Point in a plane, with an object: the point's place in the world drawn at its
  // longitude and latitude in degrees (x east from 0 to 360 about +Y, from +Z towards +X;
  // y north, +Y the pole): a route on a globe as a latitude-longitude map shows it.
  bool lonlat = false;
  int marks = 0;          // Line: this many evenly spaced points along it, its ends included (0: none)
  bool spokes = false;    // Trail with dots: a thin line from the object's origin to each dot
  bool head = false;      // Trail: an arrowhead at its newest point, the way it moves
  bool one_color = false; // Axes: all three in the overlay's colour (the scene gave one), not X red, Y green, Z blue
  double when = 0;        // Ghost: the t of the pose shown (its object and the objects under it,
                          // faded by `opacity`, hidden where the scene at this t is in front; a
                          // still's ghost with the arrows, lines, points and arcs bound to them);
                          // a pinned label or point: the t whose pose of its object places it
  std::optional<Quatd> pose;  // Ghost: its object's own rotation instead of the one its motion gives at `when`
  GhostStill still;       // Ghost: drawn on the composed still only, numbered, with its turn
  bool pinned = false;    // Label, Point with a `t`: placed by its object at `when`, not at the frame's t
  Vec3d shift{0, 0, 0};   // Ghost: moved this far in the world, to stand beside the object rather than in it
  std::string key;        // a mark's entry in its panel's key (empty: none), drawn with its stroke
  std::string key_at;     // "file:line:col" of the key, for messages about its words
  std::string text;       // Label, Text: with {placeholders}
  Vec2f at{0, 0};         // Text: pixels from the panel's (or canvas's) top-left
  float size = 16;
  HAlign halign = HAlign::Left;
  int samples = 0;        // Trail: points along the whole timeline (0 = one a frame)
  float dot = 5;          // Point (and a dotted trail): radius in pixels
  bool dots = false;      // Trail: a dot at each sample instead of a line (where the samples fall)
  float tail = 0.25f;     // Trail in a view: the opacity of its oldest point, rising to 1 at its newest
  Vec2f offset{0, 0};     // Label: pixels from where the point lands (right, down)
  bool leader = false;    // Label: a thin line back to the point even where the author put it
  float ring = 0;         // Point, Trail dots: each dot a ring this wide (pixels); 0: a disc
  float halo = 2.5f;      // Label: pixels of the panel's background round its letters, over the lines it crosses (0: none)
  std::string at_source;  // "file:line:col" of the overlay, for messages about its text
};

// What a gallery says of a scene ([figure]): its title, a sentence on what it shows, and the
// figures of the article it belongs to, and which frame of an animation stands for it.
struct FigureInfo {
  std::string title, summary, article;
  // The figure's point in one sentence, printed in the image under the caption after the
  // article's figure number ("Fig 13 · ..."), with {placeholders}; empty: none.
  std::string takeaway, takeaway_at;
  double poster = 1;  // an animation's still for print and the gallery: the frame nearest this t
  int poster_frame(int frames) const { return int(std::lround(poster * double(frames - 1))); }
  // A composed still ([figure] still, an [[object]]'s still): the poster frame with ghosts of
  // other moments (Ghost overlays with GhostStill::only), numbered in order, the final pose
  // solid, numbered after them; its caption says no "t = ..." (it shows no one moment).
  struct Still {
    bool composed = false;            // some ghost is the still's: FrameRenderer::render_still draws them
    std::string caption, caption_at;  // the still's caption, in place of layout.caption (empty: none)
    struct Final {                    // an object's pose at the still's own t, after its ghosts
      int object = -1;
      GhostStill mark;                // its number and turn (`only` unused)
    };
    std::vector<Final> finals;
  } still;
};

struct Scene {
  std::filesystem::path file;  // as given
  std::vector<std::filesystem::path> sources;  // every file the scene was read from: itself, its includes, its OBJs
  std::vector<std::string> model_warnings;     // what a model is drawn without (a glTF's skins), said before the first frame
  std::string name;            // the file's stem: frames are <name>_0000.png
  std::string lang = "en";     // the language its texts were taken in
  FigureInfo figure;           // title empty: no [figure] table
  int width = 1280, height = 720, samples = 4;
  // Every size on the canvas in pixels (text, line widths, dots, offsets, margins) is
  // multiplied by this: a figure rendered at twice the size for print (canvas.size doubled
  // too) looks the same, only finer. 1 as the file says; `kaiten render --scale`.
  double pixel_scale = 1;
  Encoding encoding = Encoding::Srgb;
  // canvas.look: Technical, today's look (one light from above and in front, or the scene's
  // own), which every tutorial figure keeps; Studio, a key, a fill and a rim light round the
  // camera; Flat, unlit colour for diagrams.
  enum class Look : std::uint8_t { Technical, Studio, Flat } look = Look::Technical;
  Vec3f background{1, 1, 1};
  // canvas.background = "transparent": the views' backgrounds, and the canvas's, are alpha 0;
  // the frames are RGBA (straight alpha), for a slide or an edit to lay them over. `background`
  // stays the colour the figure is taken to lie on: its labels' halos and their contrast.
  bool transparent = false;
  // canvas.shadows: every light casts shadows unless it says `shadow = false` (the studio look:
  // its key light).
  bool shadows = false;
  // canvas.print: the width it is printed at (millimetres) and its resolution (canvas.dpi,
  // 300 unless said); 0, none. The command line's --print-size, --scale or --size go first.
  double print_width_mm = 0, print_dpi = 0;
  std::string print_at;  // where canvas.print was written, for messages
  int frames = 1;
  double fps = 30;
  int rows = 1, cols = 1;
  std::string caption;
  std::string caption_at, size_at;  // "file:line:col" of layout.caption and canvas.size, for messages
  std::vector<Panel> panels;
  std::vector<Light> lights;
  std::vector<Object> objects;
  std::vector<Track> tracks;
  std::vector<Overlay> overlays;
  Inside inside = Inside::AsHidden;  // [marks] inside: the overlays' own unless they say

  // t of frame i.
  double time(int frame) const { return frames > 1 ? double(frame) / double(frames - 1) : 0.0; }
  // How long t = 0 to 1 lasts when played at fps (a still: one second), for speeds.
  double seconds() const { return frames > 1 ? double(frames - 1) / fps : 1.0; }
};

}  // namespace kaiten::scenes
