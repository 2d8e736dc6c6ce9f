#include "diff_command.h"

#include <CLI/CLI.hpp>
#include <OpenImageIO/parallel.h>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "json.h"
#include "report.h"
#include "rotation_spec.h"

namespace kaiten::cli {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string percent(std::size_t n, std::size_t of) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", of ? 100.0 * double(n) / double(of) : 0.0);
  return buf;
}

Rect parse_rect(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    v.push_back(parse_number(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), "--ignore"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != 4 || v[2] <= 0 || v[3] <= 0 || std::any_of(v.begin(), v.end(), [](double d) { return d != std::floor(d) || std::abs(d) > 1e6; }))
    throw InputError("--ignore '" + text + "': expected X,Y,WIDTH,HEIGHT in whole pixels, with a positive size");
  return {int(v[0]), int(v[1]), int(v[2]), int(v[3])};
}

// Decode both files at once: PNG decoding is one thread's work per file.
std::pair<FloatImage, FloatImage> load_pair(const std::filesystem::path& a, const std::filesystem::path& b) {
  FloatImage images[2];
  std::exception_ptr errors[2];
  const std::filesystem::path* paths[2] = {&a, &b};
  OIIO::parallel_for(0, 2, [&](int i) {
    try {
      images[i] = load_float_image(*paths[i]);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }, OIIO::paropt(0, OIIO::paropt::SplitDir::Y, 1));  // minitems 1, or two items would run in turn
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return {std::move(images[0]), std::move(images[1])};
}

Json stats_json(const CompareStats& s) {
  Json rules = Json::array();
  for (const RuleOutcome& r : s.rules)
    rules.push(Json::object().set("rule", r.rule).set("triggered", r.triggered).set("gives", to_string(r.level)).set("detail", r.detail));
  return Json::object()
      .set("width", s.width)
      .set("height", s.height)
      .set("channels", s.channels)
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
      .set("hard_error", s.hard_error)
      .set("statistics", s.statistics_source)
      .set("rules", rules)
      .set("verdict", to_string(s.verdict));
}

void print_stats(std::ostream& out, const CompareStats& s, const Thresholds& t, const std::vector<std::string>& channels) {
  out << "  Mean error = " << num(s.mean_error) << "\n";
  out << "  RMS error = " << num(s.rms_error) << "\n";
  out << "  Peak SNR = " << (std::isinf(s.psnr) ? std::string("inf") : num(s.psnr)) << "\n";
  out << "  Max error  = " << num(s.max_error);
  if (s.max_error > 0) {
    const std::string ch = s.max_c < int(channels.size()) ? channels[std::size_t(s.max_c)] : std::to_string(s.max_c);
    out << " @ (" << s.max_x << ", " << s.max_y << ", " << ch << ")  values are ";
    for (std::size_t c = 0; c < s.max_a.size(); ++c) out << (c ? ", " : "") << num(s.max_a[c]);
    out << " vs ";
    for (std::size_t c = 0; c < s.max_b.size(); ++c) out << (c ? ", " : "") << num(s.max_b[c]);
  }
  out << "\n";
  out << "  " << s.warn_pixels << " pixels (" << percent(s.warn_pixels, s.pixels) << "%) over " << num(t.warn) << "\n";
  out << "  " << s.fail_pixels << " pixels (" << percent(s.fail_pixels, s.pixels) << "%) over " << num(t.fail) << "\n";
  if (s.antialiased) out << "  " << s.antialiased << " anti-aliased edge pixels excused (--aa)\n";
  if (s.shifted) out << "  " << s.shifted << " pixels matched within the shift radius (--shift)\n";
  if (s.ignored) out << "  " << s.ignored << " pixels ignored (--ignore, --mask)\n";
  for (const RuleOutcome& r : s.rules)
    if (r.triggered) out << "  " << to_string(r.level) << " by " << r.rule << ": " << r.detail << "\n";
}

}  // namespace

CompareOptions CompareFlags::options() const {
  CompareOptions o;
  o.thresholds = thresholds;
  try {
    o.thresholds.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  o.antialias = antialias;
  if (shift < 0 || shift > 16) throw InputError("--shift " + std::to_string(shift) + ": must be 0 to 16 pixels");
  o.shift = shift;
  for (const auto& r : ignore) o.ignore.push_back(parse_rect(r));
  if (!mask.empty()) o.mask = load_float_image(mask);
  return o;
}

void add_compare_flags(CLI::App& cmd, CompareFlags& f) {
  Thresholds& t = f.thresholds;
  cmd.add_option("--fail", t.fail, "Failure threshold on a channel value in [0, 1] (one 8-bit step is 1/255)")->capture_default_str();
  cmd.add_option("--failpercent", t.fail_percent, "Allow this percentage of pixels over --fail")->capture_default_str();
  cmd.add_option("--hardfail", t.hard_fail, "Fail if any counted pixel exceeds this error")->capture_default_str();
  cmd.add_option("--allowfailures", t.allow_failures, "Allow this many pixels to fail by any amount")->capture_default_str();
  cmd.add_option("--failrelative", t.fail_relative, "Also require |a-b| / mean(|a|, |b|) above this to fail")->capture_default_str();
  cmd.add_option("--warn", t.warn, "Warning threshold")->capture_default_str();
  cmd.add_option("--warnpercent", t.warn_percent, "Allow this percentage of pixels over --warn")->capture_default_str();
  cmd.add_option("--hardwarn", t.hard_warn, "Warn if any counted pixel exceeds this error")->capture_default_str();
  cmd.add_option("--warnrelative", t.warn_relative, "Also require the relative error above this to warn")->capture_default_str();
  cmd.add_flag("--aa", f.antialias, "Excuse anti-aliased edge pixels (pixelmatch's detector); they are counted apart");
  cmd.add_option("--shift", f.shift, "A pixel matches if the other image has a matching pixel within this radius");
  cmd.add_option("--ignore", f.ignore, "Leave out the rectangle X,Y,W,H (repeatable)");
  cmd.add_option("--mask", f.mask, "Leave out pixels where this image's first channel is >= 0.5");
  cmd.add_option("--threads", f.threads, "Threads; 0 = one per core")->check(CLI::Range(0, 256));
}

void accept_idiff_spelling(std::vector<std::string>& args) {
  if (args.size() < 2 || (args[1] != "diff" && args[1] != "verify")) return;
  static const char* kLong[] = {"fail", "failpercent", "hardfail", "allowfailures", "failrelative", "warn", "warnpercent",
                                "hardwarn", "warnrelative", "abs", "scale", "od"};
  for (std::size_t i = 2; i < args.size(); ++i)
    for (const char* name : kLong)
      if (args[i] == std::string("-") + name) args[i] = std::string("--") + name;
}

void add_diff_command(CLI::App& app, int& exit_code) {
  struct State {
    std::string a, b, out, heat;
    bool absolute = false, json = false, only_if_different = false;
    float scale = 1;
    CompareFlags flags;
  };
  auto st = std::make_shared<State>();
  auto* diff = app.add_subcommand("diff", "Compare two images as idiff does, with every rule evaluated");
  diff->add_option("a", st->a, "The reference image")->required();
  diff->add_option("b", st->b, "The image to check")->required();
  add_compare_flags(*diff, st->flags);
  diff->add_option("-o", st->out, "Write the difference image a - b (any format OpenImageIO writes)");
  diff->add_flag("--abs", st->absolute, "The difference image holds |a - b|");
  diff->add_option("--scale", st->scale, "Scale the difference image");
  diff->add_flag("--od", st->only_if_different, "Write the difference image only if the images differ");
  diff->add_option("--heatmap", st->heat, "Write a heat map of the differences over a faded copy of a (PNG)");
  diff->add_flag("--json", st->json, "Print the statistics as JSON");
  diff->footer(
      "Exit codes: 0 pass, 1 warning, 2 failure, 3 sizes or channel counts differ, 4 a file cannot be read.\n"
      "idiff's one-dash spellings (-fail 0.01) are accepted too.");
  diff->callback([st, &exit_code] {
    CompareOptions options;
    FloatImage a, b;
    try {
      options = st->flags.options();  // reads the mask, if any
      std::tie(a, b) = load_pair(st->a, st->b);
    } catch (const ImageError& e) {
      std::cerr << "kaiten diff: " << e.what() << "\n";
      exit_code = kUnreadable;
      return;
    }
    if (!st->json) std::cout << "Comparing \"" << st->a << "\" and \"" << st->b << "\"\n";
    CompareStats s;
    try {
      s = compare_images(a, b, options, st->flags.threads);
    } catch (const SizeMismatch& e) {
      if (st->json) std::cout << Json::object().set("verdict", "SIZE MISMATCH").set("error", e.what()).dump() << "\n";
      else std::cout << "  " << e.what() << "\n";
      exit_code = kSizeMismatch;
      return;
    }
    try {
      if (!st->out.empty() && (s.max_error > 0 || !st->only_if_different))
        write_float_image(st->out, difference_image(a, b, st->absolute, st->scale));
      if (!st->heat.empty()) write_png(st->heat, heatmap(a, b, options));
    } catch (const ImageError& e) {  // a file problem, not a verdict: exit 4 (1 would read as a warning)
      std::cerr << "kaiten diff: " << e.what() << "\n";
      exit_code = kUnreadable;
      return;
    }
    if (st->json) {
      std::cout << stats_json(s).set("a", st->a).set("b", st->b).dump() << "\n";
    } else {
      print_stats(std::cout, s, options.thresholds, a.channel_names);
      std::cout << to_string(s.verdict) << "\n";
    }
    exit_code = int(s.verdict);
  });
}

namespace {

struct Input {
  std::string rel;  // relative path: the key into the golden folder
  std::filesystem::path path;
};

bool is_image(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".png" || ext == ".exr" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg";
}

std::vector<Input> collect(const std::vector<std::string>& args, bool& any_folder) {
  std::vector<Input> inputs;
  for (const std::string& arg : args) {
    const std::filesystem::path p(arg);
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      any_folder = true;
      std::vector<Input> found;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p, ec))
        if (e.is_regular_file() && is_image(e.path()))
          found.push_back({std::filesystem::relative(e.path(), p).generic_string(), e.path()});
      std::sort(found.begin(), found.end(), [](const Input& a, const Input& b) { return a.rel < b.rel; });
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      inputs.push_back({p.filename().generic_string(), p});
    } else {
      throw InputError("verify: '" + arg + "' is neither an image nor a folder");
    }
  }
  return inputs;
}

Image read_or_empty(const std::filesystem::path& p) {
  try {
    return read_image(p);
  } catch (const ImageError&) {
    return {};
  }
}

void copy_into_place(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::create_directories(to.parent_path(), ec);
  if (ec) throw ImageError(to.parent_path().string() + ": cannot create the folder: " + ec.message());
  write_atomically(to, [&](const std::filesystem::path& tmp) {
    std::filesystem::copy_file(from, tmp, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) throw ImageError(to.string() + ": cannot write: " + ec.message());
  });
}

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code) {
  struct State {
    std::string golden, report;
    std::vector<std::string> inputs;
    bool update = false, json = false;
    CompareFlags flags;
  };
  auto st = std::make_shared<State>();
  auto* verify = app.add_subcommand("verify", "Compare rendered images with golden images, matched by relative path");
  verify->add_option("--golden", st->golden, "The folder of golden images")->required();
  verify->add_option("images", st->inputs, "Rendered images, or folders of them")->required();
  verify->add_flag("--update", st->update, "Write the goldens that are new or failing, and say which");
  verify->add_option("--report", st->report, "Write an HTML report: a .html file, or a folder for index.html");
  verify->add_flag("--json", st->json, "Print one JSON object with every case");
  add_compare_flags(*verify, st->flags);
  verify->footer("Exit code: 0 when every image passes (warnings included), 2 when any fails, is new or is missing.");
  verify->callback([st, &exit_code] {
    const CompareOptions options = st->flags.options();
    std::error_code ec;
    if (!std::filesystem::is_directory(st->golden, ec) && !st->update)
      throw InputError("verify: the golden folder '" + st->golden + "' does not exist (use --update to create it)");
    bool any_folder = false;
    const std::vector<Input> inputs = collect(st->inputs, any_folder);
    std::vector<ReportCase> cases;
    std::map<std::string, int> counts;
    Json json_cases = Json::array();
    const bool want_images = !st->report.empty();
    for (const Input& in : inputs) {
      ReportCase c;
      c.name = in.rel;
      const std::filesystem::path golden = std::filesystem::path(st->golden) / in.rel;
      if (!std::filesystem::exists(golden, ec)) {
        c.status = "new";
        c.message = "no golden image at " + golden.string();
        if (st->update) {
          copy_into_place(in.path, golden);
          c.message = "written as a new golden: " + golden.string();
        }
      } else {
        try {
          const auto [expected, actual] = load_pair(golden, in.path);
          try {
            c.stats = compare_images(expected, actual, options, st->flags.threads);
            c.status = c.stats->verdict == Verdict::Pass ? "pass" : (c.stats->verdict == Verdict::Warn ? "warn" : "fail");
            c.message = std::string(to_string(c.stats->verdict)) + ": " + std::to_string(c.stats->fail_pixels) +
                        " pixels over the fail threshold, max error " + num(c.stats->max_error) + " (" +
                        num(c.stats->max_error * 255) + " steps)";
            if (want_images && c.stats->max_error > 0) c.heat = heatmap(expected, actual, options);
          } catch (const SizeMismatch& e) {
            c.status = "fail";
            c.message = e.what();
          }
        } catch (const ImageError& e) {
          c.status = "error";
          c.message = e.what();
        }
        if (st->update && (c.status == "fail" || c.status == "error")) {
          copy_into_place(in.path, golden);
          c.status = "updated";
          c.message = "golden rewritten (it was: " + c.message + ")";
        }
      }
      if (want_images) c.expected = read_or_empty(golden), c.actual = read_or_empty(in.path);
      counts[c.status]++;
      if (!st->json) std::cout << c.status << "  " << c.name << "  " << c.message << "\n";
      Json jc = Json::object().set("image", c.name).set("status", c.status).set("message", c.message);
      if (c.stats) jc.set("statistics", stats_json(*c.stats));
      json_cases.push(jc);
      cases.push_back(std::move(c));
    }
    // With folders to compare, a golden no render produced is missing work.
    if (any_folder && std::filesystem::is_directory(st->golden, ec)) {
      std::vector<std::string> seen;
      for (const Input& in : inputs) seen.push_back(in.rel);
      std::sort(seen.begin(), seen.end());
      for (const auto& e : std::filesystem::recursive_directory_iterator(st->golden, ec)) {
        if (!e.is_regular_file() || !is_image(e.path())) continue;
        const std::string rel = std::filesystem::relative(e.path(), st->golden).generic_string();
        if (std::binary_search(seen.begin(), seen.end(), rel)) continue;
        ReportCase c{rel, "missing", "a golden image with no rendered image to compare", std::nullopt, {}, {}, {}};
        if (want_images) c.expected = read_or_empty(e.path());
        counts[c.status]++;
        if (!st->json) std::cout << c.status << "  " << c.name << "  " << c.message << "\n";
        json_cases.push(Json::object().set("image", c.name).set("status", c.status).set("message", c.message));
        cases.push_back(std::move(c));
      }
    }
    const int failed = counts["fail"] + counts["error"] + counts["missing"] + (st->update ? 0 : counts["new"]);
    if (!st->report.empty()) {
      const auto file = write_report(st->report, cases, options, "kaiten verify: " + st->golden);
      if (!st->json) std::cout << "report: " << file.string() << "\n";
    }
    const std::string summary = "verify: " + std::to_string(counts["pass"] + counts["warn"]) + " passed (" +
                                std::to_string(counts["warn"]) + " with warnings), " + std::to_string(failed) + " failed, " +
                                std::to_string(counts["new"]) + " new, " + std::to_string(counts["updated"]) + " updated";
    if (st->json) {
      std::cout << Json::object().set("golden", st->golden).set("cases", json_cases).set("summary", summary).set("failed", failed).dump()
                << "\n";
    } else {
      std::cout << summary << "\n";
    }
    exit_code = failed > 0 ? kFail : kPass;
  });
}

}  // namespace kaiten::cli
