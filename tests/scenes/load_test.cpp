// The scene loader: what a good scene becomes, and a table of malformed scenes, each with
// the message (file:line:column and what was expected) a user sees.
#include "scenes/load.h"

#include <fstream>

#include "scenes/tracks.h"
#include "test_support.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {
const char* kGood = R"(
[canvas]
size = [320, 200]
samples = 8
background = "#808080"
[timeline]
duration = 2
fps = 10
[layout]
cols = 2
caption = "t = {t}"
[[panel]]
name = "left"
title = "L"
camera = { orbit = [5, 30, 20], fov = 30 }
[[panel]]
name = "right"
camera = { projection = "orthographic", eye = [0, 0, 5], half_height = 1.5 }
[material.red]
color = [0.8, 0.1, 0.1]
shading = "flat"
[[track]]
name = "spin"
keys = [ { t = 0, quat = [1, 0, 0, 0] }, { t = 0.5, axis = [0, 1, 0], angle = 90 }, { t = 1, euler = [180, 0, 0], convention = "intrinsic-YXZ" } ]
[[object]]
name = "stand"
shape = "cylinder"
panel = "left"
[[object]]
name = "head"
shape = "torus"
segments = [12, 6]
parent = "stand"
material = "red"
track = "spin"
interpolation = "euler"
convention = "intrinsic-ZYX"
easing = "in-out"
[[overlay]]
kind = "text"
text = "{quat:head:.2} {euler:head:extrinsic-XYZ}"
)";
}  // namespace

TEST_CASE("scene: a good scene, every part", "[scenes][load]") {
  const Scene s = parse_scene(kGood, "good.toml");
  CHECK(s.name == "good");
  CHECK(s.width == 320);
  CHECK(s.samples == 8);
  CHECK(s.frames == 21);  // 2 s at 10 fps: frames 0..20
  CHECK(s.panels.size() == 2);
  CHECK(s.panels[1].camera.orthographic);
  CHECK(std::abs(length(s.panels[0].camera.eye - s.panels[0].camera.target) - 5) < 1e-12);
  REQUIRE(s.objects.size() == 2);
  CHECK(s.objects[1].parent == 0);
  CHECK(s.objects[1].panel == 0);
  CHECK(s.objects[1].mesh->triangle_count() == 12 * 6 * 2);
  CHECK(s.objects[1].material.shading == Shading::Flat);
  CHECK(s.objects[1].motion.interpolation == Interpolation::Euler);
  CHECK(s.objects[1].motion.convention.name() == "intrinsic-ZYX");
  REQUIRE(s.tracks[0].keys.size() == 3);
  CHECK(angle_between(s.tracks[0].keys[1].rotation, Quatd::from_axis_angle({0, 1, 0}, pi<double> / 2)) < 1e-15);
  CHECK(s.tracks[0].keys[2].euler.has_value());
  CHECK(s.overlays[0].panel == -1);
  CHECK(std::abs(s.background.x - srgb_to_linear(128 / 255.0f)) < 1e-6f);
  // Placeholders expand to live values.
  CHECK(expand_placeholders("{frame}/{frames} t={t:.3} {{x}}", s, 10) == "10/21 t=0.500 {x}");
  CHECK(expand_placeholders("{matrix:stand:.1}", s, 0) == "[1.0 0.0 0.0; 0.0 1.0 0.0; 0.0 0.0 1.0]");
  CHECK(expand_placeholders("{matrix:stand:2:.1}", s, 0) == "0.0   1.0   0.0");
  CHECK(expand_placeholders("{matrix:stand:3:3:.2}", s, 0) == "1.00");
  CHECK_THROWS_WITH(check_placeholders("{matrix:stand:4}", s), Catch::Contains("a matrix's rows and columns are 1, 2 or 3"));
}

TEST_CASE("scene: --set overrides are checked like the file", "[scenes][load]") {
  const Scene s = parse_scene(kGood, "good.toml", {parse_override("canvas.samples=1"), parse_override("object.head.position=[0, 2, 0]"),
                                                   parse_override("object.0.scale=2")});
  CHECK(s.samples == 1);
  CHECK(s.objects[1].position == Vec3d{0, 2, 0});
  CHECK(s.objects[0].scale == Vec3d{2, 2, 2});
  CHECK_THROWS_WITH(parse_scene(kGood, "good.toml", {parse_override("canvas.samples=3")}),
                    Catch::Contains("--set canvas.samples=3: canvas.samples must be 1, 4 or 8, got 3"));
  CHECK_THROWS_WITH(parse_scene(kGood, "good.toml", {parse_override("object.nobody.scale=2")}), Catch::Contains("no object named or numbered 'nobody'"));
  CHECK_THROWS_WITH(parse_override("canvas.samples"), Catch::Contains("expected KEY=VALUE"));
}

TEST_CASE("scene: malformed scenes say where and what", "[scenes][load][errors]") {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"[canvas]\nsamples = 3\n", "bad.toml:2:11: canvas.samples must be 1, 4 or 8, got 3"},
      {"[canvas]\nsize = [0, 10]\n", "bad.toml:2:9: canvas.size must be from 1 to 16384, got 0"},
      {"[canvas]\nsize = [-5, 10]\n", "canvas.size must be from 1 to 16384, got -5"},
      {"[canvas]\nsize = [10.5, 10]\n", "canvas.size must be whole pixels"},
      {"[canvas]\nsize = 640\n", "canvas.size must be an array of 2 numbers, got an integer"},
      {"[canvas]\nbackground = \"red\"\n", "canvas.background must be \"#rrggbb\", \"transparent\" or [r, g, b], got \"red\""},
      {"[canvas]\nbackground = [1, nan, 0]\n", "canvas.background must be a finite number, got nan"},
      {"[canvas]\nbackground = [1, inf, 0]\n", "canvas.background must be a finite number, got inf"},
      {"[canvas]\nsamples = 4\ncolour = 1\n", "bad.toml:3:1: unknown key canvas.colour (expected size, background, samples, encoding, look, print, dpi, shadows)"},
      {"[camvas]\n", "bad.toml:1:2: unknown key camvas"},
      {"[timeline]\nframes = 0\n", "timeline.frames must be from 1 to 1000000, got 0"},
      {"[timeline]\nframes = 10\nduration = 1\n", "timeline takes frames or duration, not both"},
      {"[timeline]\nframes = \"ten\"\n", "timeline.frames must be a whole number, got a string"},
      {"[[object]]\nshape = \"cube\"\n", "bad.toml:1:1: object[0].name is required"},
      {"[[object]]\nname = \"a\"\nshape = \"teapot\"\n", "object.a.shape must be one of \"cube\""},
      {"[[object]]\nname = \"a\"\nshape = \"obj\"\nfile = \"missing.obj\"\n", "object.a.file: missing.obj: no such file"},
      {"[[object]]\nname = \"a\"\nshape = \"torus\"\nsegments = [2, 8]\n", "object.a.segments must be from 3 to 4096, got 2"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\nparent = \"b\"\n[[object]]\nname = \"b\"\nshape = \"cube\"\nparent = \"a\"\n",
       "object.a.parent: no earlier object is named \"b\" (a parent comes before its children, so there are no cycles)"},
      {"[[object]]\nname = \"a\"\nshape = \"torus\"\nsegments = [4096, 4096]\n", "object.a.segments makes 33554432 triangles, more than a primitive may have (4194304)"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\nparent = \"a\"\n", "an object cannot be its own parent"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\n[[object]]\nname = \"a\"\nshape = \"cube\"\n", "bad.toml:5:8: an object named \"a\" exists already"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\ntrack = \"none\"\n", "object.a.track: no track is named \"none\""},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\ninterpolation = \"slerp\"\n", "object.a.interpolation needs a track to act on"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, quat = [1, 0, 0, 0]}]\n[[object]]\nname = \"a\"\nshape = \"cube\"\ntrack = \"k\"\ninterpolation = \"euler\"\n",
       "object.a.convention is required with interpolation = \"euler\""},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, euler = [1, 2, 3]}]\n", "track k.keys[0].convention is required with euler"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, euler = [1, 2, 3], convention = \"XYZ\"}]\n",
       "track k.keys[0].convention must be intrinsic-ABC or extrinsic-ABC"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, axis = [0, 0, 0], angle = 90}]\n", "track k.keys[0].axis must not be the zero vector"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, quat = [0, 0, 0, 0]}]\n", "is the zero quaternion, which is not a rotation"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0.5, quat = [1, 0, 0, 0]}, {t = 0.5, quat = [1, 0, 0, 0]}]\n",
       "track k.keys[1].t must be later than the key before (0.5), got 0.5"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 2, quat = [1, 0, 0, 0]}]\n", "track k.keys[0].t must be from 0 to 1, got 2"},
      {"[[track]]\nname = \"k\"\nkeys = [{t = 0, quat = [1, 0, 0, 0], axis = [1, 0, 0], angle = 3}]\n", "needs exactly one of quat"},
      {"[[panel]]\nname = \"p\"\ncamera = { eye = [0, 0, 0] }\n", "the eye is at the target"},
      {"[[panel]]\nname = \"p\"\ncamera = { eye = [0, 5, 0] }\n", "up is parallel to the view direction"},
      {"[[panel]]\nname = \"p\"\nkind = \"plot\"\n", "panel.p.objects is required"},
      {"[[panel]]\nname = \"p\"\nkind = \"plot\"\nobjects = [\"ghost\"]\n", "bad.toml:4:12: panel p: no object is named \"ghost\""},
      {"[[panel]]\nname = \"p\"\nquantity = \"angular_speed\"\n", "panel.p.quantity belongs to a plot panel (kind = \"plot\")"},
      {"[[panel]]\nname = \"p\"\nkind = \"plot\"\nobjects = [\"a\"]\n[[object]]\nname = \"a\"\nshape = \"cube\"\npanel = \"p\"\n",
       "object.a.panel: \"p\" is a plot panel; objects and marks go in a view"},
      {"[[overlay]]\nkind = \"text\"\ntext = \"{quat:nobody}\"\n", "overlay[0].text: {quat:nobody}: no object is named \"nobody\""},
      {"[[overlay]]\nkind = \"text\"\ntext = \"{euler:x}\"\n", "{euler:x}: expected {euler:OBJECT:CONVENTION}"},
      {"[[overlay]]\nkind = \"text\"\ntext = \"open { brace\"\n", "an unclosed { (write {{ for a brace)"},
      {"[layout]\ncaption = \"{angle:ghost}\"\n", "bad.toml:2:11: layout.caption: {angle:ghost}: no object is named \"ghost\""},
      {"[[overlay]]\nkind = \"trail\"\n", "overlay[0].object is required: a trail follows a point of an object"},
      {"[[overlay]]\nkind = \"sparkle\"\n", "overlay[0].kind must be one of \"trail\""},
      {"[[overlay]]\nkind = \"gimbal\"\n", "overlay[0].object is required: a gimbal shows the rings of an object"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\n[[overlay]]\nkind = \"gimbal\"\nobject = \"a\"\n",
       "overlay[0].convention is required for a gimbal"},
      {"[[object]]\nname = \"a\"\nshape = \"cube\"\n[[overlay]]\nkind = \"gimbal\"\nobject = \"a\"\nconvention = \"ZYX\"\n",
       "overlay[0].convention must be intrinsic-ABC or extrinsic-ABC, got \"ZYX\""},
      {"include = \"missing-style.toml\"\n", "bad.toml:1:11: include \"missing-style.toml\""},
      {"[canvas\n", "bad.toml:1:8:"},
      {"[[light]]\nkind = \"point\"\nposition = [1, 2]\n", "light[0].position must be an array of 3 numbers, got an array of 2"},
      {"[[panel]]\nname = \"p\"\ncamera = { eye = [1e-300, 0, 0] }\n", "the eye is at the target (less than 1e-6 apart)"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\nrange = [1, 0, 0, 1]\n", "panel.p.range must be [x_min, x_max, y_min, y_max] with each max above its min"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\ngrid = 0.001\n", "bad.toml:4:8: panel.p.grid of 0.001 draws more than 200 lines"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\ncamera = { eye = [0, 0, 5] }\n", "panel.p.camera: only a view has a camera"},
      {"[[panel]]\nname = \"p\"\nrange = [0, 1, 0, 1]\n", "panel.p.range belongs to a plane panel (kind = \"plane\")"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"a\"\nshape = \"cube\"\n", "panel p is a plane, which draws no meshes"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[overlay]]\nkind = \"axes\"\npanel = \"p\"\n", "panel p is a plane, which has its own axes"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[overlay]]\nkind = \"point\"\npanel = \"p\"\npoint = [1]\n",
       "overlay[0].point must be [x, y] (or [x, y, z]) in a plane"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\n[[overlay]]\nkind = \"text\"\ntext = \"{metric:a:bogus}\"\n", "unknown metric \"bogus\" (arc_length, geodesic"},
      {"[[overlay]]\nkind = \"line\"\ndash = [1]\n", "overlay[0].dash must be [on, off] in pixels"},
      {"[[overlay]]\nkind = \"text\"\ntext = \"q_{1\"\n", "an unclosed { of a markup group (q_{1}, x^{2})"},
      {"[[overlay]]\nkind = \"text\"\ntext = \"a^{b^{c}}\"\n", "markup groups do not nest"},
      {"[[overlay]]\nkind = \"line\"\nto = [1, 0, 0]\nsamples = 3\n", "bad.toml:4:11: overlay[0].samples belongs to trail overlays, not to a line"},
      {"[[overlay]]\nkind = \"arrow\"\nto = [1, 0, 0]\nmarks = 3\n", "bad.toml:4:9: overlay[0].marks belongs to line overlays, not to an arrow"},
      {"[[overlay]]\nkind = \"arrow\"\nto = [1, 0, 0]\nquaternion = \"wz\"\n", "quaternion draws an object's quaternion as a point of a plane: it needs a plane panel and an object"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[overlay]]\nkind = \"line\"\nto = [1, 0]\nhidden = \"dashed\"\n", "panel p is a plane, where nothing hides a mark"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"ghost\"\nobject = \"c\"\n", "panel p is a plane, which shows no objects; a ghost goes in a view"},
      {"[[object]]\nname = \"c\"\nshape = \"cube\"\n[[overlay]]\nkind = \"ghost\"\nobject = \"c\"\nt = 2\n", "overlay[0].t must be from 0 to 1"},
      {"[[overlay]]\nkind = \"label\"\ntext = \"a\"\nt = 0.5\n", "bad.toml:4:5: overlay[0].t places a mark where its object is at that time: it needs an object"},
      {"[[object]]\nname = \"c\"\nshape = \"cube\"\n[[overlay]]\nkind = \"arrow\"\nobject = \"c\"\nt = 0.5\n", "bad.toml:7:5: overlay[0].t belongs to point, label, ghost overlays, not to an arrow"},
      {"[[overlay]]\nkind = \"arrow\"\nto = [1, 0, 0]\nto_onto = [0, 0, 0]\n", "bad.toml:4:11: overlay[0].to_onto is the normal of the plane the point is dropped onto: it must not be zero"},
      {"[[overlay]]\nkind = \"arc\"\nfrom = [1, 0, 0]\nto = [0, 1, 0]\nto_onto = [0, 0, 1]\n", "overlay[0].to_onto belongs to arrow, line overlays, not to an arc"},
      {"[[overlay]]\nkind = \"arrow\"\nfrom = [1, 0, 0]\nto = [1, 0, 0]\n", "overlay[0]: from and to are the same point, so there is nothing to draw"},
      {"[[overlay]]\nkind = \"label\"\ntext = \"a\"\nhalo = -1\n", "overlay[0].halo must be from 0 to 20, got -1"},
      {"[[overlay]]\nkind = \"point\"\ndash = [2, 2]\n", "overlay[0].dash belongs to trail, arrow, line, arc overlays, not to a point"},
      {"[[overlay]]\nkind = \"text\"\ntext = \"x\"\noffset = [1, 1]\n", "overlay[0].offset belongs to label overlays, not to a text"},
      {"[[overlay]]\nkind = \"arc\"\nfrom = [1, 0, 0]\nto = [2, 0, 0]\n", "overlay[0]: from and to are the same direction, so the arc between them is empty"},
      {"[[overlay]]\nkind = \"arc\"\nfrom = [1, 0, 0]\nto = [-1, 0, 0]\n", "opposite directions, so the arc between them has no one shorter way"},
      {"[[overlay]]\nkind = \"arc\"\nfrom = [0, 0, 0]\n", "from and to must not be zero"},
      {"[[overlay]]\nkind = \"arrow\"\nfrom = [1, 0, 0]\n", "overlay[0]: from and to are the same point, so there is nothing to draw"},
      {"[[object]]\nname = \"a\"\nshape = \"trail\"\n[[overlay]]\nkind = \"trail\"\nobject = \"a\"\nsamples = 1\n", "object.a.shape must be one of"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\n[[overlay]]\nkind = \"trail\"\nobject = \"a\"\nsamples = 1\n", "overlay[0].samples must be from 2 to 100000, got 1"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\n[[overlay]]\nkind = \"trail\"\nobject = \"a\"\nring = 2\n", "overlay[0].ring draws a trail's dots as rings: it needs dots = true"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\n[[overlay]]\nkind = \"arrow\"\nobject = \"a\"\nto = [1, 0, 0]\nring = 2\n", "overlay[0].ring belongs to trail, point overlays, not to an arrow"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\n[[overlay]]\nkind = \"point\"\nobject = \"a\"\nleader = true\n", "overlay[0].leader belongs to label overlays, not to a point"},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\nsize = 1\n", "bad.toml:4:8: object.a.size means nothing for shape \"none\""},
      {"[[object]]\nname = \"a\"\nshape = \"none\"\nmaterial = \"x\"\n", "object.a.material means nothing for shape \"none\", which draws nothing"},
      {"[[object]]\nname = \"a\"\nshape = \"axis_cube\"\nsegments = [4, 4]\n", "object.a.segments is not a key of shape \"axis_cube\""},
      {"[[object]]\nname = \"a\"\nshape = \"arrow\"\nshaft_radius = 0.5\n", "object.a.head_radius (0.08) must be wider than shaft_radius (0.5)"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\nrange = [0, 1e-7, 0, 1]\n", "panel.p.range must span at least 1e-6 on each axis"},
      {"[timeline]\nframes = 1.5\n", "timeline.frames must be a whole number, got 1.5"},
      {"[[overlay]]\nkind = \"label\"\ntext = \"a\"\nkey = \"b\"\n", "bad.toml:4:7: overlay[0].key: a label is not listed in a key; give it to the mark it belongs to"},
      {"[[object]]\nname = \"c\"\nshape = \"cube\"\n[[overlay]]\nkind = \"ghost\"\nobject = \"c\"\nkey = \"b\"\n", "overlay[0].key: a ghost is not listed in a key"},
      {"[[overlay]]\nkind = \"arrow\"\nkey = \"\"\n", "bad.toml:3:7: overlay[0].key is empty: leave it out, or say what the mark means"},
      {"[[overlay]]\nkind = \"arrow\"\nkey = \"a\\nb\"\n", "overlay[0].key holds a line break; a key's entry is one line"},
      {"[[overlay]]\nkind = \"arrow\"\nkey = \"{quat:nobody}\"\n", "overlay[0].key: {quat:nobody}: no object is named \"nobody\""},
      {"[[overlay]]\nkind = \"arrow\"\nkey = { en = \"a\", fr = \"b\", xyz = \"c\" }\n", "overlay[0].key: \"xyz\" is not a language code"},
      {"[[panel]]\nname = \"p\"\nkey = \"middle\"\n", "panel.p.key must be one of"},
      {"[[overlay]]\nkind = \"arrow\"\nname = \"overlay[0]\"\n", "overlay[0].name: names of the form overlay[N] are the unnamed overlays' own"},
      {"[[overlay]]\nkind = \"arrow\"\nname = \"  \"\n", "overlay[0].name must not be empty or blank"},
      {"[[overlay]]\nkind = \"arrow\"\nname = \"a\\u001bb\"\n", "overlay[0].name holds a control character"},
      {"[[overlay]]\nkind = \"arrow\"\n[[overlay]]\nkind = \"label\"\ntext = \"x\"\nfor = \"\"\n", "overlay[1].for names an overlay: an empty name names none"},
      {"[[overlay]]\nkind = \"arrow\"\nname = \"a\"\n[[overlay]]\nkind = \"label\"\ntext = \"x\"\nfor = [\"a\", \"a\"]\n", "overlay[1].for names \"a\" twice"},
      {"[[overlay]]\nkind = \"arrow\"\n[[overlay]]\nkind = \"label\"\ntext = \"x\"\nfor = \"overlay[1]\"\n", "overlay[1].for: no overlay above this one is named \"overlay[1]\""},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"trail\"\nobject = \"c\"\npanel = \"p\"\nmap = \"lonlat\"\npoint = [0, 0, 0]\n", "overlay[0].point of a map overlay is a point of the globe"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"trail\"\nobject = \"c\"\npanel = \"p\"\nmap = \"lonlat\"\npoint = [0, 1]\n", "overlay[0].point of a map overlay is a point of the globe"},
      {"[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"trail\"\nobject = \"c\"\nmap = \"lonlat\"\n", "overlay[0].map draws where an object's point is on a globe as a latitude-longitude map: it needs a plane panel and an object"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[overlay]]\nkind = \"point\"\npanel = \"p\"\nmap = \"lonlat\"\n", "it needs a plane panel and an object"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"point\"\nobject = \"c\"\npanel = \"p\"\nmap = \"mercator\"\n", "overlay[0].map must be"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"point\"\nobject = \"c\"\npanel = \"p\"\nquaternion = \"wz\"\nmap = \"lonlat\"\n", "map and quaternion are two readings of the object: give one"},
      {"[[panel]]\nname = \"p\"\nkind = \"plane\"\n[[object]]\nname = \"c\"\nshape = \"none\"\n[[overlay]]\nkind = \"arrow\"\nobject = \"c\"\npanel = \"p\"\nmap = \"lonlat\"\n", "overlay[0].map belongs to trail, point overlays, not to an arrow"},
      {"[[panel]]\nname = \"p\"\nkind = \"plot\"\nkey = \"top-left\"\n", "panel.p.key: a plot's legend finds its own corner"},
      {"[[panel]]\nname = \"p\"\n[[panel]]\nname = \"q\"\n", "bad.toml:3:1: 2 panels do not fit a layout of 1 x 1"},
      {"include = \"\"\n", "include \"\": an empty name"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.text);
    CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(c.text, "bad.toml"); }), Catch::Contains(c.message));
  }
}

TEST_CASE("scene: includes merge under the scene — cycles are errors", "[scenes][load][include]") {
  const auto dir = std::filesystem::temp_directory_path() / "kaiten-scene-include";
  std::filesystem::create_directories(dir);
  const auto put = [&](const char* name, const char* text) { std::ofstream(dir / name) << text; };
  put("style.toml", "[canvas]\nsamples = 8\nbackground = \"#102030\"\n[material.ink]\ncolor = [0, 0, 0]\n");
  put("scene.toml", "include = \"style.toml\"\n[canvas]\nsamples = 1\n[[object]]\nname = \"a\"\nshape = \"cube\"\nmaterial = \"ink\"\n");
  const Scene s = load_scene(dir / "scene.toml");
  CHECK(s.samples == 1);  // the scene's own value wins
  CHECK(std::abs(s.background.x - srgb_to_linear(16 / 255.0f)) < 1e-6f);  // the style's fills in
  CHECK(s.objects[0].material.base_color == Vec3f{0, 0, 0});
  put("a.toml", "include = \"b.toml\"\n");
  put("b.toml", "include = \"a.toml\"\n");
  CHECK_THROWS_WITH(load_scene(dir / "a.toml"), Catch::Contains("b.toml:1:11: include \"a.toml\" includes itself (a cycle)"));
  put("wrong.toml", "[canvas]\nsamples = 5\n");
  put("uses-wrong.toml", "include = \"wrong.toml\"\n");
  CHECK_THROWS_WITH(load_scene(dir / "uses-wrong.toml"), Catch::Contains("wrong.toml:2:11: canvas.samples must be 1, 4 or 8, got 5"));
}

TEST_CASE("scene: what would crash or hang a parser is refused first", "[scenes][load][errors]") {
  // toml++ recurses once a part of a dotted key: 50,000 parts overflowed its stack.
  std::string deep = "a";
  for (int i = 0; i < 50000; ++i) deep += ".a";
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(deep + " = 1\n", "deep.toml"); }),
             Catch::Contains("deep.toml:1:128: a dotted key of more than 64 parts"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("[" + deep + "]\n", "deep.toml"); }), Catch::Contains("a dotted key of more than 64 parts"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("x = { " + deep + " = 1 }\n", "deep.toml"); }), Catch::Contains("a dotted key of more than 64 parts"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {parse_override(deep + "=1")}); }), Catch::Contains("a key of more than 64 parts"));
  // Dots in strings, comments and values are not keys.
  std::string dots(200, '.');
  CHECK_NOTHROW(parse_scene("# " + dots + "\n[layout]\ncaption = \"" + dots + "\"\n[canvas]\nbackground = [0.5, 0.5, 0.5]\n", "dots.toml"));
  // The triangle budget is counted before a shape is built: the ninth sphere of 4 million is refused unbuilt.
  std::string spheres;
  for (int i = 0; i < 9; ++i) spheres += "[[object]]\nname = \"s" + std::to_string(i) + "\"\nshape = \"sphere\"\nsegments = [4096, 512]\n";
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(spheres, "big.toml"); }),
             Catch::Contains("object.s8.shape: this sphere has up to 4194304 triangles, more than the scene has left (0 of 33554432)"));
  // --set takes one value: a newline cannot smuggle in a table.
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {parse_override("canvas.samples=4\n[timeline]\nframes = 9")}); }),
             Catch::Contains("VALUE must be one TOML value"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {parse_override("include=\"x.toml\"")}); }),
             Catch::Contains("include is read with the file"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {parse_override("panel.left.bogus=1")}); }),
             Catch::Contains("--set panel.left.bogus=1: unknown key panel.left.bogus"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {parse_override("nothing.here=1")}); }),
             Catch::Contains("--set nothing.here=1: unknown key nothing"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(kGood, "good.toml", {{"canvas.samples", "3", "--samples 3"}}); }),
             Catch::Contains("--set canvas.samples=3 (--samples 3): canvas.samples must be 1, 4 or 8, got 3"));
  // kGood's timeline has a duration: setting frames replaces it, and the other way round.
  CHECK(parse_scene(kGood, "good.toml", {parse_override("timeline.frames=7")}).frames == 7);
}

TEST_CASE("scene: planes, frames, axis cubes, metrics and markup", "[scenes][load]") {
  const char* text = R"(
[timeline]
frames = 11
[layout]
cols = 2
[[panel]]
name = "plane"
kind = "plane"
range = [-1.5, 1.5, -1.2, 1.2]
grid = 0.5
x_label = "Re"
y_label = "Im"
unit_circle = true
[[panel]]
name = "view"
[[track]]
name = "turn"
keys = [{ t = 0, euler = [170, 10, 0], convention = "intrinsic-ZYX" }, { t = 1, euler = [-170, 10, 0], convention = "intrinsic-ZYX" }]
[[object]]
name = "rotor"
shape = "none"
panel = "plane"
rotation = { axis = [0, 0, 1], angle = 90 }
[[object]]
name = "e"
shape = "axis_cube"
panel = "view"
track = "turn"
interpolation = "euler"
convention = "intrinsic-ZYX"
[[object]]
name = "s"
shape = "none"
panel = "view"
track = "turn"
[[overlay]]
kind = "arrow"
panel = "plane"
object = "rotor"
to = [1, 0]
dash = [6, 4]
[[overlay]]
kind = "label"
panel = "plane"
point = [1, 0]
offset = [8, -8]
text = "q_{1} = {metric:e:arc_length:.1} vs {metric:s:arc_length:.1}, ratio {metric:e:length_ratio:.2}, x^{2}, q_{{frames}}"
)";
  const Scene s = parse_scene(text, "plane.toml");
  REQUIRE(s.panels.size() == 2);
  CHECK(s.panels[0].kind == PanelKind::Plane);
  CHECK(s.panels[0].plane.x0 == -1.5);
  CHECK(s.panels[0].plane.y_label == "Im");
  CHECK(s.panels[0].plane.unit_circle);
  CHECK(s.panels[0].plane.grid == 0.5);
  // Without a grid, a round step of 5 to 10 lines: 2e6 across is a step of 2e5 (not a million lines of 1).
  CHECK(parse_scene("[[panel]]\nname = \"p\"\nkind = \"plane\"\nrange = [-1e6, 1e6, -1, 1]\n", "p.toml").panels[0].plane.grid == 2e5);
  CHECK(parse_scene("[[panel]]\nname = \"p\"\nkind = \"plane\"\n", "p.toml").panels[0].plane.grid == 0.5);
  CHECK(s.objects[0].mesh == nullptr);
  REQUIRE(s.objects[1].mesh);
  CHECK(s.objects[1].mesh->triangle_count() == 12);
  REQUIRE(s.objects[1].texture);
  CHECK(s.objects[1].material.texture == s.objects[1].texture.get());
  CHECK(s.overlays[0].from == Vec3d{0, 0, 0});
  CHECK(s.overlays[0].to == Vec3d{1, 0, 0});
  CHECK(s.overlays[0].stroke.dash == std::vector<float>{6, 4});
  // Euler angles sweep 340° where slerp turns 20°: the path metrics say so, and the markup
  // groups q_{1} and x^{2} pass through as markup, not placeholders.
  CHECK(expand_placeholders(s.overlays[1].text, s, 0) == "q_{1} = 340.0\\circ vs 20.0\\circ, ratio 17.00, x^{2}, q_{11}");
}

TEST_CASE("scene: an OBJ named in a style file is found beside the style", "[scenes][load][include]") {
  const auto dir = std::filesystem::temp_directory_path() / "kaiten-scene-include-obj";
  std::filesystem::create_directories(dir / "style");
  std::ofstream(dir / "style" / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "style" / "style.toml") << "[[object]]\nname = \"m\"\nshape = \"obj\"\nfile = \"tri.obj\"\n";
  std::ofstream(dir / "scene.toml") << "include = \"style/style.toml\"\n";
  const Scene s = load_scene(dir / "scene.toml");
  REQUIRE(s.objects.size() == 1);
  CHECK(s.objects[0].mesh->triangle_count() == 1);
  CHECK(std::find(s.sources.begin(), s.sources.end(), dir / "style" / "tri.obj") != s.sources.end());
}

TEST_CASE("scene: a load names the files it read or tried, also when it fails", "[scenes][load][include]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "kaiten-scene-tried";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto put = [&](const char* name, const char* text) { std::ofstream(dir / name) << text; };
  using Files = std::vector<fs::path>;
  Files tried;
  // A watch waits for these: the scene itself, missing; an include that is missing; one that is
  // broken; an OBJ that is missing.
  CHECK_THROWS_AS(load_scene(dir / "none.toml", {}, "en", &tried), SceneError);
  CHECK(tried == Files{dir / "none.toml"});
  put("scene.toml", "include = [\"good.toml\", \"missing.toml\"]\n");
  put("good.toml", "[canvas]\nsamples = 1\n");
  CHECK_THROWS_AS(load_scene(dir / "scene.toml", {}, "en", &tried), SceneError);
  CHECK(tried == Files{dir / "scene.toml", dir / "good.toml", dir / "missing.toml"});
  put("missing.toml", "samples = \n");
  CHECK_THROWS_AS(load_scene(dir / "scene.toml", {}, "en", &tried), SceneError);
  CHECK(tried == Files{dir / "scene.toml", dir / "good.toml", dir / "missing.toml"});
  put("missing.toml", "[[object]]\nname = \"m\"\nshape = \"obj\"\nfile = \"gone.obj\"\n");
  CHECK_THROWS_AS(load_scene(dir / "scene.toml", {}, "en", &tried), SceneError);
  CHECK(tried == Files{dir / "scene.toml", dir / "good.toml", dir / "missing.toml", dir / "gone.obj"});
  std::ofstream(dir / "gone.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const Scene s = load_scene(dir / "scene.toml", {}, "en", &tried);
  CHECK(tried == s.sources);
  CHECK(tried.size() == 4);
}

TEST_CASE("scene: texts per language, and what a gallery says of a figure", "[scenes][load][lang]") {
  const char* text = R"(
[figure]
title = { en = "Gimbal lock", ja = "ジンバルロック" }
summary = "Three rings."
article = { en = "Fig 1", ja = "図 1" }
[layout]
caption = { en = "t = {t:.1}", ja = "時刻 {t:.1}" }
[[panel]]
name = "p"
title = { en = "rings", ja = "リング" }
)";
  const Scene en = parse_scene(text, "fig.toml");
  CHECK(en.lang == "en");
  CHECK(en.figure.title == "Gimbal lock");
  CHECK(en.figure.summary == "Three rings.");  // one string serves every language
  CHECK(en.panels[0].title == "rings");
  const Scene ja = parse_scene(text, "fig.toml", {}, "ja");
  CHECK(ja.figure.title == "ジンバルロック");
  CHECK(ja.figure.article == "図 1");
  CHECK(expand_placeholders(ja.caption, ja, 0) == "時刻 0.0");
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(text, "fig.toml", {}, "de"); }),
             Catch::Contains("fig.toml:3:9: figure.title has no \"de\" text (it has en, ja)"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(text, "fig.toml", {}, "japanese"); }),
             Catch::Contains("language \"japanese\": expected a two-letter code such as en or ja"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("[layout]\ncaption = { english = \"x\" }\n", "c.toml"); }),
             Catch::Contains("layout.caption: \"english\" is not a language code (two letters: en, ja)"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("[figure]\nsummary = \"x\"\n", "f.toml"); }),
             Catch::Contains("figure.title is required"));
}

TEST_CASE("scene: {turned} counts the whole way round, {quat:OBJ:w} one component, with a true minus", "[scenes][load][placeholders]") {
  const Scene s = parse_scene(R"(
[timeline]
frames = 5
[[track]]
name = "spin"
keys = [{ t = 0, axis = [0, 0, 1], angle = 0 }, { t = 0.25, axis = [0, 0, 1], angle = 90 }, { t = 0.5, axis = [0, 0, 1], angle = 180 },
        { t = 0.75, axis = [0, 0, 1], angle = 270 }, { t = 1, axis = [0, 0, 1], angle = 360 }]
[[object]]
name = "cube"
shape = "cube"
track = "spin"
)", "turned.toml");
  CHECK(expand_placeholders("{turned:cube:.0}", s, 2) == "180\\circ");
  CHECK(expand_placeholders("{turned:cube:.0}", s, 4) == "360\\circ");  // a full turn, where {angle} says 0
  CHECK(expand_placeholders("{angle:cube:.0}", s, 4) == "0\\circ");
  CHECK(expand_placeholders("{phi:cube:.1}", s, 1) == "45.0\\circ");   // Fig 10d's φ: half the 90° turn
  CHECK(expand_placeholders("{phi:cube:.1}", s, 2) == "90.0\\circ");
  CHECK(expand_placeholders("{quat:cube:w:.3}", s, 2) == "0.000");             // cos 90°: no "-0.000"
  CHECK(expand_placeholders("{quat:cube:w:.3}", s, 3) == "\u2212" "0.707");    // cos 135°, typeset minus
  CHECK(expand_placeholders("{quat:cube:z:.3}", s, 3) == "0.707");
  CHECK_THROWS_WITH(check_placeholders("{quat:cube:v}", s), Catch::Contains("a quaternion's components are w, x, y and z"));
}

TEST_CASE("scene: {calc:...} typesets the calculator's value, and a bad calculation is the scene's error", "[scenes][load][placeholders]") {
  const Scene s = parse_scene("[[object]]\nname = \"cube\"\nshape = \"cube\"\n", "calc.toml");
  CHECK(expand_placeholders("{calc:mul 1,2,3,4 5,6,7,8}", s, 0) == "\u2212" "60 + 12i + 30j + 24k");
  CHECK(expand_placeholders("{calc:mul 5,6,7,8 1,2,3,4}", s, 0) == "\u2212" "60 + 20i + 14j + 32k");
  CHECK(expand_placeholders("{calc:mul i j}", s, 0) == "k");                 // a lone unit, no "1k"
  CHECK(expand_placeholders("{calc:mul j i}", s, 0) == "\u2212" "k");
  CHECK(expand_placeholders("{calc:conj 1,2,3,4}", s, 0) == "1 \u2212 2i \u2212 3j \u2212 4k");
  CHECK(expand_placeholders("{calc:mul 1,2,3,4 1,-2,-3,-4}", s, 0) == "30");  // q q̄ = |q|²: the zero terms left out
  CHECK(expand_placeholders("{calc:norm 1,2,3,4}", s, 0) == "5.477");
  CHECK(expand_placeholders("{calc:normalize 1,2,3,4:.2}", s, 0) == "0.18 + 0.37i + 0.55j + 0.73k");
  CHECK(expand_placeholders("{calc:inv 1,2,3,4:.4}", s, 0) == "0.0333 \u2212 0.0667i \u2212 0.1000j \u2212 0.1333k");
  CHECK(expand_placeholders("{calc:mul z:80 i z:-80}", s, 0) == "0.174i + 0.985j");  // colons of its own, and w = 0 left out
  CHECK(expand_placeholders("{calc:mul x:90 x:-90}", s, 0) == "1");
  CHECK_THROWS_WITH(check_placeholders("{calc:mul 1,2,3}", s), Catch::Contains("{calc:mul 1,2,3}: ") && Catch::Contains("has 3 numbers"));
  CHECK_THROWS_WITH(check_placeholders("{calc:cube 1}", s), Catch::Contains("unknown calculation 'cube'"));
  CHECK_THROWS_WITH(check_placeholders("{calc:norm 1:.13}", s), Catch::Contains("a precision of at most 12 digits"));
}

TEST_CASE("scene: a plot's given numbers, every key", "[scenes][load][plot]") {
  const Scene s = load_scene(std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data/plot/data-plot.toml");
  REQUIRE(s.panels.size() == 4);
  const Panel& sweep = s.panels[0];
  CHECK(sweep.plot());
  CHECK(sweep.series.empty());  // no objects: given numbers only
  CHECK(sweep.plot_x.scale == Scale::Log);
  CHECK(sweep.plot_y.scale == Scale::Linear);
  CHECK_FALSE(sweep.plot_x.range);
  REQUIRE(sweep.plot_y.range);
  CHECK(*sweep.plot_y.range == std::array<double, 2>{0, 1.2});
  CHECK(sweep.plot_x_label == "triangles (log scale)");
  REQUIRE(sweep.data.size() == 1);
  const DataSeries& ratio = sweep.data[0];
  CHECK(ratio.label == "ratio");
  REQUIRE(ratio.points.size() == 7);
  CHECK(ratio.points[0] == std::array<double, 2>{1024, 0.342});
  CHECK(ratio.points[6] == std::array<double, 2>{4194304, 0.304});
  REQUIRE(ratio.color);
  CHECK(ratio.color->x == Approx(srgb_to_linear(0x18 / 255.0f)));
  CHECK(ratio.marks);
  CHECK(ratio.values);
  CHECK(ratio.decimals == 2);
  CHECK(ratio.dash.empty());
  CHECK(ratio.width == 2.5f);
  REQUIRE(sweep.lines.size() == 2);
  CHECK_FALSE(sweep.lines[0].line.vertical);
  CHECK(sweep.lines[0].line.at == 1);
  CHECK(sweep.lines[0].line.label == "1.0: as fast");
  CHECK(sweep.lines[0].line.stroke.dash == std::vector<float>{8, 5});  // dash = true
  CHECK(sweep.lines[1].line.stroke.dash == std::vector<float>{14, 6});
  CHECK(sweep.lines[1].line.stroke.width == 2);
  const Panel& sizes = s.panels[1];
  REQUIRE(sizes.plot_x.ticks.size() == 4);
  CHECK(sizes.plot_x.ticks[0].at == 1);
  CHECK(sizes.plot_x.ticks[0].label == "480p\n854×480");  // a second line
  CHECK(sizes.plot_x.ticks_at[0] == (std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data/plot/data-plot.toml").string() + ":39:16");
  REQUIRE(sizes.plot_y.ticks.size() == 4);
  CHECK(sizes.plot_y.ticks[1].at == 0.2);
  CHECK(sizes.plot_y.ticks[1].label == "0.2");  // a bare number is its own label
  CHECK(*sizes.plot_x.range == std::array<double, 2>{0.5, 4.5});
  REQUIRE(sizes.data.size() == 2);
  CHECK_FALSE(sizes.data[0].color);  // the plot's next colour
  CHECK(sizes.data[0].decimals == -1);
  CHECK(sizes.data[1].dash == std::vector<float>{8, 5});
  CHECK(sizes.data[1].width == 2);
  REQUIRE(sizes.lines.size() == 1);
  CHECK(sizes.lines[0].line.vertical);
  CHECK(sizes.lines[0].line.at == 2.5);
  CHECK(s.panels[2].plot_y.scale == Scale::Log);
  // Given numbers beside an object's curve.
  const Panel& mixed = s.panels[3];
  CHECK(mixed.quantity == Quantity::AngleFromStart);
  REQUIRE(mixed.series.size() == 1);
  CHECK(mixed.data.size() == 1);
  CHECK(mixed.lines[1].line.vertical);
  CHECK(mixed.lines[1].line.label.empty());  // not in the legend
  CHECK(mixed.plot_x.ticks[2].label == "end");
}

TEST_CASE("scene: a plot's given numbers take texts per language and --set", "[scenes][load][plot]") {
  const char* text = R"(
[[panel]]
name = "p"
kind = "plot"
x_ticks = [[1, { en = "one", ja = "一" }], 2]
series = [{ label = { en = "ratio", ja = "比" }, points = [[1, 2], [2, -3.5]] }]
lines = [{ y = 0, label = { en = "zero", ja = "零" } }]
)";
  const Scene ja = parse_scene(text, "p.toml", {}, "ja");
  CHECK(ja.panels[0].data[0].label == "比");
  CHECK(ja.panels[0].lines[0].line.label == "零");
  CHECK(ja.panels[0].plot_x.ticks[0].label == "一");
  CHECK(ja.panels[0].plot_x.ticks[1].label == "2");
  CHECK(parse_scene(text, "p.toml").panels[0].data[0].points[1] == std::array<double, 2>{2, -3.5});
  const Scene set = parse_scene(text, "p.toml", {parse_override("panel.p.y_scale=\"log\""), parse_override("panel.p.lines=[{ y = 2 }]"),
                                                 parse_override("panel.p.series=[{ points = [[1, 2]] }]")});
  CHECK(set.panels[0].plot_y.scale == Scale::Log);
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(text, "p.toml", {parse_override("panel.p.y_scale=\"log\"")}); }),
             Catch::Contains("p.toml:6:67: panel.p.series[0].points[1] has y = -3.5, but y_scale = \"log\" shows positive numbers only"));
}

TEST_CASE("scene: malformed given numbers of a plot say where and what", "[scenes][load][plot][errors]") {
  struct Case {
    const char* keys;
    const char* message;
  };
  // Each after "[[panel]]\nname = \"p\"\nkind = \"plot\"\n": its first key is on line 4.
  const Case cases[] = {
      {"series = [{ points = [[1, 2], [3]] }]", "bad.toml:4:31: panel.p.series[0].points[1] must be an array of 2 numbers, got an array of 1"},
      {"series = [{ points = [[1, nan]] }]", "bad.toml:4:27: panel.p.series[0].points[0] must be a finite number, got nan"},
      {"series = [{ points = [[inf, 1]] }]", "bad.toml:4:24: panel.p.series[0].points[0] must be a finite number, got inf"},
      {"series = [{ points = [] }]", "bad.toml:4:22: panel.p.series[0].points must hold at least one point [x, y]"},
      {"series = [{ points = [[1, \"a\"]] }]", "bad.toml:4:27: panel.p.series[0].points[0] must be a number, got a string"},
      {"series = [{ points = 5 }]", "bad.toml:4:22: panel.p.series[0].points must be an array of points [x, y], got an integer"},
      {"series = [{ points = [[1, 1e300]] }]", "bad.toml:4:27: panel.p.series[0].points[0] must be from -1e+15 to 1e+15, got 1e+300"},
      {"series = []", "bad.toml:4:10: panel.p.series must hold at least one series ({ label = \"...\", points = [[x, y], ...] })"},
      {"series = \"x\"", "bad.toml:4:10: panel.p.series must be an array of tables ({ label = \"...\", points = [[x, y], ...] }), got a string"},
      {"series = [5]", "bad.toml:4:11: panel.p.series must hold tables ({ label = \"...\", points = [[x, y], ...] }), got an integer"},
      {"series = [{ label = \"a\" }]", "bad.toml:4:11: panel.p.series[0].points is required"},
      {"series = [{ points = [[1, 2]], colour = \"#ff0000\" }]",
       "bad.toml:4:32: unknown key panel.p.series[0].colour (expected label, points, color, width, dash, marks, values, decimals)"},
      {"series = [{ points = [[1, 2]], color = \"red\" }]", "bad.toml:4:40: panel.p.series[0].color must be \"#rrggbb\" or [r, g, b], got \"red\""},
      {"series = [{ points = [[1, 2]], dash = \"yes\" }]", "bad.toml:4:39: panel.p.series[0].dash must be true, false or [on, off] in pixels, got a string"},
      {"series = [{ points = [[1, 2]], width = 0 }]", "bad.toml:4:40: panel.p.series[0].width must be from 0.1 to 100, got 0"},
      {"series = [{ points = [[1, 2]], marks = 1 }]", "bad.toml:4:40: panel.p.series[0].marks must be true or false, got an integer"},
      {"series = [{ points = [[1, 2]], values = true, decimals = 13 }]", "bad.toml:4:58: panel.p.series[0].decimals must be from 0 to 12, got 13"},
      {"series = [{ points = [[1, 2]], decimals = 2 }]", "bad.toml:4:43: panel.p.series[0].decimals is how the values are written: it needs values = true"},
      {"x_scale = \"log\"\nseries = [{ points = [[1, 2], [0, 3]] }]", "bad.toml:5:31: panel.p.series[0].points[1] has x = 0, but x_scale = \"log\" shows positive numbers only"},
      {"y_scale = \"log\"\nseries = [{ points = [[1, -2]] }]", "bad.toml:5:23: panel.p.series[0].points[0] has y = -2, but y_scale = \"log\" shows positive numbers only"},
      {"x_scale = \"ln\"\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:11: panel.p.x_scale must be one of \"linear\", \"log\", got \"ln\""},
      {"x_scale = \"log\"\nobjects = [\"a\"]", "bad.toml:4:11: panel.p.x_scale = \"log\" cannot show objects' curves, which start at t = 0"},
      {"y_scale = \"log\"\nobjects = [\"a\"]", "bad.toml:4:11: panel.p.y_scale = \"log\" cannot show objects' curves, which start at 0"},
      {"x_range = [1, 1]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:11: panel.p.x_range must be [min, max] with max above min, got [1, 1]"},
      {"y_range = [0, 1, 2]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:11: panel.p.y_range must be an array of 2 numbers, got an array of 3"},
      {"x_scale = \"log\"\nx_range = [0, 10]\nseries = [{ points = [[1, 2]] }]", "bad.toml:5:11: panel.p.x_range must be positive with x_scale = \"log\", got [0, 10]"},
      {"x_ticks = [[1, 2]]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:16: panel.p.x_ticks[0] must be a string, got an integer"},
      {"x_ticks = [[1]]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:12: panel.p.x_ticks[0] must be x or [x, \"label\"], got an array of 1"},
      {"y_ticks = [\"a\"]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:12: panel.p.y_ticks[0] must be y or [y, \"label\"], got a string"},
      {"x_ticks = [[nan, \"a\"]]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:13: panel.p.x_ticks[0] must be a finite number, got nan"},
      {"x_range = [0, 4]\nx_ticks = [1, [5, \"five\"]]\nseries = [{ points = [[1, 2]] }]", "bad.toml:5:15: panel.p.x_ticks[1] is at 5, outside the axis's range [0, 4]"},
      {"x_scale = \"log\"\nx_ticks = [0]\nseries = [{ points = [[1, 2]] }]", "bad.toml:5:12: panel.p.x_ticks[0] is at 0, but x_scale = \"log\" shows positive numbers only"},
      {"x_ticks = []\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:11: panel.p.x_ticks must be an array of ticks (x or [x, \"label\"]), at least one"},
      {"y_ticks = [[0, \"a\\nb\\nc\\nd\\ne\"]]\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:16: panel.p.y_ticks[0]: a tick's label has at most 4 lines"},
      {"series = [{ points = [[1, 2]] }]\nlines = [{ x = 1, y = 2 }]",
       "bad.toml:5:10: panel.p.lines[0] needs exactly one of x = ... (a vertical line) or y = ... (a horizontal one)"},
      {"series = [{ points = [[1, 2]] }]\nlines = [{ label = \"l\" }]", "bad.toml:5:10: panel.p.lines[0] needs exactly one of x = ..."},
      {"series = [{ points = [[1, 2]] }]\nlines = [{ y = \"half\" }]", "bad.toml:5:16: panel.p.lines[0].y must be a number, got a string"},
      {"y_range = [0, 1]\nseries = [{ points = [[1, 2]] }]\nlines = [{ y = 1.5 }]", "bad.toml:6:16: panel.p.lines[0].y is 1.5, outside the axis's range [0, 1]"},
      {"objects = [\"a\"]\nlines = [{ x = 2 }]", "bad.toml:5:16: panel.p.lines[0].x is 2, outside the axis's range [0, 1]"},
      {"y_scale = \"log\"\nseries = [{ points = [[1, 2]] }]\nlines = [{ y = 0 }]", "bad.toml:6:16: panel.p.lines[0].y is 0, but y_scale = \"log\" shows positive numbers only"},
      {"series = [{ points = [[1, 2]] }]\nlines = [{ y = 1, dash = [3] }]", "bad.toml:5:26: panel.p.lines[0].dash must be true, false or [on, off] in pixels, got an array of 1"},
      {"series = [{ points = [[1, 2]] }]\nlines = [{ y = 1, wdth = 3 }]", "bad.toml:5:19: unknown key panel.p.lines[0].wdth (expected x, y, label, color, width, dash)"},
      {"lines = []\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:9: panel.p.lines must hold at least one line ({ y = ..., label = \"...\" } or { x = ... })"},
      {"lines = [{ y = 1 }]", "bad.toml:1:1: panel.p.objects is required (the objects whose quantity is drawn), or series (given numbers)"},
      {"quantity = \"travelled\"\nseries = [{ points = [[1, 2]] }]", "bad.toml:4:12: panel.p.quantity is what each object's curve shows: it needs objects"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.keys);
    CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(std::string("[[panel]]\nname = \"p\"\nkind = \"plot\"\n") + c.keys + "\n", "bad.toml"); }),
               Catch::StartsWith(c.message));
  }
  // Values are placed one by one clear of all the others: a plot writes at most 1000.
  std::string many = "[[panel]]\nname = \"p\"\nkind = \"plot\"\nseries = [{ points = [[1, 2]], values = true }, { values = true, points = [";
  for (int i = 0; i < 1000; ++i) many += (i ? ", " : "") + std::string("[1, 2]");
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(many + "] }]\n", "bad.toml"); }),
             Catch::StartsWith("bad.toml:4:60: panel.p.series[1].values would write 1001 values in the plot; it writes at most 1000"));
  // Only a plot takes them.
  for (const char* key : {"series = []", "lines = []", "x_scale = \"log\"", "y_range = [0, 1]", "x_ticks = [1]"}) {
    CAPTURE(key);
    CHECK_THAT(test::error_message<SceneError>([&] { parse_scene(std::string("[[panel]]\nname = \"p\"\nkind = \"plane\"\n") + key + "\n", "bad.toml"); }),
               Catch::EndsWith("belongs to a plot panel (kind = \"plot\")"));
  }
}

TEST_CASE("scene: canvas.look picks the lights and the shading, and technical, the default, keeps the scene's", "[scenes][look]") {
  const std::string cube = "[[object]]\nname = \"c\"\nshape = \"cube\"\n[[object]]\nname = \"d\"\nshape = \"cube\"\nmaterial = { shading = \"flat\" }\n";
  const Scene technical = parse_scene(cube, "s.toml");
  CHECK(technical.look == Scene::Look::Technical);
  REQUIRE(technical.lights.size() == 1);
  CHECK_FALSE(technical.lights[0].follows_camera);
  CHECK(technical.objects[0].material.shading == Shading::Phong);
  // Studio: three lights round the camera, the key the strongest.
  const Scene studio = parse_scene("[canvas]\nlook = \"studio\"\n" + cube, "s.toml");
  REQUIRE(studio.lights.size() == 3);
  for (const Light& l : studio.lights) CHECK(l.follows_camera);
  CHECK(studio.lights[0].color.x > studio.lights[1].color.x);
  CHECK(studio.lights[2].vector.z < 0);  // the rim light from behind
  // Flat: unlit, unless a material says otherwise.
  const Scene flat = parse_scene("[canvas]\nlook = \"flat\"\n" + cube, "s.toml");
  CHECK(flat.objects[0].material.shading == Shading::Unlit);
  CHECK(flat.objects[1].material.shading == Shading::Flat);
  // The studio's lights are its own.
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("[canvas]\nlook = \"studio\"\n[[light]]\ndirection = [0, 1, 0]\n" + cube, "s.toml"); }),
             Catch::Contains("s.toml:2:8: canvas.look = \"studio\" brings its own lights, and the scene gives [[light]] too"));
  CHECK_THAT(test::error_message<SceneError>([&] { parse_scene("[canvas]\nlook = \"glossy\"\n", "s.toml"); }), Catch::Contains("canvas.look must be one of"));
}
