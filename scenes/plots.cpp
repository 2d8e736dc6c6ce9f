// kaiten scenes, a plot panel: each object's quantity from t = 0 up to the frame's t, on axes
// that span the whole timeline, so the curve grows as the animation plays.
#include "detail/frame_impl.h"
#include "math/metrics.h"
#include "tracks.h"

namespace kaiten::scenes {

using namespace detail;

// A plot panel: each object's quantity from t = 0 up to the frame's t, on axes that span the
// whole timeline, so the curve grows as the animation plays.
// The whole curves of a plot panel, computed once: a frame draws their prefix.
const Plot& FrameRenderer::Impl::full_plot(std::size_t p) {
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

void FrameRenderer::Impl::draw_plot_panel(Canvas& canvas, std::size_t p, double t) {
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

}  // namespace kaiten::scenes
