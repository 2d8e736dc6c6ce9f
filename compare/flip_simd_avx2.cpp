// ꟻLIP's row functions (detail/flip_kernel.h) for AVX2 (no FMA: -ffp-contract=off).
#include <cstddef>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#define KAITEN_FLIP_TARGET avx2
#define KAITEN_FLIP_VECTOR_BYTES 32
#include "detail/flip_kernel.h"
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
