// kaiten math: scalar helpers shared by every header in math/.
//
// Angles are radians everywhere in code; degrees appear only at the user's edge
// (scene files, the command line) and are converted with radians()/degrees().
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace kaiten {

template <class T> inline constexpr T pi = std::numbers::pi_v<T>;

template <class T> constexpr T radians(T degrees) { return degrees * (pi<T> / T(180)); }
template <class T> constexpr T degrees(T radians) { return radians * (T(180) / pi<T>); }

// sin(x)/x, exact 1 at 0. Below the threshold the Taylor series 1 - x^2/6 + x^4/120
// is accurate to the last bit (the next term, x^6/5040, is below epsilon there).
template <class T> T sinc(T x) {
  const T ax = std::abs(x);
  if (ax < T(1e-2)) {
    const T x2 = x * x;
    return T(1) - x2 / T(6) + x2 * x2 / T(120);
  }
  return std::sin(x) / x;
}

// Wrap an angle to (-pi, pi].
template <class T> T wrap_angle(T a) {
  a = std::remainder(a, T(2) * pi<T>);  // exact, result in [-pi, pi]
  return a <= -pi<T> ? a + T(2) * pi<T> : a;
}

// The type a computation on T is carried out in when one rounding at the end is wanted:
// float widens to double (cheap for per-object work such as building a rotation matrix).
template <class T> using wide_t = std::conditional_t<std::is_same_v<T, float>, double, T>;

template <class T> constexpr T clamp(T v, T lo, T hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace kaiten
