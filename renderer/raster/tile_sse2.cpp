// kaiten rasterizer, the tile stages (detail/tile_kernel.h) for the baseline the compiler
// targets (SSE2 on x86-64, "vector" elsewhere): eight-lane vectors in its registers.
#include "detail/simd.h"
#include "detail/coverage.h"

#include <cstring>

#if defined(__x86_64__)
#define KAITEN_TILE_TARGET sse2
#else
#define KAITEN_TILE_TARGET vector
#endif
#define KAITEN_TILE_LANES 4
#include "detail/tile_kernel.h"
