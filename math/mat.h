// kaiten math: 3x3 and 4x4 matrices.
//
// Conventions (DESIGN.md), stated once here:
// - Column vectors: a matrix transforms a vector as M * v, so "first A, then B" is B * A.
// - Storage is column-major: cols[c][r] is row r of column c; m(r, c) reads the same entry.
// - Right-handed world, Y up, the camera looks down -Z; projections map to OpenGL clip
//   space, z in [-w, w].
// - Transforms are named "to_from_from": clip_from_view * view_from_world = clip_from_world.
#pragma once

#include <array>
#include <optional>

#include "vec.h"

namespace kaiten {

template <class T> struct Mat3 {
  std::array<Vec3<T>, 3> cols{Vec3<T>{1, 0, 0}, Vec3<T>{0, 1, 0}, Vec3<T>{0, 0, 1}};  // identity

  static constexpr Mat3 identity() { return {}; }
  static constexpr Mat3 from_rows(const Vec3<T>& r0, const Vec3<T>& r1, const Vec3<T>& r2) {
    return {{Vec3<T>{r0.x, r1.x, r2.x}, Vec3<T>{r0.y, r1.y, r2.y}, Vec3<T>{r0.z, r1.z, r2.z}}};
  }
  constexpr T& operator()(std::size_t r, std::size_t c) { return cols[c][r]; }
  constexpr const T& operator()(std::size_t r, std::size_t c) const { return cols[c][r]; }
  constexpr Vec3<T> row(std::size_t r) const { return {cols[0][r], cols[1][r], cols[2][r]}; }
  friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

template <class T> struct Mat4 {
  std::array<Vec4<T>, 4> cols{Vec4<T>{1, 0, 0, 0}, Vec4<T>{0, 1, 0, 0}, Vec4<T>{0, 0, 1, 0},
                              Vec4<T>{0, 0, 0, 1}};  // identity

  static constexpr Mat4 identity() { return {}; }
  static constexpr Mat4 from_rows(const Vec4<T>& r0, const Vec4<T>& r1, const Vec4<T>& r2,
                                  const Vec4<T>& r3) {
    Mat4 m;
    for (std::size_t c = 0; c < 4; ++c) m.cols[c] = {r0[c], r1[c], r2[c], r3[c]};
    return m;
  }
  // The rotation/scale block in the upper left, translation zero.
  static constexpr Mat4 from_mat3(const Mat3<T>& a) {
    Mat4 m;
    for (std::size_t c = 0; c < 3; ++c) m.cols[c] = {a.cols[c].x, a.cols[c].y, a.cols[c].z, 0};
    return m;
  }
  static constexpr Mat4 translation(const Vec3<T>& t) {
    Mat4 m;
    m.cols[3] = {t.x, t.y, t.z, 1};
    return m;
  }
  static constexpr Mat4 scale(const Vec3<T>& s) {
    Mat4 m;
    m(0, 0) = s.x, m(1, 1) = s.y, m(2, 2) = s.z;
    return m;
  }

  // view_from_world for an eye at `eye` looking at `target`; `up` need not be
  // perpendicular to the view direction, only not parallel to it.
  static Mat4 look_at(const Vec3<T>& eye, const Vec3<T>& target, const Vec3<T>& up) {
    const Vec3<T> f = normalize(target - eye);     // forward: the camera looks down -Z
    const Vec3<T> s = normalize(cross(f, up));     // side: +X in view space
    const Vec3<T> u = cross(s, f);                 // true up: +Y in view space
    return from_rows({s.x, s.y, s.z, -dot(s, eye)}, {u.x, u.y, u.z, -dot(u, eye)},
                     {-f.x, -f.y, -f.z, dot(f, eye)}, {0, 0, 0, 1});
  }

  // clip_from_view, as gluPerspective: vertical field of view in radians.
  static Mat4 perspective(T fovy, T aspect, T near, T far) {
    const T f = T(1) / std::tan(fovy / T(2));
    return from_rows({f / aspect, 0, 0, 0}, {0, f, 0, 0},
                     {0, 0, (far + near) / (near - far), T(2) * far * near / (near - far)},
                     {0, 0, -1, 0});
  }

  // clip_from_view, as glOrtho.
  static constexpr Mat4 orthographic(T left, T right, T bottom, T top, T near, T far) {
    return from_rows({T(2) / (right - left), 0, 0, -(right + left) / (right - left)},
                     {0, T(2) / (top - bottom), 0, -(top + bottom) / (top - bottom)},
                     {0, 0, T(-2) / (far - near), -(far + near) / (far - near)}, {0, 0, 0, 1});
  }

  constexpr T& operator()(std::size_t r, std::size_t c) { return cols[c][r]; }
  constexpr const T& operator()(std::size_t r, std::size_t c) const { return cols[c][r]; }
  constexpr Vec4<T> row(std::size_t r) const {
    return {cols[0][r], cols[1][r], cols[2][r], cols[3][r]};
  }
  friend constexpr bool operator==(const Mat4&, const Mat4&) = default;
};

template <class T> constexpr Vec3<T> operator*(const Mat3<T>& m, const Vec3<T>& v) {
  return m.cols[0] * v.x + m.cols[1] * v.y + m.cols[2] * v.z;
}
template <class T> constexpr Vec4<T> operator*(const Mat4<T>& m, const Vec4<T>& v) {
  return m.cols[0] * v.x + m.cols[1] * v.y + m.cols[2] * v.z + m.cols[3] * v.w;
}
template <class T> constexpr Mat3<T> operator*(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> m;
  for (std::size_t c = 0; c < 3; ++c) m.cols[c] = a * b.cols[c];
  return m;
}
template <class T> constexpr Mat4<T> operator*(const Mat4<T>& a, const Mat4<T>& b) {
  Mat4<T> m;
  for (std::size_t c = 0; c < 4; ++c) m.cols[c] = a * b.cols[c];
  return m;
}

// Apply an affine transform to a point (w = 1) or a direction (w = 0).
template <class T> constexpr Vec3<T> transform_point(const Mat4<T>& m, const Vec3<T>& p) {
  const Vec4<T> r = m * Vec4<T>{p.x, p.y, p.z, 1};
  return {r.x, r.y, r.z};
}
template <class T> constexpr Vec3<T> transform_vector(const Mat4<T>& m, const Vec3<T>& v) {
  const Vec4<T> r = m * Vec4<T>{v.x, v.y, v.z, 0};
  return {r.x, r.y, r.z};
}

template <class T> constexpr Mat3<T> upper_left(const Mat4<T>& m) {
  Mat3<T> a;
  for (std::size_t c = 0; c < 3; ++c) a.cols[c] = {m.cols[c].x, m.cols[c].y, m.cols[c].z};
  return a;
}

template <class T> constexpr Mat3<T> transpose(const Mat3<T>& m) {
  return {{m.row(0), m.row(1), m.row(2)}};
}
template <class T> constexpr Mat4<T> transpose(const Mat4<T>& m) {
  return {{m.row(0), m.row(1), m.row(2), m.row(3)}};
}

template <class T> constexpr T determinant(const Mat3<T>& m) {
  return dot(m.cols[0], cross(m.cols[1], m.cols[2]));  // scalar triple product
}

namespace detail {
// The 2x2 minors of rows 0-1 (s) and rows 2-3 (c) of a 4x4 matrix; the determinant is
// their Laplace expansion (Eberly, "The Laplace Expansion Theorem"), and inverse()
// reuses them for the adjugate.
template <class T> struct Minors4 {
  T s0, s1, s2, s3, s4, s5, c0, c1, c2, c3, c4, c5;
  constexpr explicit Minors4(const Mat4<T>& a)
      : s0(a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1)), s1(a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2)),
        s2(a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3)), s3(a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2)),
        s4(a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3)), s5(a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3)),
        c0(a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1)), c1(a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2)),
        c2(a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3)), c3(a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2)),
        c4(a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3)), c5(a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3)) {}
  constexpr T determinant() const {
    return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
  }
};
}  // namespace detail

template <class T> constexpr T determinant(const Mat4<T>& m) {
  return detail::Minors4<T>(m).determinant();
}

// Inverse, or nothing when the matrix is singular (determinant exactly zero or not finite).
template <class T> std::optional<Mat3<T>> inverse(const Mat3<T>& m) {
  const T det = determinant(m);
  if (det == T(0) || !std::isfinite(det)) return std::nullopt;
  // Rows of the inverse are the cross products of the columns, over the determinant.
  const Vec3<T> r0 = cross(m.cols[1], m.cols[2]) / det;
  const Vec3<T> r1 = cross(m.cols[2], m.cols[0]) / det;
  const Vec3<T> r2 = cross(m.cols[0], m.cols[1]) / det;
  return Mat3<T>::from_rows(r0, r1, r2);
}

// Inverse by the adjugate from 2x2 minors, or nothing when the matrix is singular.
template <class T> std::optional<Mat4<T>> inverse(const Mat4<T>& a) {
  const detail::Minors4<T> m(a);
  const T det = m.determinant();
  if (det == T(0) || !std::isfinite(det)) return std::nullopt;
  const auto [s0, s1, s2, s3, s4, s5, c0, c1, c2, c3, c4, c5] = m;
  const T k = T(1) / det;
  Mat4<T> b;
  b(0, 0) = (a(1, 1) * c5 - a(1, 2) * c4 + a(1, 3) * c3) * k;
  b(0, 1) = (-a(0, 1) * c5 + a(0, 2) * c4 - a(0, 3) * c3) * k;
  b(0, 2) = (a(3, 1) * s5 - a(3, 2) * s4 + a(3, 3) * s3) * k;
  b(0, 3) = (-a(2, 1) * s5 + a(2, 2) * s4 - a(2, 3) * s3) * k;
  b(1, 0) = (-a(1, 0) * c5 + a(1, 2) * c2 - a(1, 3) * c1) * k;
  b(1, 1) = (a(0, 0) * c5 - a(0, 2) * c2 + a(0, 3) * c1) * k;
  b(1, 2) = (-a(3, 0) * s5 + a(3, 2) * s2 - a(3, 3) * s1) * k;
  b(1, 3) = (a(2, 0) * s5 - a(2, 2) * s2 + a(2, 3) * s1) * k;
  b(2, 0) = (a(1, 0) * c4 - a(1, 1) * c2 + a(1, 3) * c0) * k;
  b(2, 1) = (-a(0, 0) * c4 + a(0, 1) * c2 - a(0, 3) * c0) * k;
  b(2, 2) = (a(3, 0) * s4 - a(3, 1) * s2 + a(3, 3) * s0) * k;
  b(2, 3) = (-a(2, 0) * s4 + a(2, 1) * s2 - a(2, 3) * s0) * k;
  b(3, 0) = (-a(1, 0) * c3 + a(1, 1) * c1 - a(1, 2) * c0) * k;
  b(3, 1) = (a(0, 0) * c3 - a(0, 1) * c1 + a(0, 2) * c0) * k;
  b(3, 2) = (-a(3, 0) * s3 + a(3, 1) * s1 - a(3, 2) * s0) * k;
  b(3, 3) = (a(2, 0) * s3 - a(2, 1) * s1 + a(2, 2) * s0) * k;
  return b;
}

// Largest absolute entry of a - b: the distance the tests use between matrices.
template <class M>
  requires requires(M m) { m.cols[0][0]; }
auto max_abs_difference(const M& a, const M& b) {
  using T = std::remove_cvref_t<decltype(a.cols[0][0])>;
  constexpr std::size_t n = std::tuple_size_v<decltype(a.cols)>;
  T d = 0;
  for (std::size_t c = 0; c < n; ++c)
    for (std::size_t r = 0; r < n; ++r) d = std::max(d, std::abs(a(r, c) - b(r, c)));
  return d;
}

using Mat3f = Mat3<float>;
using Mat4f = Mat4<float>;
using Mat3d = Mat3<double>;
using Mat4d = Mat4<double>;

}  // namespace kaiten
