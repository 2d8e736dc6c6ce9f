// kaiten math: Euler angles in all 24 conventions (12 axis sequences, each intrinsic or
// extrinsic; Shoemake, "Euler Angle Conversion", Graphics Gems IV). There is no default:
// every call names its convention.
//
// Conventions, stated once here (angles a1, a2, a3 in radians, in the order of the axes):
// - intrinsic-ABC: rotate a1 about A, then a2 about the *rotated* B, then a3 about the
//   twice-rotated C.   q = q_A(a1) q_B(a2) q_C(a3),  M = R_A(a1) R_B(a2) R_C(a3).
// - extrinsic-ABC: rotate a1 about the fixed A, then a2 about the fixed B, then a3 about
//   the fixed C.       q = q_C(a3) q_B(a2) q_A(a1),  M = R_C(a3) R_B(a2) R_A(a1).
//   So extrinsic-ABC (a1, a2, a3) is the same rotation as intrinsic-CBA (a3, a2, a1).
//   The article's Fig. 12b, q_tot = q3 q2 q1 with X first, then Y, then Z, is extrinsic-XYZ.
// - Tait-Bryan sequences (three different axes, e.g. ZYX) lock when a2 = ±90°; proper
//   Euler sequences (first axis = last, e.g. ZXZ) lock when a2 = 0° or 180°. At lock the
//   first and last axes coincide and only a1 + a3 or a1 - a3 is determined.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "quat.h"

namespace kaiten {

enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };
enum class EulerFrame : std::uint8_t { Intrinsic, Extrinsic };

struct EulerConvention {
  EulerFrame frame = EulerFrame::Intrinsic;
  std::array<Axis, 3> axes{Axis::Z, Axis::Y, Axis::X};

  // Proper Euler (ZXZ, YXY, ...) rather than Tait-Bryan (ZYX, XYZ, ...).
  constexpr bool proper() const { return axes[0] == axes[2]; }

  // "intrinsic-ZYX", "extrinsic-XYZ", ...
  std::string name() const {
    std::string s = frame == EulerFrame::Intrinsic ? "intrinsic-" : "extrinsic-";
    for (Axis a : axes) s += char('X' + static_cast<int>(a));
    return s;
  }

  // Accepts name()'s form in any letter case; nothing for anything else.
  static std::optional<EulerConvention> parse(std::string_view text) {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
    std::string s;
    for (char c : text) s += lower(c);
    EulerConvention c;
    std::string_view rest;
    if (s.starts_with("intrinsic-")) {
      c.frame = EulerFrame::Intrinsic, rest = std::string_view(s).substr(10);
    } else if (s.starts_with("extrinsic-")) {
      c.frame = EulerFrame::Extrinsic, rest = std::string_view(s).substr(10);
    } else {
      return std::nullopt;
    }
    if (rest.size() != 3) return std::nullopt;
    for (std::size_t i = 0; i < 3; ++i) {
      if (rest[i] < 'x' || rest[i] > 'z') return std::nullopt;
      c.axes[i] = static_cast<Axis>(rest[i] - 'x');
    }
    if (c.axes[0] == c.axes[1] || c.axes[1] == c.axes[2]) return std::nullopt;  // not a sequence
    return c;
  }

  // All 24: the 12 valid axis sequences, intrinsic first, then extrinsic.
  static std::array<EulerConvention, 24> all() {
    std::array<EulerConvention, 24> out{};
    std::size_t n = 0;
    for (EulerFrame f : {EulerFrame::Intrinsic, EulerFrame::Extrinsic})
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int c = 0; c < 3; ++c)
            if (a != b && b != c)
              out[n++] = {f, {static_cast<Axis>(a), static_cast<Axis>(b), static_cast<Axis>(c)}};
    return out;
  }
  friend constexpr bool operator==(const EulerConvention&, const EulerConvention&) = default;
};

template <class T> constexpr Vec3<T> unit_axis(Axis a) {
  Vec3<T> v;
  v[static_cast<std::size_t>(a)] = T(1);
  return v;
}

// The elementary rotation matrix about a coordinate axis (right-handed).
template <class T> Mat3<T> axis_rotation_matrix(Axis a, T radians) {
  const T c = std::cos(radians), s = std::sin(radians);
  switch (a) {
    case Axis::X: return Mat3<T>::from_rows({1, 0, 0}, {0, c, -s}, {0, s, c});
    case Axis::Y: return Mat3<T>::from_rows({c, 0, s}, {0, 1, 0}, {-s, 0, c});
    case Axis::Z: break;
  }
  return Mat3<T>::from_rows({c, -s, 0}, {s, c, 0}, {0, 0, 1});
}

// The quaternion of Euler angles (a1, a2, a3) = (angles.x, angles.y, angles.z).
template <class T> Quat<T> from_euler(const Vec3<T>& angles, const EulerConvention& c) {
  const auto q = [&](std::size_t i) {
    return Quat<T>::from_axis_angle(unit_axis<T>(c.axes[i]), angles[i]);
  };
  return c.frame == EulerFrame::Intrinsic ? q(0) * q(1) * q(2) : q(2) * q(1) * q(0);
}

// The same rotation built from elementary matrices: an independent path to from_euler.
template <class T> Mat3<T> euler_matrix(const Vec3<T>& angles, const EulerConvention& c) {
  const auto m = [&](std::size_t i) { return axis_rotation_matrix(c.axes[i], angles[i]); };
  return c.frame == EulerFrame::Intrinsic ? m(0) * m(1) * m(2) : m(2) * m(1) * m(0);
}

// What survives at gimbal lock: with a1 and a3 about the same axis, only their sum (or
// difference) moves the object.
enum class GimbalLock : std::uint8_t {
  None,        // all three angles are determined
  Sum,         // a1 + a3 is determined; this reports a3 = 0
  Difference,  // a1 - a3 is determined; this reports a3 = 0
};

inline const char* to_string(GimbalLock g) {
  switch (g) {
    case GimbalLock::None: return "none";
    case GimbalLock::Sum: return "sum";
    case GimbalLock::Difference: return "difference";
  }
  return "?";
}

template <class T> struct EulerDecomposition {
  Vec3<T> angles;  // (a1, a2, a3) in radians; a1, a3 in (-pi, pi]; a2 in [-pi/2, pi/2]
                   // (Tait-Bryan) or [0, pi] (proper)
  GimbalLock lock = GimbalLock::None;
  T lock_distance = 0;  // |a2 - nearest locking value|, radians
};

// Distance of the middle angle from the nearest lock, in radians, in [0, pi/2].
template <class T> T gimbal_lock_distance(T middle, const EulerConvention& c) {
  const T a = std::abs(wrap_angle(middle));  // in [0, pi]
  return c.proper() ? std::min(a, pi<T> - a) : std::abs(pi<T> / T(2) - a);
}

// Which lock the middle angle is nearest to: Sum or Difference (see GimbalLock). For
// proper sequences a2 = 0 locks to the sum and 180° to the difference; for Tait-Bryan it
// depends on the handedness of the (intrinsic) axis order.
template <class T> GimbalLock nearest_lock(T middle, const EulerConvention& c) {
  const T a = wrap_angle(middle);
  if (c.proper()) return std::abs(a) <= pi<T> / T(2) ? GimbalLock::Sum : GimbalLock::Difference;
  // Intrinsic-ijk with Levi-Civita sign eps locks to the sum at a2 = eps pi/2; extrinsic-ABC
  // is intrinsic-CBA, whose sign is the opposite of ABC's.
  const int i = static_cast<int>(c.axes[0]), j = static_cast<int>(c.axes[1]);
  int eps = ((j - i + 3) % 3 == 1) ? 1 : -1;
  if (c.frame == EulerFrame::Extrinsic) eps = -eps;
  return ((a >= 0) == (eps > 0)) ? GimbalLock::Sum : GimbalLock::Difference;  // nearer pole
}

// Extract Euler angles from a rotation. Works from the quaternion directly (Bernardes &
// Viollet, "Quaternion to Euler angles conversion: a direct, general and computationally
// efficient method", PLoS ONE 17(11), 2022), with atan2 throughout so accuracy holds right
// up to lock. Within `lock_tolerance` radians of lock the outer angles are no longer
// separately meaningful: a2 is set to its locking value, a3 to 0, and a1 carries the
// determined sum or difference.
// The default tolerance, 2 epsilon of T, bounds that change of the rotation to a few ulps.
// Float input is worked in double and each angle rounded once.
namespace detail {
template <class T>
EulerDecomposition<T> to_euler_in(const Quat<T>& rotation, const EulerConvention& c, T lock_tolerance) {
  // Reduce to an intrinsic sequence i, j, k: extrinsic-ABC (a1, a2, a3) = intrinsic-CBA
  // (a3, a2, a1).
  const bool extrinsic = c.frame == EulerFrame::Extrinsic;
  const auto i = static_cast<std::size_t>(extrinsic ? c.axes[2] : c.axes[0]);
  const auto j = static_cast<std::size_t>(c.axes[1]);
  const bool proper = c.proper();
  const std::size_t k = proper ? 3 - i - j : static_cast<std::size_t>(extrinsic ? c.axes[0] : c.axes[2]);
  const T eps = ((j - i + 3) % 3 == 1) ? T(1) : T(-1);  // Levi-Civita sign of (i, j, k)

  Quat<T> q = normalize(rotation);
  if (!proper) {
    // q_k(γ) = P q_i(γ) P^-1 with P = q_j(-eps pi/2), so q P = q_i(α) q_j(β - eps pi/2) q_i(γ):
    // a proper i-j-i sequence.
    const T h = std::sqrt(T(0.5));
    Vec3<T> axis;
    axis[j] = -eps * h;
    q = q * Quat<T>::from_scalar_vector(h, axis);
  }
  // For q = q_i(α) q_j(β) q_i(γ):  w = cos(β/2) cos((α+γ)/2),  q_i = cos(β/2) sin((α+γ)/2),
  // q_j = sin(β/2) cos((α-γ)/2),  eps q_k = sin(β/2) sin((α-γ)/2).
  const Vec3<T> v = vector_part(q);
  const T a = q.w, b = v[i], cc = v[j], d = eps * v[k];
  T beta = T(2) * std::atan2(std::hypot(cc, d), std::hypot(a, b));  // in [0, pi]
  const T half_sum = std::atan2(b, a), half_diff = std::atan2(d, cc);

  EulerDecomposition<T> out;
  // The distance to lock is the same in the proper and the Tait-Bryan reading.
  out.lock_distance = std::max(T(0), std::min(beta, pi<T> - beta));
  T alpha = half_sum + half_diff, gamma = half_sum - half_diff;
  const bool near_zero = beta <= lock_tolerance, near_pi = beta >= pi<T> - lock_tolerance;
  // At lock, report the locked pose exactly: the rebuilt rotation then differs from the
  // input by at most the distance to lock (at most lock_tolerance).
  if (near_zero) alpha = T(2) * half_sum, gamma = 0, beta = 0;
  if (near_pi) alpha = T(2) * half_diff, gamma = 0, beta = pi<T>;
  const GimbalLock lock = near_zero ? GimbalLock::Sum : (near_pi ? GimbalLock::Difference : GimbalLock::None);
  if (!proper) {
    if (eps < 0) {
      beta -= pi<T> / T(2);
    } else {
      // The other solution of the proper sequence, (α + pi, -β, γ + pi), puts β back in
      // [-pi/2, pi/2]; α - γ is unchanged and α + γ moves by 2 pi.
      beta = pi<T> / T(2) - beta;
      if (lock == GimbalLock::None) alpha += pi<T>, gamma += pi<T>;
    }
  }
  alpha = wrap_angle(alpha), gamma = wrap_angle(gamma);
  if (extrinsic) {
    // Back to the extrinsic order: (a1, a2, a3) = (γ, β, α). At lock the survivor moves
    // to a1: the sum keeps its sign, the difference α - γ = -(a1 - a3) flips.
    if (lock == GimbalLock::None) {
      std::swap(alpha, gamma);
    } else if (lock == GimbalLock::Difference) {
      alpha = wrap_angle(-alpha);
    }
  }
  out.angles = {alpha, beta, gamma};
  out.lock = lock;
  return out;
}
}  // namespace detail

template <class T>
EulerDecomposition<T> to_euler(const Quat<T>& rotation, const EulerConvention& c,
                               T lock_tolerance = T(2) * std::numeric_limits<T>::epsilon()) {
  using W = wide_t<T>;
  if constexpr (std::is_same_v<W, T>) {
    return detail::to_euler_in(rotation, c, lock_tolerance);
  } else {
    // Float input is decomposed in double and each angle rounded once.
    const auto e = detail::to_euler_in(static_cast<Quat<W>>(rotation), c, W(lock_tolerance));
    return {{T(e.angles.x), T(e.angles.y), T(e.angles.z)}, e.lock, T(e.lock_distance)};
  }
}

template <class T>
EulerDecomposition<T> to_euler(const Mat3<T>& m, const EulerConvention& c,
                               T lock_tolerance = T(2) * std::numeric_limits<T>::epsilon()) {
  return to_euler(from_matrix(m), c, lock_tolerance);
}

// Component-wise linear interpolation of Euler angles, with no wrapping: the path the
// article warns about (it travels the "map" route, not the great circle).
template <class T> Vec3<T> lerp_euler(const Vec3<T>& a, const Vec3<T>& b, T t) {
  return a + (b - a) * t;
}

}  // namespace kaiten
