#include "color.h"

#include <cmath>

namespace kaiten {

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

// thresholds[k] is the linear value where the nearest sRGB code changes from k to k + 1:
// the decoded midpoint (k + 0.5) / 255, computed in double once.
struct SrgbTables {
  std::array<float, 255> thresholds;
  std::array<float, 256> decoded;
  SrgbTables() {
    for (int k = 0; k < 255; ++k) {
      const double mid = (k + 0.5) / 255.0;
      thresholds[k] = float(mid <= 0.04045 ? mid / 12.92 : std::pow((mid + 0.055) / 1.055, 2.4));
    }
    for (int k = 0; k < 256; ++k) {
      const double c = k / 255.0;
      decoded[k] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
  }
};
const SrgbTables& tables() {
  static const SrgbTables t;
  return t;
}

}  // namespace

std::uint8_t encode_channel(float c, Encoding e) {
  if (!(c > 0.0f)) return 0;  // also NaN
  if (c >= 1.0f) return 255;
  if (e == Encoding::Raw) return std::uint8_t(c * 255.0f + 0.5f);  // as OpenGL's unorm conversion
  const auto& t = tables().thresholds;
  int lo = 0, hi = 255;  // the answer is the number of thresholds below c
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (t[mid] <= c) lo = mid + 1; else hi = mid;
  }
  return std::uint8_t(lo);
}

float decode_channel(std::uint8_t code, Encoding e) {
  return e == Encoding::Raw ? code / 255.0f : tables().decoded[code];
}

}  // namespace kaiten
