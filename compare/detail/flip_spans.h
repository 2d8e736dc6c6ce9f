// ꟻLIP with the width of its spans given (compare/flip.cpp's SeenRows): flip() itself uses
// kFlipSpan. For the tests, which check that the error map and the pooled values are the same
// bits for any span, as for any thread count. Internal: not installed.
#pragma once

#include "../flip.h"

namespace kaiten::flip_rows {

constexpr int kFlipSpan = 512;

// As flip(), each image made over spans of at most `span` columns (at least 1).
FlipResult flip_in_spans(const FloatImage& reference, const FloatImage& test, double ppd, int threads, int span);

}  // namespace kaiten::flip_rows
