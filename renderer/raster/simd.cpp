// kaiten rasterizer: which SIMD target sets up the triangles and renders the tiles
// (raster.h, simd_targets), chosen once per process from the CPU or KAITEN_SIMD.
#include "detail/simd.h"
#include "../io/cpu.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>

namespace kaiten {

using namespace pipeline;

namespace {

struct Target {
  std::string_view name;
  void (*render_tile)(const Renderer::Impl&, int, Image&);
  void (*profile_tile)(const Renderer::Impl&, int, Image&, TileClock&);
  void (*setup_group)(Renderer::Impl&, Chunk&, std::uint32_t, std::size_t, int, Cull);
  bool (*supported)();
};

bool always() { return true; }
#define KAITEN_TARGET(name, supported) {#name, name::render_tile, name::profile_tile, name::setup_group, supported}
#if defined(__x86_64__)
constexpr Target kTargets[] = {KAITEN_TARGET(scalar, always), KAITEN_TARGET(sse2, always), KAITEN_TARGET(sse4, cpu_has_sse4),
                               KAITEN_TARGET(avx2, cpu_has_avx2), KAITEN_TARGET(avx512, cpu_has_avx512)};
#else
constexpr Target kTargets[] = {KAITEN_TARGET(scalar, always), KAITEN_TARGET(vector, always)};
#endif
#undef KAITEN_TARGET

const Target& choose() {
  const std::string forced(simd_request());
  if (forced.empty()) {
    const Target* best = &kTargets[0];
    for (const Target& t : kTargets)
      if (t.supported()) best = &t;
    return *best;
  }
  for (const Target& t : kTargets) {
    if (t.name == forced) {
      if (t.supported()) return t;
      throw std::invalid_argument(std::string("KAITEN_SIMD=") + forced + ": this CPU cannot run it (" +
                                  std::string(simd_target_list()) + ")");
    }
  }
  throw std::invalid_argument(std::string("KAITEN_SIMD=") + forced + ": no such target (" + simd_target_list() + ")");
}

}  // namespace

std::string simd_target_list() {
  std::string yes, no;
  for (const Target& t : kTargets) {
    std::string& list = t.supported() ? yes : no;
    list += (list.empty() ? "" : ", ") + std::string(t.name);
  }
  return "targets " + yes + (no.empty() ? "" : "; not on this CPU: " + no);
}

std::span<const SimdTarget> simd_targets() {
  static const std::vector<SimdTarget> targets = [] {
    std::vector<SimdTarget> out;
    for (const Target& t : kTargets) out.push_back({t.name, t.supported()});
    return out;
  }();
  return targets;
}

static const Target& active() {
  static const Target& target = choose();  // a bad KAITEN_SIMD throws here each time it is asked
  return target;
}

std::string_view simd_target() { return active().name; }

void Renderer::Impl::render_tile(int tile, Image& out) const { active().render_tile(*this, tile, out); }

void Renderer::Impl::setup_group(Chunk& chunk, std::uint32_t item, std::size_t first, int n, Cull cull) {
  active().setup_group(*this, chunk, item, first, n, cull);
}

StageTimes Renderer::profile(const Camera& camera, std::span<const Light> lights, std::span<const DrawItem> items, Image& out) {
  Impl& r = *impl_;
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  r.begin_frame(out);
  StageTimes times;
  const Clock::time_point t0 = Clock::now();
  r.set_lights(lights, camera);
  r.transform(camera, items);
  const Clock::time_point t1 = Clock::now();
  r.setup_all(true);
  const Clock::time_point t2 = Clock::now();
  times.transform = ms(t0, t1), times.setup = ms(t1, t2);
  const int tiles = r.tiles_x * r.tiles_y;
  const Target& target = active();
  TileClock covering{.shade = false}, full{};
  for (int tile = 0; tile < tiles; ++tile) target.profile_tile(r, tile, out, covering);
  for (int tile = 0; tile < tiles; ++tile) target.profile_tile(r, tile, out, full);  // the frame, as render draws it
  times.coverage = covering.work_ms;
  times.shading = std::max(0.0, full.work_ms - covering.work_ms);
  times.resolve = full.resolve_ms;
  return times;
}

}  // namespace kaiten
