// kaiten renderer: images and their files.
//
// Image: 8 bits per channel RGBA, rows top to bottom, a pixel is 4 bytes R, G, B, A
// (straight alpha). FloatImage: any channel count as floats, for comparison.
//
// Reading goes through the one reader (files.h): the file is read whole once, checked, and
// decoded from memory by OpenImageIO, so the bytes decoded are the bytes read (an updated
// golden is exactly the render that decoded). Before any pixel memory is allocated, the
// declared size is checked against a pixel limit (ImageLimits, `--max-pixels` on the
// command line) and, for PNG, against the file's size: deflate compresses at most 1032:1,
// so a 68-byte PNG declaring 16384 x 16384 pixels is refused at once. Rows are decoded in
// strips of about 4 MiB, so a truncated file costs little more than what it holds.
//
// Writing goes through the one writer (files.h): images are encoded in memory and written
// through a temporary renamed over the target. Files kaiten writes as PNG must be named
// .png: a name that asks for another format is refused rather than filled with PNG bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "color.h"
#include "files.h"

namespace kaiten {

// An image file that cannot be read or written; the message names the file and the reason.
struct ImageError : FileError {
  using FileError::FileError;
};
// An image that could not be decoded because memory ran out: nothing wrong with the file.
struct ImageMemoryError : ImageError {
  using ImageError::ImageError;
};
// An image kaiten-oiio did not decode because of the program, not the file: it was killed or
// stopped by another's signal, or answered nothing in time. A golden so unread is not
// rewritten by an update: nothing says it is damaged.
struct ImageProgramError : ImageError {
  using ImageError::ImageError;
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

// A rectangle of pixel coordinates (x right, y down), as OpenEXR's windows and OpenImageIO's
// ImageSpec give them: its corner and its size.
struct ImageWindow {
  std::int64_t x = 0, y = 0, width = 0, height = 0;
  friend bool operator==(const ImageWindow&, const ImageWindow&) = default;
};
// oiiotool's geometry: "8x8+20+10", "8x8-4+0".
std::string to_string(const ImageWindow& w);

// Pixels as floats on [0, 1] for 8-bit sources (any range for float files), channels
// interleaved, rows top to bottom.
//
// The pixels are the data window: width x height from (x, y). The display window ("full" in
// OpenImageIO) is the area the image means to show; OpenEXR keeps both, and either may hold
// the other, overlap it or lie apart from it. Formats without windows (PNG, and any image
// kaiten makes) have the data window at 0,0 and the display window equal to it.
struct FloatImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;
  std::vector<std::string> channel_names;
  int x = 0, y = 0;                    // the data window's corner
  std::optional<ImageWindow> display;  // none: the data window
  ImageWindow data_window() const { return {x, y, width, height}; }
  ImageWindow display_window() const { return display ? *display : data_window(); }
  float at(int px, int py, int c) const {  // (px, py) from the data window's corner
    return data[(std::size_t(py) * std::size_t(width) + std::size_t(px)) * std::size_t(channels) + std::size_t(c)];
  }
};

struct ImageLimits {
  // 8192 x 8192: four times a 4K frame, and 1 GiB as four float channels.
  static constexpr std::uint64_t kDefaultMaxPixels = std::uint64_t(1) << 26;
  std::uint64_t max_pixels = kDefaultMaxPixels;
  // No image format needs more than 64 bytes a pixel (16 float channels) plus its headers.
  std::uint64_t max_file_bytes() const { return max_pixels * 64 + (std::uint64_t(1) << 20); }
};

// Decode a file's bytes (PNG, OpenEXR, TIFF, JPEG, PNM/PFM, BMP, Targa, HDR, WebP, DPX).
// Throws ImageError naming the file: empty, not an image, another format, too many
// pixels, a PNG declaring more than it can hold, truncated or corrupt.
FloatImage decode_float_image(const FileBytes& file, const ImageLimits& limits = {});
// As 8-bit RGBA: grey and RGB gain alpha 255.
Image decode_image(const FileBytes& file, const ImageLimits& limits = {});
// read_file() and decode. Throws FileError (the path is not a readable file) or ImageError.
FloatImage read_float_image(const std::filesystem::path& path, const ImageLimits& limits = {});
Image read_image(const std::filesystem::path& path, const ImageLimits& limits = {});
FloatImage to_float_image(const Image& rgba8);

struct PngOptions {
  int compression = 6;  // zlib level 0 (fastest) to 9 (smallest)
  int filter = 0;       // libpng's filter set (PNG_FILTER_SUB = 0x10, ...); 0 = libpng's adaptive choice
  bool opaque_as_rgb = true;  // an image whose alpha is 255 everywhere is written without it
  // The pixels a metre it is to be printed at, in a pHYs chunk (0: none, the size unsaid):
  // 11,811 for 300 dpi.
  std::uint32_t pixels_per_metre = 0;
};
// A print width as it is written, "80mm", "8cm" or "3.15in", in millimetres: none unless it
// is a positive number with one of those units. kMaxPrintMm is the widest kaiten takes.
std::optional<double> length_mm(std::string_view text);
constexpr double kMaxPrintMm = 1000;

// A smaller copy (thumbnails of a contact sheet): each pixel the average, in linear
// light, of the source pixels its area covers.
Image downscale(const Image& image, int width, int height, Encoding encoding);

// Encode to PNG bytes in memory. Throws ImageError for an empty or inconsistent image.
std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options = {});
// Encode in the format the name's extension asks for (8-bit for PNG, JPEG and the like,
// float where the format holds it). Throws ImageError for a name with no image format.
std::vector<std::uint8_t> encode_image(const FloatImage& image, const std::filesystem::path& name);
// Throws ImageError unless the name ends in .png (any case).
void require_png_name(const std::filesystem::path& path);
// Throws ImageError unless the name's extension is a format encode_image() writes.
void require_image_name(const std::filesystem::path& path);
// Encode and write through the one writer (with a command's Outputs, or a fresh one).
void write_png(Outputs& outputs, const std::filesystem::path& path, const Image& image, const PngOptions& options = {});
void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options = {});

// The first line of a library's error text (OpenImageIO stacks several lines per failure).
std::string first_line(const std::string& text);

}  // namespace kaiten
