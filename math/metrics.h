// kaiten math: measures of rotations and of paths through rotations, for comparing
// interpolations (Euler-angle lerp against slerp) and for explaining gimbal lock.
//
// A path is a sequence of unit quaternions sampled at equal steps of a parameter t in
// [0, 1]. Angles are radians; speeds are radians per unit t.
#pragma once

#include <span>

#include "interpolate.h"

namespace kaiten {

// The rotation vector (axis times angle, world frame) of the step from a to b, divided by
// dt: the mean angular velocity over the step. The angle is b a^-1's, in [0, pi].
template <class T> Vec3<T> angular_velocity(const Quat<T>& a, const Quat<T>& b, T dt) {
  Quat<T> d = normalize(b * conjugate(a));
  if (d.w < 0) d = -d;
  return T(2) * vector_part(log(d)) / dt;
}

template <class T> struct PathMetrics {
  T arc_length = 0;           // total rotation angle travelled, summed step by step
  T geodesic = 0;             // angle between the two ends: what slerp travels
  T length_ratio = 1;         // arc_length / geodesic (1 for slerp; 1 when both are 0)
  T speed_min = 0, speed_max = 0, speed_mean = 0;
  T speed_ratio = 1;          // speed_max / speed_min (1 for slerp; infinite if it stops)
  T speed_cv = 0;             // coefficient of variation of the step speeds (0 for slerp)
  T max_deviation = 0;        // largest angle between the path and slerp(first, last) at the same t
  T max_deviation_t = 0;      // where it happens (0 when the path never leaves slerp by 1e-7 rad)
};

// Metrics of a sampled path (at least two samples, taken at t = i / (n - 1)).
template <class T> PathMetrics<T> path_metrics(std::span<const Quat<T>> path) {
  PathMetrics<T> m;
  const std::size_t n = path.size();
  if (n < 2) return m;
  const T dt = T(1) / T(n - 1);
  m.geodesic = angle_between(path.front(), path.back());
  T sum = 0, sum_sq = 0;
  m.speed_min = std::numeric_limits<T>::infinity();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const T step = angle_between(path[i], path[i + 1]);
    const T speed = step / dt;
    m.arc_length += step;
    sum += speed, sum_sq += speed * speed;
    m.speed_min = std::min(m.speed_min, speed), m.speed_max = std::max(m.speed_max, speed);
  }
  const T steps = T(n - 1);
  m.speed_mean = sum / steps;
  const T variance = std::max(T(0), sum_sq / steps - m.speed_mean * m.speed_mean);
  m.speed_cv = m.speed_mean > 0 ? std::sqrt(variance) / m.speed_mean : T(0);
  m.speed_ratio = m.speed_min > 0 ? m.speed_max / m.speed_min
                  : (m.speed_max > 0 ? std::numeric_limits<T>::infinity() : T(1));
  m.length_ratio = m.geodesic > 0 ? m.arc_length / m.geodesic : (m.arc_length > 0 ? std::numeric_limits<T>::infinity() : T(1));
  // Below 1e-7 rad a deviation is the rounding of two ways to the same point, not a path
  // leaving slerp: it is counted as none, so max_deviation_t does not chase noise.
  const T noise = T(1e-7);
  for (std::size_t i = 0; i < n; ++i) {
    const T t = T(i) * dt;
    const T dev = angle_between(path[i], slerp(path.front(), path.back(), t));
    if (dev > m.max_deviation && dev > noise) m.max_deviation = dev, m.max_deviation_t = t;
  }
  return m;
}

// How close an Euler triple is to gimbal lock, and what is lost there.
template <class T> struct GimbalMeasure {
  T distance = 0;       // radians between the middle angle and the nearest lock
  T sensitivity = 1;    // 1 / sin(distance): Euler-angle rate needed per unit angular
                        // rate about the worst direction (infinite at lock)
  GimbalLock at_lock = GimbalLock::Sum;  // what survives at that nearest lock
};

template <class T> GimbalMeasure<T> gimbal_measure(const Vec3<T>& angles, const EulerConvention& c) {
  GimbalMeasure<T> g;
  g.distance = gimbal_lock_distance(angles.y, c);
  const T s = std::sin(g.distance);
  g.sensitivity = s > 0 ? T(1) / s : std::numeric_limits<T>::infinity();
  g.at_lock = nearest_lock(angles.y, c);
  return g;
}

template <class T> struct SwingTwist {
  Quat<T> swing;  // rotation about an axis perpendicular to the twist axis
  Quat<T> twist;  // rotation about the twist axis
};

// q = swing * twist: first twist about `axis`, then swing. The twist is the projection of
// q onto the axis (normalize(w, (v·n) n)); when q is a half turn perpendicular to the axis
// the twist is undetermined and is the identity.
template <class T> SwingTwist<T> swing_twist(const Quat<T>& q_in, const Vec3<T>& axis) {
  const Quat<T> q = normalize(q_in);
  const Vec3<T> n = normalize(axis);
  const Vec3<T> p = dot(vector_part(q), n) * n;
  Quat<T> twist = Quat<T>::from_scalar_vector(q.w, p);
  const T len = norm(twist);
  twist = len > std::numeric_limits<T>::epsilon() ? twist / len : Quat<T>{};
  return {q * conjugate(twist), twist};
}

}  // namespace kaiten
