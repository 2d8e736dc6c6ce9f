// kaiten rasterizer, the coverage stage: which samples of which pixels of a tile a triangle
// covers, from its integer edge functions stepped pixel by pixel (detail/pipeline.h).
#pragma once

#include "pipeline.h"

namespace kaiten {

// Walk the pixels of a triangle inside a tile; call sink(x, y, mask, e1, e2) for each
// pixel with at least one covered sample, e1, e2 the unbiased edge values at the centre.
// NS, the sample count, is a template argument so that the one-sample loop has no
// sample loop at all.
// Kept out of line (as resolve below) so a profile names the pipeline's stages.
template <int NS, class Sink>
[[gnu::noinline]] void Renderer::Impl::raster(const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, Sink&& sink) const {
  const int xa = std::max(t.x0, tx0), xb = std::min(t.x1, tx1);
  const int ya = std::max(t.y0, ty0), yb = std::min(t.y1, ty1);
  if (xa > xb || ya > yb) return;
  constexpr int ns = NS;
  std::array<std::array<std::int64_t, kMaxSamples>, 3> off{};
  for (int i = 0; i < 3; ++i)
    for (int sidx = 0; sidx < ns; ++sidx)
      off[i][sidx] = std::int64_t(t.a[i]) * samples[sidx][0] + std::int64_t(t.b[i]) * samples[sidx][1];
  const std::int64_t step0 = std::int64_t(t.a[0]) * kOne, step1 = std::int64_t(t.a[1]) * kOne,
                     step2 = std::int64_t(t.a[2]) * kOne;
  const std::int64_t px0 = std::int64_t(xa) * kOne + kOne / 2;
  for (int y = ya; y <= yb; ++y) {
    const std::int64_t py = std::int64_t(y) * kOne + kOne / 2;
    std::int64_t e0 = t.a[0] * px0 + t.b[0] * py + t.c[0];  // edge functions at the pixel centre
    std::int64_t e1 = t.a[1] * px0 + t.b[1] * py + t.c[1];
    std::int64_t e2 = t.a[2] * px0 + t.b[2] * py + t.c[2];
    for (int x = xa; x <= xb; ++x, e0 += step0, e1 += step1, e2 += step2) {
      unsigned mask;
      if constexpr (ns == 1) {
        mask = (e0 | e1 | e2) >= 0 ? 1u : 0u;  // all three non-negative: covered
      } else {
        mask = 0;
        for (int sidx = 0; sidx < ns; ++sidx)
          if (((e0 + off[0][sidx]) | (e1 + off[1][sidx]) | (e2 + off[2][sidx])) >= 0) mask |= 1u << sidx;
      }
      if (mask) sink(x, y, mask, e1 + t.bias[1], e2 + t.bias[2]);
    }
  }
}


}  // namespace kaiten
