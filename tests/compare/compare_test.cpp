// kaiten's comparison: known pairs with known statistics, every rule of the table, the
// anti-aliasing and shift tolerances, masks, and bad files.
#include "golden_matcher.h"
#include "renderer/render_support.h"

using namespace kaiten;

namespace {
FloatImage solid(int w, int h, int channels, float v) {
  FloatImage img;
  img.width = w, img.height = h, img.channels = channels;
  img.data.assign(std::size_t(w) * h * channels, v);
  return img;
}
float& at(FloatImage& img, int x, int y, int c) {
  return img.data[(std::size_t(y) * img.width + x) * img.channels + c];
}
CompareOptions thresholds(double warn, double fail) {
  CompareOptions o;
  o.thresholds.warn = warn, o.thresholds.fail = fail;
  return o;
}
const RuleOutcome& rule(const CompareStats& s, const std::string& name) {
  for (const auto& r : s.rules)
    if (r.rule == name) return r;
  FAIL("no rule " << name);
  return s.rules.front();
}
std::filesystem::path data(const std::string& name) { return std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "diff" / name; }

// An edge at x = edge (sub-pixel), rendered with 8x MSAA: anti-aliased pixels along it.
FloatImage edge_image(float edge) {
  const Mesh quad = test::mesh_from({{edge, -8, 0}, {80, -8, 0}, {80, 72, 0}, {edge + 9.3f, 72, 0}}, {{0, 1, 2}, {0, 2, 3}});
  Renderer r(test::settings(64, 64, 8));
  const DrawItem item = test::unlit(quad, {1, 1, 1});
  Image img;
  r.render(test::pixel_camera(64, 64), {}, std::span(&item, 1), img);
  return to_float_image(img);
}
}  // namespace

TEST_CASE("compare: identical images pass with zero error", "[compare]") {
  const FloatImage a = read_float_image(data("base.png"));
  const auto s = compare_images(a, read_float_image(data("same.png")), thresholds(0, 0));
  CHECK(s.verdict == Verdict::Pass);
  CHECK(s.max_error == 0);
  CHECK(s.mean_error == 0);
  CHECK(std::isinf(s.psnr));
  CHECK(s.pixels == 256);
  CHECK(s.statistics_source == "kaiten");
  // An image in memory and the same image read from its file give the same floats.
  CHECK(to_float_image(read_image(data("rgba.png"))).data == read_float_image(data("rgba.png")).data);
}

TEST_CASE("compare: one pixel off by 5 steps warns where idiff 2.4 passes", "[compare][rules]") {
  const auto s = compare_images(read_float_image(data("base.png")), read_float_image(data("onepixel.png")),
                                thresholds(0.005, 0.05));
  CHECK(s.verdict == Verdict::Warn);  // idiff 2.4.7: PASS (it skips every rule when nothing fails)
  CHECK(s.warn_pixels == 1);
  CHECK(s.fail_pixels == 0);
  CHECK(s.max_x == 3);
  CHECK(s.max_y == 4);
  CHECK(s.max_c == 0);
  CHECK(s.max_error == Approx(5.0 / 255).epsilon(1e-6));
  CHECK(s.mean_error == Approx(5.0 / 255 / (256 * 3)).epsilon(1e-6));
  CHECK(s.rms_error == Approx(std::sqrt((5.0 / 255) * (5.0 / 255) / (256 * 3))).epsilon(1e-6));
  CHECK(s.max_a[0] == Approx(45 / 255.0f));
  CHECK(s.max_b[0] == Approx(50 / 255.0f));
  // --hardfail below --fail is honoured too.
  CompareOptions o = thresholds(0.005, 0.05);
  o.thresholds.hard_fail = 0.01;
  const auto h = compare_images(read_float_image(data("base.png")), read_float_image(data("onepixel.png")), o);
  CHECK(h.verdict == Verdict::Fail);
  CHECK(rule(h, "hard fail").triggered);
  CHECK_FALSE(rule(h, "fail threshold").triggered);
}

TEST_CASE("compare: a constant offset", "[compare]") {
  const auto s = compare_images(read_float_image(data("base.png")), read_float_image(data("offset.png")),
                                thresholds(1.5 / 255, 1.5 / 255));
  CHECK(s.verdict == Verdict::Fail);
  CHECK(s.fail_pixels == 256);  // blue is 128 against 130 everywhere
  CHECK(s.mean_error == Approx(2.0 / 255 / 3).epsilon(1e-6));
  CHECK(s.rms_error == Approx(2.0 / 255 / std::sqrt(3.0)).epsilon(1e-6));
  CHECK(s.psnr == Approx(20 * std::log10(1 / (2.0 / 255 / std::sqrt(3.0)))).epsilon(1e-6));
  CHECK(compare_images(read_float_image(data("base.png")), read_float_image(data("offset.png")),
                       thresholds(2.5 / 255, 2.5 / 255)).verdict == Verdict::Pass);
}

TEST_CASE("compare: seeded noise has the expected RMS", "[compare]") {
  test::Rng rng(3);
  FloatImage a = solid(128, 128, 3, 0.5f), b = a;
  double sum_sq = 0;
  for (float& v : b.data) {
    const float d = float(rng.uniform(-0.02, 0.02));
    v += d;
    sum_sq += double(d) * d;
  }
  const auto s = compare_images(a, b, thresholds(0.01, 0.03));
  CHECK(s.rms_error == Approx(std::sqrt(sum_sq / double(b.data.size()))).epsilon(1e-4));
  CHECK(s.fail_pixels == 0);
  CHECK(s.verdict == Verdict::Warn);
  CHECK(double(s.warn_pixels) / s.pixels == Approx(1 - 0.5 * 0.5 * 0.5).epsilon(0.05));  // any of 3 channels beyond half the range
}

TEST_CASE("compare: every rule of the table", "[compare][rules]") {
  FloatImage a = solid(10, 10, 3, 0.5f), b = a;
  at(b, 1, 1, 0) = 0.6f;  // three failing pixels, errors 0.1, 0.2, 0.3
  at(b, 2, 2, 1) = 0.7f;
  at(b, 3, 3, 2) = 0.8f;
  CompareOptions o = thresholds(0.05, 0.05);
  auto verdict = [&](auto tweak) {
    CompareOptions c = o;
    tweak(c.thresholds);
    return compare_images(a, b, c);
  };
  CHECK(verdict([](Thresholds&) {}).verdict == Verdict::Fail);
  // failpercent: 3 of 100 pixels is 3%.
  CHECK(verdict([](Thresholds& t) { t.fail_percent = 3; t.warn_percent = 3; }).verdict == Verdict::Pass);
  CHECK(verdict([](Thresholds& t) { t.fail_percent = 2.9; t.warn_percent = 3; }).verdict == Verdict::Fail);
  // allowfailures: N pixels may fail by any amount, hardfail judges the (N+1)-th error.
  const auto allowed = verdict([](Thresholds& t) { t.allow_failures = 2; t.hard_fail = 0.15; t.warn_percent = 5; });
  CHECK(allowed.verdict == Verdict::Fail);  // 3 > 2 allowed
  const auto allowed3 = verdict([](Thresholds& t) { t.allow_failures = 3; t.hard_fail = 0.05; t.warn_percent = 5; });
  CHECK(allowed3.verdict == Verdict::Pass);  // all three excused, even from hardfail
  CHECK(allowed3.hard_error == 0);
  const auto two = verdict([](Thresholds& t) { t.allow_failures = 2; t.fail_percent = 3; t.hard_fail = 0.15; t.warn_percent = 5; });
  CHECK(two.hard_error == Approx(0.1).epsilon(1e-6));  // the third largest error
  CHECK(two.verdict == Verdict::Pass);
  // hardfail alone.
  const auto hard = verdict([](Thresholds& t) { t.fail_percent = 5; t.warn_percent = 5; t.hard_fail = 0.25; });
  CHECK(hard.verdict == Verdict::Fail);
  CHECK(rule(hard, "hard fail").triggered);
  // warnings: warnpercent and hardwarn.
  CHECK(verdict([](Thresholds& t) { t.fail = 0.5; t.warn_percent = 2; }).verdict == Verdict::Warn);
  CHECK(verdict([](Thresholds& t) { t.fail = 0.5; t.warn_percent = 3; }).verdict == Verdict::Pass);
  CHECK(verdict([](Thresholds& t) { t.fail = 0.5; t.warn_percent = 3; t.hard_warn = 0.25; }).verdict == Verdict::Warn);
  // relative thresholds: 0.6 against 0.5 differs by 0.1, relative to their mean 0.55: 0.18.
  CHECK(verdict([](Thresholds& t) { t.fail_relative = 0.5; t.warn_relative = 0.5; }).verdict == Verdict::Pass);
  const auto rel = verdict([](Thresholds& t) { t.fail_relative = 0.3; t.warn_relative = 0.3; });
  CHECK(rel.fail_pixels == 2);  // 0.2 / 0.6 = 0.33 and 0.3 / 0.65 = 0.46 still fail
  // Every rule is reported, triggered or not.
  CHECK(rel.rules.size() == 5);
}

TEST_CASE("compare: bad thresholds are refused", "[compare][errors]") {
  const FloatImage a = solid(4, 4, 3, 0);
  CompareOptions o;
  o.thresholds.fail = -1;
  CHECK_THROWS_WITH(compare_images(a, a, o), Catch::Contains("--fail"));
  o = {};
  o.thresholds.warn_percent = 101;
  CHECK_THROWS_WITH(compare_images(a, a, o), Catch::Contains("--warnpercent must be at most 100"));
  o = {};
  o.thresholds.fail = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS(compare_images(a, a, o));
}

TEST_CASE("compare: a one-pixel shift is excused by --shift 1", "[compare][shift]") {
  FloatImage a = solid(32, 32, 3, 0.1f), b = a;
  for (int y = 8; y < 24; ++y)
    for (int x = 8; x < 24; ++x)
      for (int c = 0; c < 3; ++c) at(a, x, y, c) = 0.9f, at(b, x + 1, y, c) = 0.9f;
  CompareOptions o = thresholds(0, 0);
  const auto plain = compare_images(a, b, o);
  CHECK(plain.fail_pixels == 32);  // the two 16-pixel columns at the left and right edges
  o.shift = 1;
  const auto shifted = compare_images(a, b, o);
  CHECK(shifted.verdict == Verdict::Pass);
  CHECK(shifted.shifted == 32);
  CHECK(shifted.max_error == plain.max_error);  // the statistics stay the raw numbers
  // A genuinely new pixel is not excused by the shift.
  at(b, 2, 2, 0) = 0.5f;
  CHECK(compare_images(a, b, o).fail_pixels == 1);
}

TEST_CASE("compare: an anti-aliased edge moved by a sub-pixel is excused by --aa", "[compare][aa]") {
  const FloatImage a = edge_image(20.3f), b = edge_image(20.55f);
  CompareOptions o = thresholds(1.0 / 255, 1.0 / 255);
  const auto plain = compare_images(a, b, o);
  CHECK(plain.verdict == Verdict::Fail);
  CHECK(plain.fail_pixels >= 60);
  o.antialias = true;
  const auto aa = compare_images(a, b, o);
  CHECK(aa.verdict == Verdict::Pass);
  CHECK(aa.antialiased == plain.fail_pixels);
  // A real change inside a flat region is still a failure with --aa.
  FloatImage c = b;
  for (int ch = 0; ch < 3; ++ch) at(c, 50, 30, ch) = 0.0f;
  const auto real = compare_images(a, c, o);
  CHECK(real.verdict == Verdict::Fail);
  CHECK(real.fail_pixels == 1);
}

TEST_CASE("compare: ignore rectangles and masks leave pixels out", "[compare][mask]") {
  FloatImage a = solid(16, 16, 3, 0.5f), b = a;
  at(b, 5, 5, 0) = 1.0f;
  CompareOptions o = thresholds(0, 0);
  o.ignore.push_back({4, 4, 3, 3});
  const auto s = compare_images(a, b, o);
  CHECK(s.verdict == Verdict::Pass);
  CHECK(s.ignored == 9);
  CHECK(s.pixels == 256 - 9);
  CHECK(s.max_error == 0);  // statistics leave ignored pixels out too
  CHECK(s.statistics_source == "kaiten (ignored pixels left out)");
  CompareOptions m = thresholds(0, 0);
  m.mask = solid(16, 16, 1, 0.0f);
  at(*m.mask, 5, 5, 0) = 1.0f;
  CHECK(compare_images(a, b, m).verdict == Verdict::Pass);
  m.mask = solid(8, 8, 1, 0.0f);
  CHECK_THROWS_AS(compare_images(a, b, m), SizeMismatch);
}

TEST_CASE("compare: sizes and channel counts must agree", "[compare][errors]") {
  const FloatImage base = read_float_image(data("base.png"));
  CHECK_THROWS_WITH(compare_images(base, read_float_image(data("wide.png")), {}),
                    Catch::Contains("16x16x3 versus 20x16x3"));
  CHECK_THROWS_AS(compare_images(base, read_float_image(data("rgba.png")), {}), SizeMismatch);
  CHECK_THROWS_AS(compare_images(base, read_float_image(data("grey.png")), {}), SizeMismatch);
}

TEST_CASE("compare: unreadable and truncated files are errors naming the file", "[compare][errors]") {
  CHECK_THROWS_WITH(read_float_image(data("truncated.png")), Catch::Contains("truncated.png"));
  CHECK_THROWS_WITH(read_float_image(data("notpng.png")), Catch::Contains("notpng.png"));
  CHECK_THROWS_WITH(read_float_image(data("absent.png")), Catch::Contains("no such file"));
}

TEST_CASE("compare: difference image and heat map", "[compare]") {
  FloatImage a = solid(8, 8, 3, 0.5f), b = a;
  at(b, 2, 3, 1) = 0.75f;
  const FloatImage d = difference_image(a, b, false, 2);
  CHECK(at(const_cast<FloatImage&>(d), 2, 3, 1) == Approx(-0.5f));
  CHECK(difference_image(a, b, true, 1).at(2, 3, 1) == Approx(0.25f));
  const Image heat = heatmap(a, b, thresholds(0, 0));
  CHECK(heat.pixel(2, 3)[0] == 255);  // a difference: red-dominant
  CHECK(heat.pixel(2, 3)[2] == 0);
  CHECK(heat.pixel(0, 0)[0] == heat.pixel(0, 0)[2]);  // unchanged: grey
}

TEST_CASE("compare: OpenImageIO's counts and kaiten's own agree", "[compare]") {
  test::Rng rng(9);
  FloatImage a = solid(97, 61, 3, 0.4f), b = a;
  for (float& v : b.data) v += float(rng.uniform(-0.03, 0.03));
  for (const auto& [warn, fail, rel] : {std::tuple{0.01, 0.02, 0.0}, std::tuple{0.005, 0.025, 0.05}}) {
    CompareOptions plain = thresholds(warn, fail);  // answered by ImageBufAlgo::compare alone
    plain.thresholds.fail_relative = plain.thresholds.warn_relative = rel;
    CompareOptions own = plain;
    own.thresholds.allow_failures = 1;  // makes kaiten classify every pixel itself
    const auto p = compare_images(a, b, plain), k = compare_images(a, b, own);
    CAPTURE(warn, fail, rel);
    CHECK(p.warn_pixels == k.warn_pixels);
    CHECK(p.fail_pixels == k.fail_pixels);
    CHECK(p.fail_pixels > 0);
    CHECK(p.hard_error == p.max_error);   // nothing excused: the hard limits see the largest error
    CHECK(k.hard_error <= p.max_error);   // one failure excused: the second largest
  }
}

TEST_CASE("compare: the same verdict for any thread count", "[compare][determinism]") {
  test::Rng rng(5);
  FloatImage a = solid(300, 200, 4, 0.3f), b = a;
  for (float& v : b.data) v += float(rng.uniform(-0.01, 0.01));
  CompareOptions o = thresholds(0.005, 0.009);
  o.thresholds.allow_failures = 7;
  o.antialias = true;
  o.ignore.push_back({10, 10, 20, 20});
  const auto one = compare_images(a, b, o, 1), many = compare_images(a, b, o, 3);
  CHECK(one.mean_error == many.mean_error);
  CHECK(one.rms_error == many.rms_error);
  CHECK(one.fail_pixels == many.fail_pixels);
  CHECK(one.hard_error == many.hard_error);
}

TEST_CASE("golden matcher: fails with statistics and a report on a changed image", "[compare][matcher]") {
  if (test::updating_goldens()) {  // it would write the changed image as the golden
    WARN("not run while goldens are being updated");
    return;
  }
  Image img = read_image(test::golden_dir() / "torus.png");
  CHECK_THAT(img, test::MatchesGolden("torus.png"));
  img.pixel(100, 100)[0] ^= 0x40;
  test::MatchesGolden matcher("torus.png");
  CHECK_FALSE(matcher.match(img));
  const std::string said = matcher.describe();
  CHECK_THAT(said, Catch::Contains("64 steps at (100, 100)") && Catch::Contains("heatmap.png") && Catch::Contains("report.html"));
  CHECK(std::filesystem::exists(test::test_output_dir() / "golden" / "torus" / "report.html"));
}

TEST_CASE("compare: NaN and infinity fail unless both images hold the same value", "[compare][nonfinite]") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const FloatImage base = solid(8, 8, 3, 0.5f);
  const auto with = [&](float v, int x = 3, int y = 4) {
    FloatImage img = base;
    at(img, x, y, 1) = v;
    return img;
  };
  // One value against a finite one: a failure, whatever the thresholds allow.
  for (float v : {nan, inf, -inf}) {
    CAPTURE(v);
    CompareOptions lenient = thresholds(1, 1);
    lenient.thresholds.fail_percent = lenient.thresholds.warn_percent = 100;
    lenient.thresholds.allow_failures = 64;
    lenient.antialias = true, lenient.shift = 4;
    const auto s = compare_images(base, with(v), lenient);
    CHECK(s.verdict == Verdict::Fail);
    CHECK(s.nonfinite == 1);
    CHECK(rule(s, "non-finite values").triggered);
    CHECK(std::isfinite(s.max_error));  // the statistics cover the finite values
    CHECK(std::isfinite(s.mean_error));
  }
  // The same non-finite value on both sides is no difference.
  for (float v : {nan, inf, -inf}) {
    CAPTURE(v);
    const auto s = compare_images(with(v), with(v), thresholds(0, 0));
    CHECK(s.verdict == Verdict::Pass);
    CHECK(s.nonfinite == 0);
    CHECK(s.max_error == 0);
  }
  CHECK(compare_images(with(inf), with(-inf), {}).nonfinite == 1);
  CHECK(compare_images(with(nan), with(inf), {}).nonfinite == 1);
  // All NaN against finite, even with a hard limit: every pixel fails.
  const auto all = compare_images(base, solid(8, 8, 3, nan), [] {
    CompareOptions o;
    o.thresholds.hard_fail = 0.1;
    return o;
  }());
  CHECK(all.nonfinite == 64);
  CHECK(all.fail_pixels == 64);
  CHECK(all.statistics_source == "kaiten (non-finite values left out)");
  // The heat map marks them magenta.
  const Image heat = heatmap(base, with(nan), {});
  const std::uint8_t* p = heat.pixel(3, 4);
  CHECK((p[0] == 255 && p[1] == 0 && p[2] == 255));
}

TEST_CASE("compare: NaN and infinity read from PFM files", "[compare][nonfinite][files]") {
  const auto hostile = [](const char* name) { return std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "hostile" / name; };
  const FloatImage finite = read_float_image(hostile("finite.pfm")), inf = read_float_image(hostile("inf.pfm"));
  CHECK(std::isinf(inf.at(1, 2, 1)));  // rows as the fixture's generator wrote them
  CHECK(compare_images(finite, inf, {}).verdict == Verdict::Fail);
  CHECK(compare_images(inf, inf, {}).verdict == Verdict::Pass);
}

namespace {
FloatImage windowed(const std::string& name) {
  return read_float_image(std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "windows" / name);
}
}  // namespace

// tests/data/windows: one 8x8 checker with its windows moved; idiff 2.4.7's numbers beside.
TEST_CASE("compare: data windows that differ fail, the pixels compared on their union as idiff does", "[compare][windows]") {
  const FloatImage base = windowed("base.exr");
  const auto s = compare_images(base, windowed("origin.exr"), {});
  CHECK(s.verdict == Verdict::Fail);
  CHECK(rule(s, "data window").triggered);
  CHECK(rule(s, "data window").detail == "8x8+0+0 against 8x8+20+10");
  CHECK(s.windows == "data windows differ: 8x8+0+0 against 8x8+20+10 (compared on their union, 28x18+0+0, each image 0 outside its data window)");
  CHECK(s.width == 28);
  CHECK(s.height == 18);
  CHECK(s.pixels == 28 * 18);
  CHECK(s.fail_pixels == 64);                     // idiff: 64 pixels, "(100%)" of the first image's 64
  CHECK(s.mean_error == Approx(0.126984).epsilon(1e-5));  // idiff: Mean error = 0.126984
  CHECK(s.max_x == 4);                            // idiff: Max error = 1 @ (4, 0, R)
  CHECK(s.max_y == 0);

  const auto cropped = compare_images(base, windowed("cropped.exr"), {});
  CHECK(cropped.verdict == Verdict::Fail);
  CHECK(rule(cropped, "data window").detail == "8x8+0+0 against 6x8+0+0");
  CHECK(cropped.fail_pixels == 8);                // idiff: 8 pixels (12.5%)
  CHECK(cropped.mean_error == Approx(0.125));     // idiff: Mean error = 0.125
  CHECK(cropped.max_x == 6);                      // idiff: @ (6, 0, R)

  // Where idiff passes: the same pixels in the same place, the display windows apart.
  const auto display = compare_images(windowed("origin.exr"), windowed("moved.exr"), {});
  CHECK(display.verdict == Verdict::Fail);
  CHECK(display.max_error == 0);
  CHECK(rule(display, "display window").triggered);
  CHECK(display.windows == "display windows differ: 8x8+0+0 against 8x8+20+10");
  CHECK(display.max_x == 20);                     // in the images' coordinates
  // Display windows of other sizes are images of other sizes (idiff passes these too).
  CHECK_THROWS_WITH(compare_images(base, windowed("display.exr"), {}),
                    "images differ in size: display windows 8x8+0+0 against 16x16+0+0");
  // The same windows compare as before, nothing said.
  const auto same = compare_images(windowed("moved.exr"), windowed("moved.exr"), {});
  CHECK(same.verdict == Verdict::Pass);
  CHECK(same.windows.empty());
  CHECK(same.rules.size() == 5);
}

TEST_CASE("compare: --ignore-windows compares the pixels from each data window's corner", "[compare][windows]") {
  CompareOptions o;
  o.ignore_windows = true;
  const FloatImage base = windowed("base.exr");
  for (const char* other : {"origin.exr", "moved.exr", "display.exr"}) {
    CAPTURE(other);
    const auto s = compare_images(base, windowed(other), o);
    CHECK(s.verdict == Verdict::Pass);
    CHECK(s.max_error == 0);
    CHECK(s.windows.find("(not judged: --ignore-windows") != std::string::npos);
    for (const RuleOutcome& r : s.rules) CHECK_FALSE(r.triggered);
  }
  CHECK(compare_images(base, windowed("origin.exr"), o).windows ==
        "data windows differ: 8x8+0+0 against 8x8+20+10 (not judged: --ignore-windows compares the pixels from each data window's corner)");
  CHECK_THROWS_AS(compare_images(base, windowed("cropped.exr"), o), SizeMismatch);  // 8x8 against 6x8 pixels
}

TEST_CASE("compare: windows far apart are refused past the pixel limit, and coordinates are the images'", "[compare][windows]") {
  FloatImage a = solid(4, 4, 1, 0.5f), b = a;
  b.x = 1 << 30;
  CHECK_THROWS_WITH(compare_images(a, b, {}), Catch::Contains("data windows differ: 4x4+0+0 against 4x4+1073741824+0, and their union, "
                                                              "1073741828x4+0+0, holds more pixels than the limit of 67108864"));
  CHECK_THROWS_AS(compare_images(a, b, {}), ImageError);  // a file kaiten cannot read here (diff: exit 4), not a size mismatch (3)
  CompareOptions o;
  o.ignore_windows = true;
  CHECK(compare_images(a, b, o).verdict == Verdict::Pass);
  // Both at +20+10: one pixel differs at (21, 11) of the images, (1, 1) of their pixels.
  a.x = b.x = 20, a.y = b.y = 10;
  at(b, 1, 1, 0) = 0.9f;
  const auto s = compare_images(a, b, {});
  CHECK(s.windows.empty());
  CHECK(s.max_x == 21);
  CHECK(s.max_y == 11);
  o = {};
  o.ignore = {{21, 11, 1, 1}};
  CHECK(compare_images(a, b, o).verdict == Verdict::Pass);
  // The difference image and the heat map cover the union.
  b.x = 22;
  const FloatImage d = difference_image(a, b, false, 1);
  CHECK(d.width == 6);
  CHECK(d.height == 4);
  CHECK(d.x == 20);
  CHECK(d.at(0, 0, 0) == Approx(0.5f));   // a alone
  CHECK(d.at(5, 0, 0) == Approx(-0.5f));  // b alone
  CHECK(heatmap(a, b, {}).width == 6);
}
