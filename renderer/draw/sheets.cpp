#include "sheets.h"


#include "figure.h"
#include "marks.h"
#include "math/metrics.h"

namespace kaiten {

namespace {

constexpr Vec3f kInk{0.012f, 0.012f, 0.015f};
constexpr Vec3f kBlue{0.10f, 0.32f, 0.80f}, kOrange{0.90f, 0.42f, 0.05f}, kGreen{0.10f, 0.55f, 0.25f},
    kRed{0.80f, 0.10f, 0.10f}, kPurple{0.50f, 0.20f, 0.70f};

TextStyle style(float size, Vec3f color = kInk, HAlign h = HAlign::Left, VAlign v = VAlign::Baseline) {
  TextStyle s;
  s.size = size, s.paint = {color, 1}, s.halign = h, s.valign = v;
  return s;
}

// Render a 3D scene into a panel and paste it; returns the view for marks on top.
View render_panel(Canvas& canvas, const Box& box, const Camera& camera, std::span<const DrawItem> items,
                  Renderer& renderer, Image& image, std::span<const Light> lights) {
  renderer.render(camera, lights, items, image);
  const int x = int(std::lround(box.x)), y = int(std::lround(box.y));
  canvas.blit(image, x, y, Encoding::Srgb);
  View v;
  v.camera = camera, v.x = x, v.y = y, v.width = image.width, v.height = image.height, v.depth = &renderer.depth();
  return v;
}

FrameSettings panel_settings(const Box& box) {
  FrameSettings s;
  s.width = int(std::lround(box.w)), s.height = int(std::lround(box.h));
  s.samples = 8, s.threads = 0, s.encoding = Encoding::Srgb;
  s.background = {0.93f, 0.94f, 0.96f};
  s.keep_depth = true;  // the marks are depth-tested against the scene
  return s;
}

void lines_panel(Canvas& c, const Typesetter& text, const Box& b) {
  const float x = b.x + 20, y = b.y + 24;
  // Widths 1, 2, 4, 8 with round caps, then the three caps and three joins.
  const float widths[4] = {1, 2, 4, 8};
  for (int i = 0; i < 4; ++i) {
    const Vec2f l[2] = {{x, y + float(i) * 22}, {x + 150, y + float(i) * 22 + 6}};
    c.stroke(l, solid_stroke(widths[i], kInk));
    text.draw(c, {x + 160, y + float(i) * 22 + 7}, std::to_string(int(widths[i])) + " px", style(12));
  }
  const char* caps[3] = {"butt", "round", "square"};
  for (int i = 0; i < 3; ++i) {
    const float cx = x + 245 + float(i) * 70;
    const Vec2f l[2] = {{cx, y}, {cx, y + 60}};
    c.stroke(l, solid_stroke(12, kBlue, 1, Cap(i)));
    const Vec2f guide[2] = {{cx - 12, y}, {cx + 12, y}};
    c.stroke(guide, solid_stroke(1, kRed, 1, Cap::Butt));
    text.draw(c, {cx, y + 84}, caps[i], style(12, kInk, HAlign::Center));
  }
  const char* joins[3] = {"round", "miter", "bevel"};
  for (int i = 0; i < 3; ++i) {
    const float jx = x + float(i) * 130, jy = y + 120;
    const Vec2f zig[4] = {{jx, jy + 60}, {jx + 30, jy}, {jx + 60, jy + 60}, {jx + 100, jy + 10}};
    Stroke s = solid_stroke(10, kGreen, 0.85f, Cap::Butt);
    s.join = Join(i);
    c.stroke(zig, s);
    text.draw(c, {jx + 50, jy + 84}, joins[i], style(12, kInk, HAlign::Center));
  }
  // Dashes, a 45° line, a filled polygon and rectangle, 2D arrows and an arc.
  Stroke dashed = solid_stroke(3, kPurple);
  dashed.dash = {14, 8}, dashed.cap = Cap::Butt;
  const Vec2f d[3] = {{x, y + 230}, {x + 180, y + 230}, {x + 260, y + 190}};
  c.stroke(d, dashed);
  const Vec2f diag[2] = {{x + 300, y + 240}, {x + 350, y + 290}};
  c.stroke(diag, solid_stroke(1, kInk));
  const Vec2f star[5] = {{x + 400, y + 120}, {x + 440, y + 210}, {x + 360, y + 150}, {x + 450, y + 150}, {x + 370, y + 210}};
  c.fill_polygon(star, {kOrange, 0.8f});
  c.fill_rect(x + 380, y + 230, 60, 24, {kBlue, 0.5f});
  arrow_2d(c, {x, y + 270}, {x + 150, y + 270}, solid_stroke(3, kRed), 14);
  arrow_2d(c, {x + 180, y + 290}, {x + 260, y + 250}, solid_stroke(2, kInk), 10);
  arc_2d(c, {x + 270, y + 300}, 22, 0.2f, 2.6f, solid_stroke(2.5f, kGreen), 10);
  c.fill_circle({x + 420, y + 285}, 6, {kRed, 1});
  c.fill_circle({x + 440, y + 285}, 3, {kInk, 1});
}

void scene_panel(Canvas& c, const Typesetter& text, const Box& b) {
  const Mesh cube = make_cube(0.55f), sphere = make_uv_sphere(0.45f, 18, 9);
  const Quatf q = Quatf::from_axis_angle(normalize(Vec3f{1, 1, 0.3f}), radians(35.0f));
  std::array<DrawItem, 1> items;
  items[0].mesh = &cube;
  items[0].world_from_model = model_matrix(q);
  items[0].material.vertex_colors = true, items[0].material.base_color = {1, 1, 1};
  const Light light{Light::Kind::Directional, {0.3f, 0.8f, 0.6f}, {1, 1, 1}};
  Renderer r(panel_settings(b));
  Image img;
  const Camera cam = Camera::perspective({2.6f, 1.9f, 3.4f}, {0, 0, 0}, {0, 1, 0}, radians(40.0f), b.w / b.h, 0.1f, 50.0f);
  const View v = render_panel(c, b, cam, items, r, img, std::span(&light, 1));
  axes_3d(c, v, text, {0, 0, 0}, 1.25f, 5, 2.0f, DepthMode::Tested);  // world axes through the cube
  // The rotation axis n through the cube, depth-tested: it goes in and comes out.
  const auto aa = to_axis_angle(q);
  const Mark3D axis = mark_3d(solid_stroke(3, kInk), DepthMode::Tested, 0.25f);
  arrow_3d(c, v, aa.axis * -1.3f, aa.axis * 1.35f, axis, 14);
  label_3d(c, v, text, aa.axis * 1.45f, "n", style(18, kInk, HAlign::Center, VAlign::Middle));
  // The arc between two vectors with its angle, and a great circle of a wire sphere.
  const Vec3f from{1, 0, 0}, to = rotate(Quatf::from_axis_angle({0, 1, 0}, radians(-70.0f)), from);
  const Vec3f mid = arc_3d(c, v, {0, -0.9f, 0}, from, to, 0.8f, mark_3d(solid_stroke(2.5f, kOrange), DepthMode::OnTop), 11);
  const Vec3f base{0, -0.9f, 0};
  label_3d(c, v, text, base + (mid - base) * 1.3f, "\\theta = 70\\circ", style(15, kOrange, HAlign::Center, VAlign::Middle));
  arrow_3d(c, v, base, base + from, mark_3d(solid_stroke(2.5f, kBlue), DepthMode::OnTop), 11);
  arrow_3d(c, v, base, base + to, mark_3d(solid_stroke(2.5f, kBlue), DepthMode::OnTop), 11);
  label_3d(c, v, text, base + from * 1.1f, "r", style(16, kBlue, HAlign::Left, VAlign::Middle));
  label_3d(c, v, text, base + to * 1.12f, "r'", style(16, kBlue, HAlign::Left, VAlign::Middle));
  const Mat4f sphere_at = Mat4f::translation({0.9f, 0.75f, -1.1f});
  wireframe_3d(c, v, sphere, sphere_at, mark_3d(solid_stroke(1, {0.35f, 0.35f, 0.45f}), DepthMode::OnTop));
  circle_3d(c, v, {0.9f, 0.75f, -1.1f}, {0.2f, 1, 0.4f}, 0.45f, mark_3d(solid_stroke(2.5f, kRed), DepthMode::OnTop));
  point_3d(c, v, {0.9f, 0.75f, -1.1f}, 4, {kRed, 1}, DepthMode::OnTop);
}

void trail_panel(Canvas& c, const Typesetter& text, const Box& b) {
  const Mesh arrow = make_arrow(1.2f, 0.06f, 0.16f, 0.35f, 24);
  const Camera cam = Camera::perspective({0, 0.6f, 4.2f}, {0, 0.2f, 0}, {0, 1, 0}, radians(40.0f), b.w / b.h, 0.1f, 50.0f);
  const Light light{Light::Kind::Directional, {0.3f, 0.8f, 0.6f}, {1, 1, 1}};
  const Quatf q0 = Quatf::from_axis_angle({0, 0, 1}, radians(75.0f)), q1 = Quatf::from_axis_angle(normalize(Vec3f{0.2f, 1, 0.3f}), radians(-150.0f));
  DrawItem item;
  item.mesh = &arrow;
  item.material.base_color = {0.85f, 0.45f, 0.15f};
  // Ghosts: earlier poses, faded, under the current frame.
  FrameSettings gs = panel_settings(b);
  gs.transparent = true;
  Renderer ghosts(gs);
  for (int k = 1; k <= 3; ++k) {
    item.world_from_model = model_matrix(slerp(q0, q1, 0.22f * float(k)));
    Image g;
    ghosts.render(cam, std::span(&light, 1), std::span(&item, 1), g);
    composite_ghost(c, g, int(std::lround(b.x)), int(std::lround(b.y)), Encoding::Srgb, 0.18f + 0.12f * float(k));
  }
  // The tip's trail over 120 frames of the slerp.
  Trail trail;
  for (int i = 0; i <= 120; ++i) trail.add(rotate(slerp(q0, q1, float(i) / 120 * 0.9f), Vec3f{0, 1.2f, 0}));
  item.world_from_model = model_matrix(slerp(q0, q1, 0.9f));
  FrameSettings s = panel_settings(b);
  s.transparent = true;
  Renderer r(s);
  Image img;
  r.render(cam, std::span(&light, 1), std::span(&item, 1), img);
  c.blit(img, int(std::lround(b.x)), int(std::lround(b.y)), Encoding::Srgb);
  View v;
  v.camera = cam, v.x = int(std::lround(b.x)), v.y = int(std::lround(b.y)), v.width = img.width, v.height = img.height;
  v.depth = &r.depth();
  trail.draw(c, v, mark_3d(solid_stroke(3.5f, kBlue), DepthMode::Tested, 0.3f), 0.05f);
  label_3d(c, v, text, trail.points().front(), "t = 0", style(13, kBlue, HAlign::Right, VAlign::Middle), {-8, 0});
  label_3d(c, v, text, trail.points().back(), "t = 0.9", style(13, kBlue, HAlign::Left, VAlign::Bottom), {6, -4});
}

void gimbal_panel(Canvas& c, const Typesetter& text, const Box& b) {
  const Camera cam = Camera::perspective({2.4f, 1.6f, 3.0f}, {0, 0, 0}, {0, 1, 0}, radians(38.0f), b.w / b.h, 0.1f, 50.0f);
  const Mesh cube = make_cube(0.28f);
  const auto conv = *EulerConvention::parse("intrinsic-YXZ");  // the fan: swing Y, tilt X, blades Z
  const Vec3f angles{radians(30.0f), radians(60.0f), radians(20.0f)};
  DrawItem item;
  item.mesh = &cube;
  item.world_from_model = model_matrix(from_euler(angles, conv));
  item.material.vertex_colors = true, item.material.base_color = {1, 1, 1};
  const Light light{Light::Kind::Directional, {0.3f, 0.8f, 0.6f}, {1, 1, 1}};
  Renderer r(panel_settings(b));
  Image img;
  const View v = render_panel(c, b, cam, std::span(&item, 1), r, img, std::span(&light, 1));
  const Quatf qy = Quatf::from_axis_angle({0, 1, 0}, angles.x), qx = Quatf::from_axis_angle({1, 0, 0}, angles.y),
              qz = Quatf::from_axis_angle({0, 0, 1}, angles.z);
  gimbal_rings(c, v, {0, 0, 0}, qy, qx, qz, Axis::Y, Axis::X, Axis::Z, 1.05f, 5);
  const auto g = gimbal_measure(angles, conv);
  char buf[96];
  std::snprintf(buf, sizeof buf, "tilt 60\\circ: %.0f\\circ from lock", degrees(g.distance));
  text.draw(c, {b.x + 12, b.y + b.h - 14}, buf, style(14));
  text.draw(c, {b.x + 12, b.y + 22}, "Y swing, X tilt, Z blades", style(14));
}

void plot_panel(Canvas& c, const Typesetter& text, const Box& b) {
  // Angular speed along Euler-angle interpolation against slerp, for the article's keys.
  const auto conv = *EulerConvention::parse("intrinsic-ZYX");
  const Vec3d e0{radians(0.0), radians(80.0), radians(0.0)}, e1{radians(90.0), radians(-20.0), radians(45.0)};
  const Quatd q0 = from_euler(e0, conv), q1 = from_euler(e1, conv);
  Series euler{"Euler-angle lerp", {}, solid_stroke(2.5f, kOrange)}, sl{"slerp", {}, solid_stroke(2.5f, kBlue)};
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double t0 = double(i) / n, t1 = double(i + 1) / n, tm = (t0 + t1) / 2;
    euler.points.push_back({tm, degrees(angle_between(from_euler(lerp_euler(e0, e1, t0), conv), from_euler(lerp_euler(e0, e1, t1), conv)) * n)});
    sl.points.push_back({tm, degrees(angle_between(slerp(q0, q1, t0), slerp(q0, q1, t1)) * n)});
  }
  Plot p;
  p.title = "angular speed, (0\\circ, 80\\circ, 0\\circ) \\to (90\\circ, -20\\circ, 45\\circ)";
  p.x_label = "t";
  p.y_label = "\\omega  (degrees per unit t)";
  p.series = {euler, sl};
  p.font_size = 13;
  p.x_range = std::array{0.0, 1.0};
  p.y_range = std::array{0.0, 180.0};
  draw_plot(c, text, b, p);
}

}  // namespace

Image mark_sheet() {
  const Typesetter text = Typesetter::standard();
  Canvas c(1500, 1000, {0.985f, 0.985f, 0.985f});
  const Layout l = Layout::grid(1500, 1000, 2, 3, 16, 16, 30, 40);
  const char* titles[6] = {"2D: widths, caps, joins, dashes, fills, arrows", "3D: axes, rotation axis n, arc \\theta, wireframe",
                           "trail of the tip and ghosts (slerp)", "gimbal rings: intrinsic-YXZ (30\\circ, 60\\circ, 20\\circ)",
                           "the complex plane: powers of i (Figs 2, 3)", "plot: Euler-angle lerp against slerp"};
  for (std::size_t i = 0; i < 6; ++i) draw_panel(c, text, l.content[i], l.title[i], titles[i]);
  lines_panel(c, text, l.content[0]);
  scene_panel(c, text, l.content[1]);
  trail_panel(c, text, l.content[2]);
  gimbal_panel(c, text, l.content[3]);
  draw_complex_plane(c, text, l.content[4]);
  plot_panel(c, text, l.content[5]);
  draw_caption(c, text, l.caption, "kaiten mark sheet: every mark, anti-aliased by exact coverage, composited in linear light");
  return c.to_image(Encoding::Srgb);
}

Image label_sheet(bool japanese) {
  const Typesetter text = Typesetter::standard();
  const bool cjk = japanese && !japanese_font_path().empty();
  Canvas c(900, cjk ? 640 : 560, {1, 1, 1});
  float y = 40;
  const auto line = [&](std::string_view s, float size, Vec3f color = kInk) {
    text.draw(c, {24, y}, s, style(size, color));
    y += size * 1.5f;
  };
  line("Latin: The quick brown fox jumps over the lazy dog. AVATAR Wa To", 20);
  line("Greek: \\alpha \\beta \\gamma \\delta \\theta \\phi \\omega  \\Theta \\Phi \\Omega  (θ as UTF-8)", 20);
  line("Subscripts: q_1 q_2 q_{tot} = q_3 q_2 q_1   r_\\parallel + r_\\perp", 22, kBlue);
  line("Superscripts: q^{-1} = conj(q) / |q|^2   i^2 = j^2 = k^2 = ijk = -1", 22, kBlue);
  line("Half angles: q = (cos \\theta/2, sin \\theta/2 n)", 22, kGreen);
  for (float size : {10.0f, 13.0f, 16.0f, 24.0f, 32.0f}) {
    text.draw(c, {24, y}, std::to_string(int(size)) + " px: slerp", style(size));
    y += size * 1.35f;
  }
  if (cjk) {
    y += 10;
    line("日本語: 回れクォータニオン — 四元数とジンバルロック", 24, kRed);
    line("球面線形補間 (slerp) と オイラー角", 20, kRed);
  }
  // Anchors around a cross, and rotated text.
  const Vec2f at{600, 480};
  const Vec2f h[2] = {{at.x - 150, at.y}, {at.x + 150, at.y}}, v[2] = {{at.x, at.y - 60}, {at.x, at.y + 60}};
  c.stroke(h, solid_stroke(1, kRed)), c.stroke(v, solid_stroke(1, kRed));
  text.draw(c, at, "left/baseline", style(14, kInk, HAlign::Left, VAlign::Baseline));
  text.draw(c, at, "right/top", style(14, kInk, HAlign::Right, VAlign::Top));
  text.draw(c, {at.x, at.y - 40}, "centre/middle", style(14, kInk, HAlign::Center, VAlign::Middle));
  text.draw(c, {at.x, at.y + 45}, "centre/bottom", style(14, kInk, HAlign::Center, VAlign::Bottom));
  for (int k = 0; k < 4; ++k) {
    TextStyle s = style(15, kPurple, HAlign::Left, VAlign::Middle);
    s.angle = radians(float(k) * 30.0f);
    text.draw(c, {110, cjk ? 580.0f : 520.0f}, "  rotated " + std::to_string(k * 30) + "\\circ", s);
  }
  TextStyle up = style(16, kInk, HAlign::Center, VAlign::Middle);
  up.angle = pi<float> / 2;
  text.draw(c, {860, 440}, "axis label, 90\\circ", up);
  return c.to_image(Encoding::Srgb);
}

}  // namespace kaiten
