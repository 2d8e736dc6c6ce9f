#include "cli/quat_command.h"

#include <sstream>

#include "test_support.h"

using namespace kaiten;
using namespace kaiten::cli;

TEST_CASE("quat show: text and JSON", "[cli][quat]") {
  std::ostringstream text;
  quat_show(parse_rotation("axis:1,1,1:120"), {parse_convention("intrinsic-ZYX")}, {}, text);
  CHECK_THAT(text.str(), Catch::Contains("(w, x, y, z) = (0.5, 0.5, 0.5, 0.5)"));
  CHECK_THAT(text.str(), Catch::Contains("120° about (0.57735, 0.57735, 0.57735)"));
  CHECK_THAT(text.str(), Catch::Contains("matrix      [ 0 0 1 ]\n            [ 1 0 0 ]"));
  CHECK_THAT(text.str(), Catch::Contains("intrinsic-ZYX  (a1, a2, a3) = (90°, 0°, 90°)"));

  std::ostringstream json;
  quat_show(parse_rotation("z:90"), {}, {.json = true}, json);
  CHECK_THAT(json.str(), Catch::Contains("\"angle_deg\": 90"));
  CHECK_THAT(json.str(), Catch::Contains("\"unit_quaternion\": [0.7071067811865476, 0, 0, 0.7071067811865475]"));
}

TEST_CASE("quat show: gimbal lock is said in words", "[cli][quat][gimbal]") {
  std::ostringstream out;
  quat_show(parse_rotation("euler:intrinsic-YXZ:30,90,0"), {}, {}, out);
  CHECK_THAT(out.str(), Catch::Contains("gimbal lock: only a1"));
}

TEST_CASE("quat rotate: the steps of Fig. 10", "[cli][quat][article]") {
  std::ostringstream out;
  quat_rotate(parse_rotation("z:90"), {1, 0, 0}, {.steps = true}, out);
  const std::string s = out.str();
  CHECK_THAT(s, Catch::Contains("p = (0, r) = (0, <1, 0, 0>)"));
  CHECK_THAT(s, Catch::Contains("q p q^-1 = (0, <0, 1, 0>)"));
  CHECK_THAT(s, Catch::Contains("r'          (0, 1, 0)"));
}

TEST_CASE("quat compose: first x:90, then y:90 (Fig. 12)", "[cli][quat][article]") {
  std::ostringstream out;
  quat_compose({parse_rotation("x:90"), parse_rotation("y:90")}, {}, out);
  // y:90 * x:90 = (1/2, 1/2, 1/2, -1/2): 120° about (1, 1, -1)/√3.
  CHECK_THAT(out.str(), Catch::Contains("q_tot = q2 q1"));
  CHECK_THAT(out.str(), Catch::Contains("(w, x, y, z) = (0.5, 0.5, 0.5, -0.5)"));
  CHECK_THAT(out.str(), Catch::Contains("120° about (0.57735, 0.57735, -0.57735)"));
}

TEST_CASE("quat slerp: halfway, and the long way", "[cli][quat][slerp]") {
  std::ostringstream shortest, longest;
  quat_slerp(parse_rotation("z:0"), parse_rotation("z:300"), {0.5}, Arc::Shortest, {}, shortest);
  CHECK_THAT(shortest.str(), Catch::Contains("turned 30° from the start"));
  quat_slerp(parse_rotation("z:0"), parse_rotation("z:300"), {0.5}, Arc::Longest, {.steps = true}, longest);
  CHECK_THAT(longest.str(), Catch::Contains("turned 150° from the start"));
  CHECK_THAT(longest.str(), Catch::Contains("the long way"));
}

TEST_CASE("quat slerp: Euler keys are compared with Euler-angle interpolation", "[cli][quat][slerp][euler]") {
  std::ostringstream out;
  quat_slerp(parse_rotation("euler:intrinsic-ZYX:170,10,0"), parse_rotation("euler:intrinsic-ZYX:-170,10,0"), {0.5},
             Arc::Shortest, {}, out);
  CHECK_THAT(out.str(), Catch::Contains("(intrinsic-ZYX) turns 340° in all; slerp turns 20°"));
}

TEST_CASE("quat rotate: a result that overflows double is an error, not inf or nan", "[cli][quat][errors]") {
  std::ostringstream out;
  CHECK_THROWS_WITH(quat_rotate(parse_rotation("z:45"), {1.7e308, 1.7e308, 0}, {}, out), Catch::Contains("overflows"));
  CHECK(out.str().empty());
  quat_rotate(parse_rotation("z:90"), {1.7e308, 0, 0}, {}, out);  // large but representable
  CHECK_THAT(out.str(), Catch::Contains("r'          (0, 1.7e+308, 0)"));  // rounding noise relative to 1.7e308 is 0
}

TEST_CASE("quat show: a tiny axis still gives a unit quaternion and its angle", "[cli][quat][accuracy]") {
  std::ostringstream out;
  quat_show(parse_rotation("axis:1e-200,1e-200,1e-200:90"), {}, {}, out);
  CHECK_THAT(out.str(), Catch::Contains("90° about (0.57735, 0.57735, 0.57735)") && Catch::Contains("|q| = 1"));
}
