// kaiten scenes, a plot panel: each object's quantity from t = 0 up to the frame's t, on axes
// that span the whole timeline, so the curve grows as the animation plays; and given numbers
// (series, reference lines) drawn whole on every frame.
#include "detail/frame_impl.h"
#include "math/metrics.h"
#include "tracks.h"

namespace kaiten::scenes {

using namespace detail;

namespace {

// A curve takes the colour of its object's trail, when it has one, so the plot and the views
// read together; otherwise (and for given numbers) the next of eight distinct colours.
const Vec3f kPalette[] = {{0.85f, 0.28f, 0.06f}, {0.09f, 0.39f, 0.67f}, {0.18f, 0.55f, 0.24f}, {0.50f, 0.20f, 0.70f},
                          {0.90f, 0.47f, 0.00f}, {0.05f, 0.55f, 0.55f}, {0.80f, 0.15f, 0.45f}, {0.40f, 0.40f, 0.42f}};

}  // namespace

// The objects' whole curves, one a object, sampled along the timeline; `top` is their largest value.
void FrameRenderer::Impl::object_curves(const Panel& panel, Plot& plot, double& top) {
  const auto colour_of = [&](int object, std::size_t k) {
    for (const Overlay& ov : scene.overlays)
      if (ov.kind == OverlayKind::Trail && ov.object == object) return ov.stroke.paint.color;
    return kPalette[k % std::size(kPalette)];
  };
  const int samples = std::clamp(scene.frames, 241, 4096);  // a curve is at most a few thousand pixels wide
  const double seconds = scene.seconds();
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
}

// The whole curves of a plot panel, computed once: a frame draws their prefix (given numbers whole).
const Plot& FrameRenderer::Impl::full_plot(std::size_t p) {
  auto& cached = plots[p];
  if (cached) return *cached;
  const Panel& panel = scene.panels[p];
  const bool timeline = !panel.series.empty();  // objects' curves along t
  Plot plot;
  plot.font_size = px(15), plot.background = panel.background;
  if (timeline) {
    plot.x_label = "t";
    plot.y_label = panel.quantity == Quantity::AngularSpeed ? "degrees per second" : "degrees";
    if (panel.quantity == Quantity::Deviation) plot.y_label = "degrees from slerp";
  }
  if (!panel.plot_x_label.empty()) plot.x_label = panel.plot_x_label;
  if (!panel.plot_y_label.empty()) plot.y_label = panel.plot_y_label;
  double top = 0;
  object_curves(panel, plot, top);
  // Given numbers: drawn whole, cut at the frame, after the objects' curves in colour and legend.
  double data_lo = INFINITY, data_hi = -INFINITY;
  for (std::size_t k = 0; k < panel.data.size(); ++k) {
    const DataSeries& d = panel.data[k];
    Series series;
    series.label = d.label, series.points = d.points, series.held = false;
    series.stroke = solid_stroke(px(d.width), d.color ? *d.color : kPalette[(panel.series.size() + k) % std::size(kPalette)]);
    for (float on_off : d.dash) series.stroke.dash.push_back(px(on_off));
    if (!d.dash.empty()) series.stroke.cap = Cap::Butt;
    series.dot = d.marks ? std::max(px(3), series.stroke.width * 1.6f) : 0;
    series.values = d.values, series.decimals = d.decimals;
    for (const auto& pt : d.points) data_lo = std::min(data_lo, pt[1]), data_hi = std::max(data_hi, pt[1]);
    plot.series.push_back(std::move(series));
  }
  for (const PlotLine& l : panel.lines) {
    ReferenceLine line = l.line;
    line.stroke.width = px(line.stroke.width);
    for (float& on_off : line.stroke.dash) on_off = px(on_off);
    if (!line.vertical) data_lo = std::min(data_lo, line.at), data_hi = std::max(data_hi, line.at);
    plot.lines.push_back(std::move(line));
  }
  plot.x_scale = panel.plot_x.scale, plot.y_scale = panel.plot_y.scale;
  plot.x_ticks = panel.plot_x.ticks, plot.y_ticks = panel.plot_y.ticks;
  plot.x_range = panel.plot_x.range, plot.y_range = panel.plot_y.range;
  if (timeline) {  // the whole timeline, and from 0 to above every curve (and the given numbers)
    if (!plot.x_range) plot.x_range = std::array<double, 2>{0, 1};
    if (!plot.y_range) {
      const double lo = std::min(0.0, data_lo), hi = std::max(top, data_hi);
      plot.y_range = hi > lo ? std::array<double, 2>{lo < 0 ? lo - (hi - lo) * 0.08 : lo, lo + (hi - lo) * 1.08} : std::array<double, 2>{0, 1};
    }
  }
  plot.legend_corner = quietest_corner(plot);  // of the whole curves: it stays put as they grow
  cached = std::move(plot);
  return *cached;
}

void FrameRenderer::Impl::draw_plot_panel(Canvas& canvas, std::size_t p, double t) {
  const Panel& panel = scene.panels[p];
  Plot plot = full_plot(p);
  for (std::size_t k = 0; k < panel.series.size(); ++k) {  // the objects' curves, up to the frame's t
    Series& series = plot.series[k];
    while (!series.points.empty() && series.points.back()[0] > t + 1e-12) series.points.pop_back();
  }
  try {
    draw_plot(canvas, text, layout.content[p], plot);
  } catch (const std::invalid_argument& e) {
    const Box& b = layout.content[p];
    throw SceneError(scene.file.string() + ": panel " + panel.name + ": " + e.what() + " (" + std::to_string(int(b.w)) + "x" +
                     std::to_string(int(b.h)) + " pixels; make the canvas larger)");
  }
}

}  // namespace kaiten::scenes
