// ꟻLIP's work on a row of pixels, compiled once per SIMD target (detail/flip_kernel.h, from
// compare/flip_simd_<target>.cpp) and chosen at run time as the rasterizer's stages are. Every
// target gives the same values to the bit: each function is the same IEEE operations in the
// same order on every lane, no contraction into FMA (-ffp-contract=off), no call into a C
// library (the powers and cube roots are kaiten's own, the same everywhere). Internal: not
// installed.
#pragma once

#include <cstddef>

namespace kaiten::flip_rows {

// The colour constants, derived once in flip.cpp: sRGB's linear RGB to CIE XYZ and back (in
// double), D65's white in XYZ, and the colour pipeline's largest difference and its remapping.
struct Colour {
  double to_xyz[3][3], to_rgb[3][3];
  float white[3];
  float cmax, pccmax;
};

// A row of one image as the comparison reads it: Hunt-adjusted L*a*b* of its filtered colour,
// and its edge and point magnitudes.
struct Seen {
  const float *l, *a, *b, *edges, *points;
};

struct Kernels {
  // dst[x] = sum_k w[k] src[k][x] over the n taps, for x in [0, width).
  void (*taps)(const float* w, std::size_t n, const float* const* src, float* dst, int width);
  // n sRGB-encoded samples to linear light, where each is an 8-bit value k / 255 (in either
  // float spelling: k x (1 / 255), and k / 255), from the two tables of those; false if any
  // is not (then out is not all written, and the caller converts them itself).
  bool (*linear8)(const float* in, std::size_t n, const float* multiplied, const float* divided, float* out);
  // Linear RGB to YCxCz, and the luminance on [0, 1] (the features' input).
  void (*opponent)(const Colour& c, const float* r, const float* g, const float* b, int width, float* y, float* cx, float* cz, float* lum);
  // Linear RGB in [0, 1] to Hunt-adjusted L*a*b*.
  void (*hunt)(const Colour& c, const float* r, const float* g, const float* b, int width, float* l, float* a, float* b_out);
  // Filtered YCxCz (the blue-yellow channel in two terms, cz + cz2) to the compared colour:
  // linear RGB clamped to the displayable, then Hunt-adjusted L*a*b*.
  void (*compared)(const Colour& c, const float* y, const float* cx, const float* cz, const float* cz2, int width, float* l, float* a,
                   float* b);
  // Each pixel's error from the two images' rows.
  void (*errors)(const Colour& c, const Seen& a, const Seen& b, int width, float* out);
  // x^y for x >= 0 (0^0 = 1), to float precision.
  float (*power)(float x, float y);
};

}  // namespace kaiten::flip_rows
