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
  std::array<float, 256> thresholds;  // the 255 decision points, then +inf
  std::array<float, 256> decoded, raw;
  std::array<std::uint8_t, 4097> start;  // the code at the bottom of each 1/4096 of [0, 1]
  SrgbTables() {
    thresholds[255] = INFINITY;
    for (int k = 0; k < 256; ++k) raw[k] = float(k) / 255.0f;
    for (int k = 0; k < 255; ++k) {
      const double mid = (k + 0.5) / 255.0;
      thresholds[k] = float(mid <= 0.04045 ? mid / 12.92 : std::pow((mid + 0.055) / 1.055, 2.4));
    }
    for (int k = 0; k < 256; ++k) {
      const double c = k / 255.0;
      decoded[k] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    for (int i = 0; i <= 4096; ++i) {
      const float c = float(i) / 4096.0f;
      int code = 0;
      while (code < 255 && thresholds[std::size_t(code)] <= c) ++code;
      start[std::size_t(i)] = std::uint8_t(code);
    }
  }
};
const SrgbTables& tables() {
  static const SrgbTables t;
  return t;
}

// The answer is the number of thresholds at or below c: start from the code at the bottom
// of c's 1/4096 bucket (a bucket holds at most a few thresholds) and step up.
inline std::uint8_t encode_srgb(const SrgbTables& t, float c) {
  if (!(c > 0.0f)) return 0;  // also NaN
  if (c >= 1.0f) return 255;
  int code = t.start[std::size_t(c * 4096.0f)];
  while (t.thresholds[std::size_t(code)] <= c) ++code;
  return std::uint8_t(code);
}

inline std::uint8_t encode_raw(float c) {  // as OpenGL's unorm conversion
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  return std::uint8_t(c * 255.0f + 0.5f);
}

}  // namespace

std::uint8_t encode_channel(float c, Encoding e) { return e == Encoding::Raw ? encode_raw(c) : encode_srgb(tables(), c); }

void encode_pixels(const Vec3f* linear, std::uint8_t* rgba, std::size_t n, Encoding e) {
  const SrgbTables& t = tables();
  for (std::size_t i = 0; i < n; ++i, rgba += 4) {
    const Vec3f& c = linear[i];
    if (e == Encoding::Raw)
      rgba[0] = encode_raw(c.x), rgba[1] = encode_raw(c.y), rgba[2] = encode_raw(c.z);
    else
      rgba[0] = encode_srgb(t, c.x), rgba[1] = encode_srgb(t, c.y), rgba[2] = encode_srgb(t, c.z);
    rgba[3] = 255;
  }
}

void encode_planes(const float* r, const float* g, const float* b, std::uint32_t* rgba, std::size_t n, Encoding e) {
  const SrgbTables& t = tables();
  for (std::size_t i = 0; i < n; ++i)
    rgba[i] = e == Encoding::Raw ? pack_rgba(encode_raw(r[i]), encode_raw(g[i]), encode_raw(b[i]))
                                 : pack_rgba(encode_srgb(t, r[i]), encode_srgb(t, g[i]), encode_srgb(t, b[i]));
}

float decode_channel(std::uint8_t code, Encoding e) {
  return e == Encoding::Raw ? tables().raw[code] : tables().decoded[code];
}

const float* decode_table(Encoding e) { return e == Encoding::Raw ? tables().raw.data() : tables().decoded.data(); }

}  // namespace kaiten
