// kaiten rasterizer, the tile stages and setup's triangle groups (detail/tile_kernel.h,
// setup_kernel.h) with no vector code: coverage pixel by pixel, every triangle submitted
// by itself, and CMake compiles this file with the compiler's vectorizers off. The
// reference every SIMD target must match byte for byte.
#include "detail/simd.h"
#include "detail/coverage.h"

#include <cstring>

#define KAITEN_TILE_SCALAR
#define KAITEN_TILE_TARGET scalar
#define KAITEN_TILE_SHADE_BLOCK 1  // floats in a register (none: no padding)
#include "detail/tile_kernel.h"
#include "detail/setup_kernel.h"
