#include "frame.h"

#include <cmath>
#include <map>
#include <optional>

#include "load.h"
#include "renderer/draw/figure.h"
#include "renderer/draw/marks.h"
#include "tracks.h"

namespace kaiten::scenes {

namespace {

Vec3f to_f(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }
Mat4f to_f(const Mat4d& m) {
  Mat4f f;
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t r = 0; r < 4; ++r) f.cols[c][r] = float(m.cols[c][r]);
  return f;
}
Vec3d transform_point(const Mat4d& m, const Vec3d& p) {
  const Vec4d v = m * Vec4d{p.x, p.y, p.z, 1};
  return {v.x, v.y, v.z};
}

// A point of an overlay where its object puts it, then dropped onto the plane through the
// object's origin with unit normal `onto` (zero: left where it is).
Vec3d placed(const Mat4d& frame_of, const Vec3d& p, const Vec3d& onto) {
  const Vec3d w = transform_point(frame_of, p);
  if (onto == Vec3d{0, 0, 0}) return w;
  return w - onto * dot(w - transform_point(frame_of, {0, 0, 0}), onto);
}

Camera camera_for(const CameraSpec& c, float aspect) {
  return c.orthographic ? Camera::orthographic(to_f(c.eye), to_f(c.target), to_f(c.up), float(c.half_height), aspect, float(c.near), float(c.far))
                        : Camera::perspective(to_f(c.eye), to_f(c.target), to_f(c.up), float(c.fov), aspect, float(c.near), float(c.far));
}

}  // namespace

struct FrameRenderer::Impl {
  const Scene& scene;
  Layout layout;
  bool bare = false;  // one untitled panel, no caption: it fills the canvas
  Typesetter text = Typesetter::standard();
  std::vector<Renderer> renderers;  // one a panel, sized to it
  std::vector<Image> panel_images;
  std::vector<std::optional<Plot>> plots;                                 // a plot panel's whole curves
  std::map<const Overlay*, std::vector<std::pair<double, Vec3f>>> trails;  // a trail's whole path, with t

  float px(float v) const { return float(v * scene.pixel_scale); }  // a size in pixels, at the scene's scale

  Impl(const Scene& s, int threads) : scene(s) {
    bare = s.panels.size() == 1 && s.panels[0].title.empty() && s.caption.empty();
    if (bare) {
      layout.content = {{0, 0, float(s.width), float(s.height)}};
      layout.title = {{0, 0, 0, 0}};
    } else {
      const bool titles = std::any_of(s.panels.begin(), s.panels.end(), [](const Panel& p) { return !p.title.empty(); });
      try {
        layout = Layout::grid(s.width, s.height, s.rows, s.cols, px(16), px(16), titles ? px(34) : 0, s.caption.empty() ? 0 : px(44));
      } catch (const std::invalid_argument& e) {
        throw SceneError(s.file.string() + ": " + e.what() + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) + ")");
      }
    }
    if (bare && s.panels[0].kind != PanelKind::View) bare = false;  // plots and planes are drawn on a canvas
    if (!bare && layout.content.size() < s.panels.size()) {
      const bool titles = std::any_of(s.panels.begin(), s.panels.end(), [](const Panel& p) { return !p.title.empty(); });
      layout = Layout::grid(s.width, s.height, s.rows, s.cols, px(16), px(16), titles ? px(34) : 0, s.caption.empty() ? 0 : px(44));
    }
    for (std::size_t i = 0; i < s.panels.size(); ++i) {
      const Box& b = layout.content[i];
      FrameSettings fs;
      fs.width = std::max(1, int(std::lround(b.w))), fs.height = std::max(1, int(std::lround(b.h)));
      fs.samples = s.samples, fs.threads = threads, fs.encoding = s.encoding;
      fs.background = s.panels[i].background;
      // Overlays are depth-tested against the panel's depth: kept only where one is drawn.
      fs.keep_depth = s.panels[i].kind == PanelKind::View &&
                      std::any_of(s.overlays.begin(), s.overlays.end(), [&](const Overlay& o) { return o.kind != OverlayKind::Text && o.panel == int(i); });
      renderers.emplace_back(fs);
    }
    panel_images.resize(s.panels.size());
    plots.resize(s.panels.size());
    check_text();
  }

  // Every text the scene writes, laid out once before any frame: a bad markup or a character
  // no font has is an error of the scene at the place it was written, found before anything
  // is rendered or written. Placeholders add only digits, signs and symbols kaiten knows.
  void check_text() const {
    const auto check = [&](const std::string& at, const std::string& what, const std::string& utf8, bool markup = true) {
      try {
        TextStyle style;
        style.markup = markup;
        text.measure(utf8, style);
      } catch (const FontError& e) {
        throw SceneError((at.empty() ? scene.file.string() : at) + ": " + what + ": " + e.what());
      }
    };
    for (const Panel& p : scene.panels) {
      check(p.title_at, "panel " + p.name + ": title", p.title);  // titles have no placeholders
      if (p.kind == PanelKind::Plane) check(p.title_at, "panel " + p.name + ": x_label", p.plane.x_label), check(p.title_at, "panel " + p.name + ": y_label", p.plane.y_label);
      for (int o : p.series) {
        const Object& obj = scene.objects[std::size_t(o)];
        check(p.title_at, "panel " + p.name + ": the legend's name of object " + obj.name, obj.label.empty() ? obj.name : obj.label, !obj.label.empty());
      }
      if (p.plot()) check(p.title_at, "panel " + p.name + ": x_label", p.plot_x_label), check(p.title_at, "panel " + p.name + ": y_label", p.plot_y_label);
    }
    check(scene.caption_at, "layout.caption", expand_placeholders(scene.caption, scene, 0));
    for (const Overlay& ov : scene.overlays) check(ov.at_source, "overlay text", expand_placeholders(ov.text, scene, 0));
  }

  // A plot panel: each object's quantity from t = 0 up to the frame's t, on axes that span the
  // whole timeline, so the curve grows as the animation plays.
  // The whole curves of a plot panel, computed once: a frame draws their prefix.
  const Plot& full_plot(std::size_t p) {
    auto& cached = plots[p];
    if (cached) return *cached;
    const Panel& panel = scene.panels[p];
    // A curve takes the colour of its object's trail, when it has one, so the plot and the
    // views read together; otherwise the next of eight distinct colours.
    static const Vec3f palette[] = {{0.85f, 0.28f, 0.06f}, {0.09f, 0.39f, 0.67f}, {0.18f, 0.55f, 0.24f}, {0.50f, 0.20f, 0.70f},
                                    {0.90f, 0.47f, 0.00f}, {0.05f, 0.55f, 0.55f}, {0.80f, 0.15f, 0.45f}, {0.40f, 0.40f, 0.42f}};
    const auto colour_of = [&](int object, std::size_t k) {
      for (const Overlay& ov : scene.overlays)
        if (ov.kind == OverlayKind::Trail && ov.object == object) return ov.stroke.paint.color;
      return palette[k % std::size(palette)];
    };
    const int samples = std::clamp(scene.frames, 241, 4096);  // a curve is at most a few thousand pixels wide
    const double seconds = scene.seconds();
    Plot plot;
    plot.font_size = px(15);
    plot.x_label = "t";
    plot.y_label = panel.quantity == Quantity::AngularSpeed ? "degrees per second" : "degrees";
    if (panel.quantity == Quantity::Deviation) plot.y_label = "degrees from slerp";
    if (!panel.plot_x_label.empty()) plot.x_label = panel.plot_x_label;
    if (!panel.plot_y_label.empty()) plot.y_label = panel.plot_y_label;
    plot.x_range = std::array<double, 2>{0, 1};
    double top = 0;
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const int object = panel.series[k];
      Series series;
      const Object& o = scene.objects[std::size_t(object)];
      series.label = o.label.empty() ? o.name : o.label, series.label_markup = !o.label.empty();  // a name is no markup; a label is text
      series.stroke = solid_stroke(px(2.5f), colour_of(object, k));
      const Quatd first = world_orientation(scene, object, 0), last = world_orientation(scene, object, 1);
      Quatd previous = first;
      double travelled = 0;
      for (int i = 0; i < samples; ++i) {
        const double ti = double(i) / double(samples - 1);
        const Quatd q = world_orientation(scene, object, ti);
        double y = 0;
        if (panel.quantity == Quantity::AngleFromStart) y = degrees(angle_between(first, q));
        if (panel.quantity == Quantity::AngleToEnd) y = degrees(angle_between(q, last));
        if (panel.quantity == Quantity::Deviation) y = degrees(angle_between(q, slerp(first, last, ti)));
        if (panel.quantity == Quantity::AngularSpeed) {
          if (i == 0) continue;
          y = degrees(angle_between(previous, q)) / (seconds / double(samples - 1));
          previous = q;
        }
        if (panel.quantity == Quantity::Travelled) {
          travelled += degrees(angle_between(previous, q));
          y = travelled, previous = q;
        }
        top = std::max(top, y);
        series.points.push_back({ti, y});
      }
      plot.series.push_back(std::move(series));
    }
    plot.y_range = std::array<double, 2>{0, top > 0 ? top * 1.08 : 1};
    plot.legend_corner = quietest_corner(plot);  // of the whole curves: it stays put as they grow
    cached = std::move(plot);
    return *cached;
  }

  void draw_plot_panel(Canvas& canvas, std::size_t p, double t) {
    const Panel& panel = scene.panels[p];
    Plot plot = full_plot(p);
    for (Series& series : plot.series)
      while (!series.points.empty() && series.points.back()[0] > t + 1e-12) series.points.pop_back();
    try {
      draw_plot(canvas, text, layout.content[p], plot);
    } catch (const std::invalid_argument& e) {
      const Box& b = layout.content[p];
      throw SceneError(scene.file.string() + ": panel " + panel.name + ": " + e.what() + " (" + std::to_string(int(b.w)) + "x" +
                       std::to_string(int(b.h)) + " pixels; make the canvas larger)");
    }
  }

  const std::vector<std::pair<double, Vec3f>>& trail_path(const Overlay& ov) {
    auto& path = trails[&ov];
    if (!path.empty()) return path;
    const int samples = ov.samples > 0 ? ov.samples : std::min(scene.frames, 10000);  // one a frame, up to 10,000
    for (int i = 0; i < samples; ++i) {
      const double ti = samples > 1 ? double(i) / double(samples - 1) : 0.0;
      path.emplace_back(ti, to_f(transform_point(world_matrices(scene, ti)[std::size_t(ov.object)], ov.point)));
    }
    return path;
  }

  View view_of(std::size_t panel) const {
    const Box& b = layout.content[panel];
    const FrameSettings& fs = renderers[panel].settings();
    View v;
    v.camera = camera_for(scene.panels[panel].camera, float(fs.width) / float(fs.height));
    v.x = int(std::lround(b.x)), v.y = int(std::lround(b.y)), v.width = fs.width, v.height = fs.height;
    v.depth = &renderers[panel].depth();
    return v;
  }

  void draw_overlay(Canvas& canvas, const Overlay& source, int frame, const std::vector<Mat4d>& world) {
    std::optional<Overlay> resized;  // only at another scale: at 1 the scene's own overlay is drawn, uncopied
    if (scene.pixel_scale != 1) resized = scaled(source);
    const Overlay& ov = resized ? *resized : source;
    const double t = scene.time(frame);
    const Mark3D mark = mark_3d(ov.stroke, ov.on_top ? DepthMode::OnTop : DepthMode::Tested, 0.15f);
    const Mat4d frame_of = ov.object >= 0 ? world[std::size_t(ov.object)] : Mat4d{};
    TextStyle style;
    style.size = ov.size, style.paint = ov.stroke.paint, style.halign = ov.halign;
    if ((ov.kind == OverlayKind::Label || ov.kind == OverlayKind::Text) && ov.panel >= 0)  // a band of the panel's background round the letters
      style.halo = px(ov.halo), style.halo_color = scene.panels[std::size_t(ov.panel)].background;
    // A panel's marks (and texts) stay in the panel; a text of the whole canvas goes anywhere.
    struct Unclip {
      Canvas& c;
      ~Unclip() { c.reset_clip(); }
    } unclip{canvas};
    if (ov.panel >= 0) {
      const Box& b = layout.content[std::size_t(ov.panel)];
      canvas.set_clip(int(std::lround(b.x)), int(std::lround(b.y)), int(std::lround(b.x + b.w)), int(std::lround(b.y + b.h)));
    }
    if (ov.kind == OverlayKind::Text) {
      const std::string line = expand_placeholders(ov.text, scene, frame);
      Vec2f at = ov.at;
      if (ov.panel >= 0) at = at + Vec2f{layout.content[std::size_t(ov.panel)].x, layout.content[std::size_t(ov.panel)].y};
      text.draw(canvas, at, line, style);
      return;
    }
    if (scene.panels[std::size_t(ov.panel)].kind == PanelKind::Plane) {
      draw_plane_overlay(canvas, ov, source, frame, frame_of, style);
      return;
    }
    const View view = view_of(std::size_t(ov.panel));
    switch (ov.kind) {
      case OverlayKind::Trail: {
        // The point's path from t = 0 to now: the whole path is computed from the timeline
        // once (not carried from the frame before, so any frame renders alone), and each
        // frame draws it up to its t.
        const std::vector<std::pair<double, Vec3f>>& path = trail_path(source);  // cached by the scene's own overlay
        if (ov.dots) {
          for (const auto& [ti, point] : path)
            if (ti <= t + 1e-12) point_3d(canvas, view, point, ov.dot, ov.stroke.paint, ov.on_top ? DepthMode::OnTop : DepthMode::Tested);
          break;
        }
        Trail trail(path.size() + 1);
        for (const auto& [ti, point] : path) {
          if (ti > t) break;
          trail.add(point);
        }
        trail.add(to_f(transform_point(frame_of, ov.point)));
        trail.draw(canvas, view, mark, 0.25f);
        break;
      }
      case OverlayKind::Axes:
        // The object's own axes (turned with it), or the world's.
        axes_3d(canvas, view, text, to_f(transform_point(frame_of, {0, 0, 0})), float(ov.length), 0, ov.stroke.width,
                ov.on_top ? DepthMode::OnTop : DepthMode::Tested, ov.object >= 0 ? Quatf(world_orientation(scene, ov.object, t)) : Quatf{});
        break;
      case OverlayKind::Arrow:
        arrow_3d(canvas, view, to_f(placed(frame_of, ov.from, ov.from_onto)), to_f(placed(frame_of, ov.to, ov.to_onto)), mark, px(12));
        break;
      case OverlayKind::Line: {
        const Vec3f ends[2] = {to_f(placed(frame_of, ov.from, ov.from_onto)), to_f(placed(frame_of, ov.to, ov.to_onto))};
        line_3d(canvas, view, ends, mark);
        break;
      }
      case OverlayKind::Point:
        point_3d(canvas, view, to_f(placed(frame_of, ov.point, ov.point_onto)), ov.dot, ov.stroke.paint, ov.on_top ? DepthMode::OnTop : DepthMode::Tested);
        break;
      case OverlayKind::Arc: {
        // From direction `from` to direction `to` (in the object's frame) around its origin.
        const Vec3d origin = transform_point(frame_of, {0, 0, 0});
        arc_3d(canvas, view, to_f(origin), to_f(transform_point(frame_of, ov.from) - origin), to_f(transform_point(frame_of, ov.to) - origin),
               float(ov.radius), mark, 12);
        break;
      }
      case OverlayKind::Gimbal: {
        // The three rings of the object's orientation decomposed in the convention: an
        // extrinsic ABC is the intrinsic CBA with the angles reversed.
        const EulerConvention& c = ov.convention;
        const auto e = to_euler(world_orientation(scene, ov.object, t), c).angles;
        const bool intrinsic = c.frame == EulerFrame::Intrinsic;
        const Axis a0 = intrinsic ? c.axes[0] : c.axes[2], a1 = c.axes[1], a2 = intrinsic ? c.axes[2] : c.axes[0];
        const double g0 = intrinsic ? e.x : e.z, g1 = e.y, g2 = intrinsic ? e.z : e.x;
        const auto turn = [](Axis a, double angle) { return Quatf(Quatd::from_axis_angle(unit_axis<double>(a), angle)); };
        gimbal_rings(canvas, view, to_f(transform_point(frame_of, {0, 0, 0})), turn(a0, g0), turn(a1, g1), turn(a2, g2), a0, a1, a2,
                     float(ov.radius), ov.stroke.width);
        break;
      }
      case OverlayKind::Label:
        label_3d(canvas, view, text, to_f(placed(frame_of, ov.point, ov.point_onto)), expand_placeholders(ov.text, scene, frame), style, ov.offset);
        break;
      case OverlayKind::Text: break;
    }
  }

  // An overlay's pixel sizes at the scene's scale (its points are in world or plane units).
  Overlay scaled(const Overlay& o) const {
    Overlay s = o;
    s.stroke.width = px(o.stroke.width), s.size = px(o.size), s.dot = px(o.dot);
    for (float& d : s.stroke.dash) d = px(d);
    s.offset = o.offset * px(1), s.at = o.at * px(1);
    return s;
  }

  // A plane panel's coordinate system on the canvas: its range fitted into the panel with
  // equal scales, inside a margin for the axis labels.
  Frame2D plane_frame(std::size_t p) const {
    const PlaneSpec& pl = scene.panels[p].plane;
    Box b = layout.content[p];
    const float margin = std::min({px(28), b.w / 8, b.h / 8});
    b.x += margin, b.y += margin, b.w -= 2 * margin, b.h -= 2 * margin;
    return {b, pl.x0, pl.x1, pl.y0, pl.y1, true};
  }

  // An overlay in a plane: its points are turned and moved by its object (if any), and seen
  // from +Z: x right, y up, z dropped.
  void draw_plane_overlay(Canvas& canvas, const Overlay& ov, const Overlay& source, int frame, const Mat4d& frame_of, const TextStyle& style) {
    const Frame2D f = plane_frame(std::size_t(ov.panel));
    const auto at = [&](const Vec3d& p, const Vec3d& onto = {0, 0, 0}) {
      const Vec3d w = placed(frame_of, p, onto);
      return f.to_canvas(w.x, w.y);
    };
    const float head = 9 + 1.5f * ov.stroke.width;
    switch (ov.kind) {
      case OverlayKind::Trail: {
        std::vector<Vec2f> points;
        for (const auto& [ti, point] : trail_path(source)) {
          if (ti > scene.time(frame) + 1e-12) break;
          points.push_back(f.to_canvas(point.x, point.y));
        }
        if (ov.dots) {  // where the samples fall: even steps of t, uneven along the path when the speed varies
          for (const Vec2f& p : points) canvas.fill_circle(p, ov.dot, ov.stroke.paint);
          break;
        }
        points.push_back(at(ov.point));
        canvas.stroke(points, ov.stroke);
        break;
      }
      case OverlayKind::Arrow: arrow_2d(canvas, at(ov.from, ov.from_onto), at(ov.to, ov.to_onto), ov.stroke, head); break;
      case OverlayKind::Line: {
        const Vec2f ends[2] = {at(ov.from, ov.from_onto), at(ov.to, ov.to_onto)};
        canvas.stroke(ends, ov.stroke);
        break;
      }
      case OverlayKind::Point: canvas.fill_circle(at(ov.point, ov.point_onto), ov.dot, ov.stroke.paint); break;
      case OverlayKind::Arc: {
        // Around the object's origin, from direction `from` to `to` the shorter way, with a head.
        const Vec2f o = at({0, 0, 0}), a = at(ov.from) - o, b = at(ov.to) - o;
        const float a0 = std::atan2(-a.y, a.x);  // canvas y is down: counter-clockwise as seen
        const float turn = std::remainder(std::atan2(-b.y, b.x) - a0, 2 * pi<float>);
        arc_2d(canvas, o, float(ov.radius) * f.scale(), a0, a0 + turn, ov.stroke, head);
        break;
      }
      case OverlayKind::Label: {
        TextStyle centred = style;
        centred.valign = VAlign::Middle;
        text.draw(canvas, at(ov.point, ov.point_onto) + ov.offset, expand_placeholders(ov.text, scene, frame), centred);
        break;
      }
      case OverlayKind::Axes: case OverlayKind::Gimbal: case OverlayKind::Text: break;  // refused by the loader; text is drawn before
    }
  }

  // Marks first, then words: labels and texts go over every line and dot (their halos clear
  // what they cross), each group in the order the scene gives.
  void draw_overlays(Canvas& canvas, int frame, const std::vector<Mat4d>& world) {
    const auto words = [](const Overlay& ov) { return ov.kind == OverlayKind::Label || ov.kind == OverlayKind::Text; };
    for (const Overlay& ov : scene.overlays)
      if (!words(ov)) draw_overlay(canvas, ov, frame, world);
    for (const Overlay& ov : scene.overlays)
      if (words(ov)) draw_overlay(canvas, ov, frame, world);
  }

  // The panel's objects, rendered into panel_images[p].
  View render_panel(std::size_t p, const std::vector<Mat4d>& world) {
    std::vector<DrawItem> items;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Object& o = scene.objects[i];
      if (o.panel != int(p) || !o.mesh) continue;
      DrawItem item;
      item.mesh = o.mesh.get(), item.world_from_model = to_f(world[i]), item.material = o.material, item.cull = o.cull;
      items.push_back(item);
    }
    const View view = view_of(p);
    renderers[p].render(view.camera, scene.lights, items, panel_images[p]);
    return view;
  }

  Image render(int frame) {
    const double t = scene.time(frame);
    const std::vector<Mat4d> world = world_matrices(scene, t);
    if (bare) {
      // One panel filling the canvas: the rendered frame is the canvas, decoded only where
      // overlays draw (a frame with none is never decoded and encoded again).
      render_panel(0, world);
      Canvas canvas = Canvas::from_image(std::move(panel_images[0]), scene.encoding);
      draw_overlays(canvas, frame, world);
      return canvas.release_image(scene.encoding);
    }
    Canvas canvas(scene.width, scene.height, scene.background);
    for (std::size_t p = 0; p < scene.panels.size(); ++p) {
      PanelStyle panel_style;
      panel_style.title_size *= px(1), panel_style.border_width *= px(1);
      draw_panel(canvas, text, layout.content[p], layout.title[p], scene.panels[p].title, panel_style);
      if (scene.panels[p].kind == PanelKind::Plot) {
        draw_plot_panel(canvas, p, t);
        continue;
      }
      if (scene.panels[p].kind == PanelKind::Plane) {
        const PlaneSpec& pl = scene.panels[p].plane;
        const Box& b = layout.content[p];
        canvas.fill_rect(b.x, b.y, b.w, b.h, {scene.panels[p].background, 1});
        canvas.set_clip(int(std::lround(b.x)), int(std::lround(b.y)), int(std::lround(b.x + b.w)), int(std::lround(b.y + b.h)));  // the unit circle too
        draw_axes_2d(canvas, text, plane_frame(p), {.x_label = pl.x_label, .y_label = pl.y_label, .grid = pl.grid, .ticks = pl.ticks, .axes = pl.axes, .unit_circle = pl.unit_circle, .font_size = px(15)});
        canvas.reset_clip();
        continue;
      }
      const View view = render_panel(p, world);
      canvas.blit(panel_images[p], view.x, view.y, scene.encoding);
    }
    draw_overlays(canvas, frame, world);
    if (!scene.caption.empty()) draw_caption(canvas, text, layout.caption, expand_placeholders(scene.caption, scene, frame), px(17));
    return canvas.to_image(scene.encoding);
  }
};

std::uint64_t FrameRenderer::bytes_per_frame(const Scene& s) {
  const std::uint64_t pixels = std::uint64_t(s.width) * std::uint64_t(s.height);
  // The panels together cover at most the canvas: an RGBA8 image and a float depth each.
  std::uint64_t bytes = pixels * (4 + 4);
  // The canvas of linear-light pixels (12 bytes), unless one bare view is the frame itself.
  const bool bare = s.panels.size() == 1 && s.panels[0].title.empty() && s.caption.empty() && s.panels[0].kind == PanelKind::View;
  if (!bare || !s.overlays.empty()) bytes += pixels * 12;
  // Vertices transformed and binned: about 64 bytes a triangle.
  for (const Object& o : s.objects)
    if (o.mesh) bytes += std::uint64_t(o.mesh->triangle_count()) * 64;
  return bytes;
}

FrameRenderer::FrameRenderer(const Scene& scene, int threads) : impl_(std::make_unique<Impl>(scene, threads)) {}
FrameRenderer::~FrameRenderer() = default;
Image FrameRenderer::render(int frame) { return impl_->render(frame); }

}  // namespace kaiten::scenes
