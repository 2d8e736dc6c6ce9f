#include "manifest.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

// xxHash compiled in here (libxxhash-dev's header): nothing to link, for kaiten or for a
// project that links the installed library.
#define XXH_INLINE_ALL
#include <xxhash.h>

#include "renderer/io/errors.h"
#include "renderer/io/files.h"

namespace kaiten::sequence {

namespace fs = std::filesystem;

std::string fnv1a(const std::uint8_t* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string xxh3(const std::uint8_t* data, std::size_t n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "xxh3:%016llx", static_cast<unsigned long long>(XXH3_64bits(data, n)));
  return buf;
}

bool same_digest(const std::string& recorded, const std::uint8_t* data, std::size_t n) {
  if (recorded.starts_with("xxh3:")) return recorded == xxh3(data, n);
  if (recorded.starts_with("fnv1a64:")) return recorded == fnv1a(data, n);
  return false;
}

std::string frame_name(const scenes::Scene& s, int i) {
  const int digits = std::max(4, int(std::to_string(std::max(0, s.frames - 1)).size()));
  std::string n = std::to_string(i);
  return s.name + "_" + std::string(std::size_t(std::max(0, digits - int(n.size()))), '0') + n + ".png";
}

Json FrameRecord::to_json() const {
  return Json::object().set("index", index).set("file", file).set("t", t).set("pixels", pixels).set("orientations", orientations);
}

std::map<int, FrameRecord> recorded_frames(const Json& j, int frames_total) {
  std::map<int, FrameRecord> out;
  if (!j.get("frames") || !j.get("frames")->items()) return out;
  for (const Json& f : *j.get("frames")->items()) {
    FrameRecord r;
    r.index = int(f.get("index") && f.get("index")->number() ? *f.get("index")->number() : -1);
    if (r.index < 0 || r.index >= frames_total) continue;
    r.file = f.get("file") && f.get("file")->text() ? *f.get("file")->text() : "";
    r.t = f.get("t") && f.get("t")->number() ? *f.get("t")->number() : 0;
    r.pixels = f.get("pixels") && f.get("pixels")->text() ? *f.get("pixels")->text() : "";
    if (const Json* q = f.get("orientations")) r.orientations = *q;
    out[r.index] = r;
  }
  return out;
}

bool same_render(const Json& j, const std::string& scene_hash, const std::string& options_key) {
  return j.get("scene_hash") && j.get("scene_hash")->text() && *j.get("scene_hash")->text() == scene_hash && j.get("options") &&
         j.get("options")->dump() == options_key;
}

// The same scene at another version or with other options is the caller's to replace: its
// frames are stale.
std::optional<Json> folder_manifest(const fs::path& manifest, const scenes::Scene& scene) {
  if (path_kind(manifest) == PathKind::Missing) return std::nullopt;
  std::optional<Json> j;
  try {
    const FileBytes f = read_file(manifest, "manifest", 256 << 20);
    j = Json::parse(std::string(f.bytes.begin(), f.bytes.end()));
  } catch (const FileError& e) {
    throw CommandError(1, std::string(e.what()) + "; nothing was written");
  } catch (const std::exception&) {
    j.reset();
  }
  const Json* of = j ? j->get("scene") : nullptr;
  if (!j || !j->get("kaiten") || !of || !of->text())
    throw CommandError(1, manifest.string() + ": is not a manifest kaiten wrote, so kaiten will not replace it; choose another --out");
  if (fs::path(*of->text()).stem() != scene.name)
    throw CommandError(1, manifest.string() + ": holds the frames of another scene (" + *of->text() +
                              "); one folder holds one scene's frames: choose another --out");
  return j;
}

std::optional<LockHolder> lock_holder(const fs::path& folder) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) return std::nullopt;
  char id[64];  // as /proc/locks writes a file: major:minor in hex, the inode in decimal
  std::snprintf(id, sizeof id, "%02x:%02x:%llu", ::major(st.st_dev), ::minor(st.st_dev), static_cast<unsigned long long>(st.st_ino));
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    std::istringstream words(line);
    std::string number, kind, mode, access, file;
    long pid = 0;
    if (!(words >> number >> kind) || kind == "->" || kind != "FLOCK") continue;  // "->": a process waiting, not holding
    if (!(words >> mode >> access >> pid >> file) || file != id) continue;
    LockHolder h;
    h.pid = pid;
    const std::string proc = "/proc/" + std::to_string(pid);
    std::ifstream comm(proc + "/comm");
    if (!std::getline(comm, h.name)) h.gone = true;
    std::ifstream stat_file(proc + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
    const auto paren = text.rfind(')');  // the name may hold spaces and parentheses: the state follows the last ')'
    if (paren != std::string::npos && paren + 2 < text.size()) {
      const char state = text[paren + 2];
      h.stopped = state == 'T' || state == 't';
      h.gone = h.gone || state == 'Z' || state == 'X';
    }
    return h;
  }
  return std::nullopt;
}

std::string LockHolder::describe() const {
  std::string who = name == "kaiten" ? "another kaiten process (pid " + std::to_string(pid) + ")"
                  : name.empty()     ? "process " + std::to_string(pid)
                                     : "process " + std::to_string(pid) + " (" + name + ")";
  if (stopped) who += ", which is stopped (SIGSTOP or Ctrl-Z; kill -CONT " + std::to_string(pid) + " lets it go on)";
  if (gone) who += ", which is no longer running (a process it started may still hold the folder open)";
  return who;
}

FolderLock::FolderLock(const fs::path& folder, double wait_seconds, const std::function<void(const std::string&)>& on_notice)
    : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
  if (fd_ < 0) throw FileError(folder.string() + ": cannot lock the folder for the manifest: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  // Renders of one folder take turns at its manifest, each for a moment: a second of that
  // passes in silence. Longer, and the holder is named.
  const auto started = std::chrono::steady_clock::now();
  const auto quiet_until = started + std::chrono::duration<double>(std::clamp(wait_seconds, 0.0, 1.0));
  while (std::chrono::steady_clock::now() < quiet_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  }
  const std::optional<LockHolder> holder = lock_holder(folder);
  // Outside the first PID namespace (a container) /proc/locks leaves out a lock whose taker
  // has ended, and one taken in another namespace: then it cannot be named.
  const std::string who = holder ? holder->describe()
                                 : "a process /proc/locks does not name (the one that took the lock has ended, or runs in another PID "
                                   "namespace; a process it started may still hold the folder open)";
  char bound[32];
  std::snprintf(bound, sizeof bound, "%g", wait_seconds);
  if (on_notice && wait_seconds > 0) on_notice(folder.string() + "'s lock is held by " + who + "; waiting up to " + bound + " s (--wait)");
  const auto until = started + std::chrono::duration<double>(std::max(0.0, wait_seconds));
  for (;;) {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    if (errno != EWOULDBLOCK && errno != EINTR) break;
    if (std::chrono::steady_clock::now() >= until) {
      ::close(fd_), fd_ = -1;
      if (wait_seconds <= 0)  // a lock not waited for (a watch's folder): who holds it, and no talk of waiting
        throw CommandError(1, folder.string() + ": is locked by " + who + ", which writes there");
      throw CommandError(1, folder.string() + ": its lock was held for " + bound + " s by " + who +
                                "; stopped waiting (--wait SECONDS waits longer)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int e = errno;
  ::close(fd_), fd_ = -1;
  throw FileError(folder.string() + ": cannot lock the folder for the manifest: " + std::strerror(e));
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace kaiten::sequence
