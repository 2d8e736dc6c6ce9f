// Verification as a library call (compare/verify.h): the cases it returns, updates that
// write only from renders that decode, FINGERPRINT and the tolerance presets, the reports.
#include <fstream>

#include "compare/verify.h"
#include "golden_matcher.h"
#include "renderer/io/errors.h"
#include "test_support.h"

using namespace kaiten;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = test::fresh_dir("verify", name);
  fs::create_directories(dir / "renders");
  fs::create_directories(dir / "golden");
  return dir;
}

// A 64 x 32 grey image, `changed` of its pixels one value `step`s brighter.
void grey(const fs::path& p, int changed = 0, int step = 1) {
  Image img(64, 32);
  for (std::size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = i % 4 == 3 ? 255 : 100;
  for (int k = 0; k < changed; ++k) img.pixel(k, 0)[0] = std::uint8_t(100 + step);
  write_png(p, img);
}

VerifyRequest request(const fs::path& dir) {
  VerifyRequest r;
  r.golden = dir / "golden";
  r.inputs = images_under(dir / "renders");
  r.report_missing = true;
  return r;
}

const ReportCase& named(const VerifyResult& r, const std::string& name) {
  for (const ReportCase& c : r.cases)
    if (c.name == name) return c;
  FAIL("no case " << name);
  return r.cases.front();
}

}  // namespace

TEST_CASE("verify: pass, fail, new, missing and unreadable, each a case", "[compare][verify]") {
  const fs::path dir = scratch("cases");
  grey(dir / "renders/same.png"), grey(dir / "golden/same.png");
  grey(dir / "renders/moved.png", 3), grey(dir / "golden/moved.png");
  grey(dir / "renders/fresh.png");
  grey(dir / "golden/gone.png");
  std::ofstream(dir / "renders/broken.png") << "not a png";
  grey(dir / "golden/broken.png");
  std::vector<std::string> order;
  VerifyRequest r = request(dir);
  r.on_case = [&](const ReportCase& c) { order.push_back(c.name); };
  const VerifyResult result = verify(r);
  CHECK(named(result, "same.png").status == "pass");
  CHECK(named(result, "moved.png").status == "fail");
  CHECK(named(result, "moved.png").stats->fail_pixels == 3);
  CHECK(named(result, "fresh.png").status == "new");
  CHECK(named(result, "gone.png").status == "missing");
  CHECK(named(result, "broken.png").status == "error");
  CHECK(order.size() == result.cases.size());
  CHECK(result.counts.problems() == 4);
  CHECK(result.summary == "verify: 1 passed (0 with warnings), 1 failed, 1 missing golden, 0 written, 1 unreadable, 1 with no render");
}

TEST_CASE("verify: an update writes new and failing goldens from renders that decode, and FINGERPRINT once", "[compare][verify]") {
  const fs::path dir = scratch("update");
  grey(dir / "renders/a.png", 5);
  grey(dir / "renders/b.png");
  std::ofstream(dir / "renders/c.png") << "not a png";
  VerifyRequest r = request(dir);
  r.update = true;
  const VerifyResult first = verify(r);
  CHECK(named(first, "a.png").written);
  CHECK(named(first, "c.png").status == "error");
  CHECK(path_kind(dir / "golden/c.png") == PathKind::Missing);  // an unreadable render is never a golden
  CHECK(read_file(dir / "golden/FINGERPRINT", "fingerprint", 4096).bytes.size() == build_fingerprint().size());
  CHECK(first.counts.problems() == 1);  // only the unreadable one is work left
  grey(dir / "renders/b.png", 2);  // now b fails; an update rewrites it
  fs::remove(dir / "renders/c.png");
  r.inputs = images_under(dir / "renders");
  const VerifyResult second = verify(r);
  CHECK(named(second, "b.png").status == "updated");
  CHECK(named(second, "a.png").status == "pass");
  r.update = false;
  CHECK(verify(r).counts.problems() == 0);
}

TEST_CASE("verify: portable forgives one 8-bit step on a few pixels — auto decides by FINGERPRINT", "[compare][verify]") {
  const fs::path dir = scratch("tolerance");
  grey(dir / "renders/a.png", 1), grey(dir / "golden/a.png");  // one pixel of 2048, one step
  VerifyRequest r = request(dir);
  CHECK(verify(r).counts.problems() == 1);  // exact: one step fails
  r.tolerance = Tolerance::Portable;
  CHECK(verify(r).counts.problems() == 0);
  r.tolerance = Tolerance::Auto;
  std::vector<std::string> notices;
  r.on_notice = [&](const std::string& n) { notices.push_back(n); };
  CHECK(verify(r).counts.problems() == 0);  // no FINGERPRINT: portable
  REQUIRE(notices.size() == 1);
  CHECK(notices[0] == "tolerance: portable (the goldens have no FINGERPRINT)");
  std::ofstream(dir / "golden/FINGERPRINT") << build_fingerprint();
  CHECK(verify(r).counts.problems() == 1);  // this build's goldens: exact
  r.fail_set = true, r.options.thresholds.fail = 0.01;  // a threshold given outweighs the preset
  CHECK(verify(r).counts.problems() == 0);
}

TEST_CASE("verify: the reports are written beside the comparison, and refused before anything is", "[compare][verify]") {
  const fs::path dir = scratch("reports");
  grey(dir / "renders/a.png", 2), grey(dir / "golden/a.png");
  VerifyRequest r = request(dir);
  r.report = dir / "report", r.junit = dir / "junit.xml", r.title = "t", r.junit_suite = "s";
  const VerifyResult result = verify(r);
  CHECK(result.report_file == dir / "report" / "index.html");
  const FileBytes junit = read_file(dir / "junit.xml", "junit", 1 << 20);
  CHECK_THAT(std::string(junit.bytes.begin(), junit.bytes.end()), Catch::Contains("<failure"));
  // A report over a golden is refused, and nothing is written.
  VerifyRequest over = request(dir);
  over.report = dir / "golden/a.png";
  fs::remove(dir / "junit.xml");
  over.junit = dir / "junit.xml";
  CHECK_THAT(test::error_message<InputError>([&] { verify(over); }), Catch::Contains("is inside the golden folder"));
  CHECK(path_kind(dir / "junit.xml") == PathKind::Missing);
  // A golden folder that is not there is made only by an update; a caller's numbers are checked.
  VerifyRequest absent = request(dir);
  absent.golden = dir / "no-such-folder";
  CHECK_THAT(test::error_message<InputError>([&] { verify(absent); }), Catch::Contains("does not exist (use --update to create it)"));
  VerifyRequest bad = request(dir);
  bad.options.thresholds.fail = -1;
  CHECK(test::error_message<InputError>([&] { verify(bad); }) == "--fail must be a non-negative number, not -1");
  // Nothing to compare proves nothing.
  const fs::path empty = scratch("empty");
  CHECK_THAT(test::error_message<CommandError>([&] { verify(request(empty)); }), Catch::Contains("nothing to compare"));
}

TEST_CASE("verify: one golden file for one render, a missing one written by an update, and what it refuses", "[compare][verify]") {
  const fs::path dir = scratch("file");
  grey(dir / "renders/shot.png", 2), grey(dir / "golden/expected.png");
  VerifyRequest r;
  r.golden = dir / "golden/expected.png";
  r.inputs = {{"shot.png", dir / "renders/shot.png", {}}};
  VerifyResult result = verify(r);
  REQUIRE(result.cases.size() == 1);
  CHECK(result.cases[0].name == "expected.png");  // the golden's name: the render's may be any
  CHECK(result.cases[0].status == "fail");
  CHECK(result.counts.failed == 1);
  grey(dir / "renders/shot.png");
  CHECK(verify(r).counts.passed == 1);
  // A golden file not there yet: new, and an update writes it (beside nothing else).
  r.golden = dir / "golden/later.png";
  CHECK(verify(r).counts.missing_golden == 1);
  r.update = true;
  CHECK(verify(r).counts.written == 1);
  CHECK(path_kind(dir / "golden/later.png") == PathKind::RegularFile);
  CHECK(path_kind(dir / "golden/FINGERPRINT") == PathKind::Missing);  // the folder held goldens already
  // Two renders, or a folder of them, against one golden file: refused.
  r.update = false;
  r.inputs.push_back({"other.png", dir / "renders/shot.png", {}});
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("is one image: give one rendered image"));
  r.inputs.pop_back(), r.report_missing = true;
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("folders of renders and scenes are verified against a folder"));
  r.report_missing = false, r.unused = true;
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("--unused looks for goldens no render stands for"));
  // A golden file whose folder is missing: made by an update only.
  r.unused = false, r.golden = dir / "new-folder/a.png";
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("does not exist, nor its folder"));
  r.update = true;
  CHECK(verify(r).counts.written == 1);
}

// Two platforms' goldens of one scene: one platform's render is the golden, the other's an
// approved alternate (here the scene's frame at 1 and at 4 samples a pixel, the kind of
// difference another platform's rasterizer makes at every edge).
TEST_CASE("verify: a render passes against the golden or any approved alternate, and says which", "[compare][verify]") {
  const fs::path dir = scratch("alternates");
  grey(dir / "golden/frame.png");                  // platform A
  grey(dir / "golden/frame.alt1.png", 40, 30);     // platform B: 40 pixels 30 steps off
  grey(dir / "golden/frame.alt2.png", 5, 90);      // an older approval
  grey(dir / "renders/frame.png", 40, 30);         // rendered on platform B
  VerifyRequest r = request(dir);
  VerifyResult result = verify(r);
  REQUIRE(result.cases.size() == 1);  // the alternates are no cases of their own, never missing
  CHECK(result.cases[0].status == "pass");
  CHECK(result.cases[0].decided_by == "frame.alt1.png");
  CHECK(result.cases[0].alternates == 2);
  CHECK_THAT(result.cases[0].message, Catch::Contains("against the approved alternate frame.alt1.png (the golden itself: FAILURE"));
  grey(dir / "renders/frame.png");  // platform A's render: the golden decides
  CHECK(verify(r).cases[0].decided_by == "frame.png");
  // A third platform fails against all three; --add-alternate approves it as frame.alt3.png.
  grey(dir / "renders/frame.png", 7, 60);
  result = verify(r);
  CHECK(result.cases[0].status == "fail");
  CHECK_THAT(result.cases[0].message, Catch::Contains("and over the thresholds against each of its 2 approved alternates"));
  r.update = true, r.add_alternate = true;
  result = verify(r);
  CHECK(result.cases[0].status == "approved");
  CHECK(result.counts.written == 1);
  CHECK(path_kind(dir / "golden/frame.alt3.png") == PathKind::RegularFile);
  r.update = false, r.add_alternate = false;
  CHECK(verify(r).cases[0].decided_by == "frame.alt3.png");
  // A render named like an alternate is refused; --add-alternate without --update too.
  grey(dir / "renders/frame.alt1.png");
  r.inputs = images_under(dir / "renders");
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("is an approved alternate of the golden frame.png"));
  fs::remove(dir / "renders/frame.alt1.png");
  r.inputs = images_under(dir / "renders"), r.add_alternate = true;
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("give --update too"));
  CHECK(alternate_of("a/b.alt12.png").golden == "a/b.png");
  CHECK(alternate_of("a/b.alt12.png").number == 12);
  CHECK(alternate_of("a/b.alt0.png").number == 0);
  CHECK(alternate_of("a/.alt1.png").number == 0);
  CHECK(alternate_of("a.alt1/b.png").number == 0);
  CHECK(alternate_name("a/b.png", 3) == "a/b.alt3.png");
}

TEST_CASE("verify: unused goldens listed, and pruned by an update inside the golden folder only", "[compare][verify]") {
  const fs::path dir = scratch("unused");
  grey(dir / "renders/kept.png"), grey(dir / "golden/kept.png");
  fs::create_directories(dir / "golden/old");
  grey(dir / "golden/old/retired.png"), grey(dir / "golden/old/retired.alt1.png");
  grey(dir / "golden/gone.png");
  VerifyRequest r;
  r.golden = dir / "golden";
  r.inputs = {{"kept.png", dir / "renders/kept.png", {}}};  // one file: a normal run ignores the others
  CHECK(verify(r).counts.problems() == 0);
  r.unused = true;
  VerifyResult listed = verify(r);
  CHECK(listed.counts.unused == 2);
  CHECK(listed.counts.problems() == 2);
  REQUIRE(listed.cases.size() == 2);
  CHECK(listed.cases[0].name == "gone.png");
  CHECK(listed.cases[1].name == "old/retired.png");
  CHECK(listed.cases[1].message == "no render stands for this golden and its 1 approved alternate");
  CHECK(listed.summary == "verify: 2 unused goldens (no render stands for them)");
  CHECK(path_kind(dir / "golden/gone.png") == PathKind::RegularFile);  // listed, not touched
  r.unused = false, r.prune = true;
  CHECK_THAT(test::error_message<InputError>([&] { verify(r); }), Catch::Contains("give --update too"));
  // A golden that is a link to a file outside: the link is removed, never what it points to.
  grey(dir / "outside.png");
  fs::create_symlink(dir / "outside.png", dir / "golden/linked.png");
  r.update = true;
  // Renders given as files show no golden unused: a prune is refused, nothing removed.
  CHECK_THAT(test::error_message<CommandError>([&] { verify(r); }), Catch::Contains("the renders were given as files"));
  CHECK(path_kind(dir / "golden/gone.png") == PathKind::RegularFile);
  r.report_missing = true;  // as when they come from a folder
  VerifyResult pruned = verify(r);
  CHECK(pruned.counts.pruned == 3);
  CHECK(pruned.summary == "verify: 1 passed (0 with warnings), 0 failed, 0 missing golden, 0 written, 0 unreadable, 3 pruned");
  for (const char* p : {"golden/gone.png", "golden/old/retired.png", "golden/old/retired.alt1.png", "golden/linked.png"})
    CHECK(path_kind(dir / p) == PathKind::Missing);
  CHECK(path_kind(dir / "outside.png") == PathKind::RegularFile);
  CHECK(path_kind(dir / "golden/kept.png") == PathKind::RegularFile);
  r.update = false, r.prune = false, r.unused = true;
  CHECK(verify(r).counts.unused == 0);
}
