// The verification report: one self-contained HTML page (images embedded as data URIs),
// failures first; for each case the expected, actual and heat-map images side by side
// (hover or click the first to swap expected and actual), the statistics and the
// thresholds used.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compare.h"
#include "../renderer/io/html.h"

namespace kaiten {

struct ReportCase {
  std::string name;      // the relative path of the image
  std::string status;    // "fail", "warn", "pass", "new", "updated", "missing", "error"
  std::string message;   // one line for people
  std::optional<CompareStats> stats;
  Image expected, actual, heat;  // empty where there is none
  bool written = false;  // "new", and --update wrote it as a golden: done, not work left
};

// A JUnit XML report (the format GitLab, Jenkins and GitHub Actions' test reporters read):
// one <testcase> per image, a <failure> for a failing, new or missing one with the
// statistics in its message, an <error> for one that cannot be read. `report` is the HTML
// report's file (empty: none), which each failure points to for its heat map.
std::string junit_xml(const std::vector<ReportCase>& cases, const std::string& suite, const std::filesystem::path& report,
                      double seconds);

// Plan the report's file before the work: `path` is a .html file, or a folder (made if
// missing) that receives index.html. Returns the file. Throws FileError.
std::filesystem::path plan_report(Outputs& outputs, const std::filesystem::path& path);
// Write the planned file through the command's writer. Throws FileError.
void write_report(Outputs& outputs, const std::filesystem::path& file, std::vector<ReportCase> cases,
                  const CompareOptions& options, const std::string& title);

}  // namespace kaiten
