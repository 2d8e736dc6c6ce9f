// A plot panel's given numbers (scenes/plots.cpp): series and reference lines where the axes
// put them in a rendered frame, drawn whole on every frame beside an object's growing curve;
// the test scene of every key renders with no text over text.
#include "scenes/frame.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "renderer/io/image.h"
#include "scenes/load.h"
#include "test_support.h"
#include "pixel_search.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

using test::pixel;
bool red(const Vec3f& c) { return c.x > 0.8f && c.y < 0.2f && c.z < 0.2f; }
bool blue(const Vec3f& c) { return c.z > 0.8f && c.x < 0.2f && c.y < 0.2f; }
// plots.cpp's first colour, an object's curve without a trail (sRGB of linear 0.85, 0.28, 0.06).
bool orange(const Vec3f& c) { return c.x > 0.85f && c.y > 0.45f && c.y < 0.7f && c.z < 0.4f; }

// Centres of the runs of pixels along a row (or a column) that the predicate holds for.
template <class F> std::vector<double> runs(const Image& image, bool along_row, int at, F&& is) {
  std::vector<double> centres;
  double sum = 0, n = 0;
  const int size = along_row ? image.width : image.height;
  for (int i = 0; i <= size; ++i) {
    const bool in = i < size && is(along_row ? pixel(image, i, at) : pixel(image, at, i));
    if (in) sum += i + 0.5, n += 1;
    if (!in && n > 0) centres.push_back(sum / n), sum = n = 0;
  }
  return centres;
}


}  // namespace

TEST_CASE("plots: a given point on a log axis lands halfway between lines a decade either side", "[scenes][plot][log]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [600, 400]
samples = 1
[[panel]]
name = "p"
kind = "plot"
x_scale = "log"
y_range = [0, 1]
series = [{ points = [[100, 0.5]], color = "#ff0000", marks = true }]
lines = [{ x = 10, color = "#0000ff" }, { x = 1000, color = "#0000ff" }, { y = 0.25, color = "#0000ff" }, { y = 0.75, color = "#0000ff" }]
)", "log.toml");
  FrameRenderer renderer(s, 1);
  const Image image = renderer.render(0);
  const test::Blob dot = test::find(image, red);
  REQUIRE(dot.count > 30);
  // 10, 100 and 1000 evenly apart: the point at 100 midway between the lines at 10 and 1000.
  const auto x = runs(image, true, int(dot.y), blue);
  REQUIRE(x.size() == 2);
  CHECK(dot.x == Approx((x[0] + x[1]) / 2).margin(0.5));
  CHECK(x[1] - x[0] > 300);  // two decades take most of the frame: the range is the data's
  // 0.5 midway between 0.25 and 0.75.
  const auto y = runs(image, false, int(dot.x), blue);
  REQUIRE(y.size() == 2);
  CHECK(dot.y == Approx((y[0] + y[1]) / 2).margin(0.5));
  CHECK(y[0] < y[1]);  // 0.75 above 0.25: y up
  CHECK(renderer.text_problems().empty());
}

TEST_CASE("plots: given numbers are drawn whole on every frame, while an object's curve grows", "[scenes][plot]") {
  const Scene s = parse_scene(R"(
[canvas]
size = [600, 400]
samples = 1
[timeline]
frames = 3
[[panel]]
name = "p"
kind = "plot"
quantity = "angle_from_start"
objects = ["c"]
series = [{ label = "given", points = [[0, 30], [1, 30]], color = "#ff0000" }]
[[track]]
name = "turn"
keys = [{ t = 0, quat = [1, 0, 0, 0] }, { t = 1, axis = [0, 1, 0], angle = 90 }]
[[object]]
name = "c"
shape = "none"
track = "turn"
)", "mixed.toml");
  FrameRenderer renderer(s, 1);
  const Image first = renderer.render(0), last = renderer.render(2);
  const test::Blob given0 = test::find(first, red), given2 = test::find(last, red);
  REQUIRE(given0.count > 300);
  CHECK(given0.min_x == given2.min_x);
  CHECK(given0.max_x == given2.max_x);
  CHECK(given2.max_x - given0.min_x > 400);  // t = 0 to 1: the whole width, at frame 0 already
  // The object's angle from the start: a dot at t = 0, the whole curve by the last frame.
  const int curve0 = test::find(first, orange).count, curve2 = test::find(last, orange).count;
  CHECK(curve2 > 400);
  CHECK(curve0 * 8 < curve2);
  CHECK(renderer.text_problems().empty());
}

TEST_CASE("plots: a plot is drawn on its panel's background, white unless given", "[scenes][plot]") {
  const auto scene = [](const std::string& background) {
    return parse_scene("[canvas]\nsize = [400, 300]\nsamples = 1\nbackground = \"#000000\"\n[[panel]]\nname = \"p\"\nkind = \"plot\"\n" +
                           background + "series = [{ points = [[0, 0], [1, 1]], color = \"#0000ff\" }]\n",
                       "background.toml");
  };
  // The middle of the data area's upper left quarter: away from the curve, grid lines aside.
  const auto centre_colour = [](const Scene& s) {
    FrameRenderer renderer(s, 1);
    const Image image = renderer.render(0);
    std::map<std::uint32_t, int> seen;  // the commonest colour of a block there
    for (int y = 60; y < 100; ++y)
      for (int x = 90; x < 150; ++x) {
        const Vec3f c = pixel(image, x, y);
        ++seen[std::uint32_t(std::lround(c.x * 255)) << 16 | std::uint32_t(std::lround(c.y * 255)) << 8 | std::uint32_t(std::lround(c.z * 255))];
      }
    return std::max_element(seen.begin(), seen.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
  };
  CHECK(scene("").panels[0].background == Vec3f{1, 1, 1});
  CHECK(centre_colour(scene("")) == 0xffffffu);
  CHECK(centre_colour(scene("background = \"#ffe0c0\"\n")) == 0xffe0c0u);
}

TEST_CASE("plots: the test scene of every plot key renders without text over text, at scale 1 and 2", "[scenes][plot][layout]") {
  const auto file = std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data/plot/data-plot.toml";
  for (const double scale : {1.0, 2.0}) {
    CAPTURE(scale);
    Scene s = load_scene(file);
    s.pixel_scale = scale, s.width = int(s.width * scale), s.height = int(s.height * scale);
    FrameRenderer renderer(s, 1);
    for (int frame = 0; frame < s.frames; ++frame) {
      CAPTURE(frame);
      renderer.draw(frame);
      const auto problems = renderer.text_problems();
      for (const std::string& p : problems) UNSCOPED_INFO(p);
      CHECK(problems.empty());
    }
  }
}

TEST_CASE("plots: a bad label of given numbers is an error where it was written", "[scenes][plot][errors]") {
  const auto render = [](const std::string& text) {
    return test::error_message<SceneError>([&] { FrameRenderer(parse_scene(text, "bad.toml"), 1); });
  };
  const std::string plot = "[[panel]]\nname = \"p\"\nkind = \"plot\"\n";
  CHECK_THAT(render(plot + "series = [{ label = \"q_{1\", points = [[1, 2]] }]\n"),
             Catch::StartsWith("bad.toml:4:21: panel p: a series' label: unclosed { in text markup"));
  CHECK_THAT(render(plot + "series = [{ points = [[1, 2]] }]\nlines = [{ y = 1, label = \"a\\tb\" }]\n"),
             Catch::StartsWith("bad.toml:5:27: panel p: a line's label: text holds the control character U+0009"));
  CHECK_THAT(render(plot + "series = [{ points = [[1, 2]] }]\nx_ticks = [[1, \"one\"], [2, \"x^{2\"]]\n"),
             Catch::StartsWith("bad.toml:5:28: panel p: a tick's label: unclosed { in text markup"));
  // The second line of a label is checked too.
  CHECK_THAT(render(plot + "series = [{ points = [[1, 2]] }]\ny_ticks = [[1, \"one\\nx_{\"]]\n"),
             Catch::StartsWith("bad.toml:5:16: panel p: a tick's label: "));
}
