// A rendered torus against the committed golden image, through kaiten's comparison and
// its tolerance policy (golden_matcher.h); KAITEN_UPDATE_GOLDEN=1 rewrites it.
#include "golden_matcher.h"
#include "renderer/render_support.h"

using namespace kaiten;

namespace {
Image render_torus() {
  const Mesh torus = make_torus(1.0f, 0.4f, 96, 48);
  DrawItem item;
  item.mesh = &torus;
  item.material.base_color = {0.9f, 0.55f, 0.2f};
  const Quatf q0 = Quatf::from_axis_angle({1, 0, 0}, radians(20.0f));
  const Quatf q1 = Quatf::from_axis_angle(normalize(Vec3f{0.3f, 1, 0.2f}), radians(160.0f));
  item.world_from_model = model_matrix(slerp(q0, q1, 0.5f));
  const Light light{Light::Kind::Directional, normalize(Vec3f{0.4f, 0.8f, 0.6f}), {1, 1, 1}};
  FrameSettings s = test::settings(320, 240, 4, 2);
  s.encoding = Encoding::Srgb;
  s.background = {0.1f, 0.1f, 0.12f};
  Renderer r(s);
  Image img;
  r.render(Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, radians(45.0f), 320.0f / 240.0f, 0.1f, 100.0f),
           std::span(&light, 1), std::span(&item, 1), img);
  return img;
}
}  // namespace

TEST_CASE("golden: torus, 4x MSAA, sRGB", "[renderer][golden]") {
  CHECK_THAT(render_torus(), test::MatchesGolden("torus.png"));
}
