#include "raster.h"

#include "detail/coverage.h"
#include "detail/pipeline.h"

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
  if (shadow_map < 16 || shadow_map > kMaxShadowMap)
    throw std::invalid_argument("shadow map " + std::to_string(shadow_map) + ": from 16 to " + std::to_string(kMaxShadowMap) + " texels a side");
  if (shadow_softness < 0 || shadow_softness > 16) throw std::invalid_argument("shadow softness " + std::to_string(shadow_softness) + ": from 0 to 16 texels");
  if (!(contact_reach >= 0) || !std::isfinite(contact_reach)) throw std::invalid_argument("contact reach must be 0 or more");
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

using namespace pipeline;

Renderer::Renderer(const FrameSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
const FrameSettings& Renderer::settings() const { return impl_->settings; }
const RenderStats& Renderer::stats() const { return impl_->stats; }
const std::vector<float>& Renderer::depth() const { return impl_->pixel_depth; }

void Renderer::Impl::begin_frame(Image& out) {
  if (out.width != settings.width || out.height != settings.height || out.rgba.size() != std::size_t(out.width) * std::size_t(out.height) * 4)
    out = Image(settings.width, settings.height);  // also a moved-from image, which keeps its sizes but not its pixels
  pixel_depth.resize(settings.keep_depth ? std::size_t(settings.width) * std::size_t(settings.height) : 0);
}

void Renderer::render(const Camera& camera, std::span<const Light> lights, std::span<const DrawItem> items, Image& out) {
  Impl& r = *impl_;
  r.begin_frame(out);
  r.set_lights(lights, camera);
  r.make_shadows(lights, items);              // the shadow maps and the contact shadow, each a render of its own
  r.transform(camera, items);                 // vertices to world and clip space
  r.setup_all(true);                          // clip, snap, cull, bin
  r.parallel(std::int64_t(r.tiles_x) * r.tiles_y, [&](std::int64_t tile) { r.render_tile(int(tile), out); });
}

std::vector<std::uint16_t> Renderer::coverage_counts(const Camera& camera, std::span<const DrawItem> items) {
  Impl& r = *impl_;
  r.set_lights({}, camera);
  r.shadows.clear(), r.contact.reset();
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
