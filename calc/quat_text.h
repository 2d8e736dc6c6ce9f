// How `kaiten quat` writes numbers, quaternions and matrices for people (and for --json).
//
// Six significant digits and no "-0". A value smaller than 5e-13 of its scale prints as 0:
// a lone number's scale is 1, a tuple's (or a matrix's) is its largest entry, so the 6e-17
// of cos 90° prints as 0 while q:1e-200,0,0,0 keeps its 1e-200. --json always carries the
// full double.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <string>

#include "../math/quat.h"
#include "../renderer/io/json.h"

namespace kaiten::calc {

constexpr double kCleanBelow = 5e-13;  // of the scale: rounding noise, printed as 0

inline std::string num(double v, double scale = 1) {
  if (!std::isfinite(v)) return std::isnan(v) ? "(undefined)" : v > 0 ? "(beyond double)" : "-(beyond double)";
  if (std::abs(v) < kCleanBelow * scale || v == 0) v = 0;  // and no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
inline std::string deg(double radians_value) { return num(degrees(radians_value)) + "°"; }

// A magnitude that may lie beyond double (|q|² of (1e300, ...) is 4e600): from its log10.
inline std::string power_of_ten(double log10_value) {
  const double e = std::floor(log10_value);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6ge%+.0f", std::pow(10.0, log10_value - e), e);
  return buf;
}
// |q|, and |q|², as text whatever their size.
inline std::string norm_text(const Quatd& q, bool squared = false) {
  const double big = std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
  if (big == 0) return "0";
  const Quatd unit_scale{q.w / big, q.x / big, q.y / big, q.z / big};
  const double l = (squared ? 2 : 1) * (std::log10(big) + std::log10(norm(unit_scale)));
  if (l > -300 && l < 308) return num(std::pow(10.0, l), 0);
  return power_of_ten(l);
}

inline double largest(std::initializer_list<double> values) {
  double scale = 0;
  for (double v : values) scale = std::max(scale, std::abs(v));
  return scale;
}
inline std::string tuple(std::initializer_list<double> values) {
  const double scale = largest(values);
  std::string s = "(";
  for (double v : values) s += (s.size() > 1 ? ", " : "") + num(v, scale);
  return s + ")";
}
inline std::string show(const Quatd& q) { return tuple({q.w, q.x, q.y, q.z}); }
inline std::string show(const Vec3d& v) { return tuple({v.x, v.y, v.z}); }
// The scalar/vector form of Fig. 6a: (w, <x, y, z>).
inline std::string show_sv(const Quatd& q) {
  const double s = largest({q.w, q.x, q.y, q.z});
  return "(" + num(q.w, s) + ", <" + num(q.x, s) + ", " + num(q.y, s) + ", " + num(q.z, s) + ">)";
}
// The article's w + xi + yj + zk, with the zero terms left out and 1i written i:
// -60 + 12i + 30j + 24k, k, -1, 0.
inline std::string hamilton(const Quatd& q) {
  const double s = largest({q.w, q.x, q.y, q.z});
  const double c[4] = {q.w, q.x, q.y, q.z};
  const char* unit[4] = {"", "i", "j", "k"};
  std::string out;
  for (int n = 0; n < 4; ++n) {
    std::string v = num(c[n], s);
    if (v == "0") continue;
    const bool negative = v[0] == '-';
    if (negative) v.erase(0, 1);
    if (n > 0 && v == "1") v.clear();
    out += out.empty() ? (negative ? "-" : "") : (negative ? " - " : " + ");
    out += v + unit[n];
  }
  return out.empty() ? "0" : out;
}

inline Json json_quat(const Quatd& q) { return Json::numbers(std::array{q.w, q.x, q.y, q.z}); }
inline Json json_vec(const Vec3d& v) { return Json::numbers(std::array{v.x, v.y, v.z}); }
template <class M> Json json_rows(const M& m, std::size_t n) {
  Json rows = Json::array();
  for (std::size_t r = 0; r < n; ++r) {
    Json row = Json::array();
    for (std::size_t c = 0; c < n; ++c) row.push(Json(m(r, c)));
    rows.push(row);
  }
  return rows;
}

// An N x N matrix, its columns aligned, the label on the first row and the rest indented
// as far; `heading` (optional) names the columns above it.
template <class M>
void print_matrix(std::ostream& out, const std::string& label, const M& m, std::size_t n, const std::string& heading = "") {
  std::vector<std::string> cells(n * n);
  double scale = 0;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) scale = std::max(scale, std::abs(double(m(r, c))));
  std::size_t width = 0;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) width = std::max(width, (cells[r * n + c] = num(m(r, c), scale)).size());
  if (!heading.empty()) out << std::string(label.size(), ' ') << heading << "\n";
  for (std::size_t r = 0; r < n; ++r) {
    out << (r == 0 ? label : std::string(label.size(), ' ')) << "[";
    for (std::size_t c = 0; c < n; ++c) out << " " << std::string(width - cells[r * n + c].size(), ' ') << cells[r * n + c];
    out << " ]\n";
  }
}

// A column of labels, padded so the values line up.
inline std::string label(const char* name) {
  std::string s = name;
  s.resize(std::max<std::size_t>(s.size() + 2, 12), ' ');
  return s;
}

}  // namespace kaiten::calc
