// kaiten rasterizer: which SIMD target renders the tiles (raster.h, simd_targets), chosen
// once per process from the CPU or KAITEN_SIMD.
#include "detail/simd.h"

#include <cstdlib>
#include <string>

namespace kaiten {

using namespace pipeline;

namespace {

using TileFunction = void (*)(const Renderer::Impl&, int, Image&);

struct Target {
  std::string_view name;
  TileFunction render_tile;
  bool (*supported)();
};

bool always() { return true; }
#if defined(__x86_64__)
// __builtin_cpu_supports also asks the operating system whether it saves the wide registers.
bool has_sse4() { return __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt"); }
bool has_avx2() { return has_sse4() && __builtin_cpu_supports("avx2"); }
bool has_avx512() {
  return has_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
}
constexpr Target kTargets[] = {{"scalar", scalar::render_tile, always},  {"sse2", sse2::render_tile, always},
                               {"sse4", sse4::render_tile, has_sse4},    {"avx2", avx2::render_tile, has_avx2},
                               {"avx512", avx512::render_tile, has_avx512}};
#else
constexpr Target kTargets[] = {{"scalar", scalar::render_tile, always}, {"vector", vector::render_tile, always}};
#endif

const Target& choose() {
  __builtin_cpu_init();
  const char* forced = std::getenv("KAITEN_SIMD");
  if (!forced || !*forced) {
    const Target* best = &kTargets[0];
    for (const Target& t : kTargets)
      if (t.supported()) best = &t;
    return *best;
  }
  std::string names;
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

// "scalar, sse2, sse4, avx2 (avx512: not on this CPU)", for messages.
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
    __builtin_cpu_init();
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

}  // namespace kaiten
