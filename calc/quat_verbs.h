// kaiten calc: the quaternion calculator behind `kaiten quat`, for readers of the tutorial:
// each verb writes its result, the article's intermediate values (steps) or JSON to a stream.
//
//   kaiten quat show ROTATION [--euler CONVENTION|all]...
//   kaiten quat show ROTATION --matrices          (L(q), R(q) and the 4 x 4 matrix of Fig. 11)
//   kaiten quat rotate ROTATION [ROTATION...] X,Y,Z   (a chain turns by the first first)
//   kaiten quat compose ROTATION ROTATION...      (first the first, then the next)
//   kaiten quat slerp FROM TO [--t T]... [--samples N] [--long-way]   (rotations, or directions X,Y,Z)
//
// Every verb takes --steps (the article's intermediate values) and --json. The verbs on
// quaternions as numbers (mul, add, inv, ...) and `route` are in quat_algebra.h.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "../math/interpolate.h"
#include "rotation_spec.h"

namespace kaiten::calc {

struct QuatOutput {
  bool json = false;
  bool steps = false;
  bool matrices = false;  // show: L(q), R(q) and the 4 x 4 matrix of Fig. 11
};

void quat_show(const RotationSpec& rotation, const std::vector<EulerConvention>& conventions,
               const QuatOutput& how, std::ostream& out);
void quat_rotate(const RotationSpec& rotation, const Vec3d& r, const QuatOutput& how, std::ostream& out);
// A chain: first rotations[0], then rotations[1], ... (q = qn ... q2 q1).
void quat_rotate(const std::vector<RotationSpec>& rotations, const Vec3d& r, const QuatOutput& how, std::ostream& out);
void quat_compose(const std::vector<RotationSpec>& rotations, const QuatOutput& how, std::ostream& out);
void quat_slerp(const RotationSpec& from, const RotationSpec& to, const std::vector<double>& ts,
                Arc arc, const QuatOutput& how, std::ostream& out);

// slerp between two directions (Fig. 13's p1 and p2), made unit (and said so when they were not).
void quat_slerp_directions(const Vec3d& p1, const Vec3d& p2, const std::string& from, const std::string& to,
                           const std::vector<double>& ts, const QuatOutput& how, std::ostream& out);

}  // namespace kaiten::calc
