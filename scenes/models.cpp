#include "models.h"

#include <mutex>

#include "renderer/draw/canvas.h"
#include "renderer/draw/text.h"

namespace kaiten::scenes {

namespace {

constexpr int kTile = 256;  // pixels a face in the atlas
struct FaceLabel {
  const char* text;
  Vec3f color, ink;  // linear RGB
};
constexpr Vec3f kWhite{0.97f, 0.97f, 0.97f}, kBlack{0.02f, 0.02f, 0.025f};
// In make_cube's face order and colours; the ink that reads best on each.
constexpr FaceLabel kFaces[6] = {
    {"+X", {0.85f, 0.12f, 0.10f}, kWhite}, {"\u2212X", {0.10f, 0.75f, 0.80f}, kBlack}, {"+Y", {0.15f, 0.70f, 0.20f}, kBlack},
    {"\u2212Y", {0.75f, 0.20f, 0.75f}, kWhite}, {"+Z", {0.15f, 0.30f, 0.90f}, kWhite}, {"\u2212Z", {0.90f, 0.80f, 0.15f}, kBlack},
};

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

std::shared_ptr<const Texture> axis_cube_labels() {
  static std::once_flag once;
  static std::shared_ptr<const Texture> atlas;
  static std::exception_ptr failure;
  std::call_once(once, [] {
    try {
      const Typesetter text = Typesetter::standard();
      Canvas canvas(3 * kTile, 2 * kTile);
      for (int k = 0; k < 6; ++k) {
        const float x = float(k % 3 * kTile), y = float(k / 3 * kTile);
        canvas.fill_rect(x, y, kTile, kTile, {{0.12f, 0.12f, 0.14f}, 1});  // the face's edge, dark
        canvas.fill_rect(x + 8, y + 8, kTile - 16, kTile - 16, {kFaces[k].color, 1});
        TextStyle style;
        style.size = 118, style.halign = HAlign::Center, style.valign = VAlign::Middle, style.markup = false;
        style.paint = {kFaces[k].ink, 1};
        text.draw(canvas, {x + kTile / 2.0f, y + kTile / 2.0f}, kFaces[k].text, style);
      }
      atlas = std::make_shared<const Texture>(canvas.to_image(Encoding::Srgb), Encoding::Srgb);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  if (failure) std::rethrow_exception(failure);
  return atlas;
}

}  // namespace kaiten::scenes
