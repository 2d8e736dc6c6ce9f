#include "frame.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "detail/frame_impl.h"
#include "framing.h"
#include "models.h"
#include "renderer/draw/layout.h"
#include "tracks.h"

namespace kaiten::scenes {

using namespace detail;

FrameRenderer::Impl::Impl(const Scene& s, int threads) : scene(s) {
  bare = s.panels.size() == 1 && s.panels[0].title.empty() && s.caption.empty() && s.figure.takeaway.empty();
  // The strip under the panels: the caption's line, then the takeaway's.
  const float caption_h = (s.caption.empty() ? 0 : px(44)) + (s.figure.takeaway.empty() ? 0 : px(36));
  if (bare) {
    layout.content = {{0, 0, float(s.width), float(s.height)}};
    layout.title = {{0, 0, 0, 0}};
  } else {
    const bool titles = std::any_of(s.panels.begin(), s.panels.end(), [](const Panel& p) { return !p.title.empty(); });
    try {
      layout = Layout::grid(s.width, s.height, s.rows, s.cols, px(16), px(16), titles ? px(34) : 0, caption_h);
    } catch (const std::invalid_argument& e) {
      throw SceneError(s.file.string() + ": " + e.what() + " (" + std::to_string(s.width) + "x" + std::to_string(s.height) + ")");
    }
  }
  if (bare && s.panels[0].kind != PanelKind::View) bare = false;  // plots and planes are drawn on a canvas
  if (!bare && layout.content.size() < s.panels.size()) {
    const bool titles = std::any_of(s.panels.begin(), s.panels.end(), [](const Panel& p) { return !p.title.empty(); });
    layout = Layout::grid(s.width, s.height, s.rows, s.cols, px(16), px(16), titles ? px(34) : 0, caption_h);
  }
  for (std::size_t i = 0; i < s.panels.size(); ++i) {
    const Box& b = layout.content[i];
    FrameSettings fs;
    fs.width = std::max(1, int(std::lround(b.w))), fs.height = std::max(1, int(std::lround(b.h)));
    fs.samples = s.samples, fs.threads = threads, fs.encoding = s.encoding;
    fs.background = s.panels[i].background;
    fs.transparent = s.transparent && s.panels[i].kind == PanelKind::View;  // a plot keeps its paper
    // Overlays are depth-tested against the panel's depth, and so are the axis cubes' face
    // names: kept only where one is drawn.
    fs.keep_depth = s.panels[i].kind == PanelKind::View &&
                    (std::any_of(s.overlays.begin(), s.overlays.end(), [&](const Overlay& o) { return o.kind != OverlayKind::Text && o.panel == int(i); }) ||
                     std::any_of(s.objects.begin(), s.objects.end(), [&](const Object& o) { return o.axis_cube && o.panel == int(i); }));
    renderers.emplace_back(fs);
    // The camera as it renders (fitted where the scene asks), and what it gets wrong.
    const double aspect = double(fs.width) / double(fs.height);
    cameras.push_back(s.panels[i].kind == PanelKind::View ? panel_camera(s, i, aspect) : s.panels[i].camera);
    still_cameras.push_back(s.panels[i].still_camera ? *s.panels[i].still_camera : cameras.back());
    if (s.panels[i].kind == PanelKind::View)
      for (std::string& w : view_warnings(s, i, cameras.back(), aspect)) warnings.push_back(s.file.string() + ": " + w);
  }
  warnings.insert(warnings.begin(), s.model_warnings.begin(), s.model_warnings.end());
  // A still_camera is checked at the still's poses: the poster moment and each of its ghosts.
  for (std::size_t i = 0; i < s.panels.size(); ++i) {
    if (s.panels[i].kind != PanelKind::View || !s.panels[i].still_camera || !s.figure.still.composed) continue;
    std::vector<std::vector<Mat4d>> poses{world_matrices(s, s.time(s.figure.poster_frame(s.frames)))};
    for (const Overlay& g : s.overlays)
      if (g.kind == OverlayKind::Ghost && g.still.only && g.panel == int(i)) poses.push_back(ghost_world(g));
    if (auto w = still_view_warning(s, i, still_cameras[i], poses)) warnings.push_back(s.file.string() + ": " + *w);
  }
  panel_images.resize(s.panels.size());
  plots.resize(s.panels.size());
  check_text();
}

// Every text the scene writes, laid out once before any frame: a bad markup or a character
// no font has is an error of the scene at the place it was written, found before anything
// is rendered or written. Placeholders add only digits, signs and symbols kaiten knows.
void FrameRenderer::Impl::check_text() const {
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
    for (const DataSeries& d : p.data) check(d.label_at, "panel " + p.name + ": a series' label", d.label);
    for (const PlotLine& l : p.lines) check(l.label_at, "panel " + p.name + ": a line's label", l.line.label);
    for (const PlotAxis* axis : {&p.plot_x, &p.plot_y})
      for (std::size_t i = 0; i < axis->ticks.size(); ++i)  // a label of several lines, line by line
        for (std::size_t start = 0, end = 0; end != std::string::npos; start = end + 1) {
          end = axis->ticks[i].label.find('\n', start);
          check(axis->ticks_at[i], "panel " + p.name + ": a tick's label", axis->ticks[i].label.substr(start, end == std::string::npos ? end : end - start));
        }
  }
  check(scene.caption_at, "layout.caption", expand_placeholders(scene.caption, scene, 0));
  check(scene.figure.still.caption_at, "figure.still.caption", expand_placeholders(scene.figure.still.caption, scene, 0));
  try {  // read before the objects it names, so its placeholders are checked here
    check_placeholders(scene.figure.takeaway, scene);
  } catch (const std::invalid_argument& e) {
    throw SceneError((scene.figure.takeaway_at.empty() ? scene.file.string() : scene.figure.takeaway_at) + ": figure.takeaway: " + e.what());
  }
  check(scene.figure.takeaway_at, "figure.takeaway", expand_placeholders(scene.figure.takeaway, scene, 0));
  for (const Overlay& ov : scene.overlays) check(ov.at_source, "overlay text", expand_placeholders(ov.text, scene, 0));
  for (const Overlay& ov : scene.overlays) check(ov.key_at.empty() ? ov.at_source : ov.key_at, "overlay key", expand_placeholders(ov.key, scene, 0));
  for (const Overlay& ov : scene.overlays)  // a composed still's step words, where they were written
    if (!ov.still.step_words.empty()) check(ov.still.step_at, "a still's step", expand_placeholders(ov.still.step_words, scene, 0));
  for (const FigureInfo::Still::Final& f : scene.figure.still.finals)
    if (!f.mark.step_words.empty()) check(f.mark.step_at, "a still's step", expand_placeholders(f.mark.step_words, scene, 0));
  for (const Object& o : scene.objects)
    if (o.axis_cube)
      for (int k = 0; k < 6; ++k) check("", "object " + o.name + ": the axis cube's face names", axis_cube_face_name(k), false);
}

View FrameRenderer::Impl::view_of(std::size_t panel) const {
  const Box& b = layout.content[panel];
  const FrameSettings& fs = renderers[panel].settings();
  View v;
  // A still_camera stands still; the panel's own camera is where its move has it now.
  const bool still = composing && scene.panels[panel].still_camera;
  v.camera = camera_for(still ? still_cameras[panel] : camera_at(scene, cameras[panel], now), float(fs.width) / float(fs.height));
  v.x = int(std::lround(b.x)), v.y = int(std::lround(b.y)), v.width = fs.width, v.height = fs.height;
  v.depth = &renderers[panel].depth();
  return v;
}

// The panel's objects, rendered into panel_images[p].
View FrameRenderer::Impl::render_panel(std::size_t p, const std::vector<Mat4d>& world) {
  std::vector<DrawItem> items;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.panel != int(p) || !o.mesh) continue;
    DrawItem item;
    item.mesh = o.mesh.get(), item.world_from_model = to_f(world[i]), item.material = o.material, item.cull = o.cull;
    item.ground = o.ground;
    items.push_back(item);
  }
  const View view = view_of(p);
  renderers[p].render(view.camera, scene.lights, items, panel_images[p]);
  return view;
}

// Is an object a ghost's: its object or one under it (parents come first)?
bool FrameRenderer::Impl::in_ghost(const Overlay& ov, std::size_t object) const {
  for (int k = int(object); k >= 0; k = scene.objects[std::size_t(k)].parent)
    if (k == ov.object) return true;
  return false;
}

// A ghost: its object (and the objects under it) at the ghost's t (or in its own rotation),
// moved by its shift, rendered alone with the panel's camera on a transparent background, once.
const FrameRenderer::Impl::Ghost& FrameRenderer::Impl::ghost_of(const Overlay& ov, std::size_t p, const View& view) {
  const bool moved = cameras[p].moves() && !(composing && scene.panels[p].still_camera);
  if (const auto it = ghosts.find({&ov, composing}); it != ghosts.end()) {
    if (!moved) return it->second;
    ghosts.erase(it);  // seen from where the camera is now
  }
  FrameSettings fs = renderers[p].settings();
  fs.transparent = true, fs.keep_depth = true;
  Renderer renderer(fs);
  const std::vector<Mat4d> then = ghost_world(ov);
  std::vector<DrawItem> items;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (!in_ghost(ov, i) || !o.mesh) continue;
    DrawItem item;
    item.mesh = o.mesh.get(), item.world_from_model = to_f(then[i]), item.material = o.material, item.cull = o.cull;
    items.push_back(item);
  }
  Ghost g;
  renderer.render(view.camera, scene.lights, items, g.image);
  g.depth = renderer.depth();
  return ghosts.emplace(std::pair{&ov, composing}, std::move(g)).first->second;
}

// Does the composed still show ghosts of this object of its own?
bool FrameRenderer::Impl::has_still_ghosts(int object) const {
  return std::any_of(scene.overlays.begin(), scene.overlays.end(), [&](const Overlay& o) { return o.kind == OverlayKind::Ghost && o.still.only && o.object == object; });
}

// Onion skins: each ghost of the panel laid over it faded, where it is in front of the scene now.
void FrameRenderer::Impl::draw_ghosts(Canvas& canvas, std::size_t p, const View& view) {
  for (const Overlay& ov : scene.overlays) {
    if (ov.kind != OverlayKind::Ghost || ov.panel != int(p)) continue;
    if (ov.still.only ? !composing : composing && has_still_ghosts(ov.object)) continue;  // a still's ghosts stand in for its object's others
    const Ghost& ghost = ghost_of(ov, p, view);
    const std::vector<float>& now = renderers[p].depth();
    for (int y = 0; y < ghost.image.height; ++y)
      for (int x = 0; x < ghost.image.width; ++x) {
        const std::uint8_t* px = ghost.image.pixel(x, y);
        const std::size_t i = std::size_t(y) * std::size_t(ghost.image.width) + std::size_t(x);
        if (!px[3] || (i < now.size() && now[i] < 1.0f && !(ghost.depth[i] < now[i]))) continue;  // behind the scene of this frame
        const Vec3f c{decode_channel(px[0], scene.encoding), decode_channel(px[1], scene.encoding), decode_channel(px[2], scene.encoding)};
        canvas.blend_pixel(view.x + x, view.y + y, c, ov.stroke.paint.opacity * px[3] / 255.0f);
      }
    // Its axis cubes' names, as faint as it, where it is in view and in front of the scene.
    View in_ghost_view = view;
    in_ghost_view.depth = &ghost.depth;
    const View views[2] = {in_ghost_view, view};
    const std::vector<Mat4d> then = ghost_world(ov);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      if (const Object& o = scene.objects[i]; in_ghost(ov, i) && o.axis_cube && o.mesh) plan_cube_names(canvas, views, *o.mesh, to_f(then[i]), ov.stroke.paint.opacity);
  }
}

Image FrameRenderer::Impl::render(int frame, bool as_image) {
  const double t = scene.time(frame);
  now = t;
  const std::vector<Mat4d> world = world_matrices(scene, t);
  if (bare) {
    // One panel filling the canvas: the rendered frame is the canvas, decoded only where
    // overlays draw (a frame with none is never decoded and encoded again).
    const View view = render_panel(0, world);
    Canvas canvas = Canvas::from_image(std::move(panel_images[0]), scene.encoding, scene.transparent, scene.panels[0].background);
    draw_ghosts(canvas, 0, view);
    plan_face_names(canvas, 0, view, world);
    draw_overlays(canvas, frame, world);
    last_texts = canvas.texts(), last_marks = canvas.marks();
    return as_image ? canvas.release_image(scene.encoding) : Image{};
  }
  Canvas canvas = scene.transparent ? Canvas::transparent(scene.width, scene.height, scene.background) : Canvas(scene.width, scene.height, scene.background);
  for (std::size_t p = 0; p < scene.panels.size(); ++p) {
    PanelStyle panel_style;
    panel_style.title_size *= px(1), panel_style.border_width *= px(1);
    panel_style.fill = scene.panels[p].kind != PanelKind::View;  // a view's render covers it whole
    if (scene.panels[p].kind != PanelKind::View) panel_style.background = scene.panels[p].background;
    draw_panel(canvas, text, layout.content[p], layout.title[p], scene.panels[p].title, panel_style);
    if (scene.panels[p].kind == PanelKind::Plot) {
      draw_plot_panel(canvas, p, t);
      continue;
    }
    if (scene.panels[p].kind == PanelKind::Plane) {
      const PlaneSpec& pl = scene.panels[p].plane;
      const Box& b = layout.content[p];
      canvas.set_clip(int(std::lround(b.x)), int(std::lround(b.y)), int(std::lround(b.x + b.w)), int(std::lround(b.y + b.h)));  // the unit circle too
      draw_axes_2d(canvas, text, plane_frame(p), {.x_label = pl.x_label, .y_label = pl.y_label, .grid = pl.grid, .ticks = pl.ticks, .axes = pl.axes, .unit_circle = pl.unit_circle, .font_size = px(15)});
      canvas.reset_clip();
      continue;
    }
    const View view = render_panel(p, world);
    if (scene.transparent) canvas.put(panel_images[p], view.x, view.y, scene.encoding);  // clear where an opaque one covers
    else canvas.blit(panel_images[p], view.x, view.y, scene.encoding);
    draw_ghosts(canvas, p, view);
    plan_face_names(canvas, p, view, world);
  }
  draw_overlays(canvas, frame, world);
  draw_caption_strip(canvas, frame);
  last_texts = canvas.texts(), last_marks = canvas.marks();
  return as_image ? canvas.to_image(scene.encoding) : Image{};
}

// The strip under the panels: the takeaway on its last line, the caption above it (a composed
// still's own caption, which names no one moment).
void FrameRenderer::Impl::draw_caption_strip(Canvas& canvas, int frame) {
  Box caption = layout.caption;
  if (!scene.figure.takeaway.empty()) {
    // The figure's point, after the article's figure number, on the strip's last line.
    Box point = caption;
    point.h = px(36), point.y = caption.y + caption.h - point.h;
    caption.h -= point.h;
    const bool ja = scene.lang == "ja";
    const std::string line = (scene.figure.article.empty() ? "" : scene.figure.article + (ja ? "　" : " · ")) +
                             expand_placeholders(scene.figure.takeaway, scene, frame);
    canvas.fill_rect(point.x, point.y + px(2), point.w, point.h - px(2), {{0.90f, 0.93f, 0.97f}, 1});
    draw_caption(canvas, text, point, line, px(18), {0.03f, 0.12f, 0.30f});
  }
  const std::string& words = composing ? scene.figure.still.caption : scene.caption;
  if (!words.empty()) draw_caption(canvas, text, caption, expand_placeholders(words, scene, frame), px(17));
}

// Which part of the figure a text is in: a panel, a panel's title strip, the caption.
std::string FrameRenderer::Impl::where(const TextRecord& r) const {
  const float cx = (r.x0 + r.x1) / 2, cy = (r.y0 + r.y1) / 2;
  const auto inside = [&](const Box& b) { return cx >= b.x && cx < b.x + b.w && cy >= b.y && cy < b.y + b.h; };
  for (std::size_t p = 0; p < scene.panels.size() && p < layout.content.size(); ++p) {
    if (inside(layout.content[p])) return "panel '" + scene.panels[p].name + "'";
    if (inside(layout.title[p])) return "the title of panel '" + scene.panels[p].name + "'";
  }
  if (layout.caption.h > 0 && inside(layout.caption)) return "the caption";
  return "the canvas";
}

std::vector<std::string> FrameRenderer::text_problems(float least_contrast) const {
  std::vector<std::string> lines;
  const std::vector<TextRecord>& texts = impl_->last_texts;
  const std::vector<MarkRecord>& marks = impl_->last_marks;
  for (const TextProblem& p : kaiten::text_problems(texts, marks, least_contrast)) {
    const TextRecord& a = texts[p.first];
    char px[32];
    std::snprintf(px, sizeof px, "%.0f px", double(p.amount));
    if (p.kind == TextProblem::Kind::OverMark)
      lines.push_back(impl_->where(a) + ": \"" + a.text + "\" prints over the " + marks[p.second].kind + " '" + marks[p.second].name + "' (" + px + ")");
    else if (p.kind == TextProblem::Kind::Faint) {
      char ratio[48];
      std::snprintf(ratio, sizeof ratio, "%.1f:1, under %.1f:1", double(p.amount), double(least_contrast));
      lines.push_back(impl_->where(a) + ": \"" + a.text + "\" is too faint against what it is on (" + ratio + ")");
    } else if (p.kind == TextProblem::Kind::Clipped)
      lines.push_back(impl_->where(a) + ": \"" + a.text + "\" is cut by its edge (" + px + " past it)");
    else
      lines.push_back(impl_->where(texts[p.second]) + ": \"" + texts[p.second].text + "\" prints over \"" + a.text + "\"" +
                      (impl_->where(a) != impl_->where(texts[p.second]) ? " (in " + impl_->where(a) + ")" : "") + " (" + px + ")");
  }
  return lines;
}

std::uint64_t FrameRenderer::bytes_per_frame(const Scene& s) {
  const std::uint64_t pixels = std::uint64_t(s.width) * std::uint64_t(s.height);
  // The panels together cover at most the canvas: an RGBA8 image and a float depth each.
  std::uint64_t bytes = pixels * (4 + 4);
  // The canvas of linear-light pixels (12 bytes), unless one bare view is the frame itself.
  const bool bare = s.panels.size() == 1 && s.panels[0].title.empty() && s.caption.empty() && s.figure.takeaway.empty() && s.panels[0].kind == PanelKind::View;
  if (!bare || !s.overlays.empty()) bytes += pixels * 12;
  // Shadows: a view's shadow maps (colour, depth and the kept depth of a 1024-texel render,
  // 12 bytes a texel, with the map's copy) and its contact shadow's.
  const bool shadows = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.shadow; }) ||
                       std::any_of(s.objects.begin(), s.objects.end(), [](const Object& o) { return o.ground; });
  if (shadows) bytes += std::uint64_t(s.panels.size()) * (std::uint64_t(FrameSettings{}.shadow_map) * FrameSettings{}.shadow_map * 16 * s.lights.size() + (1u << 20));
  // Vertices transformed and binned: about 64 bytes a triangle.
  for (const Object& o : s.objects)
    if (o.mesh) bytes += std::uint64_t(o.mesh->triangle_count()) * 64;
  return bytes;
}

FrameRenderer::FrameRenderer(const Scene& scene, int threads) : impl_(std::make_unique<Impl>(scene, threads)) {}
FrameRenderer::~FrameRenderer() = default;
Image FrameRenderer::render(int frame) { return impl_->render(frame); }
const std::vector<std::string>& FrameRenderer::warnings() const { return impl_->warnings; }
const std::vector<TextRecord>& FrameRenderer::texts() const { return impl_->last_texts; }
const CameraSpec& FrameRenderer::camera(std::size_t panel) const { return impl_->cameras.at(panel); }
double FrameRenderer::aspect(std::size_t panel) const {
  const FrameSettings& fs = impl_->renderers.at(panel).settings();
  return double(fs.width) / double(fs.height);
}
void FrameRenderer::draw(int frame) { impl_->render(frame, false); }

// The figure's still: its poster frame, composed when the scene asks (the flag is set only
// while it is drawn, so the frames before and after it are the animation's own).
Image FrameRenderer::render_still(bool as_image) {
  struct Composing {
    bool& on;
    ~Composing() { on = false; }
  } composing{impl_->composing};
  impl_->composing = impl_->scene.figure.still.composed;
  return impl_->render(impl_->scene.figure.poster_frame(impl_->scene.frames), as_image);
}
void FrameRenderer::draw_still() { render_still(false); }

}  // namespace kaiten::scenes
