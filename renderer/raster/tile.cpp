// kaiten rasterizer, a tile: its triangles in submission order, their covered samples
// depth-tested in the tile's own buffers, the fragments that pass shaded in batches, then
// the samples resolved. Each tile is one thread's, so no pixel is written by two.
#include "detail/pipeline.h"
#include "detail/coverage.h"

namespace kaiten {

using namespace pipeline;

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


void Renderer::Impl::shade_batch(const SetupTriangle& t, Batch& batch, std::uint32_t* color) const {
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


template <int NS> void Renderer::Impl::render_tile_n(int tile, Image& out) const {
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


void Renderer::Impl::render_tile(int tile, Image& out) const {
  with_sample_count([&](auto ns) { render_tile_n<decltype(ns)::value>(tile, out); });
}

}  // namespace kaiten
