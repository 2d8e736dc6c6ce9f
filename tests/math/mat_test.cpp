#include "test_support.h"

using namespace kaiten;

namespace {
Mat4d random_matrix(test::Rng& rng) {
  Mat4d m;
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t r = 0; r < 4; ++r) m(r, c) = rng.uniform(-2, 2);
  return m;
}
}  // namespace

TEST_CASE("mat: storage is column-major and m(r, c) reads row r, column c", "[math][mat]") {
  const Mat3d m = Mat3d::from_rows({1, 2, 3}, {4, 5, 6}, {7, 8, 9});
  CHECK(m(0, 1) == 2);
  CHECK(m.cols[1] == Vec3d{2, 5, 8});
  CHECK(m * Vec3d{1, 0, 0} == Vec3d{1, 4, 7});  // M * v picks columns
  CHECK(transpose(m)(0, 1) == 4);
  CHECK(determinant(Mat3d::from_rows({2, 0, 0}, {0, 3, 0}, {0, 0, 4})) == 24);
}

TEST_CASE("mat: products compose right to left", "[math][mat]") {
  const Mat4d translate = Mat4d::translation({1, 2, 3});
  const Mat4d scale = Mat4d::scale({2, 2, 2});
  // First scale, then translate: translate * scale.
  CHECK(transform_point(translate * scale, Vec3d{1, 1, 1}) == Vec3d{3, 4, 5});
  CHECK(transform_point(scale * translate, Vec3d{1, 1, 1}) == Vec3d{4, 6, 8});
  CHECK(transform_vector(translate, Vec3d{1, 1, 1}) == Vec3d{1, 1, 1});  // directions ignore translation
}

TEST_CASE("mat: inverse and determinant of random matrices", "[math][mat]") {
  test::Rng rng;
  for (int i = 0; i < 500; ++i) {
    CAPTURE(i);
    const Mat4d m = random_matrix(rng);
    const auto inv = inverse(m);
    REQUIRE(inv);
    CHECK(max_abs_difference(m * *inv, Mat4d::identity()) <= 1e-9 * std::max(1.0, 1 / std::abs(determinant(m))));
    CHECK(determinant(m * *inv) == Approx(1).epsilon(1e-8));
    const Mat3d a = upper_left(m);
    if (const auto ia = inverse(a)) CHECK(max_abs_difference(a * *ia, Mat3d::identity()) <= 1e-8 / std::min(1.0, std::abs(determinant(a))));
    // det(AB) = det(A) det(B), det(A^T) = det(A)
    const Mat4d b = random_matrix(rng);
    CHECK(determinant(m * b) == Approx(determinant(m) * determinant(b)).epsilon(1e-9).margin(1e-12));
    CHECK(determinant(transpose(m)) == Approx(determinant(m)).epsilon(1e-12).margin(1e-14));
  }
}

TEST_CASE("mat: singular and non-finite matrices have no inverse", "[math][mat]") {
  CHECK_FALSE(inverse(Mat4d::scale({1, 0, 1})));
  CHECK_FALSE(inverse(Mat3d::from_rows({1, 2, 3}, {2, 4, 6}, {0, 0, 1})));
  Mat4d m;
  m(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(inverse(m));
}

TEST_CASE("mat: look_at puts the eye at the origin looking down -Z", "[math][mat][camera]") {
  const Vec3d eye{0, 0, 4}, target{0, 0, 0};
  const Mat4d view_from_world = Mat4d::look_at(eye, target, {0, 1, 0});
  CHECK(test::max_abs_difference_v(transform_point(view_from_world, eye), Vec3d{}) == 0);
  CHECK(transform_point(view_from_world, target) == Vec3d{0, 0, -4});
  // A general placement: still a rigid motion (orthonormal rows), target on -Z.
  const Mat4d v = Mat4d::look_at({3, -2, 5}, {1, 1, -1}, {0, 1, 0});
  const Vec3d t = transform_point(v, Vec3d{1, 1, -1});
  CHECK(t.x == Approx(0).margin(1e-12));
  CHECK(t.y == Approx(0).margin(1e-12));
  CHECK(t.z == Approx(-length(Vec3d{2, -3, 6})));
  const Mat3d r = upper_left(v);
  CHECK(max_abs_difference(transpose(r) * r, Mat3d::identity()) <= 1e-15);
  CHECK(determinant(r) == Approx(1));
}

TEST_CASE("mat: perspective maps near to z = -w and far to z = +w (OpenGL clip space)", "[math][mat][camera]") {
  const double near = 0.1, far = 100;
  const Mat4d clip_from_view = Mat4d::perspective(radians(45.0), 16.0 / 9.0, near, far);
  const Vec4d n = clip_from_view * Vec4d{0, 0, -near, 1};
  const Vec4d f = clip_from_view * Vec4d{0, 0, -far, 1};
  CHECK(n.z / n.w == Approx(-1));
  CHECK(f.z / f.w == Approx(1));
  // The top of the frustum at distance d is at y = d tan(fovy / 2): clip y = w.
  const double d = 7;
  const Vec4d top = clip_from_view * Vec4d{0, d * std::tan(radians(22.5)), -d, 1};
  CHECK(top.y / top.w == Approx(1));
  const Mat4d ortho = Mat4d::orthographic(-2, 2, -1, 1, 0.5, 10);
  CHECK(ortho * Vec4d{2, 1, -0.5, 1} == Vec4d{1, 1, -1, 1});
  const Vec4d o = ortho * Vec4d{-2, -1, -10, 1};
  CHECK(o.x == -1);
  CHECK(o.y == -1);
  CHECK(o.z == Approx(1));
}
