#include "test_support.h"

using namespace kaiten;

TEST_CASE("vec: dot, cross and length", "[math][vec]") {
  const Vec3d a{1, 2, 3}, b{-2, 0.5, 4};
  CHECK(dot(a, b) == 1 * -2 + 2 * 0.5 + 3 * 4);
  CHECK(cross(Vec3d{1, 0, 0}, Vec3d{0, 1, 0}) == Vec3d{0, 0, 1});  // right-handed
  CHECK(cross(Vec3d{0, 1, 0}, Vec3d{0, 0, 1}) == Vec3d{1, 0, 0});
  CHECK(dot(cross(a, b), a) == Approx(0).margin(1e-15));
  CHECK(length(Vec3d{3, 4, 12}) == 13);
  CHECK(cross(Vec2d{1, 0}, Vec2d{0, 1}) == 1);
}

TEST_CASE("vec: normalize keeps zero at zero", "[math][vec]") {
  CHECK(normalize(Vec3f{}) == Vec3f{});
  CHECK(length(normalize(Vec3f{1e-20f, 0, 0})) == Approx(1.0f));
  CHECK(length(normalize(Vec3d{1e300, 1e300, 0})) == Approx(1.0));
}

TEST_CASE("vec: angle_between is accurate near 0 and pi", "[math][vec]") {
  for (double angle : {1e-9, 1e-6, 0.3, pi<double> / 2, pi<double> - 1e-7, pi<double>}) {
    CAPTURE(angle);
    const Vec3d a{1, 0, 0}, b{std::cos(angle), std::sin(angle), 0};
    CHECK(angle_between(a, b) == Approx(angle).epsilon(1e-9));
  }
  // acos(dot) would give 0 here: the dot product rounds to exactly 1.
  const double tiny = 1e-9;
  CHECK(angle_between(Vec3f{1, 0, 0}, Vec3f{1, float(tiny), 0}) == Approx(tiny).epsilon(1e-6));
}

TEST_CASE("vec: any_perpendicular is perpendicular and unit", "[math][vec]") {
  test::Rng rng;
  for (int i = 0; i < 1000; ++i) {
    const Vec3d v = rng.unit_vector() * rng.uniform(1e-3, 1e3);
    const Vec3d p = any_perpendicular(v);
    CAPTURE(i);
    CHECK(std::abs(dot(p, v)) <= 1e-12 * length(v));
    CHECK(length(p) == Approx(1).epsilon(1e-14));
  }
  for (const Vec3d& axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}, Vec3d{0, 0, -1}})
    CHECK(dot(any_perpendicular(axis), axis) == 0);
}

TEST_CASE("scalar: wrap_angle and sinc", "[math][scalar]") {
  CHECK(wrap_angle(3 * pi<double>) == Approx(pi<double>));
  CHECK(wrap_angle(-pi<double>) == Approx(pi<double>));
  CHECK(wrap_angle(0.25) == 0.25);
  CHECK(sinc(0.0) == 1.0);
  for (double x : {1e-8, 1e-4, 0.009999, 0.01, 0.5, 3.0}) {
    CAPTURE(x);
    CHECK(sinc(x) == Approx(std::sin(x) / x).epsilon(1e-15));
  }
  CHECK(radians(180.0) == pi<double>);
  CHECK(degrees(pi<double> / 2) == 90.0);
}
