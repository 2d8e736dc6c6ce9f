// Framing: a camera fitted to what it must show over the whole timeline, models centred and
// sized, lights that follow the camera, and the warnings of a view that shows nothing or
// looks out from inside a model — tested on assimp's test models as a user would meet them.
#include "scenes/framing.h"

#include <cmath>

#include "renderer/io/image.h"
#include "scenes/frame.h"
#include "scenes/load.h"
#include "scenes/tracks.h"
#include "test_support.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

const std::filesystem::path kExamples = std::filesystem::path(KAITEN_TEST_DATA_DIR) / ".." / "scenes" / "examples";

Scene small(const std::filesystem::path& file) {
  return load_scene(file, {parse_override("canvas.size=[320, 180]"), parse_override("canvas.samples=1")});
}

const std::uint8_t* at(const Image& image, int x, int y) { return &image.rgba[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4]; }
bool same(const std::uint8_t* a, const std::uint8_t* b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

// A frame of one panel filling the canvas, against the background at its corner: whether
// anything differs from it on the outermost ring of pixels (cut off at the edge), and the
// box of what differs inside (the model).
struct Framed {
  bool touches_edge = false;
  int pixels = 0, min_x = 1 << 30, max_x = -1, min_y = 1 << 30, max_y = -1;
};
Framed framed(const Image& image, const std::uint8_t* background) {
  Framed f;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (same(at(image, x, y), background)) continue;
      if (x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1) f.touches_edge = true;
      ++f.pixels, f.min_x = std::min(f.min_x, x), f.max_x = std::max(f.max_x, x), f.min_y = std::min(f.min_y, y), f.max_y = std::max(f.max_y, y);
    }
  return f;
}

}  // namespace

TEST_CASE("framing: assimp's Wuson, spider and box and Khronos' engine are framed in every frame, nothing cut off, none tiny", "[scenes][framing]") {
  for (const char* name : {"wuson", "spider", "box", "engine"}) {
    INFO(name);
    const Scene s = small(kExamples / (std::string(name) + ".toml"));
    REQUIRE(s.frames == 61);
    FrameRenderer renderer(s, 1);
    CHECK(renderer.warnings().empty());
    const Image first = renderer.render(0);
    const std::uint8_t background[3] = {at(first, 0, 0)[0], at(first, 0, 0)[1], at(first, 0, 0)[2]};
    int widest = 0, tallest = 0;
    for (int frame = 0; frame < s.frames; ++frame) {
      INFO("frame " << frame);
      const Framed f = framed(frame ? renderer.render(frame) : first, background);
      CHECK_FALSE(f.touches_edge);
      REQUIRE(f.pixels > 500);  // the model is there
      widest = std::max(widest, f.max_x - f.min_x + 1), tallest = std::max(tallest, f.max_y - f.min_y + 1);
    }
    // Framed, not lost in the panel: at its widest it spans over 40% of the width or of the height.
    CHECK((widest > 0.4 * 320 || tallest > 0.4 * 180));
  }
}

TEST_CASE("framing: the same models as their authors left them are cut off or lost, and the view says so", "[scenes][framing]") {
  // Wuson about its own origin (at its feet), camera as placed: leaves the panel mid-turn.
  const std::string wuson = R"(
[canvas]
size = [320, 180]
samples = 1
[timeline]
frames = 31
[[track]]
name = "tumble"
keys = [{ t = 0, axis = [1, 2, 0.5], angle = 0 }, { t = 0.5, axis = [1, 2, 0.5], angle = 180 }, { t = 1, axis = [1, 2, 0.5], angle = 359 }]
[[object]]
name = "wuson"
shape = "obj"
file = "models/assimp/WusonOBJ.obj"
track = "tumble"
)";
  const Scene as_left = parse_scene(wuson, kExamples / "as-left.toml");
  FrameRenderer renderer(as_left, 1);
  const Image first = renderer.render(0);
  const std::uint8_t* corner = at(first, 0, 0);
  const std::uint8_t background[3] = {corner[0], corner[1], corner[2]};
  bool cut = false;
  for (int frame = 0; frame < as_left.frames && !cut; ++frame) cut = framed(renderer.render(frame), background).touches_edge;
  CHECK(cut);

  // The spider round the default camera: the warning names the model and the way out.
  const Scene spider = parse_scene("[[object]]\nname = \"spider\"\nshape = \"obj\"\nfile = \"models/assimp/spider.obj\"\n", kExamples / "inside.toml");
  const std::vector<std::string> inside = FrameRenderer(spider, 1).warnings();
  REQUIRE(inside.size() == 1);
  CHECK_THAT(inside[0], Catch::Matches(".*inside\\.toml: the view: the camera \\(at \\[0, 0, 5\\]\\) is inside object spider at frame 0 .*"
                                       "camera = \\{ fit = \"spider\" \\} frames it"));

  // A model off to one side, never in view: said once, with the camera and the way out.
  const Scene away = parse_scene("[[object]]\nname = \"box\"\nshape = \"obj\"\nfile = \"models/assimp/box.obj\"\nposition = [0, 0, 40]\n",
                                 kExamples / "away.toml");
  const std::vector<std::string> unseen = FrameRenderer(away, 1).warnings();
  REQUIRE(unseen.size() == 1);
  CHECK_THAT(unseen[0], Catch::Contains("none of its objects is in view at any frame (the camera at [0, 0, 5] looks at [0, 0, 0]); "
                                        "camera = { fit = true } frames them"));
}

TEST_CASE("framing: a fitted camera keeps its direction and fits the sphere both across and up", "[scenes][framing]") {
  CameraSpec spec;
  spec.eye = {0, 0, 3}, spec.target = {0, 0, 0}, spec.fov = radians(40.0), spec.margin = 0.1;
  const Sphere sphere{{3, 4, 5}, 2};
  for (const double aspect : {16.0 / 9.0, 0.5}) {
    const CameraSpec c = fit_camera(spec, sphere, aspect);
    CHECK(c.target == sphere.center);
    const Vec3d back = c.eye - c.target;
    CHECK(std::abs(back.x) < 1e-12);
    CHECK(std::abs(back.y) < 1e-12);
    const double distance = length(back);
    // The sphere (with its margin) touches the narrower half-angle exactly.
    const double half = std::min(spec.fov / 2, std::atan(std::tan(spec.fov / 2) * aspect));
    CHECK(std::asin(2.2 / distance) == Approx(half).epsilon(1e-12));
    CHECK(c.near == Approx(distance - 1.02 * 2.2));
    CHECK(c.far == Approx(distance + 1.02 * 2.2));
  }
  spec.orthographic = true, spec.depth_given = true, spec.near = 0.5, spec.far = 7;
  const CameraSpec o = fit_camera(spec, sphere, 0.5);
  CHECK(o.half_height == Approx(2.2 * 2));  // a tall panel: the width decides
  CHECK(o.near == 0.5);  // given: kept
  CHECK(o.far == 7);
}

TEST_CASE("framing: the swept sphere holds a child carried round its turning parent at every frame", "[scenes][framing]") {
  const Scene s = parse_scene(R"(
[timeline]
frames = 41
[[track]]
name = "spin"
keys = [{ t = 0, axis = [0, 1, 0], angle = 0 }, { t = 0.5, axis = [0, 1, 0], angle = 180 }, { t = 1, axis = [0, 1, 0], angle = 360 }]
[[object]]
name = "arm"
shape = "none"
track = "spin"
[[object]]
name = "cube"
parent = "arm"
shape = "cube"
size = 1
position = [3, 0, 0]
scale = 0.5
)", "swept.toml");
  const std::optional<Sphere> sphere = swept_sphere(s, {0});
  REQUIRE(sphere);
  // The cube's corners reach 3 + sqrt(3) * 0.25 from the axis, all round it.
  const double reach = 3 + std::sqrt(3.0) * 0.25;
  CHECK(length(sphere->center) < 0.02);
  CHECK(sphere->radius >= reach);
  CHECK(sphere->radius < reach + 0.05);
  CHECK_FALSE(swept_sphere(s, {}));
}

TEST_CASE("framing: center and size place an OBJ model, and the keys are checked", "[scenes][framing]") {
  const auto box = [](const std::string& keys) {
    return parse_scene("[[object]]\nname = \"m\"\nshape = \"obj\"\nfile = \"models/assimp/WusonOBJ.obj\"\n" + keys, kExamples / "keys.toml");
  };
  const auto extent = [](const Mesh& m) {
    Vec3f lo = m.positions[0], hi = lo;
    for (const Vec3f& p : m.positions)
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    return std::pair{lo, hi};
  };
  const auto [lo0, hi0] = extent(*box("").objects[0].mesh);
  CHECK(std::abs(lo0.y) < 1e-3);  // as its author left it: standing on its origin
  const auto [lo, hi] = extent(*box("center = true\nsize = 2\n").objects[0].mesh);
  CHECK(hi.z - lo.z == Approx(2).epsilon(1e-6));  // its longest side, nose to tail
  CHECK((lo.x + hi.x) / 2 == Approx(0).margin(1e-6));
  CHECK((lo.y + hi.y) / 2 == Approx(0).margin(1e-6));
  CHECK((lo.z + hi.z) / 2 == Approx(0).margin(1e-6));

  CHECK_THROWS_WITH(box("center = 1\n"), Catch::Contains("keys.toml:5:10: object.m.center must be true or false"));
  CHECK_THROWS_WITH(parse_scene("[[object]]\nname = \"c\"\nshape = \"cube\"\ncenter = true\n", "c.toml"),
                    Catch::Contains("c.toml:4:10: object.c.center is not a key of shape \"cube\""));
  const std::string view = "[[panel]]\nname = \"v\"\ncamera = { orbit = [1, 0, 0], fit = ";
  CHECK_THROWS_WITH(parse_scene(view + "\"nope\" }\n[[object]]\nname = \"a\"\nshape = \"cube\"\n", "f.toml"),
                    Catch::Contains("f.toml:3:37: panel v: camera.fit: no object is named \"nope\" (the objects: a)"));
  CHECK_THROWS_WITH(parse_scene(view + "3 }\n", "f.toml"),
                    Catch::Contains("camera.fit must be true (every object of the panel), an object's name or an array of names, got"));
  CHECK_THROWS_WITH(parse_scene(view + "[] }\n", "f.toml"), Catch::Contains("camera.fit names no object: give true"));
  CHECK_THROWS_WITH(parse_scene(view + "false, margin = 0.2 }\n", "f.toml"), Catch::Contains("margin is the room camera.fit leaves"));
  CHECK_THROWS_WITH(parse_scene("[layout]\ncols = 2\n[[panel]]\nname = \"v\"\n[[panel]]\nname = \"w\"\ncamera = { fit = \"a\" }\n[[object]]\nname = \"a\"\nshape = \"cube\"\n", "f.toml"),
                    Catch::Contains("panel w: camera.fit: a is drawn in panel v, not this one"));
  CHECK_THROWS_WITH(parse_scene("[[light]]\nposition = [1, 2, 3]\n", "l.toml"),
                    Catch::Contains("light[0].position places a point light (kind = \"point\"); a directional light has a direction"));
  CHECK(parse_override(" timeline.frames = 6 ").key == "timeline.frames");
  CHECK_THROWS_WITH(parse_scene("[[panel]]\nname = \"v\"\ncamera = { margin = 0.2 }\n", "f.toml"),
                    Catch::Contains("f.toml:3:21: panel.v.camera.margin is the room camera.fit leaves round what it frames: it needs fit"));
}

TEST_CASE("framing: a light that follows the camera lights the side it sees, a world light stays put", "[scenes][framing]") {
  // A sphere seen from behind (-Z): the default light comes from +Z, so that side is dark,
  // unless the light follows the camera.
  const auto centre = [](const std::string& light) {
    const Scene s = parse_scene(R"(
[canvas]
size = [64, 64]
samples = 1
[[panel]]
name = "v"
camera = { eye = [0, 0, -5] }
)" + light + R"(
[[object]]
name = "ball"
shape = "sphere"
material = { specular = 0 }
)", "light.toml");
    const Image image = FrameRenderer(s, 1).render(0);
    return int(at(image, 32, 32)[0]);
  };
  const int world = centre("[[light]]\ndirection = [0, 0, 1]\n"), follows = centre("[[light]]\ndirection = [0, 0, 1]\nfollow = \"camera\"\n");
  INFO("world " << world << ", follows " << follows);
  CHECK(world < 110);           // the ambient term only (0.15, sRGB-encoded)
  CHECK(follows > world + 100);  // lit head on
  CHECK_THROWS_WITH(centre("[[light]]\nfollow = \"eye\"\n"), Catch::Contains("light[0].follow must be one of"));
}

TEST_CASE("framing: a camera's move turns its rig about the target, and a fitted one keeps the model in view over the whole move", "[scenes][framing][camera]") {
  // The engine, turning, seen by a camera turning 300° round it and dollying in to
  // half its distance: fitted at the nearest, nothing is cut off at any frame.
  const Scene s = load_scene(kExamples / "engine.toml", {parse_override("canvas.size=[320, 180]"), parse_override("canvas.samples=1"),
                                                         parse_override("panel.view.camera={ orbit = [1, 30, 20], fit = true, turn = { axis = [0, 1, 0], angle = 300 }, dolly = [1, 0.5] }")});
  FrameRenderer renderer(s, 1);
  CHECK(renderer.warnings().empty());
  const CameraSpec& base = renderer.camera(0);
  REQUIRE(base.moves());
  const Image first = renderer.render(0);
  const std::uint8_t background[3] = {at(first, 0, 0)[0], at(first, 0, 0)[1], at(first, 0, 0)[2]};
  int largest = 0, smallest = 1 << 30;
  for (int frame = 0; frame < s.frames; frame += 6) {
    INFO("frame " << frame);
    const Framed f = framed(frame ? renderer.render(frame) : first, background);
    CHECK_FALSE(f.touches_edge);
    largest = std::max(largest, f.pixels), smallest = std::min(smallest, f.pixels);
  }
  CHECK(largest > 2 * smallest);  // the dolly brings it nearer
  // The rig: the eye's distance scaled by the dolly, its direction turned about the axis.
  const CameraSpec half = camera_at(s, base, 0.5), end = camera_at(s, base, 1);
  CHECK(std::abs(length(half.eye - half.target) - 0.75 * length(base.eye - base.target)) < 1e-9);
  CHECK(std::abs(length(end.eye - end.target) - 0.5 * length(base.eye - base.target)) < 1e-9);
  const Vec3d a = normalize(base.eye - base.target), b = normalize(end.eye - end.target);
  const double turned = std::atan2(a.z * b.x - a.x * b.z, a.x * b.x + a.z * b.z);  // about +Y, in the XZ plane
  CHECK(std::abs(degrees(turned) - (300.0 - 360.0)) < 1e-6);
  CHECK(std::abs(end.eye.y - end.target.y - 0.5 * (base.eye.y - base.target.y)) < 1e-9);  // the height scaled, not turned
  // A dolly from a hundredth: fitted at the nearest, the planes round the model at each distance.
  const Scene close = load_scene(kExamples / "engine.toml", {parse_override("canvas.size=[320, 180]"), parse_override("canvas.samples=1"),
                                                             parse_override("panel.view.camera={ orbit = [1, 30, 20], fit = true, dolly = [0.01, 1] }")});
  FrameRenderer near_renderer(close, 1);
  CHECK(near_renderer.warnings().empty());
  for (int frame : {0, 1, 30, 60}) {  // framed at the start, then a hundred times as far: a speck
    INFO("dolly [0.01, 1], frame " << frame);
    const Image img = near_renderer.render(frame);
    const Framed f = framed(img, at(img, 0, 0));
    if (frame == 0) CHECK(f.pixels > 5000);
    CHECK_FALSE(f.touches_edge);
  }
}

TEST_CASE("framing: a camera follows a track by its interpolation, the same bytes for any thread count", "[scenes][framing][camera]") {
  const Scene s = small(kExamples / "camera-orbit.toml");
  REQUIRE(s.panels[0].camera.motion.track >= 0);
  CHECK(s.panels[0].camera.motion.interpolation == Interpolation::Squad);
  FrameRenderer one(s, 1), two(s, 2);
  CHECK(one.render(17) == two.render(17));
  CHECK(one.render(0) != one.render(30));  // the camera moved; the gimbal did not
  // At the track's middle key the rig is turned by that key's rotation exactly.
  const CameraSpec mid = camera_at(s, one.camera(0), 0.5);
  const Quatd key = Quatd::from_axis_angle({1, 0, 0}, radians(-60.0));
  const Vec3d want = rotate(key, one.camera(0).eye - one.camera(0).target);
  CHECK(length(normalize(mid.eye - mid.target) - normalize(want)) < 1e-9);
}

TEST_CASE("framing: a camera's move is checked where it is written", "[scenes][framing][camera]") {
  const auto fails = [](const std::string& camera, const std::string& message) {
    const std::string text = "[[panel]]\nname = \"v\"\ncamera = " + camera + "\n[[track]]\nname = \"t\"\nkeys = [{ t = 0, angle = 0, axis = [0, 1, 0] }]\n"
                             "[[object]]\nname = \"c\"\nshape = \"cube\"\n";
    INFO(camera);
    CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(text, "bad.toml"); }), Catch::Contains(message));
  };
  fails("{ track = \"none\" }", "bad.toml:3:20: panel.v.camera.track: no track is named \"none\"");
  fails("{ interpolation = \"squad\" }", "panel.v.camera.interpolation needs a track to act on (camera.track)");
  fails("{ easing = \"in\" }", "panel.v.camera.easing eases a camera's move: it needs camera.track, turn or dolly");
  fails("{ dolly = [1, 0] }", "panel.v.camera.dolly");
  fails("{ turn = { angle = 90 } }", "panel.v.camera.turn.axis is required");
  fails("{ turn = { axis = [0, 0, 0], angle = 90 } }", "panel.v.camera.turn.axis");
  fails("{ track = \"t\", interpolation = \"euler\" }", "panel.v.camera.convention is required with interpolation = \"euler\"");
  fails("{ track = \"t\", convention = \"intrinsic-XYZ\" }", "panel.v.camera.convention names the Euler angles interpolation = \"euler\" runs through");
  const std::string still = "[[panel]]\nname = \"v\"\ncamera = { turn = { axis = [0, 1, 0], angle = 90 } }\nstill_camera = { dolly = [1, 2] }\n";
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(still, "bad.toml"); }),
             Catch::Contains("panel.v.still_camera.dolly: the still's camera stands where it is placed for its one moment; it does not move"));
}

TEST_CASE("framing: a view's ground lies at its objects' lowest point over the timeline, no fit frames it, and the lights cast shadows on it", "[scenes][framing][shadows]") {
  const Scene s = small(kExamples / "ground.toml");
  REQUIRE(s.shadows);
  REQUIRE(s.lights.size() == 3);
  CHECK(s.lights[0].shadow);  // the studio key light casts them; the fill and the rim do not
  CHECK_FALSE(s.lights[1].shadow);
  CHECK_FALSE(s.lights[2].shadow);
  const auto g = std::find_if(s.objects.begin(), s.objects.end(), [](const Object& o) { return o.ground; });
  REQUIRE(g != s.objects.end());
  CHECK(g->name == "ground view");
  // Its height is the lowest the Wuson's vertices reach while it turns: its feet.
  const std::vector<int> wuson{0};
  CHECK(g->position.y == lowest_point(s, wuson));
  CHECK(g->position.y < 0);
  // The fit frames the Wuson, not the ground twelve times as wide.
  CHECK(panel_objects(s, 0).size() == 2);
  const std::optional<Sphere> framed = swept_sphere(s, panel_objects(s, 0)), alone = swept_sphere(s, wuson);
  REQUIRE((framed && alone));
  CHECK(framed->radius == alone->radius);
  // The same bytes on one thread and on two; a shadow darkens the ground.
  FrameRenderer one(s, 1), two(s, 2);
  const Image a = one.render(30);
  CHECK(two.render(30) == a);
  const Scene plain = load_scene(kExamples / "ground.toml", {parse_override("canvas.size=[320, 180]"), parse_override("canvas.samples=1"), parse_override("canvas.shadows=false")});
  CHECK(FrameRenderer(plain, 1).render(30) != a);
}

TEST_CASE("framing: ground and shadow keys are checked where they are written", "[scenes][framing][shadows]") {
  const auto fails = [](const std::string& text, const std::string& message) {
    INFO(text);
    CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(text, "bad.toml"); }), Catch::Contains(message));
  };
  fails("[[panel]]\nname = \"v\"\nground = \"yes\"\n", "bad.toml:3:10: panel.v.ground must be true or a table { color, y }, got a string");
  fails("[[panel]]\nname = \"v\"\nground = { colour = \"#ffffff\" }\n", "unknown key panel.v.ground.colour (expected color, y)");
  fails("[[panel]]\nname = \"p\"\nkind = \"plane\"\nground = true\n", "panel.p.ground: only a view has a ground");
  fails("[canvas]\nshadows = \"on\"\n", "canvas.shadows must be");
  fails("[[light]]\nshadow = 1\n", "light[0].shadow must be");
  // A ground that cannot do its work is said: above what stands on it, under nothing, seen from below.
  const auto warnings = [](const std::vector<std::string>& sets) {
    std::vector<Override> o{parse_override("canvas.size=[160, 90]"), parse_override("canvas.samples=1")};
    for (const std::string& x : sets) o.push_back(parse_override(x));
    const Scene s = load_scene(kExamples / "ground.toml", o);
    return FrameRenderer(s, 1).warnings();
  };
  CHECK(warnings({}).empty());
  CHECK_THAT(warnings({"panel.view.ground={ y = 5 }"}).at(0), Catch::Contains("panel view: its ground, at y = 5, is above its objects' lowest point"));
  CHECK_THAT(warnings({"panel.view.camera={ orbit = [6, 30, -60] }"}).at(0), Catch::Contains("is below its ground"));
}
