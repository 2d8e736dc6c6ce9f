// kaiten sequence: a video of the frames (`kaiten render --video FILE`), streamed raw to ffmpeg.
//
// ffmpeg runs as a child (posix_spawn, no shell) reading RGBA frames on a pipe (stdin) and
// writing the staged temporary of the one writer (renderer/io/files.h, Outputs::stage), which is
// renamed over the target once ffmpeg has exited 0. The name's extension picks the format:
//   .mp4    H.264 (libx264), yuv420p, CRF 18, BT.709, +faststart; odd sizes padded to even
//           with the edge pixels (4:2:0 H.264 needs even sides)
//   .webm   VP9 (libvpx-vp9), yuv420p, CRF 30 in constant-quality mode, BT.709
//   .mov    ProRes 4444 (prores_ks), yuva444p10le with 16-bit alpha, BT.709: for an editor
//   .apng   animated PNG, RGBA, lossless, plays forever
//   .gif    one palette generated from every frame, dithered (sierra2_4a), only changed
//           rectangles redrawn. A GIF counts time in hundredths of a second, and players
//           show a frame of under 2 for 10 (Chromium, Firefox, ffprobe): above 50 frames/s
//           the frames are thinned evenly to 50 (the first and the last kept), so it plays
//           at its rate; at 50 or below each frame's delay is 2 or more and exact on average.
// A transparent scene's frames keep their alpha where the format holds it: .webm is then
// VP9 with alpha (yuva420p), .mov's 4444 and .apng keep it always; .mp4 and .gif hold none,
// and are refused for a transparent scene before anything is rendered.
// The child inherits nothing but its stdin (the pipe), stdout (/dev/null), stderr (an
// in-memory file whose last lines go into kaiten's message when ffmpeg fails) and the
// temporary as fd 3, opened by its /proc name: ffmpeg never creates a file by name, so a
// kaiten killed by a signal (the temporary removed by files.cpp's handler) leaves nothing;
// ffmpeg reads end of file and exits.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>

#include "../renderer/io/files.h"
#include "../renderer/io/image.h"

namespace kaiten::sequence {

enum class VideoFormat { Mp4, Webm, Mov, Apng, Gif };

// The most frames a second a GIF plays as written: a delay of 2 hundredths.
constexpr double kGifMaxRate = 50;

// The format the name's extension asks for (any case). Throws InputError naming the five,
// and, with `alpha` (a transparent scene), for a format that holds no alpha.
VideoFormat video_format(const std::filesystem::path& name, bool alpha = false);
// ffmpeg's path, found on PATH. Throws CommandError naming the package to install.
std::filesystem::path find_ffmpeg();

class VideoWriter {
 public:
  // Starts ffmpeg writing `target` (planned in `outputs`, which must outlive this) from the
  // `frames` frames of width x height at fps that write() will be given; with `alpha`, the
  // video keeps theirs. Throws FileError
  // or CommandError.
  VideoWriter(const std::filesystem::path& ffmpeg, Outputs& outputs, const std::filesystem::path& target, int width,
              int height, double fps, int frames, bool alpha = false);
  // Unfinished (a failure anywhere): ffmpeg is killed and the temporary removed.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // The next frame, in order (one a thinned GIF leaves out is not sent). Throws
  // CommandError with ffmpeg's own words if it has stopped.
  void write(const Image& frame);
  // End of the frames: waits for ffmpeg and, when it exited 0, puts the video in place.
  void finish();
  const std::filesystem::path& target() const { return target_; }
  int frames() const { return frames_; }  // sent to ffmpeg so far
  int planned() const { return kept_; }   // that it will hold: all, or a thinned GIF's
  double rate() const { return rate_; }   // frames a second it plays at: the scene's, or kGifMaxRate

 private:
  [[noreturn]] void fail(const std::string& what);
  std::string wait_for_ffmpeg();  // empty when ffmpeg exited 0, else how it ended and its last words

  std::filesystem::path target_;
  int given_ = 0, total_ = 0, kept_ = 0;  // frames given to write(), of total; kept of them
  double rate_ = 0;
  int frames_ = 0;
  StagedFile staged_;
  int pipe_ = -1, stderr_ = -1;  // the write end of ffmpeg's stdin; its stderr, in memory
  pid_t pid_ = -1;
};

}  // namespace kaiten::sequence
