#include "verify.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <set>

#include "renderer/io/errors.h"

namespace kaiten {

namespace {

namespace fs = std::filesystem;

constexpr int kFailed = 2, kUnreadable = 4;  // the exit codes of idiff that verify shares
constexpr int kMaxAlternate = 999999999;     // NAME.alt1.png to NAME.alt999999999.png

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* e : {".png", ".exr", ".tif", ".tiff", ".jpg", ".jpeg", ".pfm", ".ppm", ".pgm", ".bmp", ".tga", ".hdr", ".webp", ".dpx"})
    if (ext == e) return true;
  return false;
}

// The goldens' FINGERPRINT, in the golden folder itself (empty: none). Never one above it:
// a folder above may be anyone's (a world-writable /tmp), and an unfinished FINGERPRINT planted
// there would stop every --tolerance auto below it, with no update able to clear it.
fs::path find_fingerprint(const fs::path& golden_root) {
  const fs::path file = fs::absolute(golden_root) / "FINGERPRINT";
  return path_kind(file) == PathKind::RegularFile ? file : fs::path();
}

// The line a first update's FINGERPRINT holds until its last golden is written: written
// (and fsynced) before the first golden, so goldens are never there without their build's
// record, and a folder whose first update was stopped says so.
constexpr std::string_view kUnfinished = "unfinished: a first kaiten verify --update is writing these goldens\n";

// A FINGERPRINT file's record (empty: none), and whether it is an unfinished first update's.
struct Fingerprint {
  std::string record;
  bool unfinished = false;
};
Fingerprint read_fingerprint(const fs::path& file) {
  Fingerprint f;
  if (file.empty()) return f;
  const FileBytes b = read_file(file, "FINGERPRINT", 4096);
  for (std::uint8_t c : b.bytes)
    if (c != '\r') f.record += char(c);  // CRLF line ends, or none at the end, are the same record
  if (!f.record.empty() && f.record.back() != '\n') f.record += '\n';
  if (const auto at = f.record.find(kUnfinished); at != std::string::npos) f.record.erase(at, kUnfinished.size()), f.unfinished = true;
  return f;
}

}  // namespace

bool first_update_unfinished(const fs::path& golden_root) { return read_fingerprint(find_fingerprint(golden_root)).unfinished; }

namespace {

// The tolerance decided, and the thresholds it sets where the caller set none.
CompareOptions tolerance_options(const VerifyRequest& r, const fs::path& fingerprint_file) {
  Tolerance tolerance = r.tolerance;
  if (tolerance == Tolerance::Auto) {
    const Fingerprint f = read_fingerprint(fingerprint_file);
    if (f.unfinished && !r.update)  // some goldens may be missing; which ones, no one knows
      throw CommandError(kFailed, "verify: " + fingerprint_file.string() +
                                      ": the first --update of these goldens was stopped before it finished; run "
                                      "verify --update again to finish it (--tolerance exact or portable compares anyway)");
    const std::string& recorded = f.record;
    tolerance = recorded == build_fingerprint() ? Tolerance::Exact : Tolerance::Portable;
    if (r.on_notice)
      r.on_notice(std::string("tolerance: ") + (tolerance == Tolerance::Exact ? "exact" : "portable") + " (" +
                  (fingerprint_file.empty()             ? "the goldens have no FINGERPRINT"
                   : tolerance == Tolerance::Exact ? fingerprint_file.string() + " matches this build"
                                                   : fingerprint_file.string() + " is another build's") +
                  ")");
  }
  CompareOptions options = r.options;
  if (tolerance == Tolerance::Portable) {
    Thresholds& t = options.thresholds;
    if (!r.fail_set) t.fail = 0.002;
    if (!r.failpercent_set) t.fail_percent = 0.1;
    if (!r.hardfail_set) t.hard_fail = 0.006;
    if (!r.warn_set) t.warn = 0.002;
  }
  return options;
}

// The goldens of the run, read once: every golden by its key (alternates listed with the
// golden they belong to, in number order), from the whole golden folder, or for one golden
// file only that file's own.
struct Goldens {
  struct Entry {
    fs::path path;                              // the golden (may be missing when only alternates are there)
    std::vector<std::pair<int, fs::path>> alternates;
  };
  std::map<std::string, Entry> by_key;
  const Entry* find(const std::string& rel) const {
    const auto it = by_key.find(rel);
    return it == by_key.end() ? nullptr : &it->second;
  }
};

Goldens list_goldens(const fs::path& folder, const std::optional<std::string>& only) {
  Goldens g;
  const auto add = [&](const std::string& rel, const fs::path& path) {
    const AlternateName alt = alternate_of(rel);
    if (only && (alt.number ? alt.golden : rel) != *only) return;
    if (alt.number == 0) {
      g.by_key[rel].path = path;
      return;
    }
    Goldens::Entry& e = g.by_key[alt.golden];
    if (e.path.empty()) e.path = folder / alt.golden;
    e.alternates.emplace_back(alt.number, path);
  };
  if (only) {  // one golden file: its folder's files beside it, not the tree under it
    std::error_code ec;
    for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      if (std::error_code kind; it->is_regular_file(kind) && is_image(it->path()) && !is_temporary_name(it->path().filename().native()))
        add(it->path().filename().generic_string(), it->path());
    if (ec) throw CommandError(kUnreadable, folder.string() + ": cannot list the folder: " + ec.message());
  } else {
    for (const VerifyInput& in : images_under(folder)) add(in.rel, in.path);
  }
  for (auto& [key, e] : g.by_key) std::sort(e.alternates.begin(), e.alternates.end());
  return g;
}

// The goldens no input stands for, under the request's subfolder: missing work, unused, or
// (an update with prune) to be removed.
std::vector<std::string> unmatched(const VerifyRequest& r, const Goldens& goldens) {
  std::vector<std::string> seen;
  for (const VerifyInput& in : r.inputs) seen.push_back(in.rel);
  std::sort(seen.begin(), seen.end());
  std::vector<std::string> out;
  for (const auto& [key, e] : goldens.by_key) {
    if (std::binary_search(seen.begin(), seen.end(), key)) continue;
    if (!r.missing_under.empty() && key.rfind(r.missing_under, 0) != 0) continue;
    out.push_back(key);
  }
  return out;
}

// Every golden an update may write, the reports and FINGERPRINT, checked before anything is
// written; every other golden is an input, which nothing may overwrite (those a prune
// removes excepted: Outputs::remove refuses an input).
void plan_outputs(const VerifyRequest& r, const Goldens& goldens, const std::vector<std::string>& pruned, Outputs& outputs,
                  bool write_fingerprint) {
  try {
    std::set<std::string> written;
    if (r.update)
      for (const VerifyInput& in : r.inputs) {
        if (r.add_alternate) {  // the golden stays; the alternate written is a name no file has
          const Goldens::Entry* e = goldens.find(in.rel);
          const int next = e && !e->alternates.empty() ? e->alternates.back().first + 1 : 1;
          if (next > kMaxAlternate)
            throw InputError("verify: " + in.rel + " has an alternate numbered " + std::to_string(next - 1) + ", the last there can be (" +
                             std::to_string(kMaxAlternate) + "): renumber its alternates from 1");
          outputs.plan(r.golden / alternate_name(in.rel, next), r.golden);
          continue;
        }
        outputs.plan(r.golden / in.rel, r.golden), written.insert(in.rel);
      }
    const std::set<std::string> removed(pruned.begin(), pruned.end());
    for (const auto& [key, e] : goldens.by_key) {
      if (removed.count(key)) continue;
      if (!written.count(key)) outputs.add_input(e.path);
      for (const auto& [n, path] : e.alternates) outputs.add_input(path);
    }
    for (const VerifyInput& in : r.inputs)
      if (!written.count(in.rel)) outputs.add_input(r.golden / in.rel);
    if (!r.junit.empty()) outputs.plan(r.junit);
    if (write_fingerprint) outputs.plan(r.golden / "FINGERPRINT", r.golden);
  } catch (const FileError& e) {
    throw CommandError(kUnreadable, std::string("verify: ") + e.what() + "; nothing was written");
  }
}

// The comparison of a render that decoded with a golden that decoded too.
void compare_case(ReportCase& c, const FloatImage& expected, const FloatImage& actual, const CompareOptions& options, int threads,
                  Image* flip_heat) {
  try {
    c.stats = compare_images(expected, actual, options, threads, flip_heat);
    c.status = c.stats->verdict == Verdict::Pass ? "pass" : (c.stats->verdict == Verdict::Warn ? "warn" : "fail");
    if (const auto& f = c.stats->flip) {  // judged by FLIP: its values, and the limits they passed
      std::string over;
      for (const RuleOutcome& rule : c.stats->rules)
        if (rule.triggered) over += (over.empty() ? "; over the limit: " : ", ") + rule.rule + " (" + rule.detail + ")";
      c.message = std::string(to_string(c.stats->verdict)) + ": FLIP mean " + num(f->mean) + ", weighted median " +
                  num(f->weighted_median) + ", max " + num(f->max) + over;
    } else {
      c.message = std::string(to_string(c.stats->verdict)) + ": " + std::to_string(c.stats->fail_pixels) +
                  " pixels over the fail threshold, max error " + num(c.stats->max_error) + " (" + num(c.stats->max_error * 255) +
                  " steps)" + (c.stats->nonfinite ? ", " + std::to_string(c.stats->nonfinite) + " pixels NaN or infinite" : "");
    }
    if (!c.stats->windows.empty()) c.message += "; " + c.stats->windows;
  } catch (const SizeMismatch& e) {
    c.stats.reset();
    c.status = "fail";
    c.message = e.what();
  } catch (const FileError& e) {  // the pair cannot be compared here (data windows past the pixel limit)
    c.stats.reset();
    c.status = "error";
    c.message = e.what();
  }
}

bool passed(const ReportCase& c) { return c.status == "pass" || c.status == "warn"; }

// One input's render and golden, each file read once (compared, written and shown by the
// report from these bytes) and decoded: what judge() needs before it compares.
struct Loaded {
  bool golden_exists = false;
  FileBytes render, golden_file;
  FloatImage actual, expected;
  std::string render_error, golden_error;
  bool golden_unjudged = false;  // the golden went unread through kaiten-oiio's fault, not its own
};

Loaded load(const VerifyRequest& r, const VerifyInput& in) {
  Loaded l;
  const fs::path golden = r.golden / in.rel;
  l.golden_exists = path_kind(golden) != PathKind::Missing;
  const auto errors = both_at_once(
      [&] {
        l.render = in.render ? in.render() : read_file(in.path, "image", r.limits.max_file_bytes());
        l.actual = decode_float_image(l.render, r.limits);
      },
      [&] {
        if (!l.golden_exists) return;
        l.golden_file = read_file(golden, "image", r.limits.max_file_bytes());
        l.expected = decode_float_image(l.golden_file, r.limits);
      });
  for (std::size_t i = 0; i < 2; ++i) {
    try {
      if (errors[i]) std::rethrow_exception(errors[i]);
    } catch (const ImageProgramError& e) {
      (i == 0 ? l.render_error : l.golden_error) = e.what();
      l.golden_unjudged = l.golden_unjudged || i == 1;
    } catch (const FileError& e) {
      (i == 0 ? l.render_error : l.golden_error) = e.what();
    }
  }
  return l;
}

// One input judged against its golden and its alternates (and, with an update, the golden
// or a new alternate written), from what load() read. The report's images are written by
// `report` when there is one.
ReportCase judge(const VerifyRequest& r, const VerifyInput& in, Loaded loaded, const Goldens& goldens, const CompareOptions& options,
                 Outputs& outputs, ReportWriter* report, const std::function<void()>& before_golden) {
  ReportCase c;
  c.name = in.rel;
  const fs::path golden = r.golden / in.rel;
  const Goldens::Entry* entry = goldens.find(in.rel);
  const std::vector<std::pair<int, fs::path>> no_alternates;
  const auto& alternates = entry ? entry->alternates : no_alternates;
  c.alternates = int(alternates.size());
  const bool golden_exists = loaded.golden_exists, golden_unjudged = loaded.golden_unjudged;
  FileBytes &render = loaded.render, &golden_file = loaded.golden_file;
  FloatImage &actual = loaded.actual, &expected = loaded.expected;
  const std::string &render_error = loaded.render_error, &golden_error = loaded.golden_error;
  fs::path shown = golden_exists ? golden : fs::path();  // the golden the report shows
  Image flip_heat;                                         // with --metric flip: the error map of that comparison
  bool write_golden = false;
  if (!render_error.empty()) {
    c.status = "error";
    c.message = "the render cannot be read: " + render_error + (golden_exists ? "; the golden is left as it is" : "");
  } else if (!golden_exists && alternates.empty()) {
    c.status = "new", c.message = "no golden image at " + golden.string();
    c.skipped = r.skip_missing_golden && !r.update;
    write_golden = r.update;
  } else if (!golden_error.empty()) {
    c.status = "error", c.message = "the golden cannot be read: " + golden_error + (golden_unjudged && r.update ? "; not rewritten: nothing says it is damaged" : "");
    write_golden = r.update && !r.add_alternate && !golden_unjudged;
  } else {
    if (golden_exists) compare_case(c, expected, actual, options, r.threads, report ? &flip_heat : nullptr);
    else c.status = "fail", c.message = "no golden image at " + golden.string();
    if (!alternates.empty()) c.decided_by = in.rel;
    // A failure against the golden may pass against an approved alternate.
    for (std::size_t k = 0; k < alternates.size() && !passed(c); ++k) {
      const fs::path& alt = alternates[k].second;
      const std::string alt_rel = fs::path(alt).lexically_relative(r.golden).generic_string();
      FloatImage alt_image;
      FileBytes alt_file;
      try {
        alt_file = read_file(alt, "image", r.limits.max_file_bytes());
        alt_image = decode_float_image(alt_file, r.limits);
      } catch (const FileError& e) {
        c.message += "; the alternate " + alt_rel + " cannot be read: " + e.what();
        continue;
      }
      ReportCase against = c;
      Image alt_heat;
      compare_case(against, alt_image, actual, options, r.threads, report ? &alt_heat : nullptr);
      if (!passed(against)) continue;
      against.decided_by = alt_rel;
      against.message = against.message + " against the approved alternate " + alt_rel + " (the golden itself: " + c.message + ")";
      c = std::move(against);
      expected = std::move(alt_image), golden_file = std::move(alt_file), shown = alt, flip_heat = std::move(alt_heat);
    }
    if (!passed(c) && !alternates.empty())
      c.message += alternates.size() == 1 ? std::string("; and over the thresholds against its approved alternate")
                                          : "; and over the thresholds against each of its " + std::to_string(alternates.size()) +
                                                " approved alternates";
    write_golden = r.update && c.status == "fail";
  }
  if (write_golden) {
    const bool as_alternate = r.add_alternate && c.status == "fail";
    const int next = alternates.empty() ? 1 : alternates.back().first + 1;
    const std::string target_rel = as_alternate ? alternate_name(in.rel, next) : in.rel;
    const fs::path target = r.golden / target_rel;
    try {  // the bytes that decoded, to the golden, synced: a golden must survive a crash
      before_golden();
      outputs.write(target, render.bytes, Durability::Synced);
      if (as_alternate) {
        const std::string earlier = alternates.empty() ? std::string()
                                                       : std::to_string(alternates.size()) + " earlier alternate" + (alternates.size() == 1 ? "" : "s");
        c.message = "approved as the alternate " + target_rel +
                    (golden_exists ? ", the golden kept" + (earlier.empty() ? "" : " and its " + earlier)
                                   : earlier.empty() ? std::string() : ", its " + earlier + " kept") +
                    " (it was: " + c.message + ")";
        c.status = "approved";
      } else {
        c.message = c.status == "new" ? "written as a new golden: " + golden.string() : "golden rewritten (it was: " + c.message + ")";
        c.status = c.status == "new" ? "new" : "updated";
      }
      c.written = c.status == "new";
    } catch (const FileError& e) {
      c.status = "error";
      c.message = std::string("the golden cannot be written: ") + e.what();
    }
  }
  if (report) {
    Image expected8, actual8, heat;  // the golden as it was read, before an update replaced it
    try {
      if (!golden_file.bytes.empty()) expected8 = decode_image(golden_file, r.limits);
    } catch (const FileError&) {
    }
    try {
      if (!render.bytes.empty()) actual8 = decode_image(render, r.limits);
    } catch (const FileError&) {
    }
    if (c.stats && (c.stats->max_error > 0 || c.stats->nonfinite > 0) && expected.width == actual.width && expected.height == actual.height &&
        expected.width > 0)
      heat = c.stats->flip ? std::move(flip_heat) : heatmap(expected, actual, options);
    report->add_images(c, expected8, golden_file.bytes, actual8, render.bytes, heat, shown, in.path);
  }
  return c;
}

}  // namespace

namespace {
bool is_report_images(const fs::path& dir) { return path_kind(dir / kReportImagesMark) == PathKind::RegularFile; }
}  // namespace

std::vector<VerifyInput> images_under(const fs::path& folder, std::vector<fs::path>* skipped) {
  std::vector<VerifyInput> found;
  std::error_code ec;
  // A verify report's images (its folder marked, report.h) are neither renders nor goldens.
  if (is_report_images(folder)) {
    if (skipped) skipped->push_back(folder);
    return found;
  }
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    if (is_temporary_name(p.filename().native())) continue;
    std::error_code kind;
    const fs::file_status link = it->symlink_status(kind);
    if (!kind && fs::is_directory(link) && is_report_images(p)) {
      if (skipped) skipped->push_back(p);
      it.disable_recursion_pending();
      continue;
    }
    // A render folder's contact sheet (sheet.png beside its manifest.json) is a picture of its
    // frames, neither a render nor a golden: an update once made it a golden of its own.
    if (p.filename() == "sheet.png" && path_kind(p.parent_path() / "manifest.json") == PathKind::RegularFile) continue;
    if (!is_image(p)) {  // a link to a folder is not followed; its images are not seen
      if (!kind && fs::is_symlink(link) && fs::is_directory(fs::status(p, kind)) && skipped) skipped->push_back(p);
      continue;
    }
    // An image's name on anything else (a FIFO, a folder, a link that leads nowhere or loops)
    // is an image that cannot be read: its case says so, and its golden is never unused.
    if (!kind && fs::is_directory(link)) it.disable_recursion_pending();
    found.push_back({p.lexically_relative(folder).generic_string(), p, {}});
  }
  if (ec) throw CommandError(kUnreadable, folder.string() + ": cannot list the folder: " + ec.message());
  std::sort(found.begin(), found.end(), [](const VerifyInput& a, const VerifyInput& b) { return a.rel < b.rel; });
  return found;
}

std::vector<VerifyInput> verify_inputs(const std::vector<fs::path>& paths, bool& any_folder, std::vector<fs::path>* unseen_folders) {
  std::vector<VerifyInput> inputs;
  for (const fs::path& p : paths) {
    const PathKind kind = path_kind(p);
    if (kind == PathKind::Folder) {
      if (is_report_images(p))
        throw InputError("verify: '" + p.string() + "' holds " + kReportImagesMark +
                         ", the mark of a verify report's images: they are not renders (give the folder the renders were written to)");
      any_folder = true;
      const auto found = images_under(p, unseen_folders);
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else if (kind == PathKind::RegularFile) {
      inputs.push_back({p.filename().generic_string(), p, {}});
    } else {
      throw InputError("verify: '" + p.string() + "' is " + describe_path(p) + ", not an image or a folder of images");
    }
  }
  // Two renders for one golden: which one is right is not kaiten's guess.
  std::vector<const VerifyInput*> by_key;
  for (const VerifyInput& in : inputs) by_key.push_back(&in);
  std::stable_sort(by_key.begin(), by_key.end(), [](const VerifyInput* a, const VerifyInput* b) { return a->rel < b->rel; });
  for (std::size_t i = 1; i < by_key.size(); ++i)
    if (by_key[i]->rel == by_key[i - 1]->rel)
      throw InputError("verify: " + by_key[i - 1]->path.string() + " and " + by_key[i]->path.string() + " both stand for the golden " +
                       by_key[i]->rel);
  return inputs;
}

AlternateName alternate_of(const std::string& rel) {
  const std::size_t slash = rel.rfind('/');
  const std::size_t dot = rel.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  const std::size_t alt = rel.rfind(".alt", dot);
  if (alt == std::string::npos || (slash != std::string::npos && alt < slash) || alt + 4 >= dot) return {};
  const std::string digits = rel.substr(alt + 4, dot - alt - 4);
  if (digits.size() > 9 || digits[0] == '0' || !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return {};
  if (alt == 0 || rel[alt - 1] == '/') return {};  // ".alt1.png" alone is a name, not an alternate of ".png"
  return {rel.substr(0, alt) + rel.substr(dot), std::stoi(digits)};
}

std::string alternate_name(const std::string& rel, int number) {
  const std::size_t slash = rel.rfind('/'), dot = rel.rfind('.');
  const std::size_t at = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? rel.size() : dot;
  return rel.substr(0, at) + ".alt" + std::to_string(number) + rel.substr(at);
}

bool golden_is_file(const fs::path& golden) {
  const PathKind kind = path_kind(golden);
  return kind == PathKind::RegularFile || (kind == PathKind::Missing && is_image(golden));
}

std::vector<fs::path> prepare_golden_folder(const fs::path& golden, bool update) {
  if (golden_is_file(golden)) {  // one golden file: its folder must stand (an update makes it)
    const fs::path folder = golden.parent_path().empty() ? fs::path(".") : golden.parent_path();
    if (path_kind(folder) == PathKind::Missing && !update)
      throw InputError("verify: the golden '" + golden.string() + "' does not exist, nor its folder (use --update to write it)");
    return prepare_golden_folder(folder, update);
  }
  const PathKind kind = path_kind(golden);
  std::vector<fs::path> made;
  if (kind == PathKind::Missing && update) {
    for (fs::path p = fs::absolute(golden); !p.empty() && path_kind(p) == PathKind::Missing; p = p.parent_path()) made.push_back(p);
    std::error_code ec;
    fs::create_directories(golden, ec);
    if (ec) throw CommandError(kUnreadable, "verify: cannot create the golden folder '" + golden.string() + "': " + ec.message());
  } else if (kind == PathKind::Missing) {
    throw InputError("verify: the golden folder '" + golden.string() + "' does not exist (use --update to create it)");
  } else if (kind != PathKind::Folder) {
    throw InputError("verify: --golden '" + golden.string() + "' is " + describe_path(golden) + ", not a folder of goldens or one golden image");
  }
  return made;
}

Json VerifyCounts::to_json() const {
  return Json::object()
      .set("passed", passed)
      .set("warned", warned)
      .set("failed", failed)
      .set("missing_golden", missing_golden)
      .set("skipped", skipped)
      .set("written", written)
      .set("unreadable", unreadable)
      .set("no_render", no_render)
      .set("pruned", pruned)
      .set("unused", unused);
}

namespace {

void count(VerifyCounts& n, const ReportCase& c) {
  if (c.status == "pass") ++n.passed;
  else if (c.status == "warn") ++n.passed, ++n.warned;
  else if (c.status == "fail") ++n.failed;
  else if (c.status == "new" && c.written) ++n.written;
  else if (c.status == "new") ++n.missing_golden, n.skipped += c.skipped;
  else if (c.status == "updated" || c.status == "approved") ++n.written;
  else if (c.status == "error") ++n.unreadable;
  else if (c.status == "missing") ++n.no_render;
  else if (c.status == "pruned") ++n.pruned;
  else if (c.status == "unused") ++n.unused;
}

std::string summary_of(const VerifyCounts& n, bool unused_only) {
  if (unused_only)
    return "verify: " + std::to_string(n.unused) + " unused golden" + (n.unused == 1 ? "" : "s") + " (no render stands for " +
           (n.unused == 1 ? "it" : "them") + ")";
  std::string s = "verify: " + std::to_string(n.passed) + " passed (" + std::to_string(n.warned) + " with warnings), " +
                  std::to_string(n.failed) + " failed, " + std::to_string(n.missing_golden) + " missing golden" +
                  (n.skipped ? " (" + std::to_string(n.skipped) + " skipped)" : "") + ", " + std::to_string(n.written) + " written, " +
                  std::to_string(n.unreadable) + " unreadable";
  if (n.no_render) s += ", " + std::to_string(n.no_render) + " with no render";
  if (n.pruned) s += ", " + std::to_string(n.pruned) + " pruned";
  return s;
}

// The summary's counts for the report's page, those that are not zero (passed always).
std::vector<std::pair<std::string, std::string>> summary_chips(const VerifyCounts& n) {
  std::vector<std::pair<std::string, std::string>> chips;
  const auto add = [&](int count, const std::string& what, const char* cls) {
    if (count) chips.emplace_back(std::to_string(count) + " " + what, cls);
  };
  add(n.failed, "failed", "problem");
  add(n.missing_golden - n.skipped, "missing golden", "problem");
  add(n.unreadable, "unreadable", "problem");
  add(n.no_render, "with no render", "problem");
  add(n.skipped, "missing golden, skipped", "");
  add(n.written, "written", "done");
  add(n.pruned, "pruned", "done");
  chips.emplace_back(std::to_string(n.passed) + " passed", "pass");
  add(n.warned, "of them with warnings", "warn");
  return chips;
}

// A golden no render stands for, as the request has it said: unused (listed), pruned
// (removed, with its alternates, one file at a time), or missing work.
ReportCase unmatched_case(const VerifyRequest& r, const std::string& key, const Goldens::Entry& e, Outputs& outputs) {
  ReportCase c;
  c.name = key;
  c.alternates = int(e.alternates.size());
  std::string also = e.alternates.empty() ? "" : " and its " + std::to_string(e.alternates.size()) + " approved alternate" +
                                                    (e.alternates.size() == 1 ? "" : "s");
  if (const auto why = r.no_input_because.find(key); why != r.no_input_because.end()) also += " (" + why->second + ")";
  std::string alone;  // alternates whose golden is not there: "its approved alternate x.alt1.png"
  if (path_kind(e.path) == PathKind::Missing) {
    for (const auto& [n, path] : e.alternates) alone += (alone.empty() ? "" : ", ") + path.filename().string();
    alone = std::string("its approved alternate") + (e.alternates.size() == 1 ? " " : "s ") + alone;
  }
  if (r.unused) {
    c.status = "unused", c.message = alone.empty() ? "no render stands for this golden" + also
                                                   : "no golden here, only " + alone + ", and no render stands for it";
  } else if (r.update && r.prune) {
    const bool any = path_kind(e.path) != PathKind::Missing ||
                     std::any_of(e.alternates.begin(), e.alternates.end(), [](const auto& a) { return path_kind(a.second) != PathKind::Missing; });
    if (!any) {  // listed, then moved or removed while kaiten ran: nothing of it is here to remove
      c.status = "error", c.message = "the golden was gone when the prune came to it (moved or removed while kaiten ran); nothing was removed";
      return c;
    }
    try {
      for (const auto& [n, path] : e.alternates) outputs.remove(path, path.parent_path(), r.golden);
      if (path_kind(e.path) != PathKind::Missing) outputs.remove(e.path, e.path.parent_path(), r.golden);
      c.status = "pruned", c.message = alone.empty() ? "removed" + also + ": no render stands for it"
                                                     : "removed " + alone + " (the golden was not there): no render stands for it";
    } catch (const FileError& err) {
      c.status = "error", c.message = std::string("the unused golden cannot be removed: ") + err.what();
    }
  } else {
    c.status = "missing", c.message = alone.empty() ? "a golden image with no rendered image to compare" + also
                                                    : "no golden here, only " + alone + ", and no rendered image to compare";
  }
  return c;
}

// Whether `path` is `folder` or inside it (both made absolute, links resolved as far as they stand).
bool within(const fs::path& path, const fs::path& folder) {
  std::error_code e1, e2;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), e1), f = fs::weakly_canonical(fs::absolute(folder), e2);
  const fs::path rel = p.lexically_relative(f);
  return !e1 && !e2 && !rel.empty() && *rel.begin() != "..";
}

// The report's page and images go where no verify takes its images for renders or goldens,
// and its images folder (which its mark makes invisible to every verify) holds none of them:
// a later --update --prune would find no render there and remove every golden.
void check_report_place(const VerifyRequest& r) {
  const fs::path given = r.report.extension() == ".html" ? r.report.parent_path() : r.report;
  const fs::path page = given.empty() ? fs::path(".") : given, images = report_images_folder(r.report);
  const auto refuse = [&](const std::string& what, const fs::path& folder, const char* taken_for) {
    throw InputError("verify: --report " + r.report.string() + what + " " + folder.string() + ": its images would be taken for " +
                     taken_for + ", or theirs for the report's; write it elsewhere");
  };
  const auto check = [&](const fs::path& folder, const std::string& name, const char* taken_for) {
    if (within(page, folder)) refuse(" is inside " + name, folder, taken_for);
    if (within(images, folder)) refuse(": its images folder " + images.string() + " is inside " + name, folder, taken_for);
    if (within(folder, images)) refuse(": its images folder " + images.string() + " holds " + name, folder, taken_for);
  };
  if (!r.one_golden_file) check(r.golden, "the golden folder", "goldens");  // one golden file's folder is no tree of goldens
  else if (within(r.golden, images)) refuse(": its images folder " + images.string() + " holds the golden folder", r.golden, "goldens");
  for (const fs::path& folder : r.render_folders) check(folder, "the renders' folder", "renders");
  for (const VerifyInput& in : r.inputs)
    if (!in.path.empty() && within(in.path, images))
      refuse(": its images folder " + images.string() + " holds the render", in.path, "renders");
}

// A prune removes no more than the run proves obsolete (VerifyRequest::prune).
void check_prune(const VerifyRequest& r, std::size_t pruned) {
  if (pruned == 0) return;
  const std::string nothing = "; nothing was removed or written";
  if (r.inputs.empty())
    throw CommandError(kFailed, "verify: --prune: no rendered image was found, so every golden (" + std::to_string(pruned) +
                                    ") would be removed; a render step that failed looks like this" + nothing);
  if (!r.report_missing)
    throw CommandError(kFailed, "verify: --prune: the renders were given as files, which show no golden unused (" + std::to_string(pruned) +
                                    " would be removed); give the folder the renders are in" + nothing);
  if (!r.unseen_folders.empty()) {
    const fs::path& f = r.unseen_folders.front();
    throw CommandError(kFailed, "verify: --prune: " + f.string() +
                                    (is_report_images(f) ? " holds " + std::string(kReportImagesMark) + ", the mark of a verify report's images, so its images were not taken for renders"
                                                         : " is a link to a folder, which verify does not follow") +
                                    ", and the goldens its renders stand for cannot be told unused; " +
                                    (is_report_images(f) ? "move the report out of the renders' folder" : "give the folder itself") + nothing);
  }
  if (r.prune_max >= 0 && pruned > std::size_t(r.prune_max))
    throw CommandError(kFailed, "verify: --prune would remove " + std::to_string(pruned) + " goldens no render stands for, more than --prune-max " +
                                    std::to_string(r.prune_max) + " (of " + std::to_string(pruned + r.inputs.size()) +
                                    " goldens and renders in all); list them with --unused, and give --prune-max " + std::to_string(pruned) +
                                    " if they are all obsolete" + nothing);
}

// The verification, once the golden folder stands.
VerifyResult verify_in(const VerifyRequest& r, std::chrono::steady_clock::time_point started) {
  if (r.threads < 0 || r.threads > 256) throw InputError("verify: --threads " + std::to_string(r.threads) + ": from 0 to 256");
  try {
    r.options.thresholds.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (r.prune && !r.update) throw InputError("verify: --prune removes unused goldens as part of an update: give --update too");
  if (r.add_alternate && !r.update) throw InputError("verify: --add-alternate approves failing renders as part of an update: give --update too");
  if (r.unused && r.update) throw InputError("verify: --unused only lists the unused goldens; --update --prune removes them");
  // A folder of renders and the golden folder apart: one inside the other would take goldens
  // for renders or renders for goldens (and a prune remove every golden beside the renders).
  if (!r.one_golden_file)
    for (const fs::path& folder : r.render_folders)
      if (const bool in = within(folder, r.golden), around = within(r.golden, folder); in || around)
        throw InputError("verify: the renders' folder " + folder.string() + (in && around ? " is the golden folder " : in ? " is inside the golden folder " : " holds the golden folder ") +
                         r.golden.string() + ": " + (in && around ? "a render compared with itself proves nothing" : in ? "its renders would be taken for goldens" : "the goldens would be taken for renders") +
                         "; keep the two apart");
  if (r.prune_max < 0) throw InputError("verify: --prune-max " + std::to_string(r.prune_max) + ": give 0 or more goldens");
  if (path_kind(r.golden / kReportImagesMark) == PathKind::RegularFile)
    throw InputError("verify: --golden " + r.golden.string() + " holds " + kReportImagesMark +
                     ", the mark of a verify report's images: they are not goldens (if this is your golden folder, remove the mark)");
  for (const VerifyInput& in : r.inputs)
    if (const AlternateName alt = alternate_of(in.rel); alt.number)
      throw InputError("verify: " + (in.path.empty() ? in.rel : in.path.string()) + ": a name of the form NAME.altN" +
                       fs::path(in.rel).extension().string() + " is an approved alternate of the golden " + alt.golden +
                       "; a render cannot stand for it (rename the render)");
  Outputs outputs;
  outputs.on_swept = [&](const fs::path& p) {
    if (r.on_notice) r.on_notice("removed " + p.string() + ", a temporary a killed kaiten left");
  };
  for (const VerifyInput& in : r.inputs)
    if (!in.path.empty()) outputs.add_input(in.path);
  for (const fs::path& p : r.also_inputs) outputs.add_input(p);
  const bool one_file = r.one_golden_file;
  const Goldens goldens = list_goldens(r.golden, one_file ? std::optional<std::string>(r.inputs.front().rel) : std::nullopt);
  const std::vector<std::string> unmatched_keys = one_file ? std::vector<std::string>() : unmatched(r, goldens);
  VerifyResult result;
  const bool keep = r.keep_cases || !r.junit.empty() || !r.report.empty();
  const auto add = [&](ReportCase c) {
    count(result.counts, c);
    if (r.on_case) r.on_case(c);
    if (keep) result.cases.push_back(std::move(c));
  };
  if (r.unused) {  // listed only: nothing compared, rendered or written but the reports
    plan_outputs(r, goldens, {}, outputs, false);
    for (const std::string& key : unmatched_keys) add(unmatched_case(r, key, goldens.by_key.at(key), outputs));
    try {
      if (!r.junit.empty())
        outputs.write(r.junit, junit_xml(result.cases, r.junit_suite, {}, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()));
    } catch (const FileError& e) {
      throw CommandError(kUnreadable, e.what());
    }
    result.summary = summary_of(result.counts, true);
    return result;
  }
  const fs::path fingerprint_file = find_fingerprint(r.golden);
  const CompareOptions options = tolerance_options(r, fingerprint_file);
  // A first update of goldens no FINGERPRINT covers records this build's, for the auto
  // tolerance. Only for a golden folder this run fills from empty: goldens already there
  // were made by some other build, which a FINGERPRINT written now would misstate. It is
  // written before the first golden, marked unfinished (kUnfinished), and again without
  // the mark after the last; an update of a folder whose first update was stopped finishes it.
  const Fingerprint recorded = read_fingerprint(fingerprint_file);
  const bool finishing = r.update && recorded.unfinished && fingerprint_file == fs::absolute(r.golden) / "FINGERPRINT";
  if (finishing && recorded.record != build_fingerprint())
    throw CommandError(kFailed, "verify: " + fingerprint_file.string() +
                                    ": another build began the first --update of these goldens and did not finish it; "
                                    "remove the folder's goldens and FINGERPRINT to begin again");
  const bool write_fingerprint = finishing || (r.update && fingerprint_file.empty() && images_under(r.golden).empty());
  const bool prune = r.update && r.prune;
  if (prune) check_prune(r, unmatched_keys.size());
  plan_outputs(r, goldens, prune ? unmatched_keys : std::vector<std::string>(), outputs, write_fingerprint);
  std::optional<ReportWriter> report;
  try {
    if (!r.report.empty()) {
      check_report_place(r);
      report.emplace(outputs, r.report), result.report_file = report->file();
    }
  } catch (const FileError& e) {
    throw CommandError(kUnreadable, std::string("verify: ") + e.what() + "; nothing was written");
  }
  bool begun = false;  // the unfinished FINGERPRINT, written before the first golden (not before a run that writes none)
  const auto before_golden = [&] {
    if (!write_fingerprint || finishing || begun) return;
    outputs.write(r.golden / "FINGERPRINT", build_fingerprint() + std::string(kUnfinished), Durability::Synced);
    begun = true;
  };
  std::size_t judged = 0;
  try {
    // Each input is judged while the next is read and decoded (or rendered, for a scene's
    // frames): the two take turns on the threads, and the judging stays in order.
    std::optional<Loaded> next;
    if (!r.inputs.empty()) next = load(r, r.inputs.front());
    for (std::size_t i = 0; i < r.inputs.size(); ++i) {
      Loaded current = std::move(*next);
      next.reset();
      ReportCase judged_case;
      const auto errors = both_at_once(
          [&] { judged_case = judge(r, r.inputs[i], std::move(current), goldens, options, outputs, report ? &*report : nullptr, before_golden); },
          [&] {
            if (i + 1 < r.inputs.size()) next = load(r, r.inputs[i + 1]);
          });
      if (errors[0]) std::rethrow_exception(errors[0]);
      add(std::move(judged_case)), ++judged;
      if (errors[1]) std::rethrow_exception(errors[1]);  // as if the next were read after this one was added
    }
    if (r.report_missing || prune)
      for (const std::string& key : unmatched_keys) {
        ReportCase c = unmatched_case(r, key, goldens.by_key.at(key), outputs);
        if (report && c.status == "missing") {
          const fs::path path = goldens.by_key.at(key).path;
          Image image;
          FileBytes bytes;
          try {
            bytes = read_file(path, "image", r.limits.max_file_bytes());
            image = decode_image(bytes, r.limits);
          } catch (const FileError&) {
          }
          report->add_images(c, image, bytes.bytes, {}, {}, {}, path, {});
        }
        add(std::move(c)), ++judged;
      }
  } catch (const FileError& e) {  // a report's image that cannot be written
    throw CommandError(kUnreadable, e.what());
  }
  if (judged == 0)  // a run that compared nothing proves nothing
    throw CommandError(kFailed, "verify: nothing to compare: no rendered images and no goldens in " + r.golden.string());
  try {
    if (write_fingerprint && (finishing || begun)) outputs.write(r.golden / "FINGERPRINT", build_fingerprint(), Durability::Synced);
    if (!r.junit.empty())
      outputs.write(r.junit, junit_xml(result.cases, r.junit_suite, result.report_file,
                                       std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()));
    if (report) report->finish(result.cases, options, r.title, summary_chips(result.counts));
  } catch (const FileError& e) {
    throw CommandError(kUnreadable, e.what());
  }
  result.summary = summary_of(result.counts, false);
  return result;
}

// One golden file for one render: the golden folder is the file's, the render's key the file's name.
VerifyRequest with_golden_file(const VerifyRequest& r) {
  VerifyRequest one = r;
  const fs::path file = r.golden;
  if (r.report_missing || r.inputs.size() != 1)
    throw InputError("verify: --golden " + file.string() + " is one image: give one rendered image to compare with it (" +
                     (r.report_missing ? "folders of renders and scenes are" : "several renders are") + " verified against a folder of goldens)");
  if (r.unused || r.prune) throw InputError(std::string("verify: ") + (r.unused ? "--unused" : "--prune") + " looks for goldens no render stands for: give a golden folder, not one image");
  if (const AlternateName alt = alternate_of(file.filename().generic_string()); alt.number)
    throw InputError("verify: --golden " + file.string() + " is an approved alternate of " + alt.golden +
                     ": give the golden itself (its alternates are tried with it)");
  const VerifyInput& in = r.inputs.front();
  if (!in.path.empty()) {
    std::error_code ec;
    if (fs::equivalent(in.path, file, ec) && !ec)
      throw InputError("verify: " + in.path.string() + " is both the render and the golden: one file proves nothing");
  }
  const auto lower_ext = [](const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    return e;
  };
  const fs::path render_name = in.path.empty() ? fs::path(in.rel) : in.path;
  if (r.update && lower_ext(render_name) != lower_ext(file))
    throw InputError("verify: --golden " + file.string() + ": an update writes the render's own bytes, " + lower_ext(render_name) +
                     ", under a name that says " + lower_ext(file) + "; name the golden " + file.stem().string() + lower_ext(render_name));
  one.golden = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  one.inputs.front().rel = file.filename().generic_string();
  one.one_golden_file = true;
  return one;
}

}  // namespace

VerifyResult verify(const VerifyRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const bool one_file = golden_is_file(request.golden);
  const VerifyRequest& r = one_file ? with_golden_file(request) : request;
  const std::vector<fs::path> made = prepare_golden_folder(request.golden, r.update);
  try {
    VerifyResult result = verify_in(r, started);
    unmake_golden_folder(made);  // a folder made for goldens none of which could be written stays not
    return result;
  } catch (...) {
    unmake_golden_folder(made);
    throw;
  }
}

void unmake_golden_folder(const std::vector<fs::path>& made) noexcept {
  std::error_code ec;
  for (const fs::path& p : made) fs::remove(p, ec);  // only while empty
}

}  // namespace kaiten
