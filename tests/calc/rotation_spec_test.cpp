#include "calc/rotation_spec.h"

#include "test_support.h"

using namespace kaiten;
using namespace kaiten::calc;

TEST_CASE("rotation spec: every form", "[calc][spec]") {
  CHECK(parse_rotation("identity").q == Quatd{});
  const auto z = parse_rotation("z:90");
  CHECK(z.kind == RotationSpec::Kind::AxisAngle);
  CHECK(angle_between(z.q, Quatd::from_axis_angle({0, 0, 1}, pi<double> / 2)) <= 1e-15);
  const auto a = parse_rotation("axis:1,1,1:120");
  CHECK(test::max_abs_difference(a.q, Quatd{0.5, 0.5, 0.5, 0.5}) <= 1e-15);
  const auto e = parse_rotation("euler:intrinsic-ZYX:90,0,0");
  CHECK(e.convention.name() == "intrinsic-ZYX");
  CHECK(angle_between(e.q, z.q) <= 1e-15);
  const auto q = parse_rotation("q:2,0,0,0");
  CHECK(q.q == Quatd{2, 0, 0, 0});  // kept as given
  CHECK(parse_rotation("x:+45").angle_deg == 45);
  CHECK(parse_rotation("y:-1e1").angle_deg == -10);
}

TEST_CASE("rotation spec: bad input names the token and the problem", "[calc][spec][errors]") {
  const auto message = [](const char* text) { return test::error_message<InputError>([&] { parse_rotation(text); }); };
  CHECK_THAT(message("z:abc"), Catch::Contains("'z:abc'") && Catch::Contains("not a number"));
  CHECK_THAT(message("z:nan"), Catch::Contains("not a finite number"));
  CHECK_THAT(message("z:inf"), Catch::Contains("not a finite number"));
  CHECK_THAT(message("z:90:1"), Catch::Contains("expected the form"));
  CHECK_THAT(message("axis:0,0,0:90"), Catch::Contains("axis is zero"));
  CHECK_THAT(message("axis:1,2:90"), Catch::Contains("expected 3 comma-separated numbers"));
  CHECK_THAT(message("euler:XYZ:1,2,3"), Catch::Contains("Euler convention 'XYZ'"));
  CHECK_THAT(message("euler:intrinsic-XXZ:1,2,3"), Catch::Contains("no axis twice"));
  CHECK_THAT(message("q:0,0,0,0"), Catch::Contains("zero quaternion"));
  CHECK(message("q:1e308,1e308,1e308,1e308") == "(no error)");  // |q| overflows, but its rotation does not
  CHECK(normalize(parse_rotation("q:1e308,1e308,1e308,1e308").q) == Quatd{0.5, 0.5, 0.5, 0.5});
  CHECK_THAT(message("x:1e400"), Catch::Contains("out of the range of double precision (beyond ±1.8e308)"));
  CHECK_THAT(message("w:10"), Catch::Contains("unknown form"));
  CHECK_THAT(message(""), Catch::Contains("unknown form"));
  CHECK_THAT(message("z:"), Catch::Contains("not a number"));
}

TEST_CASE("rotation spec: axes and quaternions near the ends of the double range are exact", "[calc][spec][accuracy]") {
  // The squared length of (1e-200, 1e-200, 1e-200) underflows to 0, and of 1e-160 to a
  // subnormal: normalize scales by the largest component first.
  const double h = std::sqrt(0.5);
  const Quatd tiny = parse_rotation("axis:1e-200,1e-200,1e-200:90").q;
  const double s = h / std::sqrt(3.0);
  CHECK(test::max_abs_difference(tiny, Quatd{h, s, s, s}) <= 1e-15);
  CHECK(std::abs(norm(tiny) - 1) <= 1e-15);
  CHECK(test::max_abs_difference(parse_rotation("axis:1e-160,0,0:90").q, Quatd{h, h, 0, 0}) <= 2.3e-16);  // one rounding
  CHECK(test::max_abs_difference(parse_rotation("axis:1e308,1e308,0:180").q, Quatd{0, h, h, 0}) <= 1e-15);
  // q:1e-200,0,0,0 is not the zero quaternion: its norm is 1e-200 and it is the identity.
  const Quatd small = parse_rotation("q:1e-200,0,0,0").q;
  CHECK(norm(small) == 1e-200);
  CHECK(normalize(small) == Quatd{});
  CHECK(normalize(Quatd{1e200, 1e200, 1e200, 1e200}) == Quatd{0.5, 0.5, 0.5, 0.5});
}
