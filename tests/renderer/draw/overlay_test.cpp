// Marks and text: exact coverage of lines, joins without gaps or double darkening, depth
// testing in 3D, text metrics, and the mark and label sheets as goldens.
#include <stb_truetype.h>

#include <fstream>

#include "renderer/draw/sheets.h"
#include "golden_matcher.h"
#include "renderer/render_support.h"
#include "renderer/draw/figure.h"
#include "renderer/draw/marks.h"

using namespace kaiten;

namespace {
Coverage stroke_coverage(std::span<const Vec2f> pts, const Stroke& s, bool closed = false) {
  Coverage c(0, 0, 128, 128);
  stroke_pieces(pts, s, closed).add_to(c);
  return c;
}
}  // namespace

TEST_CASE("marks: a line's total coverage is its area, within 1%", "[marks][coverage]") {
  for (float width : {1.0f, 2.5f, 7.0f}) {
    for (int deg = 0; deg < 180; deg += 7) {
      CAPTURE(width, deg);
      const float a = radians(float(deg)), len = 70;
      const Vec2f c{64.3f, 63.8f}, d{std::cos(a) * len / 2, std::sin(a) * len / 2};
      const Vec2f pts[2] = {c - d, c + d};
      const double butt = stroke_coverage(pts, solid_stroke(width, {}, 1, Cap::Butt)).total();
      CHECK(butt == Approx(width * len).epsilon(0.01));
      const double round = stroke_coverage(pts, solid_stroke(width, {}, 1, Cap::Round)).total();
      CHECK(round == Approx(width * len + pi<double> * width * width / 4).epsilon(0.01));
      const double square = stroke_coverage(pts, solid_stroke(width, {}, 1, Cap::Square)).total();
      CHECK(square == Approx(width * (len + width)).epsilon(0.01));
    }
  }
}

TEST_CASE("marks: a ring covers its band and leaves its hole, and a key's sample of ringed dots is a ring", "[marks][coverage]") {
  for (const float width : {1.5f, 3.0f, 6.0f}) {
    CAPTURE(width);
    Coverage c(0, 0, 128, 128);
    c.add_polygon(ring_polygon({64.3f, 63.7f}, 20, width));
    CHECK(c.total() == Approx(pi<double> * (400 - (20 - width) * (20 - width))).epsilon(0.01));
    CHECK(c.at(64, 63) == 0);                 // the hole
    CHECK(c.at(64, 63 - 20 + 1) > 0.9f);    // the band, inside the outer edge
  }
  Coverage whole(0, 0, 128, 128);
  whole.add_polygon(ring_polygon({64, 64}, 10, 12));  // wider than the radius: the whole disc
  CHECK(whole.total() == Approx(pi<double> * 100).epsilon(0.01));

  const Typesetter text = Typesetter::standard();
  const auto sample_centre = [&](float ring) {
    Canvas canvas(300, 80);
    KeyEntry e{"p", solid_stroke(2, {0.05f, 0.5f, 0.6f}), 10, false};
    e.ring = ring;
    const Box box = draw_key(canvas, text, {e}, 16, Corner::TopLeft, {0, 0, 300, 80});
    // The sample's dot sits 1.5 text sizes in from the box's left, on the row's middle.
    return canvas.pixel(int(box.x + 16 * 1.5f), int(box.y + box.h / 2));
  };
  CHECK(sample_centre(0).x < 0.2f);   // a disc: ink at its centre
  CHECK(sample_centre(3).x > 0.95f);  // a ring: the key's white at its centre
}

TEST_CASE("marks: width-1 lines have the expected intensity profile", "[marks][coverage]") {
  const Stroke thin = solid_stroke(1, {}, 1, Cap::Butt);
  // Centred on a pixel row: that row fully covered, its neighbours not at all.
  const Vec2f h[2] = {{10, 40.5f}, {110, 40.5f}};
  const Coverage ch = stroke_coverage(h, thin);
  for (int x = 12; x < 108; ++x) {
    CAPTURE(x);
    CHECK(ch.at(x, 40) == Approx(1).margin(1e-5));
    CHECK(ch.at(x, 39) == Approx(0).margin(1e-5));
    CHECK(ch.at(x, 41) == Approx(0).margin(1e-5));
  }
  // On the boundary between rows: half each.
  const Vec2f b[2] = {{10, 40}, {110, 40}};
  const Coverage cb = stroke_coverage(b, thin);
  CHECK(cb.at(50, 39) == Approx(0.5).margin(1e-5));
  CHECK(cb.at(50, 40) == Approx(0.5).margin(1e-5));
  // Vertical, a quarter pixel off the centre of a column.
  const Vec2f v[2] = {{60.75f, 10}, {60.75f, 110}};
  const Coverage cv = stroke_coverage(v, thin);
  CHECK(cv.at(60, 50) == Approx(0.75).margin(1e-5));
  CHECK(cv.at(61, 50) == Approx(0.25).margin(1e-5));
  // 45°: every row away from the ends holds sqrt(2) of coverage, spread over its pixels.
  const Vec2f d[2] = {{20, 20}, {100, 100}};
  const Coverage cd = stroke_coverage(d, thin);
  for (int y = 30; y < 90; ++y) {
    double row = 0;
    for (int x = 0; x < 128; ++x) row += cd.at(x, y);
    CAPTURE(y);
    CHECK(row == Approx(std::sqrt(2.0)).epsilon(1e-3));
  }
}

TEST_CASE("marks: polyline joins neither gap nor darken twice", "[marks][coverage][joins]") {
  const Vec2f l[3] = {{10.2f, 10.6f}, {50.2f, 10.6f}, {50.2f, 50.6f}};  // a right angle
  const float w = 6;
  // Round join: two rectangles, minus their 3x3 overlap, plus the quarter disc outside.
  Stroke s = solid_stroke(w, {}, 1, Cap::Butt);
  const Coverage round = stroke_coverage(l, s);
  CHECK(round.total() == Approx(2 * 40 * w - 9 + pi<double> * 9 / 4).epsilon(0.005));
  s.join = Join::Miter;
  CHECK(stroke_coverage(l, s).total() == Approx(2 * 40 * w - 9 + 9).epsilon(0.005));
  s.join = Join::Bevel;
  CHECK(stroke_coverage(l, s).total() == Approx(2 * 40 * w - 9 + 4.5).epsilon(0.005));
  // Everywhere: at most full coverage; inside the stroke, away from its edges, exactly full.
  float most = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) most = std::max(most, round.at(x, y));
  CHECK(most <= 1.0f);
  for (int x = 12; x < 53; ++x) CHECK(round.at(x, 10) == Approx(1).margin(1e-5));  // through the corner
  for (int y = 9; y < 49; ++y) CHECK(round.at(50, y) == Approx(1).margin(1e-5));
  // Many short segments (a trail): as dark as one straight line where they are collinear.
  std::vector<Vec2f> fine;
  for (int i = 0; i <= 100; ++i) fine.push_back({10.0f + 0.8f * float(i), 70.5f});
  const Coverage many = stroke_coverage(fine, solid_stroke(3, {}, 1, Cap::Butt));
  CHECK(many.total() == Approx(80 * 3).epsilon(1e-3));
  for (int x = 12; x < 88; ++x) CHECK(many.at(x, 70) == Approx(1).margin(1e-5));
}

TEST_CASE("marks: dashes cover their on-lengths", "[marks][coverage]") {
  Stroke s = solid_stroke(2, {}, 1, Cap::Butt);
  s.dash = {10, 5};
  const Vec2f l[2] = {{10, 40}, {100, 40}};  // 90 px: six 10-px dashes
  CHECK(stroke_coverage(l, s).total() == Approx(6 * 10 * 2).epsilon(1e-3));
}

TEST_CASE("marks: dashes are made only where they can land, in the pattern's phase", "[marks][coverage]") {
  Stroke s = solid_stroke(2, {}, 1, Cap::Butt);
  s.dash = {3, 2};
  // A line a hundred million pixels long across a 128-pixel window: only the window's dashes.
  const Vec2f far[2] = {{-5e7f, 64}, {5e7f, 64}};
  const auto pieces = stroke_pieces(far, s, false, {0, 0, 128, 128});
  CHECK(pieces.bodies.size() < 40);
  CHECK(pieces.bodies.size() > 20);
  // Cut by the window or not, a dashed line covers the window alike.
  const Vec2f near[2] = {{-200, 64.5f}, {300, 64.5f}};
  Coverage cut(0, 0, 128, 128), whole(0, 0, 128, 128);
  stroke_pieces(near, s, false, {-10, -10, 138, 138}).add_to(cut);
  stroke_pieces(near, s, false).add_to(whole);
  CHECK(std::abs(cut.total() - whole.total()) < 1e-3 * whole.total());
  for (int x = 0; x < 128; ++x) CHECK(std::abs(cut.at(x, 64) - whole.at(x, 64)) < 1e-3f);
}

TEST_CASE("marks: the canvas composites in linear light", "[marks][canvas]") {
  Canvas c(8, 8, {0, 0, 0});
  c.fill_rect(0, 0, 8, 8, {{1, 1, 1}, 0.5f});
  // Half of white over black is linear 0.5, which sRGB encodes as 188, not 128.
  CHECK(c.to_image(Encoding::Srgb).pixel(3, 3)[0] == 188);
  CHECK(c.to_image(Encoding::Raw).pixel(3, 3)[0] == 128);
  CHECK_THROWS_AS(Canvas(0, 10), std::invalid_argument);
  CHECK_THROWS_AS(Canvas(20000, 10), std::invalid_argument);
  const Vec2f bad[3] = {{std::nanf(""), 0}, {1, 1}, {2, 0}};
  c.fill_polygon(bad, {{1, 0, 0}, 1});  // nothing drawn, no crash
  CHECK(c.pixel(1, 1).y == Approx(0.5f));
}

TEST_CASE("marks: a depth-tested 3D line hides behind the scene", "[marks][3d]") {
  const Mesh quad = test::mesh_from({{-1, -1, -3}, {1, -1, -3}, {1, 1, -3}, {-1, 1, -3}}, {{0, 1, 2}, {0, 2, 3}});
  DrawItem item = test::unlit(quad, {0.5f, 0.5f, 0.5f});
  FrameSettings s = test::settings(64, 64, 4);
  s.background = {0, 0, 0};
  s.keep_depth = true;
  Renderer r(s);
  Image img;
  const Camera cam = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, radians(60.0f), 1.0f, 0.1f, 20.0f);
  r.render(cam, {}, std::span(&item, 1), img);
  View v;
  v.camera = cam, v.width = 64, v.height = 64, v.depth = &r.depth();
  Canvas behind = Canvas::from_image(img, Encoding::Raw), front = behind;
  const Vec3f far[2] = {{-4, 0, -6}, {4, 0, -6}}, near[2] = {{-1.5f, 0.2f, -2}, {1.5f, 0.2f, -2}};
  line_3d(behind, v, far, mark_3d(solid_stroke(3, {1, 0, 0})));
  line_3d(front, v, near, mark_3d(solid_stroke(3, {1, 0, 0})));
  const Image b = behind.to_image(Encoding::Raw), f = front.to_image(Encoding::Raw);
  CHECK(b.pixel(32, 32)[0] == 128);  // behind the quad: hidden
  CHECK(b.pixel(2, 32)[0] == 255);   // beside it: drawn
  CHECK(f.pixel(32, 26)[0] == 255);  // in front of it (y = 0.2 at 2 m: row 26): drawn
  // Drawn on top, or faint when hidden.
  Canvas top = Canvas::from_image(img, Encoding::Raw);
  line_3d(top, v, far, mark_3d(solid_stroke(3, {1, 0, 0}), DepthMode::OnTop));
  CHECK(top.to_image(Encoding::Raw).pixel(32, 32)[0] == 255);
  Canvas faint = Canvas::from_image(img, Encoding::Raw);
  line_3d(faint, v, far, mark_3d(solid_stroke(3, {1, 0, 0}), DepthMode::Tested, 0.5f));
  CHECK(faint.to_image(Encoding::Raw).pixel(32, 32)[0] == Approx(0.5 * 128 + 0.5 * 255).margin(1));
  // A line from behind the eye to in front of it is cut at the near plane, not lost.
  Canvas through(64, 64, {0, 0, 0});
  const Vec3f crossing[2] = {{0.2f, -0.3f, 5}, {0.2f, -0.3f, -10}};
  line_3d(through, v, crossing, mark_3d(solid_stroke(2, {1, 1, 1}), DepthMode::OnTop));
  double ink = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ink += through.pixel(x, y).x;
  CHECK(ink > 20);
}

TEST_CASE("marks: a trail fades from old to new", "[marks][3d][trail]") {
  Trail trail;
  for (int i = 0; i <= 100; ++i) trail.add({-1.0f + 0.02f * float(i), 0, -3});
  trail.add({std::nanf(""), 0, 0});  // ignored
  CHECK(trail.size() == 101);
  View v;
  v.camera = Camera::orthographic({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0f, 1.0f, 0.1f, 10.0f);
  v.width = 64, v.height = 64;
  Canvas c(64, 64, {0, 0, 0});
  trail.draw(c, v, mark_3d(solid_stroke(3, {1, 1, 1})), 0.0f);
  CHECK(c.pixel(8, 32).x < c.pixel(32, 32).x);
  CHECK(c.pixel(32, 32).x < c.pixel(60, 32).x);
  CHECK(c.pixel(60, 32).x > 0.95f);
}

TEST_CASE("text: a string is as wide as the font's metrics say", "[text]") {
  const Typesetter text = Typesetter::standard();
  // The expected advance from stb_truetype directly: advances and kerning at 40 px.
  std::ifstream in(default_font_path(), std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
  stbtt_fontinfo info;
  REQUIRE(stbtt_InitFont(&info, bytes.data(), 0));
  const float scale = stbtt_ScaleForMappingEmToPixels(&info, 40);
  const std::string word = "AVAWave";
  float expected = 0;
  int prev = 0;
  for (char ch : word) {
    const int g = stbtt_FindGlyphIndex(&info, ch);
    int adv, lsb;
    stbtt_GetGlyphHMetrics(&info, g, &adv, &lsb);
    if (prev) expected += float(stbtt_GetGlyphKernAdvance(&info, prev, g)) * scale;
    expected += float(adv) * scale;
    prev = g;
  }
  TextStyle s;
  s.size = 40, s.markup = false;
  CHECK(text.measure(word, s).width == Approx(expected).margin(0.01));
  // And the ink lands where the metrics put it: from the first glyph's left edge to the
  // last one's right edge.
  Canvas c(400, 80, {1, 1, 1});
  text.draw(c, {20, 60}, word, s);
  int first = 400, last = -1;
  for (int x = 0; x < 400; ++x)
    for (int y = 0; y < 80; ++y)
      if (c.pixel(x, y).x < 0.5f) first = std::min(first, x), last = std::max(last, x);
  int x0, y0, x1, y1;
  stbtt_GetCodepointBox(&info, 'A', &x0, &y0, &x1, &y1);
  const float ink_left = 20 + float(x0) * scale;
  int adv, lsb;
  stbtt_GetCodepointHMetrics(&info, 'e', &adv, &lsb);
  stbtt_GetCodepointBox(&info, 'e', &x0, &y0, &x1, &y1);
  const float ink_right = 20 + expected - float(adv) * scale + float(x1) * scale;
  CHECK(float(first) == Approx(ink_left).margin(1.5));
  CHECK(float(last) == Approx(ink_right).margin(1.5));
}

TEST_CASE("text: markup for subscripts, superscripts and symbols", "[text]") {
  const Typesetter text = Typesetter::standard();
  TextStyle s;
  s.size = 30;
  CHECK(text.measure("q_1", s).width < text.measure("q1", s).width);   // the 1 is smaller
  CHECK(text.measure("q^{-1}", s).ascent > text.measure("q", s).ascent);  // and higher
  CHECK(text.measure("\\theta", s).width == Approx(text.measure("θ", s).width));
  CHECK(text.measure("a\\_b", s).width == Approx(text.measure("a_b", TextStyle{30, {}, HAlign::Left, VAlign::Baseline, 0, false}).width));
  Canvas c(100, 40);
  CHECK_THROWS_WITH(text.draw(c, {0, 30}, "\\nosuchsymbol", s), Catch::Contains("unknown symbol \\nosuchsymbol"));
  CHECK_THROWS_WITH(text.draw(c, {0, 30}, "x_{open", s), Catch::Contains("unclosed"));
  CHECK_THROWS_WITH(decode_utf8("\xff\xfe"), Catch::Contains("not valid UTF-8"));
}

TEST_CASE("text: Japanese needs the CJK font, and says which package", "[text][japanese]") {
  const auto latin = std::make_shared<const Font>(default_font_path());
  const Typesetter only_latin(latin);
  Canvas c(200, 50);
  CHECK_THROWS_WITH(only_latin.draw(c, {0, 30}, "回転", {}), Catch::Contains("apt-get install fonts-ipafont-gothic"));
  CHECK_THROWS_WITH(Font("/nonexistent/font.ttf"), Catch::Contains("/nonexistent/font.ttf"));
  if (japanese_font_path().empty()) {
    WARN("fonts-ipafont-gothic is not installed: Japanese rendering not checked");
    return;
  }
  Typesetter::standard().draw(c, {0, 30}, "回転", {});
  bool inked = false;
  for (int x = 0; x < 60; ++x) inked = inked || c.pixel(x, 25).x < 0.5f;
  CHECK(inked);
}

TEST_CASE("text: a quarter em between Japanese and Latin, formulas' superscripts, accents and brackets included, numerals solid", "[text][japanese]") {
  if (japanese_font_path().empty()) {
    WARN("fonts-ipafont-gothic is not installed: Japanese spacing not checked");
    return;
  }
  const Typesetter& text = Typesetter::standard();
  const TextStyle s{20, {}, HAlign::Left, VAlign::Baseline, 0, true};  // with markup: x^{2}
  for (const auto& [latin, japanese] : {std::pair<const char*, const char*>{"X", "軸"}, {"|q|²", "だから"}, {"q̄", "を"},
                                        {"L(q)", "と"}, {"q₁", "は"}, {"x^{2}", "の"}}) {
    CAPTURE(latin, japanese);
    const float apart = text.measure(latin, s).width + text.measure(japanese, s).width;
    CHECK(text.measure(std::string(latin) + japanese, s).width == Approx(apart + 0.25f * 20).margin(0.01));
    CHECK(text.measure(std::string(japanese) + latin, s).width == Approx(apart + 0.25f * 20).margin(0.01));
  }
  // Numerals are set solid with their counters and units, as the article sets them (1つ, 2倍,
  // 4分の1, 90°回す); a superscript digit is part of its formula and keeps the space.
  for (const auto& [number, japanese] : {std::pair<const char*, const char*>{"1", "つ"}, {"2", "倍"}, {"4", "分の"}, {"90°", "回す"}, {"4°", "離れた"}}) {
    CAPTURE(number, japanese);
    const float apart = text.measure(number, s).width + text.measure(japanese, s).width;
    CHECK(text.measure(std::string(number) + japanese, s).width == Approx(apart).margin(0.01));
    CHECK(text.measure(std::string(japanese) + number, s).width == Approx(apart).margin(0.01));
  }
  // Japanese punctuation carries its own space: none is added.
  CHECK(text.measure("q、", s).width == Approx(text.measure("q", s).width + text.measure("、", s).width).margin(0.01));
}

TEST_CASE("figure: layout, ticks", "[figure]") {
  const Layout l = Layout::grid(1000, 600, 1, 2, 10, 20, 30, 40);
  REQUIRE(l.content.size() == 2);
  CHECK(l.content[0].w == Approx(480));  // (1000 - 2 margins - 1 gap) / 2
  CHECK(l.content[1].x == Approx(10 + 480 + 20));
  CHECK(l.caption.h == 40);
  CHECK_THROWS(Layout::grid(50, 50, 3, 3, 10, 10, 30, 0));
  const auto ticks = nice_ticks(0, 1);
  REQUIRE(ticks.size() == 6);
  for (std::size_t i = 0; i < ticks.size(); ++i) CHECK(ticks[i] == Approx(0.2 * double(i)).margin(1e-12));
  CHECK(nice_ticks(-3, 7).front() == -2);
  CHECK(nice_ticks(5, 5).empty());
}

TEST_CASE("golden: the mark sheet", "[golden][marks]") {
  CHECK_THAT(mark_sheet(), test::MatchesGolden("marks.png"));
}

TEST_CASE("golden: the label sheet", "[golden][text]") {
  if (japanese_font_path().empty()) {
    WARN("fonts-ipafont-gothic is not installed: the label sheet golden (with Japanese) is not checked");
    return;
  }
  CHECK_THAT(label_sheet(), test::MatchesGolden("labels.png"));
}

TEST_CASE("canvas: a transparent canvas keeps alpha, straight in its image, and an edge keeps its colour", "[marks][alpha]") {
  Canvas c = Canvas::transparent(8, 4, {0.5f, 0.5f, 0.5f});
  const Image clear = c.to_image(Encoding::Srgb);
  CHECK(std::all_of(clear.rgba.begin(), clear.rgba.end(), [](std::uint8_t v) { return v == 0; }));
  // Half of pixel (2, 1) covered in red: alpha 128, and its colour red, not red darkened by nothing.
  c.fill_rect(1, 1, 1.5f, 1, {{1, 0, 0}, 1});
  const Image img = c.to_image(Encoding::Srgb);
  const std::uint8_t* full = img.pixel(1, 1);
  const std::uint8_t* half = img.pixel(2, 1);
  CHECK((full[0] == 255 && full[1] == 0 && full[3] == 255));
  CHECK((half[0] == 255 && half[1] == 0 && half[2] == 0 && int(half[3]) == 128));
  CHECK(img.pixel(4, 1)[3] == 0);
  // Its colour, asked for a label's contrast, is as it lies over its background.
  CHECK(std::abs(c.pixel(2, 1).x - 0.75f) < 1e-6f);
  CHECK(std::abs(c.pixel(2, 1).y - 0.25f) < 1e-6f);
  // Blue at half opacity over the red: premultiplied "over", alpha 1 - (1 - 0.5)(1 - 1).
  c.fill_rect(1, 1, 1, 1, {{0, 0, 1}, 0.5f});
  const std::uint8_t* mixed = c.to_image(Encoding::Raw).pixel(1, 1);
  CHECK((int(mixed[0]) == 128 && int(mixed[2]) == 128 && mixed[3] == 255));
  // An image put on it replaces what was there, alpha and all; one blitted lies over it.
  Image square(2, 2);
  for (std::size_t i = 0; i < square.rgba.size(); i += 4) square.rgba[i + 1] = 255, square.rgba[i + 3] = i == 0 ? 255 : 0;
  c.put(square, 1, 1, Encoding::Srgb);
  const Image put = c.to_image(Encoding::Srgb);
  CHECK((put.pixel(1, 1)[1] == 255 && put.pixel(1, 1)[3] == 255));
  CHECK(put.pixel(2, 1)[3] == 0);
  // A transparent image made a canvas keeps its bytes where nothing is drawn.
  Canvas kept = Canvas::from_image(put, Encoding::Srgb, true);
  CHECK(kept.is_transparent());
  CHECK(kept.to_image(Encoding::Srgb) == put);
  CHECK(!Canvas::from_image(put, Encoding::Srgb).is_transparent());  // unless asked, it lies over white
}
