#include "texture.h"

#include <cmath>

namespace kaiten {

Texture::Texture(const Image& image, Encoding e) : width_(image.width), height_(image.height) {
  texels_.resize(std::size_t(width_) * std::size_t(height_));
  for (std::size_t i = 0; i < texels_.size(); ++i) {
    const std::uint8_t* p = image.rgba.data() + i * 4;
    texels_[i] = {decode_channel(p[0], e), decode_channel(p[1], e), decode_channel(p[2], e)};
  }
}

Vec3f Texture::texel(int x, int y) const {
  const auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
  return texels_[std::size_t(wrap(y, height_)) * std::size_t(width_) + std::size_t(wrap(x, width_))];
}

Vec3f Texture::sample(Vec2f uv, Filter filter) const {
  if (texels_.empty() || !std::isfinite(uv.x) || !std::isfinite(uv.y)) return {1, 0, 1};  // magenta: no texture
  // Wrap first so that huge coordinates keep their precision.
  const float u = uv.x - std::floor(uv.x), v = uv.y - std::floor(uv.y);
  const float fx = u * float(width_), fy = (1.0f - v) * float(height_);  // image rows run downwards
  if (filter == Filter::Nearest) return texel(int(std::floor(fx)), int(std::floor(fy)));
  const float sx = fx - 0.5f, sy = fy - 0.5f;
  const int x0 = int(std::floor(sx)), y0 = int(std::floor(sy));
  const float tx = sx - float(x0), ty = sy - float(y0);
  const Vec3f top = lerp(texel(x0, y0), texel(x0 + 1, y0), tx);
  const Vec3f bottom = lerp(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), tx);
  return lerp(top, bottom, ty);
}

}  // namespace kaiten
