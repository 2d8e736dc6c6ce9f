// The threshold and tolerance flags diff and verify share: declared on a command, then
// checked and turned into CompareOptions, each bad value refused naming its flag.
#include "compare_flags.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "arguments.h"
#include "print.h"
#include "diff_command.h"
#include "renderer/io/errors.h"

namespace kaiten::cli {

namespace {

Rect parse_rect(const std::string& text) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 4) throw InputError("--ignore '" + text + "': expected X,Y,WIDTH,HEIGHT in whole pixels");
  const char* names[4] = {"--ignore X", "--ignore Y", "--ignore WIDTH", "--ignore HEIGHT"};
  int v[4];
  for (int i = 0; i < 4; ++i) v[i] = int(parse_count(parts[std::size_t(i)], names[i], i < 2 ? 0 : 1, 1 << 20));
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace

CompareOptions CompareFlags::options(Outputs& outputs) const {
  CompareOptions o;
  o.thresholds = thresholds;
  try {
    o.thresholds.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  o.antialias = antialias;
  o.shift = shift;
  o.ignore_windows = ignore_windows;
  o.max_pixels = max_pixels;
  o.metric = metric == "flip" ? Metric::Flip : Metric::Pixels;
  o.flip = flip;
  const std::pair<const char*, double> flip_limits[] = {{"--flip-mean", flip.mean}, {"--flip-median", flip.median}, {"--flip-max", flip.max}};
  for (const auto& [name, v] : flip_limits)
    if (!(v >= 0 && v <= 1) && v != std::numeric_limits<double>::infinity())
      throw InputError(std::string(name) + " " + short_number(v) + ": a FLIP error from 0 to 1");
  if (o.metric == Metric::Pixels && (ppd || !viewing.empty() || flip.any()))
    throw InputError(std::string(ppd || !viewing.empty() ? "--ppd and --viewing" : "--flip-mean, --flip-median and --flip-max") +
                     " belong to the FLIP metric: give --metric flip too");
  if (o.metric == Metric::Flip && (antialias || shift > 0 || !ignore.empty() || !mask.empty()))
    throw InputError("--metric flip judges every pixel as seen: --aa, --shift, --ignore and --mask belong to the pixel metric");
  if (o.metric == Metric::Flip && !pixel_flag.empty())
    throw InputError(pixel_flag + " is a threshold of the pixel metric; --metric flip judges by --flip-mean, --flip-median and --flip-max");
  if (ppd && !viewing.empty()) throw InputError("--ppd and --viewing both give the viewing distance: give one");
  if (ppd) {
    if (!(*ppd >= 1 && *ppd <= 10000)) throw InputError("--ppd " + short_number(*ppd) + ": pixels per degree from 1 to 10000");
    o.ppd = *ppd;
  }
  if (!viewing.empty()) {
    double v[3];
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t comma = viewing.find(',', start);
      if ((i < 2) != (comma != std::string::npos))
        throw InputError("--viewing '" + viewing + "': give DISTANCE,WIDTH,PIXELS: metres to the display, its width in metres, its pixels across");
      const std::string part = viewing.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      v[i] = std::strtod(part.c_str(), &end);
      const bool decimal = !part.empty() && part.find_first_not_of("0123456789.eE+-") == std::string::npos;
      if (!decimal || *end != '\0' || !(v[i] > 0) || !std::isfinite(v[i]))
        throw InputError("--viewing '" + viewing + "': '" + part + "' is not a positive number (DISTANCE,WIDTH,PIXELS)");
      if (i == 2 && v[i] != std::floor(v[i]))
        throw InputError("--viewing '" + viewing + "': " + part + " pixels across: a whole number");
      start = comma + 1;
    }
    o.ppd = pixels_per_degree(v[0], v[1], v[2]);
    if (o.ppd < 1 || o.ppd > 10000) throw InputError("--viewing '" + viewing + "' gives " + short_number(o.ppd) + " pixels per degree: from 1 to 10000");
  }
  for (const auto& r : ignore) o.ignore.push_back(parse_rect(r));
  if (!mask.empty()) {
    outputs.add_input(mask);
    try {
      o.mask = read_float_image(mask, limits());
    } catch (const FileError& e) {
      throw CommandError(kUnreadable, std::string("--mask ") + e.what());
    }
  }
  return o;
}

ImageLimits CompareFlags::limits() const { return {max_pixels}; }

void add_compare_flags(CLI::App& cmd, CompareFlags& f) {
  Thresholds& t = f.thresholds;
  const auto real = finite_number();
  // Each pixel-metric threshold records that it was given: --metric flip refuses them.
  const auto pixel = [&f](CLI::Option* o) {
    const std::string name = o->get_name();
    o->each([&f, name](const std::string&) {
      if (f.pixel_flag.empty()) f.pixel_flag = name;
    });
  };
  pixel(cmd.add_option("--fail", t.fail, "Failure threshold on a channel value in [0, 1] (one 8-bit step is 1/255)")->check(real)->capture_default_str());
  pixel(cmd.add_option("--failpercent", t.fail_percent, "Allow this percentage of pixels over --fail")->check(real)->capture_default_str());
  pixel(cmd.add_option("--hardfail", t.hard_fail, "Fail if any counted pixel exceeds this error")->check(number_or_infinity())->capture_default_str());
  pixel(cmd.add_option("--allowfailures", t.allow_failures, "Allow this many pixels to fail by any amount")
      ->check(whole_number(0, kMaxPixelLimit))->capture_default_str());
  pixel(cmd.add_option("--failrelative", t.fail_relative, "Also require |a-b| / mean(|a|, |b|) above this to fail")->check(real)->capture_default_str());
  pixel(cmd.add_option("--warn", t.warn, "Warning threshold")->check(real)->capture_default_str());
  pixel(cmd.add_option("--warnpercent", t.warn_percent, "Allow this percentage of pixels over --warn")->check(real)->capture_default_str());
  pixel(cmd.add_option("--hardwarn", t.hard_warn, "Warn if any counted pixel exceeds this error")->check(number_or_infinity())->capture_default_str());
  pixel(cmd.add_option("--warnrelative", t.warn_relative, "Also require the relative error above this to warn")->check(real)->capture_default_str());
  cmd.add_flag("--aa", f.antialias, "Excuse anti-aliased edge pixels (pixelmatch's detector); they are counted apart");
  cmd.add_option("--shift", f.shift, "A pixel matches if the other image has a matching pixel within this radius (0 to 16)")
      ->check(whole_number(0, 16));
  cmd.add_option("--ignore", f.ignore, "Leave out the rectangle X,Y,W,H (repeatable)");
  cmd.add_option("--mask", f.mask, "Leave out pixels where this image's first channel is >= 0.5");
  cmd.add_flag("--ignore-windows", f.ignore_windows,
               "Compare the pixels from each data window's corner: where the data windows lie and the display windows "
               "(OpenEXR) are not judged (by default a difference in either fails, and pixels are compared on the data windows' "
               "union, 0 outside each, as idiff does)");
  cmd.add_option("--metric", f.metric,
                 "pixels (the thresholds above, idiff's rules) or flip: NVIDIA's perceptual FLIP error, judged by --flip-mean, "
                 "--flip-median, --flip-max (none given: mean at most 0.01, weighted median at most 0.3); the heat map is FLIP's error map")
      ->check(CLI::IsMember({"pixels", "flip"}))
      ->capture_default_str();
  cmd.add_option("--ppd", f.ppd, "With --metric flip: pixels per degree of visual angle (default 67.02: 0.7 m from a 0.7 m wide 4K display)")
      ->check(real);
  cmd.add_option("--viewing", f.viewing, "With --metric flip: DISTANCE,WIDTH,PIXELS (metres, metres, pixels across) instead of --ppd");
  cmd.add_option("--flip-mean", f.flip.mean, "With --metric flip: fail when the mean FLIP error is over this (0 to 1)")->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--flip-median", f.flip.median, "With --metric flip: fail when the weighted median FLIP error is over this")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--flip-max", f.flip.max, "With --metric flip: fail when the largest FLIP error is over this")->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--threads", f.threads, "Threads; 0 = one per core")->check(whole_number(0, 256));
  cmd.add_option("--max-pixels", f.max_pixels, "Refuse images declaring more pixels than this")
      ->check(whole_number(1, kMaxPixelLimit))->capture_default_str();
}

void accept_idiff_spelling(std::vector<std::string>& args) {
  if (args.size() < 2 || (args[1] != "diff" && args[1] != "verify")) return;
  static const char* kLong[] = {"fail", "failpercent", "hardfail", "allowfailures", "failrelative", "warn", "warnpercent",
                                "hardwarn", "warnrelative", "abs", "scale", "od"};
  for (std::size_t i = 2; i < args.size(); ++i)
    for (const char* name : kLong)
      if (args[i] == std::string("-") + name) args[i] = std::string("--") + name;
}

}  // namespace kaiten::cli
