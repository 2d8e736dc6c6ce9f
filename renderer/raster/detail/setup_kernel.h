// kaiten rasterizer, setup's first step for eight triangles at once (structure of arrays):
// whether each is finite, inside the frustum, crossing a clipping plane, culled, or too
// small to hold a sample, as submit and setup (setup.cpp) would decide it alone. The
// triangles left are snapped and finished one by one, in their order; those that cross a
// plane go to submit to be clipped.
//
// Compiled once per SIMD target with the tile stages (simd_<target>.cpp, tile_kernel.h);
// the scalar target submits every triangle by itself, the reference the others match.
// Only exact operations decide: the scalar code's float comparisons (per vertex, once, in
// transform: pipeline::outcode), integer arithmetic, and the area in double, where
// products of 24-bit differences are exact.
#ifndef KAITEN_TILE_TARGET
#error "define KAITEN_TILE_TARGET (simd_<target>.cpp) before including setup_kernel.h"
#endif

// Wide vectors pass only between inlined helpers, so no ABI is at stake; GCC says so at
// the end of the file, so the warning stays off to the end of it (simd_<target>.cpp ends
// with this header).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace kaiten::pipeline::KAITEN_TILE_TARGET {

#if defined(KAITEN_TILE_SCALAR)

void setup_group(Renderer::Impl& r, Chunk& chunk, std::uint32_t item, std::size_t first, int n, Cull cull) {
  const auto& triangles = r.items[item].mesh->triangles;
  const std::size_t vb = r.item_vertex_base[item];
  for (int l = 0; l < n; ++l) {
    const auto& tri = triangles[first + std::size_t(l)];
    std::array<ClipVertex, 3> v;
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = vb + tri[std::size_t(k)];
      v[std::size_t(k)] = {r.clip[i], &r.shade[i], &r.screen[i]};
    }
    chunk.stats.triangles++;
    r.submit(chunk, v, item, cull);
  }
}

#else

constexpr int kGroup = kSetupGroup;
typedef std::int32_t IxG __attribute__((vector_size(4 * kGroup)));
typedef double DxG __attribute__((vector_size(8 * kGroup)));

template <class T> [[gnu::always_inline]] inline IxG load(const T (&a)[kGroup]) {
  IxG v;
  std::memcpy(&v, a, sizeof v);
  return v;
}
[[gnu::always_inline]] inline IxG min(IxG a, IxG b) { return a < b ? a : b; }
[[gnu::always_inline]] inline IxG max(IxG a, IxG b) { return a < b ? b : a; }
[[gnu::always_inline]] inline DxG wide(IxG v) { return __builtin_convertvector(v, DxG); }

// Whether [lo, hi] (fixed point) holds a sample position along an axis: holds_sample
// (setup.cpp), with floor division by kOne as a shift.
[[gnu::always_inline]] inline IxG holds(IxG lo, IxG hi, const std::array<int, 2>& offsets) {
  static_assert(kOne == 256);
  const IxG first = (lo - int(kOne / 2) - offsets[1] + int(kOne - 1)) >> 8;
  return first * int(kOne) + int(kOne / 2) + offsets[0] <= hi;
}

void setup_group(Renderer::Impl& r, Chunk& chunk, std::uint32_t item, std::size_t first, int n, Cull cull) {
  const auto& triangles = r.items[item].mesh->triangles;
  const std::size_t vb = r.item_vertex_base[item];
  std::uint32_t id[3][kGroup], code[3][kGroup];
  std::int32_t sx[3][kGroup], sy[3][kGroup];
  for (int l = 0; l < kGroup; ++l) {
    const auto& tri = triangles[first + std::size_t(l < n ? l : 0)];  // lanes past n repeat the first
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = std::uint32_t(vb + tri[std::size_t(k)]);
      const ScreenVertex& p = r.screen[v];
      id[k][l] = v, code[k][l] = p.outcode, sx[k][l] = p.X, sy[k][l] = p.Y;
    }
  }
  // submit's tests, from the vertices' outcodes: not finite, or all three outside one side
  // of the frustum; crossing a clipping plane.
  const IxG any = load(code[0]) | load(code[1]) | load(code[2]), every = load(code[0]) & load(code[1]) & load(code[2]);
  const IxG bad = ((any & int(outcode::kNotFinite)) | (every & int(outcode::kOutside))) != 0;
  const IxG crossing = (any & int(outcode::kCrossing)) != 0;
  // setup's tests on the snapped vertices: zero area, the culled side, a box off screen or
  // holding no sample position. The others' coordinates are zeroed, so nothing overflows.
  const IxG inside = ~(bad | crossing);
  IxG X[3], Y[3];
  for (int k = 0; k < 3; ++k) X[k] = load(sx[k]) & inside, Y[k] = load(sy[k]) & inside;
  static_assert((kGuardPixels + FrameSettings::kMaxSize / 2) * kOne < double(1 << 23), "a vertex inside the guard band fits 23 bits");
  const DxG area = wide(X[2] - X[0]) * wide(Y[1] - Y[0]) - wide(Y[2] - Y[0]) * wide(X[1] - X[0]);
  const IxG back = __builtin_convertvector(area < 0, IxG);
  IxG culled = __builtin_convertvector(area == 0, IxG);
  if (cull == Cull::Back) culled |= back;
  if (cull == Cull::Front) culled |= ~back;
  const IxG minx = min(min(X[0], X[1]), X[2]), maxx = max(max(X[0], X[1]), X[2]);
  const IxG miny = min(min(Y[0], Y[1]), Y[2]), maxy = max(max(Y[0], Y[1]), Y[2]);
  const IxG x0 = max(minx >> 8, IxG{}), x1 = min(maxx >> 8, IxG{} + (r.settings.width - 1));
  const IxG y0 = max(miny >> 8, IxG{}), y1 = min(maxy >> 8, IxG{} + (r.settings.height - 1));
  const IxG empty = (x0 > x1) | (y0 > y1) | ~holds(minx, maxx, r.sample_x) | ~holds(miny, maxy, r.sample_y);
  const IxG draw = ~(bad | crossing | culled | empty);
  // The triangles drawn as they are, snapped (all of them before the first is finished: a
  // load of what was just stored in pieces would wait for the stores).
  Snapped snapped[kGroup];
  std::array<ClipVertex, 3> vertices[kGroup];
  for (int l = 0; l < n; ++l) {
    if (!draw[l]) continue;
    Snapped& s = snapped[l];
    for (int k = 0; k < 3; ++k) {
      const ScreenVertex& p = r.screen[id[k][l]];
      s.X[k] = p.X, s.Y[k] = p.Y, s.z[k] = p.z, s.inv_w[k] = p.inv_w;
      vertices[l][std::size_t(k)] = {r.clip[id[k][l]], &r.shade[id[k][l]], &p};
    }
    s.area = std::int64_t(area[l]), s.box = {x0[l], y0[l], x1[l], y1[l]};
  }
  for (int l = 0; l < n; ++l) {  // in submission order
    chunk.stats.triangles++;
    if (draw[l]) {
      r.finish(chunk, vertices[l], snapped[l], item);
    } else if (bad[l]) {
      chunk.stats.rejected++;
    } else if (crossing[l]) {  // clipped, one at a time
      std::array<ClipVertex, 3> v;
      for (int k = 0; k < 3; ++k) v[std::size_t(k)] = {r.clip[id[k][l]], &r.shade[id[k][l]], &r.screen[id[k][l]]};
      r.submit(chunk, v, item, cull);
    } else if (culled[l]) {
      chunk.stats.culled++;
    } else {  // off screen, or between the samples
      chunk.stats.rejected++;
    }
  }
}

#endif

}  // namespace kaiten::pipeline::KAITEN_TILE_TARGET
