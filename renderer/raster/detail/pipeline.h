// kaiten renderer, inside the rasterizer: the state of a frame and the declarations of its
// stages, each stage in a file of its own (raster.h has the pipeline as a whole):
//
//   transform.cpp   the vertex stage: model -> world -> clip space, Gouraud lighting
//   setup.cpp       the primitive stage: clip in homogeneous space, snap to fixed point,
//                   cull, set up edge functions and the depth plane, bin to 64x64 tiles
//   coverage.h      a triangle's covered samples inside a tile, pixel by pixel (integer
//                   edge functions)
//   setup_kernel.h  setup's first step for eight triangles at once: finite, in the
//                   frustum, crossing a plane, culled, holding a sample
//   tile_kernel.h   a tile: coverage eight pixels at a time, depth test, shading in
//                   structure-of-arrays batches (interpolated per triangle, lit across
//                   triangles), the samples box-filtered into the image (at one sample
//                   written into it in place)
//   simd_<target>.cpp  the two kernels compiled once per SIMD target
//   simd.cpp        the SIMD target chosen at run time (simd.h)
//
// Internal: not installed, included only by the rasterizer's own files.
#pragma once


#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "../raster.h"
#include "../../io/parallel.h"

namespace kaiten {

namespace pipeline {

constexpr int kSubpixelBits = 8;
constexpr std::int64_t kOne = 1 << kSubpixelBits;  // one pixel in fixed point
constexpr int kTile = 64;                           // tile side in pixels
constexpr double kGuardPixels = 16384;              // half-width of the guard band
constexpr int kMaxSamples = 8;
constexpr int kSetupGroup = 8;                      // triangles setup decides together

// What shading needs at a vertex, in world space.
struct ShadeVertex {
  Vec3f world;
  Vec3f normal;
  Vec2f uv;
  Vec3f color;           // per-vertex colour (white when the mesh has none)
  Vec3f lit_diffuse;     // Gouraud only: ambient + diffuse light reaching the vertex
  Vec3f lit_specular;    // Gouraud only: specular light
};

// Where a clip-space vertex lies, as bits (Renderer::Impl::outcode): the per-vertex halves
// of submit's tests, which a triangle combines with | (crossing a plane, not finite) and &
// (all three outside one side of the frustum).
namespace outcode {
constexpr std::uint32_t kOutside = 0x3f;     // bit p: x > w, x < -w, y > w, y < -w, z > w, z < -w
constexpr std::uint32_t kCrossing = 0xfc0;   // bit 6 + p: behind clipping plane p (plane_distances)
constexpr std::uint32_t kNotFinite = 0x1000;
}  // namespace outcode

// A vertex in window coordinates: snapped to 1/256 pixel (round to nearest even, from the
// viewport transform in double), window depth in [0, 1], 1/w, and its outcode. Valid for
// w > 0; X and Y are exact inside the guard band, the only place setup reads them (they
// saturate far outside it).
struct ScreenVertex {
  std::int32_t X, Y;
  float z, inv_w;
  std::uint32_t outcode;
};

inline ScreenVertex to_screen(const Vec4f& p, int width, int height) {
  constexpr double kSaturate = double(1 << 30);
  const auto snap = [&](double v) { return std::int32_t(std::llrint(std::clamp(v, -kSaturate, kSaturate))); };
  const double iw = 1.0 / double(p.w);
  return {snap((double(p.x) * iw * 0.5 + 0.5) * width * double(kOne)), snap((0.5 - double(p.y) * iw * 0.5) * height * double(kOne)),
          float(double(p.z) * iw * 0.5 + 0.5), float(iw), 0};
}

struct ClipVertex {
  Vec4f clip;
  const ShadeVertex* shade;    // for clipped vertices, into the chunk's pool
  const ScreenVertex* screen;  // computed once per mesh vertex by transform; null for clipped ones
};

// A triangle ready for the tiles. Edge i is opposite vertex i; its function
// E_i(X, Y) = a_i X + b_i Y + c_i (X, Y in 1/256 pixel) is positive inside, and c_i already
// carries the top-left bias, so a sample is covered when all three are >= 0.
struct SetupTriangle {
  std::array<std::int64_t, 3> c;
  std::array<std::int32_t, 3> a, b;
  std::array<std::int32_t, 3> bias;  // 1 on edges that are not top-left: E_true = E + bias
  std::int32_t x0, y0, x1, y1;       // pixel bounding box, inclusive, on screen
  std::int64_t X0, Y0;               // vertex 0 in fixed point (depth plane origin)
  float inv_area;
  float z0, dzdx, dzdy;              // window depth plane, per fixed-point unit
  std::array<float, 3> inv_w;
  std::array<const ShadeVertex*, 3> v;
  Vec3f face_normal;                 // world space, facing the viewer's side
  std::uint32_t item;
  bool back_facing;
};

// A triangle snapped to the screen, as setup decides on it: its vertices in window
// coordinates, twice its signed area and its pixel box (x0, y0, x1, y1), inclusive.
struct Snapped {
  std::array<std::int64_t, 3> X, Y;
  std::array<float, 3> z, inv_w;
  std::int64_t area;
  std::array<std::int32_t, 4> box;
};

struct Chunk {
  std::vector<SetupTriangle> triangles;
  std::deque<ShadeVertex> pool;                // vertices made by clipping (stable addresses)
  std::vector<std::vector<std::uint32_t>> bins; // per tile: indices into triangles
  RenderStats stats;
};

// A depth map of the items seen from a light (or, for the contact shadow, from above):
// window depth a texel, row 0 at the top, as the renderer's depth buffer keeps it.
struct ShadowMap {
  int size = 0;
  std::vector<float> depth;
  Mat4f clip_from_world;
  bool perspective = false;
  float offset = 0;  // how far a receiver is moved along its normal first (about two texels, in world units)
  int radius = 0;    // the filter's, in texels
  // The nearest and farthest depth of each kSpan x kSpan block: where a filter's texels all lie
  // in blocks wholly in front of a receiver, or wholly behind it, they all compare alike.
  static constexpr int kSpan = 8;
  int blocks = 0;
  std::vector<float> nearest, farthest;
  void summarize();

  // How much of the light reaches a world point with this normal: 1 lit, 0 in shadow, the
  // fraction of the tent-filtered texels round it that do not hide it. The same operations on
  // every SIMD target (called lane by lane).
  float visibility(float x, float y, float z, float nx, float ny, float nz) const;
};

// The contact shadow: a depth map of what stands on the ground, seen from just below it
// looking up (the lowest surface above each point), made darknesses and blurred.
struct ContactShadow {
  ShadowMap map;
  float ground_y = 0, reach = 1;
  float top = 0, depth_range = 1;  // the casters' top in world y, and the world height the map's depths span
  // How dark the ground is at (x, z), 0 to 1: the filtered nearness of what is above it.
  float darkness(float x, float z) const;
};

struct FrameLight {
  bool point;
  Vec3f vector;  // unit direction towards the light, or position
  Vec3f color;
  const ShadowMap* shadow = nullptr;
};

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// x^n for the integer exponents materials use (by squaring: exact to a few ulps and far
// faster than pow), pow otherwise.
inline float power(float x, float n) {
  if (n == std::floor(n) && n >= 0 && n <= 1024) {
    auto k = unsigned(n);
    float r = 1, b = x;
    while (k) {
      if (k & 1) r *= b;
      b *= b;
      k >>= 1;
    }
    return r;
  }
  return std::pow(x, n);
}

// One channel, linear value written as is: what OpenGL's float-to-unorm conversion does.
inline std::uint8_t encode_raw(float c) {
  return c > 0.0f ? (c < 1.0f ? std::uint8_t(c * 255.0f + 0.5f) : std::uint8_t(255)) : std::uint8_t(0);
}

// The order of two clip vertices used to make clipping symmetric: an edge shared by two
// triangles is cut at the same point whichever way round it is walked.
inline bool before(const Vec4f& p, const Vec4f& q) {
  if (p.x != q.x) return p.x < q.x;
  if (p.y != q.y) return p.y < q.y;
  if (p.z != q.z) return p.z < q.z;
  return p.w < q.w;
}

// Fragments of one triangle in one tile that passed the depth test, interpolated together
// as structure-of-arrays (tile_kernel.h lights those of several triangles at once) so the
// loops compile to SIMD (exact IEEE operations only: the bytes do not depend on the vector
// width).
struct Batch {
  static constexpr int kSize = 256;
  static_assert(kTile * kTile <= 0x10000, "a pixel's place in the tile fits where's low 16 bits");
  int n = 0;
  alignas(32) float l1[kSize], l2[kSize];  // screen-space barycentrics of vertices 1, 2
  std::uint32_t where[kSize];              // y * kTile + x in the tile | the samples that passed the depth test << 16
};

}  // namespace pipeline

struct Renderer::Impl {
  using ShadeVertex = pipeline::ShadeVertex;
  using ClipVertex = pipeline::ClipVertex;
  using ScreenVertex = pipeline::ScreenVertex;
  using SetupTriangle = pipeline::SetupTriangle;
  using Chunk = pipeline::Chunk;
  using Snapped = pipeline::Snapped;
  using FrameLight = pipeline::FrameLight;
  using Batch = pipeline::Batch;
  static constexpr int kTile = pipeline::kTile;
  static constexpr std::int64_t kOne = pipeline::kOne;
  static constexpr int kMaxSamples = pipeline::kMaxSamples;
  static constexpr double kGuardPixels = pipeline::kGuardPixels;

  FrameSettings settings;
  std::vector<std::array<int, 2>> samples;  // fixed-point offsets from the pixel centre
  std::array<int, 2> sample_x{}, sample_y{};  // the smallest and largest offset along each axis
  int tiles_x = 0, tiles_y = 0;
  double guard_x = 0, guard_y = 0;  // guard band in NDC units
  RenderStats stats;

  // Per frame.
  std::vector<Vec4f> clip;
  std::vector<ShadeVertex> shade;
  std::vector<ScreenVertex> screen;  // of the vertices in front of the eye (w > 0)
  std::vector<std::size_t> item_vertex_base, item_triangle_base;
  std::vector<Chunk> chunks;
  std::vector<FrameLight> lights;
  std::deque<pipeline::ShadowMap> shadows;                  // the lights' (FrameLight::shadow points into it)
  std::unique_ptr<pipeline::ContactShadow> contact;         // when an item is the ground
  std::unique_ptr<Renderer> shadow_renderer;      // renders them, kept from frame to frame
  mutable std::vector<float> pixel_depth;  // resolved: the nearest sample of each pixel (each tile writes its own)
  Vec3f eye;
  std::span<const DrawItem> items;

  explicit Impl(const FrameSettings& s) : settings(s) {
    settings.validate();
    simd_target();  // a KAITEN_SIMD this machine cannot run is refused before any work
    for (const auto& p : sample_pattern(settings.samples)) samples.push_back({p[0] * 16, p[1] * 16});
    sample_x = {samples[0][0], samples[0][0]}, sample_y = {samples[0][1], samples[0][1]};
    for (const auto& p : samples) {
      sample_x = {std::min(sample_x[0], p[0]), std::max(sample_x[1], p[0])};
      sample_y = {std::min(sample_y[0], p[1]), std::max(sample_y[1], p[1])};
    }
    tiles_x = (settings.width + kTile - 1) / kTile;
    tiles_y = (settings.height + kTile - 1) / kTile;
    guard_x = kGuardPixels / (settings.width * 0.5);
    guard_y = kGuardPixels / (settings.height * 0.5);
  }

  int thread_count() const { return kaiten::thread_count(settings.threads); }

  // Run f(i) for i in [0, n) on kaiten's pool (io/parallel.h), one index per task.
  template <class F> void parallel(std::int64_t n, F&& f) {
    const int threads = thread_count();
    if (threads <= 1 || n <= 1) {
      for (std::int64_t i = 0; i < n; ++i) f(i);
      return;
    }
    kaiten::parallel_for(n, threads, [&](std::int64_t i) { f(i); });
  }

  // Call f with the sample count as a compile-time constant.
  template <class F> void with_sample_count(F&& f) const {
    switch (samples.size()) {
      case 1: return f(std::integral_constant<int, 1>{});
      case 4: return f(std::integral_constant<int, 4>{});
      default: return f(std::integral_constant<int, 8>{});
    }
  }


  // The stages, in the order a frame runs them, after the image is sized.
  void begin_frame(Image& out);                                            // raster.cpp
  void set_lights(std::span<const Light> in, const Camera& camera);                              // transform.cpp
  void make_shadows(std::span<const Light> in, std::span<const DrawItem> draw);                  // shadow.cpp
  void transform(const Camera& camera, std::span<const DrawItem> draw);    // transform.cpp
  void setup_all(bool honour_culling);                                     // setup.cpp
  // Triangles [first, first + n) of an item (n <= 8), decided together on the SIMD target
  // (simd.cpp, detail/setup_kernel.h); those that cross a clipping plane go on to submit.
  void setup_group(Chunk& chunk, std::uint32_t item, std::size_t first, int n, Cull cull);
  void submit(Chunk& chunk, const std::array<ClipVertex, 3>& v, std::uint32_t item, Cull cull);
  ClipVertex intersect(Chunk& chunk, ClipVertex a, ClipVertex b, int plane);
  void setup(Chunk& chunk, const std::array<ClipVertex, 3>& v, std::uint32_t item, Cull cull);
  // A triangle that covers samples: its edge functions and depth plane, binned (v and s
  // are put in the order that makes the edge functions positive inside).
  void finish(Chunk& chunk, std::array<ClipVertex, 3>& v, Snapped& s, std::uint32_t item);
  // A set-up triangle given its face normal (flat shading), stored and put in the bins of
  // the tiles its box touches.
  void bin(Chunk& chunk, SetupTriangle& t);
  // The signed distances of a clip-space point to the clipping planes; inside when >= 0.
  // 0 near, 1 far, 2-5 the guard band (left, right, bottom, top).
  std::array<float, 6> plane_distances(const Vec4f& p) const {
    const float gx = float(guard_x) * p.w, gy = float(guard_y) * p.w;
    return {p.z + p.w, p.w - p.z, p.x + gx, gx - p.x, p.y + gy, gy - p.y};
  }
  // The same tests as submit's, for one finite vertex (pipeline::outcode).
  std::uint32_t outcode(const Vec4f& p) const {
    const auto bit = [](bool b, int i) { return std::uint32_t(b) << i; };
    std::uint32_t code = bit(p.x > p.w, 0) | bit(p.x < -p.w, 1) | bit(p.y > p.w, 2) | bit(p.y < -p.w, 3) |
                         bit(p.z > p.w, 4) | bit(p.z < -p.w, 5);
    const std::array<float, 6> d = plane_distances(p);
    for (int i = 0; i < 6; ++i) code |= bit(d[std::size_t(i)] < 0, 6 + i);
    return code;
  }

  template <int NS, class Sink>                                             // coverage.h
  void raster(const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, Sink&& sink) const;
  // Coverage, depth, shading and resolve of one tile, on the SIMD target chosen at run
  // time (simd.cpp, detail/tile_kernel.h).
  void render_tile(int tile, Image& out) const;
};

}  // namespace kaiten
