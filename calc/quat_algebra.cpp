#include "quat_algebra.h"

#include <cstring>
#include <algorithm>
#include <iostream>
#include <tuple>
#include <vector>

#include "../math/interpolate.h"
#include "quat_text.h"

namespace kaiten::calc {

namespace {

// A word as the messages quote it: long ones cut (a 100,000-character operand is not echoed).
std::string in_quotes(std::string_view s) {
  return "'" + (s.size() > 60 ? std::string(s.substr(0, 60)) + "...' (" + std::to_string(s.size()) + " characters)" : std::string(s) + "'");
}

std::size_t count_of(std::string_view s, char c) { return std::size_t(std::count(s.begin(), s.end(), c)); }

// "(5 - 12 - 21 - 32)": the signed terms of one component of a product.
std::string terms(std::initializer_list<double> values) {
  const double scale = largest(values);
  std::string s = "(";
  bool first = true;
  for (double v : values) {
    const std::string n = num(std::abs(v), scale);
    s += first ? (v < 0 && n != "0" ? "-" + n : n) : (v < 0 && n != "0" ? " - " : " + ") + n;
    first = false;
  }
  return s + ")";
}

// How an operand reads in a formula: i, -1, 2.5 as they are; anything else in parentheses.
std::string written(const Quatd& q) {
  const std::string h = hamilton(q);
  return h.find(' ') == std::string::npos ? h : "(" + h + ")";
}
std::string written(const Operand& o) { return written(o.q); }

void print_result(std::ostream& out, const Quatd& q) {
  out << "  = " << hamilton(q) << "\n  = " << show_sv(q) << "\n";
}

// What a rotation token stands for, when one was given: said, never done silently.
void print_meanings(std::ostream& out, const std::vector<const Operand*>& operands) {
  for (const Operand* o : operands) {
    if (!o->rotation) continue;
    out << "  " << o->text << " = " << show_sv(o->q) << ", the rotation's unit quaternion";
    if (std::abs(o->given_norm - 1) > 1e-12) {
      std::string bare = o->text.rfind("q:", 0) == 0 ? o->text.substr(2) : std::string();
      out << " (as written |q| = " << num(o->given_norm, 0) << (bare.empty() ? "" : "; write " + bare + " for the number itself") << ")";
    }
    out << "\n";
  }
}

Json json_operand(const Operand& o) {
  // "quaternion" is what was written, in every verb; a rotation token also has the unit
  // quaternion it stands for, the value used.
  Json j = Json::object().set("text", o.text).set("quaternion", json_quat(o.rotation ? o.given : o.q));
  if (o.rotation) j.set("unit_quaternion", json_quat(o.q));
  return j;
}

void require_finite(const Quatd& q, const std::string& verb) {
  if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
    throw InputError(verb + ": the result overflows double precision (a component would pass ±1.8e308)");
}

// Fig. 5e term by term, then Fig. 6b's scalar/vector form, for one product a b.
void print_product_steps(std::ostream& out, const Quatd& a, const Quatd& b, bool first) {
  const auto [w1, x1, y1, z1] = a;
  const auto [w2, x2, y2, z2] = b;
  if (first)
    out << "  Fig. 5e: (w1 + x1 i + y1 j + z1 k)(w2 + x2 i + y2 j + z2 k)\n"
        << "    = (w1w2 - x1x2 - y1y2 - z1z2) + (w1x2 + x1w2 + y1z2 - z1y2)i\n"
        << "      + (w1y2 - x1z2 + y1w2 + z1x2)j + (w1z2 + x1y2 - y1x2 + z1w2)k\n";
  out << "    " << written(a) << " " << written(b) << "\n"
      << "    = " << terms({w1 * w2, -x1 * x2, -y1 * y2, -z1 * z2}) << " + " << terms({w1 * x2, x1 * w2, y1 * z2, -z1 * y2}) << "i\n"
      << "      + " << terms({w1 * y2, -x1 * z2, y1 * w2, z1 * x2}) << "j + " << terms({w1 * z2, x1 * y2, -y1 * x2, z1 * w2}) << "k\n"
      << "    = " << hamilton(a * b) << "\n";
  const Vec3d v1 = vector_part(a), v2 = vector_part(b);
  if (first) out << "  Fig. 6b: (w1, v1)(w2, v2) = (w1 w2 - v1·v2, w1 v2 + w2 v1 + v1 × v2)\n";
  out << "    w1 w2 - v1·v2 = " << num(w1 * w2) << " - " << num(dot(v1, v2)) << " = " << num(w1 * w2 - dot(v1, v2)) << "\n"
      << "    w1 v2 + w2 v1 + v1 × v2 = " << show(w1 * v2) << " + " << show(w2 * v1) << " + " << show(cross(v1, v2)) << " = "
      << show(w1 * v2 + w2 * v1 + cross(v1, v2)) << "\n";
}

}  // namespace

Operand parse_operand(std::string_view text) {
  Operand o;
  o.text = std::string(text);
  static const std::pair<const char*, Quatd> kUnits[] = {
      {"1", {1, 0, 0, 0}},   {"i", {0, 1, 0, 0}},   {"j", {0, 0, 1, 0}},   {"k", {0, 0, 0, 1}},
      {"-1", {-1, 0, 0, 0}}, {"-i", {0, -1, 0, 0}}, {"-j", {0, 0, -1, 0}}, {"-k", {0, 0, 0, -1}},
  };
  for (const auto& [name, q] : kUnits)
    if (text == name) return o.q = q, o;
  const std::string what = "quaternion " + in_quotes(text);
  if (text.find(':') != std::string_view::npos || text == "identity") {
    const RotationSpec r = parse_rotation(text);
    o.rotation = true;
    o.given = r.q;
    o.given_norm = norm(r.q);
    o.q = normalize(r.q);
    return o;
  }
  const std::size_t commas = count_of(text, ',');
  if (commas == 0) {
    const char c = text.empty() ? '\0' : text[0];
    if (text.empty() || !(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.'))
      throw InputError(what + " is not one: write 1, i, j, k (or -1, -i, -j, -k), a number, W,X,Y,Z, or a rotation (x:DEG, "
                              "axis:X,Y,Z:DEG, euler:CONVENTION:A,B,C, q:W,X,Y,Z)");
    return o.q = {parse_number(text, what), 0, 0, 0}, o;
  }
  if (commas != 3)
    throw InputError(what + " has " + std::to_string(commas + 1) + " numbers; a quaternion has 4, W,X,Y,Z (scalar first)" +
                     (commas == 2 ? ": a vector r is the pure quaternion 0,X,Y,Z" : ""));
  std::array<double, 4> v{};
  std::size_t start = 0;
  for (std::size_t n = 0; n < 4; ++n) {
    const std::size_t at = text.find(',', start);
    v[n] = parse_number(text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start), what);
    start = at + 1;
  }
  o.q = {v[0], v[1], v[2], v[3]};
  return o;
}

// q = m 2^e with the largest component of m in [0.5, 1): products of such stay near 1, so a
// chain of them neither over- nor underflows before its end (1e200 1e200 1e-200 is 1e200).
std::pair<Quatd, int> split_exponent(const Quatd& q) {
  const double big = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
  if (big == 0) return {q, 0};
  int e = 0;
  std::frexp(big, &e);
  return {{std::ldexp(q.w, -e), std::ldexp(q.x, -e), std::ldexp(q.y, -e), std::ldexp(q.z, -e)}, e};
}
Quatd with_exponent(const Quatd& m, long e, const std::string& verb) {
  const int k = int(std::clamp(e, -20000L, 20000L));
  const Quatd q{std::ldexp(m.w, k), std::ldexp(m.x, k), std::ldexp(m.y, k), std::ldexp(m.z, k)};
  require_finite(q, verb);
  if (q == Quatd{0, 0, 0, 0} && m != Quatd{0, 0, 0, 0})
    throw InputError(verb + ": the result underflows double precision (every component would be below 4.9e-324, and it is not 0)");
  return q;
}

// The value of mul, add or sub, with each partial result (partial[i]: the first i + 1 operands).
Quatd combine(const std::string& verb, const std::vector<Operand>& operands, std::vector<Quatd>& partial) {
  Quatd result = operands.front().q;
  partial = {result};
  if (verb == "mul") {
    auto [m, e] = split_exponent(result);
    long exponent = e;
    for (std::size_t i = 1; i < operands.size(); ++i) {
      const auto [mb, eb] = split_exponent(operands[i].q);
      const auto [mp, ep] = split_exponent(m * mb);
      m = mp, exponent += eb + ep;
      const int k = int(std::clamp(exponent, -20000L, 20000L));  // a step may lie beyond double; only the end must not
      partial.push_back({std::ldexp(m.w, k), std::ldexp(m.x, k), std::ldexp(m.y, k), std::ldexp(m.z, k)});
    }
    result = operands.size() > 1 ? with_exponent(m, exponent, verb) : result;
  } else {
    for (std::size_t i = 1; i < operands.size(); ++i) {
      result = verb == "add" ? result + operands[i].q : result - operands[i].q;
      partial.push_back(result);
    }
  }
  require_finite(result, verb);
  return result;
}

Quatd scaled(double s, const Quatd& q) {
  const auto [m, e] = split_exponent(q);
  int es = 0;
  const double ms = s == 0 ? 0 : std::frexp(s, &es);
  return with_exponent(ms * m, long(e) + es, "scale");
}

double dotted(const Quatd& a, const Quatd& b) {
  const auto [ma, ea] = split_exponent(a);
  const auto [mb, eb] = split_exponent(b);
  const double md = dot(ma, mb);
  const double d = md == 0 ? 0 : std::ldexp(md, int(std::clamp(long(ea) + eb, -20000L, 20000L)));
  if (!std::isfinite(d)) throw InputError("dot: the result overflows double precision");
  if (d == 0 && md != 0) throw InputError("dot: the result underflows double precision (below 4.9e-324, and it is not 0)");
  return d;
}

void quat_arithmetic(const std::string& verb, const std::vector<Operand>& operands, const QuatOutput& how, std::ostream& out) {
  std::vector<Quatd> partial;
  const Quatd result = combine(verb, operands, partial);
  if (how.json) {
    Json ops = Json::array();
    for (const Operand& o : operands) ops.push(json_operand(o));
    out << Json::object().set("verb", verb).set("operands", ops).set("result", json_quat(result)).dump() << "\n";
    return;
  }
  const char* joint = verb == "mul" ? " " : verb == "add" ? " + " : " - ";
  std::string formula;
  for (const Operand& o : operands) formula += (formula.empty() ? "" : joint) + written(o);
  out << formula << "\n";
  std::vector<const Operand*> all;
  for (const Operand& o : operands) all.push_back(&o);
  print_meanings(out, all);
  if (how.steps) {
    for (std::size_t i = 1; i < operands.size(); ++i) {
      const Quatd& a = partial[i - 1];
      const Quatd& b = operands[i].q;
      const auto finite = [](const Quatd& q) { return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z); };
      if (verb == "mul" && !(finite(a) && finite(b) && finite(a * b))) {
        out << "  (step " << i << " passes beyond double precision: kaiten multiplies with the powers of two kept apart, so only the end must fit)\n";
      } else if (verb == "mul") {
        print_product_steps(out, a, b, i == 1);
      } else {  // Fig. 5b: component by component
        const char* op = verb == "add" ? " + " : " - ";
        if (i == 1) out << "  Fig. 5b: component by component\n";
        out << "    = (" << num(a.w) << op << num(b.w) << ") + (" << num(a.x) << op << num(b.x) << ")i + (" << num(a.y) << op
            << num(b.y) << ")j + (" << num(a.z) << op << num(b.z) << ")k = " << hamilton(partial[i]) << "\n";
      }
    }
  }
  print_result(out, result);
}

void quat_scale(double s, const Operand& q, const QuatOutput& how, std::ostream& out) {
  const Quatd r = scaled(s, q.q);
  if (how.json) {
    out << Json::object().set("verb", "scale").set("scalar", s).set("operands", Json::array().push(json_operand(q))).set("result", json_quat(r)).dump()
        << "\n";
    return;
  }
  out << num(s) << " " << written(q) << "\n";
  print_meanings(out, {&q});
  if (how.steps)
    out << "  Fig. 5c: s q = (s w, s x, s y, s z) = (" << num(s) << " × " << num(q.q.w) << ", " << num(s) << " × " << num(q.q.x) << ", "
        << num(s) << " × " << num(q.q.y) << ", " << num(s) << " × " << num(q.q.z) << ")\n";
  print_result(out, r);
}

void quat_dot(const Operand& a, const Operand& b, const QuatOutput& how, std::ostream& out) {
  const double d = dotted(a.q, b.q);
  if (how.json) {
    out << Json::object().set("verb", "dot").set("operands", Json::array().push(json_operand(a)).push(json_operand(b))).set("result", d).dump() << "\n";
    return;
  }
  out << written(a) << " · " << written(b) << "\n";
  print_meanings(out, {&a, &b});
  if (how.steps) {
    out << "  w1w2 + x1x2 + y1y2 + z1z2 = " << terms({a.q.w * b.q.w, a.q.x * b.q.x, a.q.y * b.q.y, a.q.z * b.q.z}) << "\n";
    if (std::abs(norm(a.q) - 1) < 1e-12 && std::abs(norm(b.q) - 1) < 1e-12)
      out << "  both are unit: the dot is cos Ω, Ω = " << deg(std::acos(std::clamp(d, -1.0, 1.0)))
          << " the angle between them as 4-vectors (half the turn between the rotations)\n";
  }
  out << "  = " << num(d) << "\n";
}

// conj, inv, normalize, exp or log of one operand (norm is a number: |q| as the real quaternion).
Quatd unary(const std::string& verb, const Operand& q) {
  const Quatd& a = q.q;
  if ((verb == "inv" || verb == "normalize" || verb == "log") && norm(a) == 0)
    throw InputError(verb + ": " + in_quotes(q.text) + " is 0, which has " +
                     (verb == "inv" ? "no inverse (q̄ / |q|² divides by 0)" : verb == "log" ? "no logarithm" : "no direction to normalize to"));
  Quatd r{norm(a), 0, 0, 0};
  if (verb == "conj") r = conjugate(a);
  if (verb == "inv") r = inverse(a);
  if (verb == "normalize") r = normalize(a);
  if (verb == "exp") r = exp(a);
  if (verb == "log") r = log(a);
  require_finite(r, verb);
  return r;
}

void quat_unary(const std::string& verb, const Operand& q, const QuatOutput& how, std::ostream& out) {
  const Quatd& a = q.q;
  const double n2 = norm_squared(a), n = norm(a);
  const bool scalar = verb == "norm";
  const Quatd r = scalar ? Quatd{n, 0, 0, 0} : unary(verb, q);
  if (scalar && !std::isfinite(n)) throw InputError("norm: |q| = " + norm_text(a) + " is beyond double precision (1.8e308)");
  if (how.json) {
    Json j = Json::object().set("verb", verb).set("operands", Json::array().push(json_operand(q)));
    if (scalar) j.set("result", n);
    else j.set("result", json_quat(r));
    out << j.dump() << "\n";
    return;
  }
  const std::string x = written(q);
  out << (verb == "conj" ? "conj " : verb == "inv" ? "inv " : verb == "norm" ? "|" : verb + " ") << x << (scalar ? "|" : "") << "\n";
  print_meanings(out, {&q});
  if (how.steps) {
    const double big = std::max({std::abs(a.w), std::abs(a.x), std::abs(a.y), std::abs(a.z)});
    const std::string squares = "sqrt(" + num(a.w, big) + "² + " + num(a.x, big) + "² + " + num(a.y, big) + "² + " + num(a.z, big) + "²)";
    const std::string n2_text = norm_text(a, true);
    if (verb == "conj") out << "  Fig. 7c: q̄ = w - xi - yj - zk, the vector part negated\n";
    if (verb == "norm") out << "  Fig. 7a: |q| = sqrt(w² + x² + y² + z²) = " << squares << " = sqrt(" << n2_text << ")\n";
    if (verb == "normalize")
      out << "  Fig. 7a: |q| = " << squares << " = " << norm_text(a) << "\n  Fig. 7b: q / |q| = " << show_sv(a) << " / " << norm_text(a) << "\n";
    if (verb == "inv")
      out << "  Fig. 7c: q̄ = " << show_sv(conjugate(a)) << "\n"
          << "  Fig. 7a: |q|² = w² + x² + y² + z² = " << n2_text << (squared_length_unreliable(n2) ? "   (beyond double: computed with q scaled by its largest component)" : "") << "\n"
          << "  Fig. 7f: q⁻¹ = q̄ / |q|² = " << show_sv(r) << "\n"
          << "  check (Figs 7d-e): q q⁻¹ = " << hamilton(a * r) << ", q⁻¹ q = " << hamilton(r * a) << "\n";
    if (verb == "exp") {
      const double len = length(vector_part(a));
      out << "  exp(w, v) = e^w (cos|v|, sin|v| v/|v|):  e^w = " << num(std::exp(a.w)) << ",  |v| = " << num(len) << "\n";
    }
    if (verb == "log")
      out << "  log q = (ln|q|, θ v/|v|), θ = atan2(|v|, w):  ln|q| = " << num(std::log(n)) << ",  θ = "
          << deg(std::atan2(length(vector_part(a)), a.w)) << "\n";
  }
  if (scalar) {
    out << "  = " << num(n) << "\n";
    return;
  }
  print_result(out, r);
}

void quat_pow(const Operand& q, double t, const QuatOutput& how, std::ostream& out) {
  if (norm(q.q) == 0 && t <= 0) throw InputError("pow: 0^" + num(t, 0) + " is not defined (0 has no logarithm, and no inverse)");
  const bool real = vector_part(q.q) == Vec3d{};
  if (!real && std::abs(t) > 1e6)
    throw InputError("pow: t = " + num(t, 0) + ": beyond ±1e6 the angle t θ keeps too few digits for a turn to mean anything");
  Quatd r;
  if (norm(q.q) == 0) r = {0, 0, 0, 0};
  else if (real && q.q.w > 0) r = {std::pow(q.q.w, t), 0, 0, 0};  // a positive real: exactly as std::pow
  else r = pow(q.q, t);
  require_finite(r, "pow");
  if (how.json) {
    out << Json::object().set("verb", "pow").set("exponent", t).set("operands", Json::array().push(json_operand(q))).set("result", json_quat(r)).dump()
        << "\n";
    return;
  }
  out << written(q) << "^" << num(t, 0) << "\n";
  print_meanings(out, {&q});
  if (how.steps && norm(q.q) != 0) {
    const Quatd l = log(q.q);
    out << "  q^t = exp(t log q):  log q = " << show_sv(l) << ",  t log q = " << show_sv(t * l) << "\n";
    if (std::abs(norm(q.q) - 1) < 1e-12) {
      const auto aa = to_axis_angle(q.q);
      out << "  q is unit: q^t turns about the same axis by t times the angle, " << num(t) << " × " << deg(aa.angle) << "\n";
    }
  }
  print_result(out, r);
}

void quat_table(const QuatOutput& how, std::ostream& out) {
  const Quatd units[4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  const char* names[4] = {"1", "i", "j", "k"};
  if (how.json) {
    Json rows = Json::array();
    for (const Quatd& a : units) {
      Json row = Json::array();
      for (const Quatd& b : units) row.push(hamilton(a * b));
      rows.push(row);
    }
    out << Json::object().set("verb", "table").set("labels", Json::array().push("1").push("i").push("j").push("k")).set("rows", rows).dump() << "\n";
    return;
  }
  out << "row × column (Fig. 4b), each product computed:\n\n     ";
  for (const char* n : names) out << "   " << std::string(2 - std::strlen(n), ' ') << n;
  out << "\n";
  for (int r = 0; r < 4; ++r) {
    out << "  " << std::string(2 - std::strlen(names[r]), ' ') << names[r] << " ";
    for (int c = 0; c < 4; ++c) {
      const std::string p = hamilton(units[r] * units[c]);
      out << "   " << std::string(2 - std::min<std::size_t>(2, p.size()), ' ') << p;
    }
    out << "\n";
  }
  out << "\ni² = j² = k² = ijk = -1; ij = k but ji = -k: the product does not commute\n";
}

// ---- Routes on the globe ----

Place parse_place(std::string_view text) {
  Place p;
  p.text = std::string(text);
  const std::string what = "place " + in_quotes(text);
  const std::size_t comma = text.find(',');
  if (comma == std::string_view::npos || count_of(text, ',') != 1)
    throw InputError(what + ": expected LAT,LON in degrees (north and east positive), e.g. 35.68,139.69 for Tokyo");
  p.lat = parse_number(text.substr(0, comma), what + " latitude");
  p.lon = parse_number(text.substr(comma + 1), what + " longitude");
  if (p.lat < -90 || p.lat > 90) {
    char shown[40];
    std::snprintf(shown, sizeof shown, "%.17g", p.lat);
    throw InputError(what + ": latitude " + shown + " is not from -90 to 90");
  }
  p.lon = std::remainder(p.lon, 360.0);  // exact: any longitude names a meridian in (-180, 180]
  if (p.lon == -180) p.lon = 180;
  return p;
}

namespace {

constexpr double kEarthRadiusKm = 6371.0;  // the mean radius (IUGG)

Vec3d direction_of(double lat_deg, double lon_deg) {
  const double lat = radians(lat_deg), lon = radians(lon_deg);
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}
std::pair<double, double> lat_lon_of(const Vec3d& p) {
  const double lon = degrees(std::atan2(p.y, p.x));
  return {degrees(std::atan2(p.z, std::hypot(p.x, p.y))), lon == -180 ? 180 : lon};
}
double arc_between(const Vec3d& a, const Vec3d& b) { return detail::unit_angle(length(a - b), length(a + b)); }

}  // namespace

void quat_route(const Place& from, const Place& to, int samples, const QuatOutput& how, std::ostream& out) {
  const Vec3d a = direction_of(from.lat, from.lon), b = direction_of(to.lat, to.lon);
  double arc = arc_between(a, b);
  if (arc < 1e-12) arc = 0;  // one place (at a pole, every longitude is one place): rounding, not distance
  // The straight line on the map: latitude and longitude each interpolated, longitude the
  // shorter way round (across the 180° meridian when that is shorter), as a map draws it.
  const double dlon = std::remainder(to.lon - from.lon, 360.0);
  const auto map_point = [&](double t) { return direction_of(from.lat + t * (to.lat - from.lat), from.lon + t * dlon); };
  constexpr int kSteps = 100000;
  double map_arc = 0;
  Vec3d prev = a;
  for (int i = 1; i <= kSteps; ++i) {
    const Vec3d p = map_point(double(i) / kSteps);
    map_arc += arc_between(prev, p);
    prev = p;
  }
  if (map_arc < 1e-12) map_arc = 0;
  const auto km = [](double radians_value) { return radians_value * kEarthRadiusKm; };
  struct Sample {
    double t, gc_lat, gc_lon, map_lat, map_lon;
  };
  std::vector<Sample> table;
  for (int i = 0; i < samples; ++i) {
    const double t = samples == 1 ? 0 : double(i) / (samples - 1);
    const auto [glat, glon] = lat_lon_of(slerp(a, b, t));
    const auto [mlat, mlon] = lat_lon_of(map_point(t));
    table.push_back({t, glat, glon, mlat, mlon});
  }
  if (how.json) {
    Json rows = Json::array();
    for (const Sample& s : table)
      rows.push(Json::object()
                    .set("t", s.t)
                    .set("great_circle", Json::numbers(std::array{s.gc_lat, s.gc_lon}))
                    .set("straight_on_map", Json::numbers(std::array{s.map_lat, s.map_lon})));
    out << Json::object()
               .set("from", Json::numbers(std::array{from.lat, from.lon}))
               .set("to", Json::numbers(std::array{to.lat, to.lon}))
               .set("earth_radius_km", kEarthRadiusKm)
               .set("great_circle_deg", degrees(arc))
               .set("great_circle_km", km(arc))
               .set("straight_on_map_deg", degrees(map_arc))
               .set("straight_on_map_km", km(map_arc))
               .set("long_way_deg", 360 - degrees(arc))
               .set("long_way_km", km(2 * pi<double> - arc))
               .set("samples", rows)
               .dump()
        << "\n";
    return;
  }
  const auto km_text = [&](double r) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f km", km(r));
    return std::string(buf);
  };
  out << "route from " << num(from.lat) << "," << num(from.lon) << " to " << num(to.lat) << "," << num(to.lon)
      << "   (latitude, longitude in degrees; the earth a sphere of radius 6371 km)\n";
  if (how.steps)
    out << "  p = (cos lat cos lon, cos lat sin lon, sin lat):  p1 = " << show(a) << ",  p2 = " << show(b) << "\n"
        << "  Ω = 2 atan2(|p1 - p2|, |p1 + p2|) = " << deg(arc) << "; the great circle is slerp(p1, p2, t) (Fig. 13)\n";
  out << "great circle  " << deg(arc) << " of arc = " << km_text(arc) << "   (slerp: the shortest way)\n";
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.3g", arc > 0 ? map_arc / arc : 1.0);
  out << "on the map    " << deg(map_arc) << " = " << km_text(map_arc) << ", ×" << ratio
      << " the great circle   (latitude and longitude each interpolated, the Euler-angle way)\n";
  if (arc > 0) out << "long way      " << deg(2 * pi<double> - arc) << " = " << km_text(2 * pi<double> - arc) << "   (the rest of the same great circle)\n";
  else out << "long way      none: the two are one place\n";
  if (samples > 0) {
    out << "  t        great circle (lat, lon)   on the map (lat, lon)\n";
    for (const Sample& s : table) {
      char line[160];
      std::snprintf(line, sizeof line, "  %-8s (%8.3f, %8.3f)       (%8.3f, %8.3f)\n", num(s.t).c_str(), s.gc_lat, s.gc_lon, s.map_lat, s.map_lon);
      out << line;
    }
  }
}

Value evaluate(std::string_view expression) {
  std::vector<std::string> words;
  for (std::size_t at = 0; at < expression.size();) {
    const std::size_t start = expression.find_first_not_of(' ', at);
    if (start == std::string_view::npos) break;
    const std::size_t end = std::min(expression.find(' ', start), expression.size());
    words.emplace_back(expression.substr(start, end - start));
    at = end;
  }
  const std::string form = "mul, add or sub A B [C ...], scale S Q, dot A B, or conj, inv, norm or normalize Q";
  if (words.empty()) throw InputError("an empty calculation: write " + form);
  const std::string verb = words.front();
  std::vector<Operand> operands;
  const std::size_t first = verb == "scale" ? 2 : 1;
  for (std::size_t i = first; i < words.size(); ++i) operands.push_back(parse_operand(words[i]));
  const auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError("'" + std::string(expression) + "': " + verb + " takes " + what);
  };
  if (verb == "mul" || verb == "add" || verb == "sub") {
    need(operands.size() >= 2, "two or more quaternions");
    std::vector<Quatd> partial;
    return {false, 0, combine(verb, operands, partial)};
  }
  if (verb == "scale") {
    need(words.size() == 3, "a number and a quaternion, scale S Q");
    const Operand s = parse_operand(words[1]);
    need(!s.rotation && vector_part(s.q) == Vec3d{}, "a number first, scale S Q");
    return {false, 0, scaled(s.q.w, operands.front().q)};
  }
  if (verb == "dot") {
    need(operands.size() == 2, "two quaternions");
    return {true, dotted(operands[0].q, operands[1].q), {}};
  }
  if (verb == "conj" || verb == "inv" || verb == "norm" || verb == "normalize") {
    need(operands.size() == 1, "one quaternion");
    const Quatd r = unary(verb, operands.front());
    return {verb == "norm", r.w, r};
  }
  throw InputError("'" + std::string(expression) + "': unknown calculation '" + verb + "' (" + form + ")");
}

}  // namespace kaiten::calc
