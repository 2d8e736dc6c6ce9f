// `kaiten verify`: the command line of kaiten::verify (compare/verify.h), with the update
// workflow people know from the environment: KAITEN_UPDATE_GOLDENS=1 is --update, and in CI
// goldens are never written.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "arguments.h"
#include "compare/verify.h"
#include "diff_command.h"
#include "print.h"
#include "scenes/scene.h"
#include "sequence/scene_goldens.h"

namespace kaiten::cli {

namespace {

namespace fs = std::filesystem;

struct VerifyOptions {
  std::string golden, report, junit, scenes, lang = "en", tolerance = "exact", missing_golden = "fail";
  std::vector<std::string> inputs;
  bool update = false, json = false, unused = false, prune = false, add_alternate = false;
  int prune_max = 5;
  CompareFlags flags;
};

// A yes or no in the environment, however it is spelled; "" is unset.
std::string env_word(const char* name) {
  const char* v = std::getenv(name);
  std::string w = v ? v : "";
  w.erase(0, w.find_first_not_of(" \t"));
  w.erase(w.find_last_not_of(" \t") + 1);
  std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return w;
}
bool is_no(const std::string& w) { return w == "0" || w == "false" || w == "no" || w == "off"; }

// KAITEN_UPDATE_GOLDENS=1 (as BLENDER_TEST_UPDATE) is --update, for a whole ctest run; in CI
// (CI=true, as GitHub, GitLab and Jenkins set it; any value but a no) goldens are never
// written, whichever asked.
bool wants_update(bool flag) {
  const std::string env_update = env_word("KAITEN_UPDATE_GOLDENS");
  const bool env_asks = env_update == "1" || env_update == "true" || env_update == "yes" || env_update == "on";
  if (!env_asks && !env_update.empty() && !is_no(env_update))
    throw InputError("verify: KAITEN_UPDATE_GOLDENS=" + std::string(std::getenv("KAITEN_UPDATE_GOLDENS")) +
                     ": give 1 to write the goldens that are new or failing (or 0, or unset it)");
  const bool update = flag || env_asks;
  const std::string ci = env_word("CI");
  if (update && !ci.empty() && !is_no(ci))
    throw InputError(std::string("verify: ") + (env_asks ? "KAITEN_UPDATE_GOLDENS=1" : "--update") + " with CI=" + std::getenv("CI") +
                     ": goldens are never written in CI; update them where you can look at them, and commit them");
  return update;
}

// Checked before any folder is made, so a refusal leaves nothing.
void check_junit(const VerifyOptions& o) {
  if (o.junit.empty()) return;
  const fs::path j(o.junit);
  if (j.extension() != ".xml") throw InputError("verify: --junit " + o.junit + ": give the name of a .xml file for the JUnit report");
  const fs::path parent = j.parent_path().empty() ? fs::path(".") : j.parent_path();
  if (path_kind(parent) != PathKind::Folder)
    throw InputError("verify: --junit " + o.junit + ": its folder " + parent.string() + " is " + describe_path(parent) + ", not a folder");
  if (path_kind(j) == PathKind::Folder) throw InputError("verify: --junit " + o.junit + ": is a folder; give the name of the .xml file to write");
  if (!o.report.empty() && fs::path(o.report).lexically_normal() == j.lexically_normal())
    throw InputError("verify: --junit and --report name one file, " + o.junit);
}

// What to compare: images and folders, or scenes rendered in memory (their files, includes
// and OBJs are inputs the job never writes).
void add_inputs(const VerifyOptions& o, VerifyRequest& r) {
  if (o.inputs.empty() == o.scenes.empty()) throw InputError("verify: give rendered images (or folders), or --scenes FOLDER: one of them");
  if (o.scenes.empty()) {
    r.inputs = verify_inputs(std::vector<fs::path>(o.inputs.begin(), o.inputs.end()), r.report_missing, &r.unseen_folders);
    for (const std::string& in : o.inputs)
      if (path_kind(in) == PathKind::Folder) r.render_folders.push_back(in);
    return;
  }
  if (golden_is_file(o.golden))
    throw InputError("verify: --scenes compares every frame of the scenes with a golden folder; --golden " + o.golden +
                     " is one image (give the folder that holds the scenes' goldens)");
  try {
    r.inputs = sequence::scene_inputs(o.scenes, o.golden, o.flags.threads, o.lang, &r.no_input_because);
  } catch (const scenes::SceneError& e) {
    throw CommandError(1, e.what());
  }
  r.report_missing = true;  // a golden no scene frame stands for is missing work
  if (path_kind(o.scenes) == PathKind::RegularFile) {
    r.also_inputs.push_back(o.scenes);
    r.missing_under = fs::path(o.scenes).stem().string() + "/";  // one scene file answers for its own golden folder only
  } else {
    std::error_code ec;  // a link that loops, or a folder that cannot be read, is no input: never an error of the walk's own words
    for (auto it = fs::recursive_directory_iterator(o.scenes, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (!is_temporary_name(it->path().filename().native())) r.also_inputs.push_back(it->path());
  }
}

void verify_in(VerifyOptions& o, const CLI::App& command, bool update, int& exit_code);

void run_verify(VerifyOptions& o, const CLI::App& command, int& exit_code) {
  check_junit(o);
  const bool update = wants_update(o.update);
  const std::vector<fs::path> made = prepare_golden_folder(o.golden, update);  // before the scenes look for their goldens in it
  try {
    verify_in(o, command, update, exit_code);
    unmake_golden_folder(made);  // a folder made for goldens none of which could be written stays not
  } catch (...) {
    unmake_golden_folder(made);
    throw;
  }
}

// The verification, once the golden folder stands.
void verify_in(VerifyOptions& o, const CLI::App& command, bool update, int& exit_code) {
  if (update) set_stop_note("each golden written so far is whole; run the update again to finish it");
  VerifyRequest r;
  r.golden = o.golden, r.update = update, r.report = o.report, r.junit = o.junit, r.threads = o.flags.threads;
  r.unused = o.unused, r.prune = o.prune, r.prune_max = o.prune_max, r.add_alternate = o.add_alternate, r.skip_missing_golden = o.missing_golden == "skip";
  r.keep_cases = false;  // printed as judged; kept only for a report or JUnit
  add_inputs(o, r);
  r.tolerance = o.tolerance == "auto" ? Tolerance::Auto : o.tolerance == "portable" ? Tolerance::Portable : Tolerance::Exact;
  const auto set = [&](const char* name) { return command.get_option(name)->count() > 0; };
  if (set("--prune-max") && !o.prune) throw InputError("verify: --prune-max bounds what --update --prune removes: give --prune too");
  r.fail_set = set("--fail"), r.failpercent_set = set("--failpercent"), r.hardfail_set = set("--hardfail"), r.warn_set = set("--warn");
  Outputs mask_reader;  // the mask is read here; the job learns it as an input
  r.options = o.flags.options(mask_reader);
  if (r.options.metric == Metric::Flip && set("--tolerance"))
    throw InputError("verify: --tolerance " + o.tolerance + " sets pixel thresholds; --metric flip judges by --flip-mean, --flip-median and --flip-max");
  if (o.unused && !o.report.empty())
    throw InputError("verify: --unused lists goldens and writes no HTML report (--junit and --json carry the list)");
  if (!o.flags.mask.empty()) r.also_inputs.push_back(o.flags.mask);
  r.limits = o.flags.limits();
  r.title = "kaiten verify: " + o.golden, r.junit_suite = "kaiten verify --golden " + o.golden;
  Json json_cases = Json::array();
  r.on_case = [&](const ReportCase& c) {
    if (!o.json) {  // a line a case, and nothing kept: a verify of thousands holds one case at a time
      std::cout << printable(c.status + "  " + c.name + "  " + c.message) << "\n";
      return;
    }
    Json jc = Json::object().set("image", c.name).set("status", c.status).set("message", c.message);
    if (!c.decided_by.empty()) jc.set("decided_by", c.decided_by);
    if (c.alternates) jc.set("alternates", c.alternates);
    if (c.skipped) jc.set("skipped", true);
    if (c.stats) jc.set("statistics", stats_json(*c.stats));
    json_cases.push(jc);
  };
  if (!o.json) r.on_notice = [](const std::string& line) { std::cout << printable(line) << "\n"; };
  const VerifyResult result = kaiten::verify(r);
  if (o.json) {
    std::cout << Json::object()
                     .set("golden", o.golden)
                     .set("cases", json_cases)
                     .set("counts", result.counts.to_json())
                     .set("summary", result.summary)
                     .set("problems", result.counts.problems())
                     .dump()
              << "\n";
  } else {
    if (!o.junit.empty()) std::cout << "junit: " << printable(o.junit) << "\n";
    if (!result.report_file.empty()) std::cout << "report: " << printable(result.report_file.string()) << "\n";
    std::cout << printable(result.summary) << "\n";
  }
  // Unused goldens are a finding of their own: exit 1, as a lint's (a failing comparison is 2).
  exit_code = o.unused ? (result.counts.unused > 0 ? 1 : kPass) : result.counts.problems() > 0 ? kFail : kPass;
}

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<VerifyOptions>();
  auto* verify = app.add_subcommand("verify", "Compare rendered images with golden images, matched by relative path");
  verify->add_option("--golden", o->golden,
                     "The folder of golden images (matched by relative path), or one golden image for one rendered image")
      ->required();
  verify->add_option("images", o->inputs, "Rendered images, or folders of them");
  verify->add_option("--tolerance", o->tolerance,
                     "exact (not one 8-bit step), portable (one step on 0.1% of the pixels, none past 1.5), or auto: exact when the "
                     "goldens' FINGERPRINT matches this build, else portable; the threshold flags given override it")
      ->check(CLI::IsMember({"exact", "portable", "auto"}))
      ->capture_default_str();
  verify->add_option("--junit", o->junit, "Also write a JUnit XML report (GitLab, Jenkins, GitHub Actions): one test case per image");
  verify->add_option("--scenes", o->scenes, "Instead of images: a folder of scene files (or one), rendered frame by frame as the goldens name them");
  verify->add_option("--lang", o->lang, "With --scenes: the language of the scenes' texts (en, ja)")->capture_default_str();
  verify->add_flag("--update", o->update, "Write the goldens that are new or failing, from renders that decode, and say which");
  verify->add_flag("--unused", o->unused,
                   "Only list the goldens no rendered image (or scene frame) stands for, and their alternates; exit 1 if there are any");
  verify->add_flag("--prune", o->prune, "With --update: remove the goldens no rendered image stands for, each said");
  verify->add_option("--prune-max", o->prune_max,
                     "With --prune: remove at most this many goldens, else remove none and say why (a run that found no render "
                     "never prunes)")
      ->capture_default_str();
  verify->add_flag("--add-alternate", o->add_alternate,
                   "With --update: approve a failing render as a new alternate golden (NAME.alt1.png, ...), keeping the golden; a render "
                   "passes against the golden or any of its alternates");
  verify->add_option("--missing-golden", o->missing_golden, "A rendered image with no golden: fail, or skip (a JUnit skip, exit 0)")
      ->check(CLI::IsMember({"fail", "skip"}))
      ->capture_default_str();
  verify->add_option("--report", o->report, "Write an HTML report: a .html file, or a folder for index.html");
  verify->add_flag("--json", o->json, "Print one JSON object with every case (errors too)");
  add_compare_flags(*verify, o->flags);
  verify->footer(
      "Exit code: 0 when every image passes (warnings included); 2 when any fails, has no golden, has no\n"
      "render or cannot be read, or when nothing was compared; with --unused, 1 when any golden is unused;\n"
      "1 or 4 when a file cannot be read or written; 64 for a\n"
      "bad command line. --update writes a golden only from a render that decoded, only inside the golden\n"
      "folder, once; a render that cannot be read never replaces a golden. KAITEN_UPDATE_GOLDENS=1 in the\n"
      "environment is --update; with CI set (true, 1, yes: anything but 0, false, no) both are refused.");
  verify->callback([o, verify, &exit_code] { run_verify(*o, *verify, exit_code); });
}

}  // namespace kaiten::cli
