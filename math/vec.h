// kaiten math: small fixed-size vectors.
//
// Conventions (DESIGN.md): right-handed world, Y up, the camera looks down -Z.
// Vectors are column vectors; a matrix transforms one as M * v (see mat.h).
// Operations are free functions (dot, cross, length, normalize), not members.
#pragma once

#include <concepts>
#include <cstddef>
#include <type_traits>

#include "scalar.h"

namespace kaiten {

template <class T> struct Vec2 {
  T x = 0, y = 0;
  constexpr T& operator[](std::size_t i) { return i == 0 ? x : y; }
  constexpr const T& operator[](std::size_t i) const { return i == 0 ? x : y; }
  friend constexpr bool operator==(const Vec2&, const Vec2&) = default;
};

template <class T> struct Vec3 {
  T x = 0, y = 0, z = 0;
  constexpr T& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr const T& operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

template <class T> struct Vec4 {
  T x = 0, y = 0, z = 0, w = 0;
  constexpr T& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
  constexpr const T& operator[](std::size_t i) const {
    return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w));
  }
  friend constexpr bool operator==(const Vec4&, const Vec4&) = default;
};

template <class T> inline constexpr std::size_t dimension = 0;
template <class T> inline constexpr std::size_t dimension<Vec2<T>> = 2;
template <class T> inline constexpr std::size_t dimension<Vec3<T>> = 3;
template <class T> inline constexpr std::size_t dimension<Vec4<T>> = 4;

template <class V>
concept FixedVector = dimension<V> > 0;

template <class T>
concept Scalar = std::is_arithmetic_v<T>;

// Component-wise arithmetic for every vector size.
template <FixedVector V> constexpr V operator+(V a, const V& b) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] += b[i];
  return a;
}
template <FixedVector V> constexpr V operator-(V a, const V& b) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] -= b[i];
  return a;
}
template <FixedVector V> constexpr V operator-(V a) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] = -a[i];
  return a;
}
template <FixedVector V, Scalar T> constexpr V operator*(V a, T s) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] *= s;
  return a;
}
template <FixedVector V, Scalar T> constexpr V operator*(T s, V a) { return a * s; }
template <FixedVector V, Scalar T> constexpr V operator/(V a, T s) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] /= s;
  return a;
}
template <FixedVector V> constexpr V& operator+=(V& a, const V& b) { return a = a + b; }
template <FixedVector V> constexpr V& operator-=(V& a, const V& b) { return a = a - b; }
template <FixedVector V, Scalar T> constexpr V& operator*=(V& a, T s) { return a = a * s; }

// Hadamard (component-wise) product, used for colours.
template <FixedVector V> constexpr V hadamard(V a, const V& b) {
  for (std::size_t i = 0; i < dimension<V>; ++i) a[i] *= b[i];
  return a;
}

template <FixedVector V> constexpr auto dot(const V& a, const V& b) {
  auto s = a[0] * b[0];
  for (std::size_t i = 1; i < dimension<V>; ++i) s += a[i] * b[i];
  return s;
}

template <FixedVector V> constexpr auto length_squared(const V& v) { return dot(v, v); }

// Whether a squared length has lost precision: it overflowed, or it is so small that its
// rounding is no longer relative (below min/epsilon: the components were under ~1e-146 in
// double, ~3e-16 in float). Then the vector is scaled by its largest component first.
template <class T> constexpr bool squared_length_unreliable(T squared) {
  return !(squared >= std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon() &&
           squared <= std::numeric_limits<T>::max());
}

// |v|, exact also near the ends of the range: (1e-200, 0, 0) has length 1e-200, not 0, and
// (1e200, 1e200, 0) 1.41e200, not inf (scaled by the largest component when the squared
// length is unreliable, as normalize does).
template <FixedVector V> auto length(const V& v) {
  const auto squared = dot(v, v);
  if (squared_length_unreliable(squared)) [[unlikely]] {
    auto largest = std::abs(v[0]);
    for (std::size_t i = 1; i < dimension<V>; ++i) largest = std::max(largest, std::abs(v[i]));
    if (largest == 0 || !std::isfinite(largest)) return std::sqrt(squared);
    const V scaled = v / largest;
    return largest * std::sqrt(dot(scaled, scaled));
  }
  return std::sqrt(squared);
}

// Unit vector along v; the zero vector stays zero (there is no direction to keep).
// Vectors so long or so short that their squared length overflows or underflows are scaled
// by their largest component first, so axis (1e-200, 1e-200, 1e-200) is exact too.
template <FixedVector V> V normalize(const V& v) {
  const auto squared = dot(v, v);
  if (squared_length_unreliable(squared)) [[unlikely]] {
    auto largest = std::abs(v[0]);
    for (std::size_t i = 1; i < dimension<V>; ++i) largest = std::max(largest, std::abs(v[i]));
    if (!std::isfinite(largest)) return v / std::sqrt(squared);
    if (largest == 0) return v;
    const V scaled = v / largest;
    return scaled / length(scaled);
  }
  return v / std::sqrt(squared);
}

template <FixedVector V> V lerp(const V& a, const V& b, decltype(a[0]) t) {
  return a + (b - a) * t;
}

template <class T> constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// z component of the 3D cross product of (a, 0) and (b, 0): twice the signed area.
template <class T> constexpr T cross(const Vec2<T>& a, const Vec2<T>& b) {
  return a.x * b.y - a.y * b.x;
}

// Angle between two vectors of any length, in [0, pi]. Equivalent to
// acos(dot(a, b) / (|a||b|)), but stable near 0 and pi (Kahan; see
// "How Futile are Mindless Assessments of Roundoff", sec. 12).
template <FixedVector V> auto angle_between(const V& a, const V& b) {
  const V ua = normalize(a), ub = normalize(b);
  return 2 * std::atan2(length(ua - ub), length(ua + ub));
}

// A unit vector perpendicular to v (v need not be unit). Deterministic: it crosses
// v with the coordinate axis least aligned with it.
template <class T> Vec3<T> any_perpendicular(const Vec3<T>& v) {
  const T ax = std::abs(v.x), ay = std::abs(v.y), az = std::abs(v.z);
  const Vec3<T> axis = (ax <= ay && ax <= az) ? Vec3<T>{1, 0, 0}
                       : (ay <= az)           ? Vec3<T>{0, 1, 0}
                                              : Vec3<T>{0, 0, 1};
  return normalize(cross(v, axis));
}

template <FixedVector V> bool is_finite(const V& v) {
  for (std::size_t i = 0; i < dimension<V>; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

using Vec2f = Vec2<float>;
using Vec3f = Vec3<float>;
using Vec4f = Vec4<float>;
using Vec2d = Vec2<double>;
using Vec3d = Vec3<double>;
using Vec4d = Vec4<double>;

}  // namespace kaiten
