// `kaiten quat`: the command line of the quaternion calculator (calc/quat_verbs.h and
// calc/quat_algebra.h): options and operands in, one calc call, its text out.
#include "quat_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "arguments.h"
#include "calc/quat_algebra.h"
#include "calc/quat_text.h"
#include "calc/quat_verbs.h"

namespace kaiten::cli {

using namespace calc;

namespace {

// A direction for slerp: X,Y or X,Y,Z, no colon (a rotation token always has one).
bool is_direction(const std::string& text) {
  const auto commas = std::count(text.begin(), text.end(), ',');
  return text.find(':') == std::string::npos && (commas == 1 || commas == 2);
}
Vec3d parse_direction(const std::string& text, const char* which) {
  const std::string what = std::string(which) + " '" + text + "'";
  Vec3d v;
  if (std::count(text.begin(), text.end(), ',') == 1) {
    const std::size_t comma = text.find(',');
    v = {parse_number(std::string_view(text).substr(0, comma), what), parse_number(std::string_view(text).substr(comma + 1), what), 0};
  } else {
    v = parse_vec3(text, what);
  }
  if (v == Vec3d{}) throw InputError(what + ": the zero vector has no direction");
  if (!std::isfinite(length(v))) throw InputError(what + ": its length overflows double precision");
  return v;
}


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


// The algebra verbs (calc/quat_algebra.h): mul, add, ..., table, route.
void add_quat_algebra_verbs(CLI::App& quat) {
  struct State {
    QuatOutput how;
    std::vector<std::string> operands;
    std::string a, b, scalar, exponent;
    int samples = 0;
  };
  auto state = std::make_shared<State>();
  const auto common = [state](CLI::App* verb) {
    verb->add_flag("--json", state->how.json, "Print JSON instead of text");
    verb->add_flag("--steps", state->how.steps, "Show the article's intermediate values");
  };
  const auto many = [&](const char* name, const char* what) {
    auto* verb = quat.add_subcommand(name, what);
    verb->add_option("operands", state->operands, "Two or more quaternions (1, i, j, k, -i, 2.5, W,X,Y,Z, or a rotation)")->required()->expected(2, -1);
    common(verb);
    verb->callback([state, n = std::string(name)] {
      std::vector<Operand> ops;
      for (const auto& t : state->operands) ops.push_back(parse_operand(t));
      quat_arithmetic(n, ops, state->how, std::cout);
    });
  };
  many("mul", "The product in written order: mul A B C = A B C (i j = k); no normalization");
  many("add", "The sum (Fig. 5b)");
  auto* sub = quat.add_subcommand("sub", "The difference A - B (Fig. 5b)");
  sub->add_option("a", state->a, "A")->required();
  sub->add_option("b", state->b, "B")->required();
  common(sub);
  sub->callback([state] { quat_arithmetic("sub", {parse_operand(state->a), parse_operand(state->b)}, state->how, std::cout); });

  auto* scale = quat.add_subcommand("scale", "A number times a quaternion (Fig. 5c)");
  scale->add_option("s", state->scalar, "The number S")->required();
  scale->add_option("q", state->a, "The quaternion Q")->required();
  common(scale);
  scale->callback([state] { quat_scale(parse_number(state->scalar, "scale S"), parse_operand(state->a), state->how, std::cout); });

  auto* dt = quat.add_subcommand("dot", "The dot product of two quaternions as 4-vectors");
  dt->add_option("a", state->a, "A")->required();
  dt->add_option("b", state->b, "B")->required();
  common(dt);
  dt->callback([state] { quat_dot(parse_operand(state->a), parse_operand(state->b), state->how, std::cout); });

  const std::pair<const char*, const char*> unary[] = {
      {"conj", "The conjugate q̄ = w - xi - yj - zk (Fig. 7c)"},
      {"inv", "The inverse q⁻¹ = q̄ / |q|² of any non-zero quaternion (Fig. 7f)"},
      {"norm", "The norm |q| (Fig. 7a)"},
      {"normalize", "q / |q| (Fig. 7b)"},
      {"exp", "The exponential exp(w, v) = e^w (cos|v|, sin|v| v/|v|)"},
      {"log", "The logarithm (ln|q|, θ v/|v|)"},
  };
  for (const auto& [name, what] : unary) {
    auto* verb = quat.add_subcommand(name, what);
    verb->add_option("q", state->a, "The quaternion")->required();
    common(verb);
    verb->callback([state, n = std::string(name)] { quat_unary(n, parse_operand(state->a), state->how, std::cout); });
  }
  auto* pw = quat.add_subcommand("pow", "q^t = exp(t log q)");
  pw->add_option("q", state->a, "The quaternion Q")->required();
  pw->add_option("t", state->exponent, "The exponent T")->required();
  common(pw);
  pw->callback([state] { quat_pow(parse_operand(state->a), parse_number(state->exponent, "pow T"), state->how, std::cout); });

  auto* table = quat.add_subcommand("table", "The multiplication table of 1, i, j, k (Fig. 4b), computed");
  common(table);
  table->callback([state] { quat_table(state->how, std::cout); });

  auto* route = quat.add_subcommand("route", "The great circle between two places against the straight line on the map");
  route->add_option("from", state->a, "LAT,LON in degrees (north and east positive)")->required();
  route->add_option("to", state->b, "LAT,LON")->required();
  route->add_option("--samples", state->samples, "Also list N points along both routes (2 to 10000)")->check(whole_number(2, 10000));
  common(route);
  route->callback([state] { quat_route(parse_place(state->a), parse_place(state->b), state->samples, state->how, std::cout); });
}


}  // namespace

void add_quat_command(CLI::App& app) {
  auto* quat = app.add_subcommand("quat", "Quaternion calculator: rotations (show, rotate, compose, slerp, route) and numbers (mul, add, inv, ...)");
  quat->require_subcommand(1);
  quat->footer(
      "ROTATION is one token:\n"
      "  identity | x:DEG | y:DEG | z:DEG | axis:X,Y,Z:DEG | euler:CONVENTION:A,B,C | q:W,X,Y,Z\n"
      "CONVENTION is intrinsic-ABC or extrinsic-ABC (A, B, C from X, Y, Z), e.g. intrinsic-ZYX.\n"
      "A quaternion as a number (mul, add, sub, scale, dot, conj, inv, norm, normalize, exp, log, pow):\n"
      "  1 | i | j | k | -1 | -i | -j | -k | a number | W,X,Y,Z | a ROTATION (its unit quaternion)\n"
      "Angles are in degrees. Examples: kaiten quat rotate axis:0,0,1:90 1,0,0 --steps;  kaiten quat mul i j");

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
  show->add_flag("--matrices", state->how.matrices, "Also print L(q), R(q) (Fig. 11b-c, both layouts) and the 4 x 4 matrix (Fig. 11d)");
  common(show);
  show->callback([state] {
    const RotationSpec r = parse_rotation(state->rotation);
    quat_show(r, parse_conventions(state->conventions), state->how, std::cout);
  });

  auto* rotate = quat->add_subcommand("rotate", "Rotate a vector: q p q^-1 with p = (0, r); a chain of rotations turns first by the first");
  rotate->add_option("rotations_and_vector", state->rotations, "One or more rotations, then the vector r as X,Y,Z")->required()->expected(2, -1);
  common(rotate);
  rotate->callback([state] {
    std::vector<RotationSpec> specs;
    for (std::size_t i = 0; i + 1 < state->rotations.size(); ++i) specs.push_back(parse_rotation(state->rotations[i]));
    const Vec3d r = parse_vec3(state->rotations.back(), "vector");
    quat_rotate(specs, r, state->how, std::cout);
  });

  auto* compose = quat->add_subcommand("compose", "Compose rotations: first the first, then the next (q_tot = ... q2 q1)");
  compose->add_option("rotations", state->rotations, "Two or more rotations, in the order they happen")->required()->expected(2, -1);
  common(compose);
  compose->callback([state] {
    std::vector<RotationSpec> specs;
    for (const auto& r : state->rotations) specs.push_back(parse_rotation(r));
    quat_compose(specs, state->how, std::cout);
  });

  auto* sl = quat->add_subcommand("slerp", "Spherical linear interpolation between two rotations, or two directions X,Y,Z (Fig. 13)");
  sl->add_option("from", state->from, "The rotation (or direction) at t = 0")->required();
  sl->add_option("to", state->to, "The rotation (or direction) at t = 1")->required();
  sl->add_option("--t", state->ts, "Parameter values (repeatable; outside [0, 1] extrapolates)")->check(finite_number());
  sl->add_option("--samples", state->samples, "N evenly spaced values of t from 0 to 1 (2 to 100000)")->check(whole_number(2, 100000));
  sl->add_flag("--long-way", state->long_way, "Take the long arc (past 180°) instead of the short one");
  common(sl);
  sl->callback([state] {
    std::vector<double> ts = state->ts;
    for (int i = 0; i < state->samples; ++i) ts.push_back(double(i) / (state->samples - 1));
    if (ts.empty()) ts = {0.0, 0.25, 0.5, 0.75, 1.0};
    for (double t : ts) {
      if (!std::isfinite(t)) throw InputError("--t: " + num(t) + " is not a finite number");
      if (std::abs(t) > 1e6) throw InputError("--t: " + num(t, 0) + " is beyond ±1e6, where the angle t Ω keeps too few digits for the turn to mean anything");
    }
    std::sort(ts.begin(), ts.end());  // in ascending t, whatever order --t and --samples gave them in
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    // Two directions (Fig. 13's p1, p2) or two rotations; the first token is read first, so
    // an error names it.
    const bool from_vector = is_direction(state->from), to_vector = is_direction(state->to);
    if (from_vector && to_vector) {
      if (state->long_way) throw InputError("--long-way: between directions slerp takes the great circle's shorter arc; the long way is for rotations");
      quat_slerp_directions(parse_direction(state->from, "from"), parse_direction(state->to, "to"), state->from, state->to, ts, state->how,
                            std::cout);
      return;
    }
    if (from_vector != to_vector)
      throw InputError("slerp: '" + (from_vector ? state->from : state->to) + "' is a direction and '" + (from_vector ? state->to : state->from) +
                       "' a rotation: give two directions (X,Y,Z) or two rotations");
    const RotationSpec from = parse_rotation(state->from);
    const RotationSpec to = parse_rotation(state->to);
    quat_slerp(from, to, ts, state->long_way ? Arc::Longest : Arc::Shortest, state->how, std::cout);
  });

  add_quat_algebra_verbs(*quat);
}

}  // namespace kaiten::cli
