// The rasterizer as a reference: watertight, top-left fill rule, MSAA coverage, clipping,
// perspective-correct interpolation, depth, culling, determinism, and bad input.
#include "renderer/render_support.h"

using namespace kaiten;
using test::pixel_camera;

namespace {

// Every sample is covered at most once, and exactly once where inside(x, y) says the
// sample is safely inside the union. Reports the first failure with its position.
template <class Inside>
void check_partition(const std::vector<std::uint16_t>& counts, int w, int h, int ns, Inside&& inside) {
  const auto pattern = sample_pattern(ns);
  std::size_t inside_samples = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int s = 0; s < ns; ++s) {
        const int c = counts[(std::size_t(y) * w + x) * ns + s];
        const double sx = x + 0.5 + pattern[s][0] / 16.0, sy = y + 0.5 + pattern[s][1] / 16.0;
        if (c > 1) FAIL("sample (" << x << ", " << y << ", " << s << ") covered " << c << " times");
        if (inside(sx, sy)) {
          ++inside_samples;
          if (c != 1) FAIL("sample (" << x << ", " << y << ", " << s << ") inside but covered " << c << " times");
        }
      }
  CHECK(inside_samples > 0);
}

// A convex polygon as a fan around an inner point; the points wind counter-clockwise on
// the y-down screen when `ccw` (so either orientation is exercised).
struct Fan {
  Vec2f centre;
  std::vector<Vec2f> ring;
};

Fan random_fan(test::Rng& rng, float cx, float cy, float radius, int n) {
  Fan f{{cx, cy}, {}};
  // Angles spread so no gap reaches 180° (n >= 4): the centre stays inside the polygon.
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(2 * pi<double> * (i + rng.uniform(0, 0.8)) / n);
  for (double a : angles) {
    // Snap to the 1/256 grid so edges pass exactly through pixel centres at times.
    const auto snap = [](double v) { return float(std::round(v * 256) / 256); };
    f.ring.push_back({snap(cx + radius * std::cos(a)), snap(cy + radius * std::sin(a))});
  }
  return f;
}

bool inside_convex(const Fan& f, double x, double y, double margin) {
  // Inside a polygon whose ring is sorted by angle around the centre: on the inner side of
  // every edge by at least `margin` pixels.
  for (std::size_t i = 0; i < f.ring.size(); ++i) {
    const Vec2f a = f.ring[i], b = f.ring[(i + 1) % f.ring.size()];
    const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
    if (len == 0) continue;
    const double side = (ex * (y - a.y) - ey * (x - a.x)) / len;  // > 0 on the centre's side (angles increase)
    if (side < margin) return false;
  }
  return true;
}

Mesh fan_mesh(const Fan& f, Vec2f shift) {
  std::vector<Vec3f> pts{{f.centre.x + shift.x, f.centre.y + shift.y, 0}};
  for (const Vec2f& p : f.ring) pts.push_back({p.x + shift.x, p.y + shift.y, 0});
  std::vector<std::array<std::uint32_t, 3>> tris;
  const auto n = std::uint32_t(f.ring.size());
  for (std::uint32_t i = 0; i < n; ++i) tris.push_back({0, 1 + i, 1 + (i + 1) % n});
  return test::mesh_from(std::move(pts), std::move(tris));
}

}  // namespace

TEST_CASE("raster: random fans are watertight, for shifts of 1/16 pixel", "[renderer][raster][watertight]") {
  test::Rng rng(7);
  const int w = 128, h = 128;
  for (int samples : {1, 4, 8}) {
    Renderer r(test::settings(w, h, samples, 2));
    for (int trial = 0; trial < 12; ++trial) {
      // Centre on a pixel centre or a pixel corner: many edges then meet at a sample.
      const float cx = float(rng.integer(40, 88)) + (trial % 2 ? 0.5f : 0.0f);
      const float cy = float(rng.integer(40, 88)) + (trial % 2 ? 0.5f : 0.0f);
      const Fan fan = random_fan(rng, cx, cy, float(rng.uniform(5, 38)), rng.integer(4, 40));
      for (const Vec2f shift : {Vec2f{0, 0}, Vec2f{1 / 16.f, 0}, Vec2f{-1 / 16.f, 0}, Vec2f{0, 1 / 16.f},
                                Vec2f{0, -1 / 16.f}, Vec2f{1 / 16.f, -1 / 16.f}}) {
        CAPTURE(samples, trial, shift.x, shift.y);
        const Mesh mesh = fan_mesh(fan, shift);
        const DrawItem item = test::unlit(mesh);
        Fan shifted = fan;
        for (auto& p : shifted.ring) p = p + shift;
        check_partition(r.coverage_counts(pixel_camera(w, h), std::span(&item, 1)), w, h, samples,
                        [&](double x, double y) { return inside_convex(shifted, x, y, 1e-3); });
      }
    }
  }
}

TEST_CASE("raster: a jittered mesh of 100k triangles is watertight", "[renderer][raster][watertight]") {
  test::Rng rng(11);
  const int w = 512, h = 512, cells = 224;  // 2 * 224^2 = 100,352 triangles
  const float x0 = 16, y0 = 16, size = 480;
  std::vector<Vec3f> pts;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const bool border = i == 0 || j == 0 || i == cells || j == cells;
      // +-0.15 of a cell: enough to put vertices anywhere on the sub-pixel grid, too little
      // to fold a triangle over.
      const float jx = border ? 0 : float(rng.uniform(-0.15, 0.15)), jy = border ? 0 : float(rng.uniform(-0.15, 0.15));
      const float step = size / cells;
      pts.push_back({x0 + (float(i) + jx) * step, y0 + (float(j) + jy) * step, 0});
    }
  std::vector<std::array<std::uint32_t, 3>> tris;
  const auto at = [&](int i, int j) { return std::uint32_t(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      // Alternate the diagonal, and mix windings: culling is off, both must cover.
      if ((i + j) % 2) {
        tris.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        tris.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      } else {
        tris.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        tris.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  const Mesh mesh = test::mesh_from(std::move(pts), std::move(tris));
  REQUIRE(mesh.triangle_count() >= 100000);
  const DrawItem item = test::unlit(mesh);
  for (int samples : {1, 4}) {
    CAPTURE(samples);
    Renderer r(test::settings(w, h, samples, 2));
    check_partition(r.coverage_counts(pixel_camera(w, h), std::span(&item, 1)), w, h, samples, [&](double x, double y) {
      return x > x0 + 1e-3 && x < x0 + size - 1e-3 && y > y0 + 1e-3 && y < y0 + size - 1e-3;
    });
  }
}

namespace {
// Which pixels of an 8x8 one-sample image a mesh covers, as rows of '#' and '.'.
std::vector<std::string> coverage_picture(const Mesh& mesh) {
  Renderer r(test::settings(8, 8));
  const DrawItem item = test::unlit(mesh);
  const auto counts = r.coverage_counts(pixel_camera(8, 8), std::span(&item, 1));
  std::vector<std::string> rows(8, std::string(8, '.'));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const int c = counts[std::size_t(y) * 8 + x];
      rows[y][x] = c == 0 ? '.' : (c == 1 ? '#' : char('0' + c));
    }
  return rows;
}
Mesh quad(float x0, float y0, float x1, float y1) {
  return test::mesh_from({{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}, {{0, 1, 2}, {0, 2, 3}});
}
}  // namespace

TEST_CASE("raster: top-left fill rule on an 8x8 image", "[renderer][raster][fill-rule]") {
  // A square whose edges run exactly through pixel centres: left and top edges are in,
  // right and bottom edges out, the shared diagonal counts once.
  CHECK(coverage_picture(quad(2.5f, 2.5f, 6.5f, 6.5f)) == std::vector<std::string>{
            "........", "........", "..####..", "..####..", "..####..", "..####..", "........", "........"});
  // Pixel-aligned square: centres strictly inside.
  CHECK(coverage_picture(quad(1, 1, 3, 4)) == std::vector<std::string>{
            "........", ".##.....", ".##.....", ".##.....", "........", "........", "........", "........"});
  // A triangle whose hypotenuse passes through centres: (0.5,0.5) (4.5,0.5) (0.5,4.5).
  // Left edge x = 0.5 in, top edge y = 0.5 in, the diagonal (a right edge) out.
  CHECK(coverage_picture(test::mesh_from({{0.5f, 0.5f, 0}, {4.5f, 0.5f, 0}, {0.5f, 4.5f, 0}}, {{0, 1, 2}})) ==
        std::vector<std::string>{"####....", "###.....", "##......", "#.......", "........", "........", "........",
                                 "........"});
}

TEST_CASE("raster: the two halves of a square meet without gaps or overlaps", "[renderer][raster][fill-rule]") {
  const auto rows = coverage_picture(test::mesh_from(
      {{4.5f, 0.5f, 0}, {4.5f, 4.5f, 0}, {0.5f, 4.5f, 0}, {0.5f, 0.5f, 0}}, {{0, 1, 2}, {0, 2, 3}}));
  CHECK(rows == std::vector<std::string>{"####....", "####....", "####....", "####....", "........", "........",
                                         "........", "........"});
  // The lower half alone: its diagonal is a top-left edge, so the centres on it are in.
  const auto lower = coverage_picture(test::mesh_from({{4.5f, 0.5f, 0}, {4.5f, 4.5f, 0}, {0.5f, 4.5f, 0}}, {{0, 1, 2}}));
  CHECK(lower == std::vector<std::string>{"........", "...#....", "..##....", ".###....", "........", "........",
                                          "........", "........"});
}

TEST_CASE("raster: MSAA coverage counts at the standard sample positions", "[renderer][raster][msaa]") {
  for (int samples : {4, 8}) {
    CAPTURE(samples);
    Renderer r(test::settings(8, 8, samples));
    // Covers x < 4.5: pixel 4 has exactly its samples with a negative x offset.
    const Mesh m = quad(0, 0, 4.5f, 8);
    const DrawItem item = test::unlit(m);
    const auto counts = r.coverage_counts(pixel_camera(8, 8), std::span(&item, 1));
    const auto pattern = sample_pattern(samples);
    int expected = 0;
    for (const auto& p : pattern) expected += p[0] < 0;
    for (int y = 0; y < 8; ++y) {
      int covered = 0;
      for (int s = 0; s < samples; ++s) covered += counts[(std::size_t(y) * 8 + 4) * samples + s];
      CHECK(covered == expected);
      for (int s = 0; s < samples; ++s) {
        CHECK(counts[(std::size_t(y) * 8 + 3) * samples + s] == 1);  // fully inside
        CHECK(counts[(std::size_t(y) * 8 + 5) * samples + s] == 0);  // fully outside
      }
    }
  }
  const auto four = sample_pattern(4);
  CHECK(four[0] == std::array<int, 2>{-2, -6});  // D3D's 4x pattern
  CHECK(sample_pattern(8).size() == 8);
}

namespace {
Camera forward_camera(int w, int h) {
  return Camera::perspective({0, 1, 0}, {0, 1, -1}, {0, 1, 0}, radians(90.0f), float(w) / float(h), 0.1f, 100.0f);
}
}  // namespace

TEST_CASE("raster: a ground plane crossing the near plane and reaching behind the eye", "[renderer][raster][clip]") {
  // y = 0, from z = +50 (behind the eye) to z = -50, eye at height 1 looking down -Z.
  const Mesh ground = test::mesh_from({{-50, 0, 50}, {50, 0, 50}, {50, 0, -50}, {-50, 0, -50}}, {{0, 1, 2}, {0, 2, 3}});
  const int w = 64, h = 64;
  Renderer r(test::settings(w, h));
  const DrawItem item = test::unlit(ground);
  const auto counts = r.coverage_counts(forward_camera(w, h), std::span(&item, 1));
  CHECK(r.stats().clipped == 2);
  // The horizon is at the middle row (looking level). The far edge z = -50 is 1/50 below
  // it: 32 * (1/50) = 0.64 px. Rows well below are covered once, rows above not at all.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      CAPTURE(x, y);
      const int c = counts[std::size_t(y) * w + x];
      if (y >= 34) REQUIRE(c == 1);
      if (y <= 31) REQUIRE(c == 0);
    }
}

TEST_CASE("raster: a triangle entirely behind the eye draws nothing", "[renderer][raster][clip]") {
  const Mesh behind = test::mesh_from({{-1, 0, 5}, {1, 0, 5}, {0, 2, 5}}, {{0, 1, 2}});
  Renderer r(test::settings(32, 32));
  const DrawItem item = test::unlit(behind);
  const auto counts = r.coverage_counts(forward_camera(32, 32), std::span(&item, 1));
  CHECK(std::count(counts.begin(), counts.end(), 0) == 32 * 32);
  CHECK(r.stats().rejected + r.stats().clipped >= 1);
}

TEST_CASE("raster: triangles far outside the viewport cover it exactly once", "[renderer][raster][clip]") {
  const int w = 64, h = 64;
  Renderer r(test::settings(w, h, 4));
  for (float extent : {1e3f, 1e5f, 1e7f}) {
    CAPTURE(extent);
    // Two triangles meeting along a diagonal far beyond the guard band.
    // The shared diagonal y = x runs through the viewport, exactly through pixel centres.
    const Mesh big = test::mesh_from({{-extent, -extent, 0}, {extent, -extent, 0}, {extent, extent, 0}, {-extent, extent, 0}},
                                     {{0, 1, 2}, {0, 2, 3}});
    const DrawItem item = test::unlit(big);
    const auto counts = r.coverage_counts(pixel_camera(w, h), std::span(&item, 1));
    CHECK(std::count(counts.begin(), counts.end(), 1) == w * h * 4);
  }
}

TEST_CASE("raster: perspective-correct interpolation on a slanted plane", "[renderer][raster][interpolation]") {
  // A plane x in [-1, 1], z from -1 to -9 (receding), y = -1; the red channel carries the
  // depth coordinate u = (-z - 1) / 8 in [0, 1], interpolated like any attribute.
  Mesh plane = test::mesh_from({{-1, -1, -1}, {1, -1, -1}, {1, -1, -9}, {-1, -1, -9}}, {{0, 1, 2}, {0, 2, 3}});
  plane.colors = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  DrawItem item = test::unlit(plane);
  item.material.vertex_colors = true;
  const int w = 128, h = 128;
  const float fovy = radians(60.0f);
  const Camera cam = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, fovy, 1.0f, 0.5f, 50.0f);
  Renderer r(test::settings(w, h));
  Image img;
  r.render(cam, {}, std::span(&item, 1), img);
  int checked = 0;
  double worst = 0;
  const double t = std::tan(double(fovy) / 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // The ray through the pixel centre hits y = -1 at depth d = 1 / (-ndc_y tan).
      const double ndc_x = (x + 0.5) / w * 2 - 1, ndc_y = 1 - (y + 0.5) / h * 2;
      if (ndc_y >= -0.05) continue;
      const double d = 1 / (-ndc_y * t), px = ndc_x * t * d;
      if (d < 1.02 || d > 8.98 || std::abs(px) > 0.98) continue;  // stay off the edges
      const double u = (d - 1) / 8;
      const double got = img.pixel(x, y)[0];
      worst = std::max(worst, std::abs(got - u * 255));
      ++checked;
    }
  INFO("worst difference from the analytic value, in 8-bit steps: " << worst);
  CHECK(checked > 2000);
  CHECK(worst <= 0.51);  // the rounding of the 8-bit value, and nothing more
}

TEST_CASE("raster: depth test keeps the nearer surface in either drawing order", "[renderer][raster][depth]") {
  const Mesh near_quad = test::mesh_from({{-1, -1, -2}, {1, -1, -2}, {1, 1, -2}, {-1, 1, -2}}, {{0, 1, 2}, {0, 2, 3}});
  const Mesh far_quad = test::mesh_from({{-5, -5, -5}, {5, -5, -5}, {5, 5, -5}, {-5, 5, -5}}, {{0, 1, 2}, {0, 2, 3}});
  const Camera cam = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, radians(60.0f), 1.0f, 0.1f, 10.0f);
  Renderer r(test::settings(32, 32, 4));
  const std::array<DrawItem, 2> near_first{test::unlit(near_quad, {1, 0, 0}), test::unlit(far_quad, {0, 0, 1})};
  const std::array<DrawItem, 2> far_first{near_first[1], near_first[0]};
  Image a, b;
  r.render(cam, {}, near_first, a);
  r.render(cam, {}, far_first, b);
  CHECK(a == b);
  CHECK(a.pixel(16, 16)[0] == 255);  // red, the near quad, in the middle
  CHECK(a.pixel(16, 16)[2] == 0);
  CHECK(a.pixel(1, 16)[2] == 255);   // blue at the side, where only the far quad is
}

TEST_CASE("raster: back-face culling follows the winding", "[renderer][raster][cull]") {
  // Counter-clockwise as seen (y up in the world, the pixel camera flips y): in pixel
  // coordinates (y down) a front face runs clockwise.
  const Mesh front = test::mesh_from({{2, 2, 0}, {2, 6, 0}, {6, 2, 0}}, {{0, 2, 1}});
  const Mesh back = test::mesh_from({{2, 2, 0}, {2, 6, 0}, {6, 2, 0}}, {{0, 1, 2}});
  Renderer r(test::settings(8, 8));
  const auto covered = [&](const Mesh& m, Cull c) {
    const DrawItem item = test::unlit(m, {1, 1, 1}, c);
    Image img;
    r.render(pixel_camera(8, 8), {}, std::span(&item, 1), img);
    return img.pixel(3, 3)[0] == 255;
  };
  // The pixel camera mirrors y, so in world terms `front` is the clockwise one here:
  // whichever it is, exactly one of the two survives back-face culling.
  CHECK(covered(front, Cull::Back) != covered(back, Cull::Back));
  CHECK(covered(front, Cull::Front) != covered(back, Cull::Front));
  CHECK(covered(front, Cull::Back) != covered(front, Cull::Front));
  CHECK(covered(front, Cull::None));
  CHECK(covered(back, Cull::None));
  // Against a real camera: a counter-clockwise triangle facing the eye is a front face.
  const Mesh ccw = test::mesh_from({{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}}, {{0, 1, 2}});
  const Camera cam = Camera::perspective({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, radians(60.0f), 1.0f, 0.1f, 10.0f);
  Renderer r2(test::settings(16, 16));
  Image img;
  const DrawItem keep = test::unlit(ccw, {1, 1, 1}, Cull::Back);
  r2.render(cam, {}, std::span(&keep, 1), img);
  CHECK(img.pixel(8, 8)[0] == 255);
  CHECK(r2.stats().culled == 0);
  const DrawItem drop = test::unlit(ccw, {1, 1, 1}, Cull::Front);
  r2.render(cam, {}, std::span(&drop, 1), img);
  CHECK(img.pixel(8, 8)[0] == 0);
  CHECK(r2.stats().culled == 1);
}

TEST_CASE("raster: the same bytes for 1, 2 and 7 threads", "[renderer][raster][determinism]") {
  const Mesh torus = make_torus(1.0f, 0.4f, 64, 32);
  const Mesh cube = make_cube(0.5f);
  std::array<DrawItem, 2> items;
  items[0].mesh = &torus;
  items[0].world_from_model = model_matrix(Quatf::from_axis_angle({1, 0.3f, 0}, 0.8f));
  items[1].mesh = &cube;
  items[1].world_from_model = model_matrix(Quatf::from_axis_angle({0, 1, 0}, 0.5f), {0.8f, 0.6f, 0.5f});
  items[1].material.vertex_colors = true;
  items[1].material.base_color = {1, 1, 1};
  const Light light{};
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, radians(45.0f), 4.0f / 3.0f, 0.1f, 100.0f);
  std::vector<Image> images;
  for (int threads : {1, 2, 7}) {
    for (int samples : {1, 4}) {
      FrameSettings s = test::settings(320, 240, samples, threads);
      s.encoding = Encoding::Srgb;
      Renderer r(s);
      Image img;
      r.render(cam, std::span(&light, 1), items, img);
      images.push_back(img);
      Image again;
      r.render(cam, std::span(&light, 1), items, again);
      CHECK(again == img);  // and on every run
    }
  }
  CHECK(images[0] == images[2]);
  CHECK(images[0] == images[4]);
  CHECK(images[1] == images[3]);
  CHECK(images[1] == images[5]);
  CHECK(images[0] != images[1]);
  // A mesh big enough that the triangle chunks' size depends on the thread count (setup.cpp):
  // one thread cuts 262,144 triangles into chunks of 4,097, seven into chunks of 2,048.
  const Mesh big = make_torus(1.0f, 0.4f, 512, 256);
  DrawItem item = items[0];
  item.mesh = &big;
  Image one, seven;
  Renderer(test::settings(320, 240, 1, 1)).render(cam, std::span(&light, 1), std::span(&item, 1), one);
  Renderer(test::settings(320, 240, 1, 7)).render(cam, std::span(&light, 1), std::span(&item, 1), seven);
  CHECK(one == seven);
}

TEST_CASE("raster: the stage profile draws the frame render draws and times every stage", "[renderer][raster][profile]") {
  const Mesh torus = make_torus(1.0f, 0.4f, 64, 32);
  DrawItem item;
  item.mesh = &torus;
  item.world_from_model = model_matrix(Quatf::from_axis_angle({1, 0.3f, 0}, 0.8f));
  item.material.shading = Shading::Phong;
  const Light light{};
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, radians(45.0f), 4.0f / 3.0f, 0.1f, 100.0f);
  for (int samples : {1, 4, 8}) {
    CAPTURE(samples);
    FrameSettings s = test::settings(320, 240, samples, 1);
    s.keep_depth = true;
    Renderer drawn(s), profiled(s);
    Image expected, actual;
    drawn.render(cam, std::span(&light, 1), std::span(&item, 1), expected);
    const StageTimes t = profiled.profile(cam, std::span(&light, 1), std::span(&item, 1), actual);
    CHECK(actual == expected);
    CHECK(profiled.depth() == drawn.depth());
    for (double ms : {t.transform, t.setup, t.coverage, t.shading, t.resolve}) {
      CHECK(ms >= 0);
      CHECK(ms < 10000);
    }
    CHECK(t.coverage > 0);  // 2,000 visible triangles take some time to cover
    CHECK(t.setup > 0);
  }
}

TEST_CASE("raster: degenerate, non-finite and empty input draw nothing and do not crash", "[renderer][raster][errors]") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Mesh bad = test::mesh_from({{1, 1, 0}, {5, 5, 0}, {3, 3, 0},    // collinear
                                    {2, 2, 0}, {2, 2, 0}, {2, 2, 0},    // one point
                                    {nan, 1, 0}, {5, 1, 0}, {3, 6, 0},  // NaN
                                    {inf, 1, 0}, {5, 1, 0}, {3, 6, 0},  // Inf
                                    {1, -inf, 0}, {5, 1, 0}, {3, 6, 0}},
                                   {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}, {12, 13, 14}});
  Renderer r(test::settings(8, 8, 4));
  const DrawItem item = test::unlit(bad);
  Image img;
  r.render(pixel_camera(8, 8), {}, std::span(&item, 1), img);
  CHECK(std::all_of(img.rgba.begin(), img.rgba.end(), [i = 0](std::uint8_t v) mutable { return (i++ % 4 == 3) ? v == 255 : v == 0; }));
  CHECK(r.stats().culled == 2);
  CHECK(r.stats().rejected == 3);
  const Mesh empty;
  const DrawItem none = test::unlit(empty);
  r.render(pixel_camera(8, 8), {}, std::span(&none, 1), img);
  CHECK(img.pixel(4, 4)[0] == 0);
  r.render(pixel_camera(8, 8), {}, {}, img);  // no items at all
  CHECK(img.width == 8);
}

TEST_CASE("raster: absurd settings are refused with a message", "[renderer][raster][errors]") {
  const auto message = [](FrameSettings s) { return test::error_message<std::invalid_argument>([&] { Renderer r(s); }); };
  CHECK_THAT(message(test::settings(0, 0)), Catch::Contains("0x0") && Catch::Contains("at least 1"));
  CHECK_THAT(message(test::settings(100000, 100000)), Catch::Contains("100000x100000") && Catch::Contains("16384"));
  CHECK_THAT(message(test::settings(-5, 10)), Catch::Contains("-5x10"));
  CHECK_THAT(message(test::settings(8, 8, 3)), Catch::Contains("samples 3"));
  FrameSettings s = test::settings(8, 8);
  s.background.x = std::numeric_limits<float>::quiet_NaN();
  CHECK_THAT(message(s), Catch::Contains("background"));
  // A mesh whose triangle points past its vertices is an error, not a crash.
  Mesh broken = test::mesh_from({{0, 0, 0}}, {{0, 1, 2}});
  Renderer r(test::settings(8, 8));
  const DrawItem item = test::unlit(broken);
  Image img;
  CHECK_THROWS_WITH(r.render(pixel_camera(8, 8), {}, std::span(&item, 1), img), Catch::Contains("uses vertex 1 of 1"));
}

TEST_CASE("raster: setup decides every triangle as it would alone, in groups of any size", "[renderer][raster][clip]") {
  // Setup decides eight triangles of an item at once (detail/setup_kernel.h) and the scalar
  // target one at a time. A seeded soup of every kind of triangle - in view, off screen,
  // behind the eye, crossing the near plane, back faces, between the samples, degenerate,
  // not finite - drawn as one item and as items of 1 to 13 triangles (groups cut
  // everywhere) gives the same image, depth and counts. The counts are the scalar
  // reference's (KAITEN_SIMD=scalar); ctest runs this case on every target.
  std::mt19937 rng(20);
  std::uniform_real_distribution<float> across(-1, 1), size(-9, 3.5f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Vec3f> points;
  for (int t = 0; t < 3000; ++t) {
    const Vec3f centre{24 * across(rng), 1 + 16 * across(rng), -15 + 25 * across(rng)};
    const float extent = std::exp(size(rng));  // 0.0001 to 33 units
    for (int k = 0; k < 3; ++k) points.push_back(centre + Vec3f{across(rng), across(rng), across(rng)} * extent);
    if (t % 7 == 3) points.back() = points[points.size() - 2];  // zero area
    if (t % 97 == 5) points.back().y = nan;
  }
  const auto triangles_of = [&](std::size_t first, std::size_t n) {
    std::vector<Vec3f> p(points.begin() + std::ptrdiff_t(3 * first), points.begin() + std::ptrdiff_t(3 * (first + n)));
    std::vector<std::array<std::uint32_t, 3>> tris;
    for (std::uint32_t i = 0; i < n; ++i) tris.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    return test::mesh_from(std::move(p), std::move(tris));
  };
  const Mesh whole = triangles_of(0, 3000);
  std::vector<Mesh> parts;
  for (std::size_t first = 0, i = 0; first < 3000; ++i) {
    const std::size_t n = std::min<std::size_t>(std::array{1, 3, 5, 8, 13}[i % 5], 3000 - first);
    parts.push_back(triangles_of(first, n));
    first += n;
  }
  const auto draw = [&](std::span<const Mesh> meshes, Image& img) {
    std::vector<DrawItem> items;
    for (const Mesh& m : meshes) items.push_back(test::unlit(m, {1, 1, 1}, Cull::Back));
    FrameSettings s = test::settings(96, 64, 4, 2);
    s.keep_depth = true;
    Renderer r(s);
    r.render(forward_camera(96, 64), {}, items, img);
    return std::pair(r.stats(), r.depth());
  };
  Image one, many;
  const auto [stats, depth] = draw(std::span(&whole, 1), one);
  const auto [part_stats, part_depth] = draw(parts, many);
  CHECK(one == many);
  CHECK(depth == part_depth);
  CHECK(std::count(depth.begin(), depth.end(), 1.0f) < std::ptrdiff_t(depth.size() / 2));  // most pixels drawn
  for (const RenderStats& s : {stats, part_stats}) {
    CHECK(s.triangles == 3000);
    CHECK(s.culled == 1187);
    CHECK(s.rejected == 1322);
    CHECK(s.clipped == 39);
    CHECK(s.rasterized == 523);
  }
}
