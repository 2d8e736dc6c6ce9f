// Shared helpers for kaiten's tests: seeded random rotations, and tolerance checks that
// say where they failed.
#pragma once

#include <catch2/catch.hpp>
#include <random>

#include "math/metrics.h"

namespace kaiten::test {

// Every randomized test draws from a fixed seed, so a failure reproduces.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 20010401) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  Vec3d unit_vector() {
    for (;;) {
      const Vec3d v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double l = length(v);
      if (l > 0.1 && l <= 1) return v / l;
    }
  }
  // Uniformly distributed over rotations (Shoemake, "Uniform random rotations", GGIII).
  Quatd rotation() {
    const double u1 = uniform(0, 1), u2 = uniform(0, 2 * pi<double>), u3 = uniform(0, 2 * pi<double>);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return {a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)};
  }
  Quatd quaternion(double scale) { return {uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)}; }
  std::mt19937_64& engine() { return gen_; }

 private:
  std::mt19937_64 gen_;
};

// The message of the E that f throws, or "(no error)" when it throws none: for checking
// that bad input names the problem.
template <class E, class F> std::string error_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

// The angle (radians) of the rotation between two orientations, in double.
template <class T> double rotation_error(const Quat<T>& a, const Quatd& b) {
  return angle_between(static_cast<Quatd>(a), b);
}

template <class T> double max_abs_difference(const Quat<T>& a, const Quat<T>& b) {
  return std::max({std::abs(double(a.w - b.w)), std::abs(double(a.x - b.x)), std::abs(double(a.y - b.y)),
                   std::abs(double(a.z - b.z))});
}
template <class V> double max_abs_difference_v(const V& a, const V& b) {
  double d = 0;
  for (std::size_t i = 0; i < dimension<V>; ++i) d = std::max(d, std::abs(double(a[i] - b[i])));
  return d;
}

}  // namespace kaiten::test

namespace Catch {
template <class T> struct StringMaker<kaiten::Quat<T>> {
  static std::string convert(const kaiten::Quat<T>& q) {
    std::ostringstream s;
    s.precision(9);
    s << "(" << q.w << ", " << q.x << ", " << q.y << ", " << q.z << ")";
    return s.str();
  }
};
template <class T> struct StringMaker<kaiten::Vec3<T>> {
  static std::string convert(const kaiten::Vec3<T>& v) {
    std::ostringstream s;
    s.precision(9);
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
  }
};
}  // namespace Catch
