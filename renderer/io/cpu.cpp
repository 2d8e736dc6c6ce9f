#include "cpu.h"

#include <cstdlib>

namespace kaiten {

#if defined(__x86_64__)
namespace {
bool features() {
  static const bool ready = [] {
    __builtin_cpu_init();
    return true;
  }();
  return ready;
}
}  // namespace
bool cpu_has_sse4() { return features() && __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt"); }
bool cpu_has_avx2() { return cpu_has_sse4() && __builtin_cpu_supports("avx2"); }
bool cpu_has_avx512() {
  return cpu_has_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}
#else
bool cpu_has_sse4() { return false; }
bool cpu_has_avx2() { return false; }
bool cpu_has_avx512() { return false; }
#endif

std::string_view simd_request() {
  const char* forced = std::getenv("KAITEN_SIMD");
  return forced ? std::string_view(forced) : std::string_view();
}

}  // namespace kaiten
