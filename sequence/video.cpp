#include "video.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "renderer/io/errors.h"

namespace kaiten::sequence {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A descriptor numbered 4 or above, close-on-exec: the child's dup2 onto 0 to 3 then never
// overwrites another of its descriptors (a kaiten started with stdin closed gets 0 from pipe2).
int above_child_fds(int fd, const std::string& what) {
  if (fd < 0) throw CommandError(1, "--video: cannot make " + what + " for ffmpeg: " + std::strerror(errno));
  if (fd >= 4) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 4);
  ::close(fd);
  return above_child_fds(moved, what);
}

// The last lines ffmpeg wrote to its stderr, on one line.
std::string last_words(int fd) {
  const off_t size = ::lseek(fd, 0, SEEK_END);
  std::string text(std::size_t(std::clamp<off_t>(size, 0, 4096)), '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), size - off_t(text.size()));
  text.resize(std::size_t(std::max<ssize_t>(n, 0)));
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find_first_of("\r\n", start), text.size());
    if (end > start) lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (lines.empty()) return "it printed nothing";
  std::string out;
  for (std::size_t i = lines.size() > 3 ? lines.size() - 3 : 0; i < lines.size(); ++i) out += (out.empty() ? "" : "; ") + lines[i];
  return out;
}

}  // namespace

VideoFormat video_format(const fs::path& name, bool alpha) {
  const std::string ext = lower(name.extension().string());
  const auto without_alpha = [&](const char* format) {
    if (alpha)
      throw InputError("--video " + name.string() + ": " + format + " holds no alpha, and the scene's background is transparent: write .webm (VP9 with alpha), .mov (ProRes 4444) or .apng");
  };
  if (ext == ".mp4") return without_alpha("H.264 in MP4"), VideoFormat::Mp4;
  if (ext == ".webm") return VideoFormat::Webm;
  if (ext == ".mov") return VideoFormat::Mov;
  if (ext == ".apng") return VideoFormat::Apng;
  if (ext == ".gif") return without_alpha("a GIF (one colour of its palette clear, no partial cover)"), VideoFormat::Gif;
  throw InputError("--video " + name.string() + ": kaiten writes .mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .apng (animated PNG) or .gif; the name's extension chooses");
}

fs::path find_ffmpeg() {
  // Searched here, not by posix_spawnp, so the missing program is named before any
  // rendering, and the ffmpeg found is the one run.
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/bin:/bin";  // execvp's default without PATH
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    if (end > start) {  // an empty entry would mean the current folder: not searched
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "ffmpeg";
      struct stat st {};
      if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  throw CommandError(1, "--video needs ffmpeg, which is not on PATH: install the Debian package ffmpeg (apt-get install ffmpeg)");
}

VideoWriter::VideoWriter(const fs::path& ffmpeg, Outputs& outputs, const fs::path& target, int width, int height, double fps,
                         int frames, bool alpha)
    : target_(target), total_(frames), kept_(frames), rate_(fps), staged_(outputs.stage(target)) {
  if (video_format(target) == VideoFormat::Gif && fps > kGifMaxRate) {  // thinned evenly: as long, at a rate it plays
    rate_ = kGifMaxRate;
    kept_ = std::max(1, int(std::lround(double(frames) * kGifMaxRate / fps)));
  }
  char rate[32];
  *std::to_chars(rate, rate + sizeof rate - 1, rate_).ptr = '\0';  // shortest exact: "30", "29.97"
  std::vector<std::string> args = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", rate, "-i", "pipe:0"};
  // Rec. 709 for both videos, converted and tagged, so players do not guess BT.601.
  const std::string to_yuv = std::string("scale=out_color_matrix=bt709:out_range=tv,format=") + (alpha ? "yuva420p" : "yuv420p");
  const std::vector<std::string> bt709 = {"-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "bt709"};
  switch (video_format(target)) {
    case VideoFormat::Mp4: {
      std::string pad;  // libx264 refuses odd sides in 4:2:0: one more column or row, copied from the edge
      if (width % 2 || height % 2)
        pad = "pad=" + std::to_string(width + width % 2) + ":" + std::to_string(height + height % 2) + ",fillborders=" +
              (width % 2 ? "right=1:" : "") + (height % 2 ? "bottom=1:" : "") + "mode=smear,";
      // CRF 18: visually lossless for these flat-shaded figures; +faststart: the index first,
      // so a browser plays the file while it loads.
      args.insert(args.end(), {"-vf", pad + to_yuv, "-c:v", "libx264", "-crf", "18"});
      args.insert(args.end(), bt709.begin(), bt709.end());
      args.insert(args.end(), {"-movflags", "+faststart", "-f", "mp4"});
      break;
    }
    case VideoFormat::Webm:
      // Constant quality (-b:v 0 makes -crf the only target); row-mt: VP9 on every core.
      args.insert(args.end(), {"-vf", to_yuv, "-c:v", "libvpx-vp9", "-crf", "30", "-b:v", "0", "-row-mt", "1"});
      args.insert(args.end(), bt709.begin(), bt709.end());
      args.insert(args.end(), {"-f", "webm"});
      break;
    case VideoFormat::Mov:
      // ProRes 4444 (profile 4): 10-bit 4:4:4 and, for a transparent scene, 16-bit alpha;
      // the vendor tag Final Cut and Premiere look for.
      args.insert(args.end(), {"-vf", std::string("scale=out_color_matrix=bt709:out_range=tv,format=") + (alpha ? "yuva444p10le" : "yuv444p10le"),
                               "-c:v", "prores_ks", "-profile:v", "4444", "-vendor", "apl0"});
      if (alpha) args.insert(args.end(), {"-alpha_bits", "16"});
      args.insert(args.end(), bt709.begin(), bt709.end());
      args.insert(args.end(), {"-f", "mov"});
      break;
    case VideoFormat::Apng:  // the frames as they are, RGBA (RGB for an opaque scene), looping
      args.insert(args.end(), {"-c:v", "apng", "-pix_fmt", alpha ? "rgba" : "rgb24", "-plays", "0", "-f", "apng"});
      break;
    case VideoFormat::Gif:
      // One palette from every frame (no colour shifts from frame to frame); only the
      // rectangle that changed is re-dithered, so still parts do not shimmer.
      args.insert(args.end(), {"-filter_complex", "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=diff_mode=rectangle",
                               "-f", "gif"});
      break;
  }
  // The temporary as fd 3, by its /proc name: ffmpeg writes that very file (mp4's
  // +faststart reopens it by the same name), and never creates one by name.
  args.push_back("file:/proc/self/fd/3");

  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) throw CommandError(1, std::string("--video: cannot make a pipe for ffmpeg: ") + std::strerror(errno));
  const int from_kaiten = above_child_fds(ends[0], "a pipe");
  pipe_ = above_child_fds(ends[1], "a pipe");
  stderr_ = above_child_fds(::memfd_create("ffmpeg stderr", MFD_CLOEXEC), "a file for its messages");
  const int out = above_child_fds(::fcntl(staged_.fd(), F_DUPFD_CLOEXEC, 4), "a descriptor");

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, from_kaiten, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, stderr_, 2);
  posix_spawn_file_actions_adddup2(&actions, out, 3);
  posix_spawn_file_actions_addclosefrom_np(&actions, 4);  // nothing else of kaiten's, close-on-exec or not
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);  // not the mask of whichever thread spawns it
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int spawned = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(from_kaiten);
  ::close(out);
  if (spawned != 0) {
    pid_ = -1;
    throw CommandError(1, "--video: cannot run " + ffmpeg.string() + ": " + std::strerror(spawned));
  }
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);  // unfinished: what it would still write is thrown away
    wait_for_ffmpeg();
  }
  if (pipe_ >= 0) ::close(pipe_);
  if (stderr_ >= 0) ::close(stderr_);
}  // then staged_ removes the temporary

void VideoWriter::write(const Image& frame) {
  // Thinned: the k-th frame kept is the given one nearest k (total - 1) / (kept - 1), so
  // the first and the last are among them and the rest evenly between.
  const int index = given_++;
  if (kept_ < total_) {
    const std::int64_t k = std::int64_t(frames_), span = std::max(1, kept_ - 1);
    const std::int64_t wanted = kept_ == 1 ? 0 : (2 * k * (total_ - 1) + span) / (2 * span);
    if (frames_ >= kept_ || index != wanted) return;
  }
  // SIGPIPE is blocked in this thread while it writes, and one raised by the write is taken
  // off before it is unblocked: ffmpeg gone is an error with its words, not kaiten ended by
  // files.cpp's handler without a message.
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  ::pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  const std::uint8_t* p = frame.rgba.data();
  std::size_t left = frame.rgba.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    p += n, left -= std::size_t(n);
  }
  if (error == EPIPE) {
    const timespec now{};
    while (::sigtimedwait(&pipe_signal, nullptr, &now) < 0 && errno == EINTR) {
    }
  }
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (error == EPIPE) fail("ffmpeg stopped reading after " + std::to_string(frames_) + " frames");
  if (error) fail(std::string("cannot send frames to ffmpeg: ") + std::strerror(error));
  ++frames_;
}

void VideoWriter::finish() {
  if (const std::string how = wait_for_ffmpeg(); !how.empty())
    throw CommandError(1, target_.string() + ": " + how + "; no video was written");
  staged_.commit();
}

void VideoWriter::fail(const std::string& what) {
  const std::string how = wait_for_ffmpeg();
  throw CommandError(1, target_.string() + ": " + what + (how.empty() ? "" : ": " + how) + "; no video was written");
}

std::string VideoWriter::wait_for_ffmpeg() {
  if (pipe_ >= 0) ::close(pipe_), pipe_ = -1;  // end of file: ffmpeg finishes the video
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  const std::string how = WIFSIGNALED(status) ? "ffmpeg was ended by signal " + std::to_string(WTERMSIG(status)) + " (" +
                                                    ::strsignal(WTERMSIG(status)) + ")"
                                              : "ffmpeg exited with status " + std::to_string(WEXITSTATUS(status));
  return how + ": " + last_words(stderr_);
}

}  // namespace kaiten::sequence
