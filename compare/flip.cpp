#include "flip.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "compare.h"
#include "magma.h"
#include "renderer/io/cpu.h"
#include "renderer/io/parallel.h"

#ifdef KAITEN_FLIP_WIDE
namespace kaiten::pipeline {
namespace avx2::flip {
void taps(const float* w, std::size_t n, const float* const* src, float* dst, int width);
}
namespace avx512::flip {
void taps(const float* w, std::size_t n, const float* const* src, float* dst, int width);
}
}  // namespace kaiten::pipeline
#endif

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
Vec3 rgb_to_xyz(Vec3 c) { return kRgbToXyz(c); }
Vec3 xyz_to_rgb(Vec3 c) { return kXyzToRgb(c); }
const Vec3 kWhite = rgb_to_xyz({1, 1, 1});

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
// An 8-bit value (k / 255, as PNG decodes) from a table of the same function; others computed.
const std::array<float, 256> kLinear8 = [] {
  std::array<float, 256> t{};
  for (int k = 0; k < 256; ++k) t[std::size_t(k)] = srgb_to_linear(float(k) / 255.0f);
  return t;
}();
// A value outside [0, 1] is clamped (LDR-ꟻLIP sees what a display shows), and a value that is
// not finite is taken as 0: the pixel rule "non-finite values" judges those, and two images
// holding the same NaN at a pixel do not differ there.
float to_linear(float c) {
  c = std::isfinite(c) ? std::clamp(c, 0.0f, 1.0f) : 0.0f;
  const int k = int(c * 255.0f + 0.5f);
  return float(k) / 255.0f == c ? kLinear8[std::size_t(k)] : srgb_to_linear(c);
}

Vec3 xyz_to_ycxcz(Vec3 c) {
  const float x = c.x / kWhite.x, y = c.y / kWhite.y, z = c.z / kWhite.z;
  return {116 * y - 16, 500 * (x - y), 200 * (y - z)};
}
Vec3 ycxcz_to_xyz(Vec3 c) {
  const float y = (c.x + 16) / 116;
  return {kWhite.x * (c.y / 500 + y), kWhite.y * y, kWhite.z * (y - c.z / 200)};
}
// The cube root of t > 0, to float precision: a first guess from the exponent's bits, then two
// of Halley's steps in double (each triples the digits: 5 %, 1e-4, 1e-12). The same on every C
// library, where cbrtf is each one's own, and four times as fast as glibc's.
float cube_root(float t) {
  std::uint32_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits = bits / 3 + 709921077u;
  float guess;
  std::memcpy(&guess, &bits, sizeof guess);
  const double x = t;
  double r = guess;
  for (int i = 0; i < 2; ++i) {
    const double r3 = r * r * r;
    r *= (r3 + 2 * x) / (2 * r3 + x);
  }
  return float(r);
}

Vec3 xyz_to_lab(Vec3 c) {
  constexpr float d = 6.0f / 29.0f;
  const auto f = [&](float t) { return t > d * d * d ? cube_root(t) : t / (3 * d * d) + 4.0f / 29.0f; };
  const float fx = f(c.x / kWhite.x), fy = f(c.y / kWhite.y), fz = f(c.z / kWhite.z);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}
// L*a*b* with the Hunt effect's loss of colourfulness in the dark: a and b scaled by L / 100.
Vec3 hunt_lab(Vec3 linear_rgb) {
  const Vec3 lab = xyz_to_lab(rgb_to_xyz(linear_rgb));
  return {lab.x, 0.01f * lab.x * lab.y, 0.01f * lab.x * lab.z};
}
float hyab(Vec3 a, Vec3 b) { return std::abs(a.x - b.x) + std::sqrt((a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z)); }

// A plane of floats (not set to anything when made: every one is written whole before it is
// read), and the separable filters run on it in bands of rows.
// Planes of 2 MiB or more are asked for in huge pages where the system gives them (Linux's
// transparent huge pages, madvise mode): a 1560 x 596 pair's dozen planes fault in 2 MiB at a
// time rather than 4 KiB, which was a fifth of ꟻLIP's time.
struct FreePlane {
  void operator()(float* p) const { std::free(p); }
};
float* plane_memory(std::size_t n) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  const bool huge = n * sizeof(float) >= kHuge;
  const std::size_t align = huge ? kHuge : 64, bytes = (std::max<std::size_t>(n, 1) * sizeof(float) + align - 1) / align * align;
  void* p = std::aligned_alloc(align, bytes);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (huge) ::madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return static_cast<float*>(p);
}
struct Plane {
  int width = 0, height = 0;
  std::unique_ptr<float[], FreePlane> data;
  Plane(int w, int h) : width(w), height(h), data(plane_memory(std::size_t(w) * std::size_t(h))) {}
  std::size_t size() const { return std::size_t(width) * std::size_t(height); }
  float& operator[](std::size_t i) { return data[i]; }
  float operator[](std::size_t i) const { return data[i]; }
  float* row(int y) { return data.get() + std::size_t(y) * std::size_t(width); }
  const float* row(int y) const { return data.get() + std::size_t(y) * std::size_t(width); }
};

constexpr int kBand = 16;
void bands(int height, int threads, const std::function<void(int, int)>& f) {
  const int n = (height + kBand - 1) / kBand;
  parallel_for(n, threads, [&](std::int64_t i) { f(int(i) * kBand, std::min(height, int(i + 1) * kBand)); });
}

// f(i) for every pixel index, in bands of rows.
template <class F>
void each_pixel(int width, int height, int threads, const F& f) {
  bands(height, threads, [&](int y0, int y1) {
    for (std::size_t i = std::size_t(y0) * std::size_t(width), end = std::size_t(y1) * std::size_t(width); i < end; ++i) f(i);
  });
}

// A filter and the plane it writes: filter_rows and filter_columns run several over one input
// in one pass (their kernels the same length), reading each row of it once.
struct Pass {
  const std::vector<float>& w;
  Plane& out;
};

// out[x] = sum_k w[k] src[x + k], tap by tap across the row (each pixel's sum in tap order, as
// one pixel at a time would add it): the loop over x is the one the compiler makes SIMD, on
// the baseline here and on the wide targets in flip_kernel.h, the same sums on each.
void baseline_taps(const float* w, std::size_t n, const float* const* src, float* dst, int width) {
  for (int x = 0; x < width; ++x) dst[x] = w[0] * src[0][x];
  for (std::size_t k = 1; k < n; ++k) {
    const float wk = w[k];
    const float* s = src[k];
    for (int x = 0; x < width; ++x) dst[x] += wk * s[x];
  }
}
using Taps = void (*)(const float*, std::size_t, const float* const*, float*, int);
// The rasterizer's choice of target: KAITEN_SIMD's where it names a wide one this CPU runs,
// else the widest it has (scalar, sse2, sse4 and a name the rasterizer refuses: the baseline;
// every choice gives the same values).
Taps chosen_taps() {
#ifdef KAITEN_FLIP_WIDE
  const std::string_view asked = simd_request();
  if ((asked.empty() || asked == "avx512") && cpu_has_avx512()) return pipeline::avx512::flip::taps;
  if ((asked.empty() || asked == "avx512" || asked == "avx2") && cpu_has_avx2()) return pipeline::avx2::flip::taps;
#endif
  return baseline_taps;
}
void taps(const std::vector<float>& w, const float* const* src, float* dst, int width) {
  static const Taps chosen = chosen_taps();
  chosen(w.data(), w.size(), src, dst, width);
}

// Along rows: out(x, y) = sum_k w[k] in(x + k - r, y), the border pixel repeated past the edge.
void filter_rows(const Plane& in, std::initializer_list<Pass> passes, int threads) {
  const std::size_t n = passes.begin()->w.size();
  const int r = int(n / 2), width = in.width;
  bands(in.height, threads, [&](int y0, int y1) {
    std::vector<float> padded(std::size_t(width + 2 * r));
    std::vector<const float*> src(n);
    for (std::size_t k = 0; k < n; ++k) src[k] = padded.data() + k;
    for (int y = y0; y < y1; ++y) {
      const float* row = in.row(y);
      for (int x = 0; x < width + 2 * r; ++x) padded[std::size_t(x)] = row[std::clamp(x - r, 0, width - 1)];
      for (const Pass& p : passes) taps(p.w, src.data(), p.out.row(y), width);
    }
  });
}

// Along columns, likewise.
void filter_columns(const Plane& in, std::initializer_list<Pass> passes, int threads) {
  const std::size_t n = passes.begin()->w.size();
  const int r = int(n / 2), width = in.width, height = in.height;
  bands(height, threads, [&](int y0, int y1) {
    std::vector<const float*> src(n);
    for (int y = y0; y < y1; ++y) {
      for (std::size_t k = 0; k < n; ++k) src[k] = in.row(std::clamp(y + int(k) - r, 0, height - 1));
      for (const Pass& p : passes) taps(p.w, src.data(), p.out.row(y), width);
    }
  });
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

// The image's planes: YCxCz filtered by the contrast sensitivity, and the normalized
// luminance's edges and points (magnitudes of the first and second derivative detectors).
struct Prepared {
  Plane y, cx, cz, edges, points;
  Prepared(int w, int h) : y(w, h), cx(w, h), cz(w, h), edges(w, h), points(w, h) {}
};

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

// The planes one image's preparation works in, made once for both images.
struct Scratch {
  Plane y, cx, cz, lum, a, b, c;
  Scratch(int w, int h) : y(w, h), cx(w, h), cz(w, h), lum(w, h), a(w, h), b(w, h), c(w, h) {}
};

void prepare(const FloatImage& img, const Filters& f, Scratch& s, Prepared& out, int threads) {
  const int w = img.width, h = img.height;
  const int ch = img.channels;
  bands(h, threads, [&](int y0, int y1) {
    for (int yy = y0; yy < y1; ++yy)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = std::size_t(yy) * std::size_t(w) + std::size_t(x);
        const float* p = img.data.data() + i * std::size_t(ch);
        const float r = p[0], g = ch >= 3 ? p[1] : p[0], b = ch >= 3 ? p[2] : p[0];
        Vec3 linear{to_linear(r), to_linear(g), to_linear(b)};
        if (ch == 2 || ch == 4) {  // alpha: the image as it lies over white, composited in linear light
          const float a = std::isfinite(p[ch - 1]) ? std::clamp(p[ch - 1], 0.0f, 1.0f) : 0.0f;
          if (a < 1) linear = {linear.x * a + (1 - a), linear.y * a + (1 - a), linear.z * a + (1 - a)};
        }
        const Vec3 o = xyz_to_ycxcz(rgb_to_xyz(linear));
        s.y[i] = o.x, s.cx[i] = o.y, s.cz[i] = o.z;
        s.lum[i] = (o.x + 16) / 116;  // the achromatic channel on [0, 1]: the features' input
      }
  });
  filter_rows(s.y, {{f.achromatic, s.a}}, threads), filter_columns(s.a, {{f.achromatic, out.y}}, threads);
  filter_rows(s.cx, {{f.red_green, s.a}}, threads), filter_columns(s.a, {{f.red_green, out.cx}}, threads);
  filter_rows(s.cz, {{f.blue_yellow_1, s.a}, {f.blue_yellow_2, s.b}}, threads);
  filter_columns(s.a, {{f.blue_yellow_1, out.cz}}, threads), filter_columns(s.b, {{f.blue_yellow_2, s.c}}, threads);
  each_pixel(w, h, threads, [&](std::size_t i) { out.cz[i] += s.c[i]; });
  // Edges: (edge x gauss) and (gauss x edge); points likewise; then their magnitudes. The
  // planes y, cx and cz are free again here.
  Plane &rows_g = s.y, &rows_e = s.a, &rows_p = s.b;
  filter_rows(s.lum, {{f.gauss, rows_g}, {f.edge, rows_e}, {f.point, rows_p}}, threads);
  Plane &ex = s.c, &ey = s.cx, &px = s.lum, &py = s.cz;
  filter_columns(rows_e, {{f.gauss, ex}}, threads), filter_columns(rows_p, {{f.gauss, px}}, threads);
  filter_columns(rows_g, {{f.edge, ey}, {f.point, py}}, threads);
  each_pixel(w, h, threads, [&](std::size_t i) {
    out.edges[i] = std::sqrt(ex[i] * ex[i] + ey[i] * ey[i]);
    out.points[i] = std::sqrt(px[i] * px[i] + py[i] * py[i]);
  });
}

// The filtered colour as the colour pipeline compares it: to linear RGB, clamped to the
// displayable, then Hunt-adjusted L*a*b*.
Vec3 compared_colour(const Prepared& p, std::size_t i) {
  Vec3 rgb = xyz_to_rgb(ycxcz_to_xyz({p.y[i], p.cx[i], p.cz[i]}));
  rgb = {std::clamp(rgb.x, 0.0f, 1.0f), std::clamp(rgb.y, 0.0f, 1.0f), std::clamp(rgb.z, 0.0f, 1.0f)};
  return hunt_lab(rgb);
}

// The weighted percentile: the error at which the errors up to it (each weighted by itself)
// reach `fraction` of their sum.
double weighted_percentile(const std::vector<float>& sorted, float total, float fraction) {
  if (sorted.empty() || !(total > 0)) return 0;
  const float target = fraction * total;
  float sum = 0;
  for (float v : sorted) {
    sum += v;
    if (sum >= target) return v;
  }
  return sorted.back();
}

}  // namespace

double pixels_per_degree(double distance_m, double width_m, double pixels) {
  for (const double v : {distance_m, width_m, pixels})
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("the viewing distance, display width and pixels must be positive numbers");
  return distance_m * (pixels / width_m) * (kPi / 180);
}

FlipResult flip(const FloatImage& reference, const FloatImage& test, double ppd, int threads) {
  if (!(ppd >= 1) || !std::isfinite(ppd) || ppd > 10000)
    throw std::invalid_argument("--ppd " + std::to_string(ppd) + ": pixels per degree from 1 to 10000");
  if (reference.width != test.width || reference.height != test.height)
    throw SizeMismatch("the images differ in size: " + std::to_string(reference.width) + "x" + std::to_string(reference.height) + " and " +
                       std::to_string(test.width) + "x" + std::to_string(test.height));
  const Filters filters = make_filters(ppd);
  Prepared a(reference.width, reference.height), b(test.width, test.height);
  {
    Scratch scratch(reference.width, reference.height);
    prepare(reference, filters, scratch, a, threads);
    prepare(test, filters, scratch, b, threads);
  }
  const float cmax = float(std::pow(hyab(hunt_lab({0, 1, 0}), hunt_lab({0, 0, 1})), kQc));
  const float pccmax = float(kPc) * cmax;
  FlipResult r;
  r.width = reference.width, r.height = reference.height;
  r.error.resize(std::size_t(r.width) * std::size_t(r.height));
  const int w = r.width;
  bands(r.height, threads, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        const float de = std::pow(hyab(compared_colour(a, i), compared_colour(b, i)), float(kQc));
        const float dec = de < pccmax ? float(kPt) / pccmax * de : float(kPt) + (de - pccmax) / (cmax - pccmax) * (1 - float(kPt));
        const float feature = std::max(std::abs(a.edges[i] - b.edges[i]), std::abs(a.points[i] - b.points[i]));
        const float def = std::pow(feature / std::numbers::sqrt2_v<float>, float(kQf));
        const float e = std::clamp(std::pow(dec, 1 - def), 0.0f, 1.0f);
        r.error[i] = e;
      }
  });
  // Pooled as the reference tool pools, so that the values agree with its to the last digits
  // it prints: summed in single precision, pixel after pixel in row order (a sum of 230,400
  // errors in double differs from it by 4e-5 in the mean and 1.5e-4 in a quartile, the float
  // sum's own rounding), and the weighted percentiles found by adding the sorted errors in
  // single precision up to the fraction of that sum.
  // Only the errors that are not 0 are sorted: a 0 adds nothing to a sum, in any precision.
  float total = 0;
  std::vector<float> sorted;
  for (float e : r.error) {
    total += e;
    if (e != 0) sorted.push_back(e);
  }
  std::sort(sorted.begin(), sorted.end());
  r.pooled.mean = r.error.empty() ? 0 : double(total) / double(r.error.size());
  r.pooled.max = sorted.empty() ? 0 : sorted.back();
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
