// kaiten calc, the algebra half of `kaiten quat`: quaternions as numbers (the article's Figs 4-7), never
// normalized unless asked (`normalize`), and the globe's routes.
//
//   kaiten quat mul A B [C ...]     the product in written order: mul i j = k
//   kaiten quat add A B [C ...] | sub A B | scale S Q | dot A B
//   kaiten quat conj Q | inv Q | norm Q | normalize Q | exp Q | log Q | pow Q T
//   kaiten quat table               the multiplication table of 1, i, j, k (Fig. 4b)
//   kaiten quat route LAT,LON LAT,LON [--samples N]
//
// An operand is 1, i, j, k (or -1, -i, -j, -k), a number (a real quaternion), W,X,Y,Z, or
// a rotation token (x:90, axis:..., euler:..., q:...), which means its unit quaternion and
// says so when that differs from what was written.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "quat_verbs.h"

namespace kaiten::calc {

struct Operand {
  std::string text;   // as written
  Quatd q;            // the value used
  bool rotation = false;   // a rotation token: q is its unit quaternion
  Quatd given;             // as written: a rotation token's own quaternion (q:W,X,Y,Z may be non-unit)
  double given_norm = 1;   // |given|
};

Operand parse_operand(std::string_view text);

// Product (written order), sum, difference. `verb` is "mul", "add" or "sub".
void quat_arithmetic(const std::string& verb, const std::vector<Operand>& operands, const QuatOutput& how, std::ostream& out);
void quat_scale(double s, const Operand& q, const QuatOutput& how, std::ostream& out);
void quat_dot(const Operand& a, const Operand& b, const QuatOutput& how, std::ostream& out);
// conj, inv, norm, normalize, exp, log: one operand.
void quat_unary(const std::string& verb, const Operand& q, const QuatOutput& how, std::ostream& out);
void quat_pow(const Operand& q, double t, const QuatOutput& how, std::ostream& out);
void quat_table(const QuatOutput& how, std::ostream& out);

// One calculation's value, for a figure's text ({calc:mul 1,2,3,4 5,6,7,8} in a scene): mul,
// add or sub of two or more operands, scale S Q, dot A B, conj, inv, norm or normalize Q, the
// operands as the command takes them. Throws InputError naming the calculation.
struct Value {
  bool is_number = false;  // norm and dot: `number`; the others: `q`
  double number = 0;
  Quatd q;
};
Value evaluate(std::string_view expression);

struct Place {
  std::string text;
  double lat = 0, lon = 0;  // degrees
};
Place parse_place(std::string_view text);
// The great circle between two places against the straight line in latitude and longitude.
void quat_route(const Place& from, const Place& to, int samples, const QuatOutput& how, std::ostream& out);

}  // namespace kaiten::calc
