// kaiten rasterizer, the tile stages (detail/tile_kernel.h) with no vector code: coverage
// pixel by pixel, and CMake compiles this file with the compiler's vectorizers off. The
// reference every SIMD target must match byte for byte.
#include "detail/simd.h"
#include "detail/coverage.h"

#include <cstring>

#define KAITEN_TILE_SCALAR
#define KAITEN_TILE_TARGET scalar
#include "detail/tile_kernel.h"
