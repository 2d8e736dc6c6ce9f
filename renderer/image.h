// kaiten renderer: 8-bit RGBA images and their files.
//
// Rows run top to bottom; a pixel is 4 bytes R, G, B, A. Files are read and written
// through OpenImageIO. Writing is atomic: the image goes to a temporary file beside the
// target, which is renamed over it only when complete, so a crash never leaves a
// truncated PNG.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kaiten {

// A file that cannot be read or written; the message names the file and the reason.
struct ImageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0) {}
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
  }
  friend bool operator==(const Image&, const Image&) = default;
};

struct PngOptions {
  int compression = 6;  // zlib level 0 (fastest) to 9 (smallest)
};

// Run write(temporary) for a temporary path beside `path`, then rename it over `path`; on
// any failure the temporary is removed and `path` is untouched. Throws ImageError.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);

// Write atomically (temporary file, then rename). Throws ImageError.
void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options = {});
// Encode to PNG bytes in memory (for timing the encoder without the disk).
std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options = {});
// The first line of a library's error text (OpenImageIO stacks several lines per failure).
std::string first_line(const std::string& text);

// While alive, the process's stderr goes nowhere: libpng prints its own lines for a
// corrupt file before OpenImageIO reports the error, which kaiten words once itself.
class QuietStderr {
 public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

};

// Read any format OpenImageIO reads, converted to 8-bit RGBA (grey and RGB gain alpha
// 255). Throws ImageError.
Image read_image(const std::filesystem::path& path);

}  // namespace kaiten
