#include "image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>

namespace kaiten {

namespace {

OIIO::ImageSpec png_spec(const Image& image, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw ImageError("cannot write an image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                     " pixels holding " + std::to_string(image.rgba.size()) + " bytes");
  if (options.compression < 0 || options.compression > 9)
    throw ImageError("PNG compression level " + std::to_string(options.compression) + " is not in 0..9");
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("png:compressionLevel", options.compression);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // our alpha is straight: write it untouched
  return spec;
}

// Write to `file`; errors name `shown` (the path the user asked for, not a temporary).
void write_with(OIIO::ImageOutput& out, const std::string& file, const std::string& shown, const Image& image,
                const OIIO::ImageSpec& spec, OIIO::Filesystem::IOProxy* proxy) {
  if (proxy) out.set_ioproxy(proxy);
  if (!out.open(file, spec) || !out.write_image(OIIO::TypeDesc::UINT8, image.rgba.data()) || !out.close())
    throw ImageError(shown + ": cannot write PNG: " + first_line(out.geterror()));
}

}  // namespace

void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write) {
  // The temporary name is unique per process and keeps the extension (OpenImageIO picks
  // the format by it), so concurrent writers never share one.
  std::error_code ec;
  if (path.has_parent_path() && !std::filesystem::is_directory(path.parent_path(), ec))
    throw ImageError(path.string() + ": the folder " + path.parent_path().string() + " does not exist");
  std::filesystem::path tmp = path;
  tmp.replace_filename("." + path.filename().stem().string() + ".tmp-" + std::to_string(::getpid()) +
                       path.extension().string());
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw ImageError(path.string() + ": cannot move the finished file into place: " + ec.message());
  }
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
  const OIIO::ImageSpec spec = png_spec(image, options);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw ImageError(path.string() + ": OpenImageIO has no PNG writer: " + first_line(OIIO::geterror()));
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_with(*out, tmp.string(), path.string(), image, spec, nullptr); });
}

std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options) {
  const OIIO::ImageSpec spec = png_spec(image, options);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw ImageError("OpenImageIO has no PNG writer: " + first_line(OIIO::geterror()));
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  write_with(*out, "memory.png", "PNG in memory", image, spec, &proxy);
  return {bytes.begin(), bytes.end()};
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

Image read_image(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ImageError(name + ": no such file");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored, no premultiply
  const QuietStderr quiet;
  auto in = OIIO::ImageInput::open(name, &config);
  if (!in) throw ImageError(name + ": cannot read image: " + first_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw ImageError(name + ": the image has no pixels");
  if (std::int64_t(spec.width) * spec.height > (std::int64_t(1) << 28))
    throw ImageError(name + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     " is larger than kaiten reads (2^28 pixels)");
  const int nc = spec.nchannels;
  std::vector<std::uint8_t> raw(std::size_t(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, raw.data()))
    throw ImageError(name + ": cannot read image: " + first_line(in->geterror()));
  in->close();
  Image image(spec.width, spec.height);
  for (std::size_t i = 0, n = std::size_t(spec.width) * spec.height; i < n; ++i) {
    const std::uint8_t* s = raw.data() + i * nc;
    std::uint8_t* d = image.rgba.data() + i * 4;
    d[0] = s[0];
    d[1] = nc >= 3 ? s[1] : s[0];
    d[2] = nc >= 3 ? s[2] : s[0];
    d[3] = nc == 4 ? s[3] : (nc == 2 ? s[1] : 255);
  }
  return image;
}

}  // namespace kaiten
