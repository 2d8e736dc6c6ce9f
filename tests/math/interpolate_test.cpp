#include "test_support.h"

using namespace kaiten;

namespace {
// slerp by another path: q1 (q1^-1 q2)^t (Shoemake), in double.
Quatd reference_slerp(const Quatd& q1, Quatd q2, double t) {
  if (dot(q1, q2) < 0) q2 = -q2;
  return q1 * pow(conjugate(q1) * q2, t);
}
}  // namespace

TEST_CASE("slerp: exact endpoints and the article's formula", "[math][slerp]") {
  const Quatd a = Quatd::from_axis_angle({1, 0, 0}, 0.3), b = Quatd::from_axis_angle({0, 1, 1}, 1.1);
  CHECK(slerp(a, b, 0.0) == normalize(a));
  CHECK(slerp(a, b, 1.0) == normalize(b));
  const Quatf af = static_cast<Quatf>(a), bf = static_cast<Quatf>(b);
  CHECK(slerp(af, bf, 0.0f) == normalize(af));
  CHECK(slerp(af, bf, 1.0f) == normalize(bf));
  // Fig. 13b literally, for a well-conditioned angle.
  const double theta = std::acos(dot(a, b)), t = 0.3;
  const Quatd fig13 = std::sin((1 - t) * theta) / std::sin(theta) * a + std::sin(t * theta) / std::sin(theta) * b;
  CHECK(test::max_abs_difference(slerp(a, b, t), fig13) <= 1e-15 * 4);
}

TEST_CASE("slerp: float rotation error <= 5e-7 rad over the whole angle range", "[math][slerp][accuracy]") {
  test::Rng rng;
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    // Rotation angles between the keys from 0 to 180°, with many tiny ones.
    const double angle = i % 4 == 0 ? std::pow(10.0, rng.uniform(-9, -1)) : rng.uniform(0, pi<double>);
    const Quatf q1 = static_cast<Quatf>(rng.rotation());
    const Quatf q2 = static_cast<Quatf>(Quatd::from_axis_angle(rng.unit_vector(), angle) * static_cast<Quatd>(q1));
    const float t = float(rng.uniform(-0.5, 1.5));
    const Quatf got = slerp(q1, q2, t);
    const Quatd want = reference_slerp(normalize(static_cast<Quatd>(q1)), normalize(static_cast<Quatd>(q2)), double(t));
    const double err = test::rotation_error(got, want);
    CAPTURE(i, angle, t);
    REQUIRE(err <= 5e-7);
    worst = std::max(worst, err);
    REQUIRE(std::abs(double(norm(got)) - 1) <= 5e-7);
  }
  INFO("worst float slerp rotation error (rad): " << worst);
  CHECK(worst <= 5e-7);
}

TEST_CASE("slerp: constant angular speed along the great circle", "[math][slerp]") {
  const Quatd a = Quatd::from_axis_angle({0, 0, 1}, 0.0), b = Quatd::from_axis_angle({0, 0, 1}, 2.0);
  for (double t = 0; t <= 1.0; t += 0.125) {
    CAPTURE(t);
    CHECK(angle_between(a, slerp(a, b, t)) == Approx(2.0 * t).margin(1e-14));
  }
}

TEST_CASE("slerp: q with itself, and with -q", "[math][slerp][edge]") {
  const Quatd q = Quatd::from_axis_angle({1, 2, 3}, 0.9);
  for (double t : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    CAPTURE(t);
    CHECK(test::max_abs_difference(slerp(q, q, t), q) <= 1e-15);
    const Quatd s = slerp(q, -q, t);  // the same rotation: no motion at all
    CHECK(is_finite(s));
    CHECK(angle_between(s, q) <= 1e-15);
  }
  // The long way from q to -q is a full turn about some axis: finite, unit, and back home.
  const Quatd full = slerp(q, -q, 0.5, Arc::Longest);
  CHECK(is_finite(full));
  CHECK(norm(full) == Approx(1));
  CHECK(angle_between(slerp(q, -q, 1.0, Arc::Longest), q) <= 1e-15);
}

TEST_CASE("slerp: a dot product that rounds past -1", "[math][slerp][edge]") {
  // |(0.7071068, 0.7071068, 0, 0)|² rounds above 1 in float: acos(dot) would be NaN.
  const Quatf a{0.7071068f, 0.7071068f, 0, 0};
  const Quatf b = -a;
  CHECK(dot(a, b) < -1.0f);
  for (float t : {0.0f, 0.3f, 0.5f, 1.0f}) {
    CAPTURE(t);
    const Quatf s = slerp(a, b, t);
    CHECK(is_finite(s));
    CHECK(angle_between(s, a) <= 1e-6f);
  }
  CHECK(is_finite(slerp(a, a, 0.5f)));
}

TEST_CASE("slerp: shortest arc by default, the long way on request", "[math][slerp]") {
  const Vec3d n{0, 1, 0};
  const Quatd a = Quatd::from_axis_angle(n, 0.0), b = Quatd::from_axis_angle(n, radians(300.0));  // = -60°
  CHECK(degrees(angle_between(a, slerp(a, b, 0.5))) == Approx(30.0));
  const Quatd mid_long = slerp(a, b, 0.5, Arc::Longest);
  CHECK(degrees(angle_between(a, mid_long)) == Approx(150.0));
  // The long way passes through the 150° rotation about +Y.
  CHECK(angle_between(mid_long, Quatd::from_axis_angle(n, radians(150.0))) <= 1e-12);
}

TEST_CASE("slerp: extrapolation at t = 2 and t = -1", "[math][slerp]") {
  const Quatd a = Quatd::from_axis_angle({1, 0, 0}, 0.2), b = Quatd::from_axis_angle({1, 0, 0}, 0.5);
  CHECK(angle_between(slerp(a, b, 2.0), Quatd::from_axis_angle({1, 0, 0}, 0.8)) <= 1e-14);
  CHECK(angle_between(slerp(a, b, -1.0), Quatd::from_axis_angle({1, 0, 0}, -0.1)) <= 1e-14);
  const Quatd c = Quatd::from_axis_angle({1, 1, 0}, 2.5);
  CHECK(angle_between(slerp(a, c, 2.0), a * pow(conjugate(a) * c, 2.0)) <= 1e-13);
}

TEST_CASE("slerp: unit vectors on the circle of Fig. 13", "[math][slerp][article]") {
  const Vec2d p1{1, 0}, p2{0, 1};
  const Vec2d mid = slerp(p1, p2, 0.5);
  CHECK(mid.x == Approx(std::sqrt(0.5)));
  CHECK(mid.y == Approx(std::sqrt(0.5)));
  CHECK(slerp(p1, p2, 0.0) == p1);
  CHECK(slerp(p1, p2, 1.0) == p2);
  test::Rng rng;
  for (int i = 0; i < 2000; ++i) {
    CAPTURE(i);
    const Vec3d a = rng.unit_vector(), b = rng.unit_vector();
    const double t = rng.uniform(0, 1);
    const Vec3d s = slerp(a, b, t);
    CHECK(length(s) == Approx(1).epsilon(1e-14));
    CHECK(angle_between(a, s) == Approx(t * angle_between(a, b)).margin(1e-13));
  }
  // Near 0 no division by sin θ ≈ 0; at 180° (sin θ = 0) a deterministic circle.
  const Vec3d a{1, 0, 0};
  const Vec3d near = slerp(a, normalize(Vec3d{1, 1e-12, 0}), 0.5);
  CHECK(near.y == Approx(5e-13).epsilon(1e-6));
  const Vec3d half = slerp(a, -a, 0.5);
  CHECK(std::abs(dot(half, a)) <= 1e-15);
  CHECK(length(half) == Approx(1));
  const Vec3d nearly_opposite = slerp(a, normalize(Vec3d{-1, 1e-9, 0}), 0.5);
  CHECK(nearly_opposite.y == Approx(1).epsilon(1e-12));
}

TEST_CASE("nlerp: same path as slerp, normalized", "[math][slerp]") {
  const Quatd a = Quatd::from_axis_angle({0, 0, 1}, 0.0), b = Quatd::from_axis_angle({0, 0, 1}, 2.0);
  const Quatd m = nlerp(a, b, 0.5);
  CHECK(norm(m) == Approx(1));
  CHECK(angle_between(m, slerp(a, b, 0.5)) <= 1e-15);  // symmetric point agrees
  CHECK(angle_between(nlerp(a, b, 0.25), slerp(a, b, 0.25)) > 1e-3);  // but not the speed
  CHECK(angle_between(nlerp(a, -b, 0.5), m) <= 1e-15);  // shortest arc
}

TEST_CASE("euler lerp: (170°, 10°, 0) to (-170°, 10°, 0) travels 340° where slerp travels 20°", "[math][slerp][euler]") {
  const auto c = *EulerConvention::parse("intrinsic-ZYX");
  const Vec3d e0{radians(170.0), radians(10.0), 0}, e1{radians(-170.0), radians(10.0), 0};
  std::vector<Quatd> euler_path, slerp_path;
  const int n = 2001;
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1);
    euler_path.push_back(from_euler(lerp_euler(e0, e1, t), c));
    slerp_path.push_back(slerp(from_euler(e0, c), from_euler(e1, c), t));
  }
  const auto me = path_metrics<double>(euler_path), ms = path_metrics<double>(slerp_path);
  CHECK(degrees(ms.arc_length) == Approx(20.0).epsilon(1e-9));
  CHECK(degrees(me.arc_length) == Approx(340.0).epsilon(1e-6));
  CHECK(degrees(me.geodesic) == Approx(20.0).epsilon(1e-9));
  CHECK(me.length_ratio == Approx(17.0).epsilon(1e-6));
}

TEST_CASE("squad: passes through the keys and is C1 at them", "[math][squad]") {
  test::Rng rng;
  std::vector<Quatd> keys;
  for (int i = 0; i < 6; ++i) keys.push_back(rng.rotation());
  const Squad<double> spline(keys);
  REQUIRE(spline.segments() == 5);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    CAPTURE(i);
    CHECK(angle_between(spline(double(i)), keys[i]) <= 1e-12);
  }
  // Angular velocity just before and just after each interior key agrees (C1).
  const double h = 1e-5;
  for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
    CAPTURE(i);
    const double u = double(i);
    const Vec3d before = angular_velocity(spline(u - 2 * h), spline(u - h), h);
    const Vec3d after = angular_velocity(spline(u + h), spline(u + 2 * h), h);
    CHECK(length(before - after) <= 1e-3 * std::max(1.0, length(before)));
  }
  // Two keys: squad stays on the great circle between them.
  const std::array<Quatd, 2> two{keys[0], keys[1]};
  const Squad<double> line(two);
  for (double t : {0.2, 0.5, 0.9}) {
    const Quatd q = line(t);
    CHECK(angle_between(keys[0], q) + angle_between(q, keys[1]) == Approx(angle_between(keys[0], keys[1])).epsilon(1e-9));
  }
  CHECK(Squad<double>(std::span<const Quatd>{})(0.5) == Quatd{});
}

TEST_CASE("slerp: directions that are antipodes up to rounding stay on one great circle at even speed", "[math][slerp][edge]") {
  // (30°N, 40°E) and (30°S, 140°W) are antipodes on paper; in double they are 1e-16 off, so
  // p2 - (p1·p2) p1 is all rounding. The path must still turn evenly: 45° a quarter.
  const auto at = [](double lat, double lon) {
    const double a = radians(lat), b = radians(lon);
    return Vec3d{std::cos(a) * std::cos(b), std::cos(a) * std::sin(b), std::sin(a)};
  };
  for (const auto& [p1, p2] : {std::pair{at(30, 40), at(-30, -140)}, std::pair{at(20, 40), at(-20, -140)}}) {
    for (double t : {0.25, 0.5, 0.75}) {
      const Vec3d p = slerp(p1, p2, t);
      CHECK(length(p) == Approx(1).epsilon(1e-15));
      CHECK(degrees(angle_between(p1, p)) == Approx(180 * t).epsilon(1e-9));
    }
  }
}
