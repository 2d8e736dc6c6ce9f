#include "raster.h"

#include <OpenImageIO/parallel.h>
#include <OpenImageIO/thread.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <deque>
#include <thread>

namespace kaiten {

// ---------------------------------------------------------------------------------------
// Cameras, models, settings

Camera Camera::perspective(const Vec3f& eye, const Vec3f& target, const Vec3f& up, float fovy, float aspect,
                           float near, float far) {
  return {Mat4f::look_at(eye, target, up), Mat4f::perspective(fovy, aspect, near, far), eye};
}

Camera Camera::orthographic(const Vec3f& eye, const Vec3f& target, const Vec3f& up, float half_height,
                            float aspect, float near, float far) {
  const float hw = half_height * aspect;
  return {Mat4f::look_at(eye, target, up), Mat4f::orthographic(-hw, hw, -half_height, half_height, near, far), eye};
}

Mat4f model_matrix(const Quatf& orientation, const Vec3f& translation, const Vec3f& scale) {
  return Mat4f::translation(translation) * to_mat4(orientation) * Mat4f::scale(scale);
}

void FrameSettings::validate() const {
  const auto size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) throw std::invalid_argument("image size " + size + ": both sides must be at least 1");
  if (width > kMaxSize || height > kMaxSize)
    throw std::invalid_argument("image size " + size + " exceeds the largest kaiten renders, " +
                                std::to_string(kMaxSize) + "x" + std::to_string(kMaxSize));
  if (samples != 1 && samples != 4 && samples != 8)
    throw std::invalid_argument("samples " + std::to_string(samples) + ": must be 1, 4 or 8");
  if (threads < 0 || threads > 256) throw std::invalid_argument("threads " + std::to_string(threads) + ": must be 0 (all cores) to 256");
  if (!is_finite(background)) throw std::invalid_argument("background colour is not finite");
}

RenderStats& RenderStats::operator+=(const RenderStats& o) {
  triangles += o.triangles, culled += o.culled, rejected += o.rejected, clipped += o.clipped,
      rasterized += o.rasterized;
  return *this;
}

std::span<const std::array<int, 2>> sample_pattern(int samples) {
  // D3D11 standard sample positions, in 1/16 pixel from the centre (y down).
  static constexpr std::array<std::array<int, 2>, 1> one{{{0, 0}}};
  static constexpr std::array<std::array<int, 2>, 4> four{{{-2, -6}, {6, -2}, {-6, 2}, {2, 6}}};
  static constexpr std::array<std::array<int, 2>, 8> eight{
      {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}}};
  if (samples == 4) return four;
  if (samples == 8) return eight;
  return one;
}

// ---------------------------------------------------------------------------------------
// Internals

namespace {

constexpr int kSubpixelBits = 8;
constexpr std::int64_t kOne = 1 << kSubpixelBits;  // one pixel in fixed point
constexpr int kTile = 64;                           // tile side in pixels
constexpr double kGuardPixels = 16384;              // half-width of the guard band
constexpr int kMaxSamples = 8;

// What shading needs at a vertex, in world space.
struct ShadeVertex {
  Vec3f world;
  Vec3f normal;
  Vec2f uv;
  Vec3f color;           // per-vertex colour (white when the mesh has none)
  Vec3f lit_diffuse;     // Gouraud only: ambient + diffuse light reaching the vertex
  Vec3f lit_specular;    // Gouraud only: specular light
};

struct ClipVertex {
  Vec4f clip;
  const ShadeVertex* shade;  // for clipped vertices, into the chunk's pool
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

struct Chunk {
  std::vector<SetupTriangle> triangles;
  std::deque<ShadeVertex> pool;                // vertices made by clipping (stable addresses)
  std::vector<std::vector<std::uint32_t>> bins; // per tile: indices into triangles
  RenderStats stats;
};

struct FrameLight {
  bool point;
  Vec3f vector;  // unit direction towards the light, or position
  Vec3f color;
};

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// x^n for the integer exponents materials use (by squaring: exact to a few ulps and far
// faster than pow), pow otherwise.
float power(float x, float n) {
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

// x[i]^e for a whole array: by squaring for integer exponents, in loops that vectorize.
void power_in_place(float* x, int n, float e) {
  if (e == std::floor(e) && e >= 0 && e <= 1024) {
    constexpr int N = 256;
    alignas(32) float result[N], base[N];
    for (int start = 0; start < n; start += N) {
      const int m = std::min(N, n - start);
      float* v = x + start;
      std::fill_n(result, m, 1.0f);
      std::copy_n(v, m, base);
      for (auto k = unsigned(e); k; k >>= 1) {
        if (k & 1)
          for (int i = 0; i < m; ++i) result[i] *= base[i];
        for (int i = 0; i < m; ++i) base[i] *= base[i];
      }
      std::copy_n(result, m, v);
    }
    return;
  }
  for (int i = 0; i < n; ++i) x[i] = std::pow(x[i], e);
}

// One channel, linear value written as is: what OpenGL's float-to-unorm conversion does.
inline std::uint8_t encode_raw(float c) {
  return c > 0.0f ? (c < 1.0f ? std::uint8_t(c * 255.0f + 0.5f) : std::uint8_t(255)) : std::uint8_t(0);
}

// The order of two clip vertices used to make clipping symmetric: an edge shared by two
// triangles is cut at the same point whichever way round it is walked.
bool before(const Vec4f& p, const Vec4f& q) {
  if (p.x != q.x) return p.x < q.x;
  if (p.y != q.y) return p.y < q.y;
  if (p.z != q.z) return p.z < q.z;
  return p.w < q.w;
}

}  // namespace

struct Renderer::Impl {
  FrameSettings settings;
  std::vector<std::array<int, 2>> samples;  // fixed-point offsets from the pixel centre
  int tiles_x = 0, tiles_y = 0;
  double guard_x = 0, guard_y = 0;  // guard band in NDC units
  RenderStats stats;

  // Per frame.
  std::vector<Vec4f> clip;
  std::vector<ShadeVertex> shade;
  std::vector<std::size_t> item_vertex_base, item_triangle_base;
  std::vector<Chunk> chunks;
  std::vector<FrameLight> lights;
  mutable std::vector<float> pixel_depth;  // resolved: the nearest sample of each pixel (each tile writes its own)
  Vec3f eye;
  std::span<const DrawItem> items;

  explicit Impl(const FrameSettings& s) : settings(s) {
    settings.validate();
    for (const auto& p : sample_pattern(settings.samples)) samples.push_back({p[0] * 16, p[1] * 16});
    tiles_x = (settings.width + kTile - 1) / kTile;
    tiles_y = (settings.height + kTile - 1) / kTile;
    guard_x = kGuardPixels / (settings.width * 0.5);
    guard_y = kGuardPixels / (settings.height * 0.5);
  }

  int thread_count() const {
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    return settings.threads > 0 ? settings.threads : hw;
  }

  // Run f(i) for i in [0, n) on the pool, one index per task.
  template <class F> void parallel(std::int64_t n, F&& f) {
    const int threads = thread_count();
    if (threads <= 1 || n <= 1) {
      for (std::int64_t i = 0; i < n; ++i) f(i);
      return;
    }
    OIIO::thread_pool* pool = OIIO::default_thread_pool();
    if (pool->size() < threads - 1) pool->resize(threads - 1);
    OIIO::parallel_for_chunked(0, n, 1, [&](std::int64_t b, std::int64_t e) {
      for (std::int64_t i = b; i < e; ++i) f(i);
    }, OIIO::paropt(threads, OIIO::paropt::SplitDir::Y, 1));  // minitems 1: every index may be its own task
  }

  // ---- vertex stage -------------------------------------------------------------------
  void transform(const Camera& camera, std::span<const DrawItem> draw) {
    items = draw;
    eye = camera.eye;
    item_vertex_base.assign(draw.size() + 1, 0);
    item_triangle_base.assign(draw.size() + 1, 0);
    for (std::size_t i = 0; i < draw.size(); ++i) {
      if (!draw[i].mesh) throw std::invalid_argument("draw item " + std::to_string(i) + " has no mesh");
      draw[i].mesh->validate();
      item_vertex_base[i + 1] = item_vertex_base[i] + draw[i].mesh->vertex_count();
      item_triangle_base[i + 1] = item_triangle_base[i] + draw[i].mesh->triangle_count();
    }
    clip.resize(item_vertex_base.back());
    shade.resize(item_vertex_base.back());
    const Mat4f clip_from_world = camera.clip_from_world();
    constexpr std::int64_t kBlock = 4096;
    for (std::size_t i = 0; i < draw.size(); ++i) {
      const DrawItem& item = draw[i];
      const Mesh& mesh = *item.mesh;
      const Mat3f normal_from_model = [&] {  // inverse transpose: normals stay perpendicular
        const auto inv = inverse(upper_left(item.world_from_model));
        return inv ? transpose(*inv) : upper_left(item.world_from_model);
      }();
      const bool gouraud = item.material.shading == Shading::Gouraud;
      const std::size_t base = item_vertex_base[i], n = mesh.vertex_count();
      parallel(std::int64_t((n + kBlock - 1) / kBlock), [&](std::int64_t block) {
        const std::size_t end = std::min(n, std::size_t(block + 1) * kBlock);
        for (std::size_t v = std::size_t(block) * kBlock; v < end; ++v) {
          ShadeVertex& s = shade[base + v];
          s.world = transform_point(item.world_from_model, mesh.positions[v]);   // model -> world
          s.normal = normalize(normal_from_model * mesh.normals[v]);
          s.uv = mesh.uvs.empty() ? Vec2f{} : mesh.uvs[v];
          s.color = mesh.colors.empty() ? Vec3f{1, 1, 1} : mesh.colors[v];
          clip[base + v] = clip_from_world * Vec4f{s.world.x, s.world.y, s.world.z, 1};  // world -> clip
          if (gouraud) {
            const Material& m = item.material;
            Vec3f d = Vec3f{1, 1, 1} * m.ambient, sp{};
            const Vec3f view = normalize(eye - s.world);
            for (const FrameLight& l : lights) {
              const Vec3f dir = l.point ? normalize(l.vector - s.world) : l.vector;
              d += l.color * (m.diffuse * std::max(dot(s.normal, dir), 0.0f));
              sp += l.color * (m.specular * power(std::max(dot(s.normal, normalize(dir + view)), 0.0f), m.shininess));
            }
            s.lit_diffuse = d, s.lit_specular = sp;
          }
        }
      });
    }
  }

  // ---- primitive stage: clip, snap, set up, bin ---------------------------------------
  void setup_all(bool honour_culling) {
    const std::size_t total = item_triangle_base.back();
    const std::size_t per_chunk = 2048;
    const std::size_t nchunks = std::max<std::size_t>(1, (total + per_chunk - 1) / per_chunk);
    chunks.resize(nchunks);
    const std::size_t ntiles = std::size_t(tiles_x) * std::size_t(tiles_y);
    parallel(std::int64_t(nchunks), [&](std::int64_t ci) {
      Chunk& chunk = chunks[std::size_t(ci)];
      chunk.triangles.clear();
      chunk.pool.clear();
      chunk.stats = {};
      chunk.bins.resize(ntiles);
      for (auto& bin : chunk.bins) bin.clear();
      const std::size_t begin = std::size_t(ci) * per_chunk, end = std::min(total, begin + per_chunk);
      std::size_t item = std::size_t(std::upper_bound(item_triangle_base.begin(), item_triangle_base.end(), begin) -
                                     item_triangle_base.begin()) - 1;
      for (std::size_t t = begin; t < end; ++t) {
        while (t >= item_triangle_base[item + 1]) ++item;
        const auto& tri = items[item].mesh->triangles[t - item_triangle_base[item]];
        const std::size_t vb = item_vertex_base[item];
        std::array<ClipVertex, 3> v;
        for (int k = 0; k < 3; ++k) v[k] = {clip[vb + tri[k]], &shade[vb + tri[k]]};
        chunk.stats.triangles++;
        submit(chunk, v, std::uint32_t(item), honour_culling ? items[item].cull : Cull::None);
      }
    });
    stats = {};
    for (const Chunk& c : chunks) stats += c.stats;
  }

  // The signed distances of a clip-space point to the clipping planes; inside when >= 0.
  // 0 near, 1 far, 2-5 the guard band (left, right, bottom, top).
  std::array<float, 6> plane_distances(const Vec4f& p) const {
    const float gx = float(guard_x) * p.w, gy = float(guard_y) * p.w;
    return {p.z + p.w, p.w - p.z, p.x + gx, gx - p.x, p.y + gy, gy - p.y};
  }

  void submit(Chunk& chunk, const std::array<ClipVertex, 3>& v, std::uint32_t item, Cull cull) {
    for (const auto& cv : v)
      if (!is_finite(cv.clip)) return void(chunk.stats.rejected++);  // NaN/Inf: nothing to draw
    // Trivial reject: all three outside one side of the view frustum.
    const auto outside = [&](auto&& f) { return f(v[0].clip) && f(v[1].clip) && f(v[2].clip); };
    if (outside([](const Vec4f& p) { return p.x > p.w; }) || outside([](const Vec4f& p) { return p.x < -p.w; }) ||
        outside([](const Vec4f& p) { return p.y > p.w; }) || outside([](const Vec4f& p) { return p.y < -p.w; }) ||
        outside([](const Vec4f& p) { return p.z > p.w; }) || outside([](const Vec4f& p) { return p.z < -p.w; }))
      return void(chunk.stats.rejected++);
    std::array<std::array<float, 6>, 3> d{plane_distances(v[0].clip), plane_distances(v[1].clip),
                                          plane_distances(v[2].clip)};
    unsigned crossing = 0;
    for (int p = 0; p < 6; ++p)
      if (d[0][p] < 0 || d[1][p] < 0 || d[2][p] < 0) crossing |= 1u << p;
    if (!crossing) return setup(chunk, v, item, cull);
    chunk.stats.clipped++;
    // Sutherland-Hodgman against each crossed plane, in homogeneous space (before the
    // divide, where attributes are still linear).
    std::vector<ClipVertex> poly(v.begin(), v.end()), next;
    for (int p = 0; p < 6 && poly.size() >= 3; ++p) {
      if (!(crossing & (1u << p))) continue;
      next.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const ClipVertex& a = poly[i];
        const ClipVertex& b = poly[(i + 1) % poly.size()];
        const float da = plane_distances(a.clip)[std::size_t(p)], db = plane_distances(b.clip)[std::size_t(p)];
        if (da >= 0) next.push_back(a);
        if ((da >= 0) != (db >= 0)) next.push_back(intersect(chunk, a, b, p));
      }
      poly.swap(next);
    }
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) setup(chunk, {poly[0], poly[i], poly[i + 1]}, item, cull);
  }

  ClipVertex intersect(Chunk& chunk, ClipVertex a, ClipVertex b, int plane) {
    if (before(b.clip, a.clip)) std::swap(a, b);  // canonical order: see before()
    const float da = plane_distances(a.clip)[std::size_t(plane)], db = plane_distances(b.clip)[std::size_t(plane)];
    const float t = da / (da - db);
    const ShadeVertex& sa = *a.shade;
    const ShadeVertex& sb = *b.shade;
    chunk.pool.push_back({lerp(sa.world, sb.world, t), normalize(lerp(sa.normal, sb.normal, t)), lerp(sa.uv, sb.uv, t),
                          lerp(sa.color, sb.color, t), lerp(sa.lit_diffuse, sb.lit_diffuse, t),
                          lerp(sa.lit_specular, sb.lit_specular, t)});
    return {lerp(a.clip, b.clip, t), &chunk.pool.back()};
  }

  void setup(Chunk& chunk, std::array<ClipVertex, 3> v, std::uint32_t item, Cull cull) {
    const FrameSettings& s = settings;
    std::array<std::int64_t, 3> X, Y;
    std::array<float, 3> z, inv_w;
    for (int k = 0; k < 3; ++k) {
      const Vec4f& p = v[k].clip;
      const double iw = 1.0 / double(p.w);
      // Viewport transform in double, then snap to 1/256 pixel (round to nearest even).
      X[k] = std::llrint((double(p.x) * iw * 0.5 + 0.5) * s.width * double(kOne));
      Y[k] = std::llrint((0.5 - double(p.y) * iw * 0.5) * s.height * double(kOne));
      z[k] = float(double(p.z) * iw * 0.5 + 0.5);  // window depth in [0, 1]
      inv_w[k] = float(iw);
    }
    // Twice the signed area, positive when the triangle runs counter-clockwise in NDC
    // (y up; on the y-down screen the same triangle runs clockwise).
    std::int64_t area = (X[2] - X[0]) * (Y[1] - Y[0]) - (Y[2] - Y[0]) * (X[1] - X[0]);
    if (area == 0) return void(chunk.stats.culled++);  // zero area covers no sample
    const bool back = area < 0;  // counter-clockwise in NDC is the front
    if ((cull == Cull::Back && back) || (cull == Cull::Front && !back)) return void(chunk.stats.culled++);
    if (area < 0) {  // make the edge functions positive inside
      std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), std::swap(z[1], z[2]), std::swap(inv_w[1], inv_w[2]);
      std::swap(v[1], v[2]);
      area = -area;
    }
    SetupTriangle t;
    const std::int64_t minx = std::min({X[0], X[1], X[2]}), maxx = std::max({X[0], X[1], X[2]});
    const std::int64_t miny = std::min({Y[0], Y[1], Y[2]}), maxy = std::max({Y[0], Y[1], Y[2]});
    // Pixels whose square the box touches (every sample of a pixel lies inside its square).
    t.x0 = std::int32_t(std::max<std::int64_t>(0, floor_div(minx, kOne)));
    t.y0 = std::int32_t(std::max<std::int64_t>(0, floor_div(miny, kOne)));
    t.x1 = std::int32_t(std::min<std::int64_t>(s.width - 1, floor_div(maxx, kOne)));
    t.y1 = std::int32_t(std::min<std::int64_t>(s.height - 1, floor_div(maxy, kOne)));
    if (t.x0 > t.x1 || t.y0 > t.y1) return void(chunk.stats.rejected++);
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;  // edge j -> k is opposite vertex i
      const std::int64_t dx = X[k] - X[j], dy = Y[k] - Y[j];
      // E(P) = (P.x - Xj) dy - (P.y - Yj) dx, positive inside for our orientation.
      t.a[i] = std::int32_t(dy);
      t.b[i] = std::int32_t(-dx);
      // Top-left rule (y down): a left edge runs downwards, a top edge runs left along y.
      const bool top_left = dy > 0 || (dy == 0 && dx < 0);
      t.bias[i] = top_left ? 0 : 1;
      t.c[i] = -X[j] * dy + Y[j] * dx - t.bias[i];
    }
    t.X0 = X[0], t.Y0 = Y[0];
    t.inv_area = float(1.0 / double(area));
    // Depth is affine in screen space: the plane through the three snapped vertices.
    const double za = (double(z[0]) * t.a[0] + double(z[1]) * t.a[1] + double(z[2]) * t.a[2]) / double(area);
    const double zb = (double(z[0]) * t.b[0] + double(z[1]) * t.b[1] + double(z[2]) * t.b[2]) / double(area);
    t.z0 = z[0], t.dzdx = float(za), t.dzdy = float(zb);
    t.inv_w = inv_w;
    t.v = {v[0].shade, v[1].shade, v[2].shade};
    t.item = item;
    t.back_facing = back;
    // Flat shading's normal, turned to the side of the triangle the eye sees.
    Vec3f fn = normalize(cross(v[1].shade->world - v[0].shade->world, v[2].shade->world - v[0].shade->world));
    if (dot(fn, eye - v[0].shade->world) < 0) fn = -fn;
    t.face_normal = fn;
    const auto index = std::uint32_t(chunk.triangles.size());
    chunk.triangles.push_back(t);
    chunk.stats.rasterized++;
    for (int ty = t.y0 / kTile; ty <= t.y1 / kTile; ++ty)
      for (int tx = t.x0 / kTile; tx <= t.x1 / kTile; ++tx) chunk.bins[std::size_t(ty * tiles_x + tx)].push_back(index);
  }

  // ---- fragment stage -----------------------------------------------------------------
  // Walk the pixels of a triangle inside a tile; call sink(x, y, mask, e1, e2) for each
  // pixel with at least one covered sample, e1, e2 the unbiased edge values at the centre.
  // NS, the sample count, is a template argument so that the one-sample loop has no
  // sample loop at all.
  // Kept out of line (as resolve below) so a profile names the pipeline's stages.
  template <int NS, class Sink>
  [[gnu::noinline]] void raster(const SetupTriangle& t, int tx0, int ty0, int tx1, int ty1, Sink&& sink) const {
    const int xa = std::max(t.x0, tx0), xb = std::min(t.x1, tx1);
    const int ya = std::max(t.y0, ty0), yb = std::min(t.y1, ty1);
    if (xa > xb || ya > yb) return;
    constexpr int ns = NS;
    std::array<std::array<std::int64_t, kMaxSamples>, 3> off{};
    for (int i = 0; i < 3; ++i)
      for (int sidx = 0; sidx < ns; ++sidx)
        off[i][sidx] = std::int64_t(t.a[i]) * samples[sidx][0] + std::int64_t(t.b[i]) * samples[sidx][1];
    const std::int64_t step0 = std::int64_t(t.a[0]) * kOne, step1 = std::int64_t(t.a[1]) * kOne,
                       step2 = std::int64_t(t.a[2]) * kOne;
    const std::int64_t px0 = std::int64_t(xa) * kOne + kOne / 2;
    for (int y = ya; y <= yb; ++y) {
      const std::int64_t py = std::int64_t(y) * kOne + kOne / 2;
      std::int64_t e0 = t.a[0] * px0 + t.b[0] * py + t.c[0];  // edge functions at the pixel centre
      std::int64_t e1 = t.a[1] * px0 + t.b[1] * py + t.c[1];
      std::int64_t e2 = t.a[2] * px0 + t.b[2] * py + t.c[2];
      for (int x = xa; x <= xb; ++x, e0 += step0, e1 += step1, e2 += step2) {
        unsigned mask;
        if constexpr (ns == 1) {
          mask = (e0 | e1 | e2) >= 0 ? 1u : 0u;  // all three non-negative: covered
        } else {
          mask = 0;
          for (int sidx = 0; sidx < ns; ++sidx)
            if (((e0 + off[0][sidx]) | (e1 + off[1][sidx]) | (e2 + off[2][sidx])) >= 0) mask |= 1u << sidx;
        }
        if (mask) sink(x, y, mask, e1 + t.bias[1], e2 + t.bias[2]);
      }
    }
  }

  // Fragments of one triangle in one tile, shaded together as structure-of-arrays so the
  // loops below compile to SIMD (exact IEEE operations only: the bytes do not depend on
  // the vector width).
  struct Batch {
    static constexpr int kSize = 256;
    int n = 0;
    alignas(32) float l1[kSize], l2[kSize];  // screen-space barycentrics of vertices 1, 2
    std::uint16_t x[kSize], y[kSize];        // in the tile
    std::uint8_t mask[kSize];                // samples that passed the depth test
  };

  void shade_batch(const SetupTriangle& t, Batch& batch, std::uint32_t* color) const {
    constexpr int N = Batch::kSize;
    const int n = batch.n;
    batch.n = 0;
    const Material& m = items[t.item].material;
    const ShadeVertex& v0 = *t.v[0];
    const ShadeVertex& v1 = *t.v[1];
    const ShadeVertex& v2 = *t.v[2];
    alignas(32) float b0[N], b1[N], b2[N];
    for (int i = 0; i < n; ++i) {  // perspective-correct weights: barycentrics over w, renormalized
      const float l1 = batch.l1[i], l2 = batch.l2[i], l0 = 1.0f - l1 - l2;
      const float p0 = l0 * t.inv_w[0], p1 = l1 * t.inv_w[1], p2 = l2 * t.inv_w[2];
      const float inv = 1.0f / (p0 + p1 + p2);
      b0[i] = p0 * inv, b1[i] = p1 * inv, b2[i] = p2 * inv;
    }
    // Interpolate a Vec3 attribute into three arrays.
    const auto interp3 = [&](Vec3f ShadeVertex::*f, float* ox, float* oy, float* oz) {
      const Vec3f a = v0.*f, b = v1.*f, c = v2.*f;
      for (int i = 0; i < n; ++i) {
        ox[i] = a.x * b0[i] + b.x * b1[i] + c.x * b2[i];
        oy[i] = a.y * b0[i] + b.y * b1[i] + c.y * b2[i];
        oz[i] = a.z * b0[i] + b.z * b1[i] + c.z * b2[i];
      }
    };
    alignas(32) float r[N], g[N], bl[N];  // the surface colour, then the shaded colour
    if (m.vertex_colors) {
      interp3(&ShadeVertex::color, r, g, bl);
      for (int i = 0; i < n; ++i) r[i] *= m.base_color.x, g[i] *= m.base_color.y, bl[i] *= m.base_color.z;
    } else {
      std::fill_n(r, n, m.base_color.x), std::fill_n(g, n, m.base_color.y), std::fill_n(bl, n, m.base_color.z);
    }
    if (m.texture || m.checker.scale > 0) {
      for (int i = 0; i < n; ++i) {
        const Vec2f uv = v0.uv * b0[i] + v1.uv * b1[i] + v2.uv * b2[i];
        Vec3f c{r[i], g[i], bl[i]};
        if (m.texture) c = hadamard(c, m.texture->sample(uv, m.filter));
        if (m.checker.scale > 0) {
          const auto cx = std::int64_t(std::floor(uv.x * m.checker.scale));
          const auto cy = std::int64_t(std::floor(uv.y * m.checker.scale));
          if ((cx + cy) & 1) c = m.checker.color;
        }
        r[i] = c.x, g[i] = c.y, bl[i] = c.z;
      }
    }
    if (m.shading == Shading::Gouraud) {
      alignas(32) float dx[N], dy[N], dz[N], sx[N], sy[N], sz[N];
      interp3(&ShadeVertex::lit_diffuse, dx, dy, dz);
      interp3(&ShadeVertex::lit_specular, sx, sy, sz);
      for (int i = 0; i < n; ++i) r[i] = r[i] * dx[i] + sx[i], g[i] = g[i] * dy[i] + sy[i], bl[i] = bl[i] * dz[i] + sz[i];
    } else if (m.shading == Shading::Flat || m.shading == Shading::Phong) {
      alignas(32) float nx[N], ny[N], nz[N], px[N], py[N], pz[N], vx[N], vy[N], vz[N];
      if (m.shading == Shading::Phong) {
        interp3(&ShadeVertex::normal, nx, ny, nz);
        const float flip = t.back_facing ? -1.0f : 1.0f;  // two-sided: a back face is lit from its side
        for (int i = 0; i < n; ++i) {
          const float k = flip / std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
          nx[i] *= k, ny[i] *= k, nz[i] *= k;
        }
      } else {
        std::fill_n(nx, n, t.face_normal.x), std::fill_n(ny, n, t.face_normal.y), std::fill_n(nz, n, t.face_normal.z);
      }
      interp3(&ShadeVertex::world, px, py, pz);
      for (int i = 0; i < n; ++i) {  // V: towards the eye
        vx[i] = eye.x - px[i], vy[i] = eye.y - py[i], vz[i] = eye.z - pz[i];
        const float k = 1.0f / std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
        vx[i] *= k, vy[i] *= k, vz[i] *= k;
      }
      alignas(32) float ar[N], ag[N], ab[N], diff[N], spec[N];
      for (int i = 0; i < n; ++i) ar[i] = r[i] * m.ambient, ag[i] = g[i] * m.ambient, ab[i] = bl[i] * m.ambient;
      for (const FrameLight& l : lights) {
        alignas(32) float lx[N], ly[N], lz[N];
        if (l.point) {
          for (int i = 0; i < n; ++i) {
            lx[i] = l.vector.x - px[i], ly[i] = l.vector.y - py[i], lz[i] = l.vector.z - pz[i];
            const float k = 1.0f / std::sqrt(lx[i] * lx[i] + ly[i] * ly[i] + lz[i] * lz[i]);
            lx[i] *= k, ly[i] *= k, lz[i] *= k;
          }
        } else {
          std::fill_n(lx, n, l.vector.x), std::fill_n(ly, n, l.vector.y), std::fill_n(lz, n, l.vector.z);
        }
        for (int i = 0; i < n; ++i) {
          const float ndl = nx[i] * lx[i] + ny[i] * ly[i] + nz[i] * lz[i];
          diff[i] = ndl > 0.0f ? ndl : 0.0f;                                    // Lambert
          float hx = lx[i] + vx[i], hy = ly[i] + vy[i], hz = lz[i] + vz[i];    // Blinn's half vector
          const float k = 1.0f / std::sqrt(hx * hx + hy * hy + hz * hz);
          hx *= k, hy *= k, hz *= k;
          const float ndh = nx[i] * hx + ny[i] * hy + nz[i] * hz;
          spec[i] = ndh > 0.0f ? ndh : 0.0f;
        }
        power_in_place(spec, n, m.shininess);
        for (int i = 0; i < n; ++i) {
          const float d = m.diffuse * diff[i], s = m.specular * spec[i];
          ar[i] += l.color.x * (r[i] * d + s);
          ag[i] += l.color.y * (g[i] * d + s);
          ab[i] += l.color.z * (bl[i] * d + s);
        }
      }
      std::copy_n(ar, n, r), std::copy_n(ag, n, g), std::copy_n(ab, n, bl);
    }
    const int ns = int(samples.size());
    for (int i = 0; i < n; ++i) {  // encode and write the samples that passed
      const std::uint32_t rgba = settings.encoding == Encoding::Raw
                                     ? pack_rgba(encode_raw(r[i]), encode_raw(g[i]), encode_raw(bl[i]))
                                     : encode_rgb({r[i], g[i], bl[i]}, Encoding::Srgb);
      std::uint32_t* px = color + (std::size_t(batch.y[i]) * kTile + batch.x[i]) * std::size_t(ns);
      if (ns == 1) {
        px[0] = rgba;
        continue;
      }
      for (int sidx = 0; sidx < ns; ++sidx)
        if (batch.mask[i] & (1u << sidx)) px[sidx] = rgba;
    }
  }

  // Call f with the sample count as a compile-time constant.
  template <class F> void with_sample_count(F&& f) const {
    switch (samples.size()) {
      case 1: return f(std::integral_constant<int, 1>{});
      case 4: return f(std::integral_constant<int, 4>{});
      default: return f(std::integral_constant<int, 8>{});
    }
  }

  void render_tile(int tile, Image& out) const {
    with_sample_count([&](auto ns) { render_tile_n<decltype(ns)::value>(tile, out); });
  }

  template <int NS> void render_tile_n(int tile, Image& out) const {
    constexpr int ns = NS;
    const int tx0 = (tile % tiles_x) * kTile, ty0 = (tile / tiles_x) * kTile;
    const int tx1 = std::min(tx0 + kTile, settings.width) - 1, ty1 = std::min(ty0 + kTile, settings.height) - 1;
    const std::uint32_t clear = encode_rgb(settings.background, settings.encoding) & (settings.transparent ? 0x00ffffffu : ~0u);
    bool empty = true;
    for (const Chunk& chunk : chunks) empty = empty && chunk.bins[std::size_t(tile)].empty();
    if (empty) {  // nothing here: the background, with no buffers to clear or resolve
      for (int y = ty0; y <= ty1; ++y) {
        std::fill_n(reinterpret_cast<std::uint32_t*>(out.pixel(tx0, y)), tx1 - tx0 + 1, clear);
        if (settings.keep_depth)
          std::fill_n(pixel_depth.data() + std::size_t(y) * std::size_t(settings.width) + std::size_t(tx0), tx1 - tx0 + 1, 1.0f);
      }
      return;
    }
    thread_local std::vector<std::uint32_t> color;
    thread_local std::vector<float> depth;
    thread_local Batch batch;
    color.resize(std::size_t(kTile) * kTile * std::size_t(ns));
    depth.resize(color.size());
    std::fill(color.begin(), color.end(), clear);
    std::fill(depth.begin(), depth.end(), 1.0f);
    for (const Chunk& chunk : chunks) {
      for (std::uint32_t index : chunk.bins[std::size_t(tile)]) {
        const SetupTriangle& t = chunk.triangles[index];
        raster<NS>(t, tx0, ty0, tx1, ty1, [&](int x, int y, unsigned mask, std::int64_t e1, std::int64_t e2) {
          const int lx = x - tx0, ly = y - ty0;
          float* d = depth.data() + (std::size_t(ly) * kTile + std::size_t(lx)) * std::size_t(ns);
          const float dxc = float(std::int64_t(x) * kOne + kOne / 2 - t.X0);
          const float dyc = float(std::int64_t(y) * kOne + kOne / 2 - t.Y0);
          const float zc = t.z0 + t.dzdx * dxc + t.dzdy * dyc;  // depth at the centre
          unsigned pass = 0;
          for (int sidx = 0; sidx < ns; ++sidx) {
            if (!(mask & (1u << sidx))) continue;
            const float zs = ns == 1 ? zc : zc + t.dzdx * float(samples[sidx][0]) + t.dzdy * float(samples[sidx][1]);
            if (zs < d[sidx]) d[sidx] = zs, pass |= 1u << sidx;  // keep the nearer fragment
          }
          if (!pass) return;
          const int i = batch.n++;
          batch.x[i] = std::uint16_t(lx), batch.y[i] = std::uint16_t(ly), batch.mask[i] = std::uint8_t(pass);
          batch.l1[i] = float(e1) * t.inv_area, batch.l2[i] = float(e2) * t.inv_area;
          if (batch.n == Batch::kSize) shade_batch(t, batch, color.data());
        });
        if (batch.n) shade_batch(t, batch, color.data());
      }
    }
    resolve(color.data(), tx0, ty0, tx1, ty1, out);
    if (!settings.keep_depth) return;
    for (int y = ty0; y <= ty1; ++y)  // the nearest sample of each pixel, for depth-tested marks
      for (int x = tx0; x <= tx1; ++x) {
        const float* d = depth.data() + (std::size_t(y - ty0) * kTile + std::size_t(x - tx0)) * std::size_t(ns);
        float m = d[0];
        for (int s = 1; s < ns; ++s) m = std::min(m, d[s]);
        pixel_depth[std::size_t(y) * std::size_t(settings.width) + std::size_t(x)] = m;
      }
  }

  static_assert(std::endian::native == std::endian::little, "pixels are packed as little-endian RGBA words");

  // Box-filter the samples of each pixel. Raw values average as stored; sRGB ones are
  // decoded, averaged in linear light and encoded again. With a transparent background
  // the colour averages the covered samples only (straight alpha) and alpha counts them.
  [[gnu::noinline]] void resolve(const std::uint32_t* color, int tx0, int ty0, int tx1, int ty1, Image& out) const {
    const int ns = int(samples.size());
    for (int y = ty0; y <= ty1; ++y) {
      std::uint8_t* dst = out.pixel(tx0, y);
      for (int x = tx0; x <= tx1; ++x, dst += 4) {
        const std::uint32_t* px = color + (std::size_t(y - ty0) * kTile + std::size_t(x - tx0)) * std::size_t(ns);
        if (ns == 1) {  // one sample: the row is already the answer
          std::memcpy(dst, px, std::size_t(tx1 - tx0 + 1) * 4);
          break;
        }
        unsigned alpha = 0, n = 0;
        for (int sidx = 0; sidx < ns; ++sidx) alpha += px[sidx] >> 24, n += (px[sidx] >> 24) != 0;
        dst[3] = std::uint8_t((alpha + unsigned(ns) / 2) / unsigned(ns));
        const auto counts = [&](int sidx) { return !settings.transparent || (px[sidx] >> 24) != 0; };
        if (n == 0) {  // transparent and uncovered
          std::memcpy(dst, px, 4);
          continue;
        }
        if (settings.encoding == Encoding::Raw) {
          for (int ch = 0; ch < 3; ++ch) {
            unsigned sum = 0, k = 0;
            for (int sidx = 0; sidx < ns; ++sidx)
              if (counts(sidx)) sum += (px[sidx] >> (8 * ch)) & 0xff, ++k;
            dst[ch] = std::uint8_t((sum + k / 2) / k);
          }
        } else {
          for (int ch = 0; ch < 3; ++ch) {
            float sum = 0;
            int k = 0;
            for (int sidx = 0; sidx < ns; ++sidx)
              if (counts(sidx)) sum += decode_channel(std::uint8_t(px[sidx] >> (8 * ch)), Encoding::Srgb), ++k;
            dst[ch] = encode_channel(sum / float(k), Encoding::Srgb);
          }
        }
      }
    }
  }

  void set_lights(std::span<const Light> in) {
    lights.clear();
    for (const Light& l : in) {
      if (!is_finite(l.vector) || !is_finite(l.color)) throw std::invalid_argument("a light is not finite");
      const bool point = l.kind == Light::Kind::Point;
      if (!point && length(l.vector) == 0) throw std::invalid_argument("a directional light has no direction");
      lights.push_back({point, point ? l.vector : normalize(l.vector), l.color});
    }
  }
};

Renderer::Renderer(const FrameSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
const FrameSettings& Renderer::settings() const { return impl_->settings; }
const RenderStats& Renderer::stats() const { return impl_->stats; }
const std::vector<float>& Renderer::depth() const { return impl_->pixel_depth; }

void Renderer::render(const Camera& camera, std::span<const Light> lights, std::span<const DrawItem> items, Image& out) {
  Impl& r = *impl_;
  if (out.width != r.settings.width || out.height != r.settings.height || out.rgba.size() != std::size_t(out.width) * std::size_t(out.height) * 4)
    out = Image(r.settings.width, r.settings.height);  // also a moved-from image, which keeps its sizes but not its pixels
  r.pixel_depth.resize(r.settings.keep_depth ? std::size_t(r.settings.width) * std::size_t(r.settings.height) : 0);
  r.set_lights(lights);
  r.transform(camera, items);                 // vertices to world and clip space
  r.setup_all(true);                          // clip, snap, cull, bin
  r.parallel(std::int64_t(r.tiles_x) * r.tiles_y, [&](std::int64_t tile) { r.render_tile(int(tile), out); });
}

std::vector<std::uint16_t> Renderer::coverage_counts(const Camera& camera, std::span<const DrawItem> items) {
  Impl& r = *impl_;
  r.set_lights({});
  r.transform(camera, items);
  r.setup_all(false);
  const int ns = int(r.samples.size());
  const int w = r.settings.width;
  std::vector<std::uint16_t> counts(std::size_t(w) * std::size_t(r.settings.height) * std::size_t(ns), 0);
  r.parallel(std::int64_t(r.tiles_x) * r.tiles_y, [&](std::int64_t tile) {
    const int tx0 = int(tile % r.tiles_x) * kTile, ty0 = int(tile / r.tiles_x) * kTile;
    const int tx1 = std::min(tx0 + kTile, w) - 1, ty1 = std::min(ty0 + kTile, r.settings.height) - 1;
    r.with_sample_count([&](auto count) {
      for (const Chunk& chunk : r.chunks)
        for (std::uint32_t index : chunk.bins[std::size_t(tile)])
          r.raster<decltype(count)::value>(chunk.triangles[index], tx0, ty0, tx1, ty1,
                                           [&](int x, int y, unsigned mask, std::int64_t, std::int64_t) {
            std::uint16_t* c = counts.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * std::size_t(ns);
            for (int s = 0; s < ns; ++s)
              if (mask & (1u << s)) c[s]++;
          });
    });
  });
  return counts;
}

}  // namespace kaiten
