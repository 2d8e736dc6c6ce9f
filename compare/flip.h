// ꟻLIP, the perceptual difference of two images as a person flipping between them sees it
// (LDR-ꟻLIP: Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström and Fairchild, "FLIP: A
// Difference Evaluator for Alternating Images", HPG 2020; the pooling from "Visualizing and
// Communicating Errors in Rendered Images", Ray Tracing Gems II, 2021). Implemented from the
// papers; checked against the values NVIDIA's reference tool (v1.6) gives, tests/data/flip/.
//
// For each pixel an error in [0, 1], at a viewing distance given as pixels per degree of
// visual angle: the colour difference of the two images filtered by the eye's contrast
// sensitivity (in the opponent space YCxCz; compared as HyAB distance of Hunt-adjusted
// L*a*b*, compressed and remapped), raised to one minus the difference of their edges and
// points (first and second Gaussian derivatives of the luminance). Pooled: the mean, and the
// weighted median, quartiles (each pixel weighted by its error, so the many pixels that do not
// differ do not hide the ones that do) and the maximum.
//
// Inputs are sRGB-encoded values on [0, 1] (a grey image is its value on all three channels;
// a value outside [0, 1] is clamped, one that is not finite taken as 0). An image with alpha
// (grey and alpha, or RGBA) is compared as it lies over white, composited in linear light, as
// pixelmatch sees one: a difference of alpha alone counts as far as it shows there (the pixel
// metrics compare alpha as a channel of its own).
// Borders are extended by their edge pixels. Deterministic: the same bytes
// for any thread count.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "../renderer/io/image.h"

namespace kaiten {

// The pixels per degree of a display `width_m` metres wide showing `pixels` across, seen from
// `distance_m` metres: distance x pixels / width x pi / 180. Throws std::invalid_argument for a
// value that is not positive and finite.
double pixels_per_degree(double distance_m, double width_m, double pixels);

// About 67 (67.0206): a 0.7 m wide 4K display (3840 pixels across) seen from 0.7 m, the
// paper's default and the reference tool's.
constexpr double kFlipDefaultPpd = 0.7 * (3840 / 0.7) * 3.14159265358979323846 / 180;

struct FlipPooled {
  double mean = 0, weighted_median = 0, weighted_q1 = 0, weighted_q3 = 0, max = 0;
};

// An allocator that leaves a vector's new elements unset as it grows (default-initialized:
// for a float, no value), for a plane whose every element is written before it is read, so
// that making it does not first fill it with zeros on one thread.
template <class T> struct UnsetAllocator : std::allocator<T> {
  template <class U> struct rebind {
    using other = UnsetAllocator<U>;
  };
  UnsetAllocator() = default;
  template <class U> UnsetAllocator(const UnsetAllocator<U>&) noexcept {}
  template <class U> void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) { ::new (static_cast<void*>(p)) U; }
  template <class U, class... A> void construct(U* p, A&&... a) { ::new (static_cast<void*>(p)) U(std::forward<A>(a)...); }
};

struct FlipResult {
  int width = 0, height = 0;
  std::vector<float, UnsetAllocator<float>> error;  // row by row, each in [0, 1]
  FlipPooled pooled;
};

// Throws SizeMismatch (compare.h) for images of different sizes, std::invalid_argument for a
// ppd that is not positive and finite (or too small to hold a filter: under 1).
FlipResult flip(const FloatImage& reference, const FloatImage& test, double ppd = kFlipDefaultPpd, int threads = 0);

// The error map in magma (black: none; through purple and orange to pale yellow: 1), as its
// authors show it.
Image flip_heatmap(const FlipResult& result);
// The error map in grey, 8-bit: round(255 x error), as the reference tool's -nm writes it.
Image flip_grey(const FlipResult& result);

}  // namespace kaiten
