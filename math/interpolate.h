// kaiten math: interpolation of rotations and directions (Fig. 13).
//
// slerp(p1, p2, t) = p1 sin((1-t)θ)/sin θ + p2 sin(tθ)/sin θ (Fig. 13b), computed so that
// it never divides by sin θ ≈ 0: the coefficients are written with sinc, which is exact
// at θ = 0, and θ itself comes from atan2 (never acos of a dot product that round-off can
// push past ±1). t outside [0, 1] extrapolates along the same great circle.
//
// q and -q are the same rotation, so a quaternion slerp takes the shorter of the two arcs
// (to q2 or to -q2) unless asked for the long way; the article's "slerp cannot go beyond
// 180°" is exactly the choice between them (README.md, "The article's slips").
#pragma once

#include <span>
#include <vector>

#include "euler.h"

namespace kaiten {

// Which of the two arcs from q1 towards q2 / -q2 to take.
enum class Arc : std::uint8_t {
  Shortest,  // the shorter rotation (the default everywhere)
  Longest,   // the long way round, past 180°
  AsGiven,   // toward q2 exactly as given, whatever its sign (Shoemake's inner squad steps)
};

namespace detail {

// Coefficients (c1, c2) with slerp = c1 p1 + c2 p2, for unit p1, p2 at angle theta < pi.
// sin(sθ)/sin θ = s sinc(sθ)/sinc θ, and sinc θ >= 2/pi on [0, pi/2].
template <class T> std::array<T, 2> slerp_weights(T theta, T t) {
  const T st = sinc(theta);
  return {(T(1) - t) * sinc((T(1) - t) * theta) / st, t * sinc(t * theta) / st};
}

// The angle between unit vectors or quaternions a and b (as 4-vectors), stable at both
// ends: 2 atan2(|a - b|, |a + b|).
template <class T> T unit_angle(T diff_norm, T sum_norm) { return T(2) * std::atan2(diff_norm, sum_norm); }

}  // namespace detail

// Spherical linear interpolation between unit directions (Fig. 13 with p1, p2 in any
// dimension). For nearly opposite directions the great circle is not determined by the
// inputs; the formula p_t = cos(tθ) p1 + sin(tθ) u, u the unit direction of p2 - (p1·p2) p1,
// is used past 90°, where it is well conditioned, and exactly opposite inputs turn about
// the deterministic perpendicular of any_perpendicular (3D) or the +90° direction (2D).
template <FixedVector V> V slerp(const V& p1, const V& p2, decltype(p1[0]) t) {
  using T = std::remove_cvref_t<decltype(p1[0])>;
  if (t == T(0)) return p1;
  if (t == T(1)) return p2;
  const T theta = detail::unit_angle(length(p1 - p2), length(p1 + p2));
  if (theta <= pi<T> / T(2)) {
    const auto [c1, c2] = detail::slerp_weights(theta, t);
    return p1 * c1 + p2 * c2;
  }
  V u = p2 - p1 * dot(p1, p2);
  if (length(u) <= std::numeric_limits<T>::epsilon()) {
    if constexpr (dimension<V> == 3) {
      u = any_perpendicular(p1);
    } else if constexpr (dimension<V> == 2) {
      u = V{-p1.y, p1.x};
    } else {
      u = V{-p1.y, p1.x, -p1.w, p1.z};  // a 4D direction perpendicular to p1
    }
  }
  // Made perpendicular to p1 once more: for nearly opposite inputs u is short and its
  // rounding is not (the path would leave the great circle and run unevenly).
  u = normalize(u);
  u = normalize(u - p1 * dot(p1, u));
  return p1 * std::cos(t * theta) + u * std::sin(t * theta);
}

namespace detail {

// slerp carried out in T itself.
template <class T> Quat<T> slerp_in(const Quat<T>& q1_in, const Quat<T>& q2_in, T t, Arc arc) {
  const Quat<T> q1 = normalize(q1_in);
  Quat<T> q2 = normalize(q2_in);
  const bool shorter_is_negated = dot(q1, q2) < 0;
  if (arc != Arc::AsGiven && shorter_is_negated == (arc == Arc::Shortest)) q2 = -q2;
  if (t == T(0)) return q1;
  if (t == T(1)) return q2;
  const T theta = detail::unit_angle(norm(q1 - q2), norm(q1 + q2));  // half the rotation angle
  if (theta <= pi<T> / T(2)) {
    const auto [c1, c2] = detail::slerp_weights(theta, t);
    return normalize(c1 * q1 + c2 * q2);
  }
  // Only a long way gets here: past 90° use the orthonormal form (see the vector slerp).
  Quat<T> u = q2 - dot(q1, q2) * q1;
  if (norm(u) <= std::numeric_limits<T>::epsilon()) {
    // q2 = -q1: the long way is a full turn, about an axis the inputs do not determine.
    u = Quat<T>::pure(any_perpendicular(vector_part(q1) == Vec3<T>{} ? Vec3<T>{1, 0, 0}
                                                                        : vector_part(q1)));
    u = u - dot(q1, u) * q1;
  }
  u = normalize(u);
  u = normalize(u - dot(q1, u) * q1);  // perpendicular once more (see the vector slerp)
  return normalize(std::cos(t * theta) * q1 + std::sin(t * theta) * u);
}

}  // namespace detail

// Spherical linear interpolation between rotations. q1 and q2 should be unit (they are
// normalized here, so a slightly-off input does not bend the path). Exact endpoints: t = 0
// gives q1, t = 1 gives q2 or -q2, whichever the chosen arc ends at. Float input is
// interpolated in double and rounded once (worst rotation error measured: 1e-7 rad, where
// float throughout gives 4e-7).
template <class T> Quat<T> slerp(const Quat<T>& q1, const Quat<T>& q2, T t, Arc arc = Arc::Shortest) {
  using W = wide_t<T>;
  if constexpr (std::is_same_v<W, T>) {
    return detail::slerp_in(q1, q2, t, arc);
  } else {
    if (t == T(0) || t == T(1)) return detail::slerp_in(q1, q2, t, arc);  // exact endpoints
    return static_cast<Quat<T>>(detail::slerp_in(static_cast<Quat<W>>(q1), static_cast<Quat<W>>(q2), W(t), arc));
  }
}

// Normalized linear interpolation: the same path as slerp, at non-uniform speed.
template <class T> Quat<T> nlerp(const Quat<T>& q1, const Quat<T>& q2, T t, Arc arc = Arc::Shortest) {
  const bool negate = arc != Arc::AsGiven && (dot(q1, q2) < 0) == (arc == Arc::Shortest);
  const Quat<T> b = negate ? -q2 : q2;
  return normalize((T(1) - t) * q1 + t * b);
}

// Shoemake's squad: a C1 spline through keyframe rotations. The control rotation beside
// key i is s_i = q_i exp(-(log(q_i^-1 q_{i+1}) + log(q_i^-1 q_{i-1})) / 4), the end keys
// being their own neighbours; squad(i, t) = slerp(slerp(q_i, q_i+1, t), slerp(s_i, s_i+1, t),
// 2t(1-t)). Keys are first made hemisphere-consistent (each on the side of its predecessor).
template <class T> class Squad {
 public:
  explicit Squad(std::span<const Quat<T>> keys) : keys_(keys.begin(), keys.end()) {
    for (auto& k : keys_) k = normalize(k);
    for (std::size_t i = 1; i < keys_.size(); ++i)
      if (dot(keys_[i - 1], keys_[i]) < 0) keys_[i] = -keys_[i];
    controls_.resize(keys_.size());
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      const Quat<T>& prev = keys_[i == 0 ? 0 : i - 1];
      const Quat<T>& next = keys_[i + 1 < keys_.size() ? i + 1 : i];
      const Quat<T> inv = conjugate(keys_[i]);
      controls_[i] = keys_[i] * exp(T(-0.25) * (log(inv * next) + log(inv * prev)));
    }
  }

  std::size_t segments() const { return keys_.empty() ? 0 : keys_.size() - 1; }

  // The rotation at parameter u in [0, segments()]: segment floor(u), local t = fraction.
  Quat<T> operator()(T u) const {
    if (keys_.size() < 2) return keys_.empty() ? Quat<T>{} : keys_[0];
    const T last = T(segments());
    u = clamp(u, T(0), last);
    const std::size_t i = std::min(static_cast<std::size_t>(u), segments() - 1);
    const T t = u - T(i);
    const Quat<T> a = slerp(keys_[i], keys_[i + 1], t);
    const Quat<T> b = slerp(controls_[i], controls_[i + 1], t, Arc::AsGiven);
    return slerp(a, b, T(2) * t * (T(1) - t), Arc::AsGiven);
  }

  const std::vector<Quat<T>>& keys() const { return keys_; }
  const std::vector<Quat<T>>& controls() const { return controls_; }

 private:
  std::vector<Quat<T>> keys_;
  std::vector<Quat<T>> controls_;
};

}  // namespace kaiten
