#include "png.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "image.h"

namespace kaiten {

namespace {

// libpng reports errors by longjmp. Each function below that calls into libpng sets its own
// jump point and holds no object with a destructor, so the jump skips nothing; it returns
// false and the error's text is in Errors.
struct Errors {
  char text[240] = "";
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<Errors*>(png_get_error_ptr(png));
  std::snprintf(e->text, sizeof e->text, "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // a bad ancillary chunk is skipped, as libpng decides

struct Source {
  const std::uint8_t* data;
  std::size_t size, at;
};
void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<Source*>(png_get_io_ptr(png));
  if (n > s->size - s->at) png_error(png, "the file ends before the image does (truncated)");
  std::memcpy(out, s->data + s->at, n);
  s->at += n;
}

struct Header {
  png_uint_32 width = 0, height = 0;
  int bits = 0, color = 0, interlace = 0, channels = 0, passes = 1;
};

bool read_header(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_get_IHDR(png, info, &h.width, &h.height, &h.bits, &h.color, &h.interlace, nullptr, nullptr);
  return true;
}

// Palette and grey below 8 bits to 8 bits, tRNS to alpha, 16 bits in the machine's order;
// then the channels and depth the rows will have.
bool set_transforms(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  // A palette's indices are read as they are, a byte each, and looked up by expand_palette:
  // libpng reads an index past the palette as black, without a word.
  if (h.color == PNG_COLOR_TYPE_PALETTE) png_set_packing(png);
  if (h.color == PNG_COLOR_TYPE_GRAY && h.bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (h.color != PNG_COLOR_TYPE_PALETTE && png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (h.bits == 16) {
    const std::uint16_t probe = 1;
    std::uint8_t first = 0;
    std::memcpy(&first, &probe, 1);
    if (first == 1) png_set_swap(png);  // PNG is big-endian; this machine is not
  }
  h.passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  h.channels = png_get_channels(png, info);
  h.bits = png_get_bit_depth(png, info);
  return true;
}

// A palette image's indices (one byte a pixel in p.data8) as RGB, or RGBA with its tRNS; an
// index past the palette is an error.
void expand_palette(png_structp png, png_infop info, const std::string& name, PngPixels& p) {
  png_colorp palette = nullptr;
  int colours = 0;
  png_get_PLTE(png, info, &palette, &colours);
  png_bytep alpha = nullptr;
  int alphas = 0;
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_get_tRNS(png, info, &alpha, &alphas, nullptr);
  const int channels = alphas > 0 ? 4 : 3;
  std::vector<std::uint8_t> out(p.data8.size() * std::size_t(channels));
  for (std::size_t i = 0; i < p.data8.size(); ++i) {
    const int index = p.data8[i];
    if (index >= colours)
      throw ImageError(name + ": cannot read image: pixel (" + std::to_string(i % std::size_t(p.width)) + ", " +
                       std::to_string(i / std::size_t(p.width)) + ") has palette index " + std::to_string(index) + ", past its palette of " +
                       std::to_string(colours) + " colour" + (colours == 1 ? "" : "s") + " (damaged, or written wrongly)");
    std::uint8_t* d = out.data() + i * std::size_t(channels);
    d[0] = palette[index].red, d[1] = palette[index].green, d[2] = palette[index].blue;
    if (channels == 4) d[3] = index < alphas ? alpha[index] : 255;
  }
  p.data8 = std::move(out), p.channels = channels, p.bits = 8;
  p.channel_names = channels == 4 ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"R", "G", "B"};
}

bool read_rows(png_structp png, png_bytepp rows, png_uint_32 count) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_rows(png, rows, nullptr, count);
  return true;
}

bool read_image(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  return true;
}

bool read_end(png_structp png) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_end(png, nullptr);
  return true;
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

std::string mebibytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

constexpr std::uint64_t kDeflateRatio = 1032;  // deflate (RFC 1951) expands at most 1032:1

// The image's size, channels and depth, without its samples.
PngPixels shape_of(const PngPixels& p) {
  PngPixels shape;
  shape.width = p.width, shape.height = p.height, shape.channels = p.channels, shape.bits = p.bits, shape.channel_names = p.channel_names;
  return shape;
}

// --- writing ---

struct Sink {
  std::vector<std::uint8_t>* bytes;
};
void write_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<Sink*>(png_get_io_ptr(png));
  try {
    s->bytes->insert(s->bytes->end(), data, data + n);
  } catch (const std::bad_alloc&) {
    png_error(png, "not enough memory for the encoded image");
  }
}
void flush_bytes(png_structp) {}

bool write_all(png_structp png, png_infop info, int width, int height, int channels, bool drop_fourth, const PngOptions& o, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  static const int kType[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, drop_fourth ? PNG_COLOR_TYPE_RGB : kType[channels], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_set_compression_level(png, o.compression);
  if (o.filter) png_set_filter(png, PNG_FILTER_TYPE_BASE, o.filter);
  if (o.pixels_per_metre) png_set_pHYs(png, info, o.pixels_per_metre, o.pixels_per_metre, PNG_RESOLUTION_METER);
  png_write_info(png, info);
  if (drop_fourth) png_set_filler(png, 0, PNG_FILLER_AFTER);  // the rows hold RGBA: the 4th byte is left out
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

}  // namespace

bool is_png(const std::vector<std::uint8_t>& bytes) { return bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0; }

// Every chunk's declared length against the bytes the file holds, before libpng reads any:
// libpng allocates what a text chunk declares before it finds the file too short (a 141-byte
// file whose tEXt declares 2 GiB took 2.1 GB and 5 s to say "truncated").
void check_chunks(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  for (std::size_t at = 8; at < bytes.size();) {
    if (bytes.size() - at < 12) throw ImageError(name + ": cannot read image: the file ends inside a chunk's header at byte " + std::to_string(at) + " (truncated)");
    const std::uint32_t length = std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 | std::uint32_t(bytes[at + 2]) << 8 | bytes[at + 3];
    std::string type(reinterpret_cast<const char*>(bytes.data() + at + 4), 4);
    for (char& c : type)
      if (c < 0x20 || c > 0x7e) c = '?';
    if (length > 0x7fffffffu)
      throw ImageError(name + ": cannot read image: chunk '" + type + "' at byte " + std::to_string(at) + " declares " + std::to_string(length) +
                       " bytes, more than PNG allows");
    if (length > bytes.size() - at - 12)
      throw ImageError(name + ": cannot read image: chunk '" + type + "' at byte " + std::to_string(at) + " declares " + std::to_string(length) +
                       " bytes, but the file holds " + std::to_string(bytes.size() - at - 12) + " after its header (truncated)");
    if (type == "IEND") return;
    at += 12 + std::size_t(length);
  }
}

PngPixels decode_png(const FileBytes& file, const ImageLimits& limits, const PngStrips& strips) {
  const std::string name = file.path.string();
  if (is_png(file.bytes)) check_chunks(file.bytes, name);
  Errors errors;
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &errors, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) throw ImageError(name + ": cannot read image: libpng could not start (out of memory)");
  const auto fail = [&] { throw ImageError(name + ": cannot read image: " + errors.text); };
  Source source{file.bytes.data(), file.bytes.size(), 0};
  png_set_read_fn(s.png, &source, read_bytes);
  Header h;
  if (!read_header(s.png, s.info, h)) fail();
  const std::uint64_t pixels = std::uint64_t(h.width) * h.height;
  const std::string dims = std::to_string(h.width) + "x" + std::to_string(h.height);
  if (pixels > limits.max_pixels)
    throw ImageError(name + ": declares " + dims + " = " + std::to_string(pixels) + " pixels, more than the limit of " +
                     std::to_string(limits.max_pixels) + " (raise it with --max-pixels)");
  // The smallest stream these rows can be: one sample a pixel at the file's bit depth, and a
  // filter byte a row.
  const std::uint64_t least = std::uint64_t(h.height) * (1 + (std::uint64_t(h.width) * std::uint64_t(h.bits) + 7) / 8);
  if (least > kDeflateRatio * file.bytes.size())
    throw ImageError(name + ": declares " + dims + " pixels (at least " + mebibytes(least) + " of data) but holds " +
                     std::to_string(file.bytes.size()) + " bytes, more than deflate can compress (1032:1): truncated or a decompression bomb");
  if (!set_transforms(s.png, s.info, h)) fail();

  PngPixels p;
  p.width = int(h.width), p.height = int(h.height), p.channels = h.channels, p.bits = h.bits;
  static const std::vector<std::string> kNames[5] = {{}, {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  p.channel_names = kNames[std::clamp(h.channels, 0, 4)];
  const std::size_t samples_per_row = std::size_t(h.width) * std::size_t(h.channels);
  const std::size_t row_bytes = samples_per_row * (h.bits == 16 ? 2 : 1);
  const auto row_at = [&](std::size_t y) -> png_bytep {
    return h.bits == 16 ? reinterpret_cast<png_bytep>(p.data16.data() + y * samples_per_row) : p.data8.data() + y * samples_per_row;
  };
  const auto grow_to = [&](std::size_t rows) {
    if (h.bits == 16) p.data16.resize(rows * samples_per_row);
    else p.data8.resize(rows * samples_per_row);
  };
  std::vector<png_bytep> rows;
  const bool whole = h.passes > 1 || h.color == PNG_COLOR_TYPE_PALETTE;
  if (h.passes > 1) {  // interlaced: every pass touches every row, so the image is read whole
    grow_to(h.height);
    for (std::size_t y = 0; y < h.height; ++y) rows.push_back(row_at(y));
    if (!read_image(s.png, rows.data())) fail();
  } else {
    // In strips of about 4 MiB, so memory grows only with what the file really holds: given
    // to `strips` one by one in a buffer of one strip, or kept.
    const std::size_t strip = std::clamp<std::size_t>((std::size_t(4) << 20) / std::max<std::size_t>(row_bytes, 1), 1, 64);
    const bool stream = strips && !whole;
    if (stream) grow_to(std::min<std::size_t>(strip, h.height));
    for (std::size_t y = 0; y < h.height; y += strip) {
      const std::size_t count = std::min<std::size_t>(strip, h.height - y), first = stream ? 0 : y;
      if (!stream) grow_to(y + count);
      rows.clear();
      for (std::size_t k = 0; k < count; ++k) rows.push_back(row_at(first + k));
      if (!read_rows(s.png, rows.data(), png_uint_32(count))) fail();
      if (stream) strips(shape_of(p), y, count, row_at(0));
    }
    if (stream) p.data8 = {}, p.data16 = {};
  }
  if (!read_end(s.png)) fail();
  if (h.color == PNG_COLOR_TYPE_PALETTE) expand_palette(s.png, s.info, name, p);
  if (strips && whole) {
    strips(shape_of(p), 0, h.height, p.bits == 16 ? static_cast<const void*>(p.data16.data()) : p.data8.data());
    p.data8 = {}, p.data16 = {};
  }
  return p;
}

std::vector<std::uint8_t> encode_png_samples(const std::uint8_t* samples, int width, int height, int channels, bool drop_fourth,
                                             const PngOptions& options) {
  if (channels < 1 || channels > 4 || (drop_fourth && channels != 4))
    throw ImageError("PNG: cannot encode " + std::to_string(channels) + " channels a pixel (PNG holds 1 to 4: grey, grey and alpha, RGB, RGBA)");
  Errors errors;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.png || !s.info) throw std::bad_alloc();  // libpng could not start: out of memory
  std::vector<std::uint8_t> bytes;
  bytes.reserve(std::size_t(width) * std::size_t(height) / 2 + 1024);
  Sink sink{&bytes};
  png_set_write_fn(s.png, &sink, write_bytes, flush_bytes);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  const std::size_t stride = std::size_t(width) * std::size_t(channels);
  for (int y = 0; y < height; ++y) rows[std::size_t(y)] = const_cast<png_bytep>(samples + std::size_t(y) * stride);
  if (!write_all(s.png, s.info, width, height, channels, drop_fourth, options, rows.data())) {
    // Encoding into memory fails only when memory runs out (libpng's "Insufficient memory",
    // or write_bytes's): said by the caller, with the bound it met.
    if (std::strstr(errors.text, "memory") || std::strstr(errors.text, "Memory")) throw std::bad_alloc();
    throw ImageError(std::string("PNG: cannot encode the image: ") + errors.text);
  }
  return bytes;
}

}  // namespace kaiten
