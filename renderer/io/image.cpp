#include "image.h"

#include "color.h"
#include "png.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <mutex>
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
constexpr const char* kReadable[] = {"png", "openexr", "tiff", "jpeg", "pnm", "bmp", "targa", "hdr", "webp", "dpx"};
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

template <class T> struct Raster {
  int width = 0, height = 0, channels = 0;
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
      fail("attribute '" + attr + "' declares " + std::to_string(size) + " bytes, and the file holds " + std::to_string(b.size()));
    if (attr == "dataWindow" && type == "box2i" && size == 16) {
      const auto i32 = [&](std::size_t k) { return std::int64_t(std::int32_t(u32(at + 4 + 4 * k))); };
      const std::int64_t w = i32(2) - i32(0) + 1, h = i32(3) - i32(1) + 1;
      if (w <= 0 || h <= 0) fail("the data window is empty");
      if (std::uint64_t(w) * std::uint64_t(h) > limits.max_pixels)
        throw ImageError(name + ": declares " + std::to_string(w) + "x" + std::to_string(h) + " = " + std::to_string(w * h) +
                         " pixels, more than the limit of " + std::to_string(limits.max_pixels) + " (raise it with --max-pixels)");
      // One 8-byte offset per chunk of at most 256 lines follows the header.
      if (std::uint64_t(h) / 256 * 8 > b.size()) fail("the data window's " + std::to_string(h) + " lines need more offsets than the file holds");
    }
    i = at + 4 + size;
  }
}

// PNG's samples as T: floats on [0, 1] (v / 255 or v / 65535, as OpenImageIO converts), or
// 8 bits (16-bit samples rounded to the nearest of 255 steps).
template <class T> Raster<T> from_png(PngPixels p) {
  Raster<T> r;
  r.width = p.width, r.height = p.height, r.channels = p.channels, r.channel_names = std::move(p.channel_names);
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    if (p.bits == 8) {
      r.data = std::move(p.data8);
    } else {
      r.data.resize(p.data16.size());
      for (std::size_t i = 0; i < p.data16.size(); ++i) r.data[i] = std::uint8_t((std::uint32_t(p.data16[i]) * 255 + 32767) / 65535);
    }
  } else {
    r.data.resize(p.bits == 8 ? p.data8.size() : p.data16.size());
    if (p.bits == 8)
      for (std::size_t i = 0; i < p.data8.size(); ++i) r.data[i] = float(p.data8[i]) * (1.0f / 255.0f);
    else
      for (std::size_t i = 0; i < p.data16.size(); ++i) r.data[i] = float(p.data16[i]) * (1.0f / 65535.0f);
  }
  return r;
}

template <class T> Raster<T> decode(const FileBytes& file, const ImageLimits& limits, OIIO::TypeDesc type) {
  const std::string name = file.path.string();
  if (file.bytes.empty()) throw ImageError(name + ": is empty (0 bytes), not an image");
  const std::uint8_t kExrMagic[4] = {0x76, 0x2f, 0x31, 0x01};
  if (file.bytes.size() >= 8 && std::equal(kExrMagic, kExrMagic + 4, file.bytes.begin())) check_exr_header(file.bytes, name, limits);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored, no premultiply
  OIIO::Filesystem::IOMemReader proxy(file.bytes.data(), file.bytes.size());
  const QuietStderr quiet;
  // OpenImageIO 2.4 opens the file by its name as well as through the proxy (to guess the
  // format), so a file swapped between kaiten's read and the decode would be decoded in
  // place of the bytes read. It gets a name that exists nowhere, keeping the extension that
  // says the format: only the proxy, the bytes kaiten read, can be decoded.
  const std::string unreachable = "/nonexistent/kaiten-in-memory/image" + lower_extension(file.path);
  const std::string format = sniff_format(file.bytes, file.path);
  if (format.empty()) throw ImageError(name + ": cannot read image: not a file of a format kaiten reads (" + kReadableList + ")");
  if (format == "png") return from_png<T>(decode_png(file, limits));
  auto in = OIIO::ImageInput::create(format, false, nullptr, &proxy);
  if (!in) throw ImageError(name + ": cannot read image: OpenImageIO has no " + format + " reader: " + first_line(OIIO::geterror()));
  OIIO::ImageSpec opened;
  in->set_ioproxy(&proxy);
  if (!in->open(unreachable, opened, config)) throw ImageError(name + ": cannot read image: " + first_line(in->geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.deep) throw ImageError(name + ": is a deep image (several samples a pixel); kaiten reads flat images");
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels <= 0)
    throw ImageError(name + ": the image has no pixels (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ")");
  if (spec.nchannels > 64) throw ImageError(name + ": has " + std::to_string(spec.nchannels) + " channels; kaiten reads at most 64");
  const std::uint64_t pixels = std::uint64_t(spec.width) * std::uint64_t(spec.height);
  const std::string dims = std::to_string(spec.width) + "x" + std::to_string(spec.height);
  if (pixels > limits.max_pixels)
    throw ImageError(name + ": declares " + dims + " = " + std::to_string(pixels) + " pixels, more than the limit of " +
                     std::to_string(limits.max_pixels) + " (raise it with --max-pixels)");
  if (pixels * std::uint64_t(spec.nchannels) > limits.max_pixels * 4)
    throw ImageError(name + ": declares " + dims + " pixels of " + std::to_string(spec.nchannels) + " channels, more values than the limit allows (" +
                     std::to_string(limits.max_pixels) + " pixels of 4 channels; raise it with --max-pixels)");
  if (spec.tile_width > 0 &&
      std::uint64_t(spec.tile_width) * std::uint64_t(spec.tile_height) * std::uint64_t(std::max(spec.tile_depth, 1)) > limits.max_pixels)
    throw ImageError(name + ": declares tiles of " + std::to_string(spec.tile_width) + "x" + std::to_string(spec.tile_height) +
                     " pixels, more than the limit of " + std::to_string(limits.max_pixels));
  Raster<T> r;
  r.width = spec.width, r.height = spec.height, r.channels = spec.nchannels;
  r.channel_names.assign(spec.channelnames.begin(), spec.channelnames.end());
  const std::size_t row = std::size_t(spec.width) * std::size_t(spec.nchannels);
  const auto fail = [&] { throw ImageError(name + ": cannot read image: " + first_line(in->geterror())); };
  if (spec.tile_width > 0) {
    r.data.resize(row * std::size_t(spec.height));  // tiled: read whole, within the pixel limit
    if (!in->read_image(0, 0, 0, spec.nchannels, type, r.data.data())) fail();
  } else {
    // In strips of about 4 MiB, so memory grows only with what the file really holds.
    const std::size_t row_bytes = row * sizeof(T);
    const int strip = int(std::clamp<std::size_t>((std::size_t(4) << 20) / std::max<std::size_t>(row_bytes, 1), 1, 64));
    for (int y = 0; y < spec.height; y += strip) {
      const int rows = std::min(strip, spec.height - y);
      r.data.resize(row * std::size_t(y + rows));
      if (!in->read_scanlines(0, 0, spec.y + y, spec.y + y + rows, spec.z, 0, spec.nchannels, type,
                              r.data.data() + row * std::size_t(y)))
        fail();
    }
  }
  in->close();
  return r;
}

// Encode through an OpenImageIO writer into memory.
std::vector<std::uint8_t> encode_with(OIIO::ImageOutput& out, const std::string& shown, const OIIO::ImageSpec& spec,
                                      OIIO::TypeDesc type, const void* pixels) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  out.set_ioproxy(&proxy);
  if (!out.open("memory", spec) || !out.write_image(type, pixels) || !out.close())
    throw ImageError(shown + ": cannot encode the image: " + first_line(out.geterror()));
  return {bytes.begin(), bytes.end()};
}

// An OpenImageIO writer for the format the name's extension asks for.
std::unique_ptr<OIIO::ImageOutput> writer_for(const std::filesystem::path& name) {
  const std::string ext = lower_extension(name);
  auto out = ext.size() > 1 ? OIIO::ImageOutput::create("image" + ext) : nullptr;  // found by the extension
  if (!out || !out->supports("ioproxy"))
    throw ImageError(name.string() + ": no image format has the extension '" + ext + "' (use .png, .exr, .tif, .ppm, ...)");
  return out;
}

// decode(), with running out of memory said as a problem of the file.
template <class T> Raster<T> decode_or_say(const FileBytes& file, const ImageLimits& limits, OIIO::TypeDesc type) {
  try {
    return decode<T>(file, limits, type);
  } catch (const std::bad_alloc&) {
    throw ImageError(file.path.string() + ": not enough memory to decode the image (lower --max-pixels to refuse such files sooner)");
  }
}

}  // namespace

void require_image_name(const std::filesystem::path& path) { writer_for(path); }

FloatImage decode_float_image(const FileBytes& file, const ImageLimits& limits) {
  Raster<float> r = decode_or_say<float>(file, limits, OIIO::TypeDesc::FLOAT);
  FloatImage img;
  img.width = r.width, img.height = r.height, img.channels = r.channels;
  img.channel_names = std::move(r.channel_names), img.data = std::move(r.data);
  return img;
}

Image decode_image(const FileBytes& file, const ImageLimits& limits) {
  const Raster<std::uint8_t> r = decode_or_say<std::uint8_t>(file, limits, OIIO::TypeDesc::UINT8);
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

FloatImage to_float_image(const Image& rgba8) {
  FloatImage img;
  img.width = rgba8.width, img.height = rgba8.height, img.channels = 4;
  img.channel_names = {"R", "G", "B", "A"};
  img.data.resize(rgba8.rgba.size());
  // As OpenImageIO converts 8-bit values, so both paths give identical floats.
  for (std::size_t i = 0; i < rgba8.rgba.size(); ++i) img.data[i] = float(rgba8.rgba[i]) * (1.0f / 255.0f);
  return img;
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
  return encode_png_pixels(image, opaque, options);
}

Image downscale(const Image& image, int width, int height, Encoding encoding) {
  if (width < 1 || height < 1 || image.width < 1 || image.height < 1) throw ImageError("cannot downscale to or from an empty image");
  Image out(width, height);
  const double sx = double(image.width) / width, sy = double(image.height) / height;
  const float* decode = decode_table(encoding);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int x0 = int(x * sx), x1 = std::max(x0 + 1, int((x + 1) * sx)), y0 = int(y * sy), y1 = std::max(y0 + 1, int((y + 1) * sy));
      double sum[4] = {0, 0, 0, 0};
      for (int v = y0; v < std::min(y1, image.height); ++v)
        for (int u = x0; u < std::min(x1, image.width); ++u) {
          const std::uint8_t* p = image.pixel(u, v);
          for (int c = 0; c < 3; ++c) sum[c] += decode[p[c]];
          sum[3] += p[3];
        }
      const double n = double((std::min(y1, image.height) - y0) * (std::min(x1, image.width) - x0));
      std::uint8_t* d = out.pixel(x, y);
      for (int c = 0; c < 3; ++c) d[c] = encode_channel(float(sum[c] / n), encoding);
      d[3] = std::uint8_t(std::lround(sum[3] / n));
    }
  return out;
}

std::vector<std::uint8_t> encode_image(const FloatImage& image, const std::filesystem::path& name) {
  const std::string shown = name.string();
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0 ||
      image.data.size() != std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels))
    throw ImageError(shown + ": cannot write an empty or inconsistent image");
  const auto out = writer_for(name);
  const std::string format = out->format_name();
  const bool eight_bit = format == "png" || format == "jpeg" || format == "bmp" || format == "targa" || format == "webp";
  OIIO::ImageSpec spec(image.width, image.height, image.channels, eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  return encode_with(*out, shown, spec, OIIO::TypeDesc::FLOAT, image.data.data());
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

namespace {
// stderr is one per process: nested and concurrent quiet spans share one redirection,
// made by the first and undone by the last.
std::mutex quiet_mutex;
int quiet_depth = 0, quiet_saved = -1;
}  // namespace

QuietStderr::QuietStderr() {
  std::lock_guard lock(quiet_mutex);
  if (quiet_depth++ > 0) return;
  std::fflush(stderr);
  quiet_saved = ::dup(2);
  const int null = ::open("/dev/null", O_WRONLY);
  if (quiet_saved >= 0 && null >= 0) ::dup2(null, 2);
  if (null >= 0) ::close(null);
}

QuietStderr::~QuietStderr() {
  std::lock_guard lock(quiet_mutex);
  if (--quiet_depth > 0 || quiet_saved < 0) return;
  std::fflush(stderr);
  ::dup2(quiet_saved, 2);
  ::close(quiet_saved);
  quiet_saved = -1;
}

}  // namespace kaiten
