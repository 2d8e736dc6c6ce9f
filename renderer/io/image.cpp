#include "image.h"
#include "tiff_check.h"

#include "color.h"
#include "memory.h"
#include "oiio_codec.h"
#include "oiio_process.h"
#include "png.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string_view>
#include <type_traits>

namespace kaiten {

namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// The formats kaiten reads: each decodes from memory in OpenImageIO 2.4. Others (camera
// raw, video through FFmpeg, ...) are refused by name rather than handed to more decoders.
struct Format {
  const char* name;        // as sniff_format says it
  const char* title;       // as messages say it
  const char* extensions;  // the names that say it, the one to suggest first, space-separated
};
constexpr Format kReadable[] = {{"png", "PNG", ".png"},
                                {"openexr", "OpenEXR", ".exr"},
                                {"tiff", "TIFF", ".tif .tiff"},
                                {"jpeg", "JPEG", ".jpg .jpeg"},
                                {"pnm", "PNM", ".ppm .pgm .pbm .pnm .pfm"},
                                {"bmp", "BMP", ".bmp"},
                                {"targa", "Targa", ".tga .tpic"},
                                {"hdr", "HDR", ".hdr"},
                                {"webp", "WebP", ".webp"},
                                {"dpx", "DPX", ".dpx"}};
const Format* format_named(const std::string& name) {
  for (const Format& f : kReadable)
    if (name == f.name) return &f;
  return nullptr;
}
constexpr const char* kReadableList = "PNG, OpenEXR, TIFF, JPEG, PNM/PFM, BMP, Targa, HDR, WebP and DPX";

// The format of a file by its first bytes (its magic number), or, for Targa, which has
// none, by its extension; empty for anything else.
std::string sniff_format(const std::vector<std::uint8_t>& b, const std::filesystem::path& path) {
  const auto starts = [&](std::initializer_list<int> magic) {
    if (b.size() < magic.size()) return false;
    std::size_t i = 0;
    for (int m : magic)
      if (b[i++] != std::uint8_t(m)) return false;
    return true;
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return "png";
  if (starts({0x76, 0x2f, 0x31, 0x01})) return "openexr";
  if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42}) || starts({'I', 'I', 43, 0}) || starts({'M', 'M', 0, 43})) return "tiff";
  if (starts({0xff, 0xd8, 0xff})) return "jpeg";
  if (starts({'B', 'M'})) return "bmp";
  if (b.size() >= 2 && b[0] == 'P' && (std::string("1234567fF").find(char(b[1])) != std::string::npos)) return "pnm";
  if (starts({'#', '?'})) return "hdr";
  if (b.size() >= 12 && starts({'R', 'I', 'F', 'F'}) && std::equal(b.begin() + 8, b.begin() + 12, "WEBP")) return "webp";
  if (starts({'S', 'D', 'P', 'X'}) || starts({'X', 'P', 'D', 'S'})) return "dpx";
  const std::string ext = lower_extension(path);
  if (ext == ".tga" || ext == ".tpic") return "targa";
  return "";
}

// The format an extension names, if it names one kaiten reads.
std::string format_of_extension(const std::string& ext) {
  for (const Format& f : kReadable) {
    const std::string_view list = f.extensions;
    for (std::size_t at = 0; at < list.size();) {
      const std::size_t end = std::min(list.find(' ', at), list.size());
      if (list.substr(at, end - at) == ext) return f.name;
      at = end + 1;
    }
  }
  return "";
}
std::string format_title(const std::string& format) {
  const Format* f = format_named(format);
  return f ? f->title : format;
}
// The extension to give a file of the format: its first; for PNM, whose names differ by what
// a file holds (colour, grey, bits, floats), all of them: ".ppm (or .pgm, .pbm, .pnm, .pfm)".
std::string extension_of_format(const std::string& format) {
  const Format* f = format_named(format);
  if (!f) return "by its format";
  const std::string list = f->extensions;
  const std::size_t space = list.find(' ');
  if (space == std::string::npos || format != "pnm") return list.substr(0, space);
  std::string others;
  for (char c : list.substr(space + 1)) others += c == ' ' ? std::string(", ") : std::string(1, c);
  return list.substr(0, space) + " (or " + others + ")";
}

// OpenImageIO 2.4 reads a PNM of maxval 0 as white and a PFM of scale 0 as black, and takes a
// maxval past 65535: the header's numbers are checked first (P1-P6 and PF/Pf; P7 is left).
void check_pnm_header(const std::vector<std::uint8_t>& b, const std::string& name) {
  if (b.size() < 2 || b[0] != 'P') return;
  const char kind = char(b[1]);
  const bool bitmap = kind == '1' || kind == '4', grey_or_colour = kind == '2' || kind == '3' || kind == '5' || kind == '6',
             floats = kind == 'F' || kind == 'f';
  if (!bitmap && !grey_or_colour && !floats) return;
  std::vector<std::string> words;  // width, height, and maxval or scale
  for (std::size_t i = 2; i < b.size() && words.size() < (bitmap ? 2u : 3u);) {
    if (b[i] == '#' && !floats) {
      while (i < b.size() && b[i] != '\n' && b[i] != '\r') ++i;
    } else if (std::isspace(b[i])) {
      ++i;
    } else {
      std::string w;
      while (i < b.size() && !std::isspace(b[i]) && w.size() < 40) w += char(b[i++]);
      words.push_back(w);
    }
  }
  const auto fail = [&](const std::string& why) { throw ImageError(name + ": is not a PNM file kaiten reads: " + why); };
  if (words.size() < (bitmap ? 2u : 3u)) fail("its header ends before its sizes" + std::string(bitmap ? "" : floats ? " and scale" : " and maxval"));
  if (bitmap) return;
  if (grey_or_colour) {
    const std::string& m = words[2];
    if (m.empty() || m.find_first_not_of("0123456789") != std::string::npos || m.size() > 6 || std::stol(m) < 1 || std::stol(m) > 65535)
      fail("maxval " + m + " (PNM allows 1 to 65535)");
    return;
  }
  char* end = nullptr;
  const double scale = std::strtod(words[2].c_str(), &end);
  if (*end != '\0' || !std::isfinite(scale) || scale == 0) fail("scale " + words[2] + " (a PFM's is a finite number, not 0: its sign says the byte order)");
}

template <class T> struct Raster {
  int width = 0, height = 0, channels = 0;
  int x = 0, y = 0;
  std::optional<ImageWindow> display;
  std::vector<std::string> channel_names;
  std::vector<T> data;
};


// OpenEXR 3.1 believes the sizes in a header: a 263-byte file whose attribute declares 2 GB
// makes it allocate 2 GB (3.8 GB resident, 1.5 s) before it notices the end of the file. So
// kaiten walks the header first (magic, version, then name\0 type\0 int32 size, value),
// and checks every size against what the file holds and the data window against the
// pixel limit. Multi-part files (version flag 0x1000) are left to OpenEXR after the first header.
void check_exr_header(const std::vector<std::uint8_t>& b, const std::string& name, const ImageLimits& limits) {
  const auto fail = [&](const std::string& why) { throw ImageError(name + ": is not an OpenEXR file kaiten reads: " + why); };
  const auto u32 = [&](std::size_t at) {
    return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 | std::uint32_t(b[at + 3]) << 24;
  };
  std::size_t i = 8;  // magic and version
  for (int attributes = 0;; ++attributes) {
    if (i >= b.size()) fail("the header has no end");
    if (b[i] == 0) return;  // the end of the header
    if (attributes > 10000) fail("more than 10000 header attributes");
    const auto name_end = std::find(b.begin() + std::ptrdiff_t(i), b.end(), std::uint8_t(0));
    if (name_end == b.end()) fail("an attribute name runs off the end");
    const std::string attr(b.begin() + std::ptrdiff_t(i), name_end);
    const auto type_end = std::find(name_end + 1, b.end(), std::uint8_t(0));
    if (type_end == b.end()) fail("the type of attribute '" + attr + "' runs off the end");
    const std::string type(name_end + 1, type_end);
    const std::size_t at = std::size_t(type_end - b.begin()) + 1;
    if (at + 4 > b.size()) fail("attribute '" + attr + "' has no size");
    const std::uint32_t size = u32(at);
    if (size > b.size() - (at + 4))
      fail("attribute '" + attr + "' (at byte " + std::to_string(i) + ") declares " + std::to_string(size) + " bytes, and the file holds " +
           std::to_string(b.size() - (at + 4)) + " after it (of " + std::to_string(b.size()) + "): it is cut short");
    if (attr == "dataWindow" && type == "box2i" && size == 16) {
      const auto i32 = [&](std::size_t k) { return std::int64_t(std::int32_t(u32(at + 4 + 4 * k))); };
      const std::int64_t w = i32(2) - i32(0) + 1, h = i32(3) - i32(1) + 1;
      if (w <= 0 || h <= 0) fail("the data window is empty");
      // Each side is below 2^33, so the product can pass 2^64: it is compared by division.
      if (std::uint64_t(w) > limits.max_pixels / std::uint64_t(h)) {
        const bool fits = std::uint64_t(w) <= UINT64_MAX / std::uint64_t(h);
        throw ImageError(name + ": declares " + std::to_string(w) + "x" + std::to_string(h) + " = " +
                         (fits ? std::to_string(std::uint64_t(w) * std::uint64_t(h)) : std::string("more than 2^64")) +
                         " pixels, more than the limit of " + std::to_string(limits.max_pixels) + " (raise it with --max-pixels)");
      }
      // One 8-byte offset per chunk of at most 256 lines follows the header.
      if (std::uint64_t(h) / 256 * 8 > b.size()) fail("the data window's " + std::to_string(h) + " lines need more offsets than the file holds");
    }
    i = at + 4 + size;
  }
}

// PNG's samples as T: 8 bits (16-bit samples rounded to the nearest of 255 steps), or floats
// on [0, 1] (v / 255 or v / 65535, as OpenImageIO converts), made strip by strip as libpng
// decodes them, so that the samples are never held twice.
template <class T> Raster<T> from_png(const FileBytes& file, const ImageLimits& limits) {
  Raster<T> r;
  const auto take_shape = [&](PngPixels& p) {
    r.width = p.width, r.height = p.height, r.channels = p.channels, r.channel_names = std::move(p.channel_names);
  };
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    PngPixels p = decode_png(file, limits);
    take_shape(p);
    if (p.bits == 8) {
      r.data = std::move(p.data8);
    } else {
      r.data.resize(p.data16.size());
      for (std::size_t i = 0; i < p.data16.size(); ++i) r.data[i] = std::uint8_t((std::uint32_t(p.data16[i]) * 255 + 32767) / 65535);
    }
  } else {
    const auto strip = [&](const PngPixels& shape, std::size_t, std::size_t count, const void* samples) {
      const std::size_t n = count * std::size_t(shape.width) * std::size_t(shape.channels);
      if (r.data.empty()) {
        // The whole image's room at once where memory allows (no copy as it grows); else it
        // grows as the strips come, as far as the file really holds.
        try {
          r.data.reserve(std::size_t(shape.height) * std::size_t(shape.width) * std::size_t(shape.channels));
        } catch (const std::bad_alloc&) {
        }
      }
      const std::size_t at = r.data.size();
      if (shape.bits == 8) {
        const auto* s = static_cast<const std::uint8_t*>(samples);
        r.data.insert(r.data.end(), s, s + n);
        for (std::size_t i = at; i < at + n; ++i) r.data[i] *= 1.0f / 255.0f;
      } else {
        const auto* s = static_cast<const std::uint16_t*>(samples);
        r.data.insert(r.data.end(), s, s + n);
        for (std::size_t i = at; i < at + n; ++i) r.data[i] *= 1.0f / 65535.0f;
      }
    };
    PngPixels p = decode_png(file, limits, strip);
    take_shape(p);
  }
  return r;
}

template <class T> Raster<T> decode(const FileBytes& file, const ImageLimits& limits) {
  const std::string name = file.path.string();
  if (file.bytes.empty()) throw ImageError(name + ": is empty (0 bytes), not an image");
  const std::uint8_t kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  if (file.bytes.size() >= 8 && std::equal(kExrMagic, kExrMagic + 4, file.bytes.begin())) check_exr_header(file.bytes, name, limits);
  const std::string format = sniff_format(file.bytes, file.path);
  if (format.empty()) throw ImageError(name + ": cannot read image: not a file of a format kaiten reads (" + kReadableList + ")");
  // A name that says one format over the bytes of another is refused: copied as a golden, an
  // OpenEXR render named .png became a ".png" golden no PNG reader opens.
  const std::string extension = lower_extension(file.path);
  if (const std::string said = format_of_extension(extension); !said.empty() && said != format)
    throw ImageError(name + ": its name says " + format_title(said) + ", but it holds " + format_title(format) + " data; name it " +
                     extension_of_format(format));
  if (format == "png") return from_png<T>(file, limits);
  if (format == "pnm") check_pnm_header(file.bytes, name);
  if (format == "tiff")
    if (const std::string why = tiff_deflate_problem(file.bytes); !why.empty()) throw ImageError(name + ": cannot read image: TIFF " + why);
  constexpr bool eight_bit = std::is_same_v<T, std::uint8_t>;
  Raster<T> r;
  // At most the limit's values (pixels of 4 channels) and the channels' names.
  const std::uint64_t max_answer = std::min<std::uint64_t>(limits.max_pixels, UINT64_MAX / 64) * 4 * sizeof(T) + (1u << 20);
  oiio_process::exchange(
      name, "decoding it", "the file is damaged, or of a form OpenImageIO mishandles; nothing was used of it", "nothing was used of it",
      [&](wire::Out& out) {
        out.number('D'), out.values(file.bytes), out.text(extension), out.text(format);
        out.number(std::uint64_t(limits.max_pixels)), out.number(std::uint8_t(eight_bit));
      },
      [&](wire::In& in) {
        const std::string problem = in.text();
        if (problem == oiio_codec::kOutOfMemory) throw std::bad_alloc();  // said by decode_or_say
        if (!problem.empty()) throw ImageError(name + ": " + problem);
        r.width = in.number<std::int32_t>(), r.height = in.number<std::int32_t>(), r.channels = in.number<std::int32_t>();
        r.x = in.number<std::int32_t>(), r.y = in.number<std::int32_t>();
        ImageWindow full;
        full.x = in.number<std::int32_t>(), full.y = in.number<std::int32_t>();
        full.width = in.number<std::int32_t>(), full.height = in.number<std::int32_t>();
        if (full.width > 0 && full.height > 0) r.display = full;  // else OpenImageIO knows none: the data window
        const auto names = in.number<std::uint64_t>();
        for (std::uint64_t i = 0; i < names && i < 64; ++i) r.channel_names.push_back(in.text());
        r.data = in.values<T>();
        if (names > 64 || r.width <= 0 || r.height <= 0 || r.channels <= 0 ||
            r.data.size() != std::size_t(r.width) * std::size_t(r.height) * std::size_t(r.channels))
          throw wire::WireError("gave an answer that does not add up");
      },
      max_answer);
  return r;
}

// decode(), with running out of memory said as a problem of the file.
template <class T> Raster<T> decode_or_say(const FileBytes& file, const ImageLimits& limits) {
  try {
    return decode<T>(file, limits);
  } catch (const std::bad_alloc&) {
    const std::string bound = memory_bound_text();
    throw ImageMemoryError(file.path.string() + ": not enough memory to decode the image" + (bound.empty() ? "" : ": it met " + bound));
  }
}

}  // namespace

namespace {
// Only what kaiten reads back is written: OpenImageIO wrote .jp2 as 0 bytes and said it
// succeeded, and .gif and .iff as files kaiten cannot read.
void require_readable_format(const std::filesystem::path& path, const std::string& ext) {
  if (format_of_extension(ext).empty() || ext == ".pfm")  // OpenImageIO 2.4 reads PFM but writes none
    throw ImageError(path.string() + ": kaiten writes images in the formats it reads (.png, .exr, .tif, .jpg, .ppm, .pgm, .bmp, .hdr, "
                                     ".webp, .dpx, .tga); name the file with one of them");
}
}  // namespace

void require_image_name(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") return;
  require_readable_format(path, ext);
  oiio_process::exchange(
      path.string(), "asked for a writer", "nothing was written", "nothing was written",
      [&](wire::Out& out) { out.number('W'), out.text(ext); },
      [&](wire::In& in) {
        const std::string problem = in.text();
        if (problem == oiio_codec::kOutOfMemory) throw std::bad_alloc();
        if (!problem.empty()) throw ImageError(path.string() + ": " + problem);
        in.text();  // the format's name
      },
      1u << 16);
}

FloatImage decode_float_image(const FileBytes& file, const ImageLimits& limits) {
  Raster<float> r = decode_or_say<float>(file, limits);
  FloatImage img;
  img.width = r.width, img.height = r.height, img.channels = r.channels;
  img.channel_names = std::move(r.channel_names), img.data = std::move(r.data);
  img.x = r.x, img.y = r.y;
  if (r.display && *r.display != img.data_window()) img.display = r.display;
  return img;
}

Image decode_image(const FileBytes& file, const ImageLimits& limits) {
  const Raster<std::uint8_t> r = decode_or_say<std::uint8_t>(file, limits);
  const int nc = r.channels;
  Image image(r.width, r.height);
  for (std::size_t i = 0, n = std::size_t(r.width) * std::size_t(r.height); i < n; ++i) {
    const std::uint8_t* s = r.data.data() + i * std::size_t(nc);
    std::uint8_t* d = image.rgba.data() + i * 4;
    d[0] = s[0];
    d[1] = nc >= 3 ? s[1] : s[0];
    d[2] = nc >= 3 ? s[2] : s[0];
    d[3] = nc >= 4 ? s[3] : (nc == 2 ? s[1] : 255);
  }
  return image;
}

FloatImage read_float_image(const std::filesystem::path& path, const ImageLimits& limits) {
  return decode_float_image(read_file(path, "image", limits.max_file_bytes()), limits);
}

Image read_image(const std::filesystem::path& path, const ImageLimits& limits) {
  return decode_image(read_file(path, "image", limits.max_file_bytes()), limits);
}

std::string to_string(const ImageWindow& w) {
  const auto signed_ = [](std::int64_t v) { return (v < 0 ? "-" : "+") + std::to_string(v < 0 ? -v : v); };
  return std::to_string(w.width) + "x" + std::to_string(w.height) + signed_(w.x) + signed_(w.y);
}

FloatImage to_float_image(const Image& rgba8) {
  FloatImage img;
  img.width = rgba8.width, img.height = rgba8.height, img.channels = 4;
  img.channel_names = {"R", "G", "B", "A"};
  img.data.resize(rgba8.rgba.size());
  // As OpenImageIO converts 8-bit values, so both paths give identical floats.
  for (std::size_t i = 0; i < rgba8.rgba.size(); ++i) img.data[i] = float(rgba8.rgba[i]) * (1.0f / 255.0f);
  return img;
}

std::optional<double> length_mm(std::string_view text) {
  const std::string t(text);
  const auto unit = t.find_first_not_of("0123456789.");
  const std::string number = t.substr(0, unit), suffix = unit == std::string::npos ? "" : t.substr(unit);
  const double per = suffix == "mm" ? 1 : suffix == "cm" ? 10 : suffix == "in" ? 25.4 : 0;
  char* end = nullptr;
  const double v = number.empty() ? 0 : std::strtod(number.c_str(), &end);
  if (!per || number.empty() || end != number.c_str() + number.size() || !(v > 0) || !std::isfinite(v)) return std::nullopt;
  return v * per;
}

std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw ImageError("cannot write an image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                     " pixels holding " + std::to_string(image.rgba.size()) + " bytes");
  if (options.compression < 0 || options.compression > 9)
    throw ImageError("PNG compression level " + std::to_string(options.compression) + " is not in 0..9");
  // An opaque picture as RGB: a quarter less to compress, and what viewers expect of it.
  bool opaque = options.opaque_as_rgb;
  for (std::size_t i = 3; opaque && i < image.rgba.size(); i += 4) opaque = image.rgba[i] == 255;
  return encode_png_samples(image.rgba.data(), image.width, image.height, 4, opaque, options);
}

Image downscale(const Image& image, int width, int height, Encoding encoding) {
  if (width < 1 || height < 1 || image.width < 1 || image.height < 1) throw ImageError("cannot downscale to or from an empty image");
  Image out(width, height);
  const double sx = double(image.width) / width, sy = double(image.height) / height;
  const float* decode = decode_table(encoding);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int x0 = int(x * sx), x1 = std::max(x0 + 1, int((x + 1) * sx)), y0 = int(y * sy), y1 = std::max(y0 + 1, int((y + 1) * sy));
      // With alpha, the colours are weighted by it (averaged premultiplied): what is not
      // there lends the average none of its colour.
      double sum[4] = {0, 0, 0, 0}, covered[3] = {0, 0, 0};
      for (int v = y0; v < std::min(y1, image.height); ++v)
        for (int u = x0; u < std::min(x1, image.width); ++u) {
          const std::uint8_t* p = image.pixel(u, v);
          for (int c = 0; c < 3; ++c) sum[c] += decode[p[c]], covered[c] += double(decode[p[c]]) * p[3];
          sum[3] += p[3];
        }
      const double n = double((std::min(y1, image.height) - y0) * (std::min(x1, image.width) - x0));
      const bool opaque = sum[3] == 255 * n;
      std::uint8_t* d = out.pixel(x, y);
      for (int c = 0; c < 3; ++c) d[c] = encode_channel(float(opaque ? sum[c] / n : sum[3] > 0 ? covered[c] / sum[3] : 0), encoding);
      d[3] = std::uint8_t(std::lround(sum[3] / n));
    }
  return out;
}

std::vector<std::uint8_t> encode_image(const FloatImage& image, const std::filesystem::path& name) {
  const std::string shown = name.string();
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0 ||
      image.data.size() != std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels))
    throw ImageError(shown + ": cannot write an empty or inconsistent image");
  const std::string ext = lower_extension(name);
  if (ext == ".png") {  // 8-bit, as OpenImageIO converts floats: v × 255 + 0.5, clamped, truncated
    std::vector<std::uint8_t> samples(image.data.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const float v = image.data[i] * 255.0f + 0.5f;
      samples[i] = std::uint8_t(std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 255.0f));
    }
    try {
      return encode_png_samples(samples.data(), image.width, image.height, image.channels, false, {});
    } catch (const ImageError& e) {
      throw ImageError(shown + ": " + std::string(e.what()).substr(std::string("PNG: ").size()));
    }
  }
  require_readable_format(name, ext);
  std::vector<std::uint8_t> bytes;
  oiio_process::exchange(
      shown, "encoding it",
      "it cannot write " + std::to_string(image.width) + "x" + std::to_string(image.height) + " pixels of " + std::to_string(image.channels) +
          " channel" + (image.channels == 1 ? "" : "s") + " as " + ext + "; nothing was written (.exr and .tif take any image)",
      "nothing was written",
      [&](wire::Out& out) {
        out.number('E'), out.values(image.data);
        out.number(std::int32_t(image.width)), out.number(std::int32_t(image.height)), out.number(std::int32_t(image.channels)), out.text(ext);
      },
      [&](wire::In& in) {
        const std::string problem = in.text();
        if (problem == oiio_codec::kOutOfMemory) throw std::bad_alloc();
        if (!problem.empty()) throw ImageError(shown + ": " + problem);
        bytes = in.values<std::uint8_t>();
        if (bytes.empty()) throw ImageError(shown + ": OpenImageIO encoded the image as 0 bytes; nothing was written");
      },
      // An encoded image holds at most a few times its floats (an uncompressed format's headers aside).
      std::uint64_t(image.data.size()) * sizeof(float) * 4 + (1u << 20));
  return bytes;
}

void require_png_name(const std::filesystem::path& path) {
  if (lower_extension(path) != ".png")
    throw ImageError(path.string() + ": kaiten writes this image as PNG; name the file .png");
}

void write_png(Outputs& outputs, const std::filesystem::path& path, const Image& image, const PngOptions& options) {
  require_png_name(path);
  outputs.write(path, encode_png(image, options));
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
  Outputs outputs;
  write_png(outputs, path, image, options);
}

std::string first_line(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

}  // namespace kaiten
