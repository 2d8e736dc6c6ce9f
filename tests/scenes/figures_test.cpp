// The tutorial's figures say numbers and claims; each is recomputed here independently of
// the scene's own machinery (from the article's formulas, the cities' coordinates, ...), so
// a figure whose text and picture disagree fails (issue 19).
#include <filesystem>

#include "math/interpolate.h"
#include "scenes/load.h"
#include "scenes/tracks.h"
#include "test_support.h"

using namespace kaiten;
using namespace kaiten::scenes;

namespace {

const std::filesystem::path kTutorial = std::filesystem::path(KAITEN_TEST_DATA_DIR) / ".." / "scenes" / "tutorial";

int object(const Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].name == name) return int(i);
  FAIL("no object " << name);
  return -1;
}

// An object's quaternion read in the plane of 1 and k: the 2D point the figure draws.
Vec2d wz(const Scene& s, int obj, double t) {
  const Quatd q = world_orientation(s, obj, t);
  return {q.w, q.z};
}

double stated(const Scene& s, const std::string& placeholder) { return std::stod(expand_placeholders(placeholder, s, 0)); }

}  // namespace

TEST_CASE("figures: Fig 13 draws the article's vectors, slerp and nlerp of p1 and p2", "[figures][fig13]") {
  const Scene s = load_scene(kTutorial / "fig13-slerp-circle.toml");
  const Vec2d p1{1, 0}, p2{std::cos(radians(150.0)), std::sin(radians(150.0))};
  const int slerp = object(s, "slerp"), nlerp = object(s, "nlerp");
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    CAPTURE(t);
    // Fig 13b, written out: p_t = p1 sin((1-t)θ)/sin θ + p2 sin(tθ)/sin θ.
    const double theta = radians(150.0);
    const Vec2d formula = p1 * (std::sin((1 - t) * theta) / std::sin(theta)) + p2 * (std::sin(t * theta) / std::sin(theta));
    CHECK(length(wz(s, slerp, t) - formula) < 1e-9);
    // nlerp of the drawn vectors: the chord's point pushed back onto the circle.
    const Vec2d chord = p1 * (1 - t) + p2 * t;
    CHECK(length(wz(s, nlerp, t) - chord / length(chord)) < 1e-9);
  }
  // The stated speed ratio is nlerp's of vectors Ω = 150° apart: 1/cos²(Ω/2) (the speed of
  // the chord's point seen from the centre is largest in the middle, where the chord is nearest).
  const double expected = 1 / std::pow(std::cos(radians(75.0)), 2);
  CHECK(stated(s, "{metric:nlerp:speed_ratio:.4}") == Approx(expected).epsilon(0.003));
  CHECK(expected == Approx(14.93).margin(0.01));
  CHECK(stated(s, "{metric:slerp:speed_ratio:.4}") == Approx(1).margin(1e-3));
  CHECK(expand_placeholders("{theta:slerp}", s, 0) == "150\\circ");
  // Its edge cases, a figure of their own. 4° apart: 1/cos²(2°), and θ is 4°.
  const Scene e = load_scene(kTutorial / "fig13-slerp-edge-cases.toml");
  CHECK(stated(e, "{metric:nlerp-small:speed_ratio:.6}") == Approx(1 / std::pow(std::cos(radians(2.0)), 2)).epsilon(1e-4));
  CHECK(expand_placeholders("{theta:slerp-small}", e, 0) == "4\\circ");
  // 180° apart: sin θ = 0 and sinc π = 0, so the weights have no value, and kaiten's half is
  // the counter-clockwise one (through +90°, the point (0, 1)).
  CHECK(expand_placeholders("{theta:slerp-half}", e, 0) == "180\\circ");
  CHECK(std::abs(sinc(pi<double>)) < 1e-15);
  const Vec2d middle = wz(e, object(e, "slerp-half"), 0.5);
  CHECK(middle.x == Approx(0).margin(1e-9));
  CHECK(middle.y == Approx(1).margin(1e-9));
}

TEST_CASE("figures: Fig 12b's q_tot is q3 q2 q1 of its three angles, and the cube reaches it", "[figures][fig12]") {
  const Scene s = load_scene(kTutorial / "fig12b-quaternion-from-angles.toml");
  // The article's formulas, from the angles alone: (cos θ/2, sin θ/2 · axis), X first.
  const auto turn = [](Vec3d axis, double deg) {
    const double h = radians(deg) / 2;
    return Quatd{std::cos(h), axis.x * std::sin(h), axis.y * std::sin(h), axis.z * std::sin(h)};
  };
  const Quatd q1 = turn({1, 0, 0}, 30), q2 = turn({0, 1, 0}, 90), q3 = turn({0, 0, 1}, 45);
  const Quatd q_tot = q3 * q2 * q1;
  const auto same = [](const Quatd& a, const Quatd& b) { return std::abs(dot(a, b)) > 1 - 1e-12; };
  CHECK(same(world_orientation(s, object(s, "qx"), 0), q1));
  CHECK(same(world_orientation(s, object(s, "qy"), 0), q2));
  CHECK(same(world_orientation(s, object(s, "qz"), 0), q3));
  CHECK(same(world_orientation(s, object(s, "q-tot"), 0), q_tot));
  CHECK(same(world_orientation(s, object(s, "cube"), 1), q_tot));
  // The figure's stated q_tot, to its three decimals.
  CHECK(expand_placeholders("{quat:q-tot:.3}", s, 0) == "(0.701, \u22120.092, 0.701, 0.092)");
  CHECK(q_tot.w == Approx(0.701).margin(5e-4));
  // The order matters: q1 q2 q3 is another rotation.
  CHECK_FALSE(same(q1 * q2 * q3, q_tot));
  // The angles still lock (what the figure says): at θy = 90°, Rz(c) Ry(90°) Rx(a) = Rz(c − a) Ry(90°),
  // so adding the same to θx and θz changes nothing.
  for (double d : {-40.0, 10.0, 75.0}) CHECK(same(turn({0, 0, 1}, 45 + d) * q2 * turn({1, 0, 0}, 30 + d), q_tot));
  // And the turn to q_tot has none: one slerp, at an even speed.
  CHECK(stated(s, "{metric:cube:speed_ratio:.4}") == Approx(1).margin(1e-3));
}

TEST_CASE("figures: the routes' angles come from the cities' coordinates", "[figures][routes]") {
  const Scene s = load_scene(kTutorial / "intro2-flight-routes.toml");
  // Tokyo 35.7° N 139.7° E, San Francisco 37.8° N 122.4° W, as the scene's lat-long keys say.
  const auto on_globe = [](double lat, double lon) {
    return Vec3d{std::cos(radians(lat)) * std::cos(radians(lon)), std::cos(radians(lat)) * std::sin(radians(lon)), std::sin(radians(lat))};
  };
  const double great = degrees(std::acos(dot(on_globe(35.7, 139.7), on_globe(37.8, -122.4))));
  CHECK(great == Approx(74.37).margin(0.02));
  const auto metric = [&](const std::string& obj, const std::string& name) {
    return std::stod(expand_placeholders("{metric:" + obj + ":" + name + ":.4}", s, 0));
  };
  CHECK(metric("slerp", "arc_length") == Approx(great).margin(0.02));
  CHECK(metric("long", "arc_length") == Approx(360 - great).margin(0.02));
  CHECK(metric("euler", "arc_length") > great + 1);  // straight on the map is longer on the globe
  // The map beside the globe: the Euler route's latitude and longitude move evenly with t (a
  // straight line there), the great circle's latitude rises above both cities' (it bows north).
  const auto lat_lon = [&](const std::string& obj, Vec3d point, double t) {
    const Vec3d w = rotate(world_orientation(s, object(s, obj), t), point);
    return std::pair{degrees(std::asin(w.y / length(w))), degrees(std::atan2(w.x, w.z)) + (w.x < 0 ? 360.0 : 0.0)};
  };
  for (double t : {0.25, 0.5, 0.75}) {
    const auto [lat, lon] = lat_lon("euler", {0, 0, 1}, t);
    CHECK(lat == Approx(35.7 + t * (37.8 - 35.7)).margin(1e-6));
    CHECK(lon == Approx(139.7 + t * (237.6 - 139.7)).margin(1e-6));
  }
  CHECK(lat_lon("slerp", {0.53155, 0.59054, -0.62678}, 0.5).first > 45);
}

TEST_CASE("figures: the double cover's 100° and 260°, and which of ±q2 each way ends at", "[figures]") {
  const Scene cover = load_scene(kTutorial / "extra-double-cover.toml");
  const double short_way = std::stod(expand_placeholders("{metric:short:arc_length:.4}", cover, 0));
  const double long_way = std::stod(expand_placeholders("{metric:long:arc_length:.4}", cover, 0));
  CHECK(short_way == Approx(100).margin(0.01));
  CHECK(short_way + long_way == Approx(360).margin(0.01));  // the two arcs of one great circle
  // The keys as written have q1·q2 = cos 50° > 0: the short way ends at q2 itself, the long way
  // at −q2 (the rule the takeaway states, from the other side), and both are one rotation.
  const Key& k1 = cover.tracks.at(0).keys.front();
  const Key& k2 = cover.tracks.at(0).keys.back();
  CHECK(dot(k1.rotation, k2.rotation) == Approx(std::cos(radians(50.0))).margin(1e-12));
  const Quatd end_short = world_orientation(cover, object(cover, "short"), 1), end_long = world_orientation(cover, object(cover, "long"), 1);
  CHECK(dot(end_short, k2.rotation) == Approx(1).margin(1e-9));
  CHECK(dot(end_long, k2.rotation) == Approx(-1).margin(1e-9));
  CHECK(angle_between(end_short, end_long) == Approx(0).margin(1e-9));  // q2 and −q2: the same rotation
  // The panels say q1·q2 = +0.643 and q1·(−q2) = −0.643: cos 50° from the keys, with its sign.
  char expected[16];
  std::snprintf(expected, sizeof expected, "%.3f", std::cos(radians(50.0)));
  CHECK(expand_placeholders("{ends_dot:short}", cover, 0) == "+" + std::string(expected));
  CHECK(expand_placeholders("{ends_dot:long}", cover, 0) == "\u2212" + std::string(expected));
}

TEST_CASE("figures: 02's Euler angles wrap nowhere, yet travel ×4.3 the arc slerp takes", "[figures]") {
  const Scene s = load_scene(kTutorial / "intro3-euler-vs-slerp.toml");
  // Intrinsic ZYX (a, b, c) built by hand: first about Z by a, then the turned Y by b, then X by c.
  const auto zyx = [](double a, double b, double c) {
    const auto turn = [](Vec3d axis, double deg) { return Quatd::from_axis_angle(axis, radians(deg)); };
    return turn({0, 0, 1}, a) * turn({0, 1, 0}, b) * turn({1, 0, 0}, c);
  };
  const Quatd q1 = zyx(-80, -60, -80), q2 = zyx(80, -60, 80);
  double path = 0;
  for (int i = 0; i < 2000; ++i) {
    const double u = i / 2000.0, v = (i + 1) / 2000.0;
    path += degrees(angle_between(zyx(-80 + 160 * u, -60, -80 + 160 * u), zyx(-80 + 160 * v, -60, -80 + 160 * v)));
  }
  const double arc = degrees(angle_between(q1, q2));
  CHECK(arc == Approx(71.9).margin(0.05));
  CHECK(path == Approx(309.1).margin(0.1));
  CHECK(std::stod(expand_placeholders("{metric:euler-body:arc_length:.4}", s, 0)) == Approx(path).margin(0.2));
  CHECK(std::stod(expand_placeholders("{metric:slerp-body:geodesic:.4}", s, 0)) == Approx(arc).margin(0.01));
  CHECK(std::stod(expand_placeholders("{metric:euler-body:length_ratio:.4}", s, 0)) == Approx(path / arc).margin(0.01));
  // The slerp panel says slerp ends at −q₁, the nearer of ±q₁: the keys' dot product is negative,
  // and the slerp body's end is −q₁ itself.
  CHECK(dot(q1, q2) < 0);
  const int body = object(s, "slerp-body");  // its world orientation: the track's times its own
  CHECK(dot(world_orientation(s, body, 1), q2 * conjugate(q1) * world_orientation(s, body, 0)) == Approx(-1).margin(1e-9));
  // No angle wraps round: every key angle within ±90°, each change under 180°.
  for (const Key& k : s.tracks.at(0).keys) {
    REQUIRE(k.euler);
    for (double a : {k.euler->x, k.euler->y, k.euler->z}) CHECK(std::abs(degrees(a)) <= 90);
  }
}

TEST_CASE("figures: the remarks — pure quaternions multiply as −dot + cross — Tokyo to the North Pole is 54° or 306°", "[figures]") {
  // (0, a)(0, b) = (−a·b, a × b), against kaiten's Hamilton product, for random a and b.
  test::Rng rng;
  for (int i = 0; i < 100; ++i) {
    const Vec3d a = rng.unit_vector() * rng.uniform(0.1, 3), b = rng.unit_vector() * rng.uniform(0.1, 3);
    const Quatd p = Quatd::pure(a) * Quatd::pure(b);
    CHECK(p.w == Approx(-dot(a, b)).margin(1e-12));
    CHECK(length(vector_part(p) - cross(a, b)) < 1e-12);
  }
  const Quatd i = Quatd::pure({1, 0, 0}), j = Quatd::pure({0, 1, 0}), k = Quatd::pure({0, 0, 1});
  CHECK(i * j == k);
  CHECK(j * i == -k);
  CHECK(i * i == Quatd{-1, 0, 0, 0});
  // The globe: Tokyo as in figure 03, the North Pole +Y.
  const Scene s = load_scene(kTutorial / "extra-remarks.toml");
  const Vec3d tokyo{0.53155, 0.59054, -0.62678}, north{0, 1, 0};
  const double apart = degrees(std::acos(dot(normalize(tokyo), north)));
  CHECK(apart == Approx(54.30).margin(0.005));  // Tokyo is drawn 1.2 % above the surface: its direction counts
  CHECK(std::stod(expand_placeholders("{metric:north:arc_length:.4}", s, 0)) == Approx(apart).margin(0.05));
  CHECK(std::stod(expand_placeholders("{metric:south:arc_length:.4}", s, 0)) == Approx(360 - apart).margin(0.05));
  // Both routes end at the pole, one each way round.
  const Vec3d end_north = rotate(world_orientation(s, object(s, "north"), 1), tokyo);
  const Vec3d end_south = rotate(world_orientation(s, object(s, "south"), 1), tokyo);
  CHECK(length(normalize(end_north) - north) < 1e-4);
  CHECK(length(normalize(end_south) - north) < 1e-4);
  const Vec3d half_south = rotate(world_orientation(s, object(s, "south"), 0.5), tokyo);
  CHECK(half_south.y < -0.5);  // the long way passes the southern hemisphere
}

TEST_CASE("figures: Fig 10's θ and θ/2 — p turns by θ while the angle inside q is half of it", "[figures]") {
  const Scene s = load_scene(kTutorial / "fig10-q-p-q-inverse.toml");
  const int cube = object(s, "cube-q"), minus = object(s, "cube-minus-q");
  for (int i = 0; i <= 20; ++i) {
    const double t = i / 20.0;
    CAPTURE(t);
    const Quatd q = world_orientation(s, cube, t);
    const double theta = 2 * std::acos(std::clamp(q.w, -1.0, 1.0));  // q = (cos θ/2, sin θ/2 n): θ from w, 0 to 360°
    CHECK(degrees(theta) == Approx(360 * t).margin(1e-6));
    CHECK(angle_between(q, world_orientation(s, minus, t)) == Approx(0).margin(1e-9));  // −q: the same rotation
  }
}

namespace {

// The article's Fig 5e, written out independently of math/quat.h: (w, x, y, z) scalar first.
Quatd hamilton_5e(const Quatd& a, const Quatd& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + b.w * a.x + a.y * b.z - a.z * b.y,
          a.w * b.y + b.w * a.y + a.z * b.x - a.x * b.z, a.w * b.z + b.w * a.z + a.x * b.y - a.y * b.x};
}

// The worked example that starts with `start` (a text holding a {calc:...}), expanded.
std::string text_starting(const Scene& s, const std::string& start) {
  for (const Overlay& o : s.overlays)
    if (o.text.rfind(start, 0) == 0 && o.text.find("{calc:") != std::string::npos) return expand_placeholders(o.text, s, 0);
  FAIL("no text starts with " << start);
  return {};
}

// "−60 + 12i + 30j + 24k" (a figure's typeset quaternion) back to numbers.
Quatd read_quaternion(std::string text) {
  for (std::size_t at; (at = text.find("\u2212")) != std::string::npos;) text.replace(at, 3, "-");
  Quatd q{0, 0, 0, 0};
  std::string term;
  double sign = 1;
  const auto flush = [&] {
    if (term.empty()) return;
    const char unit = term.back();
    const bool named = unit == 'i' || unit == 'j' || unit == 'k';
    const std::string number = named ? term.substr(0, term.size() - 1) : term;
    const double v = sign * (number.empty() ? 1.0 : std::stod(number));
    (unit == 'i' ? q.x : unit == 'j' ? q.y : unit == 'k' ? q.z : q.w) = v;
    term.clear();
  };
  for (char c : text) {
    if (c == ' ') continue;
    if (c == '+' || c == '-') {
      flush();
      sign = c == '-' ? -1 : 1;
      continue;
    }
    term += c;
  }
  flush();
  return q;
}

}  // namespace

TEST_CASE("figures: Figs 5-7's worked values agree with the article's own formulas", "[figures][fig5]") {
  const Scene s = load_scene(kTutorial / "fig05-07-arithmetic.toml");
  const Quatd q1{1, 2, 3, 4}, q2{5, 6, 7, 8};
  const auto value = [&](const std::string& start) {  // the value after "= ", up to a "≠" that compares it
    const std::string text = text_starting(s, start), after = text.substr(text.find("= ") + 2);
    return read_quaternion(after.substr(0, after.find("\u2260")));
  };
  CHECK(value("q_{1} + q_{2} =") == Quatd{6, 8, 10, 12});
  CHECK(value("q_{1} − q_{2} =") == Quatd{-4, -4, -4, -4});
  CHECK(value("2q_{1} =") == Quatd{2, 4, 6, 8});
  CHECK(value("q_{1}q_{2} =") == hamilton_5e(q1, q2));
  CHECK(value("q_{2}q_{1} =") == hamilton_5e(q2, q1));
  CHECK(hamilton_5e(q1, q2) != hamilton_5e(q2, q1));
  // Fig 6b's vector form of the pure parts: (0, v1)(0, v2) = (−v1·v2, v1 × v2).
  const Vec3d v1{2, 3, 4}, v2{6, 7, 8}, c = cross(v1, v2);
  CHECK(value("(0, \\vec{v}_{1})(0, \\vec{v}_{2}) =") == Quatd{-dot(v1, v2), c.x, c.y, c.z});
  CHECK(text_starting(s, "|q_{1}| =") == "|q_{1}| = " + std::string("5.477"));  // √30
  CHECK(std::sqrt(30.0) == Approx(5.4772).margin(1e-4));
  const Quatd unit = value("q_{1} / |q_{1}| =");
  CHECK(std::sqrt(unit.w * unit.w + unit.x * unit.x + unit.y * unit.y + unit.z * unit.z) == Approx(1).margin(2e-3));  // 3 decimals
  CHECK(value("q̄_{1} =") == Quatd{1, -2, -3, -4});
  CHECK(value("q_{1}q̄_{1} =") == Quatd{30, 0, 0, 0});  // Fig 7d: |q|² = 1 + 4 + 9 + 16
  const Quatd inverse = value("q_{1}^{−1} =");
  const Quatd one = hamilton_5e(q1, inverse);  // Fig 7e: q q⁻¹ = 1, to the 3 decimals shown
  CHECK(one.w == Approx(1).margin(5e-3));
  CHECK(std::abs(one.x) + std::abs(one.y) + std::abs(one.z) < 5e-3);
}

TEST_CASE("figures: Fig 10c-e's φ is half the turn r′ = q r q̄ makes, both drawn from the scene", "[figures][fig10]") {
  const Scene s = load_scene(kTutorial / "fig10c-e-angle-doubles.toml");
  const int q = object(s, "q");
  for (int frame = 0; frame < s.frames; frame += 6) {
    const double t = s.time(frame);
    CAPTURE(t);
    const Quatd r = world_orientation(s, q, t);
    // r′ = q r q̄ for r = i, by Fig 5e twice: its angle from i is the turn drawn.
    const Quatd turned = hamilton_5e(hamilton_5e(r, {0, 1, 0, 0}), conjugate(r));
    const double two_phi = std::atan2(turned.y, turned.x);
    // q's own (w, z): the φ the figure draws (quaternion = "wz") and states.
    const double phi = std::atan2(r.z, r.w);
    CHECK(two_phi == Approx(2 * phi).margin(1e-9));
    CHECK(std::stod(expand_placeholders("{phi:q:.4}", s, frame)) == Approx(degrees(phi)).margin(1e-3));
    CHECK(std::stod(expand_placeholders("{angle:q:.4}", s, frame)) == Approx(degrees(two_phi)).margin(1e-3));
  }
  CHECK(expand_placeholders("{phi:q:.0}", s, s.figure.poster_frame(s.frames)) == "40\\circ");  // the still: φ = 40°, 2φ = 80°
}

TEST_CASE("figures: Fig 11a-c's matrices, as drawn, multiply as quaternions do", "[figures][fig11]") {
  const Scene s = load_scene(kTutorial / "fig11a-c-product-matrices.toml");
  // The 16 cells of each panel's matrix, read off the figure: labels of one letter (w, x, y, z,
  // with a minus or not) of the matrix's quaternion (subscript 1 in L(q1), 2 in R(q2)), row
  // by row from the top.
  const auto cells = [&](int panel, const std::string& subscript) {
    std::vector<const Overlay*> m;
    for (const Overlay& o : s.overlays) {
      const std::string bare = o.text.size() > subscript.size() ? o.text.substr(0, o.text.size() - subscript.size()) : "";
      if (o.panel == panel && o.kind == OverlayKind::Label && o.text.ends_with(subscript) &&
          (bare.size() == 1 || (bare.size() == 4 && bare.rfind("\u2212", 0) == 0)))
        m.push_back(&o);
    }
    std::sort(m.begin(), m.end(), [](const Overlay* a, const Overlay* b) {
      return a->point.y != b->point.y ? a->point.y > b->point.y : a->point.x < b->point.x;
    });
    return m;
  };
  const auto entry = [](const std::string& text, const Quatd& q) {
    const bool minus = text.rfind("\u2212", 0) == 0;
    const char c = text[minus ? 3 : 0];
    const double v = c == 'w' ? q.w : c == 'x' ? q.x : c == 'y' ? q.y : q.z;
    return minus ? -v : v;
  };
  // The article's layout: (x, y, z, w).
  const auto xyzw = [](const Quatd& q) { return std::array<double, 4>{q.x, q.y, q.z, q.w}; };
  const auto times = [&](const std::vector<const Overlay*>& m, const Quatd& of, const Quatd& by) {
    REQUIRE(m.size() == 16);
    const auto v = xyzw(by);
    std::array<double, 4> r{};
    for (std::size_t row = 0; row < 4; ++row)
      for (std::size_t col = 0; col < 4; ++col) r[row] += entry(m[row * 4 + col]->text, of) * v[col];
    return Quatd{r[3], r[0], r[1], r[2]};
  };
  const auto left = cells(0, "_{1}"), right = cells(1, "_{2}");
  for (const auto& [a, b] : {std::pair<Quatd, Quatd>{{1, 2, 3, 4}, {5, 6, 7, 8}}, {{0.3, -0.5, 0.7, 0.2}, {-1.1, 0.4, 0.9, -0.6}}}) {
    CAPTURE(a, b);
    const Quatd product = hamilton_5e(a, b);
    const Quatd l = times(left, a, b), r = times(right, b, a);  // L(q1) q2 and R(q2) q1
    CHECK(length(Vec3d{l.x, l.y, l.z} - Vec3d{product.x, product.y, product.z}) + std::abs(l.w - product.w) < 1e-12);
    CHECK(length(Vec3d{r.x, r.y, r.z} - Vec3d{product.x, product.y, product.z}) + std::abs(r.w - product.w) < 1e-12);
  }
  CHECK(read_quaternion(text_starting(s, "L(q_{1}) q_{2} =").substr(std::string("L(q_{1}) q_{2} = ").size())) == hamilton_5e({1, 2, 3, 4}, {5, 6, 7, 8}));
}

TEST_CASE("figures: 01's fans — level, the swing turns the wind, tilted 90° the wind stays up: swing and spin about one axis", "[figures][fan]") {
  const Scene s = load_scene(kTutorial / "intro1-fan-gimbal-lock.toml");
  // The still's two moments for both fans: its ghost's (①) and its own (②).
  std::vector<double> moments;
  for (const Overlay& ov : s.overlays)
    if (ov.kind == OverlayKind::Ghost && ov.still.only && ov.object == object(s, "swing-level")) moments.push_back(ov.when);
  REQUIRE(moments.size() == 1);
  moments.push_back(s.figure.poster);
  const Vec3d up{0, 1, 0}, blades{0, 0, 1};  // the swing's axis (the stand), the blades' own (the wind)
  const auto axis_of = [&](const std::string& name, double t) { return rotate(world_orientation(s, object(s, name), t), blades); };
  const auto apart = [](Vec3d a, Vec3d b) { return degrees(std::acos(std::clamp(dot(a, b), -1.0, 1.0))); };
  // Level: the wind stays horizontal and swings 70° across, right at ① and left at ②.
  for (double t : moments) CHECK(std::abs(dot(axis_of("hub-level", t), up)) < 1e-9);
  CHECK(apart(axis_of("hub-level", moments[0]), axis_of("hub-level", moments[1])) == Approx(70).margin(1e-6));
  CHECK(axis_of("hub-level", moments[0]).x > 0.5);
  CHECK(axis_of("hub-level", moments[1]).x < -0.5);
  // Tilted: the same swing (its pointer turns the 70°), yet the wind is straight up at both,
  // and from the tilt's end on the blades spin about the swing's own axis.
  CHECK(apart(axis_of("swing-tilted", moments[0]), axis_of("swing-tilted", moments[1])) == Approx(70).margin(1e-6));
  for (double t : moments) CHECK(dot(axis_of("hub-tilted", t), up) == Approx(1).margin(1e-9));
  const auto tilt_track = std::find_if(s.tracks.begin(), s.tracks.end(), [](const Track& k) { return k.name == "tilt"; });
  REQUIRE(tilt_track != s.tracks.end());
  const double tilted = tilt_track->keys.at(1).t;  // the tilt's end
  CHECK(tilted < moments[0]);
  for (int i = 0; i <= 100; ++i) CHECK(dot(axis_of("hub-tilted", tilted + (1 - tilted) * i * 0.01), up) == Approx(1).margin(1e-9));
  // The text's tilt, −90° about X (right-handed), is the article's 90° up: +Z to +Y, not to −Y.
  const Quatd tilt = Quatd::from_axis_angle({1, 0, 0}, radians(-90.0));
  CHECK(std::abs(dot(world_orientation(s, object(s, "tilt-tilted"), 1), world_orientation(s, object(s, "swing-tilted"), 1) * tilt)) == Approx(1).margin(1e-12));
  CHECK(expand_placeholders("{euler:hub-tilted:intrinsic-YXZ:.0}", s, 70).find("\xe2\x88\x92" "90\\circ") != std::string::npos);
  // The gimbal is the tilted fan's, at every frame: its rings turn by that fan's angles.
  for (int i = 0; i <= 100; ++i)
    CHECK(std::abs(dot(world_orientation(s, object(s, "g-hub"), i * 0.01), world_orientation(s, object(s, "hub-tilted"), i * 0.01))) == Approx(1).margin(1e-12));
}
