#include <cstring>
#include <fstream>

#include "renderer/render_support.h"

using namespace kaiten;

namespace {
Image pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = std::uint8_t(x * 7), p[1] = std::uint8_t(y * 13), p[2] = std::uint8_t(x ^ y), p[3] = std::uint8_t(255 - x);
    }
  return img;
}
std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / "kaiten-image-test";
  std::filesystem::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("image: PNG round trip at every compression level", "[renderer][image]") {
  const Image img = pattern(37, 23);
  for (int level : {0, 6, 9}) {
    CAPTURE(level);
    const auto path = temp_dir() / ("round-" + std::to_string(level) + ".png");
    write_png(path, img, {.compression = level});
    CHECK(read_image(path) == img);
  }
  CHECK(encode_png(img, {.compression = 9}).size() < encode_png(img, {.compression = 0}).size());
}

TEST_CASE("image: writing is atomic and leaves nothing behind on failure", "[renderer][image][errors]") {
  const auto dir = temp_dir() / "atomic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.png";
  write_png(path, pattern(8, 8));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary left over
  CHECK_THROWS_WITH(write_png(dir / "missing-folder" / "x.png", pattern(8, 8)), Catch::Contains("missing-folder does not exist"));
  CHECK_THROWS_WITH(write_png(path, Image{}), Catch::Contains("0x0"));
  CHECK_THROWS_WITH(write_png(path, pattern(4, 4), {.compression = 12}), Catch::Contains("compression level 12"));
  CHECK(read_image(path) == pattern(8, 8));  // the failures did not touch the old file
}

TEST_CASE("image: unreadable files are clear errors", "[renderer][image][errors]") {
  CHECK_THROWS_WITH(read_image("/nonexistent/a.png"), Catch::Contains("/nonexistent/a.png") && Catch::Contains("no such file"));
  const auto garbage = temp_dir() / "garbage.png";
  std::ofstream(garbage) << "this is not a PNG";
  CHECK_THROWS_WITH(read_image(garbage), Catch::Contains("garbage.png"));
  // A truncated PNG: the header without the rest.
  const auto full = encode_png(pattern(64, 64));
  const auto truncated = temp_dir() / "truncated.png";
  std::ofstream(truncated, std::ios::binary).write(reinterpret_cast<const char*>(full.data()), std::streamsize(full.size() / 3));
  CHECK_THROWS_AS(read_image(truncated), ImageError);
}

TEST_CASE("color: sRGB encoding is correctly rounded", "[renderer][color]") {
  // Against the double-precision transfer function, at every code's neighbourhood.
  for (int code = 0; code < 256; ++code) {
    const double lin = code / 255.0 <= 0.04045 ? code / 255.0 / 12.92 : std::pow((code / 255.0 + 0.055) / 1.055, 2.4);
    CAPTURE(code);
    CHECK(encode_channel(float(lin), Encoding::Srgb) == code);
    CHECK(decode_channel(std::uint8_t(code), Encoding::Srgb) == Approx(lin).epsilon(1e-6).margin(1e-9));
  }
  CHECK(encode_channel(-1.0f, Encoding::Srgb) == 0);
  CHECK(encode_channel(2.0f, Encoding::Srgb) == 255);
  CHECK(encode_channel(std::numeric_limits<float>::quiet_NaN(), Encoding::Srgb) == 0);
  CHECK(encode_channel(0.5f, Encoding::Raw) == 128);
  CHECK(encode_channel(0.5f, Encoding::Srgb) == 188);
  CHECK(linear_to_srgb(srgb_to_linear(0.3f)) == Approx(0.3f));
}

TEST_CASE("color: the resolve of samples that all hold one code gives that code", "[renderer][color][msaa]") {
  // The rasterizer's resolve copies a pixel whose samples agree instead of averaging them
  // (detail/tile_kernel.h): exact for raw values, and for sRGB only if the average of k
  // equal decoded values, summed one after another as resolve sums them, encodes back to
  // the code. Checked for every code and every sample count.
  for (int k : {4, 8}) {
    for (int code = 0; code < 256; ++code) {
      float sum = 0;
      for (int s = 0; s < k; ++s) sum += decode_channel(std::uint8_t(code), Encoding::Srgb);
      CAPTURE(k, code);
      CHECK(encode_channel(sum / float(k), Encoding::Srgb) == code);
    }
  }
}

TEST_CASE("texture: nearest and bilinear sampling, wrapping, rows upside down", "[renderer][texture]") {
  Image img(2, 2);  // top row red, green; bottom row blue, white
  const std::uint8_t px[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
  std::memcpy(img.rgba.data(), px, sizeof px);
  const Texture tex(img, Encoding::Raw);
  CHECK(tex.sample({0.25f, 0.75f}, Filter::Nearest) == Vec3f{1, 0, 0});  // v up: the top row
  CHECK(tex.sample({0.25f, 0.25f}, Filter::Nearest) == Vec3f{0, 0, 1});
  CHECK(tex.sample({1.25f, -0.25f}, Filter::Nearest) == Vec3f{1, 0, 0});  // repeats: v = -0.25 is 0.75
  const Vec3f mid = tex.sample({0.5f, 0.5f}, Filter::Bilinear);  // all four equally
  CHECK(mid.x == Approx(0.5f));
  CHECK(mid.y == Approx(0.5f));
  CHECK(mid.z == Approx(0.5f));
  CHECK(tex.sample({0.25f, 0.75f}, Filter::Bilinear) == Vec3f{1, 0, 0});  // at a texel centre
  // From a file through OpenImageIO, sRGB-decoded: code 188 is linear 0.5 to within a step.
  Image grey(1, 1);
  grey.rgba = {188, 188, 188, 255};
  const auto path = temp_dir() / "grey.png";
  write_png(path, grey);
  CHECK(Texture::load(path).sample({0.5f, 0.5f}, Filter::Nearest).x == Approx(0.5f).epsilon(0.01));
  CHECK(Texture::load(path, Encoding::Raw).sample({0.5f, 0.5f}, Filter::Nearest).x == Approx(188 / 255.0f));
  CHECK_THROWS_WITH(Texture::load(temp_dir() / "absent.png"), Catch::Contains("absent.png: no such file"));
}

TEST_CASE("read_float_image: an OpenEXR's data and display windows are kept", "[image][windows]") {
  const auto windows = [](const std::string& name) {
    const FloatImage img = read_float_image(std::filesystem::path(KAITEN_TEST_DATA_DIR) / "data" / "windows" / name);
    return std::pair{img.data_window(), img.display_window()};
  };
  CHECK(windows("base.exr") == std::pair{ImageWindow{0, 0, 8, 8}, ImageWindow{0, 0, 8, 8}});
  CHECK(windows("origin.exr") == std::pair{ImageWindow{20, 10, 8, 8}, ImageWindow{0, 0, 8, 8}});
  CHECK(windows("display.exr") == std::pair{ImageWindow{0, 0, 8, 8}, ImageWindow{0, 0, 16, 16}});
  CHECK(windows("moved.exr") == std::pair{ImageWindow{20, 10, 8, 8}, ImageWindow{20, 10, 8, 8}});
  CHECK(windows("cropped.exr") == std::pair{ImageWindow{0, 0, 6, 8}, ImageWindow{0, 0, 8, 8}});
  CHECK(to_string(ImageWindow{-4, 3, 8, 6}) == "8x6-4+3");
  CHECK(to_float_image(Image(3, 2)).display_window() == ImageWindow{0, 0, 3, 2});  // no window of its own
}

TEST_CASE("image: a smaller copy weights colours by alpha, so clear pixels lend it none of theirs", "[renderer][image][alpha]") {
  Image img(2, 1);
  const std::uint8_t red[4] = {255, 0, 0, 255}, clear_black[4] = {0, 0, 0, 0};
  std::copy(red, red + 4, img.pixel(0, 0)), std::copy(clear_black, clear_black + 4, img.pixel(1, 0));
  const Image one = downscale(img, 1, 1, Encoding::Srgb);
  CHECK((one.pixel(0, 0)[0] == 255 && one.pixel(0, 0)[1] == 0 && int(one.pixel(0, 0)[3]) == 128));
  // Opaque: the linear-light average, as it was.
  img.pixel(1, 0)[3] = 255;
  const Image grey = downscale(img, 1, 1, Encoding::Srgb);
  CHECK((int(grey.pixel(0, 0)[0]) == int(encode_channel(0.5f, Encoding::Srgb)) && grey.pixel(0, 0)[3] == 255));
}
