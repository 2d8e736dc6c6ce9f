// The verification report: one self-contained HTML page (images embedded as data URIs),
// failures first; for each case the expected, actual and heat-map images side by side
// (hover or click the first to swap expected and actual), the statistics and the
// thresholds used.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "renderer/compare.h"

namespace kaiten::cli {

struct ReportCase {
  std::string name;      // the relative path of the image
  std::string status;    // "fail", "warn", "pass", "new", "updated", "missing", "error"
  std::string message;   // one line for people
  std::optional<CompareStats> stats;
  Image expected, actual, heat;  // empty where there is none
};

// Writes `path` (a .html file, or a folder that receives index.html) atomically.
// Returns the file written. Throws ImageError when it cannot be written.
std::filesystem::path write_report(const std::filesystem::path& path, std::vector<ReportCase> cases,
                                   const CompareOptions& options, const std::string& title);

}  // namespace kaiten::cli
