#include "watch.h"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <thread>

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

// The folders of the files to watch, and the names in each.
using Watched = std::map<fs::path, std::set<std::string>>;

// A file in a folder that is gone (an include's folder moved away) is watched from the
// nearest folder that is there, for the name of the first one missing: its return is a
// change. That folder's own name is watched in its parent too: moving it away is one.
Watched watched_of(const std::set<fs::path>& files) {
  Watched w;
  for (const fs::path& f : files) {
    fs::path at = fs::absolute(f).lexically_normal(), name = at.filename();
    for (at = at.parent_path(); !at.empty() && at != at.root_path() && path_kind(at) != PathKind::Folder; at = at.parent_path())
      name = at.filename();
    if (path_kind(at) != PathKind::Folder) continue;
    w[at].insert(name.string());
    if (at.has_parent_path() && at != at.root_path()) w[at.parent_path()].insert(at.filename().string());  // the folder moved away
  }
  return w;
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

// inotify on each folder: a change to a watched name (written and closed, renamed into
// place, created, removed) ends the wait.
class Changes {
 public:
  Changes() : fd_(::inotify_init1(IN_CLOEXEC | IN_NONBLOCK)) {
    if (fd_ < 0) throw CommandError(1, std::string("--watch: cannot start inotify: ") + std::strerror(errno));
  }
  ~Changes() { ::close(fd_); }
  Changes(const Changes&) = delete;
  Changes& operator=(const Changes&) = delete;

  void watch(const Watched& w) {
    for (const auto& [wd, folder] : folders_) ::inotify_rm_watch(fd_, wd);
    folders_.clear(), names_ = w;
    for (const auto& [folder, names] : w) {
      const int wd = ::inotify_add_watch(fd_, folder.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MOVED_FROM | IN_ATTRIB);
      if (wd < 0) throw CommandError(1, "--watch: cannot watch " + folder.string() + ": " + std::strerror(errno));
      folders_[wd] = folder;
    }
  }
  // Whether a watched file changed within `timeout` (read through, so none is left queued).
  bool wait(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, int(timeout.count())) <= 0) return false;
    bool changed = false;
    alignas(inotify_event) char buf[16384];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) break;
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
        if (const auto it = folders_.find(e->wd); it != folders_.end() && e->len > 0 && names_[it->second].count(e->name)) changed = true;
        at += ssize_t(sizeof(inotify_event) + e->len);
      }
    }
    return changed;
  }

 private:
  int fd_;
  std::map<int, fs::path> folders_;
  Watched names_;
};

bool stopping(const WatchRequest& r) { return r.stop && r.stop->load(); }

}  // namespace

void watch(const WatchRequest& r) {
  const fs::path scene_file = r.render.scene;
  if (!r.render.out.empty() || !r.render.still.empty() || !r.render.videos.empty() || r.render.resume || r.render.frames)
    throw InputError("--watch writes a preview (a still and a sheet) into its own folder: --out names it; --still, --video, --frames and --resume belong to a render");
  if (r.render.part) throw InputError("--watch renders a preview of the whole animation: --part belongs to a farm's render");
  const fs::path folder = r.out.empty() ? fs::path("out") / (scene_file.stem().string() + "-preview") : r.out;
  if (const fs::path parent = fs::absolute(scene_file).parent_path(); path_kind(parent) != PathKind::Folder)
    throw InputError(scene_file.string() + ": its folder " + parent.string() + " is not there, so there is nothing to watch");
  std::error_code ec;
  if (path_kind(folder) == PathKind::Missing && !fs::create_directories(folder, ec) && ec)
    throw CommandError(1, folder.string() + ": cannot create the preview's folder: " + ec.message());
  if (path_kind(folder) != PathKind::Folder) throw InputError("--out " + folder.string() + ": is " + describe_path(folder) + ", not a folder");
  check_preview_folder(folder);
  const FolderLock lock(folder, 0);  // one watch a folder: another is refused, naming it
  bool page_written = false;
  const auto say = [&](const std::string& line) {
    if (r.on_line) r.on_line(line);
  };
  const auto complain = [&](const std::string& line) {
    if (r.on_error) r.on_error(line);
  };
  say("watching " + scene_file.string() + ": the preview is " + (folder / "index.html").string() + " (Ctrl-C stops)");

  Changes changes;
  std::set<fs::path> sources{scene_file};
  int version = 0, images = 0, rounds = 0;
  for (;;) {
    // One round: the scene read again and rendered, or its error said. Its files are watched
    // from before it reads them, so a change while it renders starts another round.
    changes.watch(watched_of(sources));
    const std::set<fs::path> watching = sources;
    ++version;
    const auto t0 = Clock::now();
    Json status = Json::object();
    std::string state;
    try {
      const scenes::Scene scene = scene_of(r.render);
      sources.clear();
      sources.insert(scene_file);
      sources.insert(scene.sources.begin(), scene.sources.end());
      scenes::FrameRenderer renderer(scene, r.render.threads);
      for (const std::string& w : renderer.warnings()) complain("warning: " + w);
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
        if (i == still) still_image = std::move(frame);
      }
      if (still_image.rgba.empty()) still_image = renderer.render(still);
      Outputs outputs;
      for (const fs::path& s : sources) outputs.add_input(s);
      outputs.write(folder / "preview.png", encode_png(still_image));
      outputs.write(folder / "sheet.png", encode_png(contact_sheet(scene, shown, folder, thumbs, spec)));
      images = version;
      char line[160];
      std::snprintf(line, sizeof line, "frame %d of %d (t = %.3f) and the sheet of %zu frames, %dx%d, in %.2f s", still, scene.frames,
                    scene.time(still), shown.size(), scene.width, scene.height, std::chrono::duration<double>(Clock::now() - t0).count());
      state = line;
      say("rendered " + scene.name + ": " + state);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {  // the scene's error: said, shown, and the watch goes on
      status.set("error", std::string(e.what()));
      state = images ? "the last change does not render; the images are from the last one that did" : "the scene does not render yet";
      complain(std::string("error: ") + e.what());
    }
    status.set("version", version).set("images", images).set("scene", scene_file.string()).set("state", state);
    {
      Outputs outputs;  // never over a file the scene reads (an include named index.html)
      for (const fs::path& source : sources) outputs.add_input(source);
      if (!page_written) outputs.write(folder / "index.html", std::string_view(kPage)), page_written = true;
      outputs.write(folder / "status.js", "kaitenPreview(" + status.dump() + ");\n");
    }
    if (r.rounds > 0 && ++rounds >= r.rounds) return;
    // Until a watched file changes, then until they settle.
    if (sources != watching) changes.watch(watched_of(sources));
    while (!changes.wait(std::chrono::milliseconds(200)))
      if (stopping(r)) return;
    while (changes.wait(std::chrono::milliseconds(int(r.settle * 1000)))) {
    }
    if (stopping(r)) return;
  }
}

}  // namespace kaiten::sequence
