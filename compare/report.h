// The verification report: an HTML page and a folder of its images beside it, written as
// the cases are judged (so a verify of thousands of images holds one case's images at a
// time) and linked, never inlined.
//
// Cases that need work come first, each open: its images side by side (small thumbnails;
// a click shows one at full size), a slider that wipes from the expected image to the
// actual one, a flip that alternates them in place (click, hover or the A key), the heat
// map at full size, the rule that decided it and the numbers. Written and skipped cases
// follow, then passing cases, folded into one list of thumbnails.
//
// Files: a report `R.html` keeps its images in `R-images/`; a report folder `R` gets
// `R/index.html` and `R/images/`. The images folder holds kReportImagesMark, so that no
// verify takes its images for renders or goldens (images_under skips it). A case that did not pass gets full-size copies of its
// golden, its render and its heat map; a passing case a thumbnail, linked to its render's
// file where it has one (else its golden's) where it lies. Each run names its images by a
// run number of its own (rN-0000-expected.png), one no file in the folder has yet: the page an
// earlier report wrote keeps showing its own images until this run's page replaces it, so a
// report killed part way never shows one run's images under another's cases. The mark lists
// the runs reports began in the folder; once the page is written, the images of those runs
// that this one did not write are removed, and no other file, whatever its name (a user's
// r1-0000-heat.png in a folder a report then took is no report's).
#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "compare.h"
#include "../renderer/io/files.h"
#include "../renderer/io/html.h"

namespace kaiten {

inline constexpr const char* kReportImagesMark = ".kaiten_report";

// The images folder of a report at `path` (a .html file, or a folder for index.html).
std::filesystem::path report_images_folder(const std::filesystem::path& path);

struct ReportCase {
  std::string name;      // the relative path of the image
  // "pass", "warn", "fail", "new" (no golden; written by an update or not), "updated" (a
  // failing golden rewritten), "approved" (a new alternate written), "missing" (a golden no
  // render stands for), "pruned" (such a golden removed), "unused" (listed), "error"
  std::string status;
  std::string message;   // one line for people
  std::optional<CompareStats> stats;
  std::string decided_by;  // the golden file the render was judged against, when it has alternates
  int alternates = 0;      // the golden's approved alternates
  bool written = false;    // "new", and an update wrote it as a golden: done, not work left
  bool skipped = false;    // "new", and the request skips a missing golden
  // The report's files of the case, relative to the page ("" where there is none).
  struct Files {
    std::string expected, actual, heat;                     // full size
    std::string expected_thumb, actual_thumb, heat_thumb;   // thumbnails
  } files;
};

// Whether the case is work left (a JUnit failure or error, a failed run).
bool is_problem(const ReportCase& c);

// A JUnit XML report (the format GitLab, Jenkins and GitHub Actions' test reporters read):
// one <testcase> per image, a <failure> for a failing, new or missing one with the
// statistics in its message (each kind with its own type), an <error> for one that cannot
// be read, <skipped> for a missing golden the request skips. `report` is the HTML report's
// file (empty: none), which each failure points to for its heat map.
std::string junit_xml(const std::vector<ReportCase>& cases, const std::string& suite, const std::filesystem::path& report,
                      double seconds);

class ReportWriter {
 public:
  // Plans the page before the work: `path` is a .html file, or a folder (made if missing)
  // that receives index.html. Throws FileError.
  ReportWriter(Outputs& outputs, const std::filesystem::path& path);
  // A report that did not finish (its run failed: a full disk, an image it cannot write)
  // takes its own images away again, and its mark where it made the folder's; the earlier
  // page, if any, stays whole.
  ~ReportWriter();
  ReportWriter(const ReportWriter&) = delete;
  ReportWriter& operator=(const ReportWriter&) = delete;
  const std::filesystem::path& file() const { return file_; }
  const std::filesystem::path& images_folder() const { return images_; }

  // The case's images written now: for a case that did not pass, full-size copies (the
  // golden's and the render's bytes as they are, the heat map encoded) and thumbnails; for a
  // passing one a thumbnail, linked to `render_file` (else `golden_file`) in place. Empty
  // images and empty byte spans are left out. Throws FileError.
  void add_images(ReportCase& c, const Image& expected, std::span<const std::uint8_t> expected_bytes, const Image& actual,
                  std::span<const std::uint8_t> actual_bytes, const Image& heat, const std::filesystem::path& golden_file,
                  const std::filesystem::path& render_file);
  // The page, and the earlier report's images this one did not write removed. Throws FileError.
  // `counts` is the summary, as ("3 failed", "problem") chips: the text, and the class that
  // colours it (problem, done, warn, pass, or empty).
  void finish(std::vector<ReportCase> cases, const CompareOptions& options, const std::string& title,
              const std::vector<std::pair<std::string, std::string>>& counts);

 private:
  std::string write_image(const std::string& name, std::span<const std::uint8_t> bytes);
  Outputs& outputs_;
  std::filesystem::path file_, images_;
  std::string images_rel_;          // the images folder as the page links it
  std::set<std::string> written_;   // file names written into images_
  std::string run_;                 // "r3-": the prefix of this run's image names
  bool was_marked_ = false;         // the folder held a report's mark before
  std::set<std::string> begun_;     // the runs its mark says reports began there ("r1", "r2")
  bool unnumbered_ = false;         // a mark of a version before run numbers: its unnumbered names are a report's
  bool made_folder_ = false;        // the images folder was not there: this run makes it
  bool finished_ = false;
  int next_ = 0;
};

}  // namespace kaiten
