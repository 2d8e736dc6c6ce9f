#include "report.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "renderer/io/json.h"

namespace kaiten {

namespace fs = std::filesystem;

bool is_problem(const ReportCase& c) {
  if (c.status == "new") return !c.written && !c.skipped;
  return c.status == "fail" || c.status == "error" || c.status == "missing" || c.status == "unused";
}

namespace {

std::string escape(const std::string& s) { return html_escape(s); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The page's order: work left first, then what an update did, then warnings, then passes.
int rank(const ReportCase& c) {
  if (is_problem(c)) return 0;
  if (c.status == "new" || c.status == "updated" || c.status == "approved" || c.status == "pruned") return 1;
  if (c.status == "warn") return 2;
  return 3;
}

// The names add_images gives: NNNN-expected.png, NNNN-actual-thumb.png, NNNN-heat.png, ...
// kaiten's names for a report's images: NNNN-expected.png, NNNN-heat-thumb.png, ... after a
// run's prefix rN- (reports before run numbers wrote them without one).
bool is_report_image_name(const std::string& name) {
  std::size_t at = 0;
  if (name.size() > 1 && name[0] == 'r' && name[1] >= '1' && name[1] <= '9') {  // the run's prefix
    at = 1;
    while (at < name.size() && name[at] >= '0' && name[at] <= '9') ++at;
    if (at >= name.size() || name[at] != '-' || at > 10) return false;
    ++at;
  }
  std::size_t digits = at;
  while (digits < name.size() && name[digits] >= '0' && name[digits] <= '9') ++digits;
  if (digits - at < 4 || digits >= name.size() || name[digits] != '-') return false;
  const std::string rest = name.substr(digits + 1);
  for (const char* what : {"expected", "actual", "heat"})
    for (const char* tail : {".png", "-thumb.png"})
      if (rest == std::string(what) + tail) return true;
  return false;
}

// The run a report image's name begins with ("r3" of "r3-0000-heat.png"; "" for the names of
// reports before run numbers).
std::string run_of(const std::string& name) {
  if (name.size() < 2 || name[0] != 'r' || name[1] < '1' || name[1] > '9') return "";
  const std::size_t dash = name.find('-');
  return dash == std::string::npos ? "" : name.substr(0, dash);
}

// The lowest run number no file in the images folder is named with, and no report began there
// ("r1-", "r2-", ...).
std::string free_run_prefix(const fs::path& images, const std::set<std::string>& begun) {
  std::set<long> taken;
  for (const std::string& run : begun) taken.insert(std::stol(run.substr(1)));
  std::error_code ec;
  for (auto it = fs::directory_iterator(images, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_report_image_name(name) && !run_of(name).empty()) taken.insert(std::stol(name.substr(1)));
  }
  long n = 1;
  while (taken.count(n)) ++n;
  return "r" + std::to_string(n) + "-";
}

// The mark's text: what the folder is, and a line for each run a report began in it, whose
// images (and no other files, whatever their names) a later report may remove.
constexpr std::string_view kMarkText = "The images of a kaiten verify report: no verify takes them for renders or goldens.\n";
std::string mark_text(const std::set<std::string>& runs) {
  std::string text(kMarkText);
  for (const std::string& run : runs) text += "run " + run + "\n";
  return text;
}

bool is_png(std::span<const std::uint8_t> bytes) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return bytes.size() > 8 && std::equal(kSignature, kSignature + 8, bytes.begin());
}

// The thumbnail's size: the image fitted into 240 x 160, never enlarged.
std::pair<int, int> thumb_size(const Image& img) {
  const double scale = std::min({1.0, 240.0 / img.width, 160.0 / img.height});
  return {std::max(1, int(img.width * scale + 0.5)), std::max(1, int(img.height * scale + 0.5))};
}

std::string img(const std::string& src, const std::string& cls, const std::string& alt, bool lazy = false) {
  return "<img class=\"" + cls + "\" alt=\"" + escape(alt) + "\" src=\"" + url_attribute(src) + "\"" + (lazy ? " loading=\"lazy\"" : "") +
         ">";
}

// A thumbnail that shows its full-size image when clicked (a link too, for a new tab).
std::string thumb(const std::string& small, const std::string& full, const std::string& caption, const std::string& name) {
  if (small.empty()) return "<figure><div class=\"none\">no " + escape(caption) + "</div><figcaption>" + escape(caption) + "</figcaption></figure>";
  return "<figure><a class=\"thumb\" href=\"" + url_attribute(full.empty() ? small : full) + "\" title=\"" + escape(name) + ", " +
         escape(caption) + ": full size\">" + img(small, "t", caption) + "</a><figcaption>" + escape(caption) + "</figcaption></figure>";
}

const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 24px; color: #222; background: #fafafa; }
h1 { font-size: 20px; margin: 0 0 4px; }
.summary { margin: 0 0 12px; font-size: 15px; }
.summary span { display: inline-block; padding: 2px 10px; border-radius: 10px; margin: 0 6px 4px 0; color: #fff; background: #777; }
.case { background: #fff; border: 1px solid #ddd; border-left: 6px solid #888; border-radius: 4px; padding: 12px 16px; margin: 0 0 16px; }
.case h2 { font-size: 16px; margin: 0 0 6px; font-family: ui-monospace, monospace; word-break: break-all; }
.badge { font: bold 12px system-ui; padding: 2px 8px; border-radius: 8px; color: #fff; margin-right: 8px; vertical-align: middle; background: #777; }
.fail, .error, .missing, .unused, .new.problem { border-left-color: #c62828; }
.fail .badge, .error .badge, .missing .badge, .unused .badge, .new.problem .badge, span.problem { background: #c62828; }
.warn { border-left-color: #ef8f00; } .warn .badge, span.warn { background: #ef8f00; }
.pass { border-left-color: #2e7d32; } .pass .badge, span.pass { background: #2e7d32; }
.new, .updated, .approved, .pruned { border-left-color: #1565c0; } .new .badge, .updated .badge, .approved .badge, .pruned .badge, span.done { background: #1565c0; }
.decided { color: #555; font-size: 13px; }
.tabs { margin: 10px 0 6px; } .tabs button { font: 13px system-ui; padding: 3px 10px; margin-right: 4px; border: 1px solid #bbb; background: #f4f4f4; border-radius: 4px; cursor: pointer; }
.tabs button.on { background: #333; color: #fff; border-color: #333; }
.row { display: flex; gap: 12px; flex-wrap: wrap; }
.view[hidden] { display: none; }
figure { margin: 0; } figcaption { font-size: 12px; color: #555; margin-top: 2px; max-width: 240px; word-break: break-all; }
a.thumb img { display: block; border: 1px solid #ccc; background: #eee; cursor: zoom-in; }
.full { display: block; max-width: 100%; image-rendering: pixelated; border: 1px solid #ccc; background: #eee; }
.wipe { position: relative; display: inline-block; max-width: 100%; cursor: ew-resize; touch-action: none; user-select: none; --w: 50%; }
.wipe img { display: block; max-width: 100%; image-rendering: pixelated; pointer-events: none; }
.wipe img.top { position: absolute; left: 0; top: 0; width: 100%; height: 100%; clip-path: inset(0 calc(100% - var(--w)) 0 0); }
.wipe .bar { position: absolute; top: 0; bottom: 0; left: var(--w); width: 2px; margin-left: -1px; background: #ff2d95; pointer-events: none; }
.wipe-range { display: block; width: 320px; max-width: 100%; margin-top: 4px; }
.flip { position: relative; display: inline-block; max-width: 100%; cursor: pointer; user-select: none; }
.flip img { display: block; max-width: 100%; image-rendering: pixelated; }
.flip img.b { position: absolute; left: 0; top: 0; width: 100%; height: 100%; opacity: 0; } .flip.on img.b { opacity: 1; }
.label { font-size: 12px; color: #555; margin-top: 2px; }
.none { width: 160px; height: 90px; display: flex; align-items: center; justify-content: center; color: #888; border: 1px dashed #bbb; font-size: 12px; }
table { border-collapse: collapse; font-size: 13px; margin-top: 8px; }
td { padding: 1px 12px 1px 0; vertical-align: top; } td:first-child { color: #555; }
.triggered { color: #c62828; font-weight: bold; }
.legend { font-size: 12px; color: #555; margin-bottom: 16px; }
.legend i { display: inline-block; width: 10px; height: 10px; margin: 0 3px 0 10px; vertical-align: middle; }
details.passes { background: #fff; border: 1px solid #ddd; border-left: 6px solid #2e7d32; border-radius: 4px; padding: 8px 16px; }
details.passes summary { cursor: pointer; font-weight: bold; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; margin-top: 10px; }
dialog { padding: 8px; border: 1px solid #888; max-width: 96vw; max-height: 96vh; overflow: auto; }
dialog img { display: block; image-rendering: pixelated; }
dialog p { margin: 0 0 6px; font-size: 13px; }
)";

// Tabs switch a case's view; the wipe follows the pointer or its range; the flip alternates
// on click, hover and the A key (over it); a thumbnail opens its full-size image in a dialog.
const char* kScript = R"(
for (const sec of document.querySelectorAll('.case')) {
  const buttons = sec.querySelectorAll('.tabs button');
  for (const b of buttons) b.addEventListener('click', () => {
    for (const x of buttons) x.classList.toggle('on', x === b);
    for (const v of sec.querySelectorAll('.view')) v.hidden = v.dataset.view !== b.dataset.view;
  });
}
for (const w of document.querySelectorAll('.wipe')) {
  const range = w.parentNode.querySelector('.wipe-range');
  const set = pct => { pct = Math.max(0, Math.min(100, pct)); w.style.setProperty('--w', pct + '%'); range.value = pct; };
  const at = e => { const r = w.getBoundingClientRect(); set((e.clientX - r.left) / r.width * 100); };
  w.addEventListener('pointerdown', e => { w.setPointerCapture(e.pointerId); at(e); });
  w.addEventListener('pointermove', e => { if (w.hasPointerCapture(e.pointerId)) at(e); });
  range.addEventListener('input', () => set(Number(range.value)));
}
for (const f of document.querySelectorAll('.flip')) {
  const label = f.parentNode.querySelector('.label');
  const show = on => { f.classList.toggle('on', on); label.textContent = on ? 'showing: actual' : 'showing: expected'; };
  f.addEventListener('click', () => show(!f.classList.contains('on')));
  f.addEventListener('mouseenter', () => show(!f.classList.contains('on')));
  f.addEventListener('mouseleave', () => show(!f.classList.contains('on')));
}
document.addEventListener('keydown', e => {
  if (e.key !== 'a' && e.key !== 'A') return;
  for (const f of document.querySelectorAll('.flip:hover')) f.click();
});
const dialog = document.getElementById('full');
for (const a of document.querySelectorAll('a.thumb')) a.addEventListener('click', e => {
  e.preventDefault();
  dialog.querySelector('img').src = a.href;
  dialog.querySelector('p').textContent = a.title + ' (click or Esc to close)';
  dialog.showModal();
});
dialog.addEventListener('click', () => dialog.close());
)";

std::string thresholds_text(const CompareOptions& options) {
  if (options.metric == Metric::Flip) {
    const FlipLimits l = options.flip.any() ? options.flip : kFlipDefaults;
    std::string text = "FLIP at " + num(options.ppd) + " pixels per degree; fails when";
    const char* sep = " ";
    if (l.mean != std::numeric_limits<double>::infinity()) text += sep + std::string("the mean is over ") + num(l.mean), sep = ", or ";
    if (l.median != std::numeric_limits<double>::infinity()) text += sep + std::string("the weighted median is over ") + num(l.median), sep = ", or ";
    if (l.max != std::numeric_limits<double>::infinity()) text += sep + std::string("the max is over ") + num(l.max);
    return text;
  }
  const Thresholds& t = options.thresholds;
  return "fail " + num(t.fail) + " (" + num(t.fail * 255) + " steps of 255), failpercent " + num(t.fail_percent) + "%, hardfail " +
         num(t.hard_fail) + ", allowfailures " + std::to_string(t.allow_failures) + "; warn " + num(t.warn) + ", warnpercent " +
         num(t.warn_percent) + "%, hardwarn " + num(t.hard_warn) +
         (t.fail_relative > 0 ? ", failrelative " + num(t.fail_relative) : std::string()) +
         (t.warn_relative > 0 ? ", warnrelative " + num(t.warn_relative) : std::string()) +
         (options.antialias ? "; anti-aliased pixels excused" : "") +
         (options.shift > 0 ? "; shift tolerance " + std::to_string(options.shift) + " px" : "");
}

std::string numbers_table(const CompareStats& s) {
  std::string html = "<table><tr><td>size</td><td>" + std::to_string(s.width) + "x" + std::to_string(s.height) + ", " +
                     std::to_string(s.channels) + " channels</td></tr>";
  html += "<tr><td>mean / RMS error</td><td>" + num(s.mean_error) + " / " + num(s.rms_error) + "</td></tr>";
  html += "<tr><td>PSNR</td><td>" + num(s.psnr) + " dB</td></tr>";
  html += "<tr><td>max error</td><td>" + num(s.max_error) + " (" + num(s.max_error * 255) + " steps) at (" + std::to_string(s.max_x) +
          ", " + std::to_string(s.max_y) + ", channel " + std::to_string(s.max_c) + ")</td></tr>";
  html += "<tr><td>pixels over warn / fail</td><td>" + std::to_string(s.warn_pixels) + " / " + std::to_string(s.fail_pixels) + " of " +
          std::to_string(s.pixels) + "</td></tr>";
  if (s.antialiased || s.shifted || s.ignored)
    html += "<tr><td>excused</td><td>" + std::to_string(s.antialiased) + " anti-aliased, " + std::to_string(s.shifted) +
            " shift-matched, " + std::to_string(s.ignored) + " ignored</td></tr>";
  if (s.flip)
    html += "<tr><td>FLIP at " + num(s.flip_ppd) + " px/°</td><td>mean " + num(s.flip->mean) + ", weighted median " +
            num(s.flip->weighted_median) + " (quartiles " + num(s.flip->weighted_q1) + ", " + num(s.flip->weighted_q3) + "), max " +
            num(s.flip->max) + "</td></tr>";
  for (const RuleOutcome& r : s.rules)
    html += "<tr><td>" + escape(r.rule) + "</td><td" + (r.triggered ? " class=\"triggered\"" : "") + ">" +
            (r.triggered ? std::string(to_string(r.level)) + ": " : std::string("ok: ")) + escape(r.detail) + "</td></tr>";
  return html + "</table>\n";
}

// A case that needs a look: open, with its views.
std::string case_section(const ReportCase& c) {
  const ReportCase::Files& f = c.files;
  std::string html = "<section id=\"" + id_attribute(c.name) + "\" class=\"case " + c.status + (is_problem(c) ? " problem" : "") +
                     "\"><h2><span class=\"badge\">" + escape(c.status) + "</span>" + escape(c.name) + "</h2>\n<div>" +
                     escape(c.message) + "</div>\n";
  if (!c.decided_by.empty() || c.alternates > 0)
    html += "<div class=\"decided\">" + (c.decided_by.empty() ? std::string() : "judged against " + escape(c.decided_by)) +
            (c.alternates > 0 ? std::string(c.decided_by.empty() ? "" : "; ") + "the golden has " + std::to_string(c.alternates) +
                                    " approved alternate" + (c.alternates == 1 ? "" : "s")
                              : "") +
            "</div>\n";
  const bool both = !f.expected.empty() && !f.actual.empty();
  html += "<div class=\"tabs\"><button class=\"on\" data-view=\"side\">side by side</button>";
  if (both) html += "<button data-view=\"wipe\">slider</button><button data-view=\"flip\">flip</button>";
  if (!f.heat.empty()) html += "<button data-view=\"heat\">heat map</button>";
  html += "</div>\n<div class=\"view row\" data-view=\"side\">" + thumb(f.expected_thumb, f.expected, "expected", c.name) +
          thumb(f.actual_thumb, f.actual, "actual", c.name) +
          (f.heat.empty() ? std::string() : thumb(f.heat_thumb, f.heat, "difference", c.name)) +
          "</div>\n";
  if (both) {
    html += "<div class=\"view\" data-view=\"wipe\" hidden><div class=\"wipe\">" + img(f.expected, "base", "expected", true) +
            img(f.actual, "top", "actual", true) +
            "<div class=\"bar\"></div></div><input class=\"wipe-range\" type=\"range\" min=\"0\" max=\"100\" step=\"0.1\" value=\"50\" "
            "aria-label=\"expected to actual\"><div class=\"label\">drag: expected on the right, actual on the left of the line</div></div>\n";
    html += "<div class=\"view\" data-view=\"flip\" hidden><div class=\"flip\">" + img(f.expected, "a", "expected", true) +
            img(f.actual, "b", "actual", true) + "</div><div class=\"label\">showing: expected</div></div>\n";
  }
  if (!f.heat.empty()) html += "<div class=\"view\" data-view=\"heat\" hidden>" + img(f.heat, "full", "heat map", true) + "</div>\n";
  if (c.stats) html += numbers_table(*c.stats);
  return html + "</section>\n";
}

}  // namespace

fs::path report_images_folder(const fs::path& path) {
  if (path.extension() == ".html") return path.parent_path() / (path.stem().string() + "-images");
  return path / "images";
}

ReportWriter::ReportWriter(Outputs& outputs, const fs::path& path) : outputs_(outputs), images_(report_images_folder(path)) {
  if (path.extension() == ".html") {
    file_ = path;
    images_rel_ = path.stem().string() + "-images/";
    outputs_.plan(file_);
  } else {
    // A folder for index.html: the folder the command was given, made if it is missing.
    std::error_code ec;
    if (!path.empty() && !fs::exists(path, ec)) fs::create_directories(path, ec);
    if (ec) throw FileError(path.string() + ": cannot create the report folder: " + ec.message());
    if (!path.empty() && !fs::is_directory(path, ec))
      throw FileError(path.string() + ": is " + describe_path(path) + ", not a folder or a .html file for the report");
    file_ = path / "index.html";
    images_rel_ = "images/";
    outputs_.plan(file_, path);
  }
  if (fs::is_symlink(images_))
    throw FileError(images_.string() + ": is a link; the report's images are written only into a folder of its own");
  if (const PathKind kind = path_kind(images_); kind != PathKind::Missing && kind != PathKind::Folder)
    throw FileError(images_.string() + ": the report's images go there, and it is " + describe_path(images_) + ", not a folder");
  was_marked_ = path_kind(images_ / kReportImagesMark) == PathKind::RegularFile;
  if (was_marked_) {  // the runs reports began here; a mark without any is an earlier version's
    const FileBytes mark = read_file(images_ / kReportImagesMark, "report mark", 1 << 20);
    const std::string text(mark.bytes.begin(), mark.bytes.end());
    for (std::size_t at = 0; (at = text.find("\nrun r", at)) != std::string::npos; ++at) {
      const std::size_t end = text.find('\n', at + 1);
      const std::string run = text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5);
      if (run.size() > 1 && run.size() <= 10 && run.find_first_not_of("0123456789", 1) == std::string::npos && run[1] != '0') begun_.insert(run);
    }
    unnumbered_ = begun_.empty();
  }
  run_ = free_run_prefix(images_, begun_);
  made_folder_ = path_kind(images_) == PathKind::Missing;
}

ReportWriter::~ReportWriter() {
  if (finished_) return;
  for (const std::string& name : written_) {
    if (name == kReportImagesMark && was_marked_) continue;
    try {
      outputs_.remove(images_ / name, images_);
    } catch (const FileError&) {  // left as it is; the run's own error is the one said
    }
  }
  std::error_code ec;
  if (made_folder_) fs::remove(images_, ec);  // only while empty
}

std::string ReportWriter::write_image(const std::string& name, std::span<const std::uint8_t> bytes) {
  if (written_.empty()) {  // the mark first: a report stopped part way is still no folder of renders
    const fs::path mark = images_ / kReportImagesMark;
    outputs_.plan(mark, fs::absolute(file_).parent_path());
    std::set<std::string> runs = begun_;
    runs.insert(run_.substr(0, run_.size() - 1));
    outputs_.write(mark, mark_text(runs));
    written_.insert(kReportImagesMark);
  }
  const fs::path target = images_ / name;
  outputs_.plan(target, fs::absolute(file_).parent_path());
  outputs_.write(target, bytes);
  written_.insert(name);
  return images_rel_ + name;
}

void ReportWriter::add_images(ReportCase& c, const Image& expected, std::span<const std::uint8_t> expected_bytes, const Image& actual,
                              std::span<const std::uint8_t> actual_bytes, const Image& heat, const fs::path& golden_file,
                              const fs::path& render_file) {
  char number[16];
  std::snprintf(number, sizeof number, "%04d-", next_++);
  const std::string prefix = run_ + number;
  const auto small = [&](const Image& image, const char* what) {
    const auto [w, h] = thumb_size(image);
    const Image t = w == image.width && h == image.height ? image : downscale(image, w, h, Encoding::Srgb);
    return write_image(prefix + std::string(what) + "-thumb.png", encode_png(t, {.compression = 9}));
  };
  const auto full = [&](const Image& image, std::span<const std::uint8_t> bytes, const char* what) {
    if (is_png(bytes)) return write_image(prefix + std::string(what) + ".png", bytes);
    return write_image(prefix + std::string(what) + ".png", encode_png(image));  // a format no browser shows
  };
  ReportCase::Files& f = c.files;
  if (c.status == "pass" || c.status == "warn") {
    const Image& shown = actual.width ? actual : expected;
    if (!shown.width) return;
    f.actual_thumb = small(shown, "actual");
    const fs::path in_place = !render_file.empty() ? render_file : golden_file;
    const fs::path from = file_.parent_path().empty() ? fs::path(".") : file_.parent_path();
    if (!in_place.empty()) f.actual = fs::relative(fs::absolute(in_place), fs::absolute(from)).generic_string();
    return;
  }
  if (expected.width) f.expected = full(expected, expected_bytes, "expected"), f.expected_thumb = small(expected, "expected");
  if (actual.width) f.actual = full(actual, actual_bytes, "actual"), f.actual_thumb = small(actual, "actual");
  if (heat.width) f.heat = full(heat, {}, "heat"), f.heat_thumb = small(heat, "heat");
}

void ReportWriter::finish(std::vector<ReportCase> cases, const CompareOptions& options, const std::string& title,
                          const std::vector<std::pair<std::string, std::string>>& counts) {
  std::stable_sort(cases.begin(), cases.end(), [](const ReportCase& a, const ReportCase& b) { return rank(a) < rank(b); });
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) + "</title><style>" +
                     kStyle + "</style></head><body>\n";
  html += "<h1>" + escape(title) + "</h1>\n<p class=\"summary\">";
  for (const auto& [text, cls] : counts) html += "<span class=\"" + cls + "\">" + escape(text) + "</span>";
  html += "</p>\n";
  html += "<p class=\"legend\">Thresholds: " + escape(thresholds_text(options)) + ".<br>" +
          (options.metric == Metric::Flip
               ? std::string("Heat map: the FLIP error of each pixel, in magma:<i style=\"background:#000004\"></i>none, "
                             "<i style=\"background:#b63679\"></i>0.5, <i style=\"background:#fcfdbf\"></i>1.")
               : std::string("Heat map: a faded copy of the expected image;<i style=\"background:#ffd900\"></i>small to"
                             "<i style=\"background:#ff0000\"></i>large differences,<i style=\"background:#1accE6\"></i>anti-aliasing,"
                             "<i style=\"background:#3359ff\"></i>shift-matched,<i style=\"background:#a58ad0\"></i>ignored,"
                             "<i style=\"background:#ff00ff\"></i>NaN or infinity.")) +
          "<br>Click a thumbnail for the full-size image; the slider wipes from "
          "the expected image to the actual one; the flip alternates them (click, hover, or A over it).</p>\n";
  std::string passes;
  int folded = 0;
  for (const ReportCase& c : cases) {
    if (rank(c) < 3) {
      html += case_section(c);
      continue;
    }
    ++folded;
    passes += "<figure id=\"" + id_attribute(c.name) + "\">" +
              (c.files.actual_thumb.empty() ? "<div class=\"none\">no image</div>"
                                            : "<a class=\"thumb\" href=\"" + url_attribute(c.files.actual.empty() ? c.files.actual_thumb : c.files.actual) +
                                                  "\" title=\"" + escape(c.name) + ": full size\">" + img(c.files.actual_thumb, "t", c.name, true) + "</a>") +
              "<figcaption>" + escape(c.name) + (c.decided_by.empty() ? "" : " (against " + escape(c.decided_by) + ")") +
              "</figcaption></figure>\n";
  }
  if (folded)
    html += "<details class=\"passes\"><summary>" + std::to_string(folded) + " passed</summary><div class=\"grid\">\n" + passes +
            "</div></details>\n";
  html += "<dialog id=\"full\"><p></p><img alt=\"full size\"></dialog>\n<script>" + std::string(kScript) + "</script>\n</body></html>\n";
  outputs_.write(file_, html);
  finished_ = true;
  // The images of the runs earlier reports began here (the mark says which; a mark of an
  // earlier version's, the unnumbered names), that this one did not write. A user's file is
  // never one of them, whatever its name: no report began its run.
  std::error_code ec;
  for (auto it = fs::directory_iterator(images_, ec); was_marked_ && !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string(), run = run_of(name);
    std::error_code kind;
    const bool earlier = run.empty() ? unnumbered_ : begun_.count(run) > 0;
    if (!written_.count(name) && earlier && is_report_image_name(name) && it->symlink_status(kind).type() == fs::file_type::regular)
      outputs_.remove(it->path(), images_);
  }
  // The mark names this run alone now: the others' images are gone.
  if (written_.count(kReportImagesMark) || was_marked_) outputs_.write(images_ / kReportImagesMark, mark_text({run_.substr(0, run_.size() - 1)}));
}

namespace {

// Text for XML: the five characters escaped; tab, newline and carriage return as character
// references (kept exactly, in attributes too); other control characters, which XML 1.0
// cannot hold, and bytes that are not UTF-8 (a name in another encoding) as U+FFFD.
std::string xml_escape(const std::string& text) {
  std::string out;
  for (unsigned char c : valid_utf8(text)) {  // bytes of UTF-8 sequences (>= 0x80) pass as they are
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += c < 0x20 || c == 0x7f ? std::string("\xEF\xBF\xBD") : std::string(1, char(c));
    }
  }
  return out;
}

std::string statistics_text(const CompareStats& st) {
  char buf[480];
  std::snprintf(buf, sizeof buf,
                "%dx%d, %d channels; %zu pixels over the fail threshold, %zu over the warn threshold; max error %.6g at (%d, %d); "
                "mean error %.6g, RMS %.6g, PSNR %.4g dB",
                st.width, st.height, st.channels, st.fail_pixels, st.warn_pixels, st.max_error, st.max_x, st.max_y, st.mean_error, st.rms_error,
                st.psnr);
  std::string text = buf;
  if (st.flip) {
    std::snprintf(buf, sizeof buf, "; FLIP at %.4g pixels per degree: mean %.6f, weighted median %.6f, weighted quartiles %.6f and %.6f, max %.6f",
                  st.flip_ppd, st.flip->mean, st.flip->weighted_median, st.flip->weighted_q1, st.flip->weighted_q3, st.flip->max);
    text += buf;
  }
  return text;
}

// The <failure type> of each kind of work left.
std::string failure_type(const ReportCase& c) {
  if (c.status == "new") return "missing-golden";
  if (c.status == "missing") return "no-render";
  return c.status;  // "fail", "unused"
}

}  // namespace

std::string junit_xml(const std::vector<ReportCase>& cases, const std::string& suite, const fs::path& report, double seconds) {
  int failures = 0, errors = 0, skipped = 0;
  for (const ReportCase& c : cases) {
    if (c.skipped) ++skipped;
    else if (c.status == "error") ++errors;
    else if (is_problem(c)) ++failures;
  }
  char time[32];
  std::snprintf(time, sizeof time, "%.3f", seconds);
  const std::string counts = " tests=\"" + std::to_string(cases.size()) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" +
                             std::to_string(errors) + "\"";
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"kaiten verify\"" + counts + " time=\"" + time + "\">\n";
  xml += "  <testsuite name=\"" + xml_escape(suite) + "\"" + counts + " skipped=\"" + std::to_string(skipped) + "\" time=\"" + time + "\">\n";
  for (const ReportCase& c : cases) {
    xml += "    <testcase classname=\"kaiten.verify\" name=\"" + xml_escape(c.name) + "\" time=\"0\"";
    if (c.skipped) {
      xml += ">\n      <skipped message=\"" + xml_escape(c.message) + "\"/>\n    </testcase>\n";
      continue;
    }
    if (!is_problem(c) && c.status != "warn") {
      if (c.status == "pass" && c.decided_by.empty()) {
        xml += "/>\n";
      } else {  // what an update did, or the alternate that passed
        xml += ">\n      <system-out>" + xml_escape(c.message) + "</system-out>\n    </testcase>\n";
      }
      continue;
    }
    xml += ">\n";
    std::string body = c.message;
    if (c.stats) body += "\n" + statistics_text(*c.stats);
    if (!report.empty()) body += std::string(c.stats ? "\nheat map: " : "\nreport: ") + report.string() + "#" + c.name;
    if (c.status == "error") xml += "      <error type=\"unreadable\" message=\"" + xml_escape(c.message) + "\">" + xml_escape(body) + "</error>\n";
    else if (is_problem(c)) xml += "      <failure type=\"" + failure_type(c) + "\" message=\"" + xml_escape(c.message) + "\">" + xml_escape(body) + "</failure>\n";
    else xml += "      <system-out>" + xml_escape("warning: " + body) + "</system-out>\n";
    xml += "    </testcase>\n";
  }
  return xml + "  </testsuite>\n</testsuites>\n";
}

}  // namespace kaiten
