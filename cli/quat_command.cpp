#include "quat_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "../math/metrics.h"
#include "arguments.h"
#include "json.h"

namespace kaiten::cli {

namespace {

// Numbers for people: six significant digits, and no "-0". Rounding noise below 5e-13 of
// the scale prints as 0: a lone number's scale is 1, a tuple's is its largest component, so
// q:1e-200,0,0,0 keeps its 1e-200 while cos 90° = 6e-17 prints as 0.
std::string num(double v, double scale = 1) {
  if (std::abs(v) < 5e-13 * scale) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string deg(double radians_value) { return num(degrees(radians_value)) + "°"; }
std::string tuple(std::initializer_list<double> values) {
  double scale = 0;
  for (double v : values) scale = std::max(scale, std::abs(v));
  std::string s = "(";
  for (double v : values) s += (s.size() > 1 ? ", " : "") + num(v, scale);
  return s + ")";
}
std::string show(const Quatd& q) { return tuple({q.w, q.x, q.y, q.z}); }
std::string show(const Vec3d& v) { return tuple({v.x, v.y, v.z}); }
// The scalar/vector form of Fig. 6a: (w, <x, y, z>).
std::string show_sv(const Quatd& q) { return "(" + num(q.w) + ", <" + num(q.x) + ", " + num(q.y) + ", " + num(q.z) + ">)"; }

Json json_quat(const Quatd& q) { return Json::numbers(std::array{q.w, q.x, q.y, q.z}); }
Json json_vec(const Vec3d& v) { return Json::numbers(std::array{v.x, v.y, v.z}); }
Json json_mat(const Mat3d& m) {
  Json rows = Json::array();
  for (std::size_t r = 0; r < 3; ++r) rows.push(json_vec(m.row(r)));
  return rows;
}

void print_matrix(std::ostream& out, const std::string& label, const Mat3d& m) {
  std::array<std::string, 9> cells;
  std::size_t width = 0;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) width = std::max(width, (cells[r * 3 + c] = num(m(r, c))).size());
  for (std::size_t r = 0; r < 3; ++r) {
    out << (r == 0 ? label : std::string(label.size(), ' ')) << "[";
    for (std::size_t c = 0; c < 3; ++c)
      out << " " << std::string(width - cells[r * 3 + c].size(), ' ') << cells[r * 3 + c];
    out << " ]\n";
  }
}

std::string label(const char* name) {
  std::string s = name;
  s.resize(std::max<std::size_t>(s.size() + 2, 12), ' ');
  return s;
}

// The unit quaternion the calculator rotates with: a q:W,X,Y,Z token may be non-unit.
Quatd unit(const RotationSpec& r) { return normalize(r.q); }

Vec3d euler_radians(const Vec3d& d) { return {radians(d.x), radians(d.y), radians(d.z)}; }

std::string axis_name(Axis a) { return std::string(1, char('X' + static_cast<int>(a))); }

// How the rotation token becomes a quaternion, in the article's words.
void print_construction_steps(const RotationSpec& r, std::ostream& out) {
  switch (r.kind) {
    case RotationSpec::Kind::Identity:
      out << "  identity: q = (1, <0, 0, 0>)\n";
      break;
    case RotationSpec::Kind::AxisAngle: {
      const Vec3d n = normalize(r.axis);
      const double half = radians(r.angle_deg) / 2;
      out << "  Fig. 10f: q = (cos θ/2, sin θ/2 n)\n"
          << "  n = " << show(n) << ",  θ = " << num(r.angle_deg) << "°,  θ/2 = " << num(r.angle_deg / 2) << "°\n"
          << "  cos θ/2 = " << num(std::cos(half)) << ",  sin θ/2 = " << num(std::sin(half)) << "\n"
          << "  q = " << show_sv(r.q) << "\n";
      break;
    }
    case RotationSpec::Kind::Euler: {
      const EulerConvention& c = r.convention;
      const Vec3d a = euler_radians(r.euler_deg);
      std::array<Quatd, 3> parts;
      for (std::size_t i = 0; i < 3; ++i) {
        parts[i] = Quatd::from_axis_angle(unit_axis<double>(c.axes[i]), a[i]);
        out << "  q" << i + 1 << " = q_" << axis_name(c.axes[i]) << "(" << num(r.euler_deg[i])
            << "°) = " << show_sv(parts[i]) << "\n";
      }
      const bool intrinsic = c.frame == EulerFrame::Intrinsic;
      out << "  " << c.name() << ": q = " << (intrinsic ? "q1 q2 q3" : "q3 q2 q1")
          << (intrinsic ? "  (each turn about the already-turned axes)\n"
                        : "  (Fig. 12: first q1, then q2, then q3, about fixed axes)\n")
          << "  q = " << show_sv(r.q) << "\n";
      break;
    }
    case RotationSpec::Kind::Components: {
      const double n = norm(r.q);
      out << "  Fig. 7a: |q| = sqrt(w² + x² + y² + z²) = " << num(n, 0) << "\n";
      if (std::abs(n - 1) > 1e-12)
        out << "  Fig. 7b: normalize(q) = q / |q| = " << show(unit(r)) << "  (the rotation used)\n";
      break;
    }
  }
}

void print_matrix_steps(const Quatd& q, std::ostream& out) {
  const auto [w, x, y, z] = q;
  out << "  Fig. 11d (u read as w): m00 = w² + x² - y² - z² = " << num(w * w + x * x - y * y - z * z)
      << ",  m01 = 2(xy - wz) = " << num(2 * (x * y - w * z)) << ",  m02 = 2(xz + wy) = " << num(2 * (x * z + w * y))
      << "\n";
  out << "    m10 = 2(xy + wz) = " << num(2 * (x * y + w * z)) << ",  m11 = w² - x² + y² - z² = "
      << num(w * w - x * x + y * y - z * z) << ",  m12 = 2(yz - wx) = " << num(2 * (y * z - w * x)) << "\n";
  out << "    m20 = 2(xz - wy) = " << num(2 * (x * z - w * y)) << ",  m21 = 2(yz + wx) = " << num(2 * (y * z + w * x))
      << ",  m22 = w² - x² - y² + z² = " << num(w * w - x * x - y * y + z * z) << "\n";
}

// The calculator calls a rotation locked within 1e-9 rad (2e-7°) of lock: what a user types
// in degrees lands that close, not exactly, once it has been through sin and cos.
constexpr double kLockTolerance = 1e-9;

Json json_euler(const Quatd& q, const EulerConvention& c) {
  const auto e = to_euler(q, c, kLockTolerance);
  return Json::object()
      .set("convention", c.name())
      .set("angles_deg", Json::numbers(std::array{degrees(e.angles.x), degrees(e.angles.y), degrees(e.angles.z)}))
      .set("gimbal_lock", to_string(e.lock))
      .set("lock_distance_deg", degrees(e.lock_distance));
}

void print_euler(const Quatd& q, const EulerConvention& c, std::ostream& out) {
  const auto e = to_euler(q, c, kLockTolerance);
  out << label("euler") << c.name() << "  (a1, a2, a3) = (" << deg(e.angles.x) << ", " << deg(e.angles.y) << ", "
      << deg(e.angles.z) << ")";
  if (e.lock == GimbalLock::Sum) out << "  gimbal lock: only a1 + a3 is determined (a3 set to 0)";
  if (e.lock == GimbalLock::Difference) out << "  gimbal lock: only a1 - a3 is determined (a3 set to 0)";
  if (e.lock == GimbalLock::None && e.lock_distance < radians(1.0))
    out << "  near gimbal lock (" << deg(e.lock_distance) << " away)";
  out << "\n";
}

}  // namespace

void quat_show(const RotationSpec& rotation, const std::vector<EulerConvention>& conventions_in,
               const QuatOutput& how, std::ostream& out) {
  const Quatd q = unit(rotation);
  const auto aa = to_axis_angle(q);
  const Mat3d m = to_mat3(q);
  std::vector<EulerConvention> conventions = conventions_in;
  if (conventions.empty() && rotation.kind == RotationSpec::Kind::Euler) conventions.push_back(rotation.convention);

  if (how.json) {
    Json euler = Json::array();
    for (const auto& c : conventions) euler.push(json_euler(q, c));
    Json j = Json::object()
                 .set("rotation", rotation.text)
                 .set("quaternion", json_quat(rotation.q))
                 .set("norm", norm(rotation.q))
                 .set("unit_quaternion", json_quat(q))
                 .set("axis", json_vec(aa.axis))
                 .set("angle_deg", degrees(aa.angle))
                 .set("matrix", json_mat(m))
                 .set("euler", euler);
    out << j.dump() << "\n";
    return;
  }
  out << label("rotation") << rotation.text << "\n";
  if (how.steps) print_construction_steps(rotation, out);
  out << label("quaternion") << "(w, x, y, z) = " << show(rotation.q) << "   |q| = " << num(norm(rotation.q), 0) << "\n";
  out << label("axis-angle") << deg(aa.angle) << " about " << show(aa.axis) << "\n";
  if (how.steps) print_matrix_steps(q, out);
  print_matrix(out, label("matrix"), m);
  for (const auto& c : conventions) print_euler(q, c, out);
  if (conventions.empty())
    out << label("euler") << "(name a convention: --euler intrinsic-ZYX, or --euler all)\n";
}

void quat_rotate(const RotationSpec& rotation, const Vec3d& r, const QuatOutput& how, std::ostream& out) {
  const Quatd q = unit(rotation);
  const Quatd p = Quatd::pure(r);                 // Fig. 10a: the vector as a pure quaternion
  const Quatd qp = q * p;
  const Quatd qpq = qp * inverse(q);             // Fig. 10b: q p q^-1
  const Vec3d result = vector_part(qpq);
  const auto aa = to_axis_angle(q);
  const Vec3d by_rodrigues = rotate_rodrigues(aa.axis, aa.angle, r);  // Fig. 9d
  const Vec3d by_matrix = to_mat3(q) * r;                              // Fig. 11d
  const auto finite = [](const Vec3d& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(result) || !finite(vector_part(qp)) || !std::isfinite(qp.w) || !finite(by_rodrigues) || !finite(by_matrix))
    throw InputError("rotate: turning " + show(r) + " overflows double precision (a component would pass ±1.8e308)");
  if (how.json) {
    Json j = Json::object()
                 .set("rotation", rotation.text)
                 .set("quaternion", json_quat(q))
                 .set("vector", json_vec(r))
                 .set("rotated", json_vec(result));
    if (how.steps) {
      j.set("p", json_quat(p)).set("qp", json_quat(qp)).set("qpq_inverse", json_quat(qpq));
      j.set("rodrigues", json_vec(by_rodrigues)).set("matrix_times_vector", json_vec(by_matrix));
    }
    out << j.dump() << "\n";
    return;
  }
  out << label("rotation") << rotation.text << "   q = " << show(q) << "\n";
  if (how.steps) {
    print_construction_steps(rotation, out);
    out << "  Fig. 10a: p = (0, r) = " << show_sv(p) << "\n"
        << "  q p = " << show_sv(qp) << "\n"
        << "  Fig. 10b: q p q^-1 = " << show_sv(qpq) << "   (scalar part 0: a pure quaternion again)\n"
        << "  Fig. 9d (Rodrigues): r' = cos θ r + (1 - cos θ) n (n·r) + sin θ (n × r) = " << show(by_rodrigues) << "\n"
        << "  Fig. 11d: M r = " << show(by_matrix) << "\n";
  }
  out << label("r") << show(r) << "\n" << label("r'") << show(result) << "\n";
}

void quat_compose(const std::vector<RotationSpec>& rotations, const QuatOutput& how, std::ostream& out) {
  Quatd total;
  Mat3d matrices;
  Json steps = Json::array();
  if (!how.json) out << "first " << rotations.front().text;
  for (std::size_t i = 1; i < rotations.size() && !how.json; ++i) out << ", then " << rotations[i].text;
  if (!how.json) out << "\n";
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Quatd q = unit(rotations[i]);
    const Quatd before = total;
    total = q * total;                 // Fig. 12a: "first q1, then q2" is q2 q1
    matrices = to_mat3(q) * matrices;  // the same order for matrices on column vectors
    if (how.json) {
      steps.push(Json::object().set("rotation", rotations[i].text).set("quaternion", json_quat(q)).set("total", json_quat(total)));
    } else if (how.steps) {
      out << "  q" << i + 1 << " = " << show_sv(q) << "   (" << rotations[i].text << ")\n";
      if (i > 0) {
        std::string earlier;  // "q1", "q2 q1", "q3 q2 q1", ...
        for (std::size_t k = i; k > 0; --k) earlier += "q" + std::to_string(k) + (k > 1 ? " " : "");
        out << "  q" << i + 1 << " (" << earlier << ") = " << show_sv(q) << " " << show_sv(before) << " = "
            << show_sv(total) << "\n";
      }
    }
  }
  const auto aa = to_axis_angle(total);
  const double mismatch = max_abs_difference(to_mat3(total), matrices);
  if (how.json) {
    out << Json::object()
               .set("steps", steps)
               .set("quaternion", json_quat(total))
               .set("axis", json_vec(aa.axis))
               .set("angle_deg", degrees(aa.angle))
               .set("matrix", json_mat(to_mat3(total)))
               .set("matrix_product_difference", mismatch)
               .dump()
        << "\n";
    return;
  }
  std::string order = "q_tot = ";
  for (std::size_t i = rotations.size(); i > 0; --i) order += "q" + std::to_string(i) + (i > 1 ? " " : "");
  out << label("order") << order << "\n";
  out << label("quaternion") << "(w, x, y, z) = " << show(total) << "\n";
  out << label("axis-angle") << deg(aa.angle) << " about " << show(aa.axis) << "\n";
  print_matrix(out, label("matrix"), to_mat3(total));
  if (how.steps) out << "  the product of the rotation matrices in the same order differs by " << num(mismatch) << "\n";
}

void quat_slerp(const RotationSpec& from, const RotationSpec& to, const std::vector<double>& ts, Arc arc,
                const QuatOutput& how, std::ostream& out) {
  const Quatd q1 = unit(from), q2_given = unit(to);
  const double cos_half = dot(q1, q2_given);
  const bool flipped = (cos_half < 0) == (arc == Arc::Shortest);
  const Quatd q2 = flipped ? -q2_given : q2_given;
  const double half = detail::unit_angle(norm(q1 - q2), norm(q1 + q2));  // Ω: half the rotation angle
  Json samples = Json::array();
  if (!how.json) {
    out << "slerp from " << from.text << " to " << to.text << (arc == Arc::Longest ? " (the long way)" : "") << "\n";
    if (how.steps) {
      out << "  Fig. 13b with p1 = q1, p2 = q2 as 4-vectors: p_t = p1 sin((1-t)Ω)/sin Ω + p2 sin(tΩ)/sin Ω\n"
          << "  q1·q2 = " << num(cos_half)
          << (flipped ? "  -> use -q2 (q and -q are the same rotation; -q2 is " +
                            std::string(arc == Arc::Shortest ? "nearer" : "the long way") + ")\n"
                      : "\n")
          << "  Ω = 2 atan2(|q1 - q2|, |q1 + q2|) = " << deg(half) << "   (the rotation angle is 2Ω = " << deg(2 * half)
          << ")\n";
    }
  }
  for (double t : ts) {
    const Quatd q = slerp(q1, q2_given, t, arc);
    const auto aa = to_axis_angle(q);
    const double travelled = angle_between(q1, q);
    if (how.json) {
      samples.push(Json::object()
                       .set("t", t)
                       .set("quaternion", json_quat(q))
                       .set("axis", json_vec(aa.axis))
                       .set("angle_deg", degrees(aa.angle))
                       .set("from_start_deg", degrees(travelled)));
      continue;
    }
    out << "  t = " << num(t) << "   q = " << show(q) << "   " << deg(aa.angle) << " about " << show(aa.axis)
        << "   turned " << deg(travelled) << " from the start\n";
    if (how.steps) {
      const auto [c1, c2] = detail::slerp_weights(half, t);
      out << "    sin((1-t)Ω)/sin Ω = " << num(c1) << ",  sin(tΩ)/sin Ω = " << num(c2) << "\n";
    }
  }
  // Keys given as Euler angles in one convention: what interpolating the angles would do.
  const bool euler_keys = from.kind == RotationSpec::Kind::Euler && to.kind == RotationSpec::Kind::Euler &&
                          from.convention == to.convention;
  double euler_arc = 0, slerp_arc = 0;
  if (euler_keys) {
    std::vector<Quatd> euler_path, slerp_path;
    const Vec3d e0 = euler_radians(from.euler_deg), e1 = euler_radians(to.euler_deg);
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0;
      euler_path.push_back(from_euler(lerp_euler(e0, e1, t), from.convention));
      slerp_path.push_back(slerp(q1, q2_given, t, arc));
    }
    euler_arc = path_metrics<double>(euler_path).arc_length;
    slerp_arc = path_metrics<double>(slerp_path).arc_length;
  }
  if (how.json) {
    Json j = Json::object()
                 .set("from", json_quat(q1))
                 .set("to", json_quat(q2_given))
                 .set("arc", arc == Arc::Shortest ? "shortest" : "longest")
                 .set("half_angle_deg", degrees(half))
                 .set("samples", samples);
    if (euler_keys) j.set("slerp_travel_deg", degrees(slerp_arc)).set("euler_lerp_travel_deg", degrees(euler_arc));
    out << j.dump() << "\n";
    return;
  }
  if (euler_keys)
    out << "  interpolating the Euler angles instead (" << from.convention.name() << ") turns " << deg(euler_arc)
        << " in all; slerp turns " << deg(slerp_arc) << "\n";
}

namespace {

std::vector<EulerConvention> parse_conventions(const std::vector<std::string>& names) {
  std::vector<EulerConvention> out;
  for (const auto& n : names) {
    if (n == "all") {
      const auto all = EulerConvention::all();
      out.insert(out.end(), all.begin(), all.end());
    } else {
      out.push_back(parse_convention(n));
    }
  }
  return out;
}

}  // namespace

void add_quat_command(CLI::App& app) {
  auto* quat = app.add_subcommand("quat", "Quaternion calculator: build, show, rotate, compose, slerp");
  quat->require_subcommand(1);
  quat->footer(
      "ROTATION is one token:\n"
      "  identity | x:DEG | y:DEG | z:DEG | axis:X,Y,Z:DEG | euler:CONVENTION:A,B,C | q:W,X,Y,Z\n"
      "CONVENTION is intrinsic-ABC or extrinsic-ABC (A, B, C from X, Y, Z), e.g. intrinsic-ZYX.\n"
      "Angles are in degrees. Example: kaiten quat rotate axis:0,0,1:90 1,0,0 --steps");

  struct State {
    QuatOutput how;
    std::string rotation, vector, from, to;
    std::vector<std::string> rotations, conventions;
    std::vector<double> ts;
    int samples = 0;
    bool long_way = false;
  };
  auto state = std::make_shared<State>();
  const auto common = [state](CLI::App* verb) {
    verb->add_flag("--json", state->how.json, "Print JSON instead of text");
    verb->add_flag("--steps", state->how.steps, "Show the article's intermediate values");
  };

  auto* show = quat->add_subcommand("show", "Print a rotation as quaternion, axis-angle, matrix and Euler angles");
  show->add_option("rotation", state->rotation, "The rotation (see below)")->required();
  show->add_option("--euler", state->conventions, "Also print Euler angles in CONVENTION (repeatable, or 'all')");
  common(show);
  show->callback([state] {
    quat_show(parse_rotation(state->rotation), parse_conventions(state->conventions), state->how, std::cout);
  });

  auto* rotate = quat->add_subcommand("rotate", "Rotate a vector: q p q^-1 with p = (0, r)");
  rotate->add_option("rotation", state->rotation, "The rotation")->required();
  rotate->add_option("vector", state->vector, "The vector r as X,Y,Z")->required();
  common(rotate);
  rotate->callback([state] {
    quat_rotate(parse_rotation(state->rotation), parse_vec3(state->vector, "vector"), state->how, std::cout);
  });

  auto* compose = quat->add_subcommand("compose", "Compose rotations: first the first, then the next (q_tot = ... q2 q1)");
  compose->add_option("rotations", state->rotations, "Two or more rotations, in the order they happen")->required()->expected(2, -1);
  common(compose);
  compose->callback([state] {
    std::vector<RotationSpec> specs;
    for (const auto& r : state->rotations) specs.push_back(parse_rotation(r));
    quat_compose(specs, state->how, std::cout);
  });

  auto* sl = quat->add_subcommand("slerp", "Spherical linear interpolation between two rotations");
  sl->add_option("from", state->from, "The rotation at t = 0")->required();
  sl->add_option("to", state->to, "The rotation at t = 1")->required();
  sl->add_option("--t", state->ts, "Parameter values (repeatable; outside [0, 1] extrapolates)")->check(finite_number());
  sl->add_option("--samples", state->samples, "N evenly spaced values of t from 0 to 1 (2 to 100000)")->check(whole_number(2, 100000));
  sl->add_flag("--long-way", state->long_way, "Take the long arc (past 180°) instead of the short one");
  common(sl);
  sl->callback([state] {
    std::vector<double> ts = state->ts;
    for (int i = 0; i < state->samples; ++i) ts.push_back(double(i) / (state->samples - 1));
    if (ts.empty()) ts = {0.0, 0.25, 0.5, 0.75, 1.0};
    for (double t : ts)
      if (!std::isfinite(t)) throw InputError("--t: " + num(t) + " is not a finite number");
    quat_slerp(parse_rotation(state->from), parse_rotation(state->to), ts,
               state->long_way ? Arc::Longest : Arc::Shortest, state->how, std::cout);
  });
}

}  // namespace kaiten::cli
