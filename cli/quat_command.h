// `kaiten quat`: a quaternion calculator for readers of the tutorial.
//
//   kaiten quat show ROTATION [--euler CONVENTION|all]...
//   kaiten quat rotate ROTATION X,Y,Z
//   kaiten quat compose ROTATION ROTATION...      (first the first, then the next)
//   kaiten quat slerp FROM TO [--t T]... [--samples N] [--long-way]
//
// Every verb takes --steps (the article's intermediate values) and --json.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "../math/interpolate.h"
#include "rotation_spec.h"

namespace CLI {
class App;
}

namespace kaiten::cli {

struct QuatOutput {
  bool json = false;
  bool steps = false;
};

void quat_show(const RotationSpec& rotation, const std::vector<EulerConvention>& conventions,
               const QuatOutput& how, std::ostream& out);
void quat_rotate(const RotationSpec& rotation, const Vec3d& r, const QuatOutput& how, std::ostream& out);
void quat_compose(const std::vector<RotationSpec>& rotations, const QuatOutput& how, std::ostream& out);
void quat_slerp(const RotationSpec& from, const RotationSpec& to, const std::vector<double>& ts,
                Arc arc, const QuatOutput& how, std::ostream& out);

// Registers `quat` and its verbs on the application.
void add_quat_command(CLI::App& app);

}  // namespace kaiten::cli
