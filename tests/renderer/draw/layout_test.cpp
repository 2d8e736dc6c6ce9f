// The layout of texts (renderer/draw/layout.h): what a canvas notes of each text, the check
// that finds overlaps and clips, and labels placed clear of them.
#include <catch2/catch.hpp>

#include "renderer/draw/layout.h"
#include "renderer/io/color.h"

using namespace kaiten;

namespace {

TextStyle style_of(float size, float halo = 0) {
  TextStyle s;
  s.size = size, s.halo = halo;
  return s;
}

// Does any pixel of the rectangle differ from white? (where the ink of a text went)
bool inked(const Canvas& c, int x0, int y0, int x1, int y1) {
  for (int y = std::max(0, y0); y < std::min(c.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(c.width(), x1); ++x)
      if (c.pixel(x, y).x < 0.9f) return true;
  return false;
}

}  // namespace

TEST_CASE("layout: a drawn text is noted with the bounds of its ink", "[layout][text]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(300, 100);
  text.draw(c, {20, 60}, "Hxg", style_of(30));
  REQUIRE(c.texts().size() == 1);
  const TextRecord& r = c.texts()[0];
  CHECK(r.text == "Hxg");
  // Every inked pixel lies inside the bounds, and each side of the bounds touches ink.
  const int x0 = int(r.x0), y0 = int(r.y0), x1 = int(r.x1), y1 = int(r.y1);
  CHECK_FALSE(inked(c, 0, 0, 300, y0));
  CHECK_FALSE(inked(c, 0, y1, 300, 100));
  CHECK_FALSE(inked(c, 0, 0, x0, 100));
  CHECK_FALSE(inked(c, x1, 0, 300, 100));
  CHECK(inked(c, x0, y0, x0 + 1, y1));
  CHECK(inked(c, x1 - 1, y0, x1, y1));
  // The g descends below the baseline; the H rises about 0.73 em above it.
  CHECK(r.y1 > 62);
  CHECK(r.y0 == Approx(60 - 0.73 * 30).margin(2));
  // ink_box says the same without drawing.
  const TextRecord k = text.ink_box({20, 60}, "Hxg", style_of(30));
  CHECK(k.x0 == r.x0);
  CHECK(k.y1 == r.y1);
  // The clip it was drawn under.
  CHECK(r.clip_x1 == 300);
  CHECK(r.clip_y1 == 100);
}

TEST_CASE("layout: a rotated text's bounds hold its turned ink", "[layout][text]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(200, 200);
  TextStyle s = style_of(24);
  s.angle = pi<float> / 2;  // reading upwards
  text.draw(c, {100, 150}, "axis", s);
  const TextRecord& r = c.texts().at(0);
  CHECK(r.y1 - r.y0 > 1.8f * (r.x1 - r.x0));  // tall and narrow
  CHECK_FALSE(inked(c, 0, 0, int(r.x0) - 1, 200));
  CHECK_FALSE(inked(c, int(r.x1) + 1, 0, 200, 200));
  CHECK_FALSE(inked(c, 0, 0, 200, int(r.y0) - 1));
}

TEST_CASE("layout: overlaps and clips are found, and only they", "[layout]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 200);
  text.draw(c, {20, 50}, "first", style_of(20));
  text.draw(c, {50, 55}, "over it", style_of(20));     // across "first"
  text.draw(c, {20, 150}, "clear", style_of(20));      // alone
  c.set_clip(0, 0, 300, 200);
  text.draw(c, {280, 150}, "past the clip", style_of(20));
  c.reset_clip();
  const auto problems = text_problems(c.texts());
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].kind == TextProblem::Kind::Overlap);
  CHECK(problems[0].first == 0);
  CHECK(problems[0].second == 1);
  CHECK(problems[1].kind == TextProblem::Kind::Clipped);
  CHECK(problems[1].first == 3);
  CHECK(problems[1].amount > 50);
}

TEST_CASE("layout: a halo that covers another text's letters is an overlap — apart, none", "[layout]") {
  const Typesetter text = Typesetter::standard();
  const TextRecord a = text.ink_box({20, 50}, "left", style_of(20));
  // Placed so its ink starts 2 px after a's ends: no overlap without a halo, one with a halo of 4.
  TextRecord b = text.ink_box({0, 50}, "right", style_of(20));
  const float shift = a.x1 + 2 - b.x0;
  b.x0 += shift, b.x1 += shift;
  CHECK(overlap(a, b) == 0);
  b.halo = 4;
  CHECK(overlap(a, b) > 0);
  // Side by side in a column, one line below the other at the usual spacing: apart.
  const TextRecord top = text.ink_box({20, 50}, "line one", style_of(16));
  const TextRecord below = text.ink_box({20, 50 + 1.5f * 16}, "line two", style_of(16));
  CHECK(overlap(top, below) == 0);
}

TEST_CASE("layout: a label moves off a text already there, and stays where it was asked when clear", "[layout][labels]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  const Vec3f white{1, 1, 1};
  LabelRequest label{"p_{2}", style_of(20), {200, 150}, {12, 0}};
  label.style.valign = VAlign::Middle;
  // Clear: where asked.
  const LabelPlace free = place_label(c, text, label, white);
  CHECK(free.at.x == 212);
  CHECK(free.at.y == 150);
  // A readout right of the anchor: the label goes elsewhere, and touches it nowhere.
  text.draw(c, {205, 155}, "q = (0.454, 0.389)", style_of(16));
  const LabelPlace moved = place_label(c, text, label, white);
  TextStyle s = label.style;
  s.halign = moved.halign, s.valign = moved.valign;
  const TextRecord r = text.ink_box(moved.at, label.text, s);
  CHECK(overlap(r, c.texts()[0]) == 0);
  CHECK(std::hypot(moved.at.x - 200, moved.at.y - 150) < 60);  // still beside its anchor
  // Near the right edge of a clip: it goes left of its anchor, inside.
  Canvas edge(400, 300);
  edge.set_clip(0, 0, 215, 300);
  const LabelPlace inside = place_label(edge, text, label, white);
  s.halign = inside.halign, s.valign = inside.valign;
  TextRecord k = text.ink_box(inside.at, label.text, s);
  k.clip_x1 = 215, k.clip_y1 = 300;
  CHECK(clipped_by(k) == 0);
  // A label the author fixed stays, whatever it covers.
  label.movable = false;
  CHECK(place_label(c, text, label, white).at.x == 212);
}

TEST_CASE("layout: a label moves off heavy marks when room allows", "[layout][labels]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  c.fill_rect(205, 130, 80, 40, {{0.1f, 0.2f, 0.6f}, 1});  // a solid block right of the anchor
  LabelRequest label{"n", style_of(20), {200, 150}, {14, 0}};
  label.style.valign = VAlign::Middle;
  const LabelPlace p = place_label(c, text, label, {1, 1, 1});
  TextStyle s = label.style;
  s.halign = p.halign, s.valign = p.valign;
  const TextRecord r = text.ink_box(p.at, "n", s);
  CHECK(ink_under(c, r.x0, r.y0, r.x1, r.y1, {1, 1, 1}) < 0.2f);
  CHECK(ink_under(c, 205, 130, 285, 170, {1, 1, 1}) == Approx(1));
}

TEST_CASE("layout: a label keeps off a box it is told to avoid, and off thin lines when asked to", "[layout][labels]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  LabelRequest label{"0.34", style_of(16), {200, 150}, {0, -8}};
  label.style.halign = HAlign::Center, label.style.valign = VAlign::Bottom;
  CHECK(place_label(c, text, label, {1, 1, 1}).at.y == 142);  // clear: where asked
  // A legend's box over the asked place (drawn nowhere: only said): the label goes elsewhere.
  TextRecord legend;
  legend.x0 = 150, legend.y0 = 100, legend.x1 = 260, legend.y1 = 146;
  label.avoid = {legend};
  const LabelPlace off = place_label(c, text, label, {1, 1, 1});
  TextStyle s = label.style;
  s.halign = off.halign, s.valign = off.valign;
  CHECK(overlap(text.ink_box(off.at, label.text, s), legend) == 0);
  // A thin line through the asked place covers less than a fifth of it: it stays, unless the
  // request allows less.
  label.avoid.clear();
  const Vec2f line[2] = {{100, 136}, {300, 136}};
  c.stroke(line, solid_stroke(1.5f, {0, 0, 0}));
  CHECK(place_label(c, text, label, {1, 1, 1}).at.y == 142);
  label.max_ink = 0.02f;
  const LabelPlace clear = place_label(c, text, label, {1, 1, 1});
  s.halign = clear.halign, s.valign = clear.valign;
  const TextRecord r = text.ink_box(clear.at, label.text, s);
  CHECK((r.y1 < 135 || r.y0 > 137.5f));
}

namespace {

// A horizontal line through y, drawn as the mark of an overlay named `name`.
void rule(Canvas& c, const std::string& name, float y, float width = 2) {
  c.set_owner({name, "line", {}});
  const Vec2f line[2] = {{40, y}, {360, y}};
  c.stroke(line, solid_stroke(width, {0.1f, 0.3f, 0.8f}));
  c.clear_owner();
}

// The ink box a placed label lands on, with the canvas owner's names as draw() would note them.
TextRecord placed_box(const Canvas& c, const Typesetter& text, const LabelRequest& label, const LabelPlace& at) {
  TextStyle s = label.style;
  s.halign = at.halign, s.valign = at.valign;
  TextRecord r = text.ink_box(at.at, label.text, s);
  r.owner = c.owner().name, r.names = c.owner().names;
  return r;
}

}  // namespace

TEST_CASE("layout: the canvas notes the marks an owner paints, and only those", "[layout][marks]") {
  Canvas c(400, 300);
  const Vec2f free_line[2] = {{0, 20}, {400, 20}};
  c.stroke(free_line, solid_stroke(2, {0, 0, 0}));  // no owner: a panel's frame, no mark
  CHECK(c.marks().empty());
  rule(c, "r", 150);
  REQUIRE(c.marks().size() == 1);
  const MarkRecord& m = c.marks()[0];
  CHECK(m.name == "r");
  CHECK(m.kind == "line");
  CHECK(m.at(200, 149));
  CHECK(m.at(200, 150));
  CHECK_FALSE(m.at(200, 146));
  CHECK_FALSE(m.at(200, 20));
  CHECK(m.count_in(100, 140, 110, 160) == 20);  // 10 columns, 2 rows of a 2 px line
  // A faint mark (a fading tail) is background a label may sit on.
  c.set_owner({"tail", "trail", {}});
  const Vec2f faint[2] = {{40, 200}, {360, 200}};
  c.stroke(faint, solid_stroke(2, {0, 0, 0}, 0.2f));
  c.clear_owner();
  CHECK(c.marks().size() == 1);
}

TEST_CASE("layout: a label asked onto a line it does not name moves off it", "[layout][labels][marks]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  rule(c, "r", 150, 1.5f);
  LabelRequest label{"r_{⊥}", style_of(20, 2.5f), {200, 150}, {0, 0}};
  label.style.halign = HAlign::Center, label.style.valign = VAlign::Middle;
  // A thin line covers less than a fifth of the label: without marks it would stay on it.
  c.set_owner({"label", "label", {}});
  const LabelPlace p = place_label(c, text, label, {1, 1, 1});
  const TextRecord r = placed_box(c, text, label, p);
  CHECK(over_mark(r, c.marks()[0]) == 0);
  CHECK((p.at.x != 200 || p.at.y != 150));
  CHECK(std::hypot(p.at.x - 200, p.at.y - 150) < 40);  // beside where it was asked
  CHECK_FALSE(p.leader);
  // Drawn there, check-layout's test finds nothing; drawn where it was asked, it finds the line.
  Canvas drawn = c;
  draw_placed_label(drawn, text, label, p);
  CHECK(text_problems(drawn.texts(), drawn.marks()).empty());
  Canvas asked = c;
  text.draw(asked, label.anchor, label.text, label.style);
  const auto problems = text_problems(asked.texts(), asked.marks());
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].kind == TextProblem::Kind::OverMark);
  CHECK(asked.marks()[problems[0].second].name == "r");
  CHECK(problems[0].amount > 10);
}

TEST_CASE("layout: a label on the mark it names stays there", "[layout][labels][marks]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  rule(c, "r", 150, 1.5f);
  rule(c, "other", 100, 1.5f);
  LabelRequest label{"r", style_of(20, 2.5f), {200, 150}, {0, 0}};
  label.style.halign = HAlign::Center, label.style.valign = VAlign::Middle;
  c.set_owner({"label", "label", {"r"}});  // the label's `for`
  const LabelPlace p = place_label(c, text, label, {1, 1, 1});
  CHECK(p.at.x == 200);
  CHECK(p.at.y == 150);
  draw_placed_label(c, text, label, p);
  CHECK(text_problems(c.texts(), c.marks()).empty());
  // Asked onto the line it does not name, it moves, and lands off that one too.
  Canvas other(400, 300);
  rule(other, "r", 150, 1.5f);
  rule(other, "other", 100, 1.5f);
  other.set_owner({"label", "label", {"r"}});
  label.anchor = {200, 100};
  const LabelPlace moved = place_label(other, text, label, {1, 1, 1});
  CHECK(over_mark(placed_box(other, text, label, moved), other.marks()[1]) == 0);
}

TEST_CASE("layout: a label pushed far from its anchor gets a leader, drawn as its own mark", "[layout][labels][marks]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  // A disc of another overlay round the anchor: only the farthest ring of places is clear.
  c.set_owner({"blob", "point", {}});
  c.fill_circle({200, 150}, 45, {{0.2f, 0.5f, 0.3f}, 1});
  c.clear_owner();
  LabelRequest label{"p", style_of(16, 2.5f), {200, 150}, {12, 0}};
  label.style.valign = VAlign::Middle;
  c.set_owner({"label", "label", {}});
  const LabelPlace p = place_label(c, text, label, {1, 1, 1});
  const TextRecord r = placed_box(c, text, label, p);
  CHECK(over_mark(r, c.marks()[0]) == 0);
  REQUIRE(p.leader);
  CHECK(length(p.leader_from - label.anchor) < 8);  // it starts at the anchor
  CHECK(p.leader_to.x >= r.x0 - r.halo - 2.5f);     // and ends at the label's ink
  CHECK(p.leader_to.x <= r.x1 + r.halo + 2.5f);
  draw_placed_label(c, text, label, p);
  REQUIRE(c.marks().size() == 2);
  CHECK(c.marks()[1].kind == "leader");
  CHECK(c.marks()[1].name == "label");
  CHECK(text_problems(c.texts(), c.marks()).empty());  // its own leader is no problem
  // Not pushed: no leader.
  Canvas clear(400, 300);
  clear.set_owner({"label", "label", {}});
  CHECK_FALSE(place_label(clear, text, label, {1, 1, 1}).leader);
}

TEST_CASE("layout: a label asked for far from its anchor with a leader has one there, and none when near", "[layout][labels][marks]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  c.set_owner({"label", "label", {}});
  LabelRequest far{"nose", style_of(16, 2.5f), {200, 150}, {34, -40}};
  far.style.valign = VAlign::Middle;
  CHECK_FALSE(place_label(c, text, far, {1, 1, 1}).leader);  // where it was asked, and not asked for one
  far.leader = true;
  const LabelPlace p = place_label(c, text, far, {1, 1, 1});
  CHECK(p.at.x == 234);  // still where it was asked
  CHECK(p.at.y == 110);
  REQUIRE(p.leader);
  CHECK(length(p.leader_from - far.anchor) < 8);
  const TextRecord r = placed_box(c, text, far, p);
  CHECK(p.leader_to.x == Approx(r.x0 - r.halo - 2).margin(0.5));
  LabelRequest near = far;
  near.offset = {8, -6};  // its ink within 1.5 sizes of the anchor: too short a line to need a leader
  CHECK_FALSE(place_label(c, text, near, {1, 1, 1}).leader);
}

TEST_CASE("layout: words written on a rendered surface may lie under the marks in front of it", "[layout][marks]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  rule(c, "ring", 150);
  c.set_owner({"", "", {}, true});  // an axis cube's face name
  text.draw(c, {180, 158}, "+X", style_of(24));
  c.clear_owner();
  text.draw(c, {260, 158}, "+Y", style_of(24));  // the same over the line, on no surface
  const auto problems = text_problems(c.texts(), c.marks());
  REQUIRE(problems.size() == 1);
  CHECK(c.texts()[problems[0].first].text == "+Y");
}

TEST_CASE("layout: a mark wholly outside the clip, past both of its corners, is no mark and reads nothing", "[layout][marks]") {
  // A point far beyond a panel's corner (a camera looking away from its marks): its coverage
  // lies right of and below the clip, whose bounds once came out inverted, not empty, and the
  // noting read pixels the coverage does not hold.
  Canvas c(400, 300);
  c.set_clip(0, 0, 100, 100);
  c.set_owner({"far", "point", {}, false});
  c.fill_circle({350, 250}, 6, {{0, 0, 0}, 1});
  CHECK(c.marks().empty());
  c.fill_circle({50, 50}, 6, {{0, 0, 0}, 1});
  CHECK(c.marks().size() == 1);
}

namespace {

Vec3f srgb(int r, int g, int b) { return {srgb_to_linear(float(r) / 255), srgb_to_linear(float(g) / 255), srgb_to_linear(float(b) / 255)}; }

}  // namespace

TEST_CASE("layout: a text too faint against what it is drawn on is found", "[layout][text]") {
  const Typesetter text = Typesetter::standard();
  Canvas c(400, 300);
  TextStyle ink = style_of(20), grey = style_of(20), faded = style_of(20), on_dark = style_of(20), haloed = style_of(20, 4);
  ink.paint.color = srgb(0x34, 0x3a, 0x40);      // the tutorial's ink: 11.5:1 on white
  grey.paint.color = srgb(0xad, 0xb5, 0xbd);     // light grey: 2.1:1 on white
  faded.paint = {srgb(0x34, 0x3a, 0x40), 0.3f};  // the ink at 30 % opacity
  on_dark.paint.color = srgb(0x34, 0x3a, 0x40);  // the ink again, on a dark panel
  haloed.paint.color = srgb(0x34, 0x3a, 0x40);   // and on that panel with a white halo
  text.draw(c, {20, 40}, "ink", ink);
  text.draw(c, {20, 90}, "grey", grey);
  text.draw(c, {20, 140}, "faded", faded);
  c.fill_rect(200, 0, 200, 300, Paint{srgb(0x21, 0x25, 0x29), 1});
  text.draw(c, {220, 40}, "dark on dark", on_dark);
  text.draw(c, {220, 140}, "haloed", haloed);
  // A line through a text is not its background: the median of the pixels under it is white.
  c.fill_rect(0, 200, 200, 3, Paint{srgb(0, 0, 0), 1});
  text.draw(c, {20, 210}, "crossed", ink);
  const std::vector<TextRecord>& t = c.texts();
  REQUIRE(t.size() == 6);
  CHECK(t[0].contrast == Approx(11.5).margin(0.2));
  CHECK(t[1].contrast == Approx(2.07).margin(0.1));
  CHECK(t[2].contrast < 2.5f);
  CHECK(t[3].contrast < 1.5f);
  CHECK(t[4].contrast == Approx(11.5).margin(0.2));
  CHECK(t[5].contrast == Approx(11.5).margin(0.2));
  CHECK(text_problems(t).empty());  // unless asked for
  const auto problems = text_problems(t, {}, kLeastContrast);
  REQUIRE(problems.size() == 3);
  for (const TextProblem& p : problems) CHECK(p.kind == TextProblem::Kind::Faint);
  CHECK(problems[0].first == 1);
  CHECK(problems[0].amount == Approx(t[1].contrast));
  CHECK(problems[1].first == 2);
  CHECK(problems[2].first == 3);
  // A record that was not drawn (ink_box) has no contrast to judge.
  CHECK(text.ink_box({20, 40}, "ink", grey).contrast == 0);
}
