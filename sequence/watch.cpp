#include "watch.h"

#include <poll.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <vector>

#include "manifest.h"
#include "renderer/io/errors.h"
#include "renderer/io/files.h"
#include "renderer/io/image.h"
#include "renderer/io/json.h"
#include "scenes/frame.h"
#include "sheet.h"

namespace kaiten::sequence {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The page: the still and the sheet, the last error over them, and a poll of status.js that
// reloads the page when the version it shows is not the newest.
constexpr const char* kPage = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>kaiten preview</title>
<style>
body { font: 15px/1.45 "DejaVu Sans", sans-serif; margin: 20px; color: #212529; background: #f8f9fa; }
h1 { font-size: 18px; margin: 0 0 4px; }
#state { color: #495057; margin: 0 0 12px; }
#error { display: none; white-space: pre-wrap; background: #fff5f5; color: #c92a2a; border: 1px solid #ffa8a8; padding: 10px 12px; margin: 0 0 12px; font-family: "DejaVu Sans Mono", monospace; }
img { max-width: 100%; border: 1px solid #dee2e6; background: white; display: block; margin: 0 0 16px; }
</style>
</head>
<body data-version="0">
<h1 id="scene">kaiten preview</h1>
<p id="state">waiting for the first render</p>
<pre id="error"></pre>
<img id="still" alt="the preview's still">
<img id="sheet" alt="the contact sheet">
<script>
// status.js calls kaitenPreview({...}); the first call fills the page, a later one with
// another version reloads it.
let shown = null;
function kaitenPreview(s) {
  if (shown !== null && s.version !== shown) { location.reload(); return; }
  if (shown === null) {
    shown = s.version;
    document.body.dataset.version = s.version;
    document.title = "kaiten preview " + s.version + (s.error ? " (error)" : "");
    document.getElementById("scene").textContent = s.scene;
    document.getElementById("state").textContent = s.state;
    const error = document.getElementById("error");
    error.textContent = s.error || "";
    error.style.display = s.error ? "block" : "none";
    if (s.images) {
      document.getElementById("still").src = "preview.png?v=" + s.images;
      document.getElementById("sheet").src = "sheet.png?v=" + s.images;
    }
  }
}
function poll() {
  const script = document.createElement("script");
  script.src = "status.js?t=" + Date.now();
  script.onload = script.onerror = () => { script.remove(); setTimeout(poll, 300); };
  document.head.appendChild(script);
}
poll();
</script>
</body>
</html>
)PAGE";

// Lines out: a render's, an error (the scene's, or a file the watch cannot write), a notice.
struct Lines {
  std::function<void(const std::string&)> line, error, notice;
  void say(const std::string& s) const {
    if (line) line(s);
  }
  void complain(const std::string& s) const {
    if (error) error("error: " + s);
  }
  void warn(const std::string& s) const {
    if (error) error("warning: " + s);
  }
  void note(const std::string& s) const {
    if (notice) notice(s);
    else if (line) line(s);
  }
};

// A path made absolute, without "." or ".." or a trailing '/': how the watch compares names.
fs::path plain(const fs::path& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  return a.has_filename() || a == a.root_path() ? a : a.parent_path();
}

// The file and, when it is a link, each file its links name in turn, to the last: saving the
// file a linked scene names is a change, and so is the link pointed elsewhere. Each link's
// target is taken from the folder it really is in (its own folder may be reached by a link).
std::vector<fs::path> with_link_targets(const fs::path& file) {
  std::vector<fs::path> chain{plain(file)};
  std::error_code ec;
  for (int hop = 0; hop < 40 && fs::is_symlink(chain.back(), ec); ++hop) {  // 40: the kernel's own bound (ELOOP)
    const fs::path to = fs::read_symlink(chain.back(), ec);
    if (ec) break;
    chain.push_back(plain(to.is_absolute() ? to : fs::weakly_canonical(chain.back().parent_path(), ec) / to));
  }
  if (const fs::path real = fs::canonical(file, ec); !ec && real != chain.back()) chain.push_back(real);  // links in its folders too
  return chain;
}

// The folders of the files to watch, and the names in each.
using Watched = std::map<fs::path, std::set<std::string>>;

// A file in a folder that is gone (an include's folder moved away) is watched from the
// nearest folder that is there, for the name of the first one missing: its return is a
// change. That folder's own name is watched in its parent too: moving it away is one.
Watched watched_of(const std::set<fs::path>& files) {
  Watched w;
  for (const fs::path& file : files)
    for (const fs::path& f : with_link_targets(file)) {
      fs::path at = f, name = at.filename();
      for (at = at.parent_path(); !at.empty() && at != at.root_path() && path_kind(at) != PathKind::Folder; at = at.parent_path())
        name = at.filename();
      if (path_kind(at) != PathKind::Folder) continue;
      w[at].insert(name.string());
      if (at.has_parent_path() && at != at.root_path()) w[at.parent_path()].insert(at.filename().string());  // the folder moved away
    }
  return w;
}

// What tells a file's version without reading it (links followed): none when it is missing.
struct Stamp {
  FileId id;
  off_t size;
  long long mtime_ns;
  bool operator==(const Stamp&) const = default;
};
using Stamps = std::map<fs::path, std::optional<Stamp>>;
Stamps stamps_of(const std::set<fs::path>& files) {
  Stamps out;
  for (const fs::path& f : files) {
    struct stat st {};
    out[f] = ::stat(f.c_str(), &st) == 0 ? std::optional<Stamp>(Stamp{{st.st_dev, st.st_ino}, st.st_size,
                                                                       (long long)st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec})
                                         : std::nullopt;
  }
  return out;
}

// The preview's own files: written only into a folder of its own, empty or an earlier
// preview's (its page is kaiten's), never over a render's folder or a user's files.
constexpr const char* kOwn[] = {"index.html", "status.js", "preview.png", "sheet.png"};
void check_preview_folder(const fs::path& folder) {
  if (path_kind(folder / "manifest.json") != PathKind::Missing)
    throw InputError("--out " + folder.string() + ": holds a render (its manifest.json); --watch writes its preview into a folder of its own");
  bool any = false;
  for (const char* own : kOwn) any = any || path_kind(folder / own) != PathKind::Missing;
  if (!any) return;
  std::string page;
  try {
    const FileBytes f = read_file(folder / "index.html", "page", 1 << 20);
    page.assign(f.bytes.begin(), f.bytes.end());
  } catch (const FileError&) {
  }
  if (page.find("<title>kaiten preview</title>") == std::string::npos)
    throw InputError("--out " + folder.string() + ": holds files of a preview's names (index.html, status.js, preview.png, sheet.png) that "
                     "no kaiten preview wrote; --watch writes into an empty folder or an earlier preview's");
}

// The preview's folder as the watch holds it: the folder it found or made (its device and
// inode), whether its name was a link then, and its lock (one watch a folder). It is checked
// before every round's writes, as render checks its own (folder_gone), and its writes are held
// to it (Outputs::hold_folder): a link put in its place is never written through.
class PreviewFolder {
 public:
  explicit PreviewFolder(fs::path path) : path_(std::move(path)) {
    std::error_code ec;
    if (path_kind(path_) == PathKind::Missing && !fs::create_directories(path_, ec) && ec)
      throw CommandError(1, path_.string() + ": cannot create the preview's folder: " + ec.message());
    if (path_kind(path_) != PathKind::Folder) throw InputError("--out " + path_.string() + ": is " + describe_path(path_) + ", not a folder");
    take();
  }
  const fs::path& path() const { return path_; }
  FileId id() const { return id_; }

  // Whether its name still stands for the folder the watch holds, as a link or not as then.
  bool ours() const {
    struct stat st {}, named {};
    return ::lstat(path_.c_str(), &named) == 0 && ::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode) &&
           FileId{st.st_dev, st.st_ino} == id_ && S_ISLNK(named.st_mode) == link_;
  }

  // Whether this round may write. Removed: made again and held (Renewed: the page and the last
  // images go in again), said in a notice. Another folder in its place: taken as one given at
  // the start would be. A link put in its place, or a file: said, and nothing is written.
  enum class Ready { Same, Renewed, Refused };
  Ready ready(const Lines& lines, bool has_images) {
    if (ours()) return Ready::Same;
    struct stat named {};
    if (::lstat(path_.c_str(), &named) != 0 && (errno == ENOENT || errno == ENOTDIR)) {
      std::error_code ec;
      fs::create_directories(path_, ec);
      if (ec) return refuse(lines, ": the preview's folder was removed and cannot be made again: " + ec.message());
      if (!retake(lines)) return Ready::Refused;
      lines.note(path_.string() + ": the preview's folder was removed; made again, with its page" + (has_images ? " and the last images" : ""));
      return Ready::Renewed;
    }
    std::error_code ec;
    if (S_ISLNK(named.st_mode) && !link_)
      return refuse(lines, ": was replaced by a link to " + fs::read_symlink(path_, ec).string() +
                               "; nothing is written through it (the folder is made again once the link is gone)");
    if (path_kind(path_) != PathKind::Folder)
      return refuse(lines, ": is now " + describe_path(path_) + ", not a folder; nothing is written there (the folder is made again once it is gone)");
    if (!retake(lines)) return Ready::Refused;
    lines.note(path_.string() + ": is another folder than the one the watch began with (removed and made again?); the preview is written into it anew");
    return Ready::Renewed;
  }

 private:
  Ready refuse(const Lines& lines, const std::string& why) const {
    lines.complain(path_.string() + why);
    return Ready::Refused;
  }
  // The folder at the name now checked like one given at the start, locked and held.
  void take() {
    check_preview_folder(path_);
    lock_.reset();
    try {
      lock_.emplace(path_, 0);  // another watch of this folder is refused, naming it
    } catch (const CommandError& e) {
      throw CommandError(1, std::string(e.what()) + ": one watch a preview folder (stop the other, or give this one another --out)");
    }
    struct stat st {}, named {};
    if (::stat(path_.c_str(), &st) != 0 || ::lstat(path_.c_str(), &named) != 0)
      throw CommandError(1, path_.string() + ": the preview's folder went away as the watch took it: " + std::strerror(errno));
    id_ = {st.st_dev, st.st_ino}, link_ = S_ISLNK(named.st_mode);
  }
  bool retake(const Lines& lines) {
    try {
      take();
      return true;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      lines.complain(std::string(e.what()) + "; nothing is written there");
      return false;
    }
  }

  fs::path path_;
  FileId id_;
  bool link_ = false;
  std::optional<FolderLock> lock_;
};

// inotify on each folder: a change to a watched name (written and closed, written to, renamed
// into place, created, removed) ends the wait.
class Changes {
 public:
  Changes() : fd_(::inotify_init1(IN_CLOEXEC | IN_NONBLOCK)) {
    if (fd_ < 0) throw CommandError(1, std::string("--watch: cannot start inotify: ") + std::strerror(errno));
  }
  ~Changes() { ::close(fd_); }
  Changes(const Changes&) = delete;
  Changes& operator=(const Changes&) = delete;

  // The folders watched from now on. One watched before keeps its watch (the kernel gives a
  // folder one), so what happened there meanwhile is still queued, and read as a change.
  void watch(const Watched& w) {
    std::map<int, std::set<fs::path>> folders;
    for (const auto& [folder, names] : w) {
      const int wd = ::inotify_add_watch(fd_, folder.c_str(), IN_CLOSE_WRITE | IN_MODIFY | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MOVED_FROM | IN_ATTRIB);
      if (wd < 0 && (errno == ENOENT || errno == ENOTDIR)) continue;  // gone since: its name is watched in its parent
      if (wd < 0) throw CommandError(1, "--watch: cannot watch " + folder.string() + ": " + std::strerror(errno));
      folders[wd].insert(folder);
    }
    for (const auto& [wd, paths] : folders_)
      if (!folders.count(wd)) ::inotify_rm_watch(fd_, wd);
    folders_ = std::move(folders), names_ = w;
    std::erase_if(writing_, [&](const fs::path& p) { return !watches(p.parent_path(), p.filename().string()); });
  }

  // The watched names that changed within `timeout` (read through, so none is left queued);
  // events for other names in the same folders (an editor's temporary) do not end it early.
  std::set<fs::path> wait(std::chrono::milliseconds timeout) {
    std::set<fs::path> changed;
    const auto until = Clock::now() + timeout;
    while (changed.empty()) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now()).count();
      pollfd p{fd_, POLLIN, 0};
      if (left <= 0 || ::poll(&p, 1, int(left)) <= 0) break;
      alignas(inotify_event) char buf[16384];
      for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) > 0;)
        for (ssize_t at = 0; at < n;) {
          const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
          at += ssize_t(sizeof(inotify_event) + e->len);
          if (e->mask & IN_Q_OVERFLOW)  // events were lost: any file may have changed
            for (const auto& [folder, names] : names_)
              for (const std::string& name : names) changed.insert(folder / name);
          const auto it = folders_.find(e->wd);
          if (it == folders_.end() || e->len == 0) continue;
          for (const fs::path& folder : it->second)
            if (watches(folder, e->name)) changed.insert(folder / e->name), note_writer(folder / e->name, e->mask);
        }
    }
    return changed;
  }

  // Whether a watched file may be half-written: created or written to, and not closed (nor
  // renamed, nor removed) since.
  bool writing() const { return !writing_.empty(); }
  // Those writers taken to be done (see kHeldOpen): only a new write makes one again.
  void forget_writers() { writing_.clear(); }

 private:
  bool watches(const fs::path& folder, const std::string& name) const {
    const auto it = names_.find(folder);
    return it != names_.end() && it->second.count(name);
  }
  void note_writer(const fs::path& path, std::uint32_t mask) {
    struct stat st {};
    if (mask & (IN_CLOSE_WRITE | IN_MOVED_TO | IN_DELETE | IN_MOVED_FROM)) writing_.erase(path);
    else if ((mask & IN_MODIFY) || ((mask & IN_CREATE) && ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)))
      writing_.insert(path);  // a folder or a link made is whole at once
  }

  int fd_;
  std::map<int, std::set<fs::path>> folders_;  // one folder may be watched by two names (one through a link)
  Watched names_;
  std::set<fs::path> writing_;
};

bool stopping(const WatchRequest& r) { return r.stop && r.stop->load(); }

// A writer that keeps a file open without writing to it for this long is taken to be done with
// it (a tool that holds its files open would otherwise hold the preview back for ever); it is
// far longer than any save, and a later close is a change that renders again.
constexpr auto kHeldOpen = std::chrono::seconds(5);

// Until the files settle: no change of theirs for the settle time, their sizes and times the
// same at both ends of it, and none still open for writing (an editor that removes the scene and
// writes it again slowly). Only then is the scene read. False: stopped meanwhile.
bool settle(Changes& changes, const WatchRequest& r, const std::set<fs::path>& files) {
  const auto interval = std::chrono::milliseconds(std::max(1, int(r.settle * 1000)));
  Stamps before = stamps_of(files);
  auto unchanged_since = Clock::now();
  for (;;) {
    const bool changed = !changes.wait(interval).empty();
    if (stopping(r)) return false;
    Stamps now = stamps_of(files);
    if (changed || now != before) {
      before = std::move(now), unchanged_since = Clock::now();
      continue;
    }
    if (!changes.writing()) return true;
    if (Clock::now() - unchanged_since >= kHeldOpen) return changes.forget_writers(), true;
  }
}

// Whether the changes call for a round: any but those of the preview's own folder (its name,
// or a folder above it) while it is still the watch's own, as after the watch made it again.
bool calls_for_round(const std::set<fs::path>& changed, const PreviewFolder& folder) {
  const fs::path mine = plain(folder.path());
  for (const fs::path& c : changed)
    if (const fs::path rel = mine.lexically_relative(c); rel.empty() || *rel.begin() == "..") return true;
  return !changed.empty() && !folder.ours();
}

// One attempt at the preview: the scene read and rendered to PNGs, or the error that stopped
// it, and the files it read or tried (a missing include too), with their stamps as read.
struct Attempt {
  std::set<fs::path> tried;
  Stamps stamps;
  std::vector<std::uint8_t> still_png, sheet_png;
  std::string state, error;  // state: the render's line
};

void render_preview(const WatchRequest& r, const scenes::Scene& scene, const Lines& lines, Attempt& a) {
  const auto t0 = Clock::now();
  scenes::FrameRenderer renderer(scene, r.render.threads);
  for (const std::string& w : renderer.warnings()) lines.warn(w);
  if (r.frame >= scene.frames)
    throw InputError("--frame " + std::to_string(r.frame) + ": the scene has frames 0 to " + std::to_string(scene.frames - 1));
  const int still = r.frame >= 0 ? r.frame : std::clamp(scene.figure.poster_frame(scene.frames), 0, scene.frames - 1);
  const SheetSpec fallback, spec{.frames = r.render.sheet_frames.value_or(fallback.frames), .size = r.render.sheet_size.value_or(fallback.size)};
  const auto [tw, th] = thumb_size(scene, spec);
  std::map<int, FrameRecord> shown;
  std::map<int, Image> thumbs;
  Image still_image;
  for (int i : sheet_indices(scene.frames, spec)) {
    Image frame = renderer.render(i);
    FrameRecord record;
    record.index = i, record.file = frame_name(scene, i), record.t = scene.time(i);
    shown[i] = record;
    thumbs[i] = downscale(frame, tw, th, Encoding::Srgb);
    if (i == still && !(r.frame < 0 && scene.figure.still.composed)) still_image = std::move(frame);
  }
  // The figure's still, as `kaiten figures` writes it (composed where the scene asks), unless a frame was chosen.
  if (still_image.rgba.empty()) still_image = r.frame < 0 ? renderer.render_still() : renderer.render(still);
  a.still_png = encode_png(still_image);
  a.sheet_png = encode_png(contact_sheet(scene, shown, {}, thumbs, spec));
  char line[160];
  std::snprintf(line, sizeof line, "frame %d of %d (t = %.3f) and the sheet of %zu frames, %dx%d, in %.2f s", still, scene.frames,
                scene.time(still), shown.size(), scene.width, scene.height, std::chrono::duration<double>(Clock::now() - t0).count());
  a.state = line;
  lines.say("rendered " + scene.name + ": " + a.state);
}

Attempt attempt(const WatchRequest& r, const Lines& lines) {
  Attempt a;
  std::vector<fs::path> tried;
  std::optional<scenes::Scene> scene;
  try {
    scene.emplace(scene_of(r.render, &tried));
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    a.error = e.what();
  }
  a.tried = {r.render.scene};
  a.tried.insert(tried.begin(), tried.end());
  a.stamps = stamps_of(a.tried);  // at once: a change from here on is a change after the read
  if (!scene) return a;
  try {
    render_preview(r, *scene, lines, a);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    a.error = e.what(), a.still_png.clear(), a.sheet_png.clear();
  }
  return a;
}

// What the folder shows: the version of the last round and of its images, their bytes (to put
// back into a folder made again), and whether the page is in the folder.
struct Shown {
  int version = 0, images = 0;
  std::vector<std::uint8_t> still_png, sheet_png;
  bool page = false;
};

// The round's files written into the folder while it is still the watch's own: the new images,
// or the last good ones into a folder made again; the page where there is none; status.js. A
// file that cannot be written is said and left alone, and the watch goes on; in the first round
// it ends the watch (the folder cannot be written at all).
void publish(PreviewFolder& folder, const Attempt& a, Shown& shown, const WatchRequest& r, const Lines& lines) {
  ++shown.version;
  if (!a.error.empty()) lines.complain(a.error);
  const bool first = shown.version == 1;
  const PreviewFolder::Ready ready = folder.ready(lines, shown.images > 0);
  if (ready == PreviewFolder::Ready::Refused) return;  // said
  if (ready == PreviewFolder::Ready::Renewed) shown.page = false;
  Outputs outputs;  // never over a file the scene reads (an include named index.html)
  for (const fs::path& source : a.tried) outputs.add_input(source);
  outputs.hold_folder(folder.path(), folder.id());
  std::string error = a.error;
  const auto put = [&](const char* name, std::span<const std::uint8_t> bytes, const char* until) {
    const fs::path target = folder.path() / name;
    try {
      if (const PathKind kind = path_kind(target); kind != PathKind::Missing && kind != PathKind::RegularFile)
        throw FileError(target.string() + ": is " + describe_path(target) + ", not a file; left alone (" + until + ")");
      outputs.write(target, bytes);
      return true;
    } catch (const FileError& e) {
      if (first) throw;
      lines.complain(e.what());
      if (error.empty()) error = e.what();
      return false;
    }
  };
  const auto text = [](std::string_view s) { return std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); };
  bool written = false;
  if (!a.still_png.empty()) {
    const bool still = put("preview.png", a.still_png, "the page shows an earlier still");
    const bool sheet = put("sheet.png", a.sheet_png, "the page shows an earlier sheet");
    if ((written = still && sheet)) shown.images = shown.version, shown.still_png = a.still_png, shown.sheet_png = a.sheet_png;
  } else if (ready == PreviewFolder::Ready::Renewed && shown.images > 0) {
    put("preview.png", shown.still_png, "the page shows no still"), put("sheet.png", shown.sheet_png, "the page shows no sheet");
  }
  if (!shown.page) shown.page = put("index.html", text(kPage), "there is no page to open");
  const std::string state = a.error.empty() ? (written ? a.state : "rendered, but its images could not be written")
                            : shown.images  ? "the last change does not render; the images are from the last one that did"
                                            : "the scene does not render yet";
  Json status = Json::object();
  if (!error.empty()) status.set("error", error);
  status.set("version", shown.version).set("images", shown.images).set("scene", r.render.scene.string()).set("state", state);
  put("status.js", text("kaitenPreview(" + status.dump() + ");\n"), "the page learns of no new render until it is gone");
}

}  // namespace

void watch(const WatchRequest& r) {
  const fs::path scene_file = r.render.scene;
  if (!r.render.out.empty() || !r.render.still.empty() || !r.render.videos.empty() || r.render.resume || r.render.frames)
    throw InputError("--watch writes a preview (a still and a sheet) into its own folder: --out names it; --still, --video, --frames and --resume belong to a render");
  if (r.render.part) throw InputError("--watch renders a preview of the whole animation: --part belongs to a farm's render");
  if (const fs::path parent = fs::absolute(scene_file).parent_path(); path_kind(parent) != PathKind::Folder)
    throw InputError(scene_file.string() + ": its folder " + parent.string() + " is not there, so there is nothing to watch");
  PreviewFolder folder(r.out.empty() ? fs::path("out") / (scene_file.stem().string() + "-preview") : r.out);
  const Lines lines{r.on_line, r.on_error, r.render.on_notice};
  lines.say("watching " + scene_file.string() + ": the preview is " + (folder.path() / "index.html").string() + " (Ctrl-C stops)");

  // The files of the last attempt are watched, with the folder's own name (its loss is a
  // change), and read only once they have settled.
  Changes changes;
  const auto watched = [&](const std::set<fs::path>& files) {
    std::set<fs::path> all = files;
    all.insert(folder.path());
    return watched_of(all);
  };
  changes.watch(watched({scene_file}));
  if (!settle(changes, r, {scene_file})) return;
  Shown shown;
  for (int rounds = 1;; ++rounds) {
    const Attempt a = attempt(r, lines);
    publish(folder, a, shown, r, lines);
    if (r.rounds > 0 && rounds >= r.rounds) return;
    // What this attempt read or tried is watched from now on. One that changed since it was
    // read, before its watch began, starts the next round at once.
    changes.watch(watched(a.tried));
    if (stamps_of(a.tried) == a.stamps)
      while (!calls_for_round(changes.wait(std::chrono::milliseconds(200)), folder))
        if (stopping(r)) return;
    if (!settle(changes, r, a.tried)) return;
  }
}

}  // namespace kaiten::sequence
