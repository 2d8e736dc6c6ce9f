// ꟻLIP's row functions (detail/flip_kernel.h) for the compiler's baseline target, which every
// CPU kaiten is built for runs: what the others must match bit for bit.
#include <cstddef>

#define KAITEN_FLIP_TARGET baseline
#define KAITEN_FLIP_VECTOR_BYTES 16
#include "detail/flip_kernel.h"
