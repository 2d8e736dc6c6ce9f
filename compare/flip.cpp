#include "flip.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "compare.h"
#include "detail/flip_rows.h"
#include "detail/flip_spans.h"
#include "magma.h"
#include "renderer/io/cpu.h"
#include "renderer/io/parallel.h"

namespace kaiten::pipeline {
namespace baseline::flip {
extern const flip_rows::Kernels kernels;
}
#ifdef KAITEN_FLIP_WIDE
namespace avx2::flip {
extern const flip_rows::Kernels kernels;
}
namespace avx512::flip {
extern const flip_rows::Kernels kernels;
}
#endif
}  // namespace kaiten::pipeline

namespace kaiten {

namespace {

constexpr double kPi = std::numbers::pi;

// The contrast sensitivity of each channel of YCxCz as a sum of two Gaussians in frequency,
// a1 exp(-b1 rho^2) + a2 exp(-b2 rho^2) (rho in cycles per degree; the paper's Table 1); its
// spatial filter, as the paper gives it, a1 sqrt(pi / b1) exp(-pi^2 r^2 / b1) + a2 sqrt(pi / b2)
// exp(-pi^2 r^2 / b2) of the distance r in degrees, normalized to sum to 1.
struct Csf {
  double a1, b1, a2, b2;
};
constexpr Csf kAchromatic{1, 0.0047, 0, 1e-5}, kRedGreen{1, 0.0053, 0, 1e-5}, kBlueYellow{34.1, 0.04, 13.5, 0.025};
// The colour pipeline's exponent and remapping; the feature pipeline's exponent and the width
// of its detectors, in degrees.
constexpr double kQc = 0.7, kPc = 0.4, kPt = 0.95, kQf = 0.5, kFeatureWidth = 0.082;

// sRGB (IEC 61966-2-1): linear RGB to CIE XYZ from its primaries' and D65's chromaticities
// (x, y), R (0.64, 0.33), G (0.30, 0.60), B (0.15, 0.06), W (0.3127, 0.3290), white Y = 1;
// and back, the inverse. Derived here in double precision, used in float.
struct Vec3 {
  float x, y, z;
};
struct Matrix3 {
  double m[3][3];
  Vec3 operator()(Vec3 c) const {
    return {float(m[0][0] * c.x + m[0][1] * c.y + m[0][2] * c.z), float(m[1][0] * c.x + m[1][1] * c.y + m[1][2] * c.z),
            float(m[2][0] * c.x + m[2][1] * c.y + m[2][2] * c.z)};
  }
};
Matrix3 inverse(const Matrix3& a) {
  const auto& m = a.m;
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      r.m[i][j] = (m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]) / det;
    }
  return r;
}
Matrix3 srgb_to_xyz_matrix() {
  const double xy[4][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}, {0.3127, 0.3290}};
  Matrix3 p{};  // the primaries' XYZ at Y = 1, as columns
  for (int k = 0; k < 3; ++k) p.m[0][k] = xy[k][0] / xy[k][1], p.m[1][k] = 1, p.m[2][k] = (1 - xy[k][0] - xy[k][1]) / xy[k][1];
  const double w[3] = {xy[3][0] / xy[3][1], 1, (1 - xy[3][0] - xy[3][1]) / xy[3][1]};
  const Matrix3 pi = inverse(p);
  double s[3];  // each primary's scale, so that R = G = B = 1 is the white
  for (int k = 0; k < 3; ++k) s[k] = pi.m[k][0] * w[0] + pi.m[k][1] * w[1] + pi.m[k][2] * w[2];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) p.m[i][k] *= s[k];
  return p;
}
const Matrix3 kRgbToXyz = srgb_to_xyz_matrix(), kXyzToRgb = inverse(kRgbToXyz);

// The row functions for this CPU: the rasterizer's choice of target, KAITEN_SIMD's where it
// names a wide one this CPU runs, else the widest it has (scalar, sse2, sse4 and a name the
// rasterizer refuses: the baseline; every choice gives the same values).
const flip_rows::Kernels& chosen_kernels() {
#ifdef KAITEN_FLIP_WIDE
  const std::string_view asked = simd_request();
  if ((asked.empty() || asked == "avx512") && cpu_has_avx512()) return pipeline::avx512::flip::kernels;
  if ((asked.empty() || asked == "avx512" || asked == "avx2") && cpu_has_avx2()) return pipeline::avx2::flip::kernels;
#endif
  return pipeline::baseline::flip::kernels;
}
const flip_rows::Kernels& kernels() {
  static const flip_rows::Kernels& chosen = chosen_kernels();
  return chosen;
}

// The colour constants: the matrices, D65's white (R = G = B = 1) in XYZ, and the largest
// difference the colour pipeline sees, green against blue.
flip_rows::Colour make_colour() {
  flip_rows::Colour c{};
  std::memcpy(c.to_xyz, kRgbToXyz.m, sizeof c.to_xyz), std::memcpy(c.to_rgb, kXyzToRgb.m, sizeof c.to_rgb);
  const Vec3 white = kRgbToXyz({1, 1, 1});
  c.white[0] = white.x, c.white[1] = white.y, c.white[2] = white.z;
  const float r[2] = {0, 0}, g[2] = {1, 0}, b[2] = {0, 1};
  float l[2], a[2], bb[2];
  kernels().hunt(c, r, g, b, 2, l, a, bb);
  const float hyab = std::abs(l[0] - l[1]) + std::sqrt((a[0] - a[1]) * (a[0] - a[1]) + (bb[0] - bb[1]) * (bb[0] - bb[1]));
  c.cmax = float(std::pow(hyab, kQc)), c.pccmax = float(kPc) * c.cmax;
  return c;
}
const flip_rows::Colour kColour = make_colour();

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : kernels().power((c + 0.055f) / 1.055f, 2.4f); }
// An 8-bit value from a table of the same function, in either of its float spellings (k / 255,
// and k x (1 / 255) as kaiten's PNG reader makes it, which differ by a unit in the last place
// for some k); others computed.
struct Linear8 {
  std::array<float, 256> divided, multiplied;
};
const Linear8 kLinear8 = [] {
  Linear8 t{};
  for (int k = 0; k < 256; ++k) {
    t.divided[std::size_t(k)] = srgb_to_linear(float(k) / 255.0f);
    t.multiplied[std::size_t(k)] = srgb_to_linear(float(k) * (1.0f / 255.0f));
  }
  return t;
}();
// A value outside [0, 1] is clamped (LDR-ꟻLIP sees what a display shows), and a value that is
// not finite is taken as 0: the pixel rule "non-finite values" judges those, and two images
// holding the same NaN at a pixel do not differ there.
float to_linear(float c) {
  c = std::isfinite(c) ? std::clamp(c, 0.0f, 1.0f) : 0.0f;
  const int k = int(c * 255.0f + 0.5f);
  if (float(k) * (1.0f / 255.0f) == c) return kLinear8.multiplied[std::size_t(k)];
  return float(k) / 255.0f == c ? kLinear8.divided[std::size_t(k)] : srgb_to_linear(c);
}

// Floats for the rows every band of the comparison makes, in one block (not set to anything
// when made: every value is written before it is read). A block of 2 MiB or more is asked for
// in huge pages where the system gives them (Linux's transparent huge pages, madvise mode),
// so that it is faulted in 2 MiB at a time rather than 4 KiB.
struct FreeFloats {
  void operator()(float* p) const { std::free(p); }
};
using Floats = std::unique_ptr<float[], FreeFloats>;
Floats floats(std::size_t n) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  const bool huge = n * sizeof(float) >= kHuge;
  const std::size_t align = huge ? kHuge : 64, bytes = (std::max<std::size_t>(n, 1) * sizeof(float) + align - 1) / align * align;
  void* p = std::aligned_alloc(align, bytes);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (huge) ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return Floats(static_cast<float*>(p));
}

void taps(const std::vector<float>& w, const float* const* src, float* dst, int width) {
  kernels().taps(w.data(), w.size(), src, dst, width);
}

// The one-dimensional factor of a channel's spatial filter, exp(-pi^2 x^2 / b), x in degrees.
std::vector<float> csf_factor(double b, double ppd, int radius) {
  std::vector<float> w(std::size_t(2 * radius + 1));
  for (int i = -radius; i <= radius; ++i) {
    const double x = i / ppd;
    w[std::size_t(i + radius)] = float(std::exp(-kPi * kPi * x * x / b));
  }
  return w;
}
double sum_of(const std::vector<float>& w) {
  double s = 0;
  for (float v : w) s += v;
  return s;
}
std::vector<float> scaled(std::vector<float> w, double by) {
  for (float& v : w) v = float(v * by);
  return w;
}

struct Filters {
  int csf_radius = 0;
  std::vector<float> achromatic, red_green, blue_yellow_1, blue_yellow_2;  // each normalized (see below)
  std::vector<float> gauss, edge, point;                                   // the feature detectors' factors
};

Filters make_filters(double ppd) {
  Filters f;
  // One radius for every channel: three standard deviations of the widest Gaussian.
  const double b_max = std::max({kAchromatic.b1, kRedGreen.b1, kBlueYellow.b1, kBlueYellow.b2});
  f.csf_radius = int(std::ceil(3 * std::sqrt(b_max / (2 * kPi * kPi)) * ppd));
  const int r = f.csf_radius;
  // A one-Gaussian channel (a2 = 0): its factor normalized, so that the 2D kernel sums to 1.
  const auto single = [&](const Csf& c) {
    std::vector<float> w = csf_factor(c.b1, ppd, r);
    return scaled(w, 1 / sum_of(w));
  };
  f.achromatic = single(kAchromatic), f.red_green = single(kRedGreen);
  // Blue-yellow: a1 sqrt(pi/b1) G1 + a2 sqrt(pi/b2) G2, the sum normalized to 1; each Gaussian
  // is separable, so the channel is filtered by each and the two added, weighted.
  std::vector<float> g1 = csf_factor(kBlueYellow.b1, ppd, r), g2 = csf_factor(kBlueYellow.b2, ppd, r);
  const double s1 = sum_of(g1), s2 = sum_of(g2);
  const double m1 = kBlueYellow.a1 * std::sqrt(kPi / kBlueYellow.b1) * s1 * s1, m2 = kBlueYellow.a2 * std::sqrt(kPi / kBlueYellow.b2) * s2 * s2;
  // The 2D sums of the two terms are m1 and m2; each factor scaled so that its square's sum is
  // its term's share of the normalized kernel: (g / s) * sqrt(m / (m1 + m2)) per dimension.
  f.blue_yellow_1 = scaled(g1, std::sqrt(m1 / (m1 + m2)) / s1);
  f.blue_yellow_2 = scaled(g2, std::sqrt(m2 / (m1 + m2)) / s2);
  // The feature detectors: sigma = half the feature width, in pixels; radius 3 sigma.
  const double sigma = 0.5 * kFeatureWidth * ppd;
  const int fr = int(std::ceil(3 * sigma));
  std::vector<double> g(std::size_t(2 * fr + 1)), e(g.size()), p(g.size());
  double sg = 0, se_pos = 0, sp_pos = 0, sp_neg = 0;
  for (int i = -fr; i <= fr; ++i) {
    const std::size_t k = std::size_t(i + fr);
    g[k] = std::exp(-double(i) * i / (2 * sigma * sigma));
    e[k] = -double(i) * g[k];
    p[k] = (double(i) * i / (sigma * sigma) - 1) * g[k];
    sg += g[k];
    if (e[k] > 0) se_pos += e[k];
    (p[k] > 0 ? sp_pos : sp_neg) += p[k];
  }
  // 2D kernels h(x) g(y): the edge kernel's positive weights sum to 1 (its negative ones to -1
  // by symmetry); the point kernel's positive ones to 1 and negative ones to -1.
  for (std::size_t k = 0; k < g.size(); ++k) {
    f.gauss.push_back(float(g[k] / sg));
    f.edge.push_back(float(e[k] / se_pos));
    f.point.push_back(float(p[k] > 0 ? p[k] / sp_pos : p[k] / -sp_neg));
  }
  return f;
}

// One image as the comparison sees it, made a row at a time over a span of columns. Each row
// of the input becomes YCxCz and the luminance on [0, 1], and is filtered along the row into
// rings that keep the last rows the column filters reach (row y at y mod their size); each
// row of the output is then filtered down the columns from them, and becomes its compared
// colour and its edge and point magnitudes. Borders are extended by their edge pixels.
// So an image costs a few dozen rows of its span, not a dozen planes of its size (a 1560 x
// 596 pair's planes were 95 MB, and faulting them in was a third of ꟻLIP's time); a span of
// at most kFlipSpan columns (detail/flip_spans.h) keeps the rings of both images in a core's
// level-2 cache as the column filters read them. A span reads `reach` columns each side of itself, and a band of
// rows starts `reach` rows above its first: every value is the same sums in the same order
// wherever a span or band begins, so the result depends on neither, nor on the threads.
class SeenRows {
 public:
  // The rows above and below, and the columns each side, that the widest filter reaches.
  static int reach_of(const Filters& f) { return std::max(f.csf_radius, int(f.gauss.size() / 2)); }

  // The floats one image's rows over a span of `width` columns take.
  static std::size_t floats_for(const FloatImage& img, const Filters& f, int width) {
    const std::size_t reach = std::size_t(reach_of(f)), w = std::size_t(width);
    const std::size_t wide = w + 2 * reach, ring = (2 * reach + 1) * w;
    return wide * std::size_t(img.channels) + kWide * wide + kRings * ring + kRows * w;
  }

  // Over columns [x0, x1), in `memory` of floats_for(img, f, x1 - x0) floats.
  SeenRows(const FloatImage& img, const Filters& f, int x0, int x1, float* memory)
      : img_(img), f_(f), x0_(x0), width_(x1 - x0), height_(img.height), reach_(reach_of(f)), ring_rows_(2 * reach_ + 1),
        wide_(width_ + 2 * reach_) {
    const std::size_t w = std::size_t(width_), ring = std::size_t(ring_rows_) * w, wide = std::size_t(wide_);
    float* p = memory;
    const auto take = [&](std::size_t n) { return std::exchange(p, p + n); };
    linear_ = take(wide * std::size_t(img.channels));
    for (float*& r : wide_rows_) r = take(wide);
    for (float*& r : rings_) r = take(ring);
    for (float*& r : rows_) r = take(w);
    src_.resize(std::max(f.achromatic.size(), f.gauss.size()));
  }

  // Begins a band whose first output row is y0.
  void start(int y0) { next_ = std::max(0, y0 - reach_); }

  // Output row y (rows ascending from start's y0): its compared colour and features.
  void make(int y) {
    for (const int last = std::min(height_ - 1, y + reach_); next_ <= last; ++next_) add(next_);
    column(f_.achromatic, kAchromatic, y, rows_[kY]);
    column(f_.red_green, kRedGreen, y, rows_[kCx]);
    column(f_.blue_yellow_1, kBlueYellow1, y, rows_[kCz]);
    column(f_.blue_yellow_2, kBlueYellow2, y, rows_[kCz2]);
    column(f_.gauss, kEdgeRows, y, rows_[kEx]);
    column(f_.gauss, kPointRows, y, rows_[kPx]);
    column(f_.edge, kGaussRows, y, rows_[kEy]);
    column(f_.point, kGaussRows, y, rows_[kPy]);
    const flip_rows::Kernels& k = kernels();
    k.compared(kColour, rows_[kY], rows_[kCx], rows_[kCz], rows_[kCz2], width_, rows_[kLabL], rows_[kLabA], rows_[kLabB]);
    for (int x = 0; x < width_; ++x) {
      const float ex = rows_[kEx][x], ey = rows_[kEy][x], px = rows_[kPx][x], py = rows_[kPy][x];
      rows_[kEdges][x] = std::sqrt(ex * ex + ey * ey);
      rows_[kPoints][x] = std::sqrt(px * px + py * py);
    }
  }

  // The row make() made last.
  flip_rows::Seen seen() const { return {rows_[kLabL], rows_[kLabA], rows_[kLabB], rows_[kEdges], rows_[kPoints]}; }

 private:
  // The rings: filtered along the rows, by the achromatic, red-green and the two blue-yellow
  // factors, and by the feature detectors' Gaussian, edge and point factors.
  enum Ring { kAchromatic, kRedGreen, kBlueYellow1, kBlueYellow2, kGaussRows, kEdgeRows, kPointRows, kRings };
  // One output row's planes, over the span.
  enum Row { kY, kCx, kCz, kCz2, kEx, kEy, kPx, kPy, kLabL, kLabA, kLabB, kEdges, kPoints, kRows };
  // One input row's, over the span and `reach` columns each side.
  enum Wide { kRed, kGreen, kBlue, kOpponentY, kOpponentCx, kOpponentCz, kLum, kWide };

  float* ring_row(Ring r, int y) { return rings_[r] + std::size_t(y % ring_rows_) * std::size_t(width_); }

  // Input row y: converted over the span and its reach (the columns past the image's edges
  // copies of its edge pixels), filtered along into the rings.
  void add(int y) {
    const int w = img_.width, ch = img_.channels;
    const int lo = std::max(0, x0_ - reach_), hi = std::min(w, x0_ + width_ + reach_);  // the image's columns the row reads
    const int left = lo - (x0_ - reach_), n = hi - lo;
    const float* p = img_.data.data() + (std::size_t(y) * std::size_t(w) + std::size_t(lo)) * std::size_t(ch);
    const std::size_t samples = std::size_t(n) * std::size_t(ch);
    const flip_rows::Kernels& k = kernels();
    if (!k.linear8(p, samples, kLinear8.multiplied.data(), kLinear8.divided.data(), linear_))
      for (std::size_t i = 0; i < samples; ++i) linear_[i] = to_linear(p[i]);
    float *r = wide_rows_[kRed] + left, *g = wide_rows_[kGreen] + left, *b = wide_rows_[kBlue] + left;
    const std::size_t c = std::size_t(ch);
    for (int x = 0; x < n; ++x) {
      const float* l = linear_ + std::size_t(x) * c;
      float lr = l[0], lg = ch >= 3 ? l[1] : l[0], lb = ch >= 3 ? l[2] : l[0];
      if (ch == 2 || ch == 4) {  // alpha: the image as it lies over white, composited in linear light
        const float raw = p[std::size_t(x) * c + c - 1];
        const float a = std::isfinite(raw) ? std::clamp(raw, 0.0f, 1.0f) : 0.0f;
        if (a < 1) lr = lr * a + (1 - a), lg = lg * a + (1 - a), lb = lb * a + (1 - a);
      }
      r[x] = lr, g[x] = lg, b[x] = lb;
    }
    k.opponent(kColour, r, g, b, n, wide_rows_[kOpponentY] + left, wide_rows_[kOpponentCx] + left, wide_rows_[kOpponentCz] + left,
               wide_rows_[kLum] + left);
    for (const Wide plane : {kOpponentY, kOpponentCx, kOpponentCz, kLum}) {  // past the image's edges: its edge pixels
      float* row = wide_rows_[plane];
      std::fill(row, row + left, row[left]);
      std::fill(row + left + n, row + wide_, row[left + n - 1]);
    }
    // The filters along the row read `radius` columns each side of the span.
    const auto along = [&](const std::vector<float>& weights, Wide plane, Ring ring) {
      const float* from = wide_rows_[plane] + (reach_ - int(weights.size() / 2));
      for (std::size_t t = 0; t < weights.size(); ++t) src_[t] = from + t;
      taps(weights, src_.data(), ring_row(ring, y), width_);
    };
    along(f_.achromatic, kOpponentY, kAchromatic);
    along(f_.red_green, kOpponentCx, kRedGreen);
    along(f_.blue_yellow_1, kOpponentCz, kBlueYellow1);
    along(f_.blue_yellow_2, kOpponentCz, kBlueYellow2);
    along(f_.gauss, kLum, kGaussRows);
    along(f_.edge, kLum, kEdgeRows);
    along(f_.point, kLum, kPointRows);
  }
  // out(x) = sum_k w[k] ring(x, y + k - r), the border row repeated past the edge.
  void column(const std::vector<float>& w, Ring ring, int y, float* out) {
    const int r = int(w.size() / 2);
    for (std::size_t k = 0; k < w.size(); ++k) src_[k] = ring_row(ring, std::clamp(y + int(k) - r, 0, height_ - 1));
    taps(w, src_.data(), out, width_);
  }

  const FloatImage& img_;
  const Filters& f_;
  int x0_, width_, height_, reach_, ring_rows_, wide_, next_ = 0;
  float* linear_ = nullptr;  // the input row's samples in linear light (alpha too, unused)
  std::array<float*, kWide> wide_rows_{};
  std::array<float*, kRings> rings_{};
  std::array<float*, kRows> rows_{};
  std::vector<const float*> src_;
};

// Positive floats, given by their bits, in increasing order (their bits order them as their
// values do): three passes of a radix sort, of 11, 11 and 10 bits.
void sort_positive(std::vector<std::uint32_t>& keys) {
  std::vector<std::uint32_t> other(keys.size());
  for (const int shift : {0, 11, 22}) {
    std::array<std::size_t, 2049> count{};
    for (const std::uint32_t k : keys) ++count[((k >> shift) & 2047u) + 1];
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    for (const std::uint32_t k : keys) other[count[(k >> shift) & 2047u]++] = k;
    keys.swap(other);
  }
}

// The weighted percentile: the error at which the errors up to it (each weighted by itself,
// and given by their bits in increasing order) reach `fraction` of their sum.
double weighted_percentile(const std::vector<std::uint32_t>& sorted, float total, float fraction) {
  if (sorted.empty() || !(total > 0)) return 0;
  const float target = fraction * total;
  float sum = 0, v = 0;
  for (const std::uint32_t bits : sorted) {
    std::memcpy(&v, &bits, sizeof v);
    sum += v;
    if (sum >= target) return v;
  }
  return v;
}

}  // namespace

double pixels_per_degree(double distance_m, double width_m, double pixels) {
  for (const double v : {distance_m, width_m, pixels})
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("the viewing distance, display width and pixels must be positive numbers");
  return distance_m * (pixels / width_m) * (kPi / 180);
}

FlipResult flip(const FloatImage& reference, const FloatImage& test, double ppd, int threads) {
  return flip_rows::flip_in_spans(reference, test, ppd, threads, flip_rows::kFlipSpan);
}

FlipResult flip_rows::flip_in_spans(const FloatImage& reference, const FloatImage& test, double ppd, int threads, int span) {
  if (span < 1) throw std::invalid_argument("a span of " + std::to_string(span) + " columns: at least 1");
  if (!(ppd >= 1) || !std::isfinite(ppd) || ppd > 10000)
    throw std::invalid_argument("--ppd " + std::to_string(ppd) + ": pixels per degree from 1 to 10000");
  if (reference.width != test.width || reference.height != test.height)
    throw SizeMismatch("the images differ in size: " + std::to_string(reference.width) + "x" + std::to_string(reference.height) + " and " +
                       std::to_string(test.width) + "x" + std::to_string(test.height));
  const Filters filters = make_filters(ppd);
  FlipResult r;
  r.width = reference.width, r.height = reference.height;
  r.error.resize(std::size_t(r.width) * std::size_t(r.height));
  const int w = r.width, h = r.height;
  // Spans of at most `span` columns (a 1560-wide image in four of 390 at 512), and bands of
  // rows where there are fewer spans than threads (each at least 32 rows: a band's first rows
  // filtered along again for the rows above it cost a few per cent at that height).
  const int spans = std::max(1, (w + span - 1) / span), threads_used = thread_count(threads);
  const int bands = std::clamp((threads_used + spans - 1) / spans, 1, std::max(1, h / 32));
  const int widest = (w + spans - 1) / spans;
  const std::size_t per_span = std::max(SeenRows::floats_for(reference, filters, widest), SeenRows::floats_for(test, filters, widest));
  const Floats memory = floats(std::size_t(spans) * std::size_t(bands) * 2 * per_span);
  parallel_for(std::int64_t(spans) * bands, threads, [&](std::int64_t task) {
    const int column = int(task % spans), band = int(task / spans);
    const int x0 = int(std::int64_t(w) * column / spans), x1 = int(std::int64_t(w) * (column + 1) / spans);
    const int y0 = int(std::int64_t(h) * band / bands), y1 = int(std::int64_t(h) * (band + 1) / bands);
    float* mine = memory.get() + std::size_t(task) * 2 * per_span;
    SeenRows a(reference, filters, x0, x1, mine), b(test, filters, x0, x1, mine + per_span);
    a.start(y0), b.start(y0);
    for (int y = y0; y < y1; ++y) {
      a.make(y), b.make(y);
      kernels().errors(kColour, a.seen(), b.seen(), x1 - x0, r.error.data() + std::size_t(y) * std::size_t(w) + std::size_t(x0));
    }
  });
  // Pooled as the reference tool pools, so that the values agree with its to the last digits
  // it prints: summed in single precision, pixel after pixel in row order (a sum of 230,400
  // errors in double differs from it by 4e-5 in the mean and 1.5e-4 in a quartile, the float
  // sum's own rounding), and the weighted percentiles found by adding the sorted errors in
  // single precision up to the fraction of that sum.
  // Only the errors that are not 0 are sorted: a 0 adds nothing to a sum, in any precision.
  float total = 0;
  std::size_t count = 0;
  for (const float e : r.error) total += e, count += e != 0;
  std::vector<std::uint32_t> sorted;
  sorted.reserve(count);
  for (const float e : r.error)
    if (e != 0) {
      std::uint32_t bits;
      std::memcpy(&bits, &e, sizeof bits);
      sorted.push_back(bits);
    }
  sort_positive(sorted);
  float max = 0;
  r.pooled.mean = r.error.empty() ? 0 : double(total) / double(r.error.size());
  if (!sorted.empty()) std::memcpy(&max, &sorted.back(), sizeof max);
  r.pooled.max = max;
  r.pooled.weighted_q1 = weighted_percentile(sorted, total, 0.25f);
  r.pooled.weighted_median = weighted_percentile(sorted, total, 0.5f);
  r.pooled.weighted_q3 = weighted_percentile(sorted, total, 0.75f);
  return r;
}

Image flip_heatmap(const FlipResult& result) {
  Image out(result.width, result.height);
  for (std::size_t i = 0; i < result.error.size(); ++i) {
    const auto& c = kMagma[std::size_t(std::clamp(std::lround(result.error[i] * 255.0f), 0L, 255L))];
    std::uint8_t* p = out.rgba.data() + i * 4;
    p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
  }
  return out;
}

Image flip_grey(const FlipResult& result) {
  Image out(result.width, result.height);
  for (std::size_t i = 0; i < result.error.size(); ++i) {
    const auto v = std::uint8_t(std::clamp(std::lround(result.error[i] * 255.0f), 0L, 255L));
    std::uint8_t* p = out.rgba.data() + i * 4;
    p[0] = p[1] = p[2] = v, p[3] = 255;
  }
  return out;
}

}  // namespace kaiten
