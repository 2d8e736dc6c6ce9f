// kaiten io: what this CPU's vector units run, for the SIMD targets kaiten's kernels are
// compiled for (the rasterizer's stages, raster.h simd_targets; ꟻLIP's filters,
// compare/flip.cpp), and the target the environment asks for.
#pragma once

#include <string_view>

namespace kaiten {

// Each also asks the operating system whether it saves the wide registers (x86-64; false
// elsewhere).
bool cpu_has_sse4();    // SSE4.2 and POPCNT
bool cpu_has_avx2();    // and AVX2
bool cpu_has_avx512();  // and AVX-512 F, BW, DQ and VL

// KAITEN_SIMD's value: the target every kernel is to run on (empty: the widest this CPU has).
std::string_view simd_request();

}  // namespace kaiten
