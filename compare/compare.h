// kaiten compare: image comparison, the engine behind `kaiten diff`, `kaiten verify` and
// the test suite's golden checks.
//
// It speaks idiff's language: values are compared per channel on [0, 1] (one 8-bit step is
// 1/255); a pixel "exceeds" a threshold when any of its channels does. Unlike idiff 2.4,
// every rule is evaluated, and the verdict is the worst rule that triggered:
//
//   rule                                   verdict
//   failing pixels > allowed failures      FAIL   allowed = max(--allowfailures, --failpercent of the pixels)
//   (N+1)-th largest error > --hardfail    FAIL   N = --allowfailures: those N may fail by any amount
//   warning pixels > --warnpercent         WARN
//   largest error > --hardwarn             WARN
//
// A value fails when |a - b| > --fail and, if --failrelative R > 0, also
// |a - b| / ((|a| + |b|) / 2) > R (as ImageBufAlgo::compare defines it); warnings alike.
// Pixels under an ignore rectangle or mask are left out of everything; with --aa, pixels
// that are anti-aliased edge pixels in either image (pixelmatch's detector, after
// Vyšniauskas 2009) are counted apart and do not warn or fail; with --shift R, a pixel
// matches if the other image has a pixel within R that would not warn.
//
// Windows (OpenEXR's data and display windows, image.h) are compared as idiff 2.4 compares
// pixels: on the union of the two data windows, each image 0 outside its own, in the images'
// own coordinates (where the largest error is, --ignore rectangles; a --mask covers the union).
// Two rules more than idiff's, recorded only when the windows differ, fail what it passes:
//   data windows differ (where the pixels are, or how many)      FAIL
//   display windows differ (where they are)                      FAIL
// Display windows of different sizes are images of different sizes (SizeMismatch), as two PNGs
// of different sizes are. With ignore_windows (--ignore-windows) neither rule judges: each
// image's pixels are compared from its own data window's corner (sizes must then match), in
// the reference's coordinates. idiff has no such option. Percentages are of the pixels
// compared (the union), where idiff divides by the first image's count (100% of 64 pixels, of
// an 8x8 image against itself moved by +20+10, where 64 of the union's 504 differ).
//
// NaN and infinity are never "no difference" (idiff 2.4.7 passes them): a value that is
// not finite in either image fails, whatever the thresholds, unless both images hold the
// same non-finite value there (both NaN, both +inf or both -inf). Such pixels are counted
// and reported apart ("non-finite values"), are excused by nothing (--allowfailures, --aa,
// --shift), and are left out of the error statistics.
#pragma once

#include <array>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../renderer/io/image.h"
#include "../renderer/io/json.h"
#include "flip.h"

namespace kaiten {

struct Thresholds {
  double fail = 1e-6, warn = 1e-6;
  double fail_percent = 0, warn_percent = 0;
  double hard_fail = std::numeric_limits<double>::infinity();
  double hard_warn = std::numeric_limits<double>::infinity();
  double fail_relative = 0, warn_relative = 0;
  std::size_t allow_failures = 0;
  // Throws std::invalid_argument naming a negative or non-finite threshold.
  void validate() const;
};

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(int px, int py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

// What judges the images: their pixels against the thresholds (idiff's rules), or ꟻLIP
// (flip.h): the pooled perceptual error against limits on its mean, weighted median and max.
enum class Metric { Pixels, Flip };

// A comparison by ꟻLIP fails when a pooled value is over its limit (infinity: not judged).
// None set: kFlipDefaults, a mean of at most 0.01 (how much of the image differs, and how
// much) and a weighted median of at most 0.3 (how visible what differs is: anti-aliasing
// another renderer does differently, 0.09 to 0.16 here, passes; a cube one frame further on
// in its turn, 0.6, fails, though its mean is 0.0102).
struct FlipLimits {
  double mean = std::numeric_limits<double>::infinity();
  double median = std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool any() const {
    constexpr double none = std::numeric_limits<double>::infinity();
    return mean != none || median != none || max != none;
  }
};
inline constexpr FlipLimits kFlipDefaults{.mean = 0.01, .median = 0.3};

struct CompareOptions {
  Thresholds thresholds;
  Metric metric = Metric::Pixels;
  double ppd = kFlipDefaultPpd;    // with Metric::Flip: pixels per degree of visual angle
  FlipLimits flip;
  bool antialias = false;          // pixelmatch-style anti-aliasing tolerance
  int shift = 0;                   // positional tolerance in pixels
  std::vector<Rect> ignore;        // rectangles left out
  std::optional<FloatImage> mask;  // pixels with first channel >= 0.5 are left out
  bool ignore_windows = false;     // compare the data windows' pixels from their corners, judge no window
  std::uint64_t max_pixels = ImageLimits::kDefaultMaxPixels;  // the union of two data windows at most
};

enum class Verdict : int { Pass = 0, Warn = 1, Fail = 2 };
const char* to_string(Verdict v);

struct RuleOutcome {
  std::string rule;       // e.g. "fail threshold"
  bool triggered = false;
  Verdict level = Verdict::Pass;  // what it gives when triggered
  std::string detail;     // "3 pixels over 0.05, 0 allowed"
};

struct CompareStats {
  int width = 0, height = 0, channels = 0;
  std::int64_t x = 0, y = 0;         // the compared area's corner, in the images' coordinates
  std::string windows;               // how the windows differ, as `kaiten diff` says it; "" when they agree
  double mean_error = 0, rms_error = 0, psnr = std::numeric_limits<double>::infinity(), max_error = 0;
  int max_x = 0, max_y = 0, max_c = 0;
  std::vector<float> max_a, max_b;   // the two pixels where the largest error is
  std::size_t pixels = 0;            // compared (not ignored)
  std::size_t warn_pixels = 0, fail_pixels = 0;
  std::size_t antialiased = 0;       // differing pixels excused as anti-aliasing (--aa)
  std::size_t shifted = 0;           // differing pixels excused by --shift
  std::size_t ignored = 0;           // pixels under a mask
  std::size_t nonfinite = 0;         // pixels holding NaN or infinity where the other image does not
  double hard_error = 0;             // the error the hard limits judge (see allow_failures)
  Verdict verdict = Verdict::Pass;
  std::vector<RuleOutcome> rules;
  std::optional<FlipPooled> flip;    // with Metric::Flip: the pooled ꟻLIP error
  double flip_ppd = 0;               // and the pixels per degree it was seen at
  std::string statistics_source;     // "kaiten", or what was left out: "kaiten (ignored pixels left out)", "kaiten (non-finite values left out)"
};

// Images of different sizes or channel counts are not compared: this throws
// SizeMismatch with both shapes in the message.
struct SizeMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the bytes of a render can depend on, as tests/golden/FINGERPRINT records it: the
// compiler, the C library and OpenImageIO ("compiler 12.2.0\nglibc 2.36\nOpenImageIO 2.4.7.1\n").
// Goldens made under the same fingerprint are compared exactly; under another, portably.
std::string build_fingerprint();

// With Metric::Flip, `flip_heat` (if given) receives the ꟻLIP error map in magma, from the
// same pass. Throws std::invalid_argument for options that cannot be used together.
CompareStats compare_images(const FloatImage& a, const FloatImage& b, const CompareOptions& options, int threads = 0,
                            Image* flip_heat = nullptr);

// idiff's difference image: a - b (or |a - b|) times scale, as floats, over the area
// compare_images compares (the windows as `options` takes them).
FloatImage difference_image(const FloatImage& a, const FloatImage& b, bool absolute, float scale, const CompareOptions& options = {});

// A heat map a person reads at a glance: a faded grey copy of the reference, differing
// pixels from yellow (small) to red (large) on a log scale, anti-aliasing excuses in
// cyan, shift excuses in blue, ignored regions in a violet tint, non-finite values magenta.
// With Metric::Flip, the ꟻLIP error map in magma instead.
Image heatmap(const FloatImage& expected, const FloatImage& actual, const CompareOptions& options);

// Runs both at once (decoding a PNG is one thread's work: a golden and a render decode side by
// side); each side's exception is kept, not thrown.
std::array<std::exception_ptr, 2> both_at_once(const std::function<void()>& first, const std::function<void()>& second);

// A comparison's statistics as a JSON object: what `kaiten diff --json` prints, and each case of
// `kaiten verify --json` holds.
Json stats_json(const CompareStats& stats);

}  // namespace kaiten
