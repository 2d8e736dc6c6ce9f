// kaiten rasterizer, the primitive stage: each triangle clipped against the near and far planes
// and a guard band in homogeneous space, snapped to 8 sub-pixel bits, culled, set up (edge
// functions with the top-left rule, the depth plane) and binned to 64x64 tiles, in chunks
// of at least 2048 triangles spread over the threads. Within a chunk an item's triangles are
// decided eight at a time on the SIMD target (detail/setup_kernel.h); this file has the
// one-at-a-time path it falls back to (submit, for clipping) and finish, which both share.
#include "detail/pipeline.h"

namespace kaiten {

using namespace pipeline;

void Renderer::Impl::setup_all(bool honour_culling) {
  const std::size_t total = item_triangle_base.back();
  // Chunks of at least 2048 triangles, and no more than 64 a thread: every tile looks at
  // every chunk's bin, so a 4M-triangle mesh in 2048 chunks made each tile walk 2048 bins
  // (fewer, larger chunks measured slower at 262k). Any size keeps submission order (chunks
  // are in order), so the bytes do not depend on it.
  const std::size_t per_chunk = std::max<std::size_t>(2048, total / (64 * std::size_t(thread_count())) + 1);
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
    for (std::size_t t = begin; t < end;) {  // a group never spans two items
      while (t >= item_triangle_base[item + 1]) ++item;
      const std::size_t n = std::min({std::size_t(kSetupGroup), end - t, item_triangle_base[item + 1] - t});
      setup_group(chunk, std::uint32_t(item), t - item_triangle_base[item], int(n), honour_culling ? items[item].cull : Cull::None);
      t += n;
    }
  });
  stats = {};
  for (const Chunk& c : chunks) stats += c.stats;
}

void Renderer::Impl::submit(Chunk& chunk, const std::array<ClipVertex, 3>& v, std::uint32_t item, Cull cull) {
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


Renderer::Impl::ClipVertex Renderer::Impl::intersect(Chunk& chunk, ClipVertex a, ClipVertex b, int plane) {
  if (before(b.clip, a.clip)) std::swap(a, b);  // canonical order: see before()
  const float da = plane_distances(a.clip)[std::size_t(plane)], db = plane_distances(b.clip)[std::size_t(plane)];
  const float t = da / (da - db);
  const ShadeVertex& sa = *a.shade;
  const ShadeVertex& sb = *b.shade;
  chunk.pool.push_back({lerp(sa.world, sb.world, t), normalize(lerp(sa.normal, sb.normal, t)), lerp(sa.uv, sb.uv, t),
                        lerp(sa.color, sb.color, t), lerp(sa.lit_diffuse, sb.lit_diffuse, t),
                        lerp(sa.lit_specular, sb.lit_specular, t)});
  return {lerp(a.clip, b.clip, t), &chunk.pool.back(), nullptr};
}


// Whether [lo, hi] (fixed point) holds a sample position along an axis: a pixel centre,
// k kOne + kOne / 2, moved by one of the pattern's offsets, which span [offsets[0], offsets[1]].
// Conservative for several samples (it keeps a box that lies between two of them).
static bool holds_sample(std::int64_t lo, std::int64_t hi, const std::array<int, 2>& offsets) {
  const std::int64_t first = floor_div(lo - kOne / 2 - offsets[1] + kOne - 1, kOne);  // the lowest centre that may reach lo
  return first * kOne + kOne / 2 + offsets[0] <= hi;
}

void Renderer::Impl::setup(Chunk& chunk, const std::array<ClipVertex, 3>& v, std::uint32_t item, Cull cull) {
  const FrameSettings& fs = settings;
  Snapped s;
  for (int k = 0; k < 3; ++k) {  // snapped window coordinates (a vertex made by clipping has none yet)
    const ScreenVertex p = v[k].screen ? *v[k].screen : to_screen(v[k].clip, fs.width, fs.height);
    s.X[k] = p.X, s.Y[k] = p.Y, s.z[k] = p.z, s.inv_w[k] = p.inv_w;
  }
  const auto& X = s.X;
  const auto& Y = s.Y;
  // Twice the signed area, positive when the triangle runs counter-clockwise in NDC
  // (y up; on the y-down screen the same triangle runs clockwise).
  s.area = (X[2] - X[0]) * (Y[1] - Y[0]) - (Y[2] - Y[0]) * (X[1] - X[0]);
  if (s.area == 0) return void(chunk.stats.culled++);  // zero area covers no sample
  const bool back = s.area < 0;  // counter-clockwise in NDC is the front
  if ((cull == Cull::Back && back) || (cull == Cull::Front && !back)) return void(chunk.stats.culled++);
  const std::int64_t minx = std::min({X[0], X[1], X[2]}), maxx = std::max({X[0], X[1], X[2]});
  const std::int64_t miny = std::min({Y[0], Y[1], Y[2]}), maxy = std::max({Y[0], Y[1], Y[2]});
  // Pixels whose square the box touches (every sample of a pixel lies inside its square).
  s.box = {std::int32_t(std::max<std::int64_t>(0, floor_div(minx, kOne))),
           std::int32_t(std::max<std::int64_t>(0, floor_div(miny, kOne))),
           std::int32_t(std::min<std::int64_t>(fs.width - 1, floor_div(maxx, kOne))),
           std::int32_t(std::min<std::int64_t>(fs.height - 1, floor_div(maxy, kOne)))};
  if (s.box[0] > s.box[2] || s.box[1] > s.box[3]) return void(chunk.stats.rejected++);
  // A triangle whose box holds no sample position covers nothing (most of a 4M-triangle
  // mesh at 720p): dropped before its edge functions are set up and it is binned.
  if (!holds_sample(minx, maxx, sample_x) || !holds_sample(miny, maxy, sample_y)) return void(chunk.stats.rejected++);
  std::array<ClipVertex, 3> u = v;
  finish(chunk, u, s, item);
}

void Renderer::Impl::finish(Chunk& chunk, std::array<ClipVertex, 3>& v, Snapped& s, std::uint32_t item) {
  const bool back = s.area < 0;
  auto& X = s.X;
  auto& Y = s.Y;
  if (back) {  // make the edge functions positive inside
    std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), std::swap(s.z[1], s.z[2]), std::swap(s.inv_w[1], s.inv_w[2]);
    std::swap(v[1], v[2]);
    s.area = -s.area;
  }
  const std::int64_t area = s.area;
  SetupTriangle t;
  t.x0 = s.box[0], t.y0 = s.box[1], t.x1 = s.box[2], t.y1 = s.box[3];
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
  const double za = (double(s.z[0]) * t.a[0] + double(s.z[1]) * t.a[1] + double(s.z[2]) * t.a[2]) / double(area);
  const double zb = (double(s.z[0]) * t.b[0] + double(s.z[1]) * t.b[1] + double(s.z[2]) * t.b[2]) / double(area);
  t.z0 = s.z[0], t.dzdx = float(za), t.dzdy = float(zb);
  t.inv_w = s.inv_w;
  t.v = {v[0].shade, v[1].shade, v[2].shade};
  t.item = item;
  t.back_facing = back;
  bin(chunk, t);
}

void Renderer::Impl::bin(Chunk& chunk, SetupTriangle& t) {
  // Flat shading's normal, turned to the side of the triangle the eye sees (only flat
  // shading reads it).
  t.face_normal = {};
  if (items[t.item].material.shading == Shading::Flat) {
    const Vec3f& p0 = t.v[0]->world;
    Vec3f fn = normalize(cross(t.v[1]->world - p0, t.v[2]->world - p0));
    if (dot(fn, eye - p0) < 0) fn = -fn;
    t.face_normal = fn;
  }
  const auto index = std::uint32_t(chunk.triangles.size());
  chunk.triangles.push_back(t);
  chunk.stats.rasterized++;
  for (int ty = t.y0 / kTile; ty <= t.y1 / kTile; ++ty)
    for (int tx = t.x0 / kTile; tx <= t.x1 / kTile; ++tx) chunk.bins[std::size_t(ty * tiles_x + tx)].push_back(index);
}

}  // namespace kaiten
