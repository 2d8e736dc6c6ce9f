// kaiten rasterizer, the tile stages and setup's triangle groups (detail/tile_kernel.h,
// setup_kernel.h) for the baseline the compiler targets (SSE2 on x86-64, "vector"
// elsewhere).
#include "detail/simd.h"
#include "detail/coverage.h"

#include <cstring>

#if defined(__x86_64__)
#define KAITEN_TILE_TARGET sse2
#define KAITEN_TILE_SHADE_BLOCK 4  // floats in a register
#else
#define KAITEN_TILE_TARGET vector
#endif
#define KAITEN_TILE_LANES 4
#include "detail/tile_kernel.h"
#include "detail/setup_kernel.h"
