// ꟻLIP (compare/flip.h) against the known answers of NVIDIA's reference tool (FLIP v1.6) for
// three pairs of kaiten's renders, tests/data/flip/: the pooled values to within 1e-4, the
// error map to within one 8-bit step on 99.9 % of the pixels; and what any metric must do.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "compare/compare.h"
#include "compare/detail/flip_spans.h"
#include "compare/flip.h"
#include "test_support.h"

using namespace kaiten;
namespace fs = std::filesystem;

namespace {

fs::path flip_data(const std::string& name) { return fs::path(KAITEN_TEST_DATA_DIR) / "data" / "flip" / name; }

// expected.txt: "a4 a1 Weighted median: 0.160520" lines, by pair and value name.
std::map<std::string, double> known_answers(const std::string& pair) {
  std::ifstream in(flip_data("expected.txt"));
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(pair + " ", 0) != 0) continue;
    const std::size_t colon = line.rfind(':');
    values[line.substr(pair.size() + 1, colon - pair.size() - 1)] = std::stod(line.substr(colon + 1));
  }
  return values;
}

}  // namespace

TEST_CASE("flip: the reference tool's pooled values and error maps, for three pairs", "[compare][flip]") {
  const auto [reference, test] = GENERATE(std::pair<std::string, std::string>{"a4", "a1"}, std::pair<std::string, std::string>{"g4", "g4q40"},
                                          std::pair<std::string, std::string>{"a4", "a4blur"});
  INFO(reference << " against " << test);
  const std::map<std::string, double> expected = known_answers(reference + " " + test);
  REQUIRE(expected.size() == 5);
  const FlipResult r = flip(read_float_image(flip_data(reference + ".png")), read_float_image(flip_data(test + ".png")));
  CHECK(std::abs(r.pooled.mean - expected.at("Mean")) <= 1e-4);
  CHECK(std::abs(r.pooled.weighted_median - expected.at("Weighted median")) <= 1e-4);
  CHECK(std::abs(r.pooled.weighted_q1 - expected.at("1st weighted quartile")) <= 1e-4);
  CHECK(std::abs(r.pooled.weighted_q3 - expected.at("3rd weighted quartile")) <= 1e-4);
  CHECK(std::abs(r.pooled.max - expected.at("Max")) <= 1e-4);
  const Image grey = flip_grey(r), map = read_image(flip_data("map-" + reference + "-" + test + ".png"));
  REQUIRE(grey.width == map.width);
  REQUIRE(grey.height == map.height);
  std::size_t off = 0, nonzero = 0;
  for (std::size_t i = 0; i < grey.rgba.size(); i += 4) {
    off += std::abs(int(grey.rgba[i]) - int(map.rgba[i])) > 1;
    nonzero += map.rgba[i] > 0;
  }
  CHECK(double(off) <= 0.001 * double(grey.width) * double(grey.height));
  CHECK(nonzero > 1000);  // the pairs differ visibly: the map is not a trivial one
}

TEST_CASE("flip: identical images have no error, the same bytes on any thread count, and one pixel's change is local", "[compare][flip]") {
  const FloatImage a = read_float_image(flip_data("g4.png")), b = read_float_image(flip_data("g4q40.png"));
  const FlipResult same = flip(a, a);
  CHECK(same.pooled.mean == 0);
  CHECK(same.pooled.max == 0);
  const FlipResult one = flip(a, b, kFlipDefaultPpd, 1), two = flip(a, b, kFlipDefaultPpd, 2), four = flip(a, b, kFlipDefaultPpd, 4);
  CHECK(one.error == two.error);
  CHECK(one.error == four.error);
  CHECK(one.pooled.mean == four.pooled.mean);
  // One pixel made white: an error there, none far from it (the filters reach 10 pixels at 67 ppd).
  FloatImage c = a;
  const int x = 320, y = 180;
  for (int ch = 0; ch < c.channels; ++ch) c.data[(std::size_t(y) * std::size_t(c.width) + std::size_t(x)) * std::size_t(c.channels) + std::size_t(ch)] = 1;
  const FlipResult dot = flip(a, c);
  CHECK(dot.error[std::size_t(y) * std::size_t(c.width) + std::size_t(x)] > 0.1f);
  CHECK(dot.error[std::size_t(y) * std::size_t(c.width) + std::size_t(x + 40)] == 0);
  // Seen from further away (more pixels per degree), a one-pixel dot is harder to see.
  CHECK(flip(a, c, 4 * kFlipDefaultPpd).pooled.max < dot.pooled.max);
}

TEST_CASE("flip: the error map is the same bits however the images are cut into spans of columns and bands of rows", "[compare][flip]") {
  // a4 is 780 wide: one span at 1000 columns, two at the default 512, and spans narrower than
  // the filters' reach (10 columns at 67 ppd) at 7; with one, two and three threads (bands of
  // rows where there are fewer spans than threads). An image with alpha against one without.
  const FloatImage a = read_float_image(flip_data("a4.png")), b = read_float_image(flip_data("a1.png"));
  const FlipResult whole = flip_rows::flip_in_spans(a, b, kFlipDefaultPpd, 1, 1000);
  REQUIRE(whole.pooled.mean > 0);
  for (const int span : {512, 390, 61, 7})
    for (const int threads : {1, 2, 3}) {
      INFO("span " << span << ", threads " << threads);
      const FlipResult cut = flip_rows::flip_in_spans(a, b, kFlipDefaultPpd, threads, span);
      CHECK(cut.error == whole.error);
      CHECK(cut.pooled.mean == whole.pooled.mean);
      CHECK(cut.pooled.weighted_median == whole.pooled.weighted_median);
      CHECK(cut.pooled.max == whole.pooled.max);
    }
  CHECK(flip(a, b).error == whole.error);
  FloatImage with_alpha;
  with_alpha.width = b.width, with_alpha.height = b.height, with_alpha.channels = 4;
  for (std::size_t i = 0; i < std::size_t(b.width) * std::size_t(b.height); ++i) {
    for (int c = 0; c < 3; ++c) with_alpha.data.push_back(b.data[i * 3 + std::size_t(c)]);
    with_alpha.data.push_back(i % 7 == 0 ? 0.5f : 1.0f);
  }
  const FlipResult alpha_whole = flip_rows::flip_in_spans(a, with_alpha, kFlipDefaultPpd, 1, 1000);
  REQUIRE(alpha_whole.pooled.mean > 0);
  CHECK(flip_rows::flip_in_spans(a, with_alpha, kFlipDefaultPpd, 2, 61).error == alpha_whole.error);
  CHECK_THROWS_AS(flip_rows::flip_in_spans(a, b, kFlipDefaultPpd, 1, 0), std::invalid_argument);
}

TEST_CASE("flip: pixels per degree from a viewing distance, and what is refused", "[compare][flip]") {
  CHECK(std::abs(pixels_per_degree(0.7, 0.7, 3840) - kFlipDefaultPpd) < 1e-12);
  CHECK(std::abs(kFlipDefaultPpd - 67.0206) < 1e-4);
  CHECK_THROWS_AS(pixels_per_degree(0, 0.7, 3840), std::invalid_argument);
  CHECK_THROWS_AS(pixels_per_degree(0.7, NAN, 3840), std::invalid_argument);
  const FloatImage a = read_float_image(flip_data("g4.png")), wide = read_float_image(flip_data("a4.png"));
  CHECK_THROWS_AS(flip(a, wide), SizeMismatch);
  CHECK_THROWS_AS(flip(a, a, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(flip(a, a, INFINITY), std::invalid_argument);
}

TEST_CASE("flip: --metric flip judges by its limits, not by the pixel rules", "[compare][flip]") {
  const FloatImage a = read_float_image(flip_data("a4.png")), b = read_float_image(flip_data("a1.png"));
  CompareOptions o;
  o.metric = Metric::Flip;
  Image heat;
  CompareStats s = compare_images(a, b, o, 0, &heat);
  REQUIRE(s.flip);
  CHECK(s.verdict == Verdict::Pass);  // mean 0.0024, under the default 0.01, though 641 pixels differ
  CHECK(s.fail_pixels > 600);
  CHECK(heat.width == a.width);
  o.flip.max = 0.3;
  s = compare_images(a, b, o);
  CHECK(s.verdict == Verdict::Fail);
  REQUIRE(s.rules.size() == 2);
  CHECK(s.rules[1].rule == "FLIP max");
  CHECK(s.rules[1].triggered);
  o.flip = {}, o.antialias = true;
  CHECK_THROWS_AS(compare_images(a, b, o), std::invalid_argument);
  o.antialias = false, o.flip.max = NAN;
  CHECK_THROWS_AS(compare_images(a, b, o), std::invalid_argument);
}

// A hostile helper's find: one NaN pixel both images share made the mean NaN, which no limit
// is over, and a grey of 0.2 against one of 0.9 passed.
TEST_CASE("flip: a NaN both images hold at one pixel does not hide the difference everywhere else", "[compare][flip]") {
  FloatImage dark, light;
  dark.width = light.width = 32, dark.height = light.height = 32, dark.channels = light.channels = 3;
  dark.data.assign(32 * 32 * 3, 0.2f), light.data.assign(32 * 32 * 3, 0.9f);
  for (int c = 0; c < 3; ++c) dark.data[std::size_t(c)] = light.data[std::size_t(c)] = NAN;
  const FlipResult r = flip(dark, light);
  CHECK(std::isfinite(r.pooled.mean));
  CHECK(r.pooled.mean > 0.5);
  CHECK(r.pooled.weighted_median > 0.5);
  CompareOptions o;
  o.metric = Metric::Flip;
  CHECK(compare_images(dark, light, o).verdict == Verdict::Fail);
}

TEST_CASE("flip: an image with alpha is compared as it lies over white, composited in linear light", "[compare][flip]") {
  const int w = 64, h = 48;
  const auto image = [&](int channels, std::array<float, 4> value) {
    FloatImage img;
    img.width = w, img.height = h, img.channels = channels;
    img.data.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = value[i % std::size_t(channels)];
    return img;
  };
  // Clear is white, whatever colour the clear pixels keep; black at half cover is linear 0.5.
  const FloatImage white = image(3, {1, 1, 1, 0}), clear_red = image(4, {1, 0, 0, 0});
  CHECK(flip(white, clear_red).pooled.max == 0);
  const float half_grey = 0.735357f;  // linear 0.5, sRGB-encoded
  const FlipResult half = flip(image(3, {half_grey, half_grey, half_grey, 0}), image(4, {0, 0, 0, 0.5f}));
  CHECK(half.pooled.max < 1e-3);
  // A change of alpha alone is seen: black at full cover is not black at a tenth.
  CHECK(flip(image(4, {0, 0, 0, 1}), image(4, {0, 0, 0, 0.1f})).pooled.mean > 0.3);
  // Grey and alpha likewise.
  CHECK(flip(white, image(2, {0, 0, 0, 0})).pooled.max == 0);
}
