// kaiten renderer: colour encoding.
//
// Shading happens in linear light. What reaches the 8-bit image is either sRGB-encoded
// (tutorial figures, what a screen expects) or the linear value written as is ("raw",
// OpenGL's default without GL_FRAMEBUFFER_SRGB, which the benchmark uses). A scene says
// which.
#pragma once

#include <array>
#include <cstdint>

#include "../../math/vec.h"

namespace kaiten {

enum class Encoding : std::uint8_t { Srgb, Raw };

// The sRGB transfer functions (IEC 61966-2-1), on [0, 1].
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);

// One channel to 8 bits, clamped to [0, 1] and correctly rounded. For sRGB the code
// chosen is the nearest in encoded space, found by binary search over the 255 decision
// thresholds (exact, no approximation of pow).
std::uint8_t encode_channel(float linear, Encoding e);
// encode_channel over many pixels at once (the tables looked up once): n linear colours to
// RGBA8 with alpha 255; or three planes of channels to packed RGBA words (pack_rgba).
void encode_pixels(const Vec3f* linear, std::uint8_t* rgba, std::size_t n, Encoding e);
void encode_planes(const float* r, const float* g, const float* b, std::uint32_t* rgba, std::size_t n, Encoding e);
// The inverse for resolve and texture loads: 8-bit code to linear value.
float decode_channel(std::uint8_t code, Encoding e);
// The 256 values decode_channel gives, as a table.
const float* decode_table(Encoding e);

// RGBA8 packed little-endian (R in the low byte), alpha 255.
inline std::uint32_t pack_rgba(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
  return std::uint32_t(r) | std::uint32_t(g) << 8 | std::uint32_t(b) << 16 | std::uint32_t(a) << 24;
}
inline std::uint32_t encode_rgb(const Vec3f& linear, Encoding e) {
  return pack_rgba(encode_channel(linear.x, e), encode_channel(linear.y, e), encode_channel(linear.z, e));
}

}  // namespace kaiten
