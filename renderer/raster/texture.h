// kaiten renderer: textures, sampled in linear light.
//
// UV (0, 0) is the bottom-left of the image, (1, 1) the top-right, as in OpenGL and OBJ;
// coordinates wrap (repeat). Texel centres are at (i + 0.5) / width.
#pragma once

#include <filesystem>
#include <vector>

#include "../io/color.h"
#include "../io/image.h"

namespace kaiten {

enum class Filter : std::uint8_t { Nearest, Bilinear };

class Texture {
 public:
  Texture() = default;
  // From an 8-bit image whose values are encoded as `e` (sRGB for ordinary pictures).
  Texture(const Image& image, Encoding e);
  static Texture load(const std::filesystem::path& path, Encoding e = Encoding::Srgb) {
    return Texture(read_image(path), e);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  Vec3f sample(Vec2f uv, Filter filter) const;
  Vec3f texel(int x, int y) const;  // y = 0 is the top row of the image; wraps

 private:
  int width_ = 0, height_ = 0;
  std::vector<Vec3f> texels_;  // linear RGB, rows top to bottom
};

}  // namespace kaiten
