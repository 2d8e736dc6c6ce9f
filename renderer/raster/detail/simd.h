// kaiten rasterizer, inside: the stages compiled once per SIMD target (simd_<target>.cpp
// from tile_kernel.h and setup_kernel.h), each in a namespace of its own, and the table
// simd.cpp chooses from.
#pragma once

#include "pipeline.h"

#include <chrono>

namespace kaiten::pipeline {

// Stage times of tiles (Renderer::profile): with shade false, the fragments that pass the
// depth test are dropped unshaded, so coverage and depth are timed alone.
struct TileClock {
  bool shade = true;
  double work_ms = 0;     // the tile's triangles: coverage, depth and (if shade) shading
  double resolve_ms = 0;  // the resolve, and the background of empty tiles
};

#define KAITEN_DECLARE_TARGET(name)                                         \
  namespace name {                                                               \
  void render_tile(const Renderer::Impl& r, int tile, Image& out);               \
  void profile_tile(const Renderer::Impl& r, int tile, Image& out, TileClock& clock); \
  void setup_group(Renderer::Impl& r, Chunk& chunk, std::uint32_t item, std::size_t first, int n, Cull cull); \
  }
KAITEN_DECLARE_TARGET(scalar)
#if defined(__x86_64__)
KAITEN_DECLARE_TARGET(sse2)
KAITEN_DECLARE_TARGET(sse4)
KAITEN_DECLARE_TARGET(avx2)
KAITEN_DECLARE_TARGET(avx512)
#else
KAITEN_DECLARE_TARGET(vector)
#endif
#undef KAITEN_DECLARE_TARGET

}  // namespace kaiten::pipeline
