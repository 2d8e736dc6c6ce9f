#include "test_support.h"

using namespace kaiten;

TEST_CASE("metrics: slerp is the geodesic at constant speed", "[math][metrics]") {
  const Quatd a = Quatd::from_axis_angle({1, 0, 0}, 0.2), b = Quatd::from_axis_angle({0, 1, 1}, 2.0);
  std::vector<Quatd> path;
  for (int i = 0; i <= 100; ++i) path.push_back(slerp(a, b, i / 100.0));
  const auto m = path_metrics<double>(path);
  CHECK(m.arc_length == Approx(angle_between(a, b)).epsilon(1e-12));
  CHECK(m.length_ratio == Approx(1).epsilon(1e-12));
  CHECK(m.speed_ratio == Approx(1).epsilon(1e-9));
  CHECK(m.speed_cv <= 1e-9);
  CHECK(m.max_deviation <= 1e-14);
}

TEST_CASE("metrics: Euler-angle interpolation deviates from slerp and varies in speed", "[math][metrics][euler]") {
  const auto c = *EulerConvention::parse("intrinsic-ZYX");
  const Vec3d e0{0, radians(80.0), 0}, e1{radians(90.0), radians(-20.0), radians(45.0)};
  std::vector<Quatd> path;
  for (int i = 0; i <= 200; ++i) path.push_back(from_euler(lerp_euler(e0, e1, i / 200.0), c));
  const auto m = path_metrics<double>(path);
  CHECK(m.length_ratio > 1.01);
  CHECK(m.speed_ratio > 1.2);
  CHECK(m.speed_cv > 0.05);
  CHECK(degrees(m.max_deviation) > 1.0);
  CHECK(m.max_deviation_t > 0);
  CHECK(m.max_deviation_t < 1);
}

TEST_CASE("metrics: angular velocity of a constant rotation", "[math][metrics]") {
  const Vec3d axis = normalize(Vec3d{1, -2, 2});
  const double rate = 1.5;  // rad per unit time
  const Quatd q0 = Quatd::from_axis_angle({0, 1, 0}, 0.4);
  const double dt = 0.01;
  const Quatd q1 = Quatd::from_axis_angle(axis, rate * dt) * q0;  // world-frame spin
  const Vec3d w = angular_velocity(q0, q1, dt);
  CHECK(test::max_abs_difference_v(w, axis * rate) <= 1e-12);
  CHECK(length(angular_velocity(q0, -q1, dt)) == Approx(rate));  // sign of q does not matter
}

TEST_CASE("metrics: gimbal measure distance, sensitivity and what is lost", "[math][metrics][gimbal]") {
  const auto zyx = *EulerConvention::parse("intrinsic-ZYX");
  const auto g0 = gimbal_measure(Vec3d{0.3, 0, 0.1}, zyx);
  CHECK(g0.distance == Approx(pi<double> / 2));
  CHECK(g0.sensitivity == Approx(1));
  const auto g1 = gimbal_measure(Vec3d{0.3, radians(89.0), 0.1}, zyx);
  CHECK(degrees(g1.distance) == Approx(1.0));
  CHECK(g1.sensitivity == Approx(1 / std::sin(radians(1.0))));
  const auto g2 = gimbal_measure(Vec3d{0.3, radians(90.0), 0.1}, zyx);
  CHECK(g2.distance == Approx(0).margin(1e-15));
  CHECK(g2.sensitivity > 1e14);
  const auto zxz = *EulerConvention::parse("intrinsic-ZXZ");
  CHECK(gimbal_measure(Vec3d{0, radians(5.0), 0}, zxz).at_lock == GimbalLock::Sum);
  CHECK(gimbal_measure(Vec3d{0, radians(175.0), 0}, zxz).at_lock == GimbalLock::Difference);
  CHECK(degrees(gimbal_measure(Vec3d{0, radians(175.0), 0}, zxz).distance) == Approx(5.0));
}

TEST_CASE("metrics: swing-twist recomposes and separates the axis", "[math][metrics]") {
  test::Rng rng;
  for (int i = 0; i < 1000; ++i) {
    CAPTURE(i);
    const Quatd q = rng.rotation();
    const Vec3d axis = rng.unit_vector();
    const auto [swing, twist] = swing_twist(q, axis);
    CHECK(angle_between(swing * twist, q) <= 1e-13);
    CHECK(length(cross(vector_part(twist), axis)) <= 1e-13);  // twist turns about the axis
    CHECK(std::abs(dot(vector_part(swing), axis)) <= 1e-13);  // swing about a perpendicular
  }
  // A pure twist has no swing; a half turn about a perpendicular has no twist.
  const auto pure = swing_twist(Quatd::from_axis_angle({0, 0, 1}, 1.0), Vec3d{0, 0, 1});
  CHECK(angle_between(pure.swing, Quatd{}) <= 1e-15);
  const auto flip = swing_twist(Quatd::from_axis_angle({1, 0, 0}, pi<double>), Vec3d{0, 0, 1});
  CHECK(flip.twist == Quatd{});
}
