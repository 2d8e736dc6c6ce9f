#include "render_command.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "arguments.h"
#include "json.h"
#include "renderer/draw/figure.h"
#include "scenes/frame.h"
#include "scenes/load.h"
#include "scenes/tracks.h"
#include "video.h"

#ifndef KAITEN_VERSION
#error "KAITEN_VERSION is set by CMake"
#endif

namespace kaiten::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// FNV-1a, 64 bits: the manifest's fingerprint of a frame's pixels and of the scene file.
std::string fnv1a(const std::uint8_t* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string frame_name(const scenes::Scene& s, int i) {
  const int digits = std::max(4, int(std::to_string(std::max(0, s.frames - 1)).size()));
  std::string n = std::to_string(i);
  return s.name + "_" + std::string(std::size_t(std::max(0, digits - int(n.size()))), '0') + n + ".png";
}

// A frame's line in the manifest.
struct FrameRecord {
  int index = -1;
  std::string file, pixels;
  double t = 0;
  Json orientations = Json::object();
  Json to_json() const {
    return Json::object().set("index", index).set("file", file).set("t", t).set("pixels", pixels).set("orientations", orientations);
  }
};

// The frames a manifest of this render (same_render) records.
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

// A manifest written for this scene file (its hash) and these options.
bool same_render(const Json& j, const std::string& scene_hash, const std::string& options_key) {
  return j.get("scene_hash") && j.get("scene_hash")->text() && *j.get("scene_hash")->text() == scene_hash && j.get("options") &&
         j.get("options")->dump() == options_key;
}

// A frame file as kaiten writes it: a PNG of 8 bits a channel, RGB or RGBA (IHDR's bit depth
// and colour type). A 16-bit file whose high bytes match would decode to the same pixels, but
// it is not the frame this run would write, so --resume renders it again.
constexpr std::uint64_t kMaxFrameBytes = std::uint64_t(4) << 30;
bool written_by_kaiten(const std::vector<std::uint8_t>& png) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return png.size() > 26 && std::equal(std::begin(kSignature), std::end(kSignature), png.begin()) && png[24] == 8 &&
         (png[25] == 2 || png[25] == 6);
}

// The memory this machine can give now (MemAvailable), or nothing when /proc does not say.
std::optional<std::uint64_t> available_memory() {
  std::ifstream in("/proc/meminfo");  // the kernel's, not a user's file: its size reads as 0
  for (std::string key; in >> key;) {
    std::uint64_t kb = 0;
    if (!(in >> kb)) break;
    if (key == "MemAvailable:") return kb * 1024;
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return std::nullopt;
}

// A folder's manifest, read once (nothing when there is none). A folder holds the frames of
// one scene: a manifest of another scene, or a manifest.json that is not kaiten's, is refused
// (CommandError), not replaced. The same scene at another version or with other options is
// the caller's to replace: its frames are stale.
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

std::string gigabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", double(bytes) / 1e9);
  return buf;
}

// A rendered frame, shared by the PNG encoder and the video.
using Frame = std::shared_ptr<const Image>;

// A bounded queue of rendered frames waiting for an encoder.
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : capacity_(capacity) {}
  void push(int index, Frame image) {
    std::unique_lock lock(m_);
    room_.wait(lock, [&] { return items_.size() < capacity_ || stopped_; });
    if (stopped_) return;
    items_.emplace_back(index, std::move(image));
    ready_.notify_one();
  }
  std::optional<std::pair<int, Frame>> pop() {
    std::unique_lock lock(m_);
    ready_.wait(lock, [&] { return !items_.empty() || closed_ || stopped_; });
    if (items_.empty() || stopped_) return std::nullopt;
    auto item = std::move(items_.front());
    items_.pop_front();
    room_.notify_one();
    return item;
  }
  void close() {
    std::lock_guard lock(m_);
    closed_ = true;
    ready_.notify_all();
  }
  void stop() {  // an encoder failed: everyone stops
    std::lock_guard lock(m_);
    stopped_ = true;
    ready_.notify_all(), room_.notify_all();
  }
  bool stopped() {
    std::lock_guard lock(m_);
    return stopped_;
  }

 private:
  std::size_t capacity_;
  std::mutex m_;
  std::condition_variable ready_, room_;
  std::deque<std::pair<int, Frame>> items_;
  bool closed_ = false, stopped_ = false;
};

// Frames done of all, frames a second, elapsed and ETA: redrawn in place on a terminal,
// a line every few seconds otherwise, nothing with --quiet.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2)), start_(Clock::now()) {}
  void frame_done() {
    std::lock_guard lock(m_);
    ++done_;
    if (quiet_) return;
    const auto now = Clock::now();
    if (done_ < total_ && now - last_ < (tty_ ? std::chrono::milliseconds(100) : std::chrono::seconds(5))) return;
    last_ = now;
    const double elapsed = seconds(now - start_), fps = elapsed > 0 ? done_ / elapsed : 0;
    const double eta = fps > 0 ? (total_ - done_) / fps : 0;
    char line[160];
    const int width = 24, filled = total_ ? done_ * width / total_ : width;
    std::snprintf(line, sizeof line, "[%s%s] %d/%d frames  %.1f frames/s  elapsed %.1f s  ETA %.1f s",
                  std::string(std::size_t(filled), '#').c_str(), std::string(std::size_t(width - filled), ' ').c_str(), done_, total_,
                  fps, elapsed, eta);
    std::cerr << (tty_ ? "\r" : "") << line << (tty_ && done_ < total_ ? "" : "\n") << std::flush;
  }

 private:
  int total_, done_ = 0;
  bool quiet_, tty_;
  Clock::time_point start_, last_{};
  std::mutex m_;
};

// An exclusive lock on the output folder while alive (flock on the folder itself: no lock
// file to leave behind). Other kaiten processes writing the same folder's manifest wait.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw FileError(folder.string() + ": cannot lock the folder for the manifest");
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

std::pair<int, int> parse_range(const std::string& text, int frames) {
  const auto colon = text.find(':');
  if (colon != std::string::npos && text.find(':', colon + 1) != std::string::npos)
    throw InputError("--frames " + text + ": expected A:B with one colon, a half-open range such as 0:" + std::to_string(frames));
  if (colon == std::string::npos) throw InputError("--frames " + text + ": expected A:B, a half-open range such as 0:" + std::to_string(frames));
  const auto a = colon == 0 ? 0 : parse_count(text.substr(0, colon), "--frames start");
  const auto b = colon + 1 == text.size() ? std::uint64_t(frames) : parse_count(text.substr(colon + 1), "--frames end");
  if (a >= b || b > std::uint64_t(frames))
    throw InputError("--frames " + text + ": the scene has frames 0 to " + std::to_string(frames - 1) + "; give A:B with A < B <= " +
                     std::to_string(frames));
  return {int(a), int(b)};
}

// The frames a contact sheet shows: up to 48, evenly spread over the whole animation,
// the first and the last among them.
std::set<int> sheet_indices(int frames_total) {
  std::set<int> out;
  const int most = 48;
  for (int k = 0; k < std::min(frames_total, most); ++k)
    out.insert(frames_total <= most ? k : int((std::int64_t(k) * (frames_total - 1) + (most - 1) / 2) / (most - 1)));
  return out;
}

// A thumbnail's size: the frame fitted into 240 x 240, so a tall or a wide frame makes a sheet
// of sensible size (a 1x100 frame once asked for a 516x24048 canvas).
std::pair<int, int> thumb_size(const scenes::Scene& s) {
  const double scale = 240.0 / std::max(s.width, s.height);
  return {std::max(1, int(std::lround(s.width * scale))), std::max(1, int(std::lround(s.height * scale)))};
}

// The contact sheet: the sheet's frames that are recorded, each with its number and t.
Image contact_sheet(const scenes::Scene& s, const std::map<int, FrameRecord>& frames, const fs::path& folder,
                    const std::map<int, Image>& thumbs) {
  std::vector<const FrameRecord*> chosen;
  for (int i : sheet_indices(s.frames))
    if (const auto it = frames.find(i); it != frames.end()) chosen.push_back(&it->second);
  if (chosen.empty()) return Image(1, 1);
  const int cols = int(std::min<std::size_t>(chosen.size(), 6)), rows = int((chosen.size() + std::size_t(cols) - 1) / std::size_t(cols));
  const auto [tw, th] = thumb_size(s);
  const int label = 24, gap = 12, cell = std::max(tw, 130);  // room for the caption under a narrow frame
  const int width = cols * cell + (cols + 1) * gap, height = rows * (th + label) + (rows + 1) * gap;
  Canvas canvas(width, height, {1, 1, 1});
  const Typesetter text = Typesetter::standard();
  TextStyle style;
  style.size = 14, style.halign = HAlign::Center, style.valign = VAlign::Middle;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const int x = gap + int(k % std::size_t(cols)) * (cell + gap) + (cell - tw) / 2, y = gap + int(k / std::size_t(cols)) * (th + label + gap);
    const auto it = thumbs.find(chosen[k]->index);
    Image thumb;
    if (it != thumbs.end()) {
      thumb = it->second;  // rendered by this run
    } else {  // rendered by another process into this folder
      try {
        thumb = downscale(read_image(folder / chosen[k]->file), tw, th, Encoding::Srgb);
      } catch (const FileError&) {
        continue;  // a frame another process has not written yet: its cell stays empty
      }
    }
    canvas.blit(thumb, x, y, Encoding::Srgb);
    char caption[64];
    std::snprintf(caption, sizeof caption, "%d   t = %.3f", chosen[k]->index, chosen[k]->t);
    text.draw(canvas, {float(x + tw / 2), float(y + th + label / 2)}, caption, style);
  }
  return canvas.to_image(Encoding::Srgb);
}

}  // namespace

void run_render(const RenderOptions& o) {
  const auto t_start = Clock::now();
  std::vector<scenes::Override> overrides;
  try {
    for (const std::string& s : o.sets) overrides.push_back(scenes::parse_override(s));
  } catch (const scenes::SceneError& e) {
    throw InputError(e.what());
  }
  if (!o.size.empty()) {
    const auto [w, h] = parse_size(o.size, "--size", FrameSettings::kMaxSize);
    overrides.push_back({"canvas.size", "[" + std::to_string(w) + ", " + std::to_string(h) + "]", "--size " + o.size});
  }
  if (o.samples) overrides.push_back({"canvas.samples", std::to_string(o.samples), "--samples " + std::to_string(o.samples)});
  scenes::Scene scene = scenes::load_scene(o.scene, overrides, o.lang);
  if (o.scale != 1) {  // the same figure, finer: the canvas and every size on it in pixels
    if (!(o.scale >= 0.125 && o.scale <= 8)) {
      char given[32];
      std::snprintf(given, sizeof given, "%g", o.scale);
      throw InputError(std::string("--scale ") + given + ": from 0.125 to 8");
    }
    const long w = std::lround(scene.width * o.scale), h = std::lround(scene.height * o.scale);
    if (w < 1 || h < 1 || w > FrameSettings::kMaxSize || h > FrameSettings::kMaxSize)
      throw InputError("--scale makes the canvas " + std::to_string(w) + "x" + std::to_string(h) + ", beyond 1 to " +
                       std::to_string(FrameSettings::kMaxSize) + " on each side");
    scene.width = int(w), scene.height = int(h), scene.pixel_scale = o.scale;
  }

  std::pair<int, int> range{0, scene.frames};
  if (!o.frames.empty() && o.frame >= 0) throw InputError("--frames and --frame both choose frames: give one");
  if (!o.frames.empty()) range = parse_range(o.frames, scene.frames);
  if (o.frame >= 0) {
    if (o.frame >= scene.frames)
      throw InputError("--frame " + std::to_string(o.frame) + ": the scene has frames 0 to " + std::to_string(scene.frames - 1));
    range = {o.frame, o.frame + 1};
  }
  std::optional<fs::path> ffmpeg;  // with --video: found before any work
  if (!o.video.empty()) {
    if (!o.still.empty()) throw InputError("--still writes one PNG; --video encodes a sequence: give one");
    video_format(o.video);  // throws for a name that asks for no format kaiten writes
    ffmpeg = find_ffmpeg();
  }

  Outputs outputs;
  for (const fs::path& source : scene.sources) outputs.add_input(source);  // the scene, its includes, its OBJs
  if (o.filter != 0 && (o.filter % 8 != 0 || o.filter < 8))
    throw InputError("--png-filter " + std::to_string(o.filter) + ": a sum of 8 (none), 16 (sub), 32 (up), 64 (average), 128 (Paeth), or 0");
  {  // A size the machine cannot hold is refused now, not by a failed allocation mid-way.
    const int encoders = o.still.empty() ? (o.encoders > 0 ? o.encoders : int(std::max(1u, std::thread::hardware_concurrency()))) : 0;
    const std::uint64_t frame = std::uint64_t(scene.width) * std::uint64_t(scene.height) * 4;
    // One frame rendering, two a encoder waiting, one being encoded by each, two for the video.
    const std::uint64_t need = scenes::FrameRenderer::bytes_per_frame(scene) + frame * std::uint64_t(3 * encoders + (o.video.empty() ? 0 : 2));
    if (const auto have = available_memory(); have && need > *have)
      throw CommandError(1, o.scene + ": at " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " a render needs about " +
                                gigabytes(need) + " of memory and this machine has " + gigabytes(*have) +
                                " free; render smaller (--size) or with fewer --encoders; nothing was written");
  }
  scenes::FrameRenderer renderer(scene, o.threads);
  if (!o.still.empty()) {  // one frame to one file
    if (!o.out.empty()) throw InputError("--still writes one file; --out names a folder for a sequence: give one");
    if (!o.frames.empty() || o.resume) throw InputError(std::string("--still writes one frame (choose it with --frame N); ") +
                                                        (o.resume ? "--resume" : "--frames") + " belongs to a sequence");
    try {
      outputs.plan(o.still), require_png_name(o.still);
    } catch (const FileError& e) {
      throw InputError(std::string("--still ") + e.what());
    }
    const int f = o.frame >= 0 ? o.frame : 0;
    write_png(outputs, o.still, renderer.render(f), {.compression = o.compression, .filter = o.filter});  // the bytes of the same frame in a sequence
    if (!o.quiet) std::cout << "wrote " << o.still << " (frame " << f << " of " << scene.name << ", " << scene.width << "x" << scene.height << ")\n";
    return;
  }

  // The scene's fingerprint covers every file it was read from (includes and OBJs too), so
  // --resume never keeps frames of an older style or mesh.
  std::string scene_hash;
  {
    std::vector<std::uint8_t> all;
    for (const fs::path& source : scene.sources) {
      const FileBytes bytes = read_file(source, "scene", kMaxObjBytes);
      all.insert(all.end(), bytes.bytes.begin(), bytes.bytes.end());
      all.push_back(0);
    }
    scene_hash = fnv1a(all.data(), all.size());
  }
  Json options = Json::object()
                     .set("size", Json::numbers(std::array{double(scene.width), double(scene.height)}))
                     .set("samples", scene.samples)
                     .set("lang", scene.lang)
                     .set("scale", scene.pixel_scale);
  Json sets = Json::array();
  for (const std::string& s : o.sets) sets.push(s);
  options.set("set", sets);
  const std::string options_key = options.dump();

  // The folder, every frame file, the manifest and the sheet: checked before the first frame.
  const fs::path folder = o.out.empty() ? fs::path("out") / scene.name : fs::path(o.out);
  const PathKind kind = path_kind(folder);
  if (kind != PathKind::Folder && kind != PathKind::Missing)
    throw InputError("--out " + folder.string() + ": is " + describe_path(folder) + ", not a folder");
  if (const std::size_t n = frame_name(scene, 0).size(); n > 255)
    throw CommandError(1, o.scene + ": the scene's name makes frame names of " + std::to_string(n) +
                              " bytes, more than a file name may have (255); rename the scene file");
  if (ffmpeg) {  // before any folder is made
    try {
      outputs.plan(o.video);  // its own folder, which must exist, like --still's
    } catch (const FileError& e) {
      throw InputError(std::string("--video ") + e.what());
    }
  }
  const std::optional<Json> found = kind == PathKind::Folder ? folder_manifest(folder / "manifest.json", scene) : std::nullopt;
  // The folders this run makes, deepest first: removed again if it stops before writing.
  std::vector<fs::path> made;
  for (fs::path p = folder; !p.empty() && path_kind(p) == PathKind::Missing; p = p.parent_path()) made.push_back(p);
  const auto unmake = [&] {
    std::error_code ignored;
    for (const fs::path& p : made) fs::remove(p, ignored);  // only empty folders go
  };
  std::error_code ec;
  if (kind == PathKind::Missing && !fs::create_directories(folder, ec) && ec)
    throw CommandError(1, folder.string() + ": cannot create the folder: " + ec.message());
  // --resume: a frame whose file decodes to the pixels its manifest records is done.
  std::vector<int> todo;
  std::map<int, FrameRecord> done;
  const std::map<int, FrameRecord> recorded =
      o.resume && found && same_render(*found, scene_hash, options_key) ? recorded_frames(*found, scene.frames) : std::map<int, FrameRecord>{};
  for (int f = range.first; f < range.second; ++f) {
    const auto it = recorded.find(f);
    if (it != recorded.end() && it->second.file == frame_name(scene, f)) {
      try {
        const FileBytes bytes = read_file(folder / it->second.file, "frame", kMaxFrameBytes);
        const Image existing = decode_image(bytes);
        if (written_by_kaiten(bytes.bytes) && fnv1a(existing.rgba.data(), existing.rgba.size()) == it->second.pixels) {
          done.emplace(f, it->second);
          outputs.add_input(folder / it->second.file);  // read to check it: never written by this run
          continue;
        }
      } catch (const FileError&) {
        // missing, truncated or not an image: rendered again
      }
    }
    todo.push_back(f);
  }
  try {
    // The frames, the manifest and the sheet are kaiten's own files: a link at one of their
    // names (which would be written through, over another frame or a file of the user's) is
    // refused.
    std::vector<fs::path> own{folder / "manifest.json", folder / "sheet.png"};
    for (int f = range.first; f < range.second; ++f) own.push_back(folder / frame_name(scene, f));
    for (const fs::path& p : own)
      if (fs::is_symlink(p)) throw FileError(p.string() + ": is a link; kaiten render writes its frames, manifest and sheet itself");
    for (int f : todo) outputs.plan(folder / frame_name(scene, f), folder);
    outputs.plan(folder / "manifest.json", folder), outputs.plan(folder / "sheet.png", folder);
    // A file already at a frame's name (or the sheet's) is replaced only in a folder whose
    // manifest shows it is this scene's render folder (kaiten writes the manifest before its
    // first frame): a folder of goldens, or of the user's files, is never written over.
    if (!found) {
      std::vector<std::string> mine{"sheet.png"};
      for (int f : todo) mine.push_back(frame_name(scene, f));
      for (const std::string& name : mine)
        if (path_kind(folder / name) != PathKind::Missing)
          throw FileError((folder / name).string() + ": is a file in a folder with no manifest of kaiten's (goldens, or yours?); kaiten will not replace it");
    }
  } catch (const FileError& e) {
    unmake();
    throw CommandError(1, std::string(e.what()) + "; nothing was written");
  }
  // The run goes ahead: temporaries a killed render (SIGKILL) left here are removed.
  for (const fs::path& dir : {folder, ffmpeg ? fs::path(o.video).parent_path() : folder})
    for (const fs::path& p : sweep_temporaries(dir.empty() ? fs::path(".") : dir))
      std::cerr << "kaiten: removed " << p.string() << ", a temporary a killed render left\n";

  const int count = int(todo.size());
  const int encoders = o.encoders > 0 ? o.encoders : int(std::max(1u, std::thread::hardware_concurrency()));
  FrameQueue queue(std::size_t(encoders) * 2);
  Progress progress(count, o.quiet);
  std::vector<FrameRecord> records(static_cast<std::size_t>(count));
  std::map<int, Image> thumbs;
  std::mutex thumbs_mutex, records_mutex;
  const std::set<int> on_sheet = sheet_indices(scene.frames);
  // The manifest: what is recorded already, the frames found done, and this run's frames
  // once their files are in place; written now and then during the run (so a killed
  // render loses nothing to --resume) and at the end with the sheet.
  const fs::path manifest = folder / "manifest.json";
  bool manifest_written = false;
  const auto write_manifest = [&](bool with_sheet) {
    const FolderLock lock(folder);
    // Another render may have started in this folder since: of another scene, or of this one
    // with other options. Then this one stops rather than replace its manifest.
    const std::optional<Json> current = folder_manifest(manifest, scene);  // read once, under the lock
    const bool ours = current && same_render(*current, scene_hash, options_key);
    if (manifest_written && current && !ours)
      throw CommandError(1, manifest.string() + ": another render of " + scene.name +
                                ", with other options or another version of the scene, has taken over this folder; stopped");
    manifest_written = true;
    std::map<int, FrameRecord> merged = ours ? recorded_frames(*current, scene.frames) : std::map<int, FrameRecord>{};
    for (const auto& [i, r] : done) merged[i] = r;
    {
      std::lock_guard records_lock(records_mutex);
      for (const FrameRecord& r : records)
        if (r.index >= 0) merged[r.index] = r;
    }
    Json frames = Json::array();
    for (const auto& [i, r] : merged) frames.push(r.to_json());
    const Json j = Json::object()
                       .set("kaiten", KAITEN_VERSION)
                       .set("scene", o.scene)
                       .set("scene_hash", scene_hash)
                       .set("options", options)
                       .set("frames_total", scene.frames)
                       .set("fps", scene.fps)
                       .set("frames", frames);
    outputs.write(manifest, j.dump() + "\n", Durability::Synced);
    if (with_sheet) write_png(outputs, folder / "sheet.png", contact_sheet(scene, merged, folder, thumbs));
  };
  write_manifest(false);  // now, before any frame: a manifest that cannot be replaced stops the run before its frames
  auto last_manifest = Clock::now();
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<long long> encode_ns{0};
  const auto [tw, th] = thumb_size(scene);
  // The video takes the frames in order from its own queue, on one thread, while the
  // encoders write the PNGs in any order.
  std::optional<VideoWriter> video;
  if (ffmpeg) video.emplace(*ffmpeg, outputs, o.video, scene.width, scene.height, scene.fps);
  FrameQueue to_video(2);
  const auto stop_all = [&] { queue.stop(), to_video.stop(); };
  const auto record_failure = [&] {
    std::lock_guard lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    stop_all();
  };
  std::thread video_thread;
  if (video)
    video_thread = std::thread([&] {
      while (auto item = to_video.pop()) {
        try {
          video->write(*item->second);
        } catch (...) {
          record_failure();
        }
      }
    });
  std::vector<std::thread> workers;
  for (int w = 0; w < encoders; ++w)
    workers.emplace_back([&] {
      while (auto item = queue.pop()) {
        try {
          const auto t0 = Clock::now();
          auto& [index, image] = *item;
          FrameRecord r;
          r.index = index, r.file = frame_name(scene, index), r.t = scene.time(index);
          r.pixels = fnv1a(image->rgba.data(), image->rgba.size());
          const std::vector<Quatd> world = scenes::world_orientations(scene, r.t);  // one pass, however deep the parents
          for (std::size_t i = 0; i < scene.objects.size(); ++i)
            r.orientations.set(scene.objects[i].name, Json::numbers(std::array{world[i].w, world[i].x, world[i].y, world[i].z}));
          outputs.write(folder / r.file, encode_png(*image, {.compression = o.compression, .filter = o.filter}));
          {
            std::lock_guard lock(records_mutex);  // recorded only once the file is in place
            records[std::size_t(std::lower_bound(todo.begin(), todo.end(), index) - todo.begin())] = std::move(r);
          }
          if (on_sheet.count(index)) {  // thumbnails only of the sheet's frames: memory stays bounded
            Image thumb = downscale(*image, tw, th, scene.encoding);
            std::lock_guard lock(thumbs_mutex);
            thumbs.emplace(index, std::move(thumb));
          }
          encode_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
          progress.frame_done();
        } catch (...) {
          record_failure();
        }
      }
    });
  const auto join_all = [&] {
    for (auto& t : workers) t.join();
    if (video_thread.joinable()) video_thread.join();
  };
  double render_s = 0;
  try {
    for (int f = range.first; f < range.second; ++f) {
      // --resume: a frame done needs no PNG, but the video needs its pixels: rendered again
      // (a frame depends only on its index), its file left alone.
      const bool png = !done.count(f);
      if (!png && !video) continue;
      if (queue.stopped()) break;
      const auto t0 = Clock::now();
      const Frame image = std::make_shared<const Image>(renderer.render(f));
      render_s += seconds(Clock::now() - t0);
      if (video) to_video.push(f, image);
      if (png) queue.push(f, image);
      if (Clock::now() - last_manifest > std::chrono::seconds(1)) write_manifest(false), last_manifest = Clock::now();
    }
  } catch (...) {
    stop_all();
    join_all();
    throw;
  }
  queue.close(), to_video.close();
  join_all();
  if (failure) std::rethrow_exception(failure);

  write_manifest(true);
  if (video) video->finish();  // after the manifest and the sheet: a failing ffmpeg costs only the video
  const double total_s = seconds(Clock::now() - t_start), encode_s = double(encode_ns.load()) * 1e-9;
  if (!o.quiet) {
    char line[256];
    std::snprintf(line, sizeof line, "rendered %d frames of %d:%d of %s into %s: rendering %.2f s, encoding %.2f s on %d threads, %.1f frames/s end to end",
                  count, range.first, range.second, scene.name.c_str(), folder.string().c_str(), render_s, encode_s, encoders,
                  total_s > 0 ? count / total_s : 0.0);
    std::cout << line << "\n";
    if (o.resume) std::cout << "resumed: " << done.size() << " frames were done already (their files match the manifest)\n";
    if (video)
      std::cout << "wrote " << o.video << " (" << video->frames() << " frames, " << scene.width << "x" << scene.height << " at "
                << scene.fps << " frames/s)\n";
  }
}

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* render = app.add_subcommand("render", "Render a scene file to a PNG frame sequence, a manifest and a contact sheet");
  render->add_option("scene", o->scene, "The scene file (TOML; see scenes/README.md)")->required();
  render->add_option("--out", o->out, "The output folder (default out/<scene name>/)");
  render->add_option("--frames", o->frames, "A half-open range A:B of frames (A: or :B work too)");
  render->add_option("--frame", o->frame, "One frame N")->check(whole_number(0, 1000000));
  render->add_option("--still", o->still, "Write one frame (--frame, default 0) to this .png, no sequence");
  render->add_option("--size", o->size, "WIDTHxHEIGHT, instead of the scene's canvas.size");
  render->add_option("--samples", o->samples, "1, 4 or 8, instead of the scene's canvas.samples")->check(one_of_counts({1, 4, 8}));
  render->add_option("--threads", o->threads, "Rasterizer threads; 0 = one per core")->check(whole_number(0, 256));
  render->add_option("--encoders", o->encoders, "PNG encoder threads; 0 = one per core")->check(whole_number(0, 64));
  render->add_option("--compression", o->compression, "zlib level of the PNGs, 0 to 9")->check(whole_number(0, 9))->capture_default_str();
  render->add_option("--png-filter", o->filter, "libpng filter set: 8 none, 16 sub, 32 up, 64 average, 128 Paeth, their sum to let libpng choose, 0 its default")->check(whole_number(0, 248))->capture_default_str();
  render->add_option("--set", o->sets, "KEY=VALUE: override one scene value, checked like the file (repeatable)")->allow_extra_args(false);  // one a --set: it never takes the scene's name
  render->add_option("--scale", o->scale, "Multiply the canvas and every size on it in pixels (text, lines, margins): 2 for print")
      ->check(finite_number())->capture_default_str();
  render->add_option("--lang", o->lang, "The language of the scene's texts written per language: en, ja, ...")->capture_default_str();
  render->add_flag("--quiet", o->quiet, "No progress and no summary");
  render->add_flag("--resume", o->resume, "Skip the frames whose files already hold the pixels the manifest records");
  render->add_option("--video", o->video, "Also stream the frames to ffmpeg into this .mp4 (H.264), .webm (VP9) or .gif");
  render->footer("Example: kaiten render scenes/examples/euler-vs-slerp.toml --frames 0:30 --set timeline.frames=60");
  render->callback([o] {
    try {
      run_render(*o);
    } catch (const scenes::SceneError& e) {
      throw CommandError(1, e.what());
    }
  });
}

}  // namespace kaiten::cli
