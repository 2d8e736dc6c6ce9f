// kaiten compare: verification, rendered images against golden images — the job behind
// `kaiten verify`, for any program to call.
//
// Goldens are a folder matched by relative path, or one golden file for one render. Each
// image becomes a case: pass, warn, fail (compare.h's rules), new (a render with no golden),
// error (an image that cannot be read), missing (a golden no render stands for, when the
// images came from folders or scenes), and with an update "updated" (a failing golden
// rewritten), a new one written, an alternate approved, or an unused golden pruned.
//
// A golden may have approved alternates beside it, NAME.alt1.png, NAME.alt2.png, ... (the
// same extension): a render passes when it passes against any of them, and its case says
// which one decided. An update rewrites the golden itself unless it is asked to add an
// alternate. Alternates belong to their golden: never a case, never unused on their own.
//
// An update writes a golden only from a render that decoded, only inside the golden folder,
// once, synced; a render that cannot be read never replaces a golden. Every file the job
// writes (goldens, the HTML and JUnit reports, FINGERPRINT) is checked before the first is
// written, through the one writer (renderer/io/files.h), and so is every golden it prunes.
//
// Tolerance presets: exact (the thresholds as given; by default not one 8-bit step),
// portable (one step on 0.1 % of the pixels, none past 1.5 steps: what another compiler or
// C library moves), auto (exact when the goldens' FINGERPRINT, in the golden folder itself,
// matches this build's, else portable: one above it is never read, since a folder above may
// be anyone's, /tmp say). A first update into an empty golden folder writes FINGERPRINT.
//
// A verify report goes where no verify takes its images for renders or goldens: neither its
// page nor its images folder inside a golden or renders folder, nor its images folder around
// one or holding an image given to compare.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "compare.h"
#include "../renderer/io/json.h"
#include "report.h"

namespace kaiten {

// One image to verify: its key into the golden folder, and its file or a function that
// renders it (as the PNG bytes a golden would hold) when its case is judged.
struct VerifyInput {
  std::string rel;
  std::filesystem::path path;
  std::function<FileBytes()> render;
};

enum class Tolerance { Exact, Portable, Auto };

struct VerifyRequest {
  // The golden folder (made by an update if missing), or one golden image for one input:
  // an existing file, or a missing name with an image extension (.png, ...).
  std::filesystem::path golden;
  std::vector<VerifyInput> inputs;     // verify_inputs() makes them from files and folders
  // A golden no input stands for is a "missing" case (true when the inputs came from
  // folders or scenes), only under this subfolder of the golden folder if one is given.
  bool report_missing = false;
  std::string missing_under;
  // Why a golden stands for no input, where the caller knows ("it names frame 90, but the
  // scene has 61 frames"), by its key: said in its case.
  std::map<std::string, std::string> no_input_because;
  // Only list the goldens no input stands for (under missing_under), as "unused" cases:
  // nothing is compared, rendered or written.
  bool unused = false;
  // With update: the goldens no input stands for (under missing_under) are removed, each
  // with its alternates, and said as "pruned" cases. A prune removes no more than the run
  // proves obsolete: it is refused, nothing written, when no render was found (a broken
  // render step looks so), when the renders were given as files (no folder shows which
  // goldens are unused), when more than prune_max goldens would go, and when a folder of the
  // renders was not looked into (unseen_folders: a verify report's images, or a link to a
  // folder, which is not followed): its goldens' renders may be there.
  bool prune = false;
  int prune_max = 5;
  std::vector<std::filesystem::path> unseen_folders;  // verify_inputs fills it
  // With update: a failing render is approved as a new alternate (NAME.altN.png, the next
  // free N) instead of replacing the golden.
  bool add_alternate = false;
  // A render with no golden is skipped, not failed (in the counts, the exit and JUnit).
  bool skip_missing_golden = false;
  // Set by verify() for a --golden that is one file (callers leave it): the golden folder is
  // then that file's, and the one input's key its name.
  bool one_golden_file = false;
  std::vector<std::filesystem::path> also_inputs;  // files the job reads besides the images: never written
  std::vector<std::filesystem::path> render_folders;  // folders the renders were found in: no report goes inside one
  Tolerance tolerance = Tolerance::Exact;
  // The thresholds given, and which of them the caller set: a preset fills in only the others.
  CompareOptions options;
  bool fail_set = false, failpercent_set = false, hardfail_set = false, warn_set = false;
  ImageLimits limits;
  int threads = 0;
  bool update = false;
  std::filesystem::path report;        // an HTML report: a .html file, or a folder for index.html
  std::filesystem::path junit;         // a JUnit XML report (a .xml file)
  std::string title;                   // of the HTML report
  std::string junit_suite;             // the JUnit report's suite name
  std::function<void(const ReportCase&)> on_case;      // each case as it is judged
  // Every case kept in VerifyResult::cases. The command line keeps them only for an HTML or
  // JUnit report, so that a verify of thousands of goldens holds one case at a time.
  bool keep_cases = true;
  std::function<void(const std::string&)> on_notice;   // "tolerance: portable (...)"
};

// Every case in one count (warned and skipped are parts of passed and missing_golden).
struct VerifyCounts {
  int passed = 0, warned = 0;  // passed, and of those the ones with warnings
  int failed = 0;              // over the thresholds, or another size
  int missing_golden = 0;      // a render with no golden, not written
  int skipped = 0;             // of missing_golden, those skip_missing_golden excuses
  int written = 0;             // goldens an update wrote: new, rewritten, or alternates
  int unreadable = 0;          // a render or golden that cannot be read, or a golden not written
  int no_render = 0;           // a golden no render stands for ("missing")
  int pruned = 0;              // such goldens an update with prune removed (not in no_render)
  int unused = 0;              // listed by an unused-goldens run
  // The cases that make the run fail.
  int problems() const { return failed + missing_golden - skipped + unreadable + no_render + unused; }
  Json to_json() const;
};

struct VerifyResult {
  std::vector<ReportCase> cases;      // every case (with keep_cases, or a report or JUnit asked for)
  VerifyCounts counts;
  std::filesystem::path report_file;   // the HTML report written (empty: none)
  // "verify: 3 passed (1 with warnings), 1 failed, 2 missing golden, 0 written, 0 unreadable"
  // (and ", N with no render", ", N pruned" when there are any)
  std::string summary;
};

// Whether the golden folder's FINGERPRINT says a first `verify --update` of it was stopped
// before it finished (some of its goldens may be missing).
bool first_update_unfinished(const std::filesystem::path& golden_root);

// The inputs of image files (keyed by their name) and folders (every image under them,
// keyed by its path relative to the folder; links never resolved into a key). Throws
// InputError for a path that is neither, a folder that is a verify report's images (its
// mark, report.h), or two images standing for one golden. Sets `any_folder` when one was a
// folder; adds the folders under them it does not look into (a report's images, a link to a
// folder) to `unseen_folders`.
std::vector<VerifyInput> verify_inputs(const std::vector<std::filesystem::path>& paths, bool& any_folder,
                                       std::vector<std::filesystem::path>* unseen_folders = nullptr);

// The images under a folder, keyed and sorted by their relative path (alternate goldens too);
// a verify report's images folder and a link to a folder under it are not looked into, and
// added to `skipped` if given. A render folder's contact sheet, sheet.png beside its
// manifest.json, is not an image of it. An image's name on anything but a regular file (a FIFO, a
// folder, a link that leads nowhere) is an image, whose reading then says what it is.
std::vector<VerifyInput> images_under(const std::filesystem::path& folder, std::vector<std::filesystem::path>* skipped = nullptr);

// "a/b.alt2.png" is an alternate of "a/b.png": its golden's key and its number (0: not an
// alternate).
struct AlternateName {
  std::string golden;
  int number = 0;
};
AlternateName alternate_of(const std::string& rel);
// "a/b.png", 3 -> "a/b.alt3.png".
std::string alternate_name(const std::string& rel, int number);

// A --golden that names one golden image rather than a folder: an existing regular file, or
// a missing path whose extension is an image format's.
bool golden_is_file(const std::filesystem::path& golden);

// The golden folder checked (for one golden file, its folder), and made when an update asks
// for one that is missing: the folders made, innermost first. Throws InputError (missing without an update, or not a
// folder), CommandError (cannot be made).
std::vector<std::filesystem::path> prepare_golden_folder(const std::filesystem::path& golden, bool update);
// The folders prepare_golden_folder made, removed again while they are empty: a verify that
// stops (nothing to compare, a bad mask) leaves no folder behind.
void unmake_golden_folder(const std::vector<std::filesystem::path>& made) noexcept;

// Runs the verification (the golden folder prepared first, as above). Throws InputError (a request that cannot be run), CommandError
// (exit 4: a file cannot be read or written; exit 2: nothing to compare), FileError.
VerifyResult verify(const VerifyRequest& request);

}  // namespace kaiten
