// kaiten io: PNG through libpng directly (image.cpp's codec for PNG; issue 20): no image
// library is loaded to read or write the one format kaiten renders to.
//
// Reading decodes the bytes the one reader read (files.h), never a file by name. Before any
// pixel memory is allocated the header's size is checked against the pixel limit and
// against the file's size (deflate expands at most 1032:1); rows are decoded in strips as
// they arrive, so a truncated file costs little more than what it holds. Palette, grey
// below 8 bits and tRNS transparency are expanded; 16-bit samples stay 16-bit. Grey is one
// channel "Y" (with alpha "Y", "A"), colour "R", "G", "B" (and "A"): what OpenImageIO gave.
// Any error of libpng's (a bad CRC, a truncated stream, a chunk out of order) is one line:
// "NAME: cannot read image: WHAT".
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "files.h"

namespace kaiten {

struct ImageLimits;
struct PngOptions;

struct PngPixels {
  int width = 0, height = 0, channels = 0;
  int bits = 8;                        // 8: data8, 16: data16 (native byte order)
  std::vector<std::string> channel_names;
  std::vector<std::uint8_t> data8;
  std::vector<std::uint16_t> data16;
};

bool is_png(const std::vector<std::uint8_t>& bytes);

// Where decode_png can put the rows as they are decoded: each strip of `count` rows from row
// `y`, its samples as PngPixels would hold them (8-bit, or 16-bit in the machine's order);
// `shape` has the image's size, channels and depth, and no samples. A caller that converts
// the samples as they come (to floats, for comparison) so never holds the whole image twice.
// Palette and interlaced images are decoded whole first and given as one strip.
using PngStrips = std::function<void(const PngPixels& shape, std::size_t y, std::size_t count, const void* samples)>;

// Throws ImageError naming the file. With `strips`, the rows go to it, and the answer's data8
// and data16 are empty.
PngPixels decode_png(const FileBytes& file, const ImageLimits& limits, const PngStrips& strips = {});

// 8-bit samples as PNG bytes at the options' zlib level and libpng filter set: `channels`
// 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA) a pixel, rows top to bottom; with
// `drop_fourth`, 4-sample pixels are written as RGB (each alpha byte left out). Throws
// ImageError.
std::vector<std::uint8_t> encode_png_samples(const std::uint8_t* samples, int width, int height, int channels, bool drop_fourth,
                                             const PngOptions& options);

}  // namespace kaiten
