// One frame of a scene, looked at pixel by pixel: where a plane puts its marks, that a
// panel's marks stay in the panel, what an axis cube shows, and that a bad text is an error
// of the scene before anything renders.
#include "scenes/frame.h"

#include <algorithm>

#include "renderer/draw/canvas.h"
#include "renderer/io/image.h"
#include "scenes/load.h"
#include "test_support.h"
#include "pixel_search.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

using test::Blob, test::find, test::pixel;
// A pure red (r > 0.8, g and b < 0.3) or pure blue mark.
bool red(const Vec3f& c) { return c.x > 0.8f && c.y < 0.3f && c.z < 0.3f; }
bool blue(const Vec3f& c) { return c.z > 0.8f && c.x < 0.3f && c.y < 0.3f; }

}  // namespace

TEST_CASE("frame: a plane puts x right and y up, and turns counter-clockwise about +Z", "[scenes][frame]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [240, 240]
samples = 1
[[panel]]
name = "p"
kind = "plane"
range = [-1, 1, -1, 1]
grid = 0
[[object]]
name = "rotor"
panel = "p"
shape = "none"
rotation = { axis = [0, 0, 1], angle = 90 }
[[overlay]]
kind = "point"
panel = "p"
point = [0.5, 0.5]
dot = 4
color = [1, 0, 0]
[[overlay]]
kind = "point"
object = "rotor"
point = [0.5, 0]
dot = 4
color = [0, 0, 1]
)", "plane.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  const Blob r = find(image, red), b = find(image, blue);
  REQUIRE(r.count > 20);
  REQUIRE(b.count > 20);
  // Symmetric square margins: the plane's origin is the canvas's centre.
  const double cx = 120, cy = 120;
  CHECK(r.x > cx + 20);  // x = 0.5: right of the centre
  CHECK(r.y < cy - 20);  // y = 0.5: above it (canvas y grows down)
  CHECK(std::abs((r.x - cx) - (cy - r.y)) < 1.0);  // equal scales
  // (0.5, 0) turned 90° about +Z is (0, 0.5): straight above the centre, as high as the red.
  CHECK(std::abs(b.x - cx) < 1.0);
  CHECK(std::abs(b.y - r.y) < 1.0);
}

TEST_CASE("frame: a point dropped onto a plane is its turned point's component in it", "[scenes][frame]") {
  // (0.5, 0) turned 60° about +Z is (0.25, 0.433); dropped onto the plane of normal y it is
  // (0.25, 0) (r cos θ), onto the plane of normal x (0, 0.433) (r sin θ).
  const Scene s = parse_scene(R"(
[canvas]
size = [240, 240]
samples = 1
[[panel]]
name = "p"
kind = "plane"
range = [-1, 1, -1, 1]
grid = 0
axes = false
[[object]]
name = "rotor"
panel = "p"
shape = "none"
rotation = { axis = [0, 0, 1], angle = 60 }
[[overlay]]
kind = "point"
object = "rotor"
point = [0.5, 0]
point_onto = [0, 1]
dot = 4
color = [1, 0, 0]
[[overlay]]
kind = "point"
object = "rotor"
point = [0.5, 0]
point_onto = [3, 0]
dot = 4
color = [0, 0, 1]
)", "onto.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  const Blob r = find(image, red), b = find(image, blue);
  REQUIRE(r.count > 20);
  REQUIRE(b.count > 20);
  const double cx = 120, cy = 120;
  CHECK(std::abs(r.y - cy) < 1.0);  // on the x axis
  CHECK(std::abs(b.x - cx) < 1.0);  // on the y axis
  // In units of the plane (pixels per unit from the centre out): x = 0.25, y = 0.433.
  const double unit = (r.x - cx) / 0.25;
  CHECK(std::abs((cy - b.y) / unit - 0.5 * std::sin(pi<double> / 3)) < 0.01);
}

TEST_CASE("frame: a dropped arrow in a view ends where its turned tip casts onto the plane", "[scenes][frame]") {
  // Seen from +Z (orthographic): an arrow to (0.6, 0, 0) turned 90° about +Z points to
  // (0, 0.6, 0); dropped onto the plane of normal y it has no length (a dot at the origin),
  // onto the plane of normal z it is the whole turned arrow.
  const auto render_with = [](const char* onto) {
    const Scene s = parse_scene(std::string(R"(
[canvas]
size = [200, 200]
samples = 1
[[panel]]
name = "v"
camera = { eye = [0, 0, 5], target = [0, 0, 0], up = [0, 1, 0], projection = "orthographic", half_height = 1 }
[[object]]
name = "rotor"
shape = "none"
rotation = { axis = [0, 0, 1], angle = 90 }
[[overlay]]
kind = "arrow"
object = "rotor"
from = [0, 0, 0]
to = [0.6, 0, 0]
to_onto = )") + onto + R"(
width = 4
color = [1, 0, 0]
)", "onto-view.toml");
    FrameRenderer renderer(s, 1);
    return find(renderer.render(0), red);
  };
  const Blob whole = render_with("[0, 0, 1]"), none = render_with("[0, 1, 0]");
  REQUIRE(whole.count > 50);
  CHECK(whole.y < 100 - 20);           // up the screen: (0, 0.6, 0)
  CHECK(std::abs(whole.x - 100) < 2);
  CHECK(none.count < whole.count / 4);  // a dot, not an arrow
  CHECK(std::abs(none.y - 100) < 2);
}

TEST_CASE("frame: a label's halo clears the lines it crosses round its letters", "[scenes][frame]") {
  // A red line under a black label that names it (else the layout moves the label off it):
  // with the halo the red is gone near the letters, without it the red shows between them.
  const auto red_left = [](double halo) {
    const Scene s = parse_scene(R"(
[canvas]
size = [240, 120]
samples = 1
[[panel]]
name = "p"
kind = "plane"
range = [-1, 1, -0.5, 0.5]
grid = 0
axes = false
[[overlay]]
kind = "line"
name = "rule"
panel = "p"
from = [-1, 0]
to = [1, 0]
width = 2
color = [1, 0, 0]
[[overlay]]
kind = "label"
for = "rule"
panel = "p"
point = [0, 0]
align = "center"
text = "HHHH"
size = 24
color = [0, 0, 0]
halo = )" + std::to_string(halo) + "\n", "halo.toml");
    FrameRenderer renderer(s, 1);
    const Image image = renderer.render(0);
    int n = 0;
    for (int x = 100; x < 140; ++x)
      for (int y = 55; y < 65; ++y) n += red(pixel(image, x, y));
    return n;
  };
  CHECK(red_left(0) > 10);
  CHECK(red_left(3) == 0);
}

TEST_CASE("frame: a panel's marks stay in the panel", "[scenes][frame]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [400, 200]
samples = 1
[layout]
cols = 2
[[panel]]
name = "left"
kind = "plane"
range = [-1, 1, -1, 1]
grid = 0
[[panel]]
name = "right"
kind = "plane"
[[overlay]]
kind = "point"
panel = "left"
point = [1.3, 0]
dot = 60
color = [1, 0, 0]
)", "clip.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  const Blob r = find(image, red);
  REQUIRE(r.count > 100);  // it shows, cut
  CHECK(r.max_x < 200);    // and never reaches the right panel (which starts past the middle)
}

TEST_CASE("frame: an axis cube shows +Z on the face towards +Z, in blue with its name upright", "[scenes][frame]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [200, 200]
samples = 4
[[panel]]
name = "v"
camera = { projection = "orthographic", eye = [0, 0, 5], half_height = 1 }
[[light]]
direction = [0, 0, 1]
[[object]]
name = "c"
shape = "axis_cube"
size = 1.6
)", "cube.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  // The face, lit head-on, is a light blue; its name black or white, whichever reads (faces_test.cpp).
  const auto is_blue = [](const Vec3f& c) { return c.z > 0.9f && c.z - c.x > 0.25f && c.z - c.y > 0.2f; };
  const auto is_ink = [](const Vec3f& c) { return (c.x > 0.9f && c.y > 0.9f && c.z > 0.9f) || (c.x < 0.1f && c.y < 0.1f && c.z < 0.1f); };
  int blue_pixels = 0, ink_pixels = 0;
  for (int y = 30; y < 170; ++y)
    for (int x = 30; x < 170; ++x) blue_pixels += is_blue(pixel(image, x, y)), ink_pixels += is_ink(pixel(image, x, y));
  CHECK(blue_pixels > 140 * 140 / 2);
  CHECK(ink_pixels > 150);
  // "+Z" as written: at mid-height the plus's bar runs across the left half, while the Z
  // has only its thin diagonal in the right half. Seen from behind, it would be the other way.
  int left = 0, right = 0;
  for (int y = 96; y < 104; ++y)
    for (int x = 30; x < 170; ++x)
      if (is_ink(pixel(image, x, y))) (x < 100 ? left : right)++;
  CHECK(left > 2 * right);
}

TEST_CASE("frame: bad text is an error of the scene where it was written", "[scenes][frame][errors]") {
  const Scene s = parse_scene("[[overlay]]\nkind = \"text\"\ntext = \"\\\\nosuchsymbol\"\n", "text.toml");
  CHECK_THAT(test::error_message<SceneError>([&] { FrameRenderer r(s, 1); }),
             Catch::Contains("text.toml:3:8: overlay text: unknown symbol \\nosuchsymbol in text"));
  const Scene t = parse_scene("[[panel]]\nname = \"p\"\ntitle = \"q_{1\"\n", "title.toml");
  CHECK_THAT(test::error_message<SceneError>([&] { FrameRenderer r(t, 1); }), Catch::Contains("title.toml:3:9: panel p: title: unclosed { in text markup"));
  const Scene u = parse_scene("[[panel]]\nname = \"p\"\nkind = \"plane\"\ntitle = \"plane\"\nx_label = \"a\\tb\"\n", "label.toml");
  CHECK_THAT(test::error_message<SceneError>([&] { FrameRenderer r(u, 1); }),
             Catch::Contains("label.toml:4:9: panel p: x_label: text holds the control character U+0009; a text is one line"));
  // A mark's key: where the key was written, not the overlay's header two lines above it.
  const Scene k = parse_scene("[[overlay]]\nkind = \"line\"\nwidth = 2\nkey = \"a\\u0007b\"\n", "key.toml");
  CHECK_THAT(test::error_message<SceneError>([&] { FrameRenderer r(k, 1); }),
             Catch::Contains("key.toml:4:7: overlay key: text holds the control character U+0007"));
}

TEST_CASE("frame: a dotted trail puts a dot at each sample, and nothing between", "[scenes][frame]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [240, 240]
samples = 1
[timeline]
frames = 3
[[panel]]
name = "p"
kind = "plane"
range = [-1.2, 1.2, -1.2, 1.2]
grid = 0
[[track]]
name = "turn"
keys = [{ t = 0, quat = [1, 0, 0, 0] }, { t = 1, axis = [0, 0, 1], angle = 90 }]
[[object]]
name = "rotor"
panel = "p"
shape = "none"
track = "turn"
[[overlay]]
kind = "trail"
object = "rotor"
point = [1, 0]
samples = 4
dots = true
dot = 4
color = [1, 0, 0]
)", "dots.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(2);
  // The plane's frame is the canvas centre with equal scales; (1, 0) lies scale px to the right.
  const Blob all = find(image, red);
  REQUIRE(all.count > 4 * 20);
  const double cx = 120, cy = 120, r = all.max_x + 0.5 - 4 - cx;  // the rightmost dot's centre is at radius r
  for (int k = 0; k < 4; ++k) {  // the dots at 0°, 30°, 60°, 90°
    const double a = radians(30.0 * k);
    CHECK(red(pixel(image, int(cx + r * std::cos(a)), int(cy - r * std::sin(a)))));
  }
  for (int k = 0; k < 3; ++k) {  // and nothing halfway between them
    const double a = radians(30.0 * k + 15);
    CHECK_FALSE(red(pixel(image, int(cx + r * std::cos(a)), int(cy - r * std::sin(a)))));
  }
}

TEST_CASE("frame: a trail in a view fades towards its start, unless its tail is whole", "[scenes][frame]") {
  // A point turning a quarter about +Z, seen from +Z: the trail's oldest stretch near (1, 0).
  const auto scene = [](const std::string& tail) {
    return parse_scene("[canvas]\nsize = [240, 240]\nsamples = 1\nbackground = \"#ffffff\"\n[timeline]\nframes = 11\n"
                       "[[panel]]\nname = \"v\"\nbackground = \"#ffffff\"\ncamera = { eye = [0, 0, 6], target = [0, 0, 0], fov = 40 }\n"
                       "[[track]]\nname = \"turn\"\nkeys = [{ t = 0, quat = [1, 0, 0, 0] }, { t = 1, axis = [0, 0, 1], angle = 90 }]\n"
                       "[[object]]\nname = \"rotor\"\npanel = \"v\"\nshape = \"none\"\ntrack = \"turn\"\n"
                       "[[overlay]]\nkind = \"trail\"\nobject = \"rotor\"\npoint = [1.5, 0, 0]\nwidth = 6\ncolor = [1, 0, 0]\n" + tail,
                       "tail.toml");
  };
  // The reddest pixel near the trail's start: how strong its colour is there.
  const auto start_strength = [](const Scene& s) {
    FrameRenderer renderer(s, 1);
    const Image image = renderer.render(10);
    const Blob trail = find(image, [](const Vec3f& c) { return c.x > 0.9f && c.y < 0.97f; });
    REQUIRE(trail.count > 50);
    float least_green = 1;  // white is (1, 1, 1); full red (1, 0, 0)
    for (int y = 116; y <= 124; ++y)  // the start, (1.5, 0, 0): the canvas's middle row, at the trail's right end
      for (int x = trail.max_x - 8; x <= trail.max_x; ++x) least_green = std::min(least_green, pixel(image, x, y).y);
    return 1 - least_green;
  };
  const float faded = start_strength(scene("")), whole = start_strength(scene("tail = 1\n"));
  CHECK(faded < 0.5f);  // a quarter of the colour, about
  CHECK(whole > 0.95f);
  CHECK_THROWS_WITH(parse_scene("[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"o\"\npanel = \"p\"\nshape = \"none\"\n"
                                "[[overlay]]\nkind = \"trail\"\nobject = \"o\"\npoint = [1, 0]\ntail = 1\n",
                                "plane-tail.toml"),
                    Catch::Contains("tail: panel p is a plane, whose trails are drawn whole"));
}

TEST_CASE("frame: at pixel scale 2 a figure is the same, only finer", "[scenes][frame]") {
  const char* text = R"(
[canvas]
size = [320, 200]
samples = 4
[layout]
caption = "a caption"
[[panel]]
name = "p"
title = "a title"
kind = "plane"
range = [-1.5, 1.5, -1, 1]
grid = 0.5
[[overlay]]
kind = "arrow"
panel = "p"
from = [-1, -0.5]
to = [1, 0.5]
width = 4
color = [1, 0, 0]
[[overlay]]
kind = "label"
panel = "p"
point = [0, 0.6]
text = "label"
size = 18
)";
  Scene one = parse_scene(text, "scale.toml"), two = parse_scene(text, "scale.toml");
  two.width *= 2, two.height *= 2, two.pixel_scale = 2;
  const Image small = FrameRenderer(one, 1).render(0);
  const Image big = downscale(FrameRenderer(two, 1).render(0), one.width, one.height, Encoding::Srgb);
  REQUIRE(big.width == small.width);
  double diff = 0;
  for (std::size_t i = 0; i < small.rgba.size(); ++i) diff += std::abs(int(small.rgba[i]) - int(big.rgba[i]));
  CHECK(diff / double(small.rgba.size()) < 2.0);  // mean under 2 of 255: text, lines and margins scaled alike
  // Without the scale, the same canvas doubled draws its text and lines half as big: far apart.
  Scene plain = parse_scene(text, "scale.toml");
  plain.width *= 2, plain.height *= 2;
  const Image unscaled = downscale(FrameRenderer(plain, 1).render(0), one.width, one.height, Encoding::Srgb);
  double other = 0;
  for (std::size_t i = 0; i < small.rgba.size(); ++i) other += std::abs(int(small.rgba[i]) - int(unscaled.rgba[i]));
  CHECK(other / double(small.rgba.size()) > 2 * diff / double(small.rgba.size()));
}

TEST_CASE("frame: a ring passing behind a cube is hidden by it, dashed or not drawn as asked", "[scenes][frame][depth]") {
  // A ring round the cube in the XZ plane, seen from the front and above: its back half
  // passes behind the cube.
  const auto render = [](const std::string& ring) {
    Scene s = parse_scene(R"(
[canvas]
size = [320, 240]
samples = 1
[[panel]]
name = "v"
camera = { orbit = [5, 0, 15], fov = 40 }
[[object]]
name = "cube"
shape = "cube"
size = 1.4
material = { color = [0.2, 0.6, 0.2], shading = "flat" }
[[object]]
name = "frame"
shape = "none"
)" + ring, "depth.toml");
    return FrameRenderer(s, 1).render(0);
  };
  const std::string gimbal = "[[overlay]]\nkind = \"arc\"\nobject = \"frame\"\nfrom = [1, 0, 0]\nto = [-1, 0, -0.0001]\nradius = 1.3\nwidth = 4\ncolor = [1, 0, 0]\n";
  const Image plain = render(""), hidden = render(gimbal + "hidden = \"hidden\"\n"), dashed = render(gimbal + "hidden = \"dashed\"\n"),
              faded = render(gimbal + "hidden = \"faded\"\n");
  const Vec3f background = pixel(plain, 2, 2);
  int cube = 0, shown = 0, dashes = 0, faint = 0;
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x) {
      const bool on_cube = length(pixel(plain, x, y) - background) > 0.05f;
      const bool marked = pixel(hidden, x, y) != pixel(plain, x, y);
      if (on_cube) {
        ++cube;
        CAPTURE(x, y);
        CHECK_FALSE(marked);  // behind the cube: the cube's own pixels
        dashes += pixel(dashed, x, y) != pixel(plain, x, y);
        faint += pixel(faded, x, y) != pixel(plain, x, y);
      } else {
        shown += marked;
      }
    }
  CHECK(cube > 2000);
  CHECK(shown > 300);   // the front half, in front of the background
  CHECK(dashes > 40);   // dashed: some of the hidden half shows, in dashes
  CHECK(faint > dashes);  // faded: all of it, faintly
}

TEST_CASE("frame: a gimbal turns its rings by the angles interpolated, so a roll at lock moves only the roll ring", "[scenes][frame][gimbal]") {
  // At pitch 90° (intrinsic-ZYX locks) a roll of 60°: decomposed, the orientation's yaw
  // takes the roll (only a1 - a3 is determined), so the middle (Y, green) ring swings as if
  // the yaw turned; interpolated, it stays where the yaw of 30° put it.
  const auto green_moves = [](const char* angles) {
    const Scene s = parse_scene(std::string(R"(
[canvas]
size = [200, 200]
samples = 1
[timeline]
frames = 2
[[track]]
name = "roll"
keys = [ { t = 0, euler = [30, 90, 0], convention = "intrinsic-ZYX" }, { t = 1, euler = [30, 90, 60], convention = "intrinsic-ZYX" } ]
[[object]]
name = "o"
shape = "none"
track = "roll"
interpolation = "euler"
convention = "intrinsic-ZYX"
[[overlay]]
kind = "gimbal"
object = "o"
convention = "intrinsic-ZYX"
radius = 1.5
)") + angles, "gimbal.toml");
    FrameRenderer renderer(s, 1);
    const Image a = renderer.render(0), b = renderer.render(1);
    const auto green = [](const Vec3f& c) { return c.y > 0.55f && c.y - c.x > 0.2f && c.y - c.z > 0.15f; };
    int differ = 0, seen = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        const bool ga = green(pixel(a, x, y)), gb = green(pixel(b, x, y));
        seen += ga, differ += ga != gb;
      }
    REQUIRE(seen > 100);  // the ring is drawn
    return differ;
  };
  CHECK(green_moves("") == 0);                               // the default for an euler object in its own sequence
  CHECK(green_moves("angles = \"decomposed\"\n") > 100);  // what it drew before
  CHECK_THROWS_WITH(parse_scene(R"(
[[object]]
name = "o"
shape = "cube"
rotation = { axis = [0, 1, 0], angle = 30 }
[[overlay]]
kind = "gimbal"
object = "o"
convention = "intrinsic-ZYX"
angles = "interpolated"
)", "g.toml"),
                    Catch::Contains("g.toml:10:10: overlay[0].angles = \"interpolated\" turns the rings by the Euler angles the object interpolates, "
                                    "but o has a fixed orientation; \"decomposed\" (the default here) decomposes its orientation"));
}

TEST_CASE("frame: --scale grows an axes overlay's letters, heads and ticks with its lines", "[scenes][frame][scale]") {
  // The red X axis and its letter, from the centre to the letter's far edge: twice as far
  // at scale 2 (the letters kept their pixel size before: 163 px where 174 were due).
  const auto reach = [](double scale) {
    Scene s = parse_scene(R"(
[canvas]
size = [200, 200]
samples = 4
[[object]]
name = "o"
shape = "none"
[[overlay]]
kind = "axes"
object = "o"
length = 1.2
on_top = true
)", "axes.toml", {parse_override("canvas.size=[" + std::to_string(int(200 * scale)) + ", " + std::to_string(int(200 * scale)) + "]")});
    s.pixel_scale = scale;
    const Image image = FrameRenderer(s, 1).render(0);
    const Blob r = find(image, [](const Vec3f& c) { return c.x > 0.6f && c.y < 0.35f && c.z < 0.35f; });
    REQUIRE(r.count > 50);
    return double(r.max_x) - image.width / 2.0;
  };
  CHECK(reach(2) == Approx(2 * reach(1)).epsilon(0.03));
}

TEST_CASE("frame: an axis pointing at the eye is drawn as ⊙ where its tip lands, not as a stub of an arrow", "[scenes][frame]") {
  // The camera on +Z looks down the Z axis (the default camera sits off it): Z towards the eye.
  const auto render = [](const std::string& eye) {
    const Scene s = parse_scene(R"(
[canvas]
size = [200, 200]
samples = 4
[[panel]]
name = "v"
camera = { eye = )" + eye + R"(, target = [0, 0, 0], fov = 40 }
background = [1, 1, 1]
[[object]]
name = "o"
shape = "none"
[[overlay]]
kind = "axes"
object = "o"
length = 1.2
width = 3
on_top = true
)", "axes.toml");
    return FrameRenderer(s, 1).render(0);
  };
  const auto blue = [](const Vec3f& c) { return c.z > 0.6f && c.z - c.x > 0.35f && c.z - c.y > 0.25f; };
  // Head on, the tip lands on the panel's centre (100, 100): a ring 13 px in radius (3 x 3 + 4)
  // round a dot, with background between.
  const Image head_on = render("[0, 0, 6]");
  CHECK(blue(test::pixel(head_on, 100, 100)));
  for (const auto& [dx, dy] : {std::pair{13, 0}, {-13, 0}, {0, 13}, {0, -13}}) {
    CAPTURE(dx, dy);
    CHECK(blue(test::pixel(head_on, 100 + dx, 100 + dy)));
    CHECK_FALSE(blue(test::pixel(head_on, 100 + dx / 2, 100 + dy / 2)));
  }
  // Seen from aside, an arrow again: a line of blue from the centre, longer than any ring.
  const Blob aside = find(render("[3, 2, 5]"), blue);
  CHECK(aside.max_x - aside.min_x > 30);
}

TEST_CASE("frame: ⊙'s letter stands right beside it, over the face the axis comes out of", "[scenes][frame]") {
  // The axes of a grey cube 2.4 wide, head on: ⊙ on its front face, which fills the space round
  // it. The letter is not sent off the face, where it would name whatever it landed by.
  const Scene s = parse_scene(R"(
[canvas]
size = [200, 200]
samples = 1
[[panel]]
name = "v"
camera = { eye = [0, 0, 6], target = [0, 0, 0], fov = 40 }
background = [1, 1, 1]
[[object]]
name = "o"
shape = "cube"
size = 2.4
material = { color = [0.5, 0.5, 0.5] }
[[overlay]]
kind = "axes"
object = "o"
length = 1.4
width = 3
on_top = true
)", "axes.toml");
  FrameRenderer renderer(s, 1);
  renderer.render(0);
  const TextRecord* z = nullptr;
  for (const TextRecord& r : renderer.texts())
    if (r.text == "Z") z = &r;
  REQUIRE(z);
  // Right of the ring (13 px in radius round the centre, 100, 100), at its height.
  CHECK(z->x0 > 100 + 13);
  CHECK(z->x0 < 100 + 13 + 20);
  CHECK(std::abs((z->y0 + z->y1) / 2 - 100) < 6);
}

TEST_CASE("frame: a mark's key is drawn in the corner its panel names, with the mark's own stroke", "[scenes][frame][key]") {
  const auto scene = [](const char* corner, bool keyed) {
    std::string text = std::string(R"(
[canvas]
size = [320, 240]
samples = 1
[[panel]]
name = "p"
kind = "plane"
range = [-1, 1, -1, 1]
grid = 0
axes = false
background = "#ffffff"
)") + (corner ? std::string("key = \"") + corner + "\"\n" : "") + R"(
[[overlay]]
kind = "line"
panel = "p"
from = [-0.2, 0]
to = [0.2, 0]
width = 4
color = [1, 0, 0]
)" + (keyed ? "key = \"the red line\"\n" : "");
    return parse_scene(text, "key.toml");
  };
  const auto red_in = [](const Image& image, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += red(pixel(image, x, y));
    return n;
  };
  const Scene s0 = scene(nullptr, false), s1 = scene(nullptr, true), s2 = scene("bottom-right", true);  // a renderer keeps its scene
  FrameRenderer plain(s0, 1), top_left(s1, 1), bottom_right(s2, 1);
  const Image none = plain.render(0), tl = top_left.render(0), br = bottom_right.render(0);
  // The line itself, in the middle, is drawn in all three; the sample only where the key is.
  CHECK(red_in(none, 140, 100, 180, 140) > 40);
  CHECK(red_in(none, 0, 0, 160, 60) == 0);
  CHECK(red_in(tl, 0, 0, 160, 60) > 40);       // the sample, a short stroke of the same red
  CHECK(red_in(tl, 160, 180, 320, 240) == 0);
  CHECK(red_in(br, 160, 180, 320, 240) > 40);
  CHECK(red_in(br, 0, 0, 160, 60) == 0);
  // Its words are a text like every other: check-layout sees them.
  top_left.draw(0);
  CHECK(top_left.text_problems().empty());
}

TEST_CASE("frame: an arrow's key sample has its head, a line's none, so the two are told apart", "[scenes][frame][key]") {
  // A red line and a red arrow, both keyed, far down the plane: the key's two samples, one
  // above the other in its top-left corner. The arrow's sample widens to a head at its right end.
  const Scene s = parse_scene(R"(
[canvas]
size = [320, 240]
samples = 1
[[panel]]
name = "p"
kind = "plane"
range = [-1, 1, -1, 1]
grid = 0
axes = false
background = "#ffffff"
[[overlay]]
kind = "line"
panel = "p"
from = [-0.2, -0.8]
to = [0.2, -0.8]
width = 3
color = [1, 0, 0]
key = "a line"
[[overlay]]
kind = "arrow"
panel = "p"
from = [-0.2, -0.9]
to = [0.2, -0.9]
width = 3
color = [1, 0, 0]
key = "an arrow"
)", "key.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  // The tallest run of red in a column of each sample's row (rows 24 px apart from the top).
  const auto tallest = [&](int y0, int y1) {
    int most = 0;
    for (int x = 0; x < 80; ++x) {
      int n = 0;
      for (int y = y0; y < y1; ++y) n += red(pixel(image, x, y));
      most = std::max(most, n);
    }
    return most;
  };
  const int line = tallest(10, 34), arrow = tallest(34, 58);
  CHECK(line > 0);
  CHECK(line <= 4);
  CHECK(arrow >= line + 3);
}

TEST_CASE("frame: a panel's key lists at most 16 marks, and the 17th is refused where its key was written", "[scenes][load][key][errors]") {
  const auto marks = [](int n) {
    std::string text = "[[panel]]\nname = \"p\"\n";
    for (int i = 0; i < n; ++i) text += "[[overlay]]\nkind = \"line\"\nkey = \"line " + std::to_string(i) + "\"\n";
    return text;
  };
  CHECK_NOTHROW(parse_scene(marks(16), "keys.toml"));
  // The 17th overlay's key is on line 3 + 16 * 3 + 2 = 53.
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(marks(17), "keys.toml"); }),
             Catch::StartsWith("keys.toml:53:7: panel p lists more than 16 marks in its key"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(marks(3000), "keys.toml"); }), Catch::Contains("lists more than 16 marks"));
}

TEST_CASE("frame: labels keep off the marks they do not name, the same for any thread count", "[scenes][frame][marks]") {
  // A label asked onto a line it does not name, in a view: drawn off it, and the frame the same
  // bytes whether the rasterizer runs on one thread or two.
  const Scene s = parse_scene(R"(
[canvas]
size = [320, 240]
[[panel]]
name = "v"
camera = { eye = [0, 0, 5], target = [0, 0, 0], fov = 40 }
[[object]]
name = "cube"
shape = "cube"
size = 0.6
[[overlay]]
kind = "line"
name = "across"
from = [-1.5, 0.8, 0]
to = [1.5, 0.8, 0]
width = 3
on_top = true
[[overlay]]
kind = "arrow"
name = "up"
from = [0, 0, 0]
to = [0, 0.8, 0]
on_top = true
[[overlay]]
kind = "label"
for = "up"
point = [0, 0.8, 0]
align = "center"
text = "tip"
size = 18
[[overlay]]
kind = "label"
point = [0.9, 0.8, 0]
align = "center"
text = "on the line"
size = 16
)", "labels.toml");
  FrameRenderer one(s, 1), two(s, 2);
  const Image a = one.render(0), b = two.render(0);
  CHECK(a.rgba == b.rgba);
  for (const std::string& p : one.text_problems()) UNSCOPED_INFO(p);
  CHECK(one.text_problems().empty());
  CHECK(two.text_problems() == one.text_problems());
}

TEST_CASE("frame: a text over a mark it does not name is a layout problem naming the mark", "[scenes][frame][marks]") {
  const std::string scene = R"(
[canvas]
size = [320, 200]
[[panel]]
name = "p"
kind = "plane"
axes = false
[[overlay]]
kind = "line"
name = "rule"
panel = "p"
from = [-1, 0]
to = [1, 0]
width = 3
[[overlay]]
kind = "text"
panel = "p"
at = [100, 104]
text = "over the rule"
)";
  const Scene over_scene = parse_scene(scene, "over.toml"), named_scene = parse_scene(scene + "for = \"rule\"\n", "named.toml");
  FrameRenderer over(over_scene, 1);
  over.draw(0);
  REQUIRE(over.text_problems().size() == 1);
  CHECK_THAT(over.text_problems()[0], Catch::Matches("panel 'p': \"over the rule\" prints over the line 'rule' \\([0-9]+ px\\)"));
  FrameRenderer named(named_scene, 1);
  named.draw(0);
  CHECK(named.text_problems().empty());
}
