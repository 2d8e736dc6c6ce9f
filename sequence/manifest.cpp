#include "manifest.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>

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

FolderLock::FolderLock(const fs::path& folder) : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
  if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw FileError(folder.string() + ": cannot lock the folder for the manifest");
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace kaiten::sequence
