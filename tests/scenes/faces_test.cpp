// The axis cube's face names (scenes/faces.cpp), looked at in the rendered pixels: each one
// upright, on the faces that face the eye, and legible against its face as shaded; and lines
// kept out of solids (marks.inside = "pierced").
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "renderer/draw/canvas.h"
#include "renderer/draw/marks.h"
#include "renderer/io/color.h"
#include "scenes/frame.h"
#include "scenes/load.h"
#include "test_support.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

const char* const kNames[6] = {"+X", "\u2212X", "+Y", "\u2212Y", "+Z", "\u2212Z"};

bool is_face_name(const std::string& t) {
  for (const char* n : kNames)
    if (t == n) return true;
  return false;
}

// The relative luminance of a pixel of an sRGB image.
float luminance(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return relative_luminance({decode_channel(p[0], Encoding::Srgb), decode_channel(p[1], Encoding::Srgb), decode_channel(p[2], Encoding::Srgb)});
}

// The face names a frame wrote, with their ink bounds.
std::vector<TextRecord> face_names(const FrameRenderer& r) {
  std::vector<TextRecord> names;
  for (const TextRecord& t : r.texts())
    if (is_face_name(t.text)) names.push_back(t);
  return names;
}

// A cube of size 1.6 seen straight down -Z through an orthographic camera, turned by `rotation`
// (a TOML inline table), with the tutorial's lights or those given.
Scene cube_scene(const std::string& rotation, const std::string& lights = "include = \"style/tutorial.toml\"\n", const std::string& more = "") {
  return parse_scene(lights + R"(
[canvas]
size = [240, 240]
[[panel]]
name = "v"
camera = { projection = "orthographic", eye = [0, 0, 5], half_height = 1.5 }
[[object]]
name = "c"
shape = "axis_cube"
size = 1.6
rotation = )" + rotation + "\n" + more,
                     std::string(KAITEN_TEST_DATA_DIR) + "/../scenes/tutorial/faces.toml");
}

// The contrast of a name's ink against the face round it, worst pixel against the ink: the
// ink is the extreme of the pixels inside its bounds (its letters' full pixels), the face the
// band 2 to 3 pixels outside them.
float worst_contrast(const Image& image, const TextRecord& t) {
  const int x0 = int(std::floor(t.x0)), y0 = int(std::floor(t.y0)), x1 = int(std::ceil(t.x1)), y1 = int(std::ceil(t.y1));
  std::vector<float> face;
  for (int y = y0 - 3; y < y1 + 3; ++y)
    for (int x = x0 - 3; x < x1 + 3; ++x)
      if (x < x0 - 1 || x >= x1 + 1 || y < y0 - 1 || y >= y1 + 1) face.push_back(luminance(image, x, y));
  float mean = 0;
  for (float l : face) mean += l / float(face.size());
  const bool dark_ink = mean > 0.18f;  // above it, black reads better than white
  float ink = dark_ink ? 1.0f : 0.0f;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) ink = dark_ink ? std::min(ink, luminance(image, x, y)) : std::max(ink, luminance(image, x, y));
  float worst = 21;
  for (float l : face) worst = std::min(worst, contrast_ratio(ink, l));
  return worst;
}

}  // namespace

TEST_CASE("faces: every name reads 4.5:1 against its face, whatever the turn and the light", "[scenes][faces]") {
  // The tutorial's lights, the same dimmed to a fifth, and a light from behind the cube (its
  // faces towards the eye lit by the ambient term alone): the faces from bright to dark.
  const std::string lightings[3] = {
      "include = \"style/tutorial.toml\"\n",
      "[[light]]\ndirection = [0.4, 0.8, 0.6]\ncolor = [0.2, 0.2, 0.2]\n",
      "[[light]]\ndirection = [0, 0.2, -1]\n",
  };
  const char* rotations[] = {
      "{ axis = [0, 1, 0], angle = 0 }",    "{ axis = [0, 1, 0], angle = 90 }",   "{ axis = [0, 1, 0], angle = 180 }",
      "{ axis = [0, 1, 0], angle = -90 }",  "{ axis = [1, 0, 0], angle = 90 }",   "{ axis = [1, 0, 0], angle = -90 }",
      "{ axis = [1, 1, 1], angle = 50 }",   "{ axis = [1, -2, 1], angle = 140 }", "{ axis = [-1, 1, 2], angle = 250 }",
  };
  std::set<std::string> seen;
  int names = 0;
  for (const std::string& lights : lightings)
    for (const char* rotation : rotations) {
      const Scene s = cube_scene(rotation, lights);
      FrameRenderer r(s, 1);
      const Image image = r.render(0);
      for (const TextRecord& t : face_names(r)) {
        CAPTURE(lights, rotation, t.text);
        CHECK(t.halo == 0);  // black or white was enough: the band round the ink is the face
        CHECK(worst_contrast(image, t) >= 4.5f);
        seen.insert(t.text), ++names;
      }
    }
  CHECK(seen.size() == 6);  // every face was looked at
  CHECK(names >= 27);       // at least one a render
}

TEST_CASE("faces: a face towards the eye shows its name upright, one turned away none", "[scenes][faces]") {
  const auto only = [](const FrameRenderer& r) {
    const auto names = face_names(r);
    REQUIRE(names.size() == 1);
    return names[0];
  };
  const Scene s0 = cube_scene("{ axis = [0, 0, 1], angle = 0 }"), s90 = cube_scene("{ axis = [0, 0, 1], angle = 90 }");
  const Scene s180 = cube_scene("{ axis = [0, 1, 0], angle = 180 }"), s80 = cube_scene("{ axis = [0, 1, 0], angle = 80 }");
  const Scene sball = cube_scene("{ axis = [0, 0, 1], angle = 0 }", "include = \"style/tutorial.toml\"\n",
                                 "[[object]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.7\nposition = [0, 0, 1.6]\n");
  FrameRenderer straight(s0, 1);
  straight.render(0);
  const TextRecord a = only(straight);
  CHECK(a.text == "+Z");
  CHECK(a.x1 - a.x0 > 1.3f * (a.y1 - a.y0));  // "+Z" upright is wider than tall
  // Turned a quarter about the line of sight: the face, and its name, the same on the screen
  // (a name turned with its face would stand on end, taller than wide).
  FrameRenderer turned(s90, 1);
  turned.render(0);
  const TextRecord b = only(turned);
  CHECK(b.text == "+Z");
  CHECK(b.x1 - b.x0 == Approx(a.x1 - a.x0).margin(1));
  CHECK(b.y1 - b.y0 == Approx(a.y1 - a.y0).margin(1));
  // Turned away: the face behind shows its name, the one that turned away none.
  FrameRenderer back(s180, 1);
  back.render(0);
  CHECK(only(back).text == "\u2212Z");
  // Turned 80° about Y: +Z is seen at a slant past kMinFacing, −X nearly face-on.
  FrameRenderer slant(s80, 1);
  slant.render(0);
  CHECK(only(slant).text == "\u2212X");
  // Hidden behind another object: no name.
  FrameRenderer hidden(sball, 1);
  hidden.render(0);
  CHECK(face_names(hidden).empty());
}

TEST_CASE("faces: the names are the same bytes for any thread count", "[scenes][faces]") {
  const Scene s = cube_scene("{ axis = [1, -2, 1], angle = 140 }");
  FrameRenderer one(s, 1), four(s, 4);
  CHECK(one.render(0).rgba == four.render(0).rgba);
}

namespace {

// A plain cube (no names) seen from a corner, and a line through it from its +X face to its
// +Z face, both in view, drawn as `inside` says (empty: no line).
Scene pierced_scene(const std::string& inside) {
  std::string text = R"(
[canvas]
size = [300, 300]
[[panel]]
name = "v"
camera = { projection = "orthographic", eye = [4, 3, 5], half_height = 1.6 }
[[light]]
direction = [0.4, 0.8, 0.6]
[[object]]
name = "c"
shape = "cube"
size = 1.6
)";
  if (!inside.empty())
    text += "[[overlay]]\nkind = \"line\"\nfrom = [1.8, 0.5, -0.7]\nto = [-0.7, -0.5, 1.8]\nwidth = 3\ncolor = [0, 0, 0]\ninside = \"" + inside + "\"\n";
  return parse_scene(text, "pierced.toml");
}

}  // namespace

TEST_CASE("marks: a pierced line leaves the faces between its dots as they were", "[scenes][faces][marks]") {
  // The line enters the +X face at A and leaves the +Z face at B (x = 0.8 and z = 0.8 on it).
  const Vec3f from{1.8f, 0.5f, -0.7f}, to{-0.7f, -0.5f, 1.8f};
  const Vec3f A = lerp(from, to, 0.4f), B = lerp(from, to, 0.6f);
  kaiten::View view;
  view.camera = Camera::orthographic({4, 3, 5}, {0, 0, 0}, {0, 1, 0}, 1.6f, 1, 0.1f, 100);
  view.width = view.height = 300;
  const Vec2f a = view.project(A)->canvas, b = view.project(B)->canvas;
  const Scene s0 = pierced_scene(""), s1 = pierced_scene("pierced"), s2 = pierced_scene("as_hidden");
  FrameRenderer bare(s0, 1), pierced(s1, 1), dashed(s2, 1);
  const Image none = bare.render(0), with = pierced.render(0), old = dashed.render(0);
  // Between the dots (past their radius, 1.5 + 0.6 x 3 px, and the stroke's edge), every pixel
  // along the line is the face's own; as hidden, the dashes cross it.
  int unchanged = 0, along = 0, dashes = 0;
  for (int i = 0; i <= 100; ++i) {
    const Vec2f p = lerp(a, b, float(i) / 100);
    if (length(p - a) < 6 || length(p - b) < 6) continue;
    const int x = int(p.x), y = int(p.y);
    ++along;
    unchanged += std::equal(none.pixel(x, y), none.pixel(x, y) + 3, with.pixel(x, y));
    dashes += !std::equal(none.pixel(x, y), none.pixel(x, y) + 3, old.pixel(x, y));
  }
  REQUIRE(along > 40);
  CHECK(unchanged == along);
  CHECK(dashes > along / 4);
  // A dot at each end of the part inside: dark where the face was light.
  for (const Vec2f& end : {a, b}) {
    CAPTURE(end.x, end.y);
    CHECK(luminance(with, int(end.x), int(end.y)) < 0.05f);
    CHECK(luminance(none, int(end.x), int(end.y)) > 0.1f);
  }
  // Outside the cube the line is drawn as ever.
  const Vec2f out = view.project(lerp(from, to, 0.1f))->canvas;
  CHECK(luminance(with, int(out.x), int(out.y)) < 0.05f);
}

TEST_CASE("marks: inside, bad values and places, are errors naming the key", "[scenes][faces][errors]") {
  const auto error = [](const std::string& text) { return test::error_message<SceneError>([&] { parse_scene(text, "bad.toml"); }); };
  CHECK_THAT(error("[marks]\ninside = \"sometimes\"\n"), Catch::Contains("bad.toml:2:10: marks.inside must be one of \"as_hidden\", \"pierced\", got \"sometimes\""));
  CHECK_THAT(error("[marks]\ninisde = \"pierced\"\n"), Catch::Contains("bad.toml:2:1") && Catch::Contains("inisde"));
  CHECK_THAT(error("[[overlay]]\nkind = \"line\"\nto = [1, 1, 1]\ninside = \"pierced\"\non_top = true\n"),
             Catch::Contains("bad.toml:4:10: overlay[0].inside is for a depth-tested line"));
  CHECK_THAT(error("[[overlay]]\nkind = \"point\"\ninside = \"pierced\"\n"), Catch::Contains("overlay[0].inside belongs to axes, arrow, line overlays, not to a point"));
  CHECK_THAT(error("[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[overlay]]\nkind = \"line\"\nto = [1, 1]\ninside = \"pierced\"\n"),
             Catch::Contains("bad.toml:7:10: overlay[0].inside: panel p is a plane"));
  // The style's choice is every overlay's, unless it says.
  const Scene s = parse_scene("[marks]\ninside = \"pierced\"\n[[overlay]]\nkind = \"line\"\nto = [1, 1, 1]\n[[overlay]]\nkind = \"arrow\"\ninside = \"as_hidden\"\n", "ok.toml");
  CHECK(s.overlays[0].inside == Inside::Pierced);
  CHECK(s.overlays[1].inside == Inside::AsHidden);
}
