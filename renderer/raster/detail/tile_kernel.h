// kaiten rasterizer, a tile: its triangles in submission order, their covered samples
// depth-tested in the tile's own buffers, the fragments that pass shaded in batches, then
// the samples resolved. Each tile is one thread's, so no pixel is written by two.
//
// This file is compiled once per SIMD target (simd_<target>.cpp, detail/simd.h): each
// includes every header first, then turns on its instruction set for the code below
// only (a target pragma, so no inline function of a header is ever compiled for a
// wider target than the baseline), defines KAITEN_TILE_TARGET and includes this file,
// which puts the stages in the namespace pipeline::KAITEN_TILE_TARGET.
//
// The same bytes on every target: coverage is integer arithmetic; the floating-point
// work is the same IEEE operations in the same order on every lane (a lane is one pixel
// or one fragment; nothing is summed across lanes), no contraction into FMA
// (-ffp-contract=off), so a vector of 8, 16 or 1 gives the same results. The scalar
// target (KAITEN_TILE_SCALAR) walks coverage pixel by pixel (detail/coverage.h) and is
// compiled with no vectorization: the reference the others are tested against.
#ifndef KAITEN_TILE_TARGET
#error "define KAITEN_TILE_TARGET (simd_<target>.cpp) before including tile_kernel.h"
#endif

// Vectors wider than the baseline's registers are passed only to inlined helpers of this
// file (no ABI is at stake), and GCC cannot see that interpolate's inputs are written for
// every index below n before it reads them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <cstdint>

namespace kaiten::pipeline::KAITEN_TILE_TARGET {

// Coverage works on KAITEN_TILE_LANES pixels of a row at once (8 unless the target file
// says 4: SSE has 16 registers, too few for eight 64-bit edge values of three edges; or 16:
// an AVX-512 register of 32-bit ones, 7% faster on a 720p frame of 1k triangles).
// The lane count changes no result: every lane does the same operations.
#ifndef KAITEN_TILE_LANES
#define KAITEN_TILE_LANES 8
#endif
constexpr int kLanes = KAITEN_TILE_LANES;
typedef std::int64_t I64xL __attribute__((vector_size(8 * kLanes)));
typedef std::int32_t I32xL __attribute__((vector_size(4 * kLanes)));
typedef float F32xL __attribute__((vector_size(4 * kLanes)));

// Depth is kept one plane per sample, with a margin so that eight lanes starting at any
// pixel of the tile stay inside their plane's buffer.
constexpr std::size_t kPlane = std::size_t(kTile) * kTile + kLanes;

// The shading loops run over whole blocks of kBlock fragments (a batch is padded with
// harmless ones: vertex 0's), so each compiles to whole vectors and no remainder loop.
// n is the padded count. A block is one register of floats (the target file says how
// many): small triangles queue a few fragments a batch, and every padded lane is shaded.
#ifndef KAITEN_TILE_SHADE_BLOCK
#define KAITEN_TILE_SHADE_BLOCK 8
#endif
constexpr int kBlock = KAITEN_TILE_SHADE_BLOCK;
#define KAITEN_LANES(i) \
  for (int block_ = 0; block_ < n; block_ += kBlock) for (int i = block_; i < block_ + kBlock; ++i)

// x[i]^e for a whole batch: by squaring for integer exponents, in loops that vectorize.
// The products are those of result = 1; for each bit of e from the lowest: if set, result
// *= x; x *= x — without the multiplications by 1 and the square no bit uses.
static void power_in_place(float* x, int n, float e) {
  if (e == std::floor(e) && e >= 0 && e <= 1024) {
    auto k = unsigned(e);
    if (k == 0) {
      KAITEN_LANES(i) x[i] = 1.0f;
      return;
    }
    for (; !(k & 1); k >>= 1) KAITEN_LANES(i) x[i] *= x[i];
    if (k == 1) return;  // a power of two: x is the result
    alignas(64) float result[Batch::kSize];
    KAITEN_LANES(i) result[i] = x[i];
    for (k >>= 1; k; k >>= 1) {
      KAITEN_LANES(i) x[i] *= x[i];
      if (k & 1) KAITEN_LANES(i) result[i] *= x[i];
    }
    KAITEN_LANES(i) x[i] = result[i];
    return;
  }
  KAITEN_LANES(i) x[i] = std::pow(x[i], e);
}

// A Vec3 attribute of the triangle's vertices interpolated into three arrays.
[[gnu::always_inline]] inline void interpolate(const Vec3f& a, const Vec3f& b, const Vec3f& c, const float* b0, const float* b1,
                        const float* b2, int n, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
  KAITEN_LANES(i) {
    ox[i] = a.x * b0[i] + b.x * b1[i] + c.x * b2[i];
    oy[i] = a.y * b0[i] + b.y * b1[i] + c.y * b2[i];
    oz[i] = a.z * b0[i] + b.z * b1[i] + c.z * b2[i];
  }
}

[[gnu::always_inline]] inline void fill(float* __restrict x, int n, float v) {
  KAITEN_LANES(i) x[i] = v;
}

// The shading stage, in two steps. A triangle's fragments (Batch) are interpolated as
// soon as its coverage is done: perspective-correct weights, then the attributes its
// material reads, appended to the tile's Fragments; those of several triangles of one
// item are then lit, encoded and written together, so that small triangles, a few
// fragments each, still fill whole vectors. The same operations on each fragment as one
// batch per triangle gave, and the writes in the order the fragments passed the depth
// test. They are lit once kShadeAt wait (more would not stay in the first-level cache).
struct Fragments {
  static constexpr int kSize = Batch::kSize;
  static constexpr int kShadeAt = 64;
  int n = 0;
  std::uint32_t item = 0;
  std::uint32_t where[kSize];  // as Batch::where
  alignas(64) float red[kSize], green[kSize], blue[kSize];  // the surface colour
  alignas(64) float u[kSize], v[kSize];                      // texture coordinates
  alignas(64) float dx[kSize], dy[kSize], dz[kSize], sx[kSize], sy[kSize], sz[kSize];  // Gouraud light
  alignas(64) float nx[kSize], ny[kSize], nz[kSize], flip[kSize];  // the normal, and its side
  alignas(64) float px[kSize], py[kSize], pz[kSize];               // the world position
};

[[gnu::always_inline]] inline int padded(int count) { return (count + kBlock - 1) / kBlock * kBlock; }

template <int NS> static void shade_fragments(const Renderer::Impl& r, Fragments& f, std::uint32_t* color);

// A triangle's fragments interpolated into f (lit first if f holds another item's, or
// has no room), and f lit once enough wait.
template <int NS>
static void interpolate_batch(const Renderer::Impl& r, const SetupTriangle& t, Batch& batch, Fragments& f, std::uint32_t* color) {
  constexpr int N = Batch::kSize;
  const int count = batch.n;
  const int n = padded(count);
  if (f.n > 0 && (f.item != t.item || f.n + n > Fragments::kSize)) shade_fragments<NS>(r, f, color);
  f.item = t.item;
  for (int i = count; i < n; ++i) batch.l1[i] = 0, batch.l2[i] = 0;
  batch.n = 0;
  const Material& m = r.items[t.item].material;
  const ShadeVertex& v0 = *t.v[0];
  const ShadeVertex& v1 = *t.v[1];
  const ShadeVertex& v2 = *t.v[2];
  alignas(64) float b0[N], b1[N], b2[N];
  KAITEN_LANES(i) {  // perspective-correct weights: barycentrics over w, renormalized
    const float l1 = batch.l1[i], l2 = batch.l2[i], l0 = 1.0f - l1 - l2;
    const float p0 = l0 * t.inv_w[0], p1 = l1 * t.inv_w[1], p2 = l2 * t.inv_w[2];
    const float inv = 1.0f / (p0 + p1 + p2);
    b0[i] = p0 * inv, b1[i] = p1 * inv, b2[i] = p2 * inv;
  }
  const int o = f.n;
  float* __restrict red = f.red + o;
  float* __restrict green = f.green + o;
  float* __restrict blue = f.blue + o;
  if (m.vertex_colors) {  // (else the item's colour, which shade_fragments fills in)
    interpolate(v0.color, v1.color, v2.color, b0, b1, b2, n, red, green, blue);
    KAITEN_LANES(i) red[i] *= m.base_color.x, green[i] *= m.base_color.y, blue[i] *= m.base_color.z;
  }
  if (m.texture || m.checker.scale > 0) {
    KAITEN_LANES(i) {
      const Vec2f uv = v0.uv * b0[i] + v1.uv * b1[i] + v2.uv * b2[i];
      f.u[o + i] = uv.x, f.v[o + i] = uv.y;
    }
  }
  if (m.shading == Shading::Gouraud) {
    interpolate(v0.lit_diffuse, v1.lit_diffuse, v2.lit_diffuse, b0, b1, b2, n, f.dx + o, f.dy + o, f.dz + o);
    interpolate(v0.lit_specular, v1.lit_specular, v2.lit_specular, b0, b1, b2, n, f.sx + o, f.sy + o, f.sz + o);
  } else if (m.shading == Shading::Flat || m.shading == Shading::Phong) {
    if (m.shading == Shading::Phong) {
      interpolate(v0.normal, v1.normal, v2.normal, b0, b1, b2, n, f.nx + o, f.ny + o, f.nz + o);
      fill(f.flip + o, n, t.back_facing ? -1.0f : 1.0f);  // two-sided: a back face is lit from its side
    } else {
      fill(f.nx + o, n, t.face_normal.x), fill(f.ny + o, n, t.face_normal.y), fill(f.nz + o, n, t.face_normal.z);
    }
    interpolate(v0.world, v1.world, v2.world, b0, b1, b2, n, f.px + o, f.py + o, f.pz + o);
  }
  std::memcpy(f.where + o, batch.where, sizeof(std::uint32_t) * std::size_t(count));
  f.n = o + count;
  if (f.n >= Fragments::kShadeAt) shade_fragments<NS>(r, f, color);
}

// The fragments of f lit, encoded and written into the tile's samples; f is empty after.
template <int NS> static void shade_fragments(const Renderer::Impl& r, Fragments& f, std::uint32_t* color) {
  constexpr int N = Fragments::kSize;
  const int count = f.n;
  const int n = padded(count);
  f.n = 0;
  const Material& m = r.items[f.item].material;
  // The loops run on local arrays (aligned, and not aliased: GCC vectorizes them as it
  // does not the same loops on f's members), copied from f with their padding cleared.
  // (By whole blocks, not by calls to memcpy and memset: 2% of a 1k-triangle frame.)
  typedef float Block __attribute__((vector_size(4 * kBlock)));
  typedef std::int32_t BlockLanes __attribute__((vector_size(4 * kBlock)));
  BlockLanes lane{};
  for (int i = 0; i < kBlock; ++i) lane[i] = i;
  const auto local = [&](float* to, const float* from) {
    for (int i = 0; i < n; i += kBlock) {
      Block b;
      std::memcpy(&b, from + i, sizeof b);
      b = lane + i < count ? b : Block{};  // harmless lanes, never written
      std::memcpy(to + i, &b, sizeof b);
    }
  };
  alignas(64) float red[N], green[N], blue[N];
  if (m.vertex_colors)
    local(red, f.red), local(green, f.green), local(blue, f.blue);
  else
    fill(red, n, m.base_color.x), fill(green, n, m.base_color.y), fill(blue, n, m.base_color.z);
  if (m.texture || m.checker.scale > 0) {
    alignas(64) float tu[N], tv[N];
    local(tu, f.u), local(tv, f.v);
    KAITEN_LANES(i) {
      const Vec2f uv{tu[i], tv[i]};
      Vec3f c{red[i], green[i], blue[i]};
      if (m.texture) c = hadamard(c, m.texture->sample(uv, m.filter));
      if (m.checker.scale > 0) {
        const auto cx = std::int64_t(std::floor(uv.x * m.checker.scale));
        const auto cy = std::int64_t(std::floor(uv.y * m.checker.scale));
        if ((cx + cy) & 1) c = m.checker.color;
      }
      red[i] = c.x, green[i] = c.y, blue[i] = c.z;
    }
  }
  if (m.shading == Shading::Gouraud) {
    alignas(64) float dx[N], dy[N], dz[N], sx[N], sy[N], sz[N];
    local(dx, f.dx), local(dy, f.dy), local(dz, f.dz), local(sx, f.sx), local(sy, f.sy), local(sz, f.sz);
    KAITEN_LANES(i)
      red[i] = red[i] * dx[i] + sx[i], green[i] = green[i] * dy[i] + sy[i], blue[i] = blue[i] * dz[i] + sz[i];
  } else if (m.shading == Shading::Flat || m.shading == Shading::Phong) {
    alignas(64) float nx[N], ny[N], nz[N], px[N], py[N], pz[N], vx[N], vy[N], vz[N];
    local(nx, f.nx), local(ny, f.ny), local(nz, f.nz), local(px, f.px), local(py, f.py), local(pz, f.pz);
    if (m.shading == Shading::Phong) {
      alignas(64) float flip[N];
      local(flip, f.flip);
      KAITEN_LANES(i) {
        const float k = flip[i] / std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
        nx[i] *= k, ny[i] *= k, nz[i] *= k;
      }
    }
    const Vec3f eye = r.eye;
    KAITEN_LANES(i) {  // V: towards the eye
      vx[i] = eye.x - px[i], vy[i] = eye.y - py[i], vz[i] = eye.z - pz[i];
      const float k = 1.0f / std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
      vx[i] *= k, vy[i] *= k, vz[i] *= k;
    }
    alignas(64) float ar[N], ag[N], ab[N], diff[N], spec[N];
    KAITEN_LANES(i) ar[i] = red[i] * m.ambient, ag[i] = green[i] * m.ambient, ab[i] = blue[i] * m.ambient;
    for (const FrameLight& l : r.lights) {
      alignas(64) float lx[N], ly[N], lz[N];
      if (l.point) {
        KAITEN_LANES(i) {
          lx[i] = l.vector.x - px[i], ly[i] = l.vector.y - py[i], lz[i] = l.vector.z - pz[i];
          const float k = 1.0f / std::sqrt(lx[i] * lx[i] + ly[i] * ly[i] + lz[i] * lz[i]);
          lx[i] *= k, ly[i] *= k, lz[i] *= k;
        }
      } else {
        fill(lx, n, l.vector.x), fill(ly, n, l.vector.y), fill(lz, n, l.vector.z);
      }
      KAITEN_LANES(i) {
        const float ndl = nx[i] * lx[i] + ny[i] * ly[i] + nz[i] * lz[i];
        diff[i] = ndl > 0.0f ? ndl : 0.0f;                                    // Lambert
        float hx = lx[i] + vx[i], hy = ly[i] + vy[i], hz = lz[i] + vz[i];    // Blinn's half vector
        const float k = 1.0f / std::sqrt(hx * hx + hy * hy + hz * hz);
        hx *= k, hy *= k, hz *= k;
        const float ndh = nx[i] * hx + ny[i] * hy + nz[i] * hz;
        spec[i] = ndh > 0.0f ? ndh : 0.0f;
      }
      power_in_place(spec, n, m.shininess);
      if (l.shadow) {  // what of the light reaches each fragment (lane by lane: the map's lookups are not vector code)
        alignas(64) float vis[N];
        for (int i = 0; i < n; ++i)  // (a fragment the light does not reach is not looked up)
          vis[i] = diff[i] > 0.0f || spec[i] > 0.0f ? l.shadow->visibility(px[i], py[i], pz[i], nx[i], ny[i], nz[i]) : 1.0f;
        KAITEN_LANES(i) diff[i] *= vis[i], spec[i] *= vis[i];
      }
      KAITEN_LANES(i) {
        const float d = m.diffuse * diff[i], s = m.specular * spec[i];
        ar[i] += l.color.x * (red[i] * d + s);
        ag[i] += l.color.y * (green[i] * d + s);
        ab[i] += l.color.z * (blue[i] * d + s);
      }
    }
    if (r.contact && r.items[f.item].ground) {  // the ground darkened under what stands on it
      alignas(64) float keep[N];
      for (int i = 0; i < n; ++i) keep[i] = 1.0f - r.contact->darkness(px[i], pz[i]);
      KAITEN_LANES(i) ar[i] *= keep[i], ag[i] *= keep[i], ab[i] *= keep[i];
    }
    KAITEN_LANES(i) red[i] = ar[i], green[i] = ag[i], blue[i] = ab[i];
  }
  alignas(64) std::uint32_t rgba[N];  // encoded
  if (r.settings.encoding == Encoding::Raw) {
#ifndef KAITEN_TILE_SCALAR
    static_assert(kBlock % kLanes == 0, "the padded count is whole vectors");
    for (int i = 0; i < n; i += kLanes) {  // encode_raw in lanes (GCC leaves the loop below scalar)
      const auto channel = [&](const float* c) {
        F32xL v;
        std::memcpy(&v, c + i, sizeof v);
        v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // clamped to [0, 1] first (NaN to 0)
        return __builtin_convertvector(v * 255.0f + 0.5f, I32xL);  // truncated, as the cast below
      };
      const I32xL out = channel(red) | channel(green) << 8 | channel(blue) << 16 | std::int32_t(0xff000000u);
      std::memcpy(rgba + i, &out, sizeof out);
    }
#else
    KAITEN_LANES(i) {  // encode_raw, branch-free: clamped to [0, 1] first (NaN to 0)
      const float cr = red[i] > 0.0f ? (red[i] < 1.0f ? red[i] : 1.0f) : 0.0f;
      const float cg = green[i] > 0.0f ? (green[i] < 1.0f ? green[i] : 1.0f) : 0.0f;
      const float cb = blue[i] > 0.0f ? (blue[i] < 1.0f ? blue[i] : 1.0f) : 0.0f;
      rgba[i] = std::uint32_t(std::int32_t(cr * 255.0f + 0.5f)) | std::uint32_t(std::int32_t(cg * 255.0f + 0.5f)) << 8 |
                std::uint32_t(std::int32_t(cb * 255.0f + 0.5f)) << 16 | 0xff000000u;
    }
#endif
  } else {
    encode_planes(red, green, blue, rgba, std::size_t(count), Encoding::Srgb);
  }
  if constexpr (NS == 1) {  // a fragment that passed is its pixel's one sample
#if defined(KAITEN_TILE_AVX512)
    // Scattered a register at a time: where two fragments are one pixel's, the later lane's
    // write is the one that stays (VPSCATTERDD writes lanes in order), as in the loop below.
    const __m512i pixel = _mm512_set1_epi32(0xffff);
    for (int i = 0; i < count; i += 16) {
      const __mmask16 live = count - i >= 16 ? __mmask16(0xffff) : __mmask16((1u << (count - i)) - 1);
      const __m512i w = _mm512_loadu_si512(f.where + i);
      _mm512_mask_i32scatter_epi32(color, live, _mm512_and_si512(w, pixel), _mm512_load_si512(rgba + i), 4);
    }
    return;
#endif
    for (int i = 0; i < count; ++i) {
      const std::uint32_t where = f.where[i];
      color[where & 0xffff] = rgba[i];
    }
    return;
  }
  constexpr unsigned all = (1u << NS) - 1;
  for (int i = 0; i < count; ++i) {  // write the samples that passed, in order: inside a surface, all of them
    const std::uint32_t where = f.where[i];
    std::uint32_t* px = color + std::size_t(where & 0xffff) * std::size_t(NS);
    const unsigned mask = where >> 16;
    if (mask == all) {
      for (int sidx = 0; sidx < NS; ++sidx) px[sidx] = rgba[i];
      continue;
    }
    for (int sidx = 0; sidx < NS; ++sidx) px[sidx] = (mask >> sidx) & 1u ? rgba[i] : px[sidx];
  }
}

// The resolve stage: the samples of each pixel box-filtered. Raw values average as
// stored; sRGB ones are decoded, averaged in linear light and encoded again. With a
// transparent background the colour averages the covered samples only (straight alpha)
// and alpha counts them.
template <int NS>
static void resolve(const Renderer::Impl& r, const std::uint32_t* color, int tx0, int ty0, int tx1, int ty1, Image& out) {
  static_assert(NS > 1, "one sample is written into the image in place");
  constexpr int ns = NS;
  const bool transparent = r.settings.transparent;
  const float* decoded = decode_table(Encoding::Srgb);
  for (int y = ty0; y <= ty1; ++y) {
    std::uint8_t* dst = out.pixel(tx0, y);
    const std::uint32_t* row = color + std::size_t(y - ty0) * kTile * std::size_t(ns);
    for (int x = tx0; x <= tx1; ++x, dst += 4) {
      const std::uint32_t* px = row + std::size_t(x - tx0) * std::size_t(ns);
      std::uint32_t differ = 0;  // inside a surface: every sample the same, and so is their average
      for (int sidx = 1; sidx < ns; ++sidx) differ |= px[sidx] ^ px[0];
      const bool uniform = differ == 0;
      if (uniform) {  // (Raw exactly; sRGB because encode(decode(c)) = c, tested for every c)
        std::memcpy(dst, px, 4);
        continue;
      }
      unsigned alpha = 0, n = 0;
      for (int sidx = 0; sidx < ns; ++sidx) alpha += px[sidx] >> 24, n += (px[sidx] >> 24) != 0;
      dst[3] = std::uint8_t((alpha + unsigned(ns) / 2) / unsigned(ns));
      if (n == 0) {  // transparent and uncovered
        std::memcpy(dst, px, 4);
        continue;
      }
      if (r.settings.encoding == Encoding::Raw) {
        for (int ch = 0; ch < 3; ++ch) {
          unsigned sum = 0, k = 0;
          for (int sidx = 0; sidx < ns; ++sidx)
            if (!transparent || (px[sidx] >> 24) != 0) sum += (px[sidx] >> (8 * ch)) & 0xff, ++k;
          dst[ch] = std::uint8_t((sum + k / 2) / k);
        }
      } else {
        for (int ch = 0; ch < 3; ++ch) {
          float sum = 0;
          int k = 0;
          for (int sidx = 0; sidx < ns; ++sidx)
            if (!transparent || (px[sidx] >> 24) != 0) sum += decoded[(px[sidx] >> (8 * ch)) & 0xff], ++k;
          dst[ch] = encode_channel(sum / float(k), Encoding::Srgb);
        }
      }
    }
  }
}

// A fragment whose samples passed the depth test, queued for shading.
[[gnu::always_inline]] inline void queue(Batch& batch, int lx, int ly, unsigned pass, std::int64_t e1, std::int64_t e2,
                                         float inv_area) {
  const int i = batch.n++;
  batch.where[i] = std::uint32_t(ly * kTile + lx) | pass << 16;
  batch.l1[i] = float(e1) * inv_area, batch.l2[i] = float(e2) * inv_area;
}

// The fragments queued, shaded; or, when only coverage is timed (TileClock), dropped.
template <int NS, bool Shade>
[[gnu::always_inline]] inline void flush(const Renderer::Impl& r, const SetupTriangle& t, Batch& batch, Fragments& frags,
                                         std::uint32_t* color) {
  if constexpr (Shade)
    interpolate_batch<NS>(r, t, batch, frags, color);
  else
    batch.n = 0;
}

#ifdef KAITEN_TILE_SCALAR

// Coverage and depth, pixel by pixel: the reference.
template <int NS, bool Shade>
static void cover(const Renderer::Impl& r, const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, float* depth,
                  Batch& batch, Fragments& frags, std::uint32_t* color) {
  constexpr int ns = NS;
  r.raster<NS>(t, tx0, ty0, tx1, ty1, [&](int x, int y, unsigned mask, std::int64_t e1, std::int64_t e2) {
    const int lx = x - tx0, ly = y - ty0;
    float* d = depth + std::size_t(ly) * kTile + std::size_t(lx);
    const float dxc = float(std::int64_t(x) * kOne + kOne / 2 - t.X0);
    const float dyc = float(std::int64_t(y) * kOne + kOne / 2 - t.Y0);
    const float zc = t.z0 + t.dzdx * dxc + t.dzdy * dyc;  // depth at the centre
    unsigned pass = 0;
    for (int sidx = 0; sidx < ns; ++sidx) {
      if (!(mask & (1u << sidx))) continue;
      const float zs = ns == 1 ? zc : zc + t.dzdx * float(r.samples[sidx][0]) + t.dzdy * float(r.samples[sidx][1]);
      float& stored = d[std::size_t(sidx) * kPlane];
      if (zs < stored) stored = zs, pass |= 1u << sidx;  // keep the nearer fragment
    }
    if (!pass) return;
    queue(batch, lx, ly, pass, e1, e2, t.inv_area);
    if (batch.n == Batch::kSize) flush<NS, Shade>(r, t, batch, frags, color);
  });
}

#else

[[gnu::always_inline]] inline F32xL load(const float* p) {
  F32xL v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(float* p, F32xL v) { std::memcpy(p, &v, sizeof v); }
// 0, 1, 2 ... in the lanes.
template <class V> [[gnu::always_inline]] inline V lane_index() {
  V v{};
  for (int i = 0; i < kLanes; ++i) v[i] = i;
  return v;
}

// The lanes that passed, queued in order: packed to the front of each vector by their mask
// (with a permutation looked up in a table on AVX2, by VPCOMPRESSD on AVX-512), else one by
// one without branches.
// The batch has room for a whole vector past its count (flush keeps it so).
#if defined(KAITEN_TILE_PERMUTE) && KAITEN_TILE_LANES == 8
// For each mask of 8 lanes: the indices of its set lanes in order, 3 bits each, low first.
constexpr std::array<std::uint32_t, 256> kPackedLanes = [] {
  std::array<std::uint32_t, 256> table{};
  for (unsigned m = 0; m < 256; ++m)
    for (unsigned lane = 0, k = 0; lane < 8; ++lane)
      if (m & (1u << lane)) table[m] |= lane << (3 * k++);
  return table;
}();
#endif
[[gnu::always_inline]] inline void queue_lanes(Batch& batch, I32xL where, I32xL passed, F32xL l1, F32xL l2) {
  const int n = batch.n;
#if defined(KAITEN_TILE_PERMUTE) && KAITEN_TILE_LANES == 8
  __m256i w, p;
  __m256 a, b;
  std::memcpy(&w, &where, sizeof w), std::memcpy(&p, &passed, sizeof p), std::memcpy(&a, &l1, sizeof a), std::memcpy(&b, &l2, sizeof b);
  const unsigned bits = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(p)));
  const __m256i index = _mm256_and_si256(
      _mm256_srlv_epi32(_mm256_set1_epi32(int(kPackedLanes[bits])), _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21)), _mm256_set1_epi32(7));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(batch.where + n), _mm256_permutevar8x32_epi32(w, index));
  _mm256_storeu_ps(batch.l1 + n, _mm256_permutevar8x32_ps(a, index));
  _mm256_storeu_ps(batch.l2 + n, _mm256_permutevar8x32_ps(b, index));
  batch.n = n + __builtin_popcount(bits);
#elif defined(KAITEN_TILE_AVX512) && KAITEN_TILE_LANES == 16
  __m512i w, p;
  __m512 a, b;
  std::memcpy(&w, &where, sizeof w), std::memcpy(&p, &passed, sizeof p);
  std::memcpy(&a, &l1, sizeof a), std::memcpy(&b, &l2, sizeof b);
  const __mmask16 bits = _mm512_test_epi32_mask(p, p);
  _mm512_storeu_si512(batch.where + n, _mm512_maskz_compress_epi32(bits, w));
  _mm512_storeu_ps(batch.l1 + n, _mm512_maskz_compress_ps(bits, a));
  _mm512_storeu_ps(batch.l2 + n, _mm512_maskz_compress_ps(bits, b));
  batch.n = n + __builtin_popcount(unsigned(bits));
#else
  alignas(32) std::int32_t where_lanes[kLanes], passed_lanes[kLanes];
  alignas(32) float l1_lanes[kLanes], l2_lanes[kLanes];
  std::memcpy(where_lanes, &where, sizeof where), std::memcpy(passed_lanes, &passed, sizeof passed);
  std::memcpy(l1_lanes, &l1, sizeof l1), std::memcpy(l2_lanes, &l2, sizeof l2);
  int k = n;
  for (int i = 0; i < kLanes; ++i) {
    batch.where[k] = std::uint32_t(where_lanes[i]), batch.l1[k] = l1_lanes[i], batch.l2[k] = l2_lanes[i];
    k += passed_lanes[i] != 0;
  }
  batch.n = k;
#endif
}

// Coverage and depth, kLanes pixels of a row at once: the edge functions of the pixels
// (and of their samples) tested together, their depths computed, tested against
// the tile's and written where it passes; then the fragments with a passing sample queued.
template <int NS, bool Shade>
static void cover(const Renderer::Impl& r, const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, float* depth,
                  Batch& batch, Fragments& frags, std::uint32_t* color) {
  const int xa = std::max(t.x0, tx0), xb = std::min(t.x1, tx1);
  const int ya = std::max(t.y0, ty0), yb = std::min(t.y1, ty1);
  if (xa > xb || ya > yb) return;
  constexpr int ns = NS;
  const I64xL lane64 = lane_index<I64xL>();
  const I32xL lane32 = lane_index<I32xL>();
  std::int64_t step[3], off[3][NS];
  I64xL lane_step[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = std::int64_t(t.a[i]) * kOne;
    lane_step[i] = lane64 * step[i];
    for (int s = 0; s < ns; ++s) off[i][s] = std::int64_t(t.a[i]) * r.samples[s][0] + std::int64_t(t.b[i]) * r.samples[s][1];
  }
  // Rows wider than two groups of lanes are first cut to the span the triangle can cover
  // (below); testing one or two groups costs less than solving for the span (measured).
  const bool wide = xb - xa + 1 > 2 * kLanes;
  std::int64_t off_max[3] = {};  // each edge's largest sample offset (0 at one sample)
  double inv_step[3] = {};
  for (int i = 0; i < 3 && wide; ++i) {
    off_max[i] = *std::max_element(off[i], off[i] + ns);
    inv_step[i] = step[i] != 0 ? 1.0 / double(step[i]) : 0.0;
  }
  float zs_dx[NS], zs_dy[NS];  // a sample's depth from the centre's: z + dzdx * sx + dzdy * sy
  for (int s = 0; s < ns; ++s) zs_dx[s] = t.dzdx * float(r.samples[s][0]), zs_dy[s] = t.dzdy * float(r.samples[s][1]);
  const std::int64_t px0 = std::int64_t(xa) * kOne + kOne / 2;
  const std::int32_t dx0 = std::int32_t(px0 - t.X0);  // within the guard band: far inside 32 bits
  const std::int64_t bias1 = t.bias[1], bias2 = t.bias[2];
  // The edge functions in 32-bit lanes when every value the lanes can meet fits (a
  // triangle that is small, or small inside the tile: most of them), else 64-bit: the
  // same integers either way. E is affine, so its largest size over the pixels the lanes
  // visit (up to kLanes past the box's right edge) is at a corner of that rectangle.
  bool narrow = true;
  for (int i = 0; i < 3 && narrow; ++i) {
    std::int64_t largest = 0;
    for (const std::int64_t cx : {px0, std::int64_t(xb + kLanes) * kOne + kOne / 2})
      for (const int cy : {ya, yb}) {
        const std::int64_t e = t.a[i] * cx + t.b[i] * (std::int64_t(cy) * kOne + kOne / 2) + t.c[i];
        largest = std::max(largest, e < 0 ? -e : e);
      }
    std::int64_t off_size = 1;  // the bias
    for (int s = 0; s < ns; ++s) off_size = std::max(off_size, (off[i][s] < 0 ? -off[i][s] : off[i][s]) + 1);
    narrow = largest + off_size + std::int64_t(kLanes) * (step[i] < 0 ? -step[i] : step[i]) < (std::int64_t(1) << 30);
  }
  const auto rows = [&]<class EV>() {
    using E = std::remove_cvref_t<decltype(EV{}[0])>;
    EV lane_e[3];
    for (int i = 0; i < 3; ++i) lane_e[i] = __builtin_convertvector(lane_step[i], EV);
    // The sign of each lane: from the high half of a 64-bit one.
    const auto nonnegative = [](EV v) {
      if constexpr (sizeof(E) == 8)
        return __builtin_convertvector(v >> 32, I32xL) >= 0;
      else
        return v >= 0;
    };
    for (int y = ya; y <= yb; ++y) {
      const std::int64_t py = std::int64_t(y) * kOne + kOne / 2;
      std::int64_t e0 = t.a[0] * px0 + t.b[0] * py + t.c[0];  // edge functions at the first pixel's centre
      std::int64_t e1 = t.a[1] * px0 + t.b[1] * py + t.c[1];
      std::int64_t e2 = t.a[2] * px0 + t.b[2] * py + t.c[2];
      // The row's pixels that can be covered: where each edge can be >= 0 at some sample,
      // e + off_max + (x - xa) step >= 0, solved for x in double with a pixel of margin each
      // side for its rounding. Only a bound: the lanes below test every pixel exactly.
      int lo = xa, hi = xb;
      const std::int64_t e_row[3] = {e0, e1, e2};
      for (int i = 0; i < 3 && lo <= hi && wide; ++i) {
        const std::int64_t e = e_row[i] + off_max[i];
        if (step[i] == 0) {
          if (e < 0) lo = hi + 1;  // parallel to the row and outside it
          continue;
        }
        const double k = std::clamp(double(-e) * inv_step[i], -1e7, 1e7);  // x - xa where the edge crosses 0
        if (step[i] > 0)
          lo = std::max(lo, xa + int(std::floor(k)) - 1);
        else
          hi = std::min(hi, xa + int(std::ceil(k)) + 1);
      }
      if (lo > hi) continue;
      e0 += (lo - xa) * step[0], e1 += (lo - xa) * step[1], e2 += (lo - xa) * step[2];
      const float dzy = t.dzdy * float(py - t.Y0);
      const int ly = y - ty0;
      for (int x = lo; x <= hi; x += kLanes, e0 += kLanes * step[0], e1 += kLanes * step[1], e2 += kLanes * step[2]) {
        const EV E0 = E(e0) + lane_e[0], E1 = E(e1) + lane_e[1], E2 = E(e2) + lane_e[2];
        const I32xL inside = lane32 < (hi - x + 1);  // lanes past the span's end cover nothing
        I32xL covered[NS];
        for (int s = 0; s < ns; ++s) {
          const EV all = ns == 1 ? (E0 | E1 | E2) : ((E0 + E(off[0][s])) | (E1 + E(off[1][s])) | (E2 + E(off[2][s])));
          covered[s] = nonnegative(all) & inside;
        }
        // No branch on whether any lane is covered or passes (a group of a small
        // triangle's row is either about as often, so it mispredicted): a lane that
        // fails writes back the depth it read and is not queued.
        const int lx = x - tx0;
        const F32xL dxc = __builtin_convertvector(dx0 + (x - xa) * std::int32_t(kOne) + lane32 * std::int32_t(kOne), F32xL);
        const F32xL zc = (t.z0 + t.dzdx * dxc) + dzy;  // depth at the centres
        I32xL pass = inside & 0;
        for (int s = 0; s < ns; ++s) {
          float* d = depth + std::size_t(s) * kPlane + std::size_t(ly) * kTile + std::size_t(lx);
          const F32xL zs = ns == 1 ? zc : (zc + zs_dx[s]) + zs_dy[s];
          const F32xL stored = load(d);
          const I32xL nearer = covered[s] & (zs < stored);  // keep the nearer fragment
          const I32xL kept = (nearer & (I32xL)zs) | (~nearer & (I32xL)stored);
          store(d, (F32xL)kept);
          pass |= nearer & (1 << s);
        }
        const EV E1b = E1 + E(bias1), E2b = E2 + E(bias2);
        const F32xL l1 = __builtin_convertvector(E1b, F32xL) * t.inv_area, l2 = __builtin_convertvector(E2b, F32xL) * t.inv_area;
        queue_lanes(batch, (lx + ly * kTile + lane32) | (pass << 16), pass != 0, l1, l2);  // (a lane past the tile is not queued)
        if (batch.n > Batch::kSize - kLanes) flush<NS, Shade>(r, t, batch, frags, color);
      }
    }
  };
  if (narrow)
    rows.template operator()<I32xL>();
  else
    rows.template operator()<I64xL>();
}

#endif

using Clock = std::chrono::steady_clock;
inline double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// A tile. With a clock, the time of its triangles (coverage, depth and, if clock->shade,
// shading) and of its resolve are added to it.
template <int NS, bool Shade> static void render_tile_n(const Renderer::Impl& r, int tile, Image& out, TileClock* clock) {
  constexpr int ns = NS;
  const FrameSettings& settings = r.settings;
  const int tx0 = (tile % r.tiles_x) * kTile, ty0 = (tile / r.tiles_x) * kTile;
  const int tx1 = std::min(tx0 + kTile, settings.width) - 1, ty1 = std::min(ty0 + kTile, settings.height) - 1;
  const std::uint32_t clear = encode_rgb(settings.background, settings.encoding) & (settings.transparent ? 0x00ffffffu : ~0u);
  bool empty = true;
  for (const Chunk& chunk : r.chunks) empty = empty && chunk.bins[std::size_t(tile)].empty();
  const Clock::time_point start = clock ? Clock::now() : Clock::time_point{};
  if (empty) {  // nothing here: the background, with no buffers to clear or resolve
    for (int y = ty0; y <= ty1; ++y) {
      std::fill_n(reinterpret_cast<std::uint32_t*>(out.pixel(tx0, y)), tx1 - tx0 + 1, clear);
      if (settings.keep_depth)
        std::fill_n(r.pixel_depth.data() + std::size_t(y) * std::size_t(settings.width) + std::size_t(tx0), tx1 - tx0 + 1, 1.0f);
    }
    if (clock) clock->resolve_ms += ms_between(start, Clock::now());
    return;
  }
  thread_local std::vector<std::uint32_t> color;
  thread_local std::vector<float> depth;
  thread_local Batch batch;
  thread_local Fragments frags;
  frags.n = 0;
  // The tile's samples in a buffer of its own, one plane per sample, that stays in the cache:
  // resolved into the image below, or at one sample copied into it. (Drawn in the image in
  // place, a 720p frame of 1k triangles spent a tenth of its time clearing image rows that
  // had to be read from memory before they were written. Streaming stores into the image,
  // which bypass the cache, measured 3% slower at 720p and 7% at 4K than ordinary copies.)
  color.assign(std::size_t(kTile) * kTile * std::size_t(ns), clear);
  std::uint32_t* samples = color.data();
  depth.assign(kPlane * std::size_t(ns), 1.0f);
  for (const Chunk& chunk : r.chunks) {
    for (std::uint32_t index : chunk.bins[std::size_t(tile)]) {
      const SetupTriangle& t = chunk.triangles[index];
      cover<NS, Shade>(r, t, tx0, ty0, tx1, ty1, depth.data(), batch, frags, samples);
      if (batch.n) flush<NS, Shade>(r, t, batch, frags, samples);
    }
  }
  if (Shade && frags.n) shade_fragments<NS>(r, frags, samples);
  const Clock::time_point covered = clock ? Clock::now() : Clock::time_point{};
  if constexpr (ns > 1)
    resolve<NS>(r, color.data(), tx0, ty0, tx1, ty1, out);
  else
    for (int y = ty0; y <= ty1; ++y)
      std::memcpy(out.pixel(tx0, y), color.data() + std::size_t(y - ty0) * kTile, sizeof(std::uint32_t) * std::size_t(tx1 - tx0 + 1));
  if (settings.keep_depth) {
    for (int y = ty0; y <= ty1; ++y)  // the nearest sample of each pixel, for depth-tested marks
      for (int x = tx0; x <= tx1; ++x) {
        const float* d = depth.data() + std::size_t(y - ty0) * kTile + std::size_t(x - tx0);
        float m = d[0];
        for (int s = 1; s < ns; ++s) m = std::min(m, d[std::size_t(s) * kPlane]);
        r.pixel_depth[std::size_t(y) * std::size_t(settings.width) + std::size_t(x)] = m;
      }
  }
  if (clock) {
    const Clock::time_point end = Clock::now();
    clock->work_ms += ms_between(start, covered), clock->resolve_ms += ms_between(covered, end);
  }
}

void render_tile(const Renderer::Impl& r, int tile, Image& out) {
  r.with_sample_count([&](auto count) { render_tile_n<decltype(count)::value, true>(r, tile, out, nullptr); });
}

void profile_tile(const Renderer::Impl& r, int tile, Image& out, TileClock& clock) {
  r.with_sample_count([&](auto count) {
    if (clock.shade)
      render_tile_n<decltype(count)::value, true>(r, tile, out, &clock);
    else
      render_tile_n<decltype(count)::value, false>(r, tile, out, &clock);
  });
}

}  // namespace kaiten::pipeline::KAITEN_TILE_TARGET

#undef KAITEN_LANES
#undef KAITEN_TILE_LANES
#undef KAITEN_TILE_PERMUTE
#undef KAITEN_TILE_AVX512
#undef KAITEN_TILE_SHADE_BLOCK
#pragma GCC diagnostic pop
