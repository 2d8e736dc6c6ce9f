#include "report.h"

#include <algorithm>
#include <cstdio>

#include "renderer/io/json.h"

namespace kaiten {

namespace {

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned n = unsigned(bytes[i]) << 16 | (i + 1 < bytes.size() ? unsigned(bytes[i + 1]) << 8 : 0u) |
                       (i + 2 < bytes.size() ? unsigned(bytes[i + 2]) : 0u);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

std::string escape(const std::string& s) { return html_escape(s); }

std::string img_tag(const Image& img, const std::string& cls, const std::string& alt) {
  if (img.width == 0) return "<div class=\"none\">no " + escape(alt) + "</div>";
  return "<img class=\"" + cls + "\" alt=\"" + escape(alt) + "\" src=\"data:image/png;base64," +
         base64(encode_png(img, {.compression = 6})) + "\">";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int rank(const std::string& status) {  // failures first
  if (status == "fail" || status == "error" || status == "missing") return 0;
  if (status == "new") return 1;
  if (status == "warn") return 2;
  if (status == "updated") return 3;
  return 4;
}

const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 24px; color: #222; background: #fafafa; }
h1 { font-size: 20px; margin: 0 0 4px; }
.summary { margin: 0 0 16px; font-size: 15px; }
.summary span { display: inline-block; padding: 2px 10px; border-radius: 10px; margin-right: 6px; color: #fff; }
.case { background: #fff; border: 1px solid #ddd; border-left: 6px solid #888; border-radius: 4px; padding: 12px 16px; margin: 0 0 16px; }
.case h2 { font-size: 16px; margin: 0 0 6px; font-family: ui-monospace, monospace; }
.badge { font: bold 12px system-ui; padding: 2px 8px; border-radius: 8px; color: #fff; margin-right: 8px; vertical-align: middle; }
.fail, .error, .missing { border-left-color: #c62828; } .fail .badge, .error .badge, .missing .badge, span.fail { background: #c62828; }
.warn { border-left-color: #ef8f00; } .warn .badge, span.warn { background: #ef8f00; }
.pass { border-left-color: #2e7d32; } .pass .badge, span.pass { background: #2e7d32; }
.new, .updated { border-left-color: #1565c0; } .new .badge, .updated .badge, span.new { background: #1565c0; }
.images { display: flex; gap: 12px; flex-wrap: wrap; margin: 8px 0; }
figure { margin: 0; } figcaption { font-size: 12px; color: #555; margin-top: 2px; }
figure img { display: block; max-width: 420px; image-rendering: pixelated; border: 1px solid #ccc; background: #eee; }
.swap { position: relative; cursor: pointer; }
.swap .actual { display: none; }
.swap:hover .expected, .swap.flipped .expected { display: none; }
.swap:hover .actual, .swap.flipped .actual { display: block; }
.swap.flipped:hover .expected { display: block; } .swap.flipped:hover .actual { display: none; }
.none { width: 200px; height: 120px; display: flex; align-items: center; justify-content: center; color: #888; border: 1px dashed #bbb; }
table { border-collapse: collapse; font-size: 13px; margin-top: 6px; }
td { padding: 1px 12px 1px 0; vertical-align: top; } td:first-child { color: #555; }
.triggered { color: #c62828; font-weight: bold; }
.legend { font-size: 12px; color: #555; margin-bottom: 16px; }
.legend i { display: inline-block; width: 10px; height: 10px; margin: 0 3px 0 10px; vertical-align: middle; }
)";

}  // namespace

void write_report(Outputs& outputs, const std::filesystem::path& file, std::vector<ReportCase> cases,
                  const CompareOptions& options, const std::string& title) {
  std::stable_sort(cases.begin(), cases.end(), [](const ReportCase& a, const ReportCase& b) {
    return rank(a.status) < rank(b.status);
  });
  std::size_t counts[5] = {0, 0, 0, 0, 0};
  for (const auto& c : cases) counts[rank(c.status)]++;
  const Thresholds& t = options.thresholds;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) +
                     "</title><style>" + kStyle + "</style></head><body>\n";
  html += "<h1>" + escape(title) + "</h1>\n<p class=\"summary\">";
  html += "<span class=\"fail\">" + std::to_string(counts[0]) + " failed</span>";
  html += "<span class=\"new\">" + std::to_string(counts[1]) + " new</span>";
  html += "<span class=\"warn\">" + std::to_string(counts[2]) + " warned</span>";
  html += "<span class=\"pass\">" + std::to_string(counts[4] + counts[3]) + " passed or updated</span></p>\n";
  html += "<p class=\"legend\">Thresholds: fail " + num(t.fail) + " (" + num(t.fail * 255) + " steps of 255), failpercent " +
          num(t.fail_percent) + "%, hardfail " + num(t.hard_fail) + ", allowfailures " + std::to_string(t.allow_failures) +
          "; warn " + num(t.warn) + ", warnpercent " + num(t.warn_percent) + "%, hardwarn " + num(t.hard_warn) +
          (t.fail_relative > 0 ? ", failrelative " + num(t.fail_relative) : std::string()) +
          (t.warn_relative > 0 ? ", warnrelative " + num(t.warn_relative) : std::string()) +
          (options.antialias ? "; anti-aliased pixels excused" : "") +
          (options.shift > 0 ? "; shift tolerance " + std::to_string(options.shift) + " px" : "") +
          ".<br>Heat map: a faded copy of the expected image;<i style=\"background:#ffd900\"></i>small to"
          "<i style=\"background:#ff0000\"></i>large differences,<i style=\"background:#1accE6\"></i>anti-aliasing,"
          "<i style=\"background:#3359ff\"></i>shift-matched,<i style=\"background:#a58ad0\"></i>ignored,"
          "<i style=\"background:#ff00ff\"></i>NaN or infinity. "
          "Hover over (or click) the first image to see the actual one.</p>\n";
  for (const ReportCase& c : cases) {
    html += "<section id=\"" + escape(c.name) + "\" class=\"case " + c.status + "\"><h2><span class=\"badge\">" + escape(c.status) + "</span>" +
            escape(c.name) + "</h2>\n<div>" + escape(c.message) + "</div>\n<div class=\"images\">";
    if (c.expected.width && c.actual.width) {
      html += "<figure class=\"swap\" onclick=\"this.classList.toggle('flipped')\">" +
              img_tag(c.expected, "expected", "expected") + img_tag(c.actual, "actual", "actual") +
              "<figcaption>expected (hover or click: actual)</figcaption></figure>";
    } else {
      html += "<figure>" + img_tag(c.expected, "expected", "expected image") + "<figcaption>expected</figcaption></figure>";
    }
    html += "<figure>" + img_tag(c.actual, "actual", "actual image") + "<figcaption>actual</figcaption></figure>";
    if (c.heat.width) html += "<figure>" + img_tag(c.heat, "heat", "heat map") + "<figcaption>difference</figcaption></figure>";
    html += "</div>\n";
    if (c.stats) {
      const CompareStats& s = *c.stats;
      html += "<table><tr><td>size</td><td>" + std::to_string(s.width) + "x" + std::to_string(s.height) + ", " +
              std::to_string(s.channels) + " channels</td></tr>";
      html += "<tr><td>mean / RMS error</td><td>" + num(s.mean_error) + " / " + num(s.rms_error) + "</td></tr>";
      html += "<tr><td>PSNR</td><td>" + num(s.psnr) + " dB</td></tr>";
      html += "<tr><td>max error</td><td>" + num(s.max_error) + " (" + num(s.max_error * 255) + " steps) at (" +
              std::to_string(s.max_x) + ", " + std::to_string(s.max_y) + ", channel " + std::to_string(s.max_c) + ")</td></tr>";
      html += "<tr><td>pixels over warn / fail</td><td>" + std::to_string(s.warn_pixels) + " / " +
              std::to_string(s.fail_pixels) + " of " + std::to_string(s.pixels) + "</td></tr>";
      if (s.antialiased || s.shifted || s.ignored)
        html += "<tr><td>excused</td><td>" + std::to_string(s.antialiased) + " anti-aliased, " + std::to_string(s.shifted) +
                " shift-matched, " + std::to_string(s.ignored) + " ignored</td></tr>";
      for (const RuleOutcome& r : s.rules)
        html += "<tr><td>" + escape(r.rule) + "</td><td" + (r.triggered ? " class=\"triggered\"" : "") + ">" +
                (r.triggered ? std::string(to_string(r.level)) + ": " : std::string("ok: ")) + escape(r.detail) + "</td></tr>";
      html += "</table>\n";
    }
    html += "</section>\n";
  }
  html += "</body></html>\n";

  outputs.write(file, html);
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
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%dx%d, %d channels; %zu pixels over the fail threshold, %zu over the warn threshold; max error %.6g at (%d, %d); "
                "mean error %.6g, RMS %.6g, PSNR %.4g dB",
                st.width, st.height, st.channels, st.fail_pixels, st.warn_pixels, st.max_error, st.max_x, st.max_y, st.mean_error, st.rms_error,
                st.psnr);
  return buf;
}

}  // namespace

std::string junit_xml(const std::vector<ReportCase>& cases, const std::string& suite, const std::filesystem::path& report, double seconds) {
  int failures = 0, errors = 0;
  for (const ReportCase& c : cases) {
    if (c.status == "error") ++errors;
    else if (c.status == "fail" || c.status == "missing" || (c.status == "new" && !c.written)) ++failures;
  }
  char time[32];
  std::snprintf(time, sizeof time, "%.3f", seconds);
  const std::string counts = " tests=\"" + std::to_string(cases.size()) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" +
                             std::to_string(errors) + "\"";
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"kaiten verify\"" + counts + " time=\"" + time + "\">\n";
  xml += "  <testsuite name=\"" + xml_escape(suite) + "\"" + counts + " skipped=\"0\" time=\"" + time + "\">\n";
  for (const ReportCase& c : cases) {
    xml += "    <testcase classname=\"kaiten.verify\" name=\"" + xml_escape(c.name) + "\" time=\"0\"";
    const bool failed = (c.status == "fail" || c.status == "new" || c.status == "missing") && !c.written;
    if (c.written) {  // a new golden an update wrote: done
      xml += ">\n      <system-out>" + xml_escape(c.message) + "</system-out>\n    </testcase>\n";
      continue;
    }
    if (!failed && c.status != "error" && c.status != "warn") {
      xml += "/>\n";
      continue;
    }
    xml += ">\n";
    std::string body = c.message;
    if (c.stats) body += "\n" + statistics_text(*c.stats);
    if (!report.empty()) body += std::string(c.stats ? "\nheat map: " : "\nreport: ") + report.string() + "#" + c.name;
    if (c.status == "error") xml += "      <error type=\"unreadable\" message=\"" + xml_escape(c.message) + "\">" + xml_escape(body) + "</error>\n";
    else if (failed) xml += "      <failure type=\"" + c.status + "\" message=\"" + xml_escape(c.message) + "\">" + xml_escape(body) + "</failure>\n";
    else xml += "      <system-out>" + xml_escape("warning: " + body) + "</system-out>\n";
    xml += "    </testcase>\n";
  }
  return xml + "  </testsuite>\n</testsuites>\n";
}

std::filesystem::path plan_report(Outputs& outputs, const std::filesystem::path& path) {
  if (path.extension() == ".html") return outputs.plan(path), path;
  // A folder for index.html: the folder the command was given, made if it is missing.
  std::error_code ec;
  if (!path.empty() && !std::filesystem::exists(path, ec)) std::filesystem::create_directories(path, ec);
  if (ec) throw FileError(path.string() + ": cannot create the report folder: " + ec.message());
  if (!path.empty() && !std::filesystem::is_directory(path, ec))
    throw FileError(path.string() + ": is " + describe_path(path) + ", not a folder or a .html file for the report");
  const std::filesystem::path file = path / "index.html";
  outputs.plan(file, path);
  return file;
}

}  // namespace kaiten
