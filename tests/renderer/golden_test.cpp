// A rendered torus against the committed golden image, pixel for pixel. The golden was
// made on this machine by this code; KAITEN_UPDATE_GOLDEN=1 rewrites it (see README).
#include <cstdlib>

#include "render_support.h"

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
  const auto path = std::filesystem::path(KAITEN_TEST_DATA_DIR) / "golden" / "torus.png";
  const Image img = render_torus();
  if (const char* update = std::getenv("KAITEN_UPDATE_GOLDEN"); update && std::string(update) == "1") {
    write_png(path, img, {.compression = 9});
    WARN("rewrote " << path);
  }
  const Image golden = read_image(path);
  REQUIRE(golden.width == img.width);
  REQUIRE(golden.height == img.height);
  std::size_t differing = 0;
  int worst = 0;
  for (std::size_t i = 0; i < img.rgba.size(); ++i) {
    const int d = std::abs(int(img.rgba[i]) - int(golden.rgba[i]));
    differing += d != 0;
    worst = std::max(worst, d);
  }
  INFO(differing << " channel values differ, the largest by " << worst);
  CHECK(differing == 0);
}
