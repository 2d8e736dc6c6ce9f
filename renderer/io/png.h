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

#include <cstdint>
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

// Throws ImageError naming the file.
PngPixels decode_png(const FileBytes& file, const ImageLimits& limits);

// 8-bit samples as PNG bytes at the options' zlib level and libpng filter set: `channels`
// 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA) a pixel, rows top to bottom; with
// `drop_fourth`, 4-sample pixels are written as RGB (each alpha byte left out). Throws
// ImageError.
std::vector<std::uint8_t> encode_png_samples(const std::uint8_t* samples, int width, int height, int channels, bool drop_fourth,
                                             const PngOptions& options);

}  // namespace kaiten
