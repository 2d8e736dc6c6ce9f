#include <set>

#include "test_support.h"

using namespace kaiten;

namespace {
// The angle of the rotation between the input and the rotation rebuilt from its Euler
// angles, with the rebuild done in double so that only extraction error is measured.
template <class T> double round_trip_error(const Quat<T>& q, const EulerConvention& c) {
  const auto e = to_euler(q, c);
  const Vec3d a{double(e.angles.x), double(e.angles.y), double(e.angles.z)};
  return angle_between(from_euler(a, c), static_cast<Quatd>(normalize(q)));
}

// A middle angle near or at lock for the convention.
double lock_angle(const EulerConvention& c, int which) {
  if (c.proper()) return which ? pi<double> : 0.0;
  return which ? pi<double> / 2 : -pi<double> / 2;
}
}  // namespace

TEST_CASE("euler: 24 conventions, named and parsed", "[math][euler]") {
  const auto all = EulerConvention::all();
  std::set<std::string> names;
  for (const auto& c : all) {
    names.insert(c.name());
    REQUIRE(EulerConvention::parse(c.name()) == c);
  }
  CHECK(names.size() == 24);
  CHECK(EulerConvention::parse("intrinsic-zyx")->name() == "intrinsic-ZYX");
  CHECK_FALSE(EulerConvention::parse("XYZ"));            // no hidden default frame
  CHECK_FALSE(EulerConvention::parse("intrinsic-XXY"));  // an axis twice in a row
  CHECK_FALSE(EulerConvention::parse("intrinsic-XYW"));
  CHECK_FALSE(EulerConvention::parse("extrinsic-XY"));
  CHECK(EulerConvention::parse("intrinsic-ZXZ")->proper());
  CHECK_FALSE(EulerConvention::parse("intrinsic-ZYX")->proper());
}

TEST_CASE("euler: from_euler matches the product of elementary matrices", "[math][euler]") {
  test::Rng rng;
  for (const auto& c : EulerConvention::all()) {
    for (int i = 0; i < 100; ++i) {
      CAPTURE(c.name(), i);
      const Vec3d a{rng.uniform(-pi<double>, pi<double>), rng.uniform(-pi<double>, pi<double>), rng.uniform(-pi<double>, pi<double>)};
      CHECK(max_abs_difference(to_mat3(from_euler(a, c)), euler_matrix(a, c)) <= 1e-14);
    }
  }
}

TEST_CASE("euler: intrinsic ABC is extrinsic CBA with the angles reversed", "[math][euler]") {
  const Vec3d a{0.3, -0.8, 1.9};
  for (const auto& c : EulerConvention::all()) {
    if (c.frame != EulerFrame::Intrinsic) continue;
    CAPTURE(c.name());
    const EulerConvention e{EulerFrame::Extrinsic, {c.axes[2], c.axes[1], c.axes[0]}};
    CHECK(test::max_abs_difference(from_euler(a, c), from_euler(Vec3d{a.z, a.y, a.x}, e)) <= 1e-15);
  }
  // Intrinsic ZYX (yaw, pitch, roll): the familiar aerospace order.
  const auto zyx = *EulerConvention::parse("intrinsic-ZYX");
  const Quatd q = from_euler(Vec3d{radians(90.0), 0, 0}, zyx);
  CHECK(test::max_abs_difference_v(rotate(q, Vec3d{1, 0, 0}), Vec3d{0, 1, 0}) <= 1e-15);
}

TEST_CASE("euler: round trip in double for all 24 conventions", "[math][euler][accuracy]") {
  test::Rng rng;
  double worst = 0;
  for (const auto& c : EulerConvention::all()) {
    for (int i = 0; i < 2000; ++i) {
      const Quatd q = rng.rotation();
      worst = std::max(worst, round_trip_error(q, c));
      const auto e = to_euler(q, c);
      // Angles in their documented ranges.
      CAPTURE(c.name(), i);
      REQUIRE(e.angles.x > -pi<double> - 1e-15);
      REQUIRE(e.angles.x <= pi<double> + 1e-15);
      if (c.proper()) {
        REQUIRE(e.angles.y >= 0);
        REQUIRE(e.angles.y <= pi<double>);
      } else {
        REQUIRE(std::abs(e.angles.y) <= pi<double> / 2 + 1e-15);
      }
    }
  }
  INFO("worst double round-trip error (rad): " << worst);
  CHECK(worst <= 1e-14);
}

TEST_CASE("euler: round trip in float <= 1e-6 rad, up to 1e-4 degrees from lock", "[math][euler][accuracy]") {
  test::Rng rng;
  double worst_random = 0, worst_near_lock = 0;
  for (const auto& c : EulerConvention::all()) {
    for (int i = 0; i < 2000; ++i) {
      worst_random = std::max(worst_random, round_trip_error(static_cast<Quatf>(rng.rotation()), c));
      // Middle angle within 1e-4 degrees of each lock, outer angles random.
      const double off = radians(rng.uniform(-1e-4, 1e-4));
      const Vec3d a{rng.uniform(-pi<double>, pi<double>), lock_angle(c, i % 2) + off, rng.uniform(-pi<double>, pi<double>)};
      const Quatf q = static_cast<Quatf>(from_euler(a, c));
      CAPTURE(c.name(), i, a);
      const double err = round_trip_error(q, c);
      worst_near_lock = std::max(worst_near_lock, err);
      REQUIRE(err <= 1e-6);
    }
  }
  INFO("worst float round trip: random " << worst_random << " rad, near lock " << worst_near_lock << " rad");
  CHECK(worst_random <= 1e-6);
  CHECK(worst_near_lock <= 1e-6);
}

TEST_CASE("euler: gimbal lock is reported, with what survives", "[math][euler][gimbal]") {
  test::Rng rng;
  for (const auto& c : EulerConvention::all()) {
    for (int which = 0; which < 2; ++which) {
      const double a1 = rng.uniform(-1, 1), a3 = rng.uniform(-1, 1);
      const Vec3d a{a1, lock_angle(c, which), a3};
      const auto e = to_euler(from_euler(a, c), c, 1e-9);
      CAPTURE(c.name(), which);
      REQUIRE(e.lock != GimbalLock::None);
      CHECK(e.lock == nearest_lock(a.y, c));
      CHECK(e.angles.z == 0);  // the third angle is set to 0 at lock
      CHECK(e.lock_distance <= 1e-9);
      const double survivor = e.lock == GimbalLock::Sum ? a1 + a3 : a1 - a3;
      CHECK(wrap_angle(e.angles.x - survivor) == Approx(0).margin(1e-12));
      CHECK(angle_between(from_euler(e.angles, c), from_euler(a, c)) <= 1e-12);
    }
  }
  // The article's fan: Y = swing, X = tilt, Z = blades, intrinsic Y then X then Z.
  // Tilted 90°, swinging and spinning the blades are the same motion.
  const auto fan = *EulerConvention::parse("intrinsic-YXZ");
  const Quatd tilted_swing = from_euler(Vec3d{radians(30.0), radians(90.0), 0}, fan);
  const Quatd tilted_spin = from_euler(Vec3d{0, radians(90.0), radians(30.0)}, fan);
  const Quatd tilted_other = from_euler(Vec3d{0, radians(90.0), radians(-30.0)}, fan);
  CHECK((angle_between(tilted_swing, tilted_spin) <= 1e-12 || angle_between(tilted_swing, tilted_other) <= 1e-12));
  const auto e = to_euler(tilted_swing, fan, 1e-9);
  CHECK(e.lock != GimbalLock::None);
}

TEST_CASE("euler: away from lock no lock is reported", "[math][euler][gimbal]") {
  const auto c = *EulerConvention::parse("intrinsic-ZYX");
  const auto e = to_euler(from_euler(Vec3d{0.5, radians(89.0), -0.25}, c), c);
  CHECK(e.lock == GimbalLock::None);
  CHECK(e.lock_distance == Approx(radians(1.0)).epsilon(1e-9));
  CHECK(e.angles.x == Approx(0.5));
  CHECK(e.angles.z == Approx(-0.25));
}

TEST_CASE("euler: extraction from a matrix", "[math][euler]") {
  test::Rng rng;
  for (const auto& c : EulerConvention::all()) {
    CAPTURE(c.name());
    const Quatd q = rng.rotation();
    const auto e = to_euler(to_mat3(q), c);
    CHECK(angle_between(from_euler(e.angles, c), q) <= 1e-13);
  }
}
