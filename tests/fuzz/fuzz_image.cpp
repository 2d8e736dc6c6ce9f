// libFuzzer target: the image reader (format check, pixel limit, PNG's deflate bound,
// decoding by strips through OpenImageIO from memory). Any input must give an image or an
// ImageError, within the pixel limit, whatever it declares.
#include <cstdint>
#include <cstdlib>

#include "renderer/io/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"fuzz.png", "fuzz.exr", "fuzz.tif", "fuzz.jpg", "fuzz.pfm", "fuzz.bmp", "fuzz.tga", "fuzz.hdr"};
  if (size < 1) return 0;
  kaiten::FileBytes file;
  file.path = kNames[data[0] % 8];  // the first byte picks the name (OpenImageIO tries that format first)
  file.bytes.assign(data + 1, data + size);
  const kaiten::ImageLimits limits{1 << 20};  // a million pixels: libFuzzer's memory limit is 2 GB
  try {
    const kaiten::FloatImage img = kaiten::decode_float_image(file, limits);
    if (std::uint64_t(img.width) * std::uint64_t(img.height) > limits.max_pixels ||
        img.data.size() != std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels))
      std::abort();
  } catch (const kaiten::ImageError&) {
  }
  return 0;
}
