// OpenImageIO for the formats other than PNG (oiio_codec.h), linked only into kaiten-oiio.
#include "oiio_codec.h"

#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <new>
#include <system_error>

namespace {

using kaiten::oiio_codec::Decoded;

// The stand-in name a file is opened by (decode_into): messages name the file, not it.
const std::string kUnreachable = "/nonexistent/kaiten-in-memory/image";

// OpenImageIO's message, its first line, without the stand-in name (kaiten names the file);
// an empty one says so.
std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  for (std::size_t at; (at = line.find(kUnreachable)) != std::string::npos;) {
    std::size_t end = line.find_first_of("\") \t", at);  // the extension after the stand-in
    if (end == std::string::npos) end = line.size();
    std::size_t begin = at;
    if (begin > 0 && line[begin - 1] == '"') --begin, end += end < line.size() && line[end] == '"';
    if (begin > 0 && line[begin - 1] == '(' && end < line.size() && line[end] == ')') --begin, ++end;
    while (begin > 0 && line[begin - 1] == ' ') --begin;
    line.erase(begin, end - begin);
  }
  while (!line.empty() && (line.back() == ' ' || line.back() == ':')) line.pop_back();
  line.erase(0, line.find_first_not_of(' '));
  return line.empty() ? "OpenImageIO gives no reason (the file is damaged or cut short)" : line;
}

// A problem, worded to follow "NAME: ".
struct Problem {
  std::string text;
};

void decode_into(const std::vector<std::uint8_t>& bytes, const std::string& extension, const std::string& format, std::uint64_t max_pixels,
                 bool eight_bit, Decoded& out, std::uint8_t fill) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored, no premultiply
  OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(bytes.data()), bytes.size());
  // OpenImageIO 2.4 opens the file by its name as well as through the proxy (to guess the
  // format), so a file swapped between kaiten's read and the decode would be decoded in
  // place of the bytes read. It gets a name that exists nowhere, keeping the extension that
  // says the format: only the proxy, the bytes kaiten read, can be decoded.
  const std::string unreachable = kUnreachable + extension;
  auto in = OIIO::ImageInput::create(format, false, nullptr, &proxy);
  if (!in) throw Problem{"cannot read image: OpenImageIO has no " + format + " reader: " + first_line(OIIO::geterror())};
  OIIO::ImageSpec opened;
  in->set_ioproxy(&proxy);
  if (!in->open(unreachable, opened, config)) throw Problem{"cannot read image: " + first_line(in->geterror())};
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.deep) throw Problem{"is a deep image (several samples a pixel); kaiten reads flat images"};
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels <= 0)
    throw Problem{"the image has no pixels (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ")"};
  if (spec.nchannels > 64) throw Problem{"has " + std::to_string(spec.nchannels) + " channels; kaiten reads at most 64"};
  const std::uint64_t pixels = std::uint64_t(spec.width) * std::uint64_t(spec.height);
  const std::string dims = std::to_string(spec.width) + "x" + std::to_string(spec.height);
  if (pixels > max_pixels)
    throw Problem{"declares " + dims + " = " + std::to_string(pixels) + " pixels, more than the limit of " + std::to_string(max_pixels) +
                  " (raise it with --max-pixels)"};
  if (pixels * std::uint64_t(spec.nchannels) > max_pixels * 4)
    throw Problem{"declares " + dims + " pixels of " + std::to_string(spec.nchannels) + " channels, more values than the limit allows (" +
                  std::to_string(max_pixels) + " pixels of 4 channels; raise it with --max-pixels)"};
  if (spec.tile_width > 0 &&
      std::uint64_t(spec.tile_width) * std::uint64_t(spec.tile_height) * std::uint64_t(std::max(spec.tile_depth, 1)) > max_pixels)
    throw Problem{"declares tiles of " + std::to_string(spec.tile_width) + "x" + std::to_string(spec.tile_height) +
                  " pixels, more than the limit of " + std::to_string(max_pixels)};
  out.width = spec.width, out.height = spec.height, out.channels = spec.nchannels;
  out.x = spec.x, out.y = spec.y;
  out.full_x = spec.full_x, out.full_y = spec.full_y, out.full_width = spec.full_width, out.full_height = spec.full_height;
  out.names.assign(spec.channelnames.begin(), spec.channelnames.end());
  const OIIO::TypeDesc type = eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
  const std::size_t sample = eight_bit ? 1 : sizeof(float);
  const auto at = [&](std::size_t offset) -> void* {
    return eight_bit ? static_cast<void*>(out.bytes.data() + offset) : static_cast<void*>(out.floats.data() + offset);
  };
  const auto resize = [&](std::size_t n) {  // every new sample's bytes `fill` (a float of 0x55 bytes is 1.5e13)
    float f;
    std::memset(&f, fill, sizeof f);
    eight_bit ? out.bytes.resize(n, fill) : out.floats.resize(n, f);
  };
  const std::size_t row = std::size_t(spec.width) * std::size_t(spec.nchannels);
  const auto fail = [&] { throw Problem{"cannot read image: " + first_line(in->geterror())}; };
  if (spec.tile_width > 0) {
    resize(row * std::size_t(spec.height));  // tiled: read whole, within the pixel limit
    if (!in->read_image(0, 0, 0, spec.nchannels, type, at(0))) fail();
  } else {
    // In strips of about 4 MiB, so memory grows only with what the file really holds.
    const std::size_t row_bytes = row * sample;
    const int strip = int(std::clamp<std::size_t>((std::size_t(4) << 20) / std::max<std::size_t>(row_bytes, 1), 1, 64));
    for (int y = 0; y < spec.height; y += strip) {
      const int rows = std::min(strip, spec.height - y);
      resize(row * std::size_t(y + rows));
      if (!in->read_scanlines(0, 0, spec.y + y, spec.y + y + rows, spec.z, 0, spec.nchannels, type, at(row * std::size_t(y)))) fail();
    }
  }
  // OpenImageIO 2.4 reports some damage (a short OpenEXR block, a TIFF strip past the file's
  // end) only as an error it holds, while the read itself says it succeeded.
  if (in->has_error()) fail();
  in->close();
}

std::unique_ptr<OIIO::ImageOutput> writer_for(const std::string& extension) {
  auto out = extension.size() > 1 ? OIIO::ImageOutput::create("image" + extension) : nullptr;  // found by the extension
  if (!out || !out->supports("ioproxy"))
    throw Problem{"no image format has the extension '" + extension + "' (use .png, .exr, .tif, .ppm, ...)"};
  return out;
}

// Run f, and say what it threw.
template <class F> std::string said(F&& f) {
  try {
    f();
    return "";
  } catch (const Problem& p) {
    return p.text;
  } catch (const std::bad_alloc&) {
    return kaiten::oiio_codec::kOutOfMemory;
  } catch (const std::system_error& e) {  // a thread OpenImageIO could not start: memory, under a limit
    if (e.code() == std::errc::resource_unavailable_try_again || e.code() == std::errc::not_enough_memory) return kaiten::oiio_codec::kOutOfMemory;
    return std::string("OpenImageIO failed: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("OpenImageIO failed: ") + e.what();
  }
}

}  // namespace

namespace kaiten::oiio_codec {

std::string decode(const std::vector<std::uint8_t>& bytes, const std::string& extension, const std::string& format, std::uint64_t max_pixels,
                   bool eight_bit, Decoded& out, std::uint8_t fill) {
  return said([&] { decode_into(bytes, extension, format, max_pixels, eight_bit, out, fill); });
}

std::string writer(const std::string& extension, std::string& format) {
  return said([&] { format = writer_for(extension)->format_name(); });
}

std::string encode(const std::vector<float>& data, int width, int height, int channels, const std::string& extension,
                   std::vector<std::uint8_t>& out) {
  return said([&] {
    const auto writer = writer_for(extension);
    const std::string format = writer->format_name();
    const bool eight_bit = format == "png" || format == "jpeg" || format == "bmp" || format == "targa" || format == "webp";
    OIIO::ImageSpec spec(width, height, channels, eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    writer->set_ioproxy(&proxy);
    if (!writer->open("memory", spec) || !writer->write_image(OIIO::TypeDesc::FLOAT, data.data()) || !writer->close())
      throw Problem{"cannot encode the image: " + first_line(writer->geterror())};
    out.assign(bytes.begin(), bytes.end());
  });
}

}  // namespace kaiten::oiio_codec
