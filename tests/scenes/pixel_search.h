// Looking for marks in a rendered frame by colour, for the scene tests (frame_test.cpp,
// plots_test.cpp): a pixel as linear-ish floats, and the pixels a predicate holds for.
#pragma once

#include <algorithm>
#include <cstdint>

#include "renderer/io/image.h"

namespace kaiten::test {

inline Vec3f pixel(const Image& image, int x, int y) {
  const std::uint8_t* p = &image.rgba[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 4];
  return {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f};
}

struct Blob {
  int count = 0;
  double x = 0, y = 0;  // centroid, of pixel centres
  int min_x = 1 << 30, max_x = -1, min_y = 1 << 30, max_y = -1;
};
// The pixels the predicate holds for: how many, their centroid and their extent.
template <class F> Blob find(const Image& image, F&& is) {
  Blob b;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (is(pixel(image, x, y))) ++b.count, b.x += x + 0.5, b.y += y + 0.5, b.min_x = std::min(b.min_x, x), b.max_x = std::max(b.max_x, x),
        b.min_y = std::min(b.min_y, y), b.max_y = std::max(b.max_y, y);
  if (b.count) b.x /= b.count, b.y /= b.count;
  return b;
}

}  // namespace kaiten::test
