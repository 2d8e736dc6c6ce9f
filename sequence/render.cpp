#include "render.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <climits>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "manifest.h"
#include "renderer/io/errors.h"
#include "renderer/io/files.h"
#include "renderer/io/image.h"
#include "renderer/io/json.h"
#include "renderer/io/memory.h"
#include "scenes/frame.h"
#include "scenes/gltf_out.h"
#include "scenes/load.h"
#include "scenes/tracks.h"
#include "sheet.h"
#include "video.h"

#ifndef KAITEN_VERSION
#error "KAITEN_VERSION is set by CMake"
#endif

namespace kaiten::sequence {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Videos = std::vector<std::unique_ptr<VideoWriter>>;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A frame file as kaiten writes it: a PNG of 8 bits a channel, RGB or RGBA (IHDR's bit depth
// and colour type). A 16-bit file whose high bytes match would decode to the same pixels, but
// it is not the frame this run would write, so a resume renders it again.
constexpr std::uint64_t kMaxFrameBytes = std::uint64_t(4) << 30;
bool written_by_kaiten(const std::vector<std::uint8_t>& png) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return png.size() > 26 && std::equal(std::begin(kSignature), std::end(kSignature), png.begin()) && png[24] == 8 &&
         (png[25] == 2 || png[25] == 6);
}

// A rate as people write it: 50, 29.97.
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A PNG's width and height from its IHDR, for a file written_by_kaiten() accepted.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::vector<std::uint8_t>& png) {
  const auto be32 = [&](std::size_t at) {
    return std::uint32_t(png[at]) << 24 | std::uint32_t(png[at + 1]) << 16 | std::uint32_t(png[at + 2]) << 8 | png[at + 3];
  };
  return {be32(16), be32(20)};
}

std::string gigabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", double(bytes) / 1e9);
  return buf;
}

int encoder_count(int asked) { return asked > 0 ? asked : int(std::max(1u, std::thread::hardware_concurrency())); }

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

// The request's own numbers, checked as the command line checks its flags (a program calling
// the library gets the same one-line refusals): before the scene is read.
void check_request(const RenderRequest& r) {
  const auto within = [](int v, int lo, int hi, const char* what) {
    if (v < lo || v > hi)
      throw InputError(std::string(what) + " " + std::to_string(v) + ": from " + std::to_string(lo) + " to " + std::to_string(hi));
  };
  within(r.threads, 0, 256, "--threads");
  within(r.encoders, 0, 64, "--encoders");
  within(r.compression, 0, 9, "--compression");
  within(r.png_filter, 0, 248, "--png-filter");
  if (r.samples != 0 && r.samples != 1 && r.samples != 4 && r.samples != 8)
    throw InputError("--samples " + std::to_string(r.samples) + ": must be 1, 4 or 8");
  if (r.frame < -1) throw InputError("--frame " + std::to_string(r.frame) + ": a frame is 0 or more");
  if (r.size && (r.size->first < 1 || r.size->second < 1 || r.size->first > FrameSettings::kMaxSize || r.size->second > FrameSettings::kMaxSize))
    throw InputError("--size " + std::to_string(r.size->first) + "x" + std::to_string(r.size->second) + ": each side from 1 to " +
                     std::to_string(FrameSettings::kMaxSize));
  if (r.scene.empty()) throw InputError("no scene file given");
  if (r.clean && r.resume) throw InputError("--clean removes the frames --resume would keep: give one");
  if (r.sheet_frames) within(*r.sheet_frames, 1, 1000, "--sheet-frames");
  if (r.sheet_size) within(*r.sheet_size, 16, 2048, "--sheet-size");
  if ((r.sheet_frames || r.sheet_size) && !r.still.empty())
    throw InputError(std::string("--still writes one frame and no contact sheet; ") + (r.sheet_frames ? "--sheet-frames" : "--sheet-size") +
                     " belongs to a sequence");
  if (r.clean && !r.still.empty()) throw InputError("--clean empties a render folder; --still writes one file: give one");
  if (r.composed && r.still.empty()) throw InputError("--composed is the figure's still: it needs --still FILE.png");
  if (r.clean && r.part) throw InputError("--clean with --part would remove the frames the farm's other parts rendered: clean once, before the farm");
  if (r.part && !r.still.empty()) throw InputError("--part chooses a sequence's frames; --still writes one (--frame N): give one");
}

// The scene as the request changes it: overrides first (checked like the file), then the
// scale, which multiplies the canvas and every pixel size on it.
scenes::Scene load(const RenderRequest& r, std::vector<fs::path>* tried = nullptr) {
  std::vector<scenes::Override> overrides;
  try {
    for (const std::string& s : r.sets) overrides.push_back(scenes::parse_override(s));
  } catch (const scenes::SceneError& e) {
    throw InputError(e.what());
  }
  if (r.size) {
    const std::string w = std::to_string(r.size->first), h = std::to_string(r.size->second);
    overrides.push_back({"canvas.size", "[" + w + ", " + h + "]", "--size " + w + "x" + h});
  }
  if (r.samples) overrides.push_back({"canvas.samples", std::to_string(r.samples), "--samples " + std::to_string(r.samples)});
  if (r.transparent) overrides.push_back({"canvas.background", "\"transparent\"", "--transparent"});
  scenes::Scene scene = scenes::load_scene(r.scene, overrides, r.lang, tried);
  double scale = r.scale;
  if (r.print_width_mm > 0 && (r.scale != 1 || r.size))
    throw InputError(std::string("--print-size sizes the canvas, and so does ") + (r.size ? "--size" : "--scale") + ": give one");
  // The print size: the command line's, or the scene's where the command line sizes nothing.
  const bool scene_print = scene.print_width_mm > 0 && r.print_width_mm == 0 && r.scale == 1 && !r.size;
  if (r.print_width_mm > 0 || scene_print) {  // the width in pixels that size is at that resolution, text and lines with it
    const double mm = scene_print ? scene.print_width_mm : r.print_width_mm;
    const double dpi = r.dpi > 0 ? r.dpi : scene_print && scene.print_dpi > 0 ? scene.print_dpi : 300, pixels = mm / 25.4 * dpi;
    scale = pixels / scene.width;
    if (!(scale >= 0.125 && scale <= 8)) {
      char given[200];
      std::snprintf(given, sizeof given, "%s %gmm at %g dpi is %.0f pixels wide, %.3g times the scene's %d: kaiten scales a canvas 0.125 to 8 times",
                    scene_print ? (scene.print_at + ": canvas.print").c_str() : "--print-size", mm, dpi, pixels, scale, scene.width);
      throw InputError(given);
    }
  }
  if (scale != 1) {
    if (!(scale >= 0.125 && scale <= 8)) {
      char given[32];
      std::snprintf(given, sizeof given, "%g", scale);
      throw InputError(std::string("--scale ") + given + ": from 0.125 to 8");
    }
    const long w = std::lround(scene.width * scale), h = std::lround(scene.height * scale);
    if (w < 1 || h < 1 || w > FrameSettings::kMaxSize || h > FrameSettings::kMaxSize)
      throw InputError("--scale makes the canvas " + std::to_string(w) + "x" + std::to_string(h) + ", beyond 1 to " +
                       std::to_string(FrameSettings::kMaxSize) + " on each side");
    scene.width = int(w), scene.height = int(h), scene.pixel_scale = scale;
  }
  return scene;
}

std::pair<int, int> frame_range(const RenderRequest& r, const scenes::Scene& scene) {
  if (r.frames && r.frame >= 0) throw InputError("--frames and --frame both choose frames: give one");
  if (r.part && (r.frames || r.frame >= 0)) throw InputError("--part and --frames (or --frame) both choose frames: give one");
  if (r.part) {
    const auto [i, n] = *r.part;
    if (n < 1 || i < 0 || i >= n) throw InputError("--part " + std::to_string(i) + "/" + std::to_string(n) + ": give I/N with 0 <= I < N");
    if (n > scene.frames)  // said for every part alike, so a farm's tasks fail or run together
      throw InputError("--part " + std::to_string(i) + "/" + std::to_string(n) + ": the scene has " + std::to_string(scene.frames) +
                       " frames, fewer than " + std::to_string(n) + " parts; split it into at most " + std::to_string(scene.frames));
    const int a = int(std::int64_t(i) * scene.frames / n), b = int(std::int64_t(i + 1) * scene.frames / n);
    return {a, b};
  }
  if (r.frame >= 0) {
    if (r.frame >= scene.frames)
      throw InputError("--frame " + std::to_string(r.frame) + ": the scene has frames 0 to " + std::to_string(scene.frames - 1));
    return {r.frame, r.frame + 1};
  }
  if (!r.frames) return {0, scene.frames};
  const int a = r.frames->first, b = r.frames->end.value_or(scene.frames);
  if (a < 0 || a >= b || b > scene.frames)
    throw InputError("--frames " + r.frames->as_given + ": the scene has frames 0 to " + std::to_string(scene.frames - 1) +
                     "; give A:B with A < B <= " + std::to_string(scene.frames));
  return {a, b};
}

// A size the machine cannot hold is refused now, not by a failed allocation mid-way.
void check_memory(const RenderRequest& r, const scenes::Scene& scene) {
  const int encoders = r.still.empty() ? encoder_count(r.encoders) : 0;
  const std::uint64_t frame = std::uint64_t(scene.width) * std::uint64_t(scene.height) * 4;
  // One frame rendering, two a encoder waiting, one being encoded by each, two for the video.
  const std::uint64_t need = scenes::FrameRenderer::bytes_per_frame(scene) + frame * std::uint64_t(3 * encoders + (r.videos.empty() ? 0 : 2));
  if (const auto have = available_memory(); have && need > *have)
    throw CommandError(1, r.scene.string() + ": at " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                              " a render needs about " + gigabytes(need) + " of memory and this machine has " + gigabytes(*have) +
                              " free; render smaller (--size) or with fewer --encoders; nothing was written");
}

// The resolution the PNGs say: --dpi, else the scene's canvas.dpi where it is printed at its
// own size, else 300 for a print size, else none.
PngOptions png_options(const RenderRequest& r, const scenes::Scene& scene) {
  const bool scene_print = scene.print_width_mm > 0 && r.print_width_mm == 0 && r.scale == 1 && !r.size;
  const double print_dpi = r.print_width_mm > 0 ? 300 : scene_print ? (scene.print_dpi > 0 ? scene.print_dpi : 300) : 0;
  const double dpi = r.dpi > 0 ? r.dpi : print_dpi;
  return {.compression = r.compression, .filter = r.png_filter, .pixels_per_metre = std::uint32_t(std::lround(dpi / 0.0254))};
}
SheetSpec sheet_spec(const RenderRequest& r) {
  const SheetSpec fallback;
  return {.frames = r.sheet_frames.value_or(fallback.frames), .size = r.sheet_size.value_or(fallback.size)};
}

RenderResult render_still(const RenderRequest& r, const scenes::Scene& scene, scenes::FrameRenderer& renderer, Outputs& outputs) {
  if (!r.out.empty()) throw InputError("--still writes one file; --out names a folder for a sequence: give one");
  if (r.frames || r.resume)
    throw InputError(std::string("--still writes one frame (choose it with --frame N); ") + (r.resume ? "--resume" : "--frames") +
                     " belongs to a sequence");
  try {
    outputs.plan(r.still), require_png_name(r.still);
  } catch (const FileError& e) {
    throw InputError(std::string("--still ") + e.what());
  }
  if (r.composed && r.frame >= 0) throw InputError("--composed writes the figure's still, at its own frame; --frame chooses another: give one");
  const int f = r.composed ? scene.figure.poster_frame(scene.frames) : r.frame >= 0 ? r.frame : 0;
  const auto t0 = Clock::now();
  // The figure's still; or the bytes of the same frame in a sequence.
  write_png(outputs, r.still, r.composed ? renderer.render_still() : renderer.render(f), png_options(r, scene));
  RenderResult result;
  result.scene_name = scene.name, result.width = scene.width, result.height = scene.height, result.fps = scene.fps;
  result.first = f, result.end = f + 1, result.rendered = 1, result.render_s = seconds(Clock::now() - t0);
  result.uncomposed = r.composed && !scene.figure.still.composed;
  return result;
}

// What identifies this render in a manifest: the hash of every file the scene was read from
// (includes and OBJs too, so a resume never keeps frames of an older style or mesh) and the
// options that change its pixels.
struct Identity {
  std::string scene_hash;
  Json options;
  std::string options_key;  // options, dumped: compared as text
};

Identity identity(const RenderRequest& r, const scenes::Scene& scene) {
  Identity id;
  std::vector<std::uint8_t> all;
  for (const fs::path& source : scene.sources) {
    const FileBytes bytes = read_file(source, "scene", kMaxObjBytes);
    all.insert(all.end(), bytes.bytes.begin(), bytes.bytes.end());
    all.push_back(0);
  }
  id.scene_hash = fnv1a(all.data(), all.size());
  // What the --set values set, canonical and by key (the same values in any order or
  // spelling are the same render: a farm's tasks, --set canvas.samples=1 and --samples 1);
  // the size and samples they set are recorded below as the scene has them.
  std::vector<scenes::Override> overrides;
  for (const std::string& s : r.sets) overrides.push_back(scenes::parse_override(s));
  if (r.transparent) overrides.push_back({"canvas.background", "\"transparent\"", "--transparent"});  // as its --set would
  Json sets = Json::array();
  for (const std::string& s : scenes::canonical_overrides(overrides, {"canvas.size", "canvas.samples"})) sets.push(s);
  id.options = Json::object()
                   .set("size", Json::numbers(std::array{double(scene.width), double(scene.height)}))
                   .set("samples", scene.samples)
                   .set("lang", scene.lang)
                   .set("scale", scene.pixel_scale)
                   .set("set", sets);
  if (const PngOptions png = png_options(r, scene); png.pixels_per_metre)  // the frames' bytes say it: a resume at another keeps none
    id.options.set("pixels_per_metre", double(png.pixels_per_metre));
  id.options_key = id.options.dump();
  return id;
}

// The folder as the run finds it and what it will do there, decided before the first frame.
struct FolderPlan {
  fs::path folder;
  std::optional<FileId> id;            // the folder's device and inode once it exists
  // The folder held open from then on, so that when its name stops naming it the message can
  // say where it went: moved (with its frames) or removed (the kernel's " (deleted)").
  std::shared_ptr<const int> held;
  bool cleaned = false;                // --clean removed the earlier render of this scene
  // --resume in a folder whose manifest is lost or damaged: rebuilt from the frames on disk.
  // Each frame with a file is rendered again and compared with it, pixel for pixel: kept
  // when they are the same, refused (never replaced) when they differ.
  bool rebuild = false, damaged = false;
  std::set<int> on_disk;               // the frames to compare with their files
  std::optional<Json> found;           // its manifest, when it has one
  std::vector<fs::path> made;          // the folders this run made, deepest first
  std::vector<int> todo;               // the frames to render
  std::map<int, FrameRecord> done;     // the frames a resume keeps
  void unmake() const {
    std::error_code ignored;
    for (const fs::path& p : made) fs::remove(p, ignored);  // only empty folders go
  }
};

// A manifest.json that kaiten began and that is not whole: empty, or cut short (its text,
// spaces aside, is a beginning of '{"kaiten"' or begins with it, and does not parse). Anything
// else that is not a manifest is someone's file, never replaced.
bool damaged_manifest(const fs::path& manifest) {
  if (path_kind(manifest) != PathKind::RegularFile) return false;
  std::string text;
  try {
    const FileBytes f = read_file(manifest, "manifest", 256 << 20);
    text.assign(f.bytes.begin(), f.bytes.end());
  } catch (const FileError&) {
    return false;  // folder_manifest says why it cannot be read
  }
  try {
    Json::parse(text);
    return false;  // whole: folder_manifest judges it
  } catch (const std::exception&) {
  }
  std::string squeezed;
  for (char c : text)
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') squeezed += c;
  constexpr std::string_view kStart = "{\"kaiten\"";
  return squeezed.size() < kStart.size() ? kStart.substr(0, squeezed.size()) == squeezed : squeezed.rfind(kStart, 0) == 0;
}

// --resume: a frame whose file decodes to the pixels its manifest records is done.
void find_done(const RenderRequest& r, const scenes::Scene& scene, const Identity& id, std::pair<int, int> range, Outputs& outputs,
               FolderPlan& plan) {
  const std::map<int, FrameRecord> recorded = r.resume && plan.found && same_render(*plan.found, id.scene_hash, id.options_key)
                                                  ? recorded_frames(*plan.found, scene.frames)
                                                  : std::map<int, FrameRecord>{};
  for (int f = range.first; f < range.second; ++f) {
    const auto it = recorded.find(f);
    if (it != recorded.end() && it->second.file == frame_name(scene, f)) {
      try {
        const FileBytes bytes = read_file(plan.folder / it->second.file, "frame", kMaxFrameBytes);
        const Image existing = decode_image(bytes);
        if (written_by_kaiten(bytes.bytes) && same_digest(it->second.pixels, existing.rgba.data(), existing.rgba.size())) {
          plan.done.emplace(f, it->second);
          outputs.add_input(plan.folder / it->second.file);  // read to check it: never written by this run
          continue;
        }
      } catch (const FileError&) {
        // missing, truncated or not an image: rendered again
      }
    }
    plan.todo.push_back(f);
  }
}

// The files at frame names of the scene in a folder, by index: "<scene>_" and digits (any
// number of them, so an earlier render's longer names too) and ".png".
std::map<int, std::string> frame_files(const fs::path& folder, const scenes::Scene& scene) {
  std::map<int, std::string> out;
  const std::string prefix = scene.name + "_";
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + 4 || name.rfind(prefix, 0) != 0 || name.compare(name.size() - 4, 4, ".png") != 0) continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 4);
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    out.emplace(std::stoi(digits), name);
  }
  return out;
}

// A few file names, or the first and the last of many: "a_0061.png to a_0116.png".
std::string some_names(const std::vector<std::string>& names) {
  if (names.size() <= 3) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  }
  return names.front() + " to " + names.back();
}

// How a render's options differ from those a folder's manifest records: "samples 8 (the
// folder's: 4), size 640x360 (the folder's: 1280x720)".
std::string options_difference(const Json& here, const Json& there) {
  const auto shown = [](const std::string& key, const Json* v) -> std::string {
    if (!v) return "none";
    if (key == "size" && v->items() && v->items()->size() == 2 && (*v->items())[0].number() && (*v->items())[1].number())
      return number_text(*(*v->items())[0].number()) + "x" + number_text(*(*v->items())[1].number());
    if (v->text()) return *v->text();
    if (v->number()) return number_text(*v->number());
    if (key == "set" && v->items()) {  // the --set values, as given
      std::string all;
      for (const Json& e : *v->items()) all += (all.empty() ? "" : " ") + (e.text() ? *e.text() : e.dump());
      return all.empty() ? "none" : all;
    }
    return v->dump();
  };
  std::string out;
  for (const char* key : {"size", "samples", "scale", "lang", "set", "pixels_per_metre"}) {
    const Json *a = here.get(key), *b = there.get(key);
    if ((a ? a->dump() : "") == (b ? b->dump() : "")) continue;
    const std::string k = key;
    const std::string name = k == "set" ? "--set" : k == "pixels_per_metre" ? "the print resolution (pixels a metre)" : k;
    out += (out.empty() ? "" : ", ") + name + " " + shown(key, a) + " (the folder's: " + shown(key, b) + ")";
  }
  return out.empty() ? "options it does not record" : out;
}

// --clean: the earlier render of this scene the folder's manifest vouches for, removed
// before anything is written, under the folder's lock (a render writing there waits): the
// frames its manifest lists, each an 8-bit PNG as kaiten writes them, and files at the
// scene's frame names it does not list that are PNGs of the size it records (an earlier,
// longer render's); its sheet and manifest. Anything else at a frame name is left, and
// said. Every file is checked before the first is removed.
void clean_folder(const RenderRequest& r, const scenes::Scene& scene, std::pair<int, int> range, Outputs& outputs, FolderPlan& plan) {
  const FolderLock lock(plan.folder, r.wait, r.on_notice);
  const Json& manifest = *plan.found;
  std::set<std::string> listed;
  if (const Json* frames = manifest.get("frames"); frames && frames->items())
    for (const Json& f : *frames->items())
      if (const Json* file = f.get("file"); file && file->text()) listed.insert(*file->text());
  std::optional<std::pair<std::uint32_t, std::uint32_t>> size;  // the frames' size the manifest records
  if (const Json* o = manifest.get("options"); o && o->get("size") && o->get("size")->items() && o->get("size")->items()->size() == 2) {
    const auto& v = *o->get("size")->items();
    if (v[0].number() && v[1].number()) size = std::pair{std::uint32_t(*v[0].number()), std::uint32_t(*v[1].number())};
  }
  std::vector<std::string> removing, left;
  for (const auto& [index, name] : frame_files(plan.folder, scene)) {
    const fs::path p = plan.folder / name;
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) continue;
    bool kaitens = false;
    if (S_ISLNK(st.st_mode)) {
      kaitens = listed.count(name) > 0;  // a link is removed itself, never followed
    } else if (S_ISREG(st.st_mode)) {
      try {
        const std::vector<std::uint8_t> png = read_file(p, "frame", kMaxFrameBytes).bytes;
        kaitens = written_by_kaiten(png) && (listed.count(name) || (size && png_size(png) == *size));
      } catch (const FileError&) {
      }
    }
    (kaitens ? removing : left).push_back(name);
  }
  for (const char* own : {"sheet.png", "manifest.json"})
    if (path_kind(plan.folder / own) != PathKind::Missing) removing.push_back(own);
  // All checked first: a folder or a device among them, or where this run writes a frame,
  // stops it before anything goes.
  std::vector<std::string> checked = removing;
  for (int f = range.first; f < range.second; ++f) checked.push_back(frame_name(scene, f));
  for (const std::string& name : checked)
    if (struct stat st {}; ::lstat((plan.folder / name).c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw FileError((plan.folder / name).string() + ": is " + describe_path(plan.folder / name) + ", not a file kaiten wrote; nothing was removed");
  for (const std::string& name : removing) outputs.remove(plan.folder / name, plan.folder);
  plan.found.reset();
  plan.cleaned = true;
  const std::size_t frames = removing.size() - std::min<std::size_t>(removing.size(), 2);
  if (r.on_notice && r.say_cleaned)
    r.on_notice("--clean: removed the earlier render of " + scene.name + " from " + plan.folder.string() + ": " + std::to_string(frames) +
                (frames == 1 ? " frame" : " frames") + ", its manifest and sheet");
  if (r.on_notice && !left.empty())
    r.on_notice("--clean left " + some_names(left) + " in " + plan.folder.string() +
                ": at frame names, but not frames of that render (not PNGs kaiten wrote at its size)");
}

// The frames, the manifest and the sheet are kaiten's own files: a link at one of their names
// (which would be written through, over another frame or a file of the user's) is refused. A
// file already at a frame's name (or the sheet's) is replaced only in a folder whose manifest
// shows it is this scene's render folder (kaiten writes the manifest before its first frame):
// a folder of goldens, or of the user's files, is never written over.
void plan_files(const RenderRequest& r, const scenes::Scene& scene, std::pair<int, int> range, Outputs& outputs, const FolderPlan& plan) {
  const fs::path& folder = plan.folder;
  std::vector<fs::path> own{folder / "manifest.json", folder / "sheet.png"};
  for (int f = range.first; f < range.second; ++f) own.push_back(folder / frame_name(scene, f));
  for (const fs::path& p : own)
    if (fs::is_symlink(p)) throw FileError(p.string() + ": is a link; kaiten render writes its frames, manifest and sheet itself");
  for (int f : plan.todo) outputs.plan(folder / frame_name(scene, f), folder);
  outputs.plan(folder / "manifest.json", folder), outputs.plan(folder / "sheet.png", folder);
  if (plan.found || plan.damaged || plan.cleaned) return;  // a render folder of this scene, or one kaiten began
  // A folder with no manifest: a file at any frame's name of the whole animation, not only of
  // this run's range, is refused (the manifest this run writes would make a later run take
  // it for a stale frame of its own); those a rebuild compares are never replaced.
  const auto refuse = [&](const fs::path& p, bool frame) {
    throw FileError(p.string() + ": is a file in a folder with no manifest of kaiten's (goldens, or yours?); kaiten will not replace it" +
                    (frame ? " (if the folder is this scene's render and its manifest was lost, --resume rebuilds it)" : ""));
  };
  std::optional<int> first;  // the lowest, so the message does not depend on the folder's order
  for (const auto& [f, name] : frame_files(folder, scene))
    if (f < scene.frames && frame_name(scene, f) == name && !plan.on_disk.count(f) && (!first || f < *first)) first = f;
  if (first) refuse(folder / frame_name(scene, *first), true);
  // A rebuild writes the sheet again, over one kaiten could have written (an 8-bit RGB(A) PNG
  // of a size this scene's sheet has), never another file.
  const fs::path sheet = folder / "sheet.png";
  if (path_kind(sheet) != PathKind::Missing) {
    bool kaitens = false;
    try {
      const std::vector<std::uint8_t> png = read_file(sheet, "contact sheet", kMaxFrameBytes).bytes;
      if (plan.rebuild && written_by_kaiten(png)) {
        const auto [w, h] = png_size(png);
        kaitens = w <= INT_MAX && h <= INT_MAX && could_be_sheet(scene, int(w), int(h), sheet_spec(r));
      }
    } catch (const FileError&) {
    }
    if (!kaitens) refuse(sheet, false);
  }
}

// The folder, every frame file, the manifest and the sheet: checked before the first frame.
FolderPlan plan_folder(const RenderRequest& r, const scenes::Scene& scene, const Identity& id, std::pair<int, int> range,
                       Outputs& outputs) {
  FolderPlan plan;
  plan.folder = r.out.empty() ? fs::path("out") / scene.name : r.out;
  const fs::path& folder = plan.folder;
  const PathKind kind = path_kind(folder);
  if (kind != PathKind::Folder && kind != PathKind::Missing)
    throw InputError("--out " + folder.string() + ": is " + describe_path(folder) + ", not a folder");
  if (const std::size_t n = frame_name(scene, 0).size(); n > 255)
    throw CommandError(1, r.scene.string() + ": the scene's name makes frame names of " + std::to_string(n) +
                              " bytes, more than a file name may have (255); rename the scene file");
  for (const fs::path& video : r.videos) {  // before any folder is made
    try {
      outputs.plan(video);  // its own folder, which must exist, like a still's
    } catch (const FileError& e) {
      throw InputError(std::string("--video ") + e.what());
    }
  }
  if (kind == PathKind::Folder) {
    const fs::path manifest = folder / "manifest.json";
    const bool damaged = damaged_manifest(manifest);
    if (damaged && r.clean)
      throw CommandError(1, manifest.string() + ": is damaged, so nothing shows which files are the earlier render's: --clean removes "
                                                "only what a whole manifest of kaiten's lists (kaiten render --resume rebuilds it); nothing was written");
    if (damaged && !r.resume)
      throw CommandError(1, manifest.string() + ": is damaged (empty, or cut short); kaiten render --resume rebuilds it from the "
                                                "frames on disk; nothing was written");
    if (damaged)
      plan.rebuild = plan.damaged = true;
    else
      plan.found = folder_manifest(manifest, scene);
    // A folder holds one render: one of this scene with other options is refused, not
    // mixed with this one (its frames would stay beside this run's, its manifest replaced).
    const Json* options = plan.found ? plan.found->get("options") : nullptr;
    if (plan.found && !r.clean && (!options || options->dump() != id.options_key))
      throw CommandError(1, folder.string() + " holds a render of " + scene.name + " with other options: " +
                                options_difference(id.options, options ? *options : Json::object()) +
                                "; kaiten render --clean removes its frames, manifest and sheet first, or choose another --out; nothing was written");
    if (r.resume && !plan.found)
      for (int f = range.first; f < range.second; ++f)
        if (path_kind(folder / frame_name(scene, f)) == PathKind::RegularFile) plan.on_disk.insert(f), plan.rebuild = true;
  }
  for (fs::path p = folder; !p.empty() && path_kind(p) == PathKind::Missing; p = p.parent_path()) plan.made.push_back(p);
  std::error_code ec;
  if (kind == PathKind::Missing && !fs::create_directories(folder, ec) && ec)
    throw CommandError(1, folder.string() + ": cannot create the folder: " + ec.message());
  if (struct stat st {}; ::stat(folder.c_str(), &st) == 0) plan.id = FileId{st.st_dev, st.st_ino};
  if (const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); fd >= 0)
    plan.held = std::shared_ptr<const int>(new int(fd), [](const int* p) { ::close(*p), delete p; });
  std::vector<std::string> stale;  // frames of an earlier render that this one neither makes nor lists
  if (plan.found && r.clean) {
    if (fs::is_symlink(folder / "manifest.json"))
      throw CommandError(1, (folder / "manifest.json").string() + ": is a link; --clean removes only what a manifest kaiten wrote there lists; nothing was removed");
    try {
      clean_folder(r, scene, range, outputs, plan);
    } catch (const FileError& e) {
      throw CommandError(1, "--clean: " + std::string(e.what()) + "; the rest of the earlier render is left");
    }
  } else if (plan.found) {
    // Beyond this scene's frames (a shrunk timeline), and, when the scene has changed since,
    // the old ones outside this run's range: no manifest lists them once this one is written.
    const bool same_scene = same_render(*plan.found, id.scene_hash, id.options_key);
    for (const auto& [index, name] : frame_files(folder, scene))
      if (index >= scene.frames || name != frame_name(scene, index) || (!same_scene && (index < range.first || index >= range.second)))
        stale.push_back(name);
  }
  find_done(r, scene, id, range, outputs, plan);
  try {
    plan_files(r, scene, range, outputs, plan);
  } catch (const FileError& e) {
    plan.unmake();
    throw CommandError(1, std::string(e.what()) + "; nothing was written");
  }
  if (!stale.empty() && r.on_notice)
    r.on_notice(folder.string() + " holds " + std::to_string(stale.size()) + " frame" + (stale.size() == 1 ? "" : "s") +
                " of an earlier render that this one does not make, " + some_names(stale) +
                ": they stay, listed in no manifest; kaiten render --clean removes them first");
  if (plan.rebuild && r.on_notice)  // said once the folder's files are known to be the rebuild's to write
    r.on_notice((folder / "manifest.json").string() + (plan.damaged ? " is damaged" : " is missing") + ": --resume rebuilds it from the " +
                std::to_string(plan.on_disk.size()) + " frames on disk, each rendered again and compared with its file pixel "
                "for pixel: those that match are kept, one that differs is not replaced");
  return plan;
}

// The folder is not the one the run was given any more: removed, or removed and made again
// (another device or inode). Then nothing of the run is written there, a manifest least of all.
std::optional<std::string> folder_gone(const FolderPlan& plan) {
  struct stat st {};
  const bool named = ::stat(plan.folder.c_str(), &st) == 0;
  if (named && (!plan.id || FileId{st.st_dev, st.st_ino} == *plan.id)) return std::nullopt;
  // Where the folder the run was given is now, as the kernel names the descriptor held on it.
  std::string now;
  if (plan.held) {
    char link[4096];
    const ssize_t n = ::readlink(("/proc/self/fd/" + std::to_string(*plan.held)).c_str(), link, sizeof link - 1);
    if (n > 0) now.assign(link, std::size_t(n));
  }
  struct stat lst {};
  const bool linked = ::lstat(plan.folder.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode);
  const std::string in_place = !named ? "" : linked ? ", and a link to another folder put in its place" : ", and another folder made in its place";
  constexpr std::string_view kDeleted = " (deleted)";
  if (!now.empty() && !(now.size() >= kDeleted.size() && now.compare(now.size() - kDeleted.size(), kDeleted.size(), kDeleted) == 0))
    return plan.folder.string() + ": the folder was moved to " + now + " while the render ran" + in_place + "; the frames written before went with it, "
           "and nothing more of this render is written (kaiten render --resume renders what is missing)";
  if (!named)
    return plan.folder.string() + ": the folder was removed while the render ran, and its frames with it; nothing of this render stands";
  return plan.folder.string() + (linked ? ": the folder was removed while the render ran, and a link to another folder put in its place"
                                         : ": the folder was removed and made again while the render ran") +
         "; the frames written before are gone (kaiten render --resume renders what is missing)";
}

// A render's success means its frames, manifest and sheet are where it says: checked at the
// end that the folder is still the one it was given (its device and inode: not removed, not
// removed and made again) and holds every frame of the run and the manifest and sheet.
void check_folder_stands(const scenes::Scene& scene, const FolderPlan& plan) {
  if (const std::optional<std::string> gone = folder_gone(plan)) throw CommandError(1, *gone);
  std::vector<std::string> missing;
  std::vector<int> frames = plan.todo;
  for (const auto& [i, record] : plan.done) frames.push_back(i);
  std::sort(frames.begin(), frames.end());
  for (int i : frames)
    if (path_kind(plan.folder / frame_name(scene, i)) != PathKind::RegularFile) missing.push_back(frame_name(scene, i));
  for (const char* own : {"manifest.json", "sheet.png"})
    if (path_kind(plan.folder / own) != PathKind::RegularFile) missing.push_back(own);
  if (missing.size() == 1)
    throw CommandError(1, plan.folder.string() + ": " + missing.front() +
                              ", which this render wrote, is gone: removed while it ran? (kaiten render --resume writes it again)");
  if (!missing.empty())
    throw CommandError(1, plan.folder.string() + ": " + std::to_string(missing.size()) + " files this render wrote are gone (" +
                              missing.front() + ", ...): removed while it ran? (kaiten render --resume writes them again)");
}

// The frames of this run as their files come into place, and the manifest: what is recorded
// already, the frames found done, and this run's frames; written now and then during the run
// (so a killed render loses nothing to a resume) and at the end with the sheet.
class Recorder {
 public:
  Recorder(const RenderRequest& r, const scenes::Scene& scene, const Identity& id, const FolderPlan& plan, Outputs& outputs)
      : request_(r), scene_(scene), id_(id), plan_(plan), outputs_(outputs), rows_(plan.todo.size()),
        quats_(plan.todo.size() * scene.objects.size() * 4), on_sheet_(sheet_indices(scene.frames, sheet_spec(r))) {
    // A render of this very scene again (no --resume): the frames it has not replaced yet are
    // still the earlier run's, each as its record says (the same scene renders the same
    // bytes), so the manifest keeps their records until each is replaced. A run that fails
    // part way (a full disk) then leaves a manifest of every frame still on disk.
    if (plan.found && same_render(*plan.found, id.scene_hash, id.options_key))
      for (auto& [i, record] : recorded_frames(*plan.found, scene.frames))
        if (record.file == frame_name(scene, i) && std::binary_search(plan.todo.begin(), plan.todo.end(), i))
          previous_.emplace(i, std::move(record));
  }

  // A frame whose file is in place (thread-safe), with its thumbnail if the sheet shows it.
  // Kept as a row of plain numbers made when the run began: a record's own strings and Json,
  // made on an encoder thread and kept, pinned that thread's heap pages between the frames'
  // buffers (a 20,000-frame render grew by 2.4 KB a frame for 430 bytes of records).
  void frame_done(const FrameRecord& record, const Image& image) {
    if (on_sheet_.count(record.index)) {  // thumbnails only of the sheet's frames: memory stays bounded
      const auto [tw, th] = thumb_size(scene_, sheet_spec(request_));
      Image thumb = downscale(image, tw, th, scene_.encoding);
      std::lock_guard lock(m_);
      thumbs_.emplace(record.index, std::move(thumb));
    }
    std::lock_guard lock(m_);
    const auto slot = std::size_t(std::lower_bound(plan_.todo.begin(), plan_.todo.end(), record.index) - plan_.todo.begin());
    Row& row = rows_[slot];
    row.t = record.t, row.set = true;
    std::snprintf(row.pixels.data(), row.pixels.size(), "%s", record.pixels.c_str());
    for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
      const Json* q = record.orientations.get(scene_.objects[o].name);
      const Json::Array* wxyz = q ? q->items() : nullptr;
      for (std::size_t k = 0; k < 4; ++k)
        quats_[(slot * scene_.objects.size() + o) * 4 + k] = wxyz && wxyz->size() == 4 ? (*wxyz)[k].number().value_or(0) : 0;
    }
  }

  // This run's frames whose files are in place.
  int written() {
    std::lock_guard lock(m_);
    return int(std::count_if(rows_.begin(), rows_.end(), [](const Row& r) { return r.set; }));
  }
  // The earlier run's frames this one has not replaced, whose records the manifest keeps.
  int kept_from_before() {
    std::lock_guard lock(m_);
    int n = 0;
    for (std::size_t c = 0; c < rows_.size(); ++c) n += !rows_[c].set && previous_.count(plan_.todo[c]);
    return n;
  }

  // Under the folder's lock. Another render may have started in this folder since: of another
  // scene, or of this one with other options. Then this one stops rather than replace its
  // manifest. Called from one thread at a time.
  void write(bool with_sheet) {
    const fs::path manifest = plan_.folder / "manifest.json";
    const FolderLock lock(plan_.folder, request_.wait, request_.on_notice);
    if (const std::optional<std::string> gone = folder_gone(plan_)) throw CommandError(1, *gone);
    // Read under the lock, and only when it is not the file this run last wrote (its inode,
    // size and time unchanged): a long render would otherwise parse its own growing manifest
    // every second. (A damaged one being rebuilt: not until this run has replaced it.) The
    // frames it holds that are not this run's (another process's range) are kept.
    const std::optional<FileState> state = file_state(manifest);
    if (!(written_ && state && last_written_ && *state == *last_written_)) {
      const std::optional<Json> current = plan_.damaged && !written_ ? std::nullopt : folder_manifest(manifest, scene_);
      const bool ours = current && same_render(*current, id_.scene_hash, id_.options_key);
      if (written_ && current && !ours)
        throw CommandError(1, manifest.string() + ": another render of " + scene_.name +
                                  ", with other options or another version of the scene, has taken over this folder; stopped");
      others_.clear();
      if (ours)
        for (auto& [i, r] : recorded_frames(*current, scene_.frames))
          if (!plan_.done.count(i) && !std::binary_search(plan_.todo.begin(), plan_.todo.end(), i)) others_.emplace(i, std::move(r));
    }
    written_ = true;
    // The text as Json::dump() writes it, the frames appended one record at a time in index
    // order, from the three sources that never share an index (another process's, the ones
    // a resume kept, this run's): a tree of every record, and a merged copy of them, made a
    // 20,000-frame render hold several times the memory the records need.
    std::string text = Json::object()
                           .set("kaiten", KAITEN_VERSION)
                           .set("scene", request_.scene.string())
                           .set("scene_hash", id_.scene_hash)
                           .set("options", id_.options)
                           .set("frames_total", scene_.frames)
                           .set("fps", scene_.fps)
                           .set("frames", Json::array())
                           .dump();
    constexpr std::string_view kEmpty = "[]\n}";
    text.resize(text.size() - kEmpty.size());
    text += '[';
    // Streamed into the manifest's temporary 64 KiB at a time: its text is never whole in memory.
    StagedFile file = outputs_.stage(manifest);
    bool first = true;
    const auto add = [&](const FrameRecord& r) {
      text += first ? "\n" : ",\n";
      text.append(4, ' ');
      r.to_json().dump_into(text, 2);
      first = false;
      if (text.size() >= 65536) file.append(text), text.clear();
    };
    {
      std::lock_guard records_lock(m_);
      auto a = others_.begin();
      auto b = plan_.done.begin();
      std::size_t c = 0;  // this run's frame, or the earlier run's record of it until it is replaced
      const auto skip = [&] { while (c < rows_.size() && !rows_[c].set && !previous_.count(plan_.todo[c])) ++c; };
      for (skip();;) {
        const int ia = a != others_.end() ? a->first : INT_MAX, ib = b != plan_.done.end() ? b->first : INT_MAX;
        const int ic = c < rows_.size() ? plan_.todo[c] : INT_MAX;
        const int next = std::min({ia, ib, ic});
        if (next == INT_MAX) break;
        if (next == ia) add(a->second), ++a;
        else if (next == ib) add(b->second), ++b;
        else add(rows_[c].set ? record_at(c) : previous_.at(plan_.todo[c])), ++c, skip();
      }
    }
    text += first ? "]\n}\n" : "\n  ]\n}\n";
    file.append(text);
    file.commit(Durability::Synced);
    last_written_ = file_state(manifest);
    if (with_sheet) {  // the records of the frames the sheet shows, from the same three sources
      text = std::string();
      std::map<int, FrameRecord> shown;
      std::lock_guard records_lock(m_);
      for (int i : on_sheet_) {
        if (const auto it = others_.find(i); it != others_.end()) shown[i] = it->second;
        if (const auto it = plan_.done.find(i); it != plan_.done.end()) shown[i] = it->second;
        const auto k = std::size_t(std::lower_bound(plan_.todo.begin(), plan_.todo.end(), i) - plan_.todo.begin());
        if (k < plan_.todo.size() && plan_.todo[k] == i && rows_[k].set) shown[i] = record_at(k);
      }
      write_png(outputs_, plan_.folder / "sheet.png", contact_sheet(scene_, shown, plan_.folder, thumbs_, sheet_spec(request_)));
    }
  }

 private:
  const RenderRequest& request_;
  const scenes::Scene& scene_;
  const Identity& id_;
  const FolderPlan& plan_;
  Outputs& outputs_;
  std::mutex m_;
  struct Row {
    double t = 0;
    std::array<char, 32> pixels{};  // "xxh3:..."
    bool set = false;               // its file is in place
  };
  std::vector<Row> rows_;        // one per frame to render, in plan_.todo's order
  std::vector<double> quats_;    // rows_ x objects x (w, x, y, z): each object's world orientation
  // The manifest entry of rows_[k], as record_of made it.
  FrameRecord record_at(std::size_t k) const {
    FrameRecord r;
    r.index = plan_.todo[k], r.file = frame_name(scene_, r.index), r.t = rows_[k].t, r.pixels = rows_[k].pixels.data();
    for (std::size_t o = 0; o < scene_.objects.size(); ++o) {
      const double* q = &quats_[(k * scene_.objects.size() + o) * 4];
      r.orientations.set(scene_.objects[o].name, Json::numbers(std::array{q[0], q[1], q[2], q[3]}));
    }
    return r;
  }
  std::map<int, Image> thumbs_;
  const std::set<int> on_sheet_;
  bool written_ = false;
  // What identifies a file's version without reading it.
  struct FileState {
    dev_t device;
    ino_t inode;
    off_t size;
    long long mtime_ns;
    bool operator==(const FileState&) const = default;
  };
  static std::optional<FileState> file_state(const fs::path& p) {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) return std::nullopt;
    return FileState{st.st_dev, st.st_ino, st.st_size, (long long)st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec};
  }
  std::optional<FileState> last_written_;  // the manifest as this run last wrote it
  std::map<int, FrameRecord> others_;      // frames the manifest holds that are not this run's
  std::map<int, FrameRecord> previous_;    // this run's frames as the earlier run of the same render recorded them
};

// A frame's manifest entry: its file, t, pixel hash and every object's world orientation.
FrameRecord record_of(const scenes::Scene& scene, int index, const Image& image) {
  FrameRecord r;
  r.index = index, r.file = frame_name(scene, index), r.t = scene.time(index);
  r.pixels = xxh3(image.rgba.data(), image.rgba.size());
  const std::vector<Quatd> world = scenes::world_orientations(scene, r.t);  // one pass, however deep the parents
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    r.orientations.set(scene.objects[i].name, Json::numbers(std::array{world[i].w, world[i].x, world[i].y, world[i].z}));
  return r;
}

// What a folder holds after a run that failed: the frames its manifest records (`kept` of
// `all`, `before` of them the earlier run's that this one did not replace), and the files of
// this scene's frames that no manifest lists now (another version's, when the scene changed).
std::string what_stands(const scenes::Scene& scene, const FolderPlan& plan, int kept, int all, int before) {
  int unlisted = 0;
  const fs::path manifest = plan.folder / "manifest.json";
  std::optional<Json> m;
  try {
    m = folder_manifest(manifest, scene);
  } catch (const std::exception&) {
  }
  const std::map<int, FrameRecord> listed = m ? recorded_frames(*m, scene.frames) : std::map<int, FrameRecord>{};
  for (const auto& [i, name] : frame_files(plan.folder, scene)) unlisted += !listed.count(i) || listed.at(i).file != name;
  const std::string folder = plan.folder.string();
  std::string s = kept == 0 ? "no frame was written, and " + folder + "'s manifest lists none"
                            : std::to_string(kept) + " of " + std::to_string(all) + " frames are in " + folder + " and its manifest" +
                                  (before ? " (" + std::to_string(before) + " of them the earlier render's, not replaced)" : "");
  if (unlisted)
    s += "; " + std::to_string(unlisted) + " frame file" + (unlisted == 1 ? "" : "s") + " of an earlier render stay there, listed in no manifest"
         " (kaiten render --clean removes them)";
  return s;
}

// A run that failed part way, its error said with what stands: the frames in place are
// recorded in the manifest first (when it can be written), so the message can say how many
// and that --resume goes on from them. Out of memory names the bound the run met.
[[noreturn]] void fail_saying_what_stands(std::exception_ptr error, const RenderRequest& r, const scenes::Scene& scene,
                                          const FolderPlan& plan, Recorder& recorder) {
  std::string stands;
  try {
    if (folder_gone(plan)) throw std::runtime_error("gone");  // said below, and no manifest written into a folder made again
    recorder.write(false);
    const int before = recorder.kept_from_before(), kept = int(plan.done.size()) + recorder.written() + before;
    const int all = int(plan.done.size() + plan.todo.size());
    std::error_code ec;
    const bool alone = kept == 0 && !plan.made.empty() && fs::directory_iterator(plan.folder, ec) != fs::directory_iterator() &&
                       std::next(fs::directory_iterator(plan.folder, ec)) == fs::directory_iterator() && !ec &&
                       path_kind(plan.folder / "manifest.json") == PathKind::RegularFile;
    if (alone && fs::remove(plan.folder / "manifest.json", ec)) {  // a folder this run made, holding only its manifest
      plan.unmake();
      stands = "; nothing was written";
    } else {
      stands = "; " + what_stands(scene, plan, kept, all, before) + (kept > 0 ? ": " + r.go_on : "");
    }
  } catch (...) {  // the manifest cannot say it (the folder is gone, or taken over)
    if (const std::optional<std::string> gone = folder_gone(plan)) stands = "; " + *gone;
  }
  try {
    std::rethrow_exception(error);
  } catch (const std::bad_alloc&) {
    const std::string bound = memory_bound_text();
    throw CommandError(1, "out of memory while rendering " + scene.name + (bound.empty() ? "" : ": it met " + bound) + "; " +
                              r.smaller + stands);
  } catch (const CommandError& e) {
    throw CommandError(e.exit_code, e.what() + stands);
  } catch (const std::exception& e) {
    throw CommandError(1, e.what() + stands);
  }
}

// --resume with the manifest lost or damaged: each frame on disk rendered again and compared
// with its file, pixel for pixel, before anything is written. The same (and a PNG as kaiten
// writes them): done. One that differs stops the run, nothing written: with no whole manifest
// to say the folder is this scene's render, its files are not kaiten's to replace.
void rebuild_from_disk(const scenes::Scene& scene, scenes::FrameRenderer& renderer, FolderPlan& plan) {
  std::vector<fs::path> differ;
  for (int f : plan.on_disk) {
    const fs::path file = plan.folder / frame_name(scene, f);
    const Image image = renderer.render(f);
    bool same = false;
    try {
      const FileBytes bytes = read_file(file, "frame", kMaxFrameBytes);
      const Image existing = decode_image(bytes);
      same = written_by_kaiten(bytes.bytes) && existing.width == image.width && existing.height == image.height && existing.rgba == image.rgba;
    } catch (const ImageMemoryError&) {
      throw std::bad_alloc();  // memory, not the file: said as the run's out of memory, never as a frame that differs
    } catch (const FileError&) {  // unreadable, or not an image: not this frame
    }
    if (same)
      plan.done.emplace(f, record_of(scene, f, image));
    else
      differ.push_back(file);
  }
  const bool one = differ.size() == 1;
  if (!differ.empty())
    throw CommandError(1, differ.front().string() +
                              (one ? " is not the frame" : " and " + std::to_string(differ.size() - 1) + " more frames are not those") +
                              " of " + scene.name + " as it renders now; with no whole manifest to say this folder is its render, "
                              "kaiten will not replace " + (one ? "it (remove it to render it again" : "them (remove them to render them again") +
                              ", or choose another --out); nothing was written");
  std::erase_if(plan.todo, [&](int f) { return plan.done.count(f) > 0; });
}

// The pipeline (render.h): frames rendered here, PNGs encoded by `encoders` threads, the
// video fed in order by one more. The first failure anywhere stops every thread.
class Pipeline {
 public:
  Pipeline(const RenderRequest& r, const scenes::Scene& scene, scenes::FrameRenderer& renderer, const FolderPlan& plan,
           Recorder& recorder, Outputs& outputs, Videos& videos, Clock::time_point start)
      : r_(r), scene_(scene), renderer_(renderer), plan_(plan), recorder_(recorder), outputs_(outputs), videos_(videos), start_(start),
        encoders_(encoder_count(r.encoders)), queue_(std::size_t(encoders_) * 2) {}

  ~Pipeline() {  // a failure on the way out of run() leaves no thread running
    stop_all();
    join_all();
  }

  // Renders the range; returns the seconds spent rendering. Throws the first failure.
  double run(std::pair<int, int> range) {
    double render_s = 0;
    auto last_manifest = Clock::now();
    try {
      start_threads();
      for (int f = range.first; f < range.second; ++f) {
        if (r_.cancel && r_.cancel->load()) {
          cancelled_ = true;
          break;
        }
        // A resume keeps a frame's file, but the video needs its pixels: rendered again (a
        // frame depends only on its index), its file left alone.
        const bool png = !plan_.done.count(f);
        if (!png && videos_.empty()) continue;
        if (queue_.stopped()) break;
        const auto t0 = Clock::now();
        const Frame image = std::make_shared<const Image>(renderer_.render(f));
        render_s += seconds(Clock::now() - t0);
        if (!videos_.empty()) to_video_.push(f, image);
        if (png && workers_.empty())
          encode(f, *image);  // no encoder thread could start: this one encodes
        else if (png)
          queue_.push(f, image);
        if (Clock::now() - last_manifest > std::chrono::seconds(1)) recorder_.write(false), last_manifest = Clock::now();
      }
    } catch (...) {
      stop_all();
      join_all();
      throw;
    }
    queue_.close(), to_video_.close();
    join_all();
    if (failure_) std::rethrow_exception(failure_);
    return render_s;
  }
  bool cancelled() const { return cancelled_; }
  int encoders() const { return encoders_; }
  double encode_s() const { return double(encode_ns_.load()) * 1e-9; }

 private:
  void stop_all() { queue_.stop(), to_video_.stop(); }
  void record_failure() {
    std::lock_guard lock(failure_mutex_);
    if (!failure_) failure_ = std::current_exception();
    stop_all();
  }
  // The encoders, as many as the system will start (a thread or memory limit may refuse
  // some: fewer, said once; none, and the render thread encodes), and the video's feeder,
  // without which there is no video: its refusal ends the run.
  void start_threads() {
    const int asked = encoders_;
    for (int w = 0; w < asked; ++w) {
      try {
        workers_.emplace_back([this] {
          while (auto item = queue_.pop()) {
            try {
              encode(item->first, *item->second);
            } catch (...) {
              record_failure();
            }
          }
        });
      } catch (const std::system_error& e) {
        encoders_ = w;
        if (r_.on_notice)
          r_.on_notice("the system started " + std::to_string(w) + " of " + std::to_string(asked) + " encoder threads (" +
                       e.code().message() + ")" + (w == 0 ? ": the render thread encodes the frames itself" : ""));
        break;
      }
    }
    if (!videos_.empty()) {
      try {
        video_thread_ = std::thread([this] {
          while (auto item = to_video_.pop()) {
            try {
              for (auto& video : videos_) video->write(*item->second);
            } catch (...) {
              record_failure();
            }
          }
        });
      } catch (const std::system_error& e) {
        throw CommandError(1, "the system would not start the thread that feeds ffmpeg the video (" + e.code().message() + ")");
      }
    }
  }
  void encode(int index, const Image& image) {
    const auto t0 = Clock::now();
    FrameRecord record = record_of(scene_, index, image);
    outputs_.write(plan_.folder / record.file, encode_png(image, png_options(r_, scene_)));
    recorder_.frame_done(record, image);  // recorded only once the file is in place
    encode_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    std::lock_guard lock(progress_mutex_);
    ++done_;
    if (r_.on_progress) r_.on_progress({done_, int(plan_.todo.size()), seconds(Clock::now() - start_)});
  }
  void join_all() {
    for (auto& t : workers_) t.join();
    workers_.clear();
    if (video_thread_.joinable()) video_thread_.join();
  }

  const RenderRequest& r_;
  const scenes::Scene& scene_;
  scenes::FrameRenderer& renderer_;
  const FolderPlan& plan_;
  Recorder& recorder_;
  Outputs& outputs_;
  Videos& videos_;
  const Clock::time_point start_;
  int encoders_;  // asked for, then as many as started
  FrameQueue queue_, to_video_{2};
  std::vector<std::thread> workers_;
  std::thread video_thread_;
  std::exception_ptr failure_;
  std::mutex failure_mutex_, progress_mutex_;
  std::atomic<long long> encode_ns_{0};
  int done_ = 0;
  bool cancelled_ = false;
};

}  // namespace

scenes::Scene scene_of(const RenderRequest& r, std::vector<fs::path>* tried) {
  if (tried) *tried = {r.scene};
  check_request(r);
  return load(r, tried);
}

// --size makes the canvas larger, never what is on it: text, lines and margins keep their
// pixels, so 16 px text on a 4K frame is a caption no one reads. Said once, where the frame's
// shorter side is past 1080 pixels and --scale was not given.
std::string small_text_note(const RenderRequest& r, const scenes::Scene& scene) {
  const int side = std::min(scene.width, scene.height);
  if (!r.size || r.scale != 1 || side <= 1080) return {};
  char share[16];
  std::snprintf(share, sizeof share, "%.1f", 1600.0 / side);
  return "note: --size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
         " makes the canvas larger, not what is on it: text, lines and margins keep their pixel sizes (16 px text is " + share +
         "% of its height); to grow them with it, render at the scene's own size with --scale (--scale 3 makes 1280x720 into 3840x2160)";
}

RenderResult render(const RenderRequest& r) {
  const auto t_start = Clock::now();
  check_request(r);
  const scenes::Scene scene = load(r);
  const std::pair<int, int> range = frame_range(r, scene);
  std::optional<fs::path> ffmpeg;  // with a video: found before any work
  if (!r.videos.empty()) {
    if (!r.still.empty()) throw InputError("--still writes one PNG; --video encodes a sequence: give one");
    std::set<fs::path> named;
    for (const fs::path& video : r.videos) {
      video_format(video, scene.transparent);  // throws for a name that asks for no format kaiten writes, or no alpha where it is needed
      if (!named.insert(fs::absolute(video).lexically_normal()).second)
        throw InputError("--video " + video.string() + " is given twice: each --video names another file");
    }
    ffmpeg = find_ffmpeg();
  }
  if (r.gltf_every_frame && r.gltf.empty()) throw InputError("--gltf-every-frame says how --gltf writes rotations: give --gltf FILE too");
  if (!r.gltf.empty()) {
    if (!r.still.empty()) throw InputError("--still writes one PNG; --gltf writes the animation: give one");
    if (const std::string ext = r.gltf.extension().string(); ext != ".glb" && ext != ".gltf")
      throw InputError("--gltf " + r.gltf.string() + ": kaiten writes .glb (binary glTF) or .gltf (JSON, its data inside); the name's extension chooses");
  }
  Outputs outputs;
  outputs.on_swept = [&](const fs::path& p) {
    if (r.on_notice) r.on_notice("removed " + p.string() + ", a temporary a killed kaiten left");
  };
  for (const fs::path& source : scene.sources) outputs.add_input(source);  // the scene, its includes, its OBJs
  if (!r.gltf.empty()) outputs.plan(r.gltf);  // before any work: never an input, a link out, a folder
  if (r.png_filter != 0 && (r.png_filter % 8 != 0 || r.png_filter < 8))
    throw InputError("--png-filter " + std::to_string(r.png_filter) +
                     ": a sum of 8 (none), 16 (sub), 32 (up), 64 (average), 128 (Paeth), or 0");
  check_memory(r, scene);
  scenes::FrameRenderer renderer(scene, r.threads);
  if (r.on_notice)
    for (const std::string& w : renderer.warnings()) r.on_notice("warning: " + w);
  if (r.on_notice)
    if (const std::string note = small_text_note(r, scene); !note.empty()) r.on_notice(note);
  if (!r.still.empty()) {
    RenderResult still = render_still(r, scene, renderer, outputs);
    still.total_s = seconds(Clock::now() - t_start);
    return still;
  }

  const Identity id = identity(r, scene);
  FolderPlan plan = plan_folder(r, scene, id, range, outputs);
  if (plan.rebuild) rebuild_from_disk(scene, renderer, plan);
  // (Temporaries a killed render left are removed by outputs, the first time it writes into
  // a folder: the manifest, below, before any frame.)
  Recorder recorder(r, scene, id, plan, outputs);
  recorder.write(false);  // now, before any frame: a manifest that cannot be replaced stops the run before its frames
  Videos videos;
  for (const fs::path& file : r.videos) {
    videos.push_back(std::make_unique<VideoWriter>(*ffmpeg, outputs, file, scene.width, scene.height, scene.fps, range.second - range.first, scene.transparent));
    const VideoWriter& v = *videos.back();
    if (v.planned() < range.second - range.first && r.on_notice)
      r.on_notice(file.string() + " plays at " + number_text(v.rate()) + " frames/s, not " + number_text(scene.fps) +
                  ": a GIF counts time in hundredths of a second and players show a frame of under 2 for 10, so it holds " +
                  std::to_string(v.planned()) + " of the " + std::to_string(range.second - range.first) +
                  " frames, evenly spread (the first and the last among them), and lasts as long");
  }
  Pipeline pipeline(r, scene, renderer, plan, recorder, outputs, videos, t_start);
  RenderResult result;
  try {
    result.render_s = pipeline.run(range);
    if (!pipeline.cancelled()) recorder.write(true);  // the manifest and the sheet
  } catch (...) {
    fail_saying_what_stands(std::current_exception(), r, scene, plan, recorder);
  }
  if (pipeline.cancelled()) {
    recorder.write(false);  // the frames done, for a resume
    throw Cancelled("the render of " + scene.name + " was cancelled; the frames done are in " + plan.folder.string() +
                    "'s manifest, for a resume");
  }
  for (auto& video : videos) video->finish();  // after the manifest and the sheet: a failing ffmpeg costs only the videos
  if (!r.gltf.empty()) {
    const scenes::GltfOut gltf = scenes::scene_gltf(scene, renderer, r.gltf.extension() == ".glb", "kaiten " KAITEN_VERSION, r.gltf_every_frame);
    outputs.write(r.gltf, std::span<const std::uint8_t>(gltf.bytes));
    if (r.on_notice)
      for (const std::string& note : gltf.notes) r.on_notice("note: " + r.gltf.string() + ": " + note);
  }
  check_folder_stands(scene, plan);

  result.scene_name = scene.name, result.folder = plan.folder;
  result.width = scene.width, result.height = scene.height, result.fps = scene.fps;
  result.first = range.first, result.end = range.second;
  result.rendered = int(plan.todo.size()), result.resumed = int(plan.done.size());
  result.encoders = pipeline.encoders(), result.encode_s = pipeline.encode_s();
  for (const auto& video : videos) result.videos.push_back({video->target(), video->frames(), video->rate()});
  result.gltf = r.gltf;
  result.total_s = seconds(Clock::now() - t_start);
  return result;
}

LayoutResult check_layout(const RenderRequest& r, float least_contrast) {
  check_request(r);
  if (!r.out.empty() || !r.videos.empty() || !r.still.empty() || r.resume)
    throw InputError("a layout check writes nothing: --out, --video, --still and --resume belong to a render");
  const scenes::Scene scene = load(r);
  const auto [first, end] = frame_range(r, scene);
  check_memory(r, scene);
  scenes::FrameRenderer renderer(scene, r.threads);
  LayoutResult result{scene.name, first, end, false, {}};
  const auto start = std::chrono::steady_clock::now();
  for (int i = first; i < end; ++i) {
    if (r.cancel && r.cancel->load()) throw Cancelled("the layout check was stopped at frame " + std::to_string(i));
    renderer.draw(i);
    for (std::string& line : renderer.text_problems(least_contrast)) result.problems.push_back({i, std::move(line)});
    if (r.on_progress) r.on_progress({i - first + 1, end - first, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  if (scene.figure.still.composed && r.frame < 0 && !r.frames) {  // the still has texts of its own
    renderer.draw_still();
    for (std::string& line : renderer.text_problems(least_contrast)) result.problems.push_back({-1, std::move(line)});
    result.still = true;
  }
  return result;
}

}  // namespace kaiten::sequence
