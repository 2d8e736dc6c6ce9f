#include "models.h"

#include <mutex>

#include "renderer/draw/canvas.h"

namespace kaiten::scenes {

namespace {

constexpr int kTile = 256;  // pixels a face in the atlas: the edge stays sharp on a large face
// In make_cube's face order and colours (linear RGB).
constexpr Vec3f kColors[6] = {{0.85f, 0.12f, 0.10f}, {0.10f, 0.75f, 0.80f}, {0.15f, 0.70f, 0.20f},
                              {0.75f, 0.20f, 0.75f}, {0.15f, 0.30f, 0.90f}, {0.90f, 0.80f, 0.15f}};
constexpr const char* kNames[6] = {"+X", "\u2212X", "+Y", "\u2212Y", "+Z", "\u2212Z"};

}  // namespace

Mesh make_axis_cube(float half_size) {
  Mesh m = make_cube(half_size);
  m.colors.clear();  // the atlas colours the faces
  // Face k's corners are vertices 4k..4k+3, their UVs the face's own [0, 1]²: move them into
  // tile (k mod 3, k div 3), inset by a texel so bilinear filtering stays inside the tile.
  const float inset = 1.0f / kTile;
  for (std::size_t v = 0; v < m.uvs.size(); ++v) {
    const int face = int(v / 4);
    const Vec2f uv = m.uvs[v];
    const float u = (float(face % 3) + inset + uv.x * (1 - 2 * inset)) / 3;
    const float w = (float(1 - face / 3) + inset + uv.y * (1 - 2 * inset)) / 2;  // row 0 on top of the image
    m.uvs[v] = {u, w};
  }
  return m;
}

const char* axis_cube_face_name(int face) { return kNames[face]; }

std::shared_ptr<const Texture> axis_cube_colors() {
  static std::once_flag once;
  static std::shared_ptr<const Texture> atlas;
  std::call_once(once, [] {
    Canvas canvas(3 * kTile, 2 * kTile);
    for (int k = 0; k < 6; ++k) {
      const float x = float(k % 3 * kTile), y = float(k / 3 * kTile);
      canvas.fill_rect(x, y, kTile, kTile, {{0.12f, 0.12f, 0.14f}, 1});  // the face's edge, dark
      canvas.fill_rect(x + 8, y + 8, kTile - 16, kTile - 16, {kColors[k], 1});
    }
    atlas = std::make_shared<const Texture>(canvas.to_image(Encoding::Srgb), Encoding::Srgb);
  });
  return atlas;
}

}  // namespace kaiten::scenes
