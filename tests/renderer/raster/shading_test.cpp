#include <cstring>
#include "renderer/render_support.h"

using namespace kaiten;

namespace {
struct Shot {
  Image image;
  RenderStats stats;
};
Shot shoot(const Mesh& mesh, Material m, std::vector<Light> lights, Encoding e = Encoding::Raw, int size = 96) {
  DrawItem item;
  item.mesh = &mesh;
  item.material = m;
  FrameSettings s = test::settings(size, size, 1, 2);
  s.encoding = e;
  Renderer r(s);
  Shot shot;
  r.render(Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.2f, 1.0f, 0.1f, 10.0f), lights, std::span(&item, 1),
           shot.image);
  shot.stats = r.stats();
  return shot;
}
int red(const Image& img, int x, int y) { return img.pixel(x, y)[0]; }
}  // namespace

TEST_CASE("shading: unlit, flat, Gouraud and Phong on a sphere", "[renderer][shading]") {
  const Mesh sphere = make_uv_sphere(1.0f, 24, 12);
  const std::vector<Light> sun{{Light::Kind::Directional, {0, 0, 1}, {1, 1, 1}}};
  Material m;
  m.base_color = {0.5f, 0.5f, 0.5f};
  m.specular = 0;
  m.shading = Shading::Unlit;
  const Image unlit = shoot(sphere, m, sun).image;
  CHECK(red(unlit, 48, 48) == 128);  // 0.5 raw
  CHECK(red(unlit, 20, 48) == 128);
  CHECK(red(unlit, 2, 2) == 0);      // background (black in the test settings)

  m.shading = Shading::Phong;
  const Image phong = shoot(sphere, m, sun).image;
  // Facing the light: ambient + diffuse = 0.5 (0.15 + 0.85) = 0.5; towards the rim darker.
  CHECK(red(phong, 48, 48) == Approx(128).margin(2));
  CHECK(red(phong, 12, 48) < red(phong, 30, 48));
  CHECK(red(phong, 30, 48) < red(phong, 48, 48));

  m.shading = Shading::Flat;
  const Image flat = shoot(sphere, m, sun).image;
  int equal_neighbours = 0, pairs = 0;
  for (int x = 20; x < 76; ++x, ++pairs) equal_neighbours += red(flat, x, 40) == red(flat, x + 1, 40);
  CHECK(equal_neighbours > pairs * 3 / 4);  // facets: constant across each triangle
  CHECK(flat != phong);

  m.shading = Shading::Gouraud;
  const Image gouraud = shoot(sphere, m, sun).image;
  int close = 0, total = 0;
  for (int x = 20; x < 76; ++x, ++total) close += std::abs(red(gouraud, x, 48) - red(phong, x, 48)) <= 6;
  CHECK(close == total);      // diffuse-only: vertex lighting is close to per-pixel
  CHECK(gouraud != phong);
}

TEST_CASE("shading: a point light lights the nearest side — specular highlights", "[renderer][shading]") {
  const Mesh sphere = make_uv_sphere(1.0f, 48, 24);
  Material m;
  m.base_color = {0.5f, 0.5f, 0.5f};
  m.specular = 0;
  const Image left = shoot(sphere, m, {{Light::Kind::Point, {-3, 0, 1}, {1, 1, 1}}}).image;
  CHECK(red(left, 25, 48) > red(left, 71, 48) + 40);
  m.specular = 0.5f;
  m.shininess = 64;
  const Image shiny = shoot(sphere, m, {{Light::Kind::Directional, {0, 0, 1}, {1, 1, 1}}}).image;
  CHECK(red(shiny, 48, 48) >= 250);                   // highlight where N = H: 0.5 + 0.5
  CHECK(red(shiny, 30, 48) < red(shiny, 48, 48) - 40);
}

TEST_CASE("shading: vertex colours, checker, texture, sRGB output", "[renderer][shading]") {
  const Mesh cube = make_cube(0.5f);
  Material m;
  m.shading = Shading::Unlit;
  m.base_color = {1, 1, 1};
  m.vertex_colors = true;
  // Looking down -Z at the cube: the +Z face, blue (0.15, 0.30, 0.90).
  const Image colored = shoot(cube, m, {}).image;
  CHECK(colored.pixel(48, 48)[2] == Approx(0.9 * 255).margin(1));
  CHECK(colored.pixel(48, 48)[0] == Approx(0.15 * 255).margin(1));
  const Image srgb = shoot(cube, m, {}, Encoding::Srgb).image;
  CHECK(srgb.pixel(48, 48)[2] == encode_channel(0.9f, Encoding::Srgb));

  m.vertex_colors = false;
  m.checker = {.scale = 4, .color = {0, 0, 0}};
  const Image checker = shoot(cube, m, {}).image;
  // The face spans x 28..67: 4 checks across it, alternating.
  CHECK(red(checker, 32, 48) != red(checker, 42, 48));
  CHECK(red(checker, 32, 48) == red(checker, 52, 48));

  Image tex_image(2, 1);
  const std::uint8_t texels[8] = {255, 0, 0, 255, 0, 255, 0, 255};
  std::memcpy(tex_image.rgba.data(), texels, 8);
  const Texture tex(tex_image, Encoding::Raw);
  m.checker = {};
  m.texture = &tex;
  m.filter = Filter::Nearest;
  const Image textured = shoot(cube, m, {}).image;
  CHECK(textured.pixel(33, 48)[0] == 255);  // left half of the face: the red texel
  CHECK(textured.pixel(62, 48)[1] == 255);  // right half: the green one
}

namespace {
// A cube resting on a ground, lit from straight above by a light that casts shadows (or a
// point light above it), seen from the front and above.
Image shadowed(bool shadow, bool ground_flag, int threads, Light::Kind kind = Light::Kind::Directional, Vec3f where = {0.3f, 4, 0.2f}) {
  const Mesh cube = make_cube(1.0f), ground_mesh = make_grid(8, 1);
  DrawItem box, ground;
  box.mesh = &cube, box.world_from_model = Mat4f::translation({0, 0.5f, 0});
  ground.mesh = &ground_mesh, ground.cull = Cull::None, ground.ground = ground_flag;
  ground.material.specular = 0;
  const std::array<DrawItem, 2> items{box, ground};
  Light light{kind, kind == Light::Kind::Point ? where : normalize(Vec3f{0.3f, 1, 0.2f}), {1, 1, 1}};
  light.shadow = shadow;
  FrameSettings s = test::settings(160, 120, 4, threads);
  Renderer r(s);
  Image out;
  r.render(Camera::perspective({0, 3, 5}, {0, 0.3f, 0}, {0, 1, 0}, radians(45.0f), 160.0f / 120.0f, 0.1f, 50.0f), std::span(&light, 1), items, out);
  return out;
}
int luma(const Image& img, int x, int y) { return img.pixel(x, y)[0] + img.pixel(x, y)[1] + img.pixel(x, y)[2]; }
}  // namespace

TEST_CASE("shadows: a light's shadow falls on the ground behind the cube, the contact shadow darkens under it, the same bytes for any thread count", "[renderer][shading][shadows]") {
  const Image plain = shadowed(false, false, 1), shadow = shadowed(true, false, 1), both = shadowed(true, true, 1);
  // Nothing casts without Light::shadow and DrawItem::ground: the plain frame is the old one.
  // The light leans towards +X and +Z: the shadow lies on the ground towards -X and -Z of the
  // cube, seen above and left of it in the frame; the lit ground far to the right keeps its colour.
  int darker = 0, changed_far = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const int d = luma(plain, x, y) - luma(shadow, x, y);
      CHECK(d >= 0);  // a shadow only ever takes light away
      darker += d > 60;
      if (x > 140) changed_far += d != 0;
    }
  CHECK(darker > 200);
  CHECK(changed_far == 0);
  // The contact shadow: the ground right beside the cube's foot is darker with it than without.
  int contact = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) contact += luma(shadow, x, y) - luma(both, x, y) > 20;
  CHECK(contact > 50);
  CHECK(shadowed(true, true, 2) == both);
  CHECK(shadowed(true, true, 3) == both);
  // A point light above casts one too, as deterministically.
  const Image point = shadowed(true, true, 1, Light::Kind::Point);
  CHECK(point != shadowed(false, false, 1, Light::Kind::Point));
  CHECK(shadowed(true, true, 2, Light::Kind::Point) == point);
  // A point light far off casts as the sun does: its shadow where the directional light's is,
  // and the lit ground lit, not the whole scene put in shadow (its map's depths would not tell
  // the casters apart in floats).
  const Vec3f far = normalize(Vec3f{0.3f, 1, 0.2f}) * 1e8f;
  const Image distant = shadowed(true, false, 1, Light::Kind::Point, far), unshadowed = shadowed(false, false, 1, Light::Kind::Point, far);
  int differ = 0, darkened_far = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      differ += luma(unshadowed, x, y) - luma(distant, x, y) > 60;
      if (x > 140) darkened_far += luma(distant, x, y) != luma(unshadowed, x, y);
    }
  CHECK(differ > 200);
  CHECK(darkened_far == 0);
  // A point light inside the cube's box, at its very centre, still casts (looking down).
  CHECK(shadowed(true, false, 1, Light::Kind::Point, {0, 0.5f, 0}) != shadowed(false, false, 1, Light::Kind::Point, {0, 0.5f, 0}));
}

TEST_CASE("shadows: shadow settings are checked", "[renderer][shadows]") {
  FrameSettings s;
  s.shadow_map = 8;
  CHECK_THROWS_WITH(Renderer(s), Catch::Contains("shadow map 8: from 16 to 8192 texels a side"));
  s.shadow_map = 1024, s.shadow_softness = 17;
  CHECK_THROWS_WITH(Renderer(s), Catch::Contains("shadow softness 17"));
  s.shadow_softness = 2, s.contact_reach = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(Renderer(s), Catch::Contains("contact reach"));
}
