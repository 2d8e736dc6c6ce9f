// ꟻLIP's row functions (detail/flip_rows.h), compiled once per SIMD target: each
// compare/flip_simd_<target>.cpp includes this after turning the target's instructions on for
// it alone, in namespace kaiten::pipeline::<target>::flip. Internal, not installed. The loops
// over x are the ones the compiler makes SIMD; every function is written so that each lane
// does what one pixel at a time would, in the same order (see flip_rows.h).
#ifndef KAITEN_FLIP_TARGET
#error "compare/flip_kernel.h is included by a compare/flip_simd_<target>.cpp, which names its target"
#endif
#ifndef KAITEN_FLIP_VECTOR_BYTES
#error "compare/flip_simd_<target>.cpp names the width of its vectors"
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "flip_rows.h"

namespace kaiten::pipeline::KAITEN_FLIP_TARGET::flip {

namespace {

template <class To, class From> inline To bits(From v) {
  To t;
  std::memcpy(&t, &v, sizeof t);
  return t;
}

// The cube root of t > 0, to float precision: a first guess from the exponent's bits, then two
// of Halley's steps in double (each triples the digits: 5 %, 1e-4, 1e-12).
inline float cube_root(float t) {
  const float guess = bits<float>(bits<std::uint32_t>(t) / 3 + 709921077u);
  const double x = t;
  double r = guess, r3 = r * r * r;
  r *= (r3 + 2 * x) / (2 * r3 + x);
  r3 = r * r * r;
  r *= (r3 + 2 * x) / (2 * r3 + x);
  return float(r);
}

// log2 x for a positive, finite double: x = 2^e m with m in [sqrt(1/2), sqrt(2)), and
// ln m = 2 atanh s, s = (m - 1) / (m + 1), |s| < 0.172, by its series to s^15 (the next term
// is under 3e-13 of it).
inline double log2_of(double x) {
  const std::uint64_t u = bits<std::uint64_t>(x);
  const std::uint64_t field = (u >> 52) & 0x7ff;
  double m = bits<double>((u & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
  // The exponent as a double, from its bits (2^52 + field, less 2^52), so no integer
  // conversion instruction a target lacks is needed.
  double e = bits<double>(field | 0x4330000000000000ull) - 4503599627370496.0 - 1023.0;
  const bool high = m > 1.4142135623730951;
  m = high ? m * 0.5 : m;
  e = high ? e + 1.0 : e;
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  const double series =
      ((((((1.0 / 15 * s2 + 1.0 / 13) * s2 + 1.0 / 11) * s2 + 1.0 / 9) * s2 + 1.0 / 7) * s2 + 1.0 / 5) * s2 + 1.0 / 3) * s2 + 1.0;
  return e + 2.0 * s * series * 1.4426950408889634;  // 1 / ln 2
}

// 2^z for |z| < 1000: z = n + f, n the nearest integer (rounded by adding and taking away
// 1.5 x 2^52), |f| <= 1/2, and e^(f ln 2) by its Taylor series to the 11th power (the next
// term is under 4e-15).
inline double exp2_of(double z) {
  constexpr double kRound = 6755399441055744.0;
  const double shifted = z + kRound, n = shifted - kRound;
  const double g = (z - n) * 0.6931471805599453;
  // Horner's form of the sum of g^k / k!, k = 0 to 11.
  constexpr double c2 = 1.0 / 2, c3 = c2 / 3, c4 = c3 / 4, c5 = c4 / 5, c6 = c5 / 6, c7 = c6 / 7, c8 = c7 / 8, c9 = c8 / 9,
                   c10 = c9 / 10, c11 = c10 / 11;
  const double series = ((((((((((c11 * g + c10) * g + c9) * g + c8) * g + c7) * g + c6) * g + c5) * g + c4) * g + c3) * g + c2) * g + 1.0) * g + 1.0;
  // 2^n from n's bits: the low bits of `shifted` hold n in two's complement.
  const std::uint64_t scale = (bits<std::uint64_t>(shifted) + 1023) << 52;
  return series * bits<double>(scale);
}

// x^y for x >= 0 and y in [0, 1] (as ꟻLIP's exponents are): 2^(y log2 x) in double, then
// rounded to float; 0^y is 0, and 0^0 is 1. Within a part in 10^12 before the rounding, so
// the float is the nearest one but where the power lies that close to halfway between two.
// Every step is taken for every x, and the answer chosen at the end: a loop with no branch,
// which the compiler makes SIMD (it does not move a floating-point operation out from under a
// condition, as that could raise an exception the source did not).
inline float power_of(float x, float y) {
  const float r = float(exp2_of(double(y) * log2_of(std::max(double(x), 1e-300))));
  const float at_zero = y == 0 ? 1.0f : 0.0f;
  return x > 0 ? r : at_zero;
}

}  // namespace

// A vector of the target's floats (GCC's and Clang's vector extension: each operation on it is
// the same IEEE operation on every lane), read and written at any alignment.
typedef float Lanes __attribute__((vector_size(KAITEN_FLIP_VECTOR_BYTES)));
constexpr int kLanes = int(sizeof(Lanes) / sizeof(float));
inline Lanes load(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

// dst[x] = sum_k w[k] src[k][x]: each pixel's sum taken tap by tap in tap order. A block of
// four vectors of pixels is summed in registers over all the taps before it is stored, so a
// tap costs one load a lane, not a load and a store of the sum as well; the pixels past the
// last whole block are summed the same way, one at a time.
void taps(const float* w, std::size_t n, const float* const* src, float* dst, int width) {
  constexpr int kBlock = 4 * kLanes;
  int x = 0;
  for (; x + kBlock <= width; x += kBlock) {
    const Lanes w0 = Lanes{} + w[0];
    const float* s0 = src[0] + x;
    Lanes a = w0 * load(s0), b = w0 * load(s0 + kLanes), c = w0 * load(s0 + 2 * kLanes), d = w0 * load(s0 + 3 * kLanes);
    for (std::size_t k = 1; k < n; ++k) {
      const Lanes wk = Lanes{} + w[k];
      const float* s = src[k] + x;
      a += wk * load(s), b += wk * load(s + kLanes), c += wk * load(s + 2 * kLanes), d += wk * load(s + 3 * kLanes);
    }
    store(dst + x, a), store(dst + x + kLanes, b), store(dst + x + 2 * kLanes, c), store(dst + x + 3 * kLanes, d);
  }
  for (; x < width; ++x) {
    float sum = w[0] * src[0][x];
    for (std::size_t k = 1; k < n; ++k) sum += w[k] * src[k][x];
    dst[x] = sum;
  }
}

// The colour constants as locals, so that the compiler keeps them in registers rather than
// reading them again for each pixel through a pointer the outputs might alias.
struct Local {
  double m00, m01, m02, m10, m11, m12, m20, m21, m22;
  Local(const double (&m)[3][3])
      : m00(m[0][0]), m01(m[0][1]), m02(m[0][2]), m10(m[1][0]), m11(m[1][1]), m12(m[1][2]), m20(m[2][0]), m21(m[2][1]), m22(m[2][2]) {}
  float x(float r, float g, float b) const { return float(m00 * r + m01 * g + m02 * b); }
  float y(float r, float g, float b) const { return float(m10 * r + m11 * g + m12 * b); }
  float z(float r, float g, float b) const { return float(m20 * r + m21 * g + m22 * b); }
};

bool linear8(const float* in, std::size_t n, const float* multiplied, const float* divided, float* __restrict out) {
  int misses = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float v = in[i];
    // Not finite: 0 (the pixel rule "non-finite values" judges those); clamped to [0, 1].
    const float c = std::abs(v) <= 3.40282347e38f ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    const int k = int(c * 255.0f + 0.5f);
    const float kf = float(k);
    const bool by_multiplying = kf * (1.0f / 255.0f) == c, by_dividing = kf / 255.0f == c;
    out[i] = by_multiplying ? multiplied[k] : divided[k];
    misses += !(by_multiplying || by_dividing);
  }
  return misses == 0;
}

void opponent(const flip_rows::Colour& c, const float* r, const float* g, const float* b, int width, float* __restrict y, float* __restrict cx,
              float* __restrict cz, float* __restrict lum) {
  const Local m(c.to_xyz);
  const float wx = c.white[0], wy = c.white[1], wz = c.white[2];
  for (int x = 0; x < width; ++x) {
    const float nx = m.x(r[x], g[x], b[x]) / wx, ny = m.y(r[x], g[x], b[x]) / wy, nz = m.z(r[x], g[x], b[x]) / wz;
    const float l = 116 * ny - 16;
    y[x] = l, cx[x] = 500 * (nx - ny), cz[x] = 200 * (ny - nz);
    lum[x] = (l + 16) / 116;
  }
}

// Linear RGB in [0, 1] to CIE XYZ, to L*a*b*, and the Hunt effect's loss of colourfulness in
// the dark: a and b scaled by L / 100.
inline void hunt_lab(const Local& m, float wx, float wy, float wz, float r, float g, float b, float& l_out, float& a_out, float& b_out) {
  constexpr float d = 6.0f / 29.0f;
  // Both sides computed and one chosen (no branch in the loop, which the compiler then makes
  // SIMD): the cube root of a t <= 0 is a number unused.
  const auto f = [](float t) {
    const float root = cube_root(t > 0 ? t : 1.0f), line = t / (3 * d * d) + 4.0f / 29.0f;
    return t > d * d * d ? root : line;
  };
  const float fx = f(m.x(r, g, b) / wx), fy = f(m.y(r, g, b) / wy), fz = f(m.z(r, g, b) / wz);
  const float L = 116 * fy - 16;
  l_out = L, a_out = 0.01f * L * (500 * (fx - fy)), b_out = 0.01f * L * (200 * (fy - fz));
}

void hunt(const flip_rows::Colour& c, const float* r, const float* g, const float* b, int width, float* __restrict l, float* __restrict a,
          float* __restrict bb) {
  const Local m(c.to_xyz);
  const float wx = c.white[0], wy = c.white[1], wz = c.white[2];
  for (int x = 0; x < width; ++x) hunt_lab(m, wx, wy, wz, r[x], g[x], b[x], l[x], a[x], bb[x]);
}

void compared(const flip_rows::Colour& c, const float* yy, const float* cx, const float* cz, const float* cz2, int width, float* __restrict l,
              float* __restrict a, float* __restrict b) {
  const Local to_rgb(c.to_rgb), to_xyz(c.to_xyz);
  const float wx = c.white[0], wy = c.white[1], wz = c.white[2];
  for (int x = 0; x < width; ++x) {
    // YCxCz to XYZ to linear RGB, clamped to the displayable.
    const float y = (yy[x] + 16) / 116, z2 = cz[x] + cz2[x];
    const float X = wx * (cx[x] / 500 + y), Y = wy * y, Z = wz * (y - z2 / 200);
    const float R = std::clamp(to_rgb.x(X, Y, Z), 0.0f, 1.0f), G = std::clamp(to_rgb.y(X, Y, Z), 0.0f, 1.0f),
                B = std::clamp(to_rgb.z(X, Y, Z), 0.0f, 1.0f);
    hunt_lab(to_xyz, wx, wy, wz, R, G, B, l[x], a[x], b[x]);
  }
}

void errors(const flip_rows::Colour& c, const flip_rows::Seen& p, const flip_rows::Seen& q, int width, float* __restrict out) {
  constexpr float kQc = 0.7f, kPt = 0.95f;
  const float cmax = c.cmax, pccmax = c.pccmax;
  for (int x = 0; x < width; ++x) {
    const float dl = p.l[x] - q.l[x], da = p.a[x] - q.a[x], db = p.b[x] - q.b[x];
    const float hyab = std::abs(dl) + std::sqrt(da * da + db * db);  // HyAB distance
    const float de = power_of(hyab, kQc);
    const float low = kPt / pccmax * de, high = kPt + (de - pccmax) / (cmax - pccmax) * (1 - kPt);
    const float dec = de < pccmax ? low : high;
    const float feature = std::max(std::abs(p.edges[x] - q.edges[x]), std::abs(p.points[x] - q.points[x]));
    const float def = std::sqrt(feature / std::numbers::sqrt2_v<float>);  // to the power kQf = 1/2
    out[x] = std::clamp(power_of(dec, 1 - def), 0.0f, 1.0f);
  }
}

float power(float x, float y) { return power_of(x, y); }

extern const flip_rows::Kernels kernels{taps, linear8, opponent, hunt, compared, errors, power};

}  // namespace kaiten::pipeline::KAITEN_FLIP_TARGET::flip
