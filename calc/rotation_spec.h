// How the command line writes a rotation: one token, read by parse_rotation().
//
//   identity                  no rotation
//   x:DEG  y:DEG  z:DEG       about a coordinate axis
//   axis:X,Y,Z:DEG            about any axis (normalized here; must not be zero)
//   euler:CONVENTION:A,B,C    Euler angles in degrees, e.g. euler:intrinsic-ZYX:30,20,10
//   q:W,X,Y,Z                 components, scalar first (kept as given; must not be zero)
//
// Degrees live only here, at the user's edge; everything past the parser is radians.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "../math/euler.h"
#include "../renderer/io/errors.h"  // InputError, CommandError

namespace kaiten::calc {

struct RotationSpec {
  enum class Kind { Identity, AxisAngle, Euler, Components };
  std::string text;       // the token as written
  Kind kind = Kind::Identity;
  Quatd q;                // the rotation (Components: exactly as given, not normalized)
  Vec3d axis;             // AxisAngle: the axis as given
  double angle_deg = 0;   // AxisAngle
  EulerConvention convention;  // Euler
  Vec3d euler_deg;        // Euler
};

RotationSpec parse_rotation(std::string_view text);

// Degrees of a turn as radians, reduced exactly first: fmod is exact, so x:1e20 turns by
// 1e20 mod 720 degrees, where radians(1e20) would have lost every digit of the angle.
// Modulo 720, not 360: a quaternion's sign repeats only every 720° (x:360 is q = -1).
double turn_radians(double deg);

// A finite number; `what` names it in the error ("t", "rotation 'x:abc'").
double parse_number(std::string_view text, std::string_view what);
// N comma-separated finite numbers.
Vec3d parse_vec3(std::string_view text, std::string_view what);
EulerConvention parse_convention(std::string_view text);

}  // namespace kaiten::calc
