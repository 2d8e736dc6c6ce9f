#include "render_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "arguments.h"
#include "print.h"
#include "renderer/raster/raster.h"
#include "scenes/scene.h"
#include "sequence/render.h"
#include "sequence/watch.h"

namespace kaiten::cli {

namespace {

// The options of `kaiten render`, as the command line gives them.
struct RenderOptions {
  std::string scene, out, frames, part, still, size, gltf, print_size, lang = "en";
  std::vector<std::string> videos;
  int frame = -1, samples = 0, threads = 0, encoders = 0, compression = 2, filter = 16;
  double scale = 1, wait = 60, dpi = 0;
  std::vector<std::string> sets;
  bool quiet = false, resume = false, clean = false, watch = false, composed = false, gltf_every_frame = false, transparent = false;
  std::optional<int> sheet_frames, sheet_size;
};

// Frames done of all, frames a second, elapsed and ETA: redrawn in place on a terminal, a
// line every few seconds otherwise.
class ProgressLine {
 public:
  ProgressLine() : tty_(::isatty(2)) {}
  void operator()(const sequence::Progress& p) {
    const double now = p.elapsed_s;
    if (p.done < p.total && now - last_ < (tty_ ? 0.1 : 5.0)) return;
    last_ = now;
    const double fps = now > 0 ? p.done / now : 0, eta = fps > 0 ? (p.total - p.done) / fps : 0;
    char line[160];
    const int width = 24, filled = p.total ? p.done * width / p.total : width;
    std::snprintf(line, sizeof line, "[%s%s] %d/%d frames  %.1f frames/s  elapsed %.1f s  ETA %.1f s",
                  std::string(std::size_t(filled), '#').c_str(), std::string(std::size_t(width - filled), ' ').c_str(), p.done, p.total,
                  fps, now, eta);
    std::cerr << (tty_ ? "\r" : "") << line << (tty_ && p.done < p.total ? "" : "\n") << std::flush;
  }

 private:
  bool tty_;
  double last_ = -1e9;
};

sequence::RenderRequest request_of(const RenderOptions& o) {
  sequence::RenderRequest r;
  r.scene = o.scene, r.sets = o.sets, r.samples = o.samples, r.scale = o.scale, r.lang = o.lang;
  if (!o.size.empty()) r.size = parse_size(o.size, "--size", FrameSettings::kMaxSize);
  if (!o.frames.empty()) r.frames = parse_range(o.frames);
  if (!o.part.empty()) {  // I/N
    const auto slash = o.part.find('/');
    if (slash == std::string::npos || o.part.find('/', slash + 1) != std::string::npos)
      throw InputError("--part " + o.part + ": expected I/N, part I (from 0) of N equal parts, such as 0/4");
    r.part = std::pair{int(parse_count(o.part.substr(0, slash), "--part's I", 0, 1000000)), int(parse_count(o.part.substr(slash + 1), "--part's N", 1, 1000000))};
  }
  r.frame = o.frame, r.out = o.out, r.still = o.still, r.composed = o.composed;
  r.videos.assign(o.videos.begin(), o.videos.end());
  r.gltf = o.gltf, r.gltf_every_frame = o.gltf_every_frame;
  r.dpi = o.dpi, r.transparent = o.transparent;
  if (!o.print_size.empty()) r.print_width_mm = parse_length_mm(o.print_size, "--print-size");
  r.threads = o.threads, r.encoders = o.encoders, r.compression = o.compression, r.png_filter = o.filter, r.resume = o.resume;
  r.wait = o.wait, r.clean = o.clean, r.sheet_frames = o.sheet_frames, r.sheet_size = o.sheet_size;
  r.on_notice = [](const std::string& line) { std::cerr << "kaiten: " << printable(line) << "\n"; };
  if (!o.quiet) r.on_progress = ProgressLine();
  return r;
}

void print_summary(const RenderOptions& o, const sequence::RenderResult& s) {
  if (!o.still.empty()) {
    std::cout << "wrote " << printable(o.still) << " (frame " << s.first << " of " << printable(s.scene_name) << ", " << s.width << "x" << s.height
              << (s.uncomposed ? "; its poster frame as it is: the scene has no [figure] still or object still to compose" : "") << ")\n";
    return;
  }
  char line[160];  // the numbers; the names go whole, however long
  std::snprintf(line, sizeof line, ": rendering %.2f s, encoding %.2f s on %d threads, %.1f frames/s end to end", s.render_s, s.encode_s,
                s.encoders, s.total_s > 0 ? s.rendered / s.total_s : 0.0);
  std::cout << "rendered " << s.rendered << " frames of " << s.first << ":" << s.end << " of " << printable(s.scene_name) << " into "
            << printable(s.folder.string()) << line << "\n";
  if (o.resume) std::cout << "resumed: " << s.resumed << " frames were done already (their files match the manifest)\n";
  for (const sequence::RenderResult::Video& v : s.videos) {
    std::snprintf(line, sizeof line, " (%d frames, %dx%d at %g frames/s, %.3f s)", v.frames, s.width, s.height, v.fps, v.frames / v.fps);
    std::cout << "wrote " << printable(v.file.string()) << line << "\n";
  }
  if (!s.gltf.empty()) std::cout << "wrote " << printable(s.gltf.string()) << " (the scene as glTF 2.0: its objects, cameras and motion)\n";
}

}  // namespace

sequence::FrameRange parse_range(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw InputError("--frames " + text + ": expected A:B with one colon, a half-open range such as 0:30 (A: and :B too)");
  sequence::FrameRange range;
  range.as_given = text;
  range.first = colon == 0 ? 0 : int(parse_count(text.substr(0, colon), "--frames start", 0, 1000000000));
  if (colon + 1 != text.size()) range.end = int(parse_count(text.substr(colon + 1), "--frames end", 0, 1000000000));
  return range;
}


void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* render = app.add_subcommand("render", "Render a scene file to a PNG frame sequence, a manifest and a contact sheet");
  render->add_option("scene", o->scene, "The scene file (TOML; see docs/reference/scenes.md)")->required();
  render->add_option("--out", o->out, "The output folder (default out/<scene name>/)");
  render->add_option("--frames", o->frames, "A half-open range A:B of frames (A: or :B work too)");
  render->add_option("--frame", o->frame, "One frame N")->check(whole_number(0, 1000000));
  render->add_option("--part", o->part, "I/N: part I (from 0) of N equal parts of the frames, a farm task's share (Slurm: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)");
  render->add_option("--still", o->still, "Write one frame (--frame, default 0) to this .png, no sequence");
  render->add_flag("--composed", o->composed, "With --still: the figure's still, its [figure] poster frame with the ghosts, numbers and turns its still table asks for");
  render->add_option("--size", o->size, "WIDTHxHEIGHT, instead of the scene's canvas.size");
  render->add_option("--samples", o->samples, "1, 4 or 8, instead of the scene's canvas.samples")->check(one_of_counts({1, 4, 8}));
  render->add_option("--threads", o->threads, "Rasterizer threads; 0 = one per core")->check(whole_number(0, 256));
  render->add_option("--encoders", o->encoders, "PNG encoder threads; 0 = one per core")->check(whole_number(0, 64));
  render->add_option("--compression", o->compression, "zlib level of the PNGs, 0 to 9")->check(whole_number(0, 9))->capture_default_str();
  render->add_option("--png-filter", o->filter, "libpng filter set: 8 none, 16 sub, 32 up, 64 average, 128 Paeth, their sum to let libpng choose, 0 its default")->check(whole_number(0, 248))->capture_default_str();
  render->add_option("--set", o->sets, "KEY=VALUE: override one scene value, checked like the file (repeatable)")->allow_extra_args(false);  // one a --set: it never takes the scene's name
  render->add_option("--print-size", o->print_size, "WIDTH with its unit (80mm, 8cm, 3.15in): the canvas scaled, text and lines with it, to that width at --dpi (default 300)");
  render->add_flag("--transparent", o->transparent, "RGBA frames: the views' and the canvas's backgrounds clear (canvas.background = \"transparent\")");
  render->add_option("--dpi", o->dpi, "The resolution the PNGs say they are printed at (a pHYs chunk), 10 to 10000")->check(finite_number())->check(CLI::Range(10.0, 10000.0));
  render->add_option("--scale", o->scale, "Multiply the canvas and every size on it in pixels (text, lines, margins): 2 for print")
      ->check(finite_number())->capture_default_str();
  render->add_option("--lang", o->lang, "The language of the scene's texts written per language: en, ja, ...")->capture_default_str();
  render->add_flag("--quiet", o->quiet, "No progress and no summary");
  render->add_flag("--resume", o->resume, "Skip the frames whose files already hold the pixels the manifest records");
  render->add_option("--sheet-frames", o->sheet_frames, "The contact sheet shows at most this many frames (default 48): all, or every k-th and the last")
      ->check(whole_number(1, 1000));
  render->add_option("--sheet-size", o->sheet_size, "Each of the sheet's frames fitted into this many pixels square (default 240)")
      ->check(whole_number(16, 2048));
  render->add_flag("--clean", o->clean, "First remove the earlier render of this scene from --out (its frames, manifest and sheet), as its manifest shows");
  render->add_option("--wait", o->wait, "Seconds to wait when another process holds the folder's lock (a render of the same folder writing its manifest); 0: do not wait")
      ->check(finite_number())->check(CLI::Range(0.0, 86400.0))->capture_default_str();
  render->add_option("--video", o->videos, "Also stream the frames to ffmpeg into this .mp4 (H.264), .webm (VP9) or .gif (repeatable: each from the same pass)")
      ->allow_extra_args(false);
  render->footer("Example: kaiten render scenes/examples/euler-vs-slerp.toml --frames 0:30 --set timeline.frames=60");
  render->add_option("--gltf", o->gltf, "Also write the scene as glTF 2.0 to this .glb or .gltf: its objects, materials, cameras and motion, for Blender or three.js");
  render->add_flag("--gltf-every-frame", o->gltf_every_frame,
                   "With --gltf: every rotation as keys at every frame, for viewers that blend a rotation's numbers between keys instead of slerping (Blender)");
  render->add_flag("--watch", o->watch,
                   "Render a preview (the still and the sheet) into --out (default out/<scene>-preview/) with a page that reloads "
                   "itself, and again whenever the scene, an include or an OBJ changes, until Ctrl-C");
  render->callback([o] {
    try {
      if (o->watch) {
        if (!o->gltf.empty()) throw InputError("--watch renders a preview again and again; --gltf writes the scene once: give --gltf to a render");
        sequence::WatchRequest w;
        w.render = request_of(*o);
        w.out = o->out, w.frame = o->frame;
        w.render.out.clear(), w.render.on_progress = nullptr;
        w.on_line = [](const std::string& line) { std::cout << printable(line) << std::endl; };
        w.on_error = [](const std::string& line) { std::cerr << "kaiten: " << printable(line) << std::endl; };
        set_stop_note("the preview's files are whole");
        sequence::watch(w);
        return;
      }
      set_stop_note(o->still.empty() ? "every frame file in the folder is whole; those its manifest lists (rewritten every second) "
                                       "are what kaiten render --resume keeps"
                                     : "no partial file is left");
      const sequence::RenderResult result = sequence::render(request_of(*o));
      if (!o->quiet) print_summary(*o, result);
    } catch (const scenes::SceneError& e) {
      throw CommandError(1, e.what());
    }
  });
}

}  // namespace kaiten::cli
