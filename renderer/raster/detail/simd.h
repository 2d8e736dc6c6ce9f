// kaiten rasterizer, inside: the tile stages compiled once per SIMD target
// (tile_<target>.cpp from tile_kernel.h), each in a namespace of its own, and the table
// tile.cpp chooses from.
#pragma once

#include "pipeline.h"

namespace kaiten::pipeline {

#define KAITEN_DECLARE_TILE_TARGET(name) \
  namespace name {                        \
  void render_tile(const Renderer::Impl& r, int tile, Image& out); \
  }
KAITEN_DECLARE_TILE_TARGET(scalar)
#if defined(__x86_64__)
KAITEN_DECLARE_TILE_TARGET(sse2)
KAITEN_DECLARE_TILE_TARGET(sse4)
KAITEN_DECLARE_TILE_TARGET(avx2)
KAITEN_DECLARE_TILE_TARGET(avx512)
#else
KAITEN_DECLARE_TILE_TARGET(vector)
#endif
#undef KAITEN_DECLARE_TILE_TARGET

}  // namespace kaiten::pipeline
