// ꟻLIP's inner loop, the spatial filters' taps, compiled once per SIMD target as the
// rasterizer's tile stages are (compare/flip_simd_<target>.cpp include this after their
// headers; internal, not installed and turn the target's instructions on for it alone), in namespace
// kaiten::pipeline::<target>::flip. The same bytes on every target: each pixel's sum is taken
// tap by tap in the same order, the same IEEE operations on every lane, no contraction into
// FMA (-ffp-contract=off).
#ifndef KAITEN_FLIP_TARGET
#error "compare/flip_kernel.h is included by a compare/flip_simd_<target>.cpp, which names its target"
#endif

#include <cstddef>

namespace kaiten::pipeline::KAITEN_FLIP_TARGET::flip {

// dst[x] = sum_k w[k] src[k][x] over the taps, for x in [0, width).
void taps(const float* w, std::size_t n, const float* const* src, float* dst, int width) {
  for (int x = 0; x < width; ++x) dst[x] = w[0] * src[0][x];
  for (std::size_t k = 1; k < n; ++k) {
    const float wk = w[k];
    const float* __restrict s = src[k];
    float* __restrict d = dst;
    for (int x = 0; x < width; ++x) d[x] += wk * s[x];
  }
}

}  // namespace kaiten::pipeline::KAITEN_FLIP_TARGET::flip
