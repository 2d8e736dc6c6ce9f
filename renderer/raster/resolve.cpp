// kaiten rasterizer, the resolve stage: a tile's samples box-filtered into the image.
#include "detail/pipeline.h"
#include <bit>
#include <cstring>

namespace kaiten {

using namespace pipeline;

static_assert(std::endian::native == std::endian::little, "pixels are packed as little-endian RGBA words");


// Box-filter the samples of each pixel. Raw values average as stored; sRGB ones are
// decoded, averaged in linear light and encoded again. With a transparent background
// the colour averages the covered samples only (straight alpha) and alpha counts them.
[[gnu::noinline]] void Renderer::Impl::resolve(const std::uint32_t* color, int tx0, int ty0, int tx1, int ty1, Image& out) const {
  const int ns = int(samples.size());
  for (int y = ty0; y <= ty1; ++y) {
    std::uint8_t* dst = out.pixel(tx0, y);
    for (int x = tx0; x <= tx1; ++x, dst += 4) {
      const std::uint32_t* px = color + (std::size_t(y - ty0) * kTile + std::size_t(x - tx0)) * std::size_t(ns);
      if (ns == 1) {  // one sample: the row is already the answer
        std::memcpy(dst, px, std::size_t(tx1 - tx0 + 1) * 4);
        break;
      }
      unsigned alpha = 0, n = 0;
      for (int sidx = 0; sidx < ns; ++sidx) alpha += px[sidx] >> 24, n += (px[sidx] >> 24) != 0;
      dst[3] = std::uint8_t((alpha + unsigned(ns) / 2) / unsigned(ns));
      const auto counts = [&](int sidx) { return !settings.transparent || (px[sidx] >> 24) != 0; };
      if (n == 0) {  // transparent and uncovered
        std::memcpy(dst, px, 4);
        continue;
      }
      if (settings.encoding == Encoding::Raw) {
        for (int ch = 0; ch < 3; ++ch) {
          unsigned sum = 0, k = 0;
          for (int sidx = 0; sidx < ns; ++sidx)
            if (counts(sidx)) sum += (px[sidx] >> (8 * ch)) & 0xff, ++k;
          dst[ch] = std::uint8_t((sum + k / 2) / k);
        }
      } else {
        for (int ch = 0; ch < 3; ++ch) {
          float sum = 0;
          int k = 0;
          for (int sidx = 0; sidx < ns; ++sidx)
            if (counts(sidx)) sum += decode_channel(std::uint8_t(px[sidx] >> (8 * ch)), Encoding::Srgb), ++k;
          dst[ch] = encode_channel(sum / float(k), Encoding::Srgb);
        }
      }
    }
  }
}

}  // namespace kaiten
