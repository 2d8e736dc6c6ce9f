#include "compare.h"

#include <OpenImageIO/oiioversion.h>
#include <gnu/libc-version.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <queue>

#include "../renderer/io/image.h"
#include "../renderer/io/parallel.h"

namespace kaiten {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "PASS";
    case Verdict::Warn: return "WARNING";
    case Verdict::Fail: return "FAILURE";
  }
  return "?";
}

void Thresholds::validate() const {
  const auto check = [](double v, const char* name, bool allow_inf) {
    if (std::isnan(v) || v < 0 || (!allow_inf && std::isinf(v)))
      throw std::invalid_argument(std::string(name) + " must be a non-negative number, not " + [&] {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
      }());
  };
  check(fail, "--fail", false), check(warn, "--warn", false);
  check(fail_percent, "--failpercent", false), check(warn_percent, "--warnpercent", false);
  check(hard_fail, "--hardfail", true), check(hard_warn, "--hardwarn", true);
  check(fail_relative, "--failrelative", false), check(warn_relative, "--warnrelative", false);
  if (fail_percent > 100) throw std::invalid_argument("--failpercent must be at most 100");
  if (warn_percent > 100) throw std::invalid_argument("--warnpercent must be at most 100");
}

namespace {

std::string shape(const FloatImage& i) {
  return std::to_string(i.width) + "x" + std::to_string(i.height) + "x" + std::to_string(i.channels);
}

bool exceeds(float a, float b, double threshold, double relative) {
  const double f = std::abs(double(a) - double(b));
  return f > threshold && f > relative * (std::abs(double(a)) + std::abs(double(b))) / 2;
}

// Brightness as pixelmatch measures it: YIQ's Y of the colour blended over white.
double brightness(const FloatImage& img, int x, int y) {
  const int nc = img.channels;
  if (nc < 3) return img.at(x, y, 0);
  const double alpha = nc >= 4 ? img.at(x, y, 3) : 1.0;
  const auto over_white = [&](int c) { return 1.0 + (double(img.at(x, y, c)) - 1.0) * alpha; };
  return over_white(0) * 0.29889531 + over_white(1) * 0.58662247 + over_white(2) * 0.11448223;
}

bool same_pixel(const FloatImage& img, int x0, int y0, int x1, int y1) {
  for (int c = 0; c < img.channels; ++c)
    if (img.at(x0, y0, c) != img.at(x1, y1, c)) return false;
  return true;
}

// At least three neighbours (the image border counting as one) of exactly the same colour.
bool has_many_siblings(const FloatImage& img, int x1, int y1) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, img.width - 1), y2 = std::min(y1 + 1, img.height - 1);
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  for (int x = x0; x <= x2; ++x)
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      if (same_pixel(img, x1, y1, x, y) && ++zeroes > 2) return true;
    }
  return false;
}

// pixelmatch's anti-aliasing detector (after V. Vyšniauskas, "Anti-aliased pixel and
// intensity slope detector", 2009): the pixel lies on a brightness slope between a darkest
// and a brightest neighbour, one of which is part of a flat region in both images.
bool antialiased(const FloatImage& img, int x1, int y1, const FloatImage& other) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, img.width - 1), y2 = std::min(y1 + 1, img.height - 1);
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  double min = 0, max = 0;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  const double centre = brightness(img, x1, y1);
  for (int x = x0; x <= x2; ++x)
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      const double delta = centre - brightness(img, x, y);
      if (delta == 0) {
        if (++zeroes > 2) return false;  // part of a flat area: not an edge
      } else if (delta < min) {
        min = delta, min_x = x, min_y = y;
      } else if (delta > max) {
        max = delta, max_x = x, max_y = y;
      }
    }
  if (min == 0 || max == 0) return false;  // no slope through the pixel
  return (has_many_siblings(img, min_x, min_y) && has_many_siblings(other, min_x, min_y)) ||
         (has_many_siblings(img, max_x, max_y) && has_many_siblings(other, max_x, max_y));
}

bool pixel_warns(const FloatImage& a, int ax, int ay, const FloatImage& b, int bx, int by, const Thresholds& t) {
  for (int c = 0; c < a.channels; ++c)
    if (exceeds(a.at(ax, ay, c), b.at(bx, by, c), t.warn, t.warn_relative)) return true;
  return false;
}

// --shift: a's pixel has a match in b within the radius, and b's pixel one in a.
bool shift_matches(const FloatImage& a, const FloatImage& b, int x, int y, int radius, const Thresholds& t) {
  const auto found = [&](const FloatImage& p, const FloatImage& q) {
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if (qx < 0 || qy < 0 || qx >= q.width || qy >= q.height) continue;
        if (!pixel_warns(p, x, y, q, qx, qy, t)) return true;
      }
    return false;
  };
  return found(a, b) && found(b, a);
}

// NaN against NaN, or the same infinity on both sides: the same non-finite value.
bool same_non_finite(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || (std::isinf(a) && a == b);
}

bool any_non_finite(const FloatImage& img) {
  return std::any_of(img.data.begin(), img.data.end(), [](float v) { return !std::isfinite(v); });
}

// The two images as the rules judge them (compare.h): on the union of their data windows, each
// 0 outside its own (as ImageBufAlgo::compare in OpenImageIO 2.4 reads them), or, with
// ignore_windows, each from its own data window's corner. The images themselves where their
// data windows agree; copies placed on the union where they do not.
class Aligned {
 public:
  Aligned(const FloatImage& a, const FloatImage& b, const CompareOptions& o) : a_(&a), b_(&b) {
    if (a.channels != b.channels) throw SizeMismatch("images differ in size or channels: " + shape(a) + " versus " + shape(b));
    const ImageWindow da = a.data_window(), db = b.data_window(), fa = a.display_window(), fb = b.display_window();
    data_differ = da != db, display_differ = fa != fb;
    data = to_string(da) + " against " + to_string(db), display = to_string(fa) + " against " + to_string(fb);
    std::string said = data_differ ? "data windows differ: " + data : "";
    if (display_differ) said += (said.empty() ? "" : "; ") + std::string("display windows differ: ") + display;
    x = a.x, y = a.y;
    if (o.ignore_windows) {
      if (a.width != b.width || a.height != b.height)
        throw SizeMismatch("images differ in size or channels: " + shape(a) + " versus " + shape(b) + " (--ignore-windows compares the data windows' pixels)");
      if (!said.empty()) windows = said + " (not judged: --ignore-windows compares the pixels from each data window's corner)";
      return;
    }
    if (fa.width != fb.width || fa.height != fb.height)
      throw SizeMismatch(a.display || b.display ? "images differ in size: display windows " + display
                                                : "images differ in size or channels: " + shape(a) + " versus " + shape(b));
    windows = said;
    if (!data_differ) return;
    const std::int64_t x0 = std::min(da.x, db.x), y0 = std::min(da.y, db.y);
    const ImageWindow all{x0, y0, std::max(da.x + da.width, db.x + db.width) - x0, std::max(da.y + da.height, db.y + db.height) - y0};
    if (all.width > INT32_MAX || all.height > INT32_MAX || std::uint64_t(all.width) > o.max_pixels / std::uint64_t(all.height))
      throw ImageError("data windows differ: " + data + ", and their union, " + to_string(all) + ", holds more pixels than the limit of " +
                         std::to_string(o.max_pixels) + " (raise it with --max-pixels, or compare the pixels alone with --ignore-windows)");
    windows += " (compared on their union, " + to_string(all) + ", each image 0 outside its data window)";
    a_placed_ = placed(a, all), b_placed_ = placed(b, all);
    x = x0, y = y0;
  }
  const FloatImage& a() const { return a_placed_ ? *a_placed_ : *a_; }
  const FloatImage& b() const { return b_placed_ ? *b_placed_ : *b_; }

  std::int64_t x = 0, y = 0;               // the compared area's corner, in the images' coordinates
  bool data_differ = false, display_differ = false;
  std::string data, display;               // "8x8+0+0 against 8x8+20+10"
  std::string windows;                     // CompareStats::windows

 private:
  // The image on the area `all` (which holds its data window), 0 elsewhere.
  static FloatImage placed(const FloatImage& img, const ImageWindow& all) {
    FloatImage p;
    p.width = int(all.width), p.height = int(all.height), p.channels = img.channels;
    p.x = int(all.x), p.y = int(all.y), p.display = img.display, p.channel_names = img.channel_names;
    const std::size_t row = std::size_t(p.width) * std::size_t(p.channels), from = std::size_t(img.width) * std::size_t(img.channels);
    p.data.assign(row * std::size_t(p.height), 0.0f);
    for (int r = 0; r < img.height; ++r)
      std::copy_n(img.data.begin() + std::ptrdiff_t(from * std::size_t(r)), from,
                  p.data.begin() + std::ptrdiff_t(row * std::size_t(img.y - all.y + r) + std::size_t(img.x - all.x) * std::size_t(p.channels)));
    return p;
  }
  const FloatImage* a_;
  const FloatImage* b_;
  std::optional<FloatImage> a_placed_, b_placed_;
};

enum class PixelClass : std::uint8_t { Same, Differs, Ignored, Antialiased, Shifted, NonFinite };

// What one band of rows found; bands merge in order, so sums do not depend on threads.
struct Band {
  double sum = 0, sum_sq = 0, max_error = -1;
  int max_x = 0, max_y = 0, max_c = 0;
  std::size_t pixels = 0, warn = 0, fail = 0, aa = 0, shifted = 0, ignored = 0, nonfinite = 0;
  std::vector<double> largest;  // min-heap of the largest counted pixel errors
};

// Every pixel of a and b (aligned), whose corner is (ox, oy) in the images' coordinates.
// `finite`: neither image holds NaN or infinity, so that a pixel whose values are the same
// bits in both differs by 0 in each channel (which is all the loop would find for it).
std::vector<PixelClass> classify(const FloatImage& a, const FloatImage& b, std::int64_t ox, std::int64_t oy, const CompareOptions& o,
                                 std::vector<Band>& bands, int threads, std::size_t keep, bool finite) {
  constexpr int kRows = 16;
  const int nbands = (a.height + kRows - 1) / kRows;
  bands.assign(std::size_t(nbands), Band{});
  std::vector<PixelClass> classes(std::size_t(a.width) * std::size_t(a.height), PixelClass::Same);
  const Thresholds& t = o.thresholds;
  parallel_for(nbands, threads, [&](std::int64_t band) {
    Band& r = bands[std::size_t(band)];
    const auto push_error = [&](double e) {
      if (keep == 0) return;
      if (r.largest.size() < keep) {
        r.largest.push_back(e);
        std::push_heap(r.largest.begin(), r.largest.end(), std::greater<>{});
      } else if (e > r.largest.front()) {
        std::pop_heap(r.largest.begin(), r.largest.end(), std::greater<>{});
        r.largest.back() = e;
        std::push_heap(r.largest.begin(), r.largest.end(), std::greater<>{});
      }
    };
    // A pixel the same in both, with nothing masked or ignored: counted, and its error of 0
    // the largest so far only if it is the band's first (as the loop below would find).
    const bool quick = finite && !o.mask && o.ignore.empty();
    const std::size_t pixel_bytes = std::size_t(a.channels) * sizeof(float);
    const auto same = [&](int x, int y) {
      r.pixels += 1;
      if (r.max_error < 0) r.max_error = 0, r.max_x = x, r.max_y = y, r.max_c = 0;
    };
    for (int y = int(band) * kRows; y < std::min(a.height, (int(band) + 1) * kRows); ++y) {
      const std::size_t row = std::size_t(y) * std::size_t(a.width) * std::size_t(a.channels);
      if (quick && std::memcmp(a.data.data() + row, b.data.data() + row, std::size_t(a.width) * pixel_bytes) == 0) {
        same(0, y), r.pixels += std::size_t(a.width) - 1;
        continue;
      }
      for (int x = 0; x < a.width; ++x) {
        PixelClass& cls = classes[std::size_t(y) * std::size_t(a.width) + std::size_t(x)];
        const std::size_t at = row + std::size_t(x) * std::size_t(a.channels);
        if (quick && std::memcmp(a.data.data() + at, b.data.data() + at, pixel_bytes) == 0) {
          same(x, y);
          continue;
        }
        bool ignored = o.mask && o.mask->at(x, y, 0) >= 0.5f;
        for (const Rect& rect : o.ignore) ignored = ignored || rect.contains(x + ox, y + oy);
        if (ignored) {
          cls = PixelClass::Ignored, ++r.ignored;
          continue;
        }
        ++r.pixels;
        double e = 0;
        bool warn = false, fail = false, nonfinite = false;
        for (int c = 0; c < a.channels; ++c) {
          const float va = a.at(x, y, c), vb = b.at(x, y, c);
          if (!std::isfinite(va) || !std::isfinite(vb)) {  // out of the statistics either way
            nonfinite = nonfinite || !same_non_finite(va, vb);
            continue;
          }
          const double f = std::abs(double(va) - double(vb));
          r.sum += f, r.sum_sq += f * f;
          if (f > r.max_error) r.max_error = f, r.max_x = x, r.max_y = y, r.max_c = c;
          e = std::max(e, f);
          warn = warn || exceeds(va, vb, t.warn, t.warn_relative);
          fail = fail || exceeds(va, vb, t.fail, t.fail_relative);
        }
        if (nonfinite) {  // a failure nothing excuses
          cls = PixelClass::NonFinite, ++r.nonfinite, ++r.warn, ++r.fail;
          continue;
        }
        if (e == 0) continue;
        cls = PixelClass::Differs;
        if (warn || fail) {
          if (o.antialias && (antialiased(a, x, y, b) || antialiased(b, x, y, a))) {
            cls = PixelClass::Antialiased, ++r.aa;
            continue;
          }
          if (o.shift > 0 && shift_matches(a, b, x, y, o.shift, t)) {
            cls = PixelClass::Shifted, ++r.shifted;
            continue;
          }
        }
        r.warn += warn, r.fail += fail;
        push_error(e);
      }
    }
  });  // a band is a task
  return classes;
}

}  // namespace

CompareStats compare_images(const FloatImage& image_a, const FloatImage& image_b, const CompareOptions& o, int threads, Image* flip_heat) {
  const Aligned aligned(image_a, image_b, o);
  const FloatImage &a = aligned.a(), &b = aligned.b();
  o.thresholds.validate();
  for (const double limit : {o.flip.mean, o.flip.median, o.flip.max})
    if (!(limit >= 0 && limit <= 1) && limit != std::numeric_limits<double>::infinity())
      throw std::invalid_argument("a FLIP limit must be a number from 0 to 1, not " + std::to_string(limit));
  if (o.metric == Metric::Flip && (o.antialias || o.shift > 0 || !o.ignore.empty() || o.mask))
    throw std::invalid_argument("--metric flip judges every pixel as seen: --aa, --shift, --ignore and --mask belong to the pixel metric");
  if (o.mask && (o.mask->width != a.width || o.mask->height != a.height))
    throw SizeMismatch("the mask is " + shape(*o.mask) + ", the images " + shape(a));
  if (o.shift < 0 || o.shift > 16) throw std::invalid_argument("--shift must be 0 to 16 pixels");
  const Thresholds& t = o.thresholds;

  CompareStats s;
  s.width = a.width, s.height = a.height, s.channels = a.channels;
  s.x = aligned.x, s.y = aligned.y, s.windows = aligned.windows;
  // Every pixel classified: its errors summed in bands merged in order, so the numbers do not
  // depend on the thread count; the counts follow idiff's definitions (compare.h).
  const bool finite = !any_non_finite(a) && !any_non_finite(b);
  std::vector<Band> bands;
  classify(a, b, aligned.x, aligned.y, o, bands, threads, t.allow_failures + 1, finite);
  Band total;
  std::vector<double> largest;
  for (const Band& r : bands) {
    total.sum += r.sum, total.sum_sq += r.sum_sq;
    if (r.max_error > total.max_error) total.max_error = r.max_error, total.max_x = r.max_x, total.max_y = r.max_y, total.max_c = r.max_c;
    total.pixels += r.pixels, total.warn += r.warn, total.fail += r.fail, total.aa += r.aa, total.shifted += r.shifted,
        total.ignored += r.ignored, total.nonfinite += r.nonfinite;
    largest.insert(largest.end(), r.largest.begin(), r.largest.end());
  }
  std::sort(largest.begin(), largest.end(), std::greater<>{});
  s.pixels = total.pixels, s.warn_pixels = total.warn, s.fail_pixels = total.fail;
  s.antialiased = total.aa, s.shifted = total.shifted, s.ignored = total.ignored, s.nonfinite = total.nonfinite;
  // The hard limits judge the largest counted error once --allowfailures N pixels are
  // excused: the (N+1)-th largest.
  s.hard_error = largest.size() > t.allow_failures ? largest[t.allow_failures] : 0.0;

  const double values = double(total.pixels) * a.channels;
  s.mean_error = values > 0 ? total.sum / values : 0;
  s.rms_error = values > 0 ? std::sqrt(total.sum_sq / values) : 0;
  s.psnr = s.rms_error > 0 ? 20 * std::log10(1 / s.rms_error) : std::numeric_limits<double>::infinity();
  s.max_error = std::max(0.0, total.max_error);
  s.max_x = total.max_x, s.max_y = total.max_y, s.max_c = total.max_c;
  s.statistics_source = !finite ? "kaiten (non-finite values left out)" : total.ignored > 0 ? "kaiten (ignored pixels left out)" : "kaiten";
  for (int c = 0; c < a.channels; ++c) {
    s.max_a.push_back(a.at(s.max_x, s.max_y, c));
    s.max_b.push_back(b.at(s.max_x, s.max_y, c));
  }
  s.max_x += int(aligned.x), s.max_y += int(aligned.y);  // in the images' coordinates, as idiff says it

  // Every rule, evaluated and recorded.
  const auto fmt = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  const double allowed_fail = std::max(double(t.allow_failures), t.fail_percent / 100.0 * double(s.pixels));
  const double allowed_warn = t.warn_percent / 100.0 * double(s.pixels);
  s.rules = {
      {"non-finite values", s.nonfinite > 0, Verdict::Fail,
       std::to_string(s.nonfinite) + " pixels hold NaN or infinity where the other image does not, none allowed"},
      {"fail threshold", double(s.fail_pixels) > allowed_fail, Verdict::Fail,
       std::to_string(s.fail_pixels) + " pixels over " + fmt(t.fail) + ", " + fmt(std::floor(allowed_fail)) + " allowed"},
      {"hard fail", s.hard_error > t.hard_fail, Verdict::Fail,
       "largest counted error " + fmt(s.hard_error) + ", limit " + fmt(t.hard_fail)},
      {"warn threshold", double(s.warn_pixels) > allowed_warn, Verdict::Warn,
       std::to_string(s.warn_pixels) + " pixels over " + fmt(t.warn) + ", " + fmt(std::floor(allowed_warn)) + " allowed"},
      {"hard warn", s.hard_error > t.hard_warn, Verdict::Warn,
       "largest counted error " + fmt(s.hard_error) + ", limit " + fmt(t.hard_warn)},
  };
  if (o.metric == Metric::Flip) {  // the pixels' statistics stay; ꟻLIP's limits judge
    const FlipResult f = flip(a, b, o.ppd, threads);
    s.flip = f.pooled, s.flip_ppd = o.ppd;
    const FlipLimits limits = o.flip.any() ? o.flip : kFlipDefaults;
    const auto rule = [&](const char* name, double value, double limit) {
      s.rules.push_back({name, !(value <= limit), Verdict::Fail, fmt(value) + ", limit " + fmt(limit)});
    };
    s.rules.resize(1);  // the non-finite rule stands
    if (limits.mean != std::numeric_limits<double>::infinity()) rule("FLIP mean", f.pooled.mean, limits.mean);
    if (limits.median != std::numeric_limits<double>::infinity()) rule("FLIP weighted median", f.pooled.weighted_median, limits.median);
    if (limits.max != std::numeric_limits<double>::infinity()) rule("FLIP max", f.pooled.max, limits.max);
    if (flip_heat) *flip_heat = flip_heatmap(f);
  }
  if (aligned.data_differ || aligned.display_differ) {  // recorded when they differ, judged unless ignored
    const std::string ignored = o.ignore_windows ? " (not judged: --ignore-windows)" : "";
    std::vector<RuleOutcome> windows;
    if (aligned.data_differ) windows.push_back({"data window", !o.ignore_windows, Verdict::Fail, aligned.data + ignored});
    if (aligned.display_differ) windows.push_back({"display window", !o.ignore_windows, Verdict::Fail, aligned.display + ignored});
    s.rules.insert(s.rules.begin(), windows.begin(), windows.end());
  }
  for (const RuleOutcome& r : s.rules)
    if (r.triggered && int(r.level) > int(s.verdict)) s.verdict = r.level;
  return s;
}

FloatImage difference_image(const FloatImage& image_a, const FloatImage& image_b, bool absolute, float scale, const CompareOptions& options) {
  const Aligned aligned(image_a, image_b, options);
  const FloatImage &a = aligned.a(), &b = aligned.b();
  FloatImage d = a;
  for (std::size_t i = 0; i < d.data.size(); ++i) {
    const float v = a.data[i] - b.data[i];
    d.data[i] = (absolute ? std::abs(v) : v) * scale;
  }
  return d;
}

Image heatmap(const FloatImage& image_expected, const FloatImage& image_actual, const CompareOptions& options) {
  const Aligned aligned(image_expected, image_actual, options);
  const FloatImage &expected = aligned.a(), &actual = aligned.b();
  if (options.metric == Metric::Flip) return flip_heatmap(flip(expected, actual, options.ppd));
  std::vector<Band> bands;
  const auto classes = classify(expected, actual, aligned.x, aligned.y, options, bands, 0, 0, !any_non_finite(expected) && !any_non_finite(actual));
  Image out(expected.width, expected.height);
  for (int y = 0; y < expected.height; ++y)
    for (int x = 0; x < expected.width; ++x) {
      const double bright = brightness(expected, x, y);
      const double grey = 0.7 + 0.3 * (std::isfinite(bright) ? std::clamp(bright, 0.0, 1.0) : 0.0);  // faded reference
      double r = grey, g = grey, b = grey;
      double e = 0;
      for (int c = 0; c < expected.channels; ++c) e = std::max(e, double(std::abs(expected.at(x, y, c) - actual.at(x, y, c))));
      switch (classes[std::size_t(y) * std::size_t(expected.width) + std::size_t(x)]) {
        case PixelClass::Same: break;
        case PixelClass::Differs: {
          // log scale: one 8-bit step is yellow, the full range red
          const double k = std::clamp(std::log(std::max(e * 255, 1.0)) / std::log(255.0), 0.0, 1.0);
          r = 1.0, g = 0.85 * (1 - k), b = 0.0;
          break;
        }
        case PixelClass::Antialiased: r = 0.1, g = 0.8, b = 0.9; break;
        case PixelClass::Shifted: r = 0.2, g = 0.35, b = 1.0; break;
        case PixelClass::Ignored: r = 0.55 * grey + 0.25, g = 0.45 * grey + 0.1, b = 0.6 * grey + 0.35; break;
        case PixelClass::NonFinite: r = 1.0, g = 0.0, b = 1.0; break;
      }
      std::uint8_t* p = out.pixel(x, y);
      p[0] = std::uint8_t(std::lround(r * 255)), p[1] = std::uint8_t(std::lround(g * 255)),
      p[2] = std::uint8_t(std::lround(b * 255)), p[3] = 255;
    }
  return out;
}

}  // namespace kaiten

namespace kaiten {

std::string build_fingerprint() {
  return std::string("compiler ") + __VERSION__ + "\nglibc " + gnu_get_libc_version() + "\nOpenImageIO " + OIIO_VERSION_STRING + "\n";
}

std::array<std::exception_ptr, 2> both_at_once(const std::function<void()>& first, const std::function<void()>& second) {
  std::array<std::exception_ptr, 2> errors;
  const std::function<void()>* work[2] = {&first, &second};
  parallel_for(2, 2, [&](std::int64_t i) {
    try {
      (*work[i])();
    } catch (...) {
      errors[std::size_t(i)] = std::current_exception();
    }
  });
  return errors;
}

Json stats_json(const CompareStats& s) {
  Json rules = Json::array();
  for (const RuleOutcome& r : s.rules)
    rules.push(Json::object().set("rule", r.rule).set("triggered", r.triggered).set("gives", to_string(r.level)).set("detail", r.detail));
  Json flip = Json();
  if (s.flip)
    flip = Json::object()
               .set("ppd", s.flip_ppd)
               .set("mean", s.flip->mean)
               .set("weighted_median", s.flip->weighted_median)
               .set("weighted_q1", s.flip->weighted_q1)
               .set("weighted_q3", s.flip->weighted_q3)
               .set("max", s.flip->max);
  return Json::object()
      .set("width", s.width)
      .set("height", s.height)
      .set("channels", s.channels)
      .set("x", double(s.x))
      .set("y", double(s.y))
      .set("windows", s.windows)
      .set("mean_error", s.mean_error)
      .set("rms_error", s.rms_error)
      .set("psnr", std::isinf(s.psnr) ? Json("inf") : Json(s.psnr))
      .set("max_error", s.max_error)
      .set("max_pixel", Json::numbers(std::array{double(s.max_x), double(s.max_y)}))
      .set("max_channel", s.max_c)
      .set("max_values_a", Json::numbers(s.max_a))
      .set("max_values_b", Json::numbers(s.max_b))
      .set("pixels", s.pixels)
      .set("warn_pixels", s.warn_pixels)
      .set("fail_pixels", s.fail_pixels)
      .set("antialiased_pixels", s.antialiased)
      .set("shifted_pixels", s.shifted)
      .set("ignored_pixels", s.ignored)
      .set("nonfinite_pixels", s.nonfinite)
      .set("hard_error", s.hard_error)
      .set("statistics", s.statistics_source)
      .set("rules", rules)
      .set("flip", flip)
      .set("verdict", to_string(s.verdict));
}

}  // namespace kaiten
