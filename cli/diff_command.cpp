#include "diff_command.h"

#include <CLI/CLI.hpp>
#include <OpenImageIO/parallel.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <array>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <set>

#include "arguments.h"
#include "renderer/io/json.h"
#include "report.h"
#include "scenes/frame.h"
#include "scenes/load.h"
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

// Run both at once (decoding a PNG is one thread's work); each side's exception is kept.
std::array<std::exception_ptr, 2> run_both(const std::function<void()>& first, const std::function<void()>& second) {
  std::array<std::exception_ptr, 2> errors;
  const std::function<void()>* work[2] = {&first, &second};
  OIIO::parallel_for(0, 2, [&](int i) {
    try {
      (*work[i])();
    } catch (...) {
      errors[std::size_t(i)] = std::current_exception();
    }
  }, OIIO::paropt(0, OIIO::paropt::SplitDir::Y, 1));  // minitems 1, or two items would run in turn
  return errors;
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
      .set("nonfinite_pixels", s.nonfinite)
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
  if (s.nonfinite) out << "  " << s.nonfinite << " pixels hold NaN or infinity where the other image does not\n";
  for (const RuleOutcome& r : s.rules)
    if (r.triggered) out << "  " << to_string(r.level) << " by " << r.rule << ": " << r.detail << "\n";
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
  cmd.add_option("--fail", t.fail, "Failure threshold on a channel value in [0, 1] (one 8-bit step is 1/255)")->check(real)->capture_default_str();
  cmd.add_option("--failpercent", t.fail_percent, "Allow this percentage of pixels over --fail")->check(real)->capture_default_str();
  cmd.add_option("--hardfail", t.hard_fail, "Fail if any counted pixel exceeds this error")->check(number_or_infinity())->capture_default_str();
  cmd.add_option("--allowfailures", t.allow_failures, "Allow this many pixels to fail by any amount")
      ->check(whole_number(0, kMaxPixelLimit))->capture_default_str();
  cmd.add_option("--failrelative", t.fail_relative, "Also require |a-b| / mean(|a|, |b|) above this to fail")->check(real)->capture_default_str();
  cmd.add_option("--warn", t.warn, "Warning threshold")->check(real)->capture_default_str();
  cmd.add_option("--warnpercent", t.warn_percent, "Allow this percentage of pixels over --warn")->check(real)->capture_default_str();
  cmd.add_option("--hardwarn", t.hard_warn, "Warn if any counted pixel exceeds this error")->check(number_or_infinity())->capture_default_str();
  cmd.add_option("--warnrelative", t.warn_relative, "Also require the relative error above this to warn")->check(real)->capture_default_str();
  cmd.add_flag("--aa", f.antialias, "Excuse anti-aliased edge pixels (pixelmatch's detector); they are counted apart");
  cmd.add_option("--shift", f.shift, "A pixel matches if the other image has a matching pixel within this radius (0 to 16)")
      ->check(whole_number(0, 16));
  cmd.add_option("--ignore", f.ignore, "Leave out the rectangle X,Y,W,H (repeatable)");
  cmd.add_option("--mask", f.mask, "Leave out pixels where this image's first channel is >= 0.5");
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
  diff->add_option("-o", st->out, "Write the difference image a - b (.png, .exr, .tif, .ppm, ...: the name says the format)");
  diff->add_flag("--abs", st->absolute, "The difference image holds |a - b|");
  diff->add_option("--scale", st->scale, "Scale the difference image")->check(finite_number());
  diff->add_flag("--od", st->only_if_different, "Write the difference image only if the images differ");
  diff->add_option("--heatmap", st->heat, "Write a heat map of the differences over a faded copy of a (.png)");
  diff->add_flag("--json", st->json, "Print the statistics as JSON (errors too)");
  diff->footer(
      "Exit codes: 0 pass, 1 warning, 2 failure, 3 sizes or channel counts differ, 4 a file cannot be read\n"
      "or an output cannot be written. NaN or infinity in either image fails unless both hold the same value.\n"
      "idiff's one-dash spellings (-fail 0.01) are accepted too.");
  diff->callback([st, &exit_code] {
    // Every output is checked before any work: never an input, never a device, never twice.
    Outputs outputs;
    outputs.add_input(st->a), outputs.add_input(st->b);
    try {
      if (!st->out.empty()) outputs.plan(st->out), require_image_name(st->out);
      if (!st->heat.empty()) outputs.plan(st->heat), require_png_name(st->heat);
    } catch (const FileError& e) {
      throw CommandError(kUnreadable, e.what());
    }
    const CompareOptions options = st->flags.options(outputs);  // reads the mask, if any
    FloatImage a, b;
    const ImageLimits limits = st->flags.limits();
    const auto errors = run_both([&] { a = read_float_image(st->a, limits); }, [&] { b = read_float_image(st->b, limits); });
    for (const auto& e : errors) {
      try {
        if (e) std::rethrow_exception(e);
      } catch (const FileError& error) {
        throw CommandError(kUnreadable, error.what());
      }
    }
    if (!st->json) std::cout << "Comparing \"" << st->a << "\" and \"" << st->b << "\"\n";
    CompareStats s;
    try {
      s = compare_images(a, b, options, st->flags.threads);
    } catch (const SizeMismatch& e) {
      if (st->json) std::cout << Json::object().set("verdict", "SIZE MISMATCH").set("error", e.what()).set("exit_code", int(kSizeMismatch)).dump() << "\n";
      else std::cout << "  " << e.what() << "\n";
      exit_code = kSizeMismatch;
      return;
    }
    try {
      if (!st->out.empty() && (s.max_error > 0 || s.nonfinite > 0 || !st->only_if_different))
        outputs.write(st->out, encode_image(difference_image(a, b, st->absolute, st->scale), st->out));
      if (!st->heat.empty()) write_png(outputs, st->heat, heatmap(a, b, options));
    } catch (const FileError& e) {  // a file problem, not a verdict: exit 4 (1 would read as a warning)
      throw CommandError(kUnreadable, e.what());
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

namespace fs = std::filesystem;

struct Input {
  std::string rel;  // relative path: the key into the golden folder
  fs::path path;    // a rendered file; empty for a frame rendered in memory (verify --scenes)
  std::function<FileBytes()> render;  // --scenes: the frame, encoded as the PNG a golden would hold
};

// verify --scenes: every scene file in a folder, and for each the frames its goldens name
// (GOLDEN/<scene>/<scene>_NNNN.png); a scene with no goldens yet stands for its first,
// middle and last frames. Frames are rendered in memory when the case is judged.
std::vector<Input> scene_inputs(const fs::path& folder, const fs::path& golden_root, int threads, const std::string& lang) {
  const bool one = path_kind(folder) == PathKind::RegularFile && folder.extension() == ".toml";  // one scene file
  if (path_kind(folder) != PathKind::Folder && !one)
    throw InputError("verify: --scenes " + folder.string() + " is " + describe_path(folder) + ", not a folder of scene files (or one .toml)");
  const std::vector<fs::path> files = one ? std::vector<fs::path>{folder} : scenes::scene_files(folder);
  std::error_code ec;
  if (files.empty()) throw InputError("verify: --scenes " + folder.string() + " holds no .toml scene files");
  std::vector<Input> inputs;
  for (const fs::path& file : files) {
    auto scene = std::make_shared<scenes::Scene>(scenes::load_scene(file, {}, lang));
    const auto renderer = std::make_shared<std::unique_ptr<scenes::FrameRenderer>>();
    std::set<int> frames;
    const fs::path dir = golden_root / scene->name;
    if (path_kind(dir) == PathKind::Folder)
      for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string(), prefix = scene->name + "_";
        if (n.rfind(prefix, 0) != 0 || e.path().extension() != ".png") continue;
        const std::string digits = n.substr(prefix.size(), n.size() - prefix.size() - 4);
        if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
        const long f = std::stol(digits);
        if (f >= scene->frames)
          throw CommandError(1, "verify: the golden " + e.path().string() + " names frame " + digits + ", but " + file.string() + " has " +
                                    std::to_string(scene->frames) + " frames");
        frames.insert(int(f));
      }
    if (frames.empty()) frames = {0, (scene->frames - 1) / 2, scene->frames - 1};
    for (int f : frames) {
      char name[32];
      std::snprintf(name, sizeof name, "_%04d.png", f);
      inputs.push_back({scene->name + "/" + scene->name + name, {}, [scene, renderer, f, threads] {
                          if (!*renderer) *renderer = std::make_unique<scenes::FrameRenderer>(*scene, threads);
                          FileBytes b;
                          b.path = scene->name + "/frame " + std::to_string(f);
                          b.bytes = encode_png((*renderer)->render(f), {.compression = 9});
                          return b;
                        }});
    }
  }
  return inputs;
}

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* e : {".png", ".exr", ".tif", ".tiff", ".jpg", ".jpeg", ".pfm", ".ppm", ".pgm", ".bmp", ".tga", ".hdr", ".webp", ".dpx"})
    if (ext == e) return true;
  return false;
}

// The images under a folder, keyed by their path relative to it, taken lexically: a link
// is never resolved into a key, so no key can climb out of the golden folder. Links to
// folders are not followed.
std::vector<Input> images_under(const fs::path& folder) {
  std::vector<Input> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file() && is_image(it->path())) found.push_back({it->path().lexically_relative(folder).generic_string(), it->path(), {}});
  if (ec) throw CommandError(kUnreadable, folder.string() + ": cannot list the folder: " + ec.message());
  std::sort(found.begin(), found.end(), [](const Input& a, const Input& b) { return a.rel < b.rel; });
  return found;
}

std::vector<Input> collect(const std::vector<std::string>& args, bool& any_folder) {
  std::vector<Input> inputs;
  for (const std::string& arg : args) {
    const fs::path p(arg);
    const PathKind kind = path_kind(p);
    if (kind == PathKind::Folder) {
      any_folder = true;
      const auto found = images_under(p);
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else if (kind == PathKind::RegularFile) {
      inputs.push_back({p.filename().generic_string(), p, {}});
    } else {
      throw InputError("verify: '" + arg + "' is " + describe_path(p) + ", not an image or a folder of images");
    }
  }
  // Two renders for one golden: which one is right is not kaiten's guess.
  std::vector<const Input*> by_key;
  for (const Input& in : inputs) by_key.push_back(&in);
  std::stable_sort(by_key.begin(), by_key.end(), [](const Input* a, const Input* b) { return a->rel < b->rel; });
  for (std::size_t i = 1; i < by_key.size(); ++i)
    if (by_key[i]->rel == by_key[i - 1]->rel)
      throw InputError("verify: " + by_key[i - 1]->path.string() + " and " + by_key[i]->path.string() +
                       " both stand for the golden " + by_key[i]->rel);
  return inputs;
}

Image read_or_empty(const fs::path& p) {
  try {
    return read_image(p);
  } catch (const FileError&) {
    return {};
  }
}

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code) {
  struct State {
    std::string golden, report, junit, scenes, lang = "en", tolerance = "exact";
    std::vector<std::string> inputs;
    bool update = false, json = false;
    CompareFlags flags;
  };
  auto st = std::make_shared<State>();
  auto* verify = app.add_subcommand("verify", "Compare rendered images with golden images, matched by relative path");
  verify->add_option("--golden", st->golden, "The folder of golden images")->required();
  verify->add_option("images", st->inputs, "Rendered images, or folders of them");
  verify->add_option("--tolerance", st->tolerance,
                     "exact (not one 8-bit step), portable (one step on 0.1% of the pixels, none past 1.5), or auto: exact when the "
                     "goldens' FINGERPRINT matches this build, else portable; the threshold flags given override it")
      ->check(CLI::IsMember({"exact", "portable", "auto"}))
      ->capture_default_str();
  verify->add_option("--junit", st->junit, "Also write a JUnit XML report (GitLab, Jenkins, GitHub Actions): one test case per image");
  verify->add_option("--scenes", st->scenes, "Instead of images: a folder of scene files (or one), rendered frame by frame as the goldens name them");
  verify->add_option("--lang", st->lang, "With --scenes: the language of the scenes' texts (en, ja)")->capture_default_str();
  verify->add_flag("--update", st->update, "Write the goldens that are new or failing, from renders that decode, and say which");
  verify->add_option("--report", st->report, "Write an HTML report: a .html file, or a folder for index.html");
  verify->add_flag("--json", st->json, "Print one JSON object with every case (errors too)");
  add_compare_flags(*verify, st->flags);
  verify->footer(
      "Exit code: 0 when every image passes (warnings included); 2 when any fails, is new, is missing or\n"
      "cannot be read, or when nothing was compared; 1 or 4 when a file cannot be read or written; 64 for a\n"
      "bad command line. --update writes a golden only from a render that decoded, only inside the golden\n"
      "folder, once; a render that cannot be read never replaces a golden. KAITEN_UPDATE_GOLDENS=1 in the\n"
      "environment is --update; with CI set (true, 1, yes: anything but 0, false, no) both are refused.");
  verify->callback([st, verify, &exit_code] {
    const auto started = std::chrono::steady_clock::now();
    if (!st->junit.empty()) {  // checked before any folder is made, so a refusal leaves nothing
      const fs::path j(st->junit);
      if (j.extension() != ".xml") throw InputError("verify: --junit " + st->junit + ": give the name of a .xml file for the JUnit report");
      const fs::path parent = j.parent_path().empty() ? fs::path(".") : j.parent_path();
      if (path_kind(parent) != PathKind::Folder)
        throw InputError("verify: --junit " + st->junit + ": its folder " + parent.string() + " is " + describe_path(parent) + ", not a folder");
      if (path_kind(j) == PathKind::Folder) throw InputError("verify: --junit " + st->junit + ": is a folder; give the name of the .xml file to write");
      if (!st->report.empty() && fs::path(st->report).lexically_normal() == j.lexically_normal())
        throw InputError("verify: --junit and --report name one file, " + st->junit);
    }
    // The update workflow people know: KAITEN_UPDATE_GOLDENS=1 (as BLENDER_TEST_UPDATE) is
    // --update, for a whole ctest run; in CI (CI=true, as GitHub, GitLab and Jenkins set it)
    // goldens are never written, whichever asked.
    // A yes or no in the environment, however it is spelled; "" is unset.
    const auto word = [](const char* v) {
      std::string w = v ? v : "";
      w.erase(0, w.find_first_not_of(" \t"));
      w.erase(w.find_last_not_of(" \t") + 1);
      std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      return w;
    };
    const std::string env_update = word(std::getenv("KAITEN_UPDATE_GOLDENS"));
    const bool env_asks = env_update == "1" || env_update == "true" || env_update == "yes" || env_update == "on";
    if (!env_asks && !env_update.empty() && env_update != "0" && env_update != "false" && env_update != "no" && env_update != "off")
      throw InputError("verify: KAITEN_UPDATE_GOLDENS=" + std::string(std::getenv("KAITEN_UPDATE_GOLDENS")) +
                       ": give 1 to write the goldens that are new or failing (or 0, or unset it)");
    if (env_asks) st->update = true;
    // Any CI value but a no is CI: GitHub and GitLab set true, AppVeyor True, some 1 or yes.
    const std::string ci = word(std::getenv("CI"));
    if (st->update && !ci.empty() && ci != "0" && ci != "false" && ci != "no" && ci != "off")
      throw InputError(std::string("verify: ") + (env_asks ? "KAITEN_UPDATE_GOLDENS=1" : "--update") + " with CI=" +
                       std::getenv("CI") + ": goldens are never written in CI; update them where you can look at them, and commit them");
    const fs::path golden_root(st->golden);
    const PathKind golden_kind = path_kind(golden_root);
    if (golden_kind == PathKind::Missing && st->update) {
      std::error_code ec;
      fs::create_directories(golden_root, ec);
      if (ec) throw CommandError(kUnreadable, "verify: cannot create the golden folder '" + st->golden + "': " + ec.message());
    } else if (golden_kind == PathKind::Missing) {
      throw InputError("verify: the golden folder '" + st->golden + "' does not exist (use --update to create it)");
    } else if (golden_kind != PathKind::Folder) {
      throw InputError("verify: the golden folder '" + st->golden + "' is " + describe_path(golden_root) + ", not a folder");
    }
    if (st->inputs.empty() == st->scenes.empty()) throw InputError("verify: give rendered images (or folders), or --scenes FOLDER: one of them");
    bool any_folder = false;
    std::vector<Input> inputs;
    try {
      inputs = st->scenes.empty() ? collect(st->inputs, any_folder) : scene_inputs(st->scenes, golden_root, st->flags.threads, st->lang);
    } catch (const scenes::SceneError& e) {
      throw CommandError(1, e.what());
    }
    any_folder = any_folder || !st->scenes.empty();  // a golden no scene frame stands for is missing work
    Outputs outputs;
    for (const Input& in : inputs)
      if (!in.path.empty()) outputs.add_input(in.path);
    const bool one_scene = !st->scenes.empty() && path_kind(st->scenes) == PathKind::RegularFile;
    if (one_scene) outputs.add_input(st->scenes);
    else if (!st->scenes.empty())
      for (const auto& e : fs::recursive_directory_iterator(st->scenes)) outputs.add_input(e.path());  // scenes, includes, OBJs
    // The tolerance: a preset for the thresholds the command line did not set.
    std::string tolerance = st->tolerance;
    fs::path fingerprint_file;  // the goldens' FINGERPRINT: in the golden folder or above it
    for (fs::path d = fs::absolute(golden_root); !d.empty(); d = d.parent_path()) {
      if (path_kind(d / "FINGERPRINT") == PathKind::RegularFile) {
        fingerprint_file = d / "FINGERPRINT";
        break;
      }
      if (d == d.parent_path()) break;
    }
    if (tolerance == "auto") {
      std::string recorded;
      if (!fingerprint_file.empty()) {
        const FileBytes b = read_file(fingerprint_file, "FINGERPRINT file", 4096);
        for (std::uint8_t c : b.bytes)
          if (c != '\r') recorded += char(c);  // CRLF line ends, or none at the end, are the same record
        if (!recorded.empty() && recorded.back() != '\n') recorded += '\n';
      }
      tolerance = recorded == build_fingerprint() ? "exact" : "portable";
      if (!st->json)
        std::cout << "tolerance: " << tolerance << " ("
                  << (fingerprint_file.empty() ? "the goldens have no FINGERPRINT"
                      : tolerance == "exact"   ? fingerprint_file.string() + " matches this build"
                                               : fingerprint_file.string() + " is another build's")
                  << ")\n";
    }
    if (tolerance == "portable") {
      const auto unset = [&](const char* name) { return verify->get_option(name)->count() == 0; };
      Thresholds& t = st->flags.thresholds;
      if (unset("--fail")) t.fail = 0.002;
      if (unset("--failpercent")) t.fail_percent = 0.1;
      if (unset("--hardfail")) t.hard_fail = 0.006;
      if (unset("--warn")) t.warn = 0.002;
    }
    // A first update of goldens no FINGERPRINT covers records this build's, for --tolerance auto.
    // Only for a golden folder this run fills from empty: goldens already there were made by
    // some other build, which a FINGERPRINT written now would misstate.
    const bool write_fingerprint = st->update && fingerprint_file.empty() && images_under(golden_root).empty();
    const CompareOptions options = st->flags.options(outputs);
    const ImageLimits limits = st->flags.limits();
    fs::path report_file;
    try {
      // Every golden an update may write, checked before anything is written; every other
      // golden is an input, which the report (or anything else) may never overwrite.
      std::set<std::string> written;
      if (st->update)
        for (const Input& in : inputs) outputs.plan(golden_root / in.rel, golden_root), written.insert(in.rel);
      for (const Input& g : images_under(golden_root))
        if (!written.count(g.rel)) outputs.add_input(g.path);
      for (const Input& in : inputs)
        if (!written.count(in.rel)) outputs.add_input(golden_root / in.rel);
      if (!st->report.empty()) report_file = plan_report(outputs, st->report);
      if (!st->junit.empty()) outputs.plan(st->junit);
      if (write_fingerprint) outputs.plan(golden_root / "FINGERPRINT", golden_root);
    } catch (const FileError& e) {
      throw CommandError(kUnreadable, std::string("verify: ") + e.what() + "; nothing was written");
    }

    std::vector<ReportCase> cases;
    std::map<std::string, int> counts;
    Json json_cases = Json::array();
    const bool want_images = !st->report.empty();
    for (const Input& in : inputs) {
      ReportCase c;
      c.name = in.rel;
      const fs::path golden = golden_root / in.rel;
      const bool golden_exists = path_kind(golden) != PathKind::Missing;
      FileBytes render;
      FloatImage actual, expected;
      std::string render_error, golden_error;
      const auto errors = run_both(
          [&] {
            render = in.render ? in.render() : read_file(in.path, "image", limits.max_file_bytes());
            actual = decode_float_image(render, limits);
          },
          [&] {
            if (golden_exists) expected = read_float_image(golden, limits);
          });
      for (std::size_t i = 0; i < 2; ++i) {
        try {
          if (errors[i]) std::rethrow_exception(errors[i]);
        } catch (const FileError& e) {
          (i == 0 ? render_error : golden_error) = e.what();
        }
      }
      bool write_golden = false;
      if (!render_error.empty()) {
        c.status = "error";
        c.message = "the render cannot be read: " + render_error + (golden_exists ? "; the golden is left as it is" : "");
      } else if (!golden_exists) {
        c.status = "new";
        c.message = "no golden image at " + golden.string();
        write_golden = st->update;
      } else if (!golden_error.empty()) {
        c.status = "error";
        c.message = "the golden cannot be read: " + golden_error;
        write_golden = st->update;
      } else {
        try {
          c.stats = compare_images(expected, actual, options, st->flags.threads);
          c.status = c.stats->verdict == Verdict::Pass ? "pass" : (c.stats->verdict == Verdict::Warn ? "warn" : "fail");
          c.message = std::string(to_string(c.stats->verdict)) + ": " + std::to_string(c.stats->fail_pixels) +
                      " pixels over the fail threshold, max error " + num(c.stats->max_error) + " (" +
                      num(c.stats->max_error * 255) + " steps)" +
                      (c.stats->nonfinite ? ", " + std::to_string(c.stats->nonfinite) + " pixels NaN or infinite" : "");
          if (want_images && (c.stats->max_error > 0 || c.stats->nonfinite > 0)) c.heat = heatmap(expected, actual, options);
        } catch (const SizeMismatch& e) {
          c.status = "fail";
          c.message = e.what();
        }
        write_golden = st->update && c.status == "fail";
      }
      if (write_golden) {
        // The bytes that decoded, to the golden, synced: a golden must survive a crash.
        try {
          outputs.write(golden, render.bytes, Durability::Synced);
          c.message = c.status == "new" ? "written as a new golden: " + golden.string()
                                        : "golden rewritten (it was: " + c.message + ")";
          c.status = c.status == "new" ? "new" : "updated";
          if (c.status == "new") counts["written"]++, c.written = true;
        } catch (const FileError& e) {
          c.status = "error";
          c.message = std::string("the golden cannot be written: ") + e.what();
        }
      }
      if (want_images) {
        c.expected = read_or_empty(golden);
        try {
          if (!render.bytes.empty()) c.actual = decode_image(render, limits);
        } catch (const FileError&) {
        }
      }
      counts[c.status]++;
      if (!st->json) std::cout << c.status << "  " << c.name << "  " << c.message << "\n";
      Json jc = Json::object().set("image", c.name).set("status", c.status).set("message", c.message);
      if (c.stats) jc.set("statistics", stats_json(*c.stats));
      json_cases.push(jc);
      cases.push_back(std::move(c));
    }
    // With folders to compare, a golden no render produced is missing work.
    if (any_folder) {
      std::vector<std::string> seen;
      for (const Input& in : inputs) seen.push_back(in.rel);
      std::sort(seen.begin(), seen.end());
      // One scene file answers for its own golden folder only.
      const std::string only = one_scene ? fs::path(st->scenes).stem().string() + "/" : std::string();
      for (const Input& g : images_under(golden_root)) {
        if (std::binary_search(seen.begin(), seen.end(), g.rel)) continue;
        if (!only.empty() && g.rel.rfind(only, 0) != 0) continue;
        ReportCase c{g.rel, "missing", "a golden image with no rendered image to compare", std::nullopt, {}, {}, {}};
        if (want_images) c.expected = read_or_empty(g.path);
        counts[c.status]++;
        if (!st->json) std::cout << c.status << "  " << c.name << "  " << c.message << "\n";
        json_cases.push(Json::object().set("image", c.name).set("status", c.status).set("message", c.message));
        cases.push_back(std::move(c));
      }
    }
    if (cases.empty())  // a run that compared nothing proves nothing
      throw CommandError(kFail, "verify: nothing to compare: no rendered images and no goldens in " + st->golden);
    // A new golden that was written is done; one that was not is work left.
    const int failed = counts["fail"] + counts["error"] + counts["missing"] + counts["new"] - counts["written"];
    if (write_fingerprint && counts["updated"] + counts["written"] > 0) {
      try {
        outputs.write(golden_root / "FINGERPRINT", build_fingerprint());
      } catch (const FileError& e) {
        throw CommandError(kUnreadable, e.what());
      }
    }
    if (!st->junit.empty()) {
      try {
        outputs.write(st->junit, junit_xml(cases, "kaiten verify --golden " + st->golden, report_file,
                                           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()));
      } catch (const FileError& e) {
        throw CommandError(kUnreadable, e.what());
      }
      if (!st->json) std::cout << "junit: " << st->junit << "\n";
    }
    if (!report_file.empty()) {
      try {
        write_report(outputs, report_file, cases, options, "kaiten verify: " + st->golden);
      } catch (const FileError& e) {
        throw CommandError(kUnreadable, e.what());
      }
      if (!st->json) std::cout << "report: " << report_file.string() << "\n";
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
