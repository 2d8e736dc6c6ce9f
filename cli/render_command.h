// `kaiten render SCENE.toml`: a scene file to a PNG frame sequence, a manifest and a contact
// sheet (scenes/README.md has the format; the README the command).
//
// The pipeline: frames render in order on the calling thread (the rasterizer spreads each
// over the cores) while encoder threads turn finished frames into PNGs and write them,
// through a queue of a few frames, so memory stays bounded whatever the length. Frame
// files are named by their index in the whole animation, so any range on any machine with
// any thread count gives the same file with the same bytes. With --video the same frames
// also go, in order, to ffmpeg (cli/video.h) through a queue of their own.
//
// manifest.json and sheet.png are written under a lock on the output folder, merging what
// other processes rendering other ranges into the same folder have recorded: a farm of
// processes gets one manifest and one sheet of every frame, never a corrupt one.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace kaiten::cli {

// The options of `kaiten render`, as the command line gives them.
struct RenderOptions {
  std::string scene, out, frames, still, size, video, lang = "en";
  // Chosen by measurement (README.md, "kaiten render"): libpng's sub filter at zlib level 2.
  int frame = -1, samples = 0, threads = 0, encoders = 0, compression = 2, filter = 16;
  double scale = 1;  // the canvas and every pixel size in it, multiplied (2 for print)
  std::vector<std::string> sets;
  bool quiet = false, resume = false;
};

// One render, as `kaiten render` runs it (kaiten figures runs one a scene). Throws
// InputError, CommandError, scenes::SceneError, FileError.
void run_render(const RenderOptions& options);

void add_render_command(CLI::App& app);

}  // namespace kaiten::cli
