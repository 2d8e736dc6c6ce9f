// PNG through libpng directly (renderer/io/png.h): every colour type and bit depth of
// tests/data/png (written by hand by make.py, so the expected samples are its formulas, not
// another decoder's), errors in one line, and the encoder's options in the bytes it writes.
#include "renderer/io/png.h"

#include <zlib.h>

#include <cstring>

#include "renderer/io/image.h"
#include "test_support.h"

using namespace kaiten;

namespace {

const std::filesystem::path kPng = std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "png";
constexpr int kW = 7, kH = 5;

// make.py's samples.
int sample(int x, int y, int c, int bits) {
  if (bits == 16) return (x * 9371 + y * 5923 + c * 17 + 1) % 65536;
  if (bits == 8) return (x * 37 + y * 59 + c * 91) % 256;
  return (x + y * 3 + c) % (1 << bits);
}
// A sample on [0, 1], as the float decode gives it.
float unit(int v, int bits) { return bits == 16 ? float(v) * (1.0f / 65535.0f) : float(v * (255 / ((1 << bits) - 1))) * (1.0f / 255.0f); }

FloatImage read(const std::string& name) { return read_float_image(kPng / name); }

}  // namespace

TEST_CASE("png: grey, grey and alpha, RGB and RGBA at every depth, as the file holds them", "[png][image]") {
  struct Case {
    const char* name;
    int channels, bits;
    std::vector<std::string> names;
  };
  const Case cases[] = {
      {"grey1.png", 1, 1, {"Y"}},           {"grey2.png", 1, 2, {"Y"}},           {"grey4.png", 1, 4, {"Y"}},
      {"grey8.png", 1, 8, {"Y"}},           {"grey16.png", 1, 16, {"Y"}},         {"grey-alpha8.png", 2, 8, {"Y", "A"}},
      {"grey-alpha16.png", 2, 16, {"Y", "A"}}, {"rgb8.png", 3, 8, {"R", "G", "B"}}, {"rgb16.png", 3, 16, {"R", "G", "B"}},
      {"rgba8.png", 4, 8, {"R", "G", "B", "A"}}, {"rgba16.png", 4, 16, {"R", "G", "B", "A"}},
      {"rgb-interlaced.png", 3, 8, {"R", "G", "B"}}, {"rgba16-interlaced.png", 4, 16, {"R", "G", "B", "A"}},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const FloatImage f = read(c.name);
    REQUIRE(f.width == kW);
    REQUIRE(f.height == kH);
    REQUIRE(f.channels == c.channels);
    CHECK(f.channel_names == c.names);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        for (int ch = 0; ch < c.channels; ++ch) CHECK(f.at(x, y, ch) == unit(sample(x, y, ch, c.bits), c.bits));
    // As 8-bit RGBA: grey spread to R, G and B, alpha 255 where the file has none, 16 bits
    // rounded to the nearest of 255 steps.
    const Image e = read_image(kPng / c.name);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const auto eight = [&](int ch) {
          const int v = sample(x, y, ch, c.bits);
          return c.bits == 16 ? (v * 255 + 32767) / 65535 : v * (255 / ((1 << c.bits) - 1));
        };
        const std::uint8_t* p = e.pixel(x, y);
        const bool colour = c.channels >= 3;
        CHECK(int(p[0]) == eight(0));
        CHECK(int(p[1]) == eight(colour ? 1 : 0));
        CHECK(int(p[2]) == eight(colour ? 2 : 0));
        CHECK(int(p[3]) == (c.channels == 4 ? eight(3) : c.channels == 2 ? eight(1) : 255));
      }
  }
}

TEST_CASE("png: palettes expand to RGB, and tRNS becomes alpha", "[png][image]") {
  const auto palette = [](int i, int c) { return c == 0 ? i * 16 : c == 1 ? 255 - i * 16 : (i * 40) % 256; };
  const FloatImage p = read("palette.png");
  REQUIRE(p.channels == 3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int c = 0; c < 3; ++c) CHECK(p.at(x, y, c) == float(palette((x + y * kW) % 16, c)) * (1.0f / 255.0f));
  const FloatImage p4 = read("palette4.png");  // the same indices in four bits each
  REQUIRE(p4.channels == 3);
  CHECK(p4.data == p.data);
  // An index past the palette (15 of 12 colours) is refused where libpng reads it as black.
  CHECK_THROWS_WITH(read("palette-short.png"),
                    Catch::Contains("palette-short.png: cannot read image: pixel (5, 1) has palette index 12, past its palette of 12 colours"));
  const FloatImage t = read("palette-trns.png");
  REQUIRE(t.channels == 4);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int i = (x + y * kW) % 16;
      CHECK(t.at(x, y, 3) == float(i < 4 ? i * 60 : 255) * (1.0f / 255.0f));
    }
  // A tRNS colour: the one pixel of exactly that value is transparent, the rest opaque.
  for (const char* name : {"grey-trns.png", "rgb-trns.png"}) {
    CAPTURE(name);
    const FloatImage g = read(name);
    const int tx = std::string(name) == "grey-trns.png" ? 2 : 3, ty = std::string(name) == "grey-trns.png" ? 1 : 2;
    REQUIRE(g.channels == (std::string(name) == "grey-trns.png" ? 2 : 4));
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) CHECK(g.at(x, y, g.channels - 1) == ((x == tx && y == ty) ? 0.0f : 1.0f));
  }
}

TEST_CASE("png: a damaged file is one line naming it and what libpng found", "[png][image][errors]") {
  FileBytes good = read_file(kPng / "rgb8.png", "image", 1 << 20);
  {
    FileBytes bad = good;
    bad.bytes[20] ^= 0x40;  // inside IHDR: its CRC no longer matches
    CHECK_THROWS_WITH(decode_image(bad), Catch::Contains("rgb8.png: cannot read image: IHDR: CRC error"));
  }
  {
    FileBytes cut = good;
    cut.bytes.resize(cut.bytes.size() - 20);  // the end of IDAT and IEND gone
    CHECK_THROWS_WITH(decode_image(cut), Catch::Contains("rgb8.png: cannot read image: chunk 'IDAT' at byte 33 declares 121 bytes, but the "
                                                         "file holds 113 after its header (truncated)"));
  }
  {
    // A text chunk declaring 2 GiB in a file of a few bytes: refused before libpng allocates it
    // (it took 2.1 GB and 5 s to say "truncated").
    FileBytes bomb = good;
    bomb.bytes.resize(33);  // the signature and IHDR
    for (int b : {0x7f, 0xff, 0xff, 0xf0, int('t'), int('E'), int('X'), int('t'), int('a'), int('b'), int('c'), int('d'), int('e'), int('f'), int('g')}) bomb.bytes.push_back(std::uint8_t(b));
    CHECK_THROWS_WITH(decode_image(bomb), Catch::Contains("chunk 'tEXt' at byte 33 declares 2147483632 bytes, but the file holds 3"));
  }
  {
    // The last chunk's header cut short.
    FileBytes cut = good;
    cut.bytes.resize(cut.bytes.size() - 6);
    CHECK_THROWS_WITH(decode_image(cut), Catch::Contains("the file ends inside a chunk's header at byte"));
  }
  {
    ImageLimits small;
    small.max_pixels = 34;  // one fewer than 7 x 5
    CHECK_THROWS_WITH(decode_image(good, small), Catch::Contains("declares 7x5 = 35 pixels, more than the limit of 34"));
  }
  CHECK(is_png(good.bytes));
  CHECK_FALSE(is_png({0x89, 'P', 'N', 'G'}));
}

namespace {
// The image data of a PNG, inflated: every row's filter byte, then its samples.
std::vector<std::uint8_t> inflated(const std::vector<std::uint8_t>& png, int& color_type) {
  std::vector<std::uint8_t> idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t n = std::uint32_t(png[at]) << 24 | std::uint32_t(png[at + 1]) << 16 | std::uint32_t(png[at + 2]) << 8 | png[at + 3];
    const std::string kind(png.begin() + std::ptrdiff_t(at + 4), png.begin() + std::ptrdiff_t(at + 8));
    if (kind == "IHDR") color_type = png[at + 8 + 9];
    if (kind == "IDAT") idat.insert(idat.end(), png.begin() + std::ptrdiff_t(at + 8), png.begin() + std::ptrdiff_t(at + 8 + n));
    at += 12 + n;
  }
  std::vector<std::uint8_t> out(1 << 20);
  uLongf size = out.size();
  REQUIRE(uncompress(out.data(), &size, idat.data(), idat.size()) == Z_OK);
  out.resize(size);
  return out;
}
}  // namespace

TEST_CASE("png: the encoder writes RGB for an opaque image, RGBA otherwise, with the filter asked for", "[png][image]") {
  Image img(40, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 40; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = std::uint8_t(x * 6), p[1] = std::uint8_t(y * 28), p[2] = std::uint8_t(x ^ y), p[3] = 255;
    }
  int type = -1;
  const auto rgb = inflated(encode_png(img, {.compression = 6, .filter = 0x10}), type);  // PNG_FILTER_SUB alone
  CHECK(type == 2);
  REQUIRE(rgb.size() == 9 * (1 + 40 * 3));
  for (int y = 0; y < 9; ++y) CHECK(int(rgb[std::size_t(y) * (1 + 40 * 3)]) == 1);  // every row filtered "Sub"
  img.pixel(3, 4)[3] = 128;
  const auto rgba = inflated(encode_png(img, {.compression = 6, .filter = 0x08}), type);  // PNG_FILTER_NONE alone
  CHECK(type == 6);
  REQUIRE(rgba.size() == 9 * (1 + 40 * 4));
  for (int y = 0; y < 9; ++y) CHECK(int(rgba[std::size_t(y) * (1 + 40 * 4)]) == 0);
  // And back: the same pixels.
  FileBytes f;
  f.path = "memory.png", f.bytes = encode_png(img);
  CHECK(decode_image(f) == img);
  CHECK_THROWS_WITH(encode_png(img, {.compression = 10}), Catch::Contains("compression level 10 is not in 0..9"));
}
