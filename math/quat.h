// kaiten math: quaternions, following the article figure by figure (Figs 4-12).
//
// Conventions (DESIGN.md), stated once here:
// - q = w + xi + yj + zk, stored and constructed in the order (w, x, y, z).
//   A default-constructed Quat is the identity (1, 0, 0, 0), never zero.
// - A unit quaternion q rotates a vector r as q p q^-1 with p = (0, r) (Fig. 10), which
//   for q = (cos θ/2, sin θ/2 n) is a counter-clockwise rotation by θ about n seen from the
//   tip of n (right-handed).
// - Composition: "first q1, then q2" is q2 * q1 (Fig. 12a), the same order as matrices
//   acting on column vectors: to_mat3(q2 * q1) = to_mat3(q2) * to_mat3(q1).
// - The article's matrix forms L(q), R(q) (Fig. 11) lay a quaternion out as the column
//   (x, y, z, w), scalar last (README.md, "The article's slips"); to_xyzw()/from_xyzw() convert, and
//   left_matrix()/right_matrix() use that layout so they read like the article.
#pragma once

#include <algorithm>

#include "mat.h"

namespace kaiten {

template <class T> struct Quat {
  T w = 1, x = 0, y = 0, z = 0;

  constexpr Quat() = default;
  constexpr Quat(T w_, T x_, T y_, T z_) : w(w_), x(x_), y(y_), z(z_) {}

  // (w, v): the scalar/vector form of Fig. 6a.
  static constexpr Quat from_scalar_vector(T w, const Vec3<T>& v) { return {w, v.x, v.y, v.z}; }
  // A pure quaternion (0, r): how Fig. 10a writes a vector.
  static constexpr Quat pure(const Vec3<T>& r) { return {0, r.x, r.y, r.z}; }
  static constexpr Quat identity() { return {}; }

  // (cos θ/2, sin θ/2 n) (Fig. 10f). The axis is normalized here; a zero axis gives
  // the identity (no rotation has no axis).
  static Quat from_axis_angle(const Vec3<T>& axis, T radians) {
    const Vec3<T> n = normalize(axis);
    if (n == Vec3<T>{}) return {};
    const T h = radians / T(2);
    return from_scalar_vector(std::cos(h), n * std::sin(h));
  }

  template <class U> constexpr explicit operator Quat<U>() const {
    return {static_cast<U>(w), static_cast<U>(x), static_cast<U>(y), static_cast<U>(z)};
  }
  friend constexpr bool operator==(const Quat&, const Quat&) = default;
};

template <class T> constexpr Vec3<T> vector_part(const Quat<T>& q) { return {q.x, q.y, q.z}; }

// The article's (x, y, z, w) column layout of Fig. 11.
template <class T> constexpr Vec4<T> to_xyzw(const Quat<T>& q) { return {q.x, q.y, q.z, q.w}; }
template <class T> constexpr Quat<T> from_xyzw(const Vec4<T>& v) { return {v.w, v.x, v.y, v.z}; }

// Fig. 5b, 5c: component-wise sum, difference and scaling.
template <class T> constexpr Quat<T> operator+(const Quat<T>& a, const Quat<T>& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> constexpr Quat<T> operator-(const Quat<T>& a, const Quat<T>& b) {
  return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T> constexpr Quat<T> operator-(const Quat<T>& q) { return {-q.w, -q.x, -q.y, -q.z}; }
template <class T> constexpr Quat<T> operator*(T s, const Quat<T>& q) {
  return {s * q.w, s * q.x, s * q.y, s * q.z};
}
template <class T> constexpr Quat<T> operator*(const Quat<T>& q, T s) { return s * q; }
template <class T> constexpr Quat<T> operator/(const Quat<T>& q, T s) {
  return {q.w / s, q.x / s, q.y / s, q.z / s};
}

// The Hamilton product, as Fig. 5e writes it out component by component.
template <class T> constexpr Quat<T> operator*(const Quat<T>& a, const Quat<T>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + b.w * a.x + a.y * b.z - a.z * b.y,
          a.w * b.y + b.w * a.y + a.z * b.x - a.x * b.z,
          a.w * b.z + b.w * a.z + a.x * b.y - a.y * b.x};
}

// The same product in the scalar/vector form of Fig. 6b:
// (w1 w2 - v1·v2, w1 v2 + w2 v1 + v1 × v2). Kept beside operator* so the two can be tested
// against each other and shown step by step.
template <class T> constexpr Quat<T> product_vector_form(const Quat<T>& a, const Quat<T>& b) {
  const Vec3<T> v1 = vector_part(a), v2 = vector_part(b);
  return Quat<T>::from_scalar_vector(a.w * b.w - dot(v1, v2), a.w * v2 + b.w * v1 + cross(v1, v2));
}

template <class T> constexpr T dot(const Quat<T>& a, const Quat<T>& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> constexpr T norm_squared(const Quat<T>& q) { return dot(q, q); }
// |q| (Fig. 7a), exact also for components near the ends of the floating-point range:
// (1e-200, 0, 0, 0) has norm 1e-200, not 0 (see squared_length_unreliable in vec.h).
template <class T> T norm(const Quat<T>& q) {
  const T squared = norm_squared(q);
  if (squared_length_unreliable(squared)) [[unlikely]] {
    const T largest = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    if (largest == 0 || !std::isfinite(largest)) return std::sqrt(squared);
    const Quat<T> s{q.w / largest, q.x / largest, q.y / largest, q.z / largest};
    return largest * std::sqrt(norm_squared(s));
  }
  return std::sqrt(squared);
}

// q / |q| (Fig. 7b). The zero quaternion has no direction; it normalizes to the identity,
// the rotation that does nothing. Non-finite input stays non-finite.
template <class T> Quat<T> normalize(const Quat<T>& q) {
  const T squared = norm_squared(q);
  if (squared_length_unreliable(squared)) [[unlikely]] {  // scale first, as normalize(Vec) does
    if (std::isnan(squared)) return q / squared;           // non-finite stays non-finite
    const T largest = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    if (largest == 0) return {};
    if (!std::isfinite(largest)) return q / std::sqrt(squared);
    const Quat<T> s{q.w / largest, q.x / largest, q.y / largest, q.z / largest};
    return s / std::sqrt(norm_squared(s));
  }
  return q / std::sqrt(squared);
}

template <class T> constexpr Quat<T> conjugate(const Quat<T>& q) { return {q.w, -q.x, -q.y, -q.z}; }

// q̄ / |q|^2 (Fig. 7f). Zero has no inverse: every component is then 0/0 = NaN. When |q|^2
// over- or underflows (components past ~1e154 or under ~1e-146), q is scaled by its largest
// component first: the inverse of (1e200, 0, 0, 0) is 1e-200, not 0.
template <class T> Quat<T> inverse(const Quat<T>& q) {
  const T squared = norm_squared(q);
  if (squared_length_unreliable(squared)) [[unlikely]] {
    const T largest = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    if (largest == 0 || !std::isfinite(largest)) return conjugate(q) / squared;
    const Quat<T> s{q.w / largest, q.x / largest, q.y / largest, q.z / largest};
    return conjugate(s) / norm_squared(s) / largest;
  }
  return conjugate(q) / squared;
}

template <class T> bool is_finite(const Quat<T>& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

// The rotation of r by q as q p q^-1 with p = (0, r) (Fig. 10b), by two Hamilton
// products. Uses the true inverse, so any non-zero q (not only unit ones) rotates.
template <class T> constexpr Vec3<T> rotate(const Quat<T>& q, const Vec3<T>& r) {
  return vector_part(q * Quat<T>::pure(r) * inverse(q));
}

// Rodrigues' formula (Fig. 9d): cos θ r + (1 - cos θ) n (n·r) + sin θ (n × r), n unit.
template <class T> Vec3<T> rotate_rodrigues(const Vec3<T>& n, T radians, const Vec3<T>& r) {
  const T c = std::cos(radians), s = std::sin(radians);
  return c * r + (T(1) - c) * dot(n, r) * n + s * cross(n, r);
}

// The rotation matrix of Fig. 11d (with the OCR's u read as w). Entries are scaled by
// s = 2 / |q|^2 instead of assuming |q| = 1, so a non-unit q gives the rotation of its
// direction; zero gives the identity, and NaN stays NaN. A float quaternion is expanded in
// double and each entry rounded once: the matrix is then orthonormal to within an ulp
// (measured: max|R^T R - I| <= 4e-7), where float arithmetic throughout gives 7e-7.
template <class T> Mat3<T> to_mat3(const Quat<T>& q_in) {
  using W = wide_t<T>;
  const Quat<W> q = static_cast<Quat<W>>(q_in);
  const W n2 = norm_squared(q);
  if (n2 == W(0)) return {};
  const W s = W(2) / n2;
  const W xx = s * q.x * q.x, yy = s * q.y * q.y, zz = s * q.z * q.z;
  const W xy = s * q.x * q.y, xz = s * q.x * q.z, yz = s * q.y * q.z;
  const W wx = s * q.w * q.x, wy = s * q.w * q.y, wz = s * q.w * q.z;
  return Mat3<T>::from_rows({T(W(1) - yy - zz), T(xy - wz), T(xz + wy)},
                            {T(xy + wz), T(W(1) - xx - zz), T(yz - wx)},
                            {T(xz - wy), T(yz + wx), T(W(1) - xx - yy)});
}
template <class T> Mat4<T> to_mat4(const Quat<T>& q) { return Mat4<T>::from_mat3(to_mat3(q)); }

// L(q) of Fig. 11b: L(q1) * to_xyzw(q2) = to_xyzw(q1 * q2).
template <class T> constexpr Mat4<T> left_matrix(const Quat<T>& q) {
  return Mat4<T>::from_rows({q.w, -q.z, q.y, q.x}, {q.z, q.w, -q.x, q.y}, {-q.y, q.x, q.w, q.z},
                            {-q.x, -q.y, -q.z, q.w});
}
// R(q) of Fig. 11c: R(q2) * to_xyzw(q1) = to_xyzw(q1 * q2).
template <class T> constexpr Mat4<T> right_matrix(const Quat<T>& q) {
  return Mat4<T>::from_rows({q.w, q.z, -q.y, q.x}, {-q.z, q.w, q.x, q.y}, {q.y, -q.x, q.w, q.z},
                            {-q.x, -q.y, -q.z, q.w});
}

// The unit quaternion of a rotation matrix, by Shoemake's trace branch ("Quaternion
// Calculus and Fast Animation", SIGGRAPH 1987 course notes): take the largest of w, x, y, z
// from the diagonal so the division is never by a small number; the sqrt argument is
// clamped at zero against round-off. Returns w >= 0.
template <class T> Quat<T> from_matrix(const Mat3<T>& m) {
  const T trace = m(0, 0) + m(1, 1) + m(2, 2);
  Quat<T> q;
  if (trace > 0) {
    const T s = std::sqrt(std::max(T(0), trace + T(1))) * T(2);  // s = 4w
    q = {s / T(4), (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s};
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    const T s = std::sqrt(std::max(T(0), T(1) + m(0, 0) - m(1, 1) - m(2, 2))) * T(2);  // 4x
    q = {(m(2, 1) - m(1, 2)) / s, s / T(4), (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s};
  } else if (m(1, 1) >= m(2, 2)) {
    const T s = std::sqrt(std::max(T(0), T(1) + m(1, 1) - m(0, 0) - m(2, 2))) * T(2);  // 4y
    q = {(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, s / T(4), (m(1, 2) + m(2, 1)) / s};
  } else {
    const T s = std::sqrt(std::max(T(0), T(1) + m(2, 2) - m(0, 0) - m(1, 1))) * T(2);  // 4z
    q = {(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, s / T(4)};
  }
  q = normalize(q);
  return q.w < 0 ? -q : q;
}

// The shortest rotation taking direction a to direction b (neither need be unit).
// q = normalize(1 + a·b, a × b) for unit a, b: the half-angle form, with no trigonometry.
// Opposite vectors have a whole circle of shortest rotations; this picks the half turn
// about any_perpendicular(a), deterministically. A zero vector gives the identity.
template <class T> Quat<T> from_two_vectors(const Vec3<T>& a, const Vec3<T>& b) {
  const Vec3<T> ua = normalize(a), ub = normalize(b);
  if (ua == Vec3<T>{} || ub == Vec3<T>{}) return {};
  const T w = T(1) + dot(ua, ub);
  if (w <= std::numeric_limits<T>::epsilon()) return Quat<T>::pure(any_perpendicular(ua));
  return normalize(Quat<T>::from_scalar_vector(w, cross(ua, ub)));
}

template <class T> struct AxisAngle {
  Vec3<T> axis{1, 0, 0};  // unit
  T angle = 0;            // radians, in [0, pi]
};

// Axis and angle of a rotation, with the angle in [0, pi] (q and -q give the same answer).
// angle = 2 atan2(|v|, |w|): stable near 0 and pi, where 2 acos(w) is not. The identity
// has every axis; this reports (1, 0, 0).
template <class T> AxisAngle<T> to_axis_angle(const Quat<T>& q) {
  const Quat<T> p = q.w < 0 ? -q : q;
  const Vec3<T> v = vector_part(p);
  const T s = length(v);
  if (s == T(0)) return {};
  return {v / s, T(2) * std::atan2(s, p.w)};
}

// The angle of the rotation taking orientation a to orientation b, in [0, pi]: the angle
// of b a^-1, computed as 2 atan2(|v|, |w|) rather than 2 acos(|a·b|), which loses half its
// digits near 0.
template <class T> T angle_between(const Quat<T>& a, const Quat<T>& b) {
  const Quat<T> d = b * conjugate(a) / (norm(a) * norm(b));
  return T(2) * std::atan2(length(vector_part(d)), std::abs(d.w));
}

// exp(w, v) = e^w (cos|v|, sin|v| v/|v|). exp(0) is the identity.
template <class T> Quat<T> exp(const Quat<T>& q) {
  const Vec3<T> v = vector_part(q);
  const T a = length(v), e = std::exp(q.w);
  return Quat<T>::from_scalar_vector(e * std::cos(a), e * sinc(a) * v);
}

// log(q) = (ln|q|, θ v/|v|) with θ = atan2(|v|, w) the angle of q from the real axis, in
// [0, pi]. The direction v/|v| and θ are each computed apart (|v| and |q| scaled when their
// squares would over- or underflow), so log stays exact for a vector part 1e-200 beside w,
// near a negative real (θ -> pi, where sin θ has no digits left) and for components near
// 1e300. log(identity) is 0; a negative real q (θ = pi) has every axis: this picks x.
template <class T> Quat<T> log(const Quat<T>& q) {
  const Vec3<T> v = vector_part(q);
  const T n = norm(q), s = length(v);
  if (s == T(0)) return {std::log(n), q.w < 0 ? pi<T> : T(0), 0, 0};
  return Quat<T>::from_scalar_vector(std::log(n), (v / s) * std::atan2(s, q.w));
}

// q^t = exp(t log q): for a unit q, the rotation about the same axis by t times the angle.
template <class T> Quat<T> pow(const Quat<T>& q, T t) { return exp(t * log(q)); }

using Quatf = Quat<float>;
using Quatd = Quat<double>;

}  // namespace kaiten
