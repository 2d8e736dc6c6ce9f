// Renders a cube turned by a quaternion with kaiten::renderer, writes it as a PNG, and, given
// a golden, compares the two with kaiten::compare: exit 0 when they match, 1 when not.
//   spin OUT.png [GOLDEN.png]
#include <kaiten/compare/compare.h>
#include <kaiten/math/quat.h>
#include <kaiten/renderer/io/image.h>
#include <kaiten/renderer/raster/mesh.h>
#include <kaiten/renderer/raster/raster.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) try {
  using namespace kaiten;
  if (argc < 2) {
    std::fprintf(stderr, "usage: spin OUT.png [GOLDEN.png]\n");
    return 64;
  }
  const Mesh cube = make_cube(0.8f);
  const Quatf q = Quatf::from_axis_angle(normalize(Vec3f{1, 1, 0}), radians(35.0f));
  DrawItem item;
  item.mesh = &cube;
  item.world_from_model = Mat4f::from_mat3(to_mat3(q));
  item.material.vertex_colors = true;
  FrameSettings settings;
  settings.width = 160, settings.height = 120, settings.samples = 4, settings.threads = 1;
  Renderer renderer(settings);
  const Camera camera = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, radians(40.0f), 160.0f / 120.0f, 0.1f, 20.0f);
  const Light light;
  Image image;
  renderer.render(camera, std::span(&light, 1), std::span(&item, 1), image);
  write_png(argv[1], image);
  if (argc < 3) return 0;
  CompareOptions options;  // exact: not one 8-bit step
  const CompareStats stats = compare_images(read_float_image(argv[1]), read_float_image(argv[2]), options);
  std::printf("%s: %zu pixels over the threshold, max error %g\n", to_string(stats.verdict), stats.fail_pixels, stats.max_error);
  return stats.verdict == Verdict::Fail ? 1 : 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "spin: %s\n", e.what());
  return 1;
}
