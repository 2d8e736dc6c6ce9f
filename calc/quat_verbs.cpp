#include "quat_verbs.h"

#include <cstdio>
#include <algorithm>
#include <iostream>
#include <tuple>
#include <vector>

#include "../math/metrics.h"
#include "../renderer/io/json.h"
#include "quat_algebra.h"
#include "quat_text.h"

namespace kaiten::calc {

namespace {

// The unit quaternion the calculator rotates with: a q:W,X,Y,Z token may be non-unit.
Quatd unit(const RotationSpec& r) { return normalize(r.q); }

Vec3d euler_radians(const Vec3d& d) { return {radians(d.x), radians(d.y), radians(d.z)}; }
Vec3d euler_turn_radians(const Vec3d& d) { return {turn_radians(d.x), turn_radians(d.y), turn_radians(d.z)}; }

std::string axis_name(Axis a) { return std::string(1, char('X' + static_cast<int>(a))); }

// How the rotation token becomes a quaternion, in the article's words.
void print_construction_steps(const RotationSpec& r, std::ostream& out) {
  switch (r.kind) {
    case RotationSpec::Kind::Identity:
      out << "  identity: q = (1, <0, 0, 0>)\n";
      break;
    case RotationSpec::Kind::AxisAngle: {
      const Vec3d n = normalize(r.axis);
      const double half = turn_radians(r.angle_deg) / 2;
      out << "  Fig. 10f: q = (cos θ/2, sin θ/2 n)\n"
          << "  n = " << show(n) << ",  θ = " << num(r.angle_deg) << "°,  θ/2 = " << num(r.angle_deg / 2) << "°\n"
          << "  cos θ/2 = " << num(std::cos(half)) << ",  sin θ/2 = " << num(std::sin(half)) << "\n"
          << "  q = " << show_sv(r.q) << "\n";
      break;
    }
    case RotationSpec::Kind::Euler: {
      const EulerConvention& c = r.convention;
      const Vec3d a = euler_turn_radians(r.euler_deg);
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
      out << "  Fig. 7a: |q| = sqrt(w² + x² + y² + z²) = " << norm_text(r.q) << "\n";
      if (std::abs(n - 1) > 1e-12)
        out << "  Fig. 7b: normalize(q) = q / |q| = " << show(unit(r)) << "  (q is not unit: the rotation is this one's)\n";
      break;
    }
  }
}

// Fig. 11d's entries from q as given. They are quadratic in q, so a non-unit q gives the
// rotation matrix times |q|²: the raw entries are printed, then the entries divided by |q|²
// (those of the unit q / |q|, the matrix shown).
void print_matrix_steps(const Quatd& q, std::ostream& out) {
  const auto [w, x, y, z] = q;
  const double n2 = norm_squared(q);
  const bool unit_q = std::abs(n2 - 1) <= 1e-12;
  if (squared_length_unreliable(n2)) {  // |q|² over- or underflows: the raw entries have no digits left
    const Quatd u = normalize(q);
    out << "  Fig. 11d: q as given is too " << (n2 > 1 ? "large" : "small") << " for its entries in double (|q|² = " << norm_text(q, true)
        << "); from the unit q / |q|:\n   ";
    const auto [w, x, y, z] = u;
    const double e[9] = {w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z), w * w - x * x + y * y - z * z,
                         2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z};
    for (int k = 0; k < 9; ++k) out << " m" << k / 3 << k % 3 << " = " << num(e[k]) << (k < 8 ? "," : "\n");
    return;
  }
  const double e[9] = {w * w + x * x - y * y - z * z, 2 * (x * y - w * z),           2 * (x * z + w * y),
                       2 * (x * y + w * z),           w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
                       2 * (x * z - w * y),           2 * (y * z + w * x),           w * w - x * x - y * y + z * z};
  const char* formula[9] = {"w² + x² - y² - z²", "2(xy - wz)", "2(xz + wy)", "2(xy + wz)", "w² - x² + y² - z²",
                            "2(yz - wx)",        "2(xz - wy)", "2(yz + wx)", "w² - x² - y² + z²"};
  out << "  Fig. 11d with q as " << (unit_q ? "given (unit)" : "given, not unit (|q|² = " + num(n2, 0) + ")") << ":\n";
  for (int r = 0; r < 3; ++r) {
    out << "   ";
    for (int c = 0; c < 3; ++c) out << " m" << r << c << " = " << formula[r * 3 + c] << " = " << num(e[r * 3 + c], n2) << (c < 2 ? "," : "\n");
  }
  if (!unit_q) {
    out << "  divided by |q|² = " << num(n2, 0) << " (the matrix of the unit q / |q|):\n   ";
    for (int k = 0; k < 9; ++k) out << " m" << k / 3 << k % 3 << " = " << num(e[k] / n2) << (k < 8 ? "," : "\n");
  }
}

// L(q) and R(q) (Fig. 11b, 11c): q p = L(q) p and p q = R(q) p, each column the product with
// one of 1, i, j, k (computed, not typed), in the article's layout (x, y, z, w) and in
// kaiten's (w, x, y, z); then Fig. 11d's 4 x 4 matrix L(q) R(q⁻¹), the rotation p -> q p q⁻¹,
// which needs no normalization (q⁻¹ is the true inverse).
void print_multiplication_matrices(const Quatd& q, std::ostream& out, Json* json) {
  const Quatd basis[4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  Mat4d left_w, right_w;  // w-first: column c is q e_c (or e_c q) as (w, x, y, z)
  for (std::size_t c = 0; c < 4; ++c) {
    const Quatd l = q * basis[c], r = basis[c] * q;
    left_w.cols[c] = {l.w, l.x, l.y, l.z};
    right_w.cols[c] = {r.w, r.x, r.y, r.z};
  }
  // The article's layout: index 0-2 = x, y, z, index 3 = w.
  const auto article = [](const Mat4d& m) {
    const std::size_t from[4] = {1, 2, 3, 0};  // article index -> w-first index
    Mat4d a;
    for (std::size_t r = 0; r < 4; ++r)
      for (std::size_t c = 0; c < 4; ++c) a(r, c) = m(from[r], from[c]);
    return a;
  };
  Mat4d right_inv_w;
  const Quatd qi = inverse(normalize(q));  // L(q) R(q⁻¹) = L(u) R(u⁻¹), u = q / |q|: no |q|² to over- or underflow
  for (std::size_t c = 0; c < 4; ++c) {
    const Quatd r = basis[c] * qi;
    right_inv_w.cols[c] = {r.w, r.x, r.y, r.z};
  }
  Mat4d left_unit;
  for (std::size_t c = 0; c < 4; ++c) {
    const Quatd l = normalize(q) * basis[c];
    left_unit.cols[c] = {l.w, l.x, l.y, l.z};
  }
  const Mat4d rotation = article(left_unit * right_inv_w);
  if (json) {
    json->set("left_matrix_xyzw", json_rows(article(left_w), 4)).set("right_matrix_xyzw", json_rows(article(right_w), 4));
    json->set("left_matrix_wxyz", json_rows(left_w, 4)).set("right_matrix_wxyz", json_rows(right_w, 4));
    json->set("matrix4_xyzw", json_rows(rotation, 4));
    return;
  }
  print_matrix(out, label("L(q)"), article(left_w), 4, "Fig. 11b, the article's layout (x, y, z, w): L(q) p = q p");
  print_matrix(out, label("R(q)"), article(right_w), 4, "Fig. 11c, the article's layout (x, y, z, w): R(q) p = p q");
  print_matrix(out, label("L(q)"), left_w, 4, "kaiten's layout (w, x, y, z)");
  print_matrix(out, label("R(q)"), right_w, 4, "kaiten's layout (w, x, y, z)");
  print_matrix(out, label("4x4"), rotation, 4, "Fig. 11d: L(q) R(q⁻¹) = L(u) R(u⁻¹) with u = q / |q|, p -> q p q⁻¹, layout (x, y, z, w)");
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
                 .set("matrix", json_rows(m, 3))
                 .set("euler", euler);
    if (how.matrices) print_multiplication_matrices(rotation.q, out, &j);
    out << j.dump() << "\n";
    return;
  }
  out << label("rotation") << rotation.text << "\n";
  if (how.steps) print_construction_steps(rotation, out);
  out << label("quaternion") << "(w, x, y, z) = " << show(rotation.q) << "   |q| = " << norm_text(rotation.q) << "\n";
  if (std::abs(norm(rotation.q) - 1) > 1e-12)
    out << label("unit") << "q / |q| = " << show(q) << "   (the rotation below is this one's)\n";
  out << label("axis-angle") << deg(aa.angle) << " about " << show(aa.axis) << "\n";
  if (how.steps) print_matrix_steps(rotation.q, out);
  print_matrix(out, label("matrix"), m, 3);
  if (how.matrices) print_multiplication_matrices(rotation.q, out, nullptr);
  for (const auto& c : conventions) print_euler(q, c, out);
  if (conventions.empty())
    out << label("euler") << "(name a convention: --euler intrinsic-ZYX, or --euler all)\n";
}

Json json_rotation(const RotationSpec& r) {
  return Json::object().set("rotation", r.text).set("quaternion", json_quat(r.q)).set("unit_quaternion", json_quat(unit(r)));
}

// Said wherever a rotation token's quaternion is not unit: the rotation is its q / |q|.
void print_normalized(const RotationSpec& r, std::ostream& out) {
  const double n = norm(r.q);
  if (std::abs(n - 1) > 1e-12)
    out << "  " << r.text << " is not unit (|q| = " << norm_text(r.q) << "): its rotation is q / |q| = " << show(unit(r)) << "\n";
}

void quat_rotate(const RotationSpec& rotation, const Vec3d& r, const QuatOutput& how, std::ostream& out) {
  quat_rotate(std::vector<RotationSpec>{rotation}, r, how, out);
}

void quat_rotate(const std::vector<RotationSpec>& rotations, const Vec3d& r_given, const QuatOutput& how, std::ostream& out) {
  // Turned as r / 2^k and scaled back (exactly: a power of two), so a vector near the ends
  // of the range turns as well as (1, 0, 0); only the answer must fit.
  const double big = std::max({std::abs(r_given.x), std::abs(r_given.y), std::abs(r_given.z)});
  int k = 0;
  if (big > 0) std::frexp(big, &k);
  const auto back = [k](const Vec3d& v) { return Vec3d{std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k)}; };
  const auto back_q = [k](const Quatd& v) { return Quatd{std::ldexp(v.w, k), std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k)}; };
  const Vec3d r{std::ldexp(r_given.x, -k), std::ldexp(r_given.y, -k), std::ldexp(r_given.z, -k)};
  Quatd q;  // first the first, then the next: q = qn ... q2 q1
  for (const RotationSpec& spec : rotations) q = unit(spec) * q;
  q = normalize(q);
  const Quatd p = back_q(Quatd::pure(r));         // Fig. 10a: the vector as a pure quaternion
  const Quatd qp = back_q(q * Quatd::pure(r));
  const Quatd qi = inverse(q);                    // Fig. 7f
  const Quatd qpq = back_q(q * Quatd::pure(r) * qi);  // Fig. 10b: q p q^-1
  const Vec3d result = vector_part(qpq);
  const auto aa = to_axis_angle(q);
  const Vec3d& n = aa.axis;
  const Vec3d parallel = back(dot(n, r) * n), perpendicular = back(r - dot(n, r) * n), v = back(cross(n, r));  // Fig. 9a-b
  const Vec3d by_parts = back(dot(n, r) * n + std::cos(aa.angle) * (r - dot(n, r) * n) + std::sin(aa.angle) * cross(n, r));  // Fig. 9d
  const Vec3d by_matrix = back(to_mat3(q) * r);                        // Fig. 11d
  const auto finite = [](const Vec3d& x) { return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z); };
  if (!finite(result))
    throw InputError("rotate: turning " + show(r_given) + " overflows double precision (a component of r' would pass ±1.8e308)");
  std::string text;
  for (const RotationSpec& spec : rotations) text += (text.empty() ? "" : " ") + spec.text;
  if (how.json) {
    Json list = Json::array();
    for (const RotationSpec& spec : rotations) list.push(json_rotation(spec));
    Json j = Json::object()
                 .set("rotation", text)
                 .set("rotations", list)
                 .set("unit_quaternion", json_quat(q))
                 .set("vector", json_vec(r_given))
                 .set("rotated", json_vec(result));
    if (how.steps) {
      j.set("p", json_quat(p)).set("qp", json_quat(qp)).set("q_inverse", json_quat(qi)).set("qpq_inverse", json_quat(qpq));
      j.set("axis", json_vec(n)).set("angle_deg", degrees(aa.angle));
      j.set("r_parallel", json_vec(parallel)).set("r_perpendicular", json_vec(perpendicular)).set("v", json_vec(v));
      j.set("by_parts", json_vec(by_parts)).set("matrix_times_vector", json_vec(by_matrix));
    }
    out << j.dump() << "\n";
    return;
  }
  if (rotations.size() == 1) {
    out << label("rotation") << text << "   q = " << show(q) << "\n";
  } else {
    std::string order = "first " + rotations.front().text;
    for (std::size_t i = 1; i < rotations.size(); ++i) order += ", then " + rotations[i].text;
    std::string product = "q = ";
    for (std::size_t i = rotations.size(); i > 0; --i) product += "q" + std::to_string(i) + (i > 1 ? " " : "");
    out << label("rotation") << order << "   " << product << " = " << show(q) << "\n";
  }
  for (const RotationSpec& spec : rotations) print_normalized(spec, out);
  if (how.steps) {
    if (rotations.size() == 1) print_construction_steps(rotations.front(), out);
    for (std::size_t i = 0; i < rotations.size() && rotations.size() > 1; ++i)
      out << "  q" << i + 1 << " = " << show_sv(unit(rotations[i])) << "   (" << rotations[i].text << ")\n";
    out << "  Fig. 10a: p = (0, r) = " << show_sv(p) << "\n"
        << "  q p = " << show_sv(qp) << "\n"
        << "  Fig. 7f: q⁻¹ = q̄ / |q|² = " << show_sv(qi) << "\n"
        << "  Fig. 10b: q p q⁻¹ = " << show_sv(qpq) << "   (scalar part 0: a pure quaternion again)\n"
        << "  Fig. 9, with n = " << show(n) << " and θ = " << deg(aa.angle) << " (q's axis and angle):\n"
        << "    r∥ = (n·r) n = " << show(parallel) << "\n"
        << "    r⊥ = r - r∥ = " << show(perpendicular) << "\n"
        << "    v = n × r = " << show(v) << "\n"
        << "    r' = r∥ + cos θ r⊥ + sin θ v = " << show(by_parts) << "\n"
        << "  Fig. 11d: M r = " << show(by_matrix) << "\n";
  }
  out << label("r") << show(r_given) << "\n" << label("r'") << show(result) << "\n";
}

void quat_compose(const std::vector<RotationSpec>& rotations, const QuatOutput& how, std::ostream& out) {
  Quatd total;
  Mat3d matrices;
  Json steps = Json::array();
  if (!how.json) out << "first " << rotations.front().text;
  for (std::size_t i = 1; i < rotations.size() && !how.json; ++i) out << ", then " << rotations[i].text;
  if (!how.json) out << "\n";
  for (const RotationSpec& spec : rotations)
    if (!how.json) print_normalized(spec, out);
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Quatd q = unit(rotations[i]);
    const Quatd before = total;
    total = q * total;                 // Fig. 12a: "first q1, then q2" is q2 q1
    matrices = to_mat3(q) * matrices;  // the same order for matrices on column vectors
    if (how.json) {
      steps.push(json_rotation(rotations[i]).set("total", json_quat(total)));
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
               .set("total", json_quat(total))
               .set("axis", json_vec(aa.axis))
               .set("angle_deg", degrees(aa.angle))
               .set("matrix", json_rows(to_mat3(total), 3))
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
  print_matrix(out, label("matrix"), to_mat3(total), 3);
  if (how.steps) out << "  the product of the rotation matrices in the same order differs by " << num(mismatch) << "\n";
}

void quat_slerp(const RotationSpec& from, const RotationSpec& to, const std::vector<double>& ts, Arc arc,
                const QuatOutput& how, std::ostream& out) {
  const Quatd q1 = unit(from), q2_given = unit(to);
  const double cos_half = dot(q1, q2_given);
  const bool flipped = (cos_half < 0) == (arc == Arc::Shortest);
  const Quatd q2 = flipped ? -q2_given : q2_given;
  const double half = detail::unit_angle(norm(q1 - q2), norm(q1 + q2));  // Ω: half the rotation angle
  // Past Ω = 90° (only the long way gets there) the weights sin(tΩ)/sin Ω grow without bound
  // as Ω nears 180°: there kaiten uses p_t = cos(tΩ) p1 + sin(tΩ) u, u the unit direction of
  // p2 - (p1·p2) p1. At q2 = -q1 (a rotation and itself, the long way) u is not determined
  // by the ends: math/interpolate.h picks one, and the output says which.
  const bool orthonormal = half > pi<double> / 2;
  const Quatd u = orthonormal ? normalize(slerp(q1, q2_given, 0.5, arc) - std::cos(half / 2) * q1) : Quatd{};
  const bool full_turn = orthonormal && norm(q1 + q2) <= 1e-12;
  Json samples = Json::array();
  if (!how.json) {
    out << "slerp from " << from.text << " to " << to.text << (arc == Arc::Longest ? " (the long way)" : "") << "\n";
    print_normalized(from, out);
    print_normalized(to, out);
    if (full_turn) {  // said always: the axis is kaiten's choice, not the input's
      const auto turn = to_axis_angle(slerp(q1, q2_given, 0.5, arc) * conjugate(q1));
      out << "  the long way from a rotation to itself is a full turn: q2 = -q1, Ω = 180°, sin Ω = 0, so the weights are\n"
          << "  undefined and the ends do not say about which axis; kaiten turns about " << show(turn.axis)
          << " (in the world), through u = " << show_sv(u) << "\n";
    }
    if (how.steps) {
      out << "  Fig. 13b with p1 = q1, p2 = q2 as 4-vectors: p_t = p1 sin((1-t)Ω)/sin Ω + p2 sin(tΩ)/sin Ω\n"
          << "  q1·q2 = " << num(cos_half)
          << (flipped ? "  -> use -q2 (q and -q are the same rotation; -q2 is " +
                            std::string(arc == Arc::Shortest ? "nearer" : "the long way") + ")\n"
                      : "\n")
          << "  Ω = 2 atan2(|q1 - q2|, |q1 + q2|) = " << deg(half) << "   (the rotation angle is 2Ω = " << deg(2 * half)
          << ")\n";
      if (orthonormal)
        out << "  Ω > 90°: p_t = cos(tΩ) p1 + sin(tΩ) u, u = the unit direction of p2 - (p1·p2) p1 = " << show_sv(u) << "\n";
    }
  }
  for (double t : ts) {
    const Quatd q = slerp(q1, q2_given, t, arc);
    const auto aa = to_axis_angle(q);
    const double travelled = angle_between(q1, q);
    if (how.json) {
      samples.push(Json::object()
                       .set("t", t)
                       .set("q", json_quat(q))
                       .set("axis", json_vec(aa.axis))
                       .set("angle_deg", degrees(aa.angle))
                       .set("from_start_deg", degrees(travelled)));
      continue;
    }
    out << "  t = " << num(t) << "   q = " << show(q) << "   " << deg(aa.angle) << " about " << show(aa.axis)
        << "   turned " << deg(travelled) << " from the start\n";
    if (how.steps) {
      if (orthonormal) {
        out << "    cos(tΩ) = " << num(std::cos(t * half)) << ",  sin(tΩ) = " << num(std::sin(t * half)) << "\n";
      } else {
        const auto [c1, c2] = detail::slerp_weights(half, t);
        out << "    sin((1-t)Ω)/sin Ω = " << num(c1) << ",  sin(tΩ)/sin Ω = " << num(c2) << "\n";
      }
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
                 .set("from", json_rotation(from))
                 .set("to", json_rotation(to))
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

void quat_slerp_directions(const Vec3d& p1_in, const Vec3d& p2_in, const std::string& from, const std::string& to,
                           const std::vector<double>& ts, const QuatOutput& how, std::ostream& out) {
  const Vec3d p1 = normalize(p1_in), p2 = normalize(p2_in);
  const double theta = detail::unit_angle(length(p1 - p2), length(p1 + p2));
  Json samples = Json::array();
  if (!how.json) {
    out << "slerp from " << from << " to " << to << " (directions, Fig. 13)\n";
    for (const auto& [text, given, used] : {std::tuple{from, p1_in, p1}, std::tuple{to, p2_in, p2}})
      if (std::abs(length(given) - 1) > 1e-12)
        out << "  " << text << " is not unit (|p| = " << num(length(given), 0) << "): slerp runs between directions, p / |p| = " << show(used) << "\n";
    if (theta > pi<double> - 1e-9)  // said always: the half circle is kaiten's choice
      out << "  p2 = -p1: every half circle between them is as short (sin θ = 0); kaiten takes the one through "
          << show(normalize(slerp(p1, p2, 0.5))) << "\n";
    if (how.steps) {
      out << "  Fig. 13b: p_t = p1 sin((1-t)θ)/sin θ + p2 sin(tθ)/sin θ\n"
          << "  θ = 2 atan2(|p1 - p2|, |p1 + p2|) = " << deg(theta) << "\n";
      if (theta > pi<double> / 2)
        out << "  θ > 90°: computed as p_t = cos(tθ) p1 + sin(tθ) u, u the unit direction of p2 - (p1·p2) p1 (the same path, better conditioned)\n";
    }
  }
  for (double t : ts) {
    const Vec3d p = slerp(p1, p2, t);
    if (how.json) {
      samples.push(Json::object().set("t", t).set("p", json_vec(p)));
      continue;
    }
    out << "  t = " << num(t) << "   p = " << show(p) << "   " << deg(theta * t) << " from p1\n";
    if (how.steps && theta <= pi<double> / 2) {
      const auto [c1, c2] = detail::slerp_weights(theta, t);
      out << "    sin((1-t)θ)/sin θ = " << num(c1) << ",  sin(tθ)/sin θ = " << num(c2) << "\n";
    }
  }
  if (how.json)
    out << Json::object().set("from", json_vec(p1_in)).set("to", json_vec(p2_in)).set("angle_deg", degrees(theta)).set("samples", samples).dump() << "\n";
}

}  // namespace kaiten::calc
