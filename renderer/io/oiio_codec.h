// kaiten io: the formats other than PNG (OpenEXR, TIFF, JPEG, PNM/PFM, BMP, Targa, HDR,
// WebP, DPX) through OpenImageIO. These functions run only in kaiten-oiio, a program of
// their own (oiio_program.cpp) that image.cpp starts the first time such a file is read or
// written, and asks through a socket (oiio_process.h). So a command that meets only PNG never
// loads OpenImageIO and the 264 libraries it needs (0.4 s), and a crash, an abort or an
// endless loop of OpenImageIO or a format library on a damaged file ends that program, not
// the command: the command says so of the file, and starts the program again for the next.
//
// Each call returns "" or the problem, worded to follow "NAME: ", and throws nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kaiten::oiio_codec {

struct Decoded {
  int width = 0, height = 0, channels = 0;
  int x = 0, y = 0;                                             // the data window's corner
  int full_x = 0, full_y = 0, full_width = 0, full_height = 0;  // the display window
  std::vector<std::string> names;
  std::vector<float> floats;        // when asked for floats
  std::vector<std::uint8_t> bytes;  // when asked for 8-bit samples
};

// The bytes a file held, decoded as `format` (image.cpp's sniffed name: "openexr", "tiff",
// ...); `extension` keeps the file's (OpenImageIO wants one), `max_pixels` the limit. The
// pixels are read into memory filled with `fill` first, so samples a decoder leaves unwritten
// (libtiff stops at a strip it cannot inflate, saying nothing) hold `fill`, not zeros: two
// decodes with two fills then differ there.
std::string decode(const std::vector<std::uint8_t>& bytes, const std::string& extension, const std::string& format, std::uint64_t max_pixels,
                   bool eight_bit, Decoded& out, std::uint8_t fill = 0);
// A writer for the extension (".exr", ".tif", ...): "" and its format's name, or the problem.
std::string writer(const std::string& extension, std::string& format);
// Float samples, interleaved, encoded in the extension's format (8-bit where it holds no floats).
std::string encode(const std::vector<float>& data, int width, int height, int channels, const std::string& extension,
                   std::vector<std::uint8_t>& out);

// The problem a call returns when memory ran out: the caller says it with the bound it met.
constexpr const char* kOutOfMemory = "out of memory";

}  // namespace kaiten::oiio_codec
