// kaiten rasterizer, the tile stages and setup's triangle groups (detail/tile_kernel.h,
// setup_kernel.h) for AVX-512 (F, BW, DQ, VL).
#include "detail/simd.h"
#include "detail/coverage.h"

#include <cstring>
#include <immintrin.h>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512bw,avx512dq,avx512vl"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl")
#endif
#define KAITEN_TILE_TARGET avx512
#define KAITEN_TILE_SHADE_BLOCK 16  // floats in a register
#define KAITEN_TILE_LANES 16  // pixels of a row at once
#define KAITEN_TILE_AVX512  // VPCOMPRESSD packs the passing lanes, VPSCATTERDD writes the shaded ones
#include "detail/tile_kernel.h"
#include "detail/setup_kernel.h"
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
