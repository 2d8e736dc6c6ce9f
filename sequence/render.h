// kaiten sequence: a scene file rendered into a folder of PNG frames, a manifest and a
// contact sheet (and a video, or one still) — the job behind `kaiten render` and `kaiten
// figures`, for any program to call.
//
// The pipeline: frames render in order on the calling thread (the rasterizer spreads each
// over the cores) while encoder threads turn finished frames into PNGs and write them,
// through a queue of a few frames, so memory stays bounded whatever the length. Frame
// files are named by their index in the whole animation (manifest.h), so any range on any
// machine with any thread count gives the same file with the same bytes. With a video the
// same frames also go, in order, to ffmpeg (video.h) through a queue of their own.
//
// Everything is checked before the first frame (the scene, the range, the memory, the
// folder and every file to be written): a refused job writes nothing. Every file goes
// through the one writer (renderer/io/files.h). Errors: InputError (a value of the
// request), CommandError, FileError, scenes::SceneError; Cancelled when asked to stop.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../scenes/scene.h"

namespace kaiten::sequence {

// A half-open range of the scene's frames; an end of nothing is the scene's last frame + 1.
// `as_given` is the range as its writer wrote it ("0:30"), named in errors.
struct FrameRange {
  int first = 0;
  std::optional<int> end;
  std::string as_given;
};

struct Progress {
  int done = 0, total = 0;  // frames of this run whose files are in place
  double elapsed_s = 0;     // since the job began
};

struct RenderRequest {
  std::filesystem::path scene;               // the scene file (TOML; docs/reference/scenes.md)
  std::vector<std::string> sets;             // KEY=VALUE overrides, each checked like the file
  std::optional<std::pair<int, int>> size;   // instead of canvas.size
  int samples = 0;                           // 1, 4 or 8 instead of canvas.samples; 0: the scene's
  double scale = 1;                          // the canvas and every pixel size on it (2 for print)
  // For print: the PNGs say `dpi` (a pHYs chunk), and with `print_width_mm` the canvas is
  // scaled, text and lines with it, to that width at that resolution (instead of `scale`).
  double dpi = 0;
  double print_width_mm = 0;
  bool transparent = false;                  // canvas.background = "transparent": RGBA frames
  std::string lang = "en";                   // the language of the scene's texts
  std::optional<FrameRange> frames;          // a sequence of these frames (default all)
  // Or part I of N equal parts of the whole (a farm's task: Slurm's array index and count),
  // frames [I x frames / N, (I + 1) x frames / N).
  std::optional<std::pair<int, int>> part;
  int frame = -1;                            // or one frame (the still's, or a range of one)
  std::filesystem::path out;                 // the folder (default out/<scene name>/)
  std::vector<std::filesystem::path> videos;  // also videos of the frames, from the one pass: .mp4, .webm, .gif
  std::filesystem::path still;               // instead of a sequence: one frame to this .png
  std::filesystem::path gltf;                // also the scene as glTF 2.0: .glb or .gltf (scenes/gltf_out.h)
  bool gltf_every_frame = false;             // its rotations as keys at every frame (for Blender)
  // With `still` and no `frame`: the figure's still (FrameRenderer::render_still), its poster
  // frame composed as [figure] still asks; `kaiten render --still --composed`, `kaiten figures`.
  bool composed = false;
  int threads = 0, encoders = 0;             // rasterizer and PNG encoder threads; 0: one per core
  // Chosen by measurement (README.md, "kaiten render"): libpng's sub filter at zlib level 2.
  int compression = 2, png_filter = 16;
  bool resume = false;                       // keep the frames whose files hold the recorded pixels
  // Remove the earlier render of this scene from the folder first (its frames, manifest and
  // sheet), where its manifest shows it is one: a folder holds one render, and one with other
  // options is refused without this.
  bool clean = false;
  bool say_cleaned = true;                   // and say what was removed (figures, which always cleans, does not)
  // The contact sheet: at most this many frames, each fitted into this square (unset: 48 and
  // 240). A still has no sheet, so either given with --still is refused.
  std::optional<int> sheet_frames, sheet_size;
  double wait = 60;                          // seconds to wait for the folder's lock another process holds
  // Called after each frame's file is in place, one call at a time, from any thread.
  std::function<void(const Progress&)> on_progress;
  // What the job did besides its frames, a line each (a killed render's temporary removed).
  std::function<void(const std::string&)> on_notice;
  // A run that fails part way says what stands and how to go on; out of memory, also what
  // to make smaller. A command that renders for its own ends (figures) says its own words.
  std::string go_on = "kaiten render --resume goes on from them";
  std::string smaller = "render smaller (--size, --samples) or with fewer --encoders";
  // Set it (from any thread or a signal handler): the job stops after the frames in hand,
  // writes the manifest of those done (so a resume keeps them) and throws Cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

struct RenderResult {
  std::string scene_name;
  std::filesystem::path folder;        // the frames' folder (empty for a still)
  int width = 0, height = 0;           // of each frame
  double fps = 0;
  int first = 0, end = 0;              // the range rendered ([frame, frame + 1) for a still)
  int rendered = 0;                    // frames written by this job
  int resumed = 0;                     // frames kept, their files holding the recorded pixels
  int encoders = 0;
  bool uncomposed = false;             // --composed, but the scene composes no still: its poster frame as it is
  struct Video {
    std::filesystem::path file;
    int frames = 0;   // it holds (a GIF above 50 frames/s: fewer, evenly spread)
    double fps = 0;   // it plays at
  };
  std::vector<Video> videos;
  std::filesystem::path gltf;          // the glTF written, if asked
  double render_s = 0, encode_s = 0, total_s = 0;
};

struct Cancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The scene a request renders: the request's numbers checked, then the file read with its
// overrides and scale (what render() renders). Throws InputError, SceneError. `tried`, when
// given, is set to the files the load read or tried, also when it throws (scenes::load_scene).
scenes::Scene scene_of(const RenderRequest& request, std::vector<std::filesystem::path>* tried = nullptr);

// Runs the whole job. Throws as the header says; on any throw, no file is half-written and
// no temporary is left, and a folder the job made for nothing is removed.
RenderResult render(const RenderRequest& request);

// The layout check of `kaiten check-layout`: the request's frames (all by default; its scene,
// sets, size, samples, scale, lang, frames or frame and threads) rendered exactly as `render`
// would, and written nowhere; for each frame, every text printed over another or cut by its
// panel's edge (scenes::FrameRenderer::text_problems). Throws as render does.
struct LayoutProblem {
  int frame = 0;  // -1: the composed still's
  std::string what;
};
struct LayoutResult {
  std::string scene_name;
  int first = 0, end = 0;  // the frames checked
  // And, when the check takes all the frames of a scene that composes its still, the still
  // (FrameRenderer::render_still), whose ghosts' numbers and caption no frame has.
  bool still = false;
  std::vector<LayoutProblem> problems;
};
// With least_contrast above 0, a text drawn at a lower contrast against what it is on is a
// problem too (kLeastContrast: WCAG 2's AA ratio).
LayoutResult check_layout(const RenderRequest& request, float least_contrast = 0);

}  // namespace kaiten::sequence
