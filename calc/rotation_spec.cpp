#include "rotation_spec.h"

#include <charconv>
#include <cstdlib>
#include <vector>

namespace kaiten::calc {

namespace {

// A word as messages quote it; a long one is cut.
std::string quoted(std::string_view s) {
  return "'" + (s.size() > 60 ? std::string(s.substr(0, 60)) + "...' (" + std::to_string(s.size()) + " characters)" : std::string(s) + "'");
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    parts.push_back(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

std::vector<double> parse_list(std::string_view text, std::size_t count, std::string_view what) {
  const auto parts = split(text, ',');
  if (parts.size() != count)
    throw InputError(std::string(what) + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + quoted(text));
  std::vector<double> values;
  for (std::string_view p : parts) values.push_back(parse_number(p, what));
  return values;
}

}  // namespace

double turn_radians(double deg) { return radians(std::fmod(deg, 720.0)); }

double parse_number(std::string_view text, std::string_view what) {
  double value = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (!text.empty() && ec == std::errc::result_out_of_range && ptr == end)
    throw InputError(std::string(what) + ": " + quoted(text) + " is out of the range of double precision (" +
                     (std::abs(std::strtod(std::string(text).c_str(), nullptr)) < 1 ? "below 4.9e-324, and not 0" : "beyond ±1.8e308") + ")");
  if (text.empty() || ec != std::errc() || ptr != end)
    throw InputError(std::string(what) + ": " + quoted(text) + " is not a number");
  if (!std::isfinite(value))
    throw InputError(std::string(what) + ": " + quoted(text) + " is not a finite number");
  return value;
}

Vec3d parse_vec3(std::string_view text, std::string_view what) {
  const auto v = parse_list(text, 3, what);
  return {v[0], v[1], v[2]};
}

EulerConvention parse_convention(std::string_view text) {
  if (const auto c = EulerConvention::parse(text)) return *c;
  throw InputError("Euler convention " + quoted(text) +
                   " is not one of intrinsic-ABC or extrinsic-ABC with A, B, C in X, Y, Z and "
                   "no axis twice in a row (e.g. intrinsic-ZYX, extrinsic-XYZ, intrinsic-ZXZ)");
}

RotationSpec parse_rotation(std::string_view text) {
  RotationSpec spec;
  spec.text = std::string(text);
  const std::string what = "rotation " + quoted(text);
  const auto parts = split(text, ':');
  const std::string_view head = parts[0];
  const auto expect_parts = [&](std::size_t n, const char* form) {
    if (parts.size() != n) throw InputError(what + ": expected the form " + form);
  };

  if (head == "identity") {
    expect_parts(1, "identity");
    return spec;
  }
  if (head == "x" || head == "y" || head == "z") {
    expect_parts(2, "x:DEG, y:DEG or z:DEG");
    spec.kind = RotationSpec::Kind::AxisAngle;
    spec.axis = unit_axis<double>(static_cast<Axis>(head[0] - 'x'));
    spec.angle_deg = parse_number(parts[1], what);
    spec.q = Quatd::from_axis_angle(spec.axis, turn_radians(spec.angle_deg));
    return spec;
  }
  if (head == "axis") {
    expect_parts(3, "axis:X,Y,Z:DEG");
    spec.kind = RotationSpec::Kind::AxisAngle;
    spec.axis = parse_vec3(parts[1], what + " axis");
    if (spec.axis == Vec3d{}) throw InputError(what + ": the axis is zero and has no direction");  // tiny is fine: normalize scales first
    spec.angle_deg = parse_number(parts[2], what);
    spec.q = Quatd::from_axis_angle(spec.axis, turn_radians(spec.angle_deg));
    return spec;
  }
  if (head == "euler") {
    expect_parts(3, "euler:CONVENTION:A,B,C (degrees)");
    spec.kind = RotationSpec::Kind::Euler;
    spec.convention = parse_convention(parts[1]);
    spec.euler_deg = parse_vec3(parts[2], what + " angles");
    spec.q = from_euler(Vec3d{turn_radians(spec.euler_deg.x), turn_radians(spec.euler_deg.y),
                              turn_radians(spec.euler_deg.z)},
                        spec.convention);
    return spec;
  }
  if (head == "q") {
    expect_parts(2, "q:W,X,Y,Z");
    spec.kind = RotationSpec::Kind::Components;
    const auto c = parse_list(parts[1], 4, what);
    spec.q = {c[0], c[1], c[2], c[3]};  // scalar first, as stored
    if (spec.q == Quatd{0, 0, 0, 0}) throw InputError(what + ": the zero quaternion is not a rotation");  // 1e-200 is not zero
    return spec;
  }
  throw InputError(what + ": unknown form; use identity, x:DEG, y:DEG, z:DEG, axis:X,Y,Z:DEG, "
                          "euler:CONVENTION:A,B,C or q:W,X,Y,Z");
}

}  // namespace kaiten::calc
