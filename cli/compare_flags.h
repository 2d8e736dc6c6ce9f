// The threshold and tolerance flags `kaiten diff` and `kaiten verify` share, and idiff's
// one-dash spellings of them (compare_flags.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "renderer/io/files.h"

namespace CLI {
class App;
}

namespace kaiten::cli {

// The threshold and tolerance flags diff and verify share.
// The largest --max-pixels and --allowfailures: 2^36 pixels, 64 GiB as 8-bit grey.
constexpr std::uint64_t kMaxPixelLimit = std::uint64_t(1) << 36;

struct CompareFlags {
  Thresholds thresholds;
  bool antialias = false;
  int shift = 0;
  std::vector<std::string> ignore;  // X,Y,W,H
  std::string mask;
  bool ignore_windows = false;         // --ignore-windows
  int threads = 0;
  std::uint64_t max_pixels = ImageLimits::kDefaultMaxPixels;
  std::string metric = "pixels";       // or "flip"
  std::optional<double> ppd;
  std::string pixel_flag;              // the first pixel-metric threshold given (--fail, ...): none with flip
  std::string viewing;                 // DISTANCE,WIDTH,PIXELS (metres, metres, pixels across)
  FlipLimits flip;
  // Parsed and checked; throws InputError naming the flag. Reads the mask (an input of
  // the command: `outputs` learns it), throwing CommandError(kUnreadable) if it cannot.
  CompareOptions options(Outputs& outputs) const;
  ImageLimits limits() const;
};
void add_compare_flags(CLI::App& cmd, CompareFlags& flags);

// idiff spells its long options with one dash (-fail 0.01); CLI11 takes two. Rewrites the
// arguments of `kaiten diff` and `kaiten verify` so both spellings work.
void accept_idiff_spelling(std::vector<std::string>& args);

}  // namespace kaiten::cli
