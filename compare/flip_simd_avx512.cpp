// ꟻLIP's row functions (detail/flip_kernel.h) for AVX512 (no FMA: -ffp-contract=off).
#include <cstddef>

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512bw,avx512dq,avx512vl"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512bw,avx512dq,avx512vl")
#endif
#define KAITEN_FLIP_TARGET avx512
#define KAITEN_FLIP_VECTOR_BYTES 64
#include "detail/flip_kernel.h"
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
