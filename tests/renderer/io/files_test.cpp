// The one reader and the one writer (renderer/io/files.h): what they refuse, and that a
// refusal or a failure leaves every file as it was.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <ctime>
#include <thread>
#include <fstream>

#include "renderer/render_support.h"
#include "renderer/io/files.h"
#include "renderer/io/image.h"

using namespace kaiten;
namespace fs = std::filesystem;

namespace {

// A fresh, empty folder for one test case.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "kaiten-files-test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
std::string get(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
std::string plan_error(Outputs& o, const fs::path& p, const fs::path& root = {}) {
  return test::error_message<FileError>([&] { o.plan(p, root); });
}
// Temporaries the writer leaves in a folder: there must never be any.
int temporaries_in(const fs::path& d) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(d))
    n += e.path().filename().string().rfind(".kaiten-", 0) == 0;
  return n;
}

}  // namespace

TEST_CASE("files: read_file says what a path is", "[files][reader][errors]") {
  const fs::path d = scratch("read");
  put(d / "a.txt", "hello");
  CHECK(read_file(d / "a.txt", "text", 100).bytes.size() == 5);
  const auto message = [](const fs::path& p, std::uint64_t max = 100) {
    return test::error_message<FileError>([&] { read_file(p, "image", max); });
  };
  CHECK_THAT(message(d / "absent.png"), Catch::EndsWith("absent.png: no such file"));
  CHECK_THAT(message(d), Catch::EndsWith(": is a folder, not an image file"));
  CHECK_THAT(message("/dev/null"), Catch::Equals("/dev/null: is a character device, not an image file"));
  CHECK_THAT(message(""), Catch::Equals("an empty name is not an image file"));
  CHECK_THAT(message(d / "a.txt", 4), Catch::Contains("is 5 bytes, more than kaiten reads as an image file (4)"));
  REQUIRE(::mkfifo((d / "fifo").c_str(), 0600) == 0);
  CHECK_THAT(message(d / "fifo"), Catch::EndsWith("fifo: is a FIFO, not an image file"));  // and it did not hang
  fs::create_symlink(d / "gone", d / "dangling");
  CHECK_THAT(message(d / "dangling"), Catch::EndsWith("dangling: is a link to a missing file"));
  CHECK(describe_path(d) == "a folder");
  CHECK(describe_path(d / "absent") == "missing");
  CHECK(describe_path("/dev/null") == "a character device");
}

TEST_CASE("files: a target is checked before any work", "[files][writer][errors]") {
  const fs::path d = scratch("plan");
  put(d / "input.png", "input");
  fs::create_hard_link(d / "input.png", d / "hard.png");
  fs::create_symlink(d / "input.png", d / "soft.png");
  fs::create_symlink("/dev/null", d / "null.png");
  REQUIRE(::mkfifo((d / "fifo.png").c_str(), 0600) == 0);
  fs::create_directories(d / "sub");
  Outputs o;
  o.add_input(d / "input.png");
  CHECK_THAT(plan_error(o, ""), Catch::Contains("an empty name is not a file to write"));
  CHECK_THAT(plan_error(o, d / "sub/"), Catch::EndsWith("names a folder; give the name of the file to write"));
  CHECK_THAT(plan_error(o, d / "."), Catch::Contains("names a folder"));
  CHECK_THAT(plan_error(o, d / "sub"), Catch::Contains("is a folder"));
  CHECK_THAT(plan_error(o, d / "none" / "x.png"), Catch::Contains("none does not exist"));
  CHECK_THAT(plan_error(o, d / "null.png"), Catch::Contains("is a link to a character device"));
  CHECK_THAT(plan_error(o, d / "fifo.png"), Catch::Contains("is a FIFO"));
  // The input by any name: itself, a hard link, a symbolic link (device and inode compared).
  for (const char* name : {"input.png", "hard.png", "soft.png"}) {
    CAPTURE(name);
    CHECK_THAT(plan_error(o, d / name), Catch::Contains("is an input of this command"));
  }
  CHECK(o.plan(d / "out.png") == fs::canonical(d) / "out.png");
  CHECK_THAT(plan_error(o, d / "out.png"), Catch::Contains("named twice as an output"));
  CHECK_THAT(plan_error(o, d / "sub" / ".." / "out.png"), Catch::Contains("are the same file"));
  CHECK(get(d / "input.png") == "input");
  CHECK(fs::is_character_file("/dev/null"));
  CHECK(fs::is_fifo(d / "fifo.png"));
}

TEST_CASE("files: links are followed only inside the folder written into", "[files][writer][links]") {
  const fs::path d = scratch("links");
  fs::create_directories(d / "root" / "sub");
  fs::create_directories(d / "outside");
  put(d / "root" / "sub" / "real.png", "old");
  put(d / "outside" / "victim.png", "precious");
  fs::create_symlink("sub/real.png", d / "root" / "inside.png");
  fs::create_symlink("../outside/victim.png", d / "root" / "out.png");
  fs::create_symlink("../outside", d / "root" / "linked");
  Outputs o;
  CHECK_THAT(plan_error(o, d / "root" / "out.png", d / "root"),
             Catch::Contains("is a link to") && Catch::Contains("outside the folder"));
  CHECK_THAT(plan_error(o, d / "root" / "linked" / "new.png", d / "root"), Catch::Contains("outside the folder"));
  CHECK_THAT(plan_error(o, d / "root" / "new" / ".." / ".." / "x.png", d / "root"), Catch::Contains("named '..'"));
  // Inside: the file the link names changes, the link stays.
  o.write(d / "root" / "inside.png", bytes("new"), Durability::Synced);
  CHECK(fs::is_symlink(d / "root" / "inside.png"));
  CHECK(get(d / "root" / "sub" / "real.png") == "new");
  CHECK(get(d / "outside" / "victim.png") == "precious");
  // Under a named root, missing folders are made; without one they are an error.
  o.plan(d / "root" / "a" / "b" / "c.png", d / "root");
  CHECK_FALSE(fs::exists(d / "root" / "a"));  // planning makes nothing
  o.write(d / "root" / "a" / "b" / "c.png", bytes("deep"));
  CHECK(get(d / "root" / "a" / "b" / "c.png") == "deep");
  CHECK_THROWS_WITH(write_file(d / "root" / "x" / "y.png", bytes("no")), Catch::Contains("does not exist"));
  CHECK(temporaries_in(d) == 0);
}

TEST_CASE("files: a held folder is written into only while it is the same folder", "[files][writer][links]") {
  const fs::path d = scratch("held");
  fs::create_directories(d / "out");
  fs::create_directories(d / "other");
  put(d / "other" / "a.png", "precious");
  struct stat st {};
  REQUIRE(::stat((d / "out").c_str(), &st) == 0);
  const FileId id{st.st_dev, st.st_ino};
  {
    Outputs o;
    o.hold_folder(d / "out/", id);  // a trailing '/' names the same folder
    o.write(d / "out" / "a.png", bytes("mine"));
    CHECK(get(d / "out" / "a.png") == "mine");
  }
  // Swapped for a link to another folder: a link inside the root the writer would follow, but
  // the folder is not the one held.
  fs::rename(d / "out", d / "out.away");
  fs::create_directory_symlink("other", d / "out");
  Outputs o;
  o.hold_folder(d / "out", id);
  CHECK_THROWS_WITH(o.write(d / "out" / "a.png", bytes("mine")),
                    Catch::Contains("not written") && Catch::Contains("is no longer the folder this command writes into"));
  CHECK(get(d / "other" / "a.png") == "precious");
  // Removed and made again: another inode.
  fs::remove(d / "out");
  fs::create_directories(d / "out");
  Outputs again;
  again.hold_folder(d / "out", id);
  CHECK_THROWS_WITH(again.write(d / "out" / "a.png", bytes("mine")), Catch::Contains("is no longer the folder"));
  CHECK_FALSE(fs::exists(d / "out" / "a.png"));
  CHECK(temporaries_in(d) == 0);
}

TEST_CASE("files: remove takes only a file or a link directly in its folder, never what a link names", "[files][writer][remove]") {
  const fs::path d = scratch("remove");
  fs::create_directories(d / "f" / "sub");
  fs::create_directories(d / "outside");
  put(d / "f" / "old.png", "stale"), put(d / "outside" / "victim.png", "precious"), put(d / "f" / "in.png", "input");
  put(d / "f" / "sub" / "deep.png", "deep");
  fs::create_symlink("../outside/victim.png", d / "f" / "link.png");
  Outputs o;
  o.add_input(d / "f" / "in.png");
  o.remove(d / "f" / "old.png", d / "f");
  CHECK_FALSE(fs::exists(d / "f" / "old.png"));
  o.remove(d / "f" / "link.png", d / "f");  // the link goes, not what it names
  CHECK_FALSE(fs::is_symlink(d / "f" / "link.png"));
  CHECK(get(d / "outside" / "victim.png") == "precious");
  o.remove(d / "f" / "gone.png", d / "f");  // already gone: nothing to do
  const auto refused = [&](const fs::path& p) { return test::error_message<FileError>([&] { o.remove(p, d / "f"); }); };
  CHECK_THAT(refused(d / "f" / "sub"), Catch::Contains("sub: is a folder, not a file kaiten wrote; left alone"));
  CHECK_THAT(refused(d / "f" / "sub" / "deep.png"), Catch::Contains("is not a file directly in"));
  CHECK_THAT(refused(d / "outside" / "victim.png"), Catch::Contains("is not a file directly in"));
  CHECK_THAT(refused(d / "f" / ".." / "outside" / "victim.png"), Catch::Contains("is not a file directly in"));
  CHECK_THAT(refused(d / "f" / "in.png"), Catch::Contains("in.png: is an input or an output of this command; left alone"));
  CHECK(get(d / "f" / "in.png") == "input");
  CHECK(get(d / "outside" / "victim.png") == "precious");
}

TEST_CASE("files: writing replaces whole files, keeps their mode, leaves nothing behind", "[files][writer]") {
  const fs::path d = scratch("write");
  put(d / "a.txt", "old contents");
  ::chmod((d / "a.txt").c_str(), 0640);
  write_file(d / "a.txt", bytes("new"));
  CHECK(get(d / "a.txt") == "new");
  CHECK((fs::status(d / "a.txt").permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  // A name of 255 bytes, the limit: the temporary's name is short, so it still works.
  const std::string longest(251, 'n');
  write_file(d / (longest + ".png"), bytes("long"));
  CHECK(get(d / (longest + ".png")) == "long");
  CHECK_THROWS_WITH(write_file(d / (longest + "xx.png"), bytes("x")), Catch::Contains("the name is 257 bytes, longer than a file name may be (255)"));  // before any work
  CHECK(temporaries_in(d) == 0);
  CHECK(live_temporaries() == 0);
}

TEST_CASE("files: an image that declares more than it holds is refused before allocating", "[files][reader][image]") {
  const fs::path bomb = fs::path(KAITEN_TEST_DATA_DIR) / "data" / "hostile" / "bomb.png";
  CHECK_THAT(test::error_message<FileError>([&] { read_image(bomb); }),
             Catch::Contains("16384x16384 = 268435456 pixels, more than the limit of 67108864"));
  CHECK_THAT(test::error_message<FileError>([&] { read_float_image(bomb, {std::uint64_t(1) << 30}); }),
             Catch::Contains("but holds 68 bytes, more than deflate can compress (1032:1)"));
  const fs::path d = scratch("images");
  put(d / "empty.png", "");
  CHECK_THAT(test::error_message<FileError>([&] { read_image(d / "empty.png"); }), Catch::Contains("is empty (0 bytes)"));
  const fs::path base = fs::path(KAITEN_TEST_DATA_DIR) / "data" / "diff" / "base.png";
  CHECK_THAT(test::error_message<FileError>([&] { read_image(base, {255}); }), Catch::Contains("256 pixels, more than the limit of 255"));
  CHECK(read_image(base, {256}).width == 16);
}

TEST_CASE("files: images decode from the bytes read, never from the file again", "[files][reader][image]") {
  // A file swapped between kaiten's read and the decode must not be what is decoded: the
  // decoder sees only the bytes, under a name that exists nowhere.
  FileBytes file = read_file(std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "diff" / "base.png", "image", 1 << 20);
  file.path = "/nonexistent/folder/base.png";
  CHECK(decode_image(file).width == 16);
  file.bytes.resize(40);
  CHECK_THROWS_WITH(decode_image(file), Catch::Contains("/nonexistent/folder/base.png: cannot read image"));
}

TEST_CASE("files: a staged target is written by another program, then committed", "[files][writer][staged]") {
  const fs::path d = scratch("staged");
  put(d / "video.mp4", "old video");
  ::chmod((d / "video.mp4").c_str(), 0640);
  Outputs o;
  {
    StagedFile staged = o.stage(d / "video.mp4");
    CHECK(staged.path().parent_path() == fs::canonical(d));
    CHECK_THAT(staged.path().filename().string(), Catch::StartsWith(".kaiten-") && Catch::EndsWith(".mp4"));
    CHECK(staged.path().filename().string().size() == std::string(".kaiten-12345678.mp4").size());
    CHECK(live_temporaries() == 1);  // in the signal handler's table
    // As ffmpeg does: open the descriptor it was given by its /proc name, truncating.
    put("/proc/self/fd/" + std::to_string(staged.fd()), "new video");
    CHECK(get(d / "video.mp4") == "old video");  // untouched until the commit
    staged.commit();
  }
  CHECK(get(d / "video.mp4") == "new video");
  CHECK((fs::status(d / "video.mp4").permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  CHECK(temporaries_in(d) == 0);
  CHECK(live_temporaries() == 0);
}

TEST_CASE("files: a staged target that is not committed stays as it was", "[files][writer][staged]") {
  const fs::path d = scratch("staged-failed");
  put(d / "keep.gif", "precious");
  Outputs o;
  {
    StagedFile staged = o.stage(d / "keep.gif");
    put(staged.path(), "half a gif");
  }  // the program failed: destroyed uncommitted
  CHECK(get(d / "keep.gif") == "precious");
  CHECK(temporaries_in(d) == 0);
  CHECK(live_temporaries() == 0);
}

TEST_CASE("files: a staged target is checked like a written one, at staging and at the commit", "[files][writer][staged][errors]") {
  const fs::path d = scratch("staged-checks");
  put(d / "scene.toml", "input");
  fs::create_hard_link(d / "scene.toml", d / "scene.mp4");
  REQUIRE(::mkfifo((d / "fifo.mp4").c_str(), 0600) == 0);
  fs::create_directories(d / "folder.mp4");
  Outputs o;
  o.add_input(d / "scene.toml");
  const auto stage_error = [&](const fs::path& p) { return test::error_message<FileError>([&] { o.stage(p); }); };
  CHECK_THAT(stage_error(d / "scene.mp4"), Catch::Contains("is an input of this command"));
  CHECK_THAT(stage_error(d / "fifo.mp4"), Catch::Contains("is a FIFO"));
  CHECK_THAT(stage_error(d / "folder.mp4"), Catch::Contains("is a folder"));
  CHECK_THAT(stage_error(d / "none" / "v.mp4"), Catch::Contains("does not exist"));
  CHECK(temporaries_in(d) == 0);

  // Something not a regular file appears at the target while the program writes: left alone.
  {
    StagedFile staged = o.stage(d / "late.webm");
    put(staged.path(), "video");
    REQUIRE(::mkfifo((d / "late.webm").c_str(), 0600) == 0);
    CHECK_THROWS_WITH(staged.commit(), Catch::Contains("late.webm") && Catch::Contains("FIFO"));
  }
  CHECK(fs::is_fifo(d / "late.webm"));
  // The temporary itself is replaced (by a link out of the folder): not moved into place.
  put(d / "victim.txt", "precious");
  {
    StagedFile staged = o.stage(d / "swapped.mp4");
    fs::remove(staged.path());
    fs::create_symlink(d / "victim.txt", staged.path());
    CHECK_THROWS_WITH(staged.commit(), Catch::Contains("was moved or replaced while it was written; left alone"));
  }
  CHECK_FALSE(fs::exists(d / "swapped.mp4"));
  CHECK(get(d / "victim.txt") == "precious");
  CHECK(temporaries_in(d) == 0);
  CHECK(live_temporaries() == 0);
}

TEST_CASE("files: temporaries a killed kaiten left are swept, live ones never", "[files][writer][sweep]") {
  const fs::path d = scratch("sweep");
  const auto aged = [](const fs::path& p) {  // last written a minute ago
    const struct timespec times[2] = {{std::time(nullptr) - 60, 0}, {std::time(nullptr) - 60, 0}};
    REQUIRE(::utimensat(AT_FDCWD, p.c_str(), times, 0) == 0);
  };
  put(d / ".kaiten-deadbeef.png", "left by a SIGKILL");
  aged(d / ".kaiten-deadbeef.png");
  put(d / ".kaiten-fresh000.png", "created a moment ago, its writer about to lock it");
  put(d / ".kaiten-held0000.png", "a living writer's");
  aged(d / ".kaiten-held0000.png");
  const int held = ::open((d / ".kaiten-held0000.png").c_str(), O_RDONLY);
  REQUIRE(::flock(held, LOCK_EX) == 0);
  put(d / "frame.png", "not a temporary");
  for (const char* mine : {".kaiten-notes.txt", ".kaiten-config", ".kaiten-jsonfff.json", ".kaiten-ABCDEFGH.png"}) {
    put(d / mine, "a user's file with a name like a temporary's");
    aged(d / mine);
  }
  aged(d / "frame.png");
  fs::create_symlink(d / "frame.png", d / ".kaiten-link0000.png");
  const auto removed = sweep_temporaries(d);
  ::close(held);
  REQUIRE(removed.size() == 1);
  CHECK(removed[0] == d / ".kaiten-deadbeef.png");
  CHECK(!fs::exists(d / ".kaiten-deadbeef.png"));
  for (const char* kept : {".kaiten-fresh000.png", ".kaiten-held0000.png", "frame.png", ".kaiten-link0000.png", ".kaiten-notes.txt",
                           ".kaiten-config", ".kaiten-jsonfff.json", ".kaiten-ABCDEFGH.png"})
    CHECK(fs::exists(fs::symlink_status(d / kept)));
  // Every command's first write into a folder sweeps it: the held one, now let go, goes,
  // and the command is told. A temporary of this process is locked while it lives: a sweep
  // in the middle of a write leaves it.
  Outputs outputs;
  std::vector<fs::path> swept;
  outputs.on_swept = [&](const fs::path& p) { swept.push_back(p); };
  outputs.plan(d / "staged.bin");
  StagedFile staged = outputs.stage(d / "staged.bin");
  CHECK(swept == std::vector<fs::path>{d / ".kaiten-held0000.png"});
  CHECK(!fs::exists(d / ".kaiten-held0000.png"));
  aged(staged.path());
  CHECK(sweep_temporaries(d).empty());
  CHECK(fs::exists(staged.path()));
}

TEST_CASE("files: the writer's temporary names, and only those, are its own", "[files][writer][sweep]") {
  for (const char* name : {".kaiten-deadbeef.png", ".kaiten-0a1b2c3d", ".kaiten-zzzzzzzz.json", ".kaiten-abcdefgh.123456789012345"})
    CHECK(is_temporary_name(name));
  for (const char* name : {".kaiten-notes.txt", ".kaiten-ABCDEFGH.png", ".kaiten-deadbee.png", ".kaiten-deadbeef.tar.gz", ".kaiten-deadbeef.",
                           "kaiten-deadbeef.png", "x.kaiten-deadbeef.png", ".kaiten-deadbeef.1234567890123456", ""})
    CHECK_FALSE(is_temporary_name(name));
}

// A signal handled on one thread while others are creating temporaries: the handler waits
// out a creation in flight (its open() between the slot claimed and the file made) instead
// of missing that file. Each round runs tests/renderer/io/temporaries_stress, whose writer
// threads make and commit temporaries as fast as they can while its main thread, which
// blocks no signal, takes SIGTERM at a moment spread over the round; nothing may be left.
TEST_CASE("files: a signal taken on another thread leaves none of the temporaries being made", "[files][writer][signals]") {
  const fs::path d = scratch("signal-threads");
  int leaks = 0;
  for (int round = 0; round < 40; ++round) {
    int ready[2];
    REQUIRE(::pipe(ready) == 0);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // a fresh program: none of this process's signal handlers
      ::dup2(ready[1], 1);
      ::execl(KAITEN_TEMPORARIES_STRESS, "temporaries_stress", d.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(ready[1]);
    char byte = 0;
    REQUIRE(::read(ready[0], &byte, 1) == 1);  // its writers are running
    ::close(ready[0]);
    ::usleep(useconds_t(997 * round % 3000));  // a moment spread over the rounds
    ::kill(child, SIGTERM);
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind(".kaiten-", 0) == 0) ++leaks, fs::remove(e.path());
  }
  CHECK(leaks == 0);
}
