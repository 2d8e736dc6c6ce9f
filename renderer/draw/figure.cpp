#include "figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "math/scalar.h"

namespace kaiten {

Layout Layout::grid(int width, int height, int rows, int cols, float margin, float gap, float title_height,
                    float caption_height) {
  if (rows < 1 || cols < 1) throw std::invalid_argument("a layout needs at least one row and one column");
  Layout l;
  const float avail_w = float(width) - 2 * margin - float(cols - 1) * gap;
  const float avail_h = float(height) - 2 * margin - float(rows - 1) * gap - caption_height - (caption_height > 0 ? gap : 0);
  const float cw = avail_w / float(cols), ch = avail_h / float(rows);
  if (cw <= 1 || ch <= title_height + 1) throw std::invalid_argument("the canvas is too small for the layout");
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const float x = margin + float(c) * (cw + gap), y = margin + float(r) * (ch + gap);
      l.title.push_back({x, y, cw, title_height});
      l.content.push_back({x, y + title_height, cw, ch - title_height});
    }
  l.caption = {margin, float(height) - margin - caption_height, float(width) - 2 * margin, caption_height};
  return l;
}

void draw_panel(Canvas& canvas, const Typesetter& text, const Box& content, const Box& title_box, std::string_view title,
                const PanelStyle& style) {
  if (style.fill) canvas.fill_rect(content.x, content.y, content.w, content.h, {style.background, 1});
  const Vec2f frame[4] = {{content.x, content.y}, {content.x + content.w, content.y},
                          {content.x + content.w, content.y + content.h}, {content.x, content.y + content.h}};
  Stroke border = solid_stroke(style.border_width, style.border);
  border.join = Join::Miter;
  canvas.stroke(frame, border, true);
  if (!title.empty() && title_box.h > 0) {
    TextStyle s;
    s.size = style.title_size, s.paint = {style.title_color, 1};
    s.halign = HAlign::Center, s.valign = VAlign::Middle;
    while (s.size > 8 && text.measure(title, s).width > title_box.w - 8) s.size -= 1;  // shrink to fit
    const Canvas::Clip outer = canvas.clip();
    canvas.set_clip(int(std::floor(title_box.x)), int(std::floor(title_box.y)), int(std::ceil(title_box.x + title_box.w)),
                    int(std::ceil(title_box.y + title_box.h)));  // a title stays in its strip
    text.draw(canvas, title_box.centre(), title, s);
    canvas.set_clip(outer.x0, outer.y0, outer.x1, outer.y1);
  }
}

void draw_caption(Canvas& canvas, const Typesetter& text, const Box& box, std::string_view caption, float size, Vec3f color) {
  if (caption.empty() || box.h <= 0) return;
  TextStyle s;
  s.size = size, s.paint = {color, 1};
  s.halign = HAlign::Center, s.valign = VAlign::Middle;
  while (s.size > 8 && text.measure(caption, s).width > box.w - 8) s.size -= 1;  // shrink to fit
  const Canvas::Clip outer = canvas.clip();
  canvas.set_clip(int(std::floor(box.x)), int(std::floor(box.y)), int(std::ceil(box.x + box.w)), int(std::ceil(box.y + box.h)));
  text.draw(canvas, box.centre(), caption, s);
  canvas.set_clip(outer.x0, outer.y0, outer.x1, outer.y1);
}

Vec2f Frame2D::to_canvas(double x, double y) const {
  double sx = box.w / (x1 - x0), sy = box.h / (y1 - y0);
  double ox = box.x, oy = box.y;
  if (equal_aspect) {  // the smaller scale on both axes, centred
    const double s = std::min(sx, sy);
    ox += (box.w - s * (x1 - x0)) / 2, oy += (box.h - s * (y1 - y0)) / 2;
    sx = sy = s;
  }
  return {float(ox + (x - x0) * sx), float(oy + (y1 - y) * sy)};
}

float Frame2D::scale() const { return to_canvas(x0 + 1, y0).x - to_canvas(x0, y0).x; }

void arrow_2d(Canvas& canvas, Vec2f from, Vec2f to, const Stroke& stroke, float head) {
  const float len = length(to - from);
  if (len < 1e-3f) return;
  const Vec2f d = (to - from) / len, side{-d.y, d.x};
  const float h = std::min(head, len * 0.6f);
  Stroke shaft = stroke;
  shaft.cap = Cap::Butt;
  const Vec2f line[2] = {from, to - d * (h * 0.7f)};
  canvas.stroke(line, shaft);
  const Vec2f tri[3] = {to, to - d * h + side * (h * 0.42f), to - d * h - side * (h * 0.42f)};
  canvas.fill_polygon(tri, stroke.paint);
}

void arc_2d(Canvas& canvas, Vec2f c, float r, float a0, float a1, const Stroke& stroke, float head) {
  // A point every 2 pixels, at most 20,000 (a huge arc's chords then stray < 0.1 px at 1e8 px).
  const int n = std::clamp(int(std::min(std::ceil(std::abs(a1 - a0) * r / 2), 2e4f)), 8, 20000);
  std::vector<Vec2f> pts;
  for (int i = 0; i <= n; ++i) {
    const float a = a0 + (a1 - a0) * float(i) / float(n);
    pts.push_back({c.x + r * std::cos(a), c.y - r * std::sin(a)});  // y down: counter-clockwise as seen
  }
  if (head > 0 && pts.size() >= 3) {
    // The head along the arc's end tangent.
    const float a = a1, sign = a1 > a0 ? 1.0f : -1.0f;
    const Vec2f tip = pts.back(), tangent{-std::sin(a) * sign, -std::cos(a) * sign};
    std::vector<Vec2f> body;
    const float cut = head * 0.7f / std::max(r, 1.0f);
    for (const Vec2f& p : pts) {
      const float ang = std::atan2(c.y - p.y, p.x - c.x);
      if (std::abs(std::remainder(ang - a1, 2 * pi<float>)) > cut) body.push_back(p);
    }
    Stroke s = stroke;
    s.cap = Cap::Butt;
    canvas.stroke(body, s);
    const Vec2f side{-tangent.y, tangent.x};
    const Vec2f tri[3] = {tip, tip - tangent * head + side * (head * 0.42f), tip - tangent * head - side * (head * 0.42f)};
    canvas.fill_polygon(tri, stroke.paint);
    return;
  }
  canvas.stroke(pts, stroke);
}

void grid_2d(Canvas& canvas, const Frame2D& f, double step, const Stroke& stroke) {
  if (!(step > 0)) return;
  for (double x = std::ceil(f.x0 / step) * step; x <= f.x1 + 1e-9; x += step) {
    const Vec2f l[2] = {f.to_canvas(x, f.y0), f.to_canvas(x, f.y1)};
    canvas.stroke(l, stroke);
  }
  for (double y = std::ceil(f.y0 / step) * step; y <= f.y1 + 1e-9; y += step) {
    const Vec2f l[2] = {f.to_canvas(f.x0, y), f.to_canvas(f.x1, y)};
    canvas.stroke(l, stroke);
  }
}

namespace {
std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-') s = "−" + s.substr(1);  // a real minus sign
  return s;
}
}  // namespace

void draw_axes_2d(Canvas& canvas, const Typesetter& text, const Frame2D& f, const Axes2D& axes) {
  const Vec3f ink{0.12f, 0.12f, 0.14f}, soft{0.62f, 0.62f, 0.66f};
  const float s = f.scale();
  grid_2d(canvas, f, axes.grid, solid_stroke(1, {0.86f, 0.86f, 0.89f}));
  if (axes.unit_circle) canvas.stroke(circle_polygon(f.to_canvas(0, 0), s), solid_stroke(1.5f, soft), true);
  if (!axes.axes) return;
  // The axes cross at the origin, or at the nearest edge when it is out of view.
  const double ax = std::clamp(0.0, f.x0, f.x1), ay = std::clamp(0.0, f.y0, f.y1);
  const Stroke axis = solid_stroke(1.8f, ink);
  arrow_2d(canvas, f.to_canvas(f.x0, ay), f.to_canvas(f.x1, ay), axis, 11);
  arrow_2d(canvas, f.to_canvas(ax, f.y0), f.to_canvas(ax, f.y1), axis, 11);
  TextStyle t;
  t.size = axes.font_size, t.paint = {ink, 1};
  t.halign = HAlign::Right, t.valign = VAlign::Top;
  text.draw(canvas, f.to_canvas(f.x1, ay) + Vec2f{-2, 6}, axes.x_label, t);
  t.halign = HAlign::Left, t.valign = VAlign::Top;
  text.draw(canvas, f.to_canvas(ax, f.y1) + Vec2f{8, 0}, axes.y_label, t);
  if (!(axes.grid > 0) || !axes.ticks) return;
  // Tick numbers on every grid line, or every 2nd, 5th, 10th, 20th, ... (round multiples of
  // the grid), whichever first leaves room between neighbours; none at the crossing.
  TextStyle n = t;
  n.size = axes.font_size * 0.82f, n.paint = {{0.35f, 0.35f, 0.38f}, 1};
  const float tick = 4;
  const auto decimals = [](double step) {  // the fewest that write every multiple of step exactly
    int d = 0;
    while (d < 12 && std::abs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6 * step * std::pow(10.0, d)) ++d;
    return d;
  };
  const auto label = [&](double v, double step) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals(step), std::abs(v) < step * 1e-9 ? 0.0 : v);
    std::string out = buf;
    return out[0] == '-' ? "\u2212" + out.substr(1) : out;  // a real minus sign
  };
  const auto step_for = [&](double lo, double hi, bool horizontal) {
    for (double m = 1;; m *= 10)
      for (double k : {1.0, 2.0, 5.0}) {
        const double step = axes.grid * m * k;
        // The widest label such a step writes, from the ends of the range.
        const float widest = std::max(text.measure(label(lo, step), n).width, text.measure(label(hi, step), n).width);
        const float room = horizontal ? widest + 14 : n.size * 1.6f;
        if (step * s >= std::max(36.0f, room) || step > (hi - lo)) return step;
      }
  };
  // Where the x axis's name begins: a tick number that would reach it is left out (the tick stays).
  const float x_label_left = f.to_canvas(f.x1, ay).x - 2 - text.measure(axes.x_label, t).width;
  const auto ticks = [&](double lo, double hi, double cross, bool horizontal) {
    const double step = step_for(lo, hi, horizontal);
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi - step * 0.5; ++k) {
      const double v = k * step;
      if (std::abs(v - cross) < step * 1e-6) continue;
      const Vec2f p = horizontal ? f.to_canvas(v, ay) : f.to_canvas(ax, v);
      const Vec2f along = horizontal ? Vec2f{0, tick} : Vec2f{tick, 0};
      const Vec2f l[2] = {p - along, p + along};
      canvas.stroke(l, solid_stroke(1.2f, ink));
      n.halign = horizontal ? HAlign::Center : HAlign::Right, n.valign = horizontal ? VAlign::Top : VAlign::Middle;
      if (horizontal && !axes.x_label.empty() && p.x + text.measure(label(v, step), n).width / 2 + 6 > x_label_left) continue;
      text.draw(canvas, horizontal ? p + Vec2f{0, tick + 2} : p + Vec2f{-tick - 3, 0}, label(v, step), n);
    }
  };
  ticks(f.x0, f.x1, ax, true);
  ticks(f.y0, f.y1, ay, false);
}

void draw_complex_plane(Canvas& canvas, const Typesetter& text, const Box& box, bool powers_of_i) {
  Frame2D f{box, -1.6, 1.6, -1.45, 1.45, true};
  const float s = f.scale();
  const Vec3f ink{0.12f, 0.12f, 0.14f}, soft{0.75f, 0.75f, 0.78f}, accent{0.85f, 0.30f, 0.10f};
  grid_2d(canvas, f, 0.5, solid_stroke(1, {0.9f, 0.9f, 0.92f}));
  const Vec2f o = f.to_canvas(0, 0);
  canvas.stroke(circle_polygon(o, s), solid_stroke(1.5f, soft), true);  // |z| = 1
  arrow_2d(canvas, f.to_canvas(-1.5, 0), f.to_canvas(1.5, 0), solid_stroke(2, ink), 12);
  arrow_2d(canvas, f.to_canvas(0, -1.35), f.to_canvas(0, 1.38), solid_stroke(2, ink), 12);
  TextStyle t;
  t.size = std::clamp(s * 0.13f, 12.0f, 22.0f), t.paint = {ink, 1};
  t.halign = HAlign::Right, t.valign = VAlign::Top;
  text.draw(canvas, f.to_canvas(1.5, -0.06), "Re", t);
  t.halign = HAlign::Left, t.valign = VAlign::Top;
  text.draw(canvas, f.to_canvas(0.06, 1.38), "Im", t);
  if (!powers_of_i) return;
  struct P { double x, y; const char* name; HAlign h; VAlign v; double dx, dy; };
  const P points[4] = {{1, 0, "1", HAlign::Left, VAlign::Bottom, 0.07, 0.06}, {0, 1, "i", HAlign::Left, VAlign::Bottom, 0.07, 0.06},
                       {-1, 0, "-1", HAlign::Right, VAlign::Bottom, -0.07, 0.06}, {0, -1, "-i", HAlign::Left, VAlign::Top, 0.07, -0.06}};
  for (const P& p : points) {
    canvas.fill_circle(f.to_canvas(p.x, p.y), std::max(4.0f, s * 0.035f), {accent, 1});
    TextStyle l = t;
    l.halign = p.h, l.valign = p.v, l.paint = {accent, 1}, l.size = t.size * 1.1f;
    text.draw(canvas, f.to_canvas(p.x + p.dx, p.y + p.dy), p.name, l);
  }
  // The four quarter turns of multiplying by i, each labelled.
  const Stroke turn = solid_stroke(2.5f, accent, 0.8f);
  for (int k = 0; k < 4; ++k) {
    const float a0 = float(k) * pi<float> / 2 + 0.12f, a1 = float(k + 1) * pi<float> / 2 - 0.12f;
    arc_2d(canvas, o, s * 0.62f, a0, a1, turn, 11);
    const float am = (a0 + a1) / 2;
    TextStyle l = t;
    l.halign = HAlign::Center, l.valign = VAlign::Middle, l.paint = {accent, 1}, l.size = t.size * 0.85f;
    text.draw(canvas, {o.x + s * 0.45f * std::cos(am), o.y - s * 0.45f * std::sin(am)}, "×i", l);
  }
  TextStyle note = t;
  note.halign = HAlign::Left, note.valign = VAlign::Bottom, note.size = t.size * 0.8f;
  text.draw(canvas, f.to_canvas(-1.55, -1.4), "each ×i: 90° counter-clockwise", note);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}


namespace {
struct Ranges {
  double xlo, xhi, ylo, yhi;
};
// The data ranges a plot is drawn over: as given, or the data's with room above and below.
Ranges ranges_of(const Plot& plot) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const Series& s : plot.series)
    for (const auto& p : s.points) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
      xlo = std::min(xlo, p[0]), xhi = std::max(xhi, p[0]), ylo = std::min(ylo, p[1]), yhi = std::max(yhi, p[1]);
    }
  if (plot.x_range) xlo = (*plot.x_range)[0], xhi = (*plot.x_range)[1];
  if (plot.y_range) ylo = (*plot.y_range)[0], yhi = (*plot.y_range)[1];
  if (!(xhi > xlo)) xlo = std::isfinite(xlo) ? xlo - 1 : 0, xhi = xlo + 2;
  if (!(yhi > ylo)) ylo = std::isfinite(ylo) ? ylo - 1 : 0, yhi = ylo + 2;
  if (!plot.y_range) {  // breathing room above and below the data
    const double pad = (yhi - ylo) * 0.06;
    ylo -= pad, yhi += pad;
  }
  return {xlo, xhi, ylo, yhi};
}
}  // namespace

Corner quietest_corner(const Plot& plot) {
  const Ranges r = ranges_of(plot);
  // Points in the third of the width and the 40% of the height at each place.
  int count[6] = {0, 0, 0, 0, 0, 0};
  for (const Series& s : plot.series)
    for (const auto& p : s.points) {
      const double u = (p[0] - r.xlo) / (r.xhi - r.xlo), v = (p[1] - r.ylo) / (r.yhi - r.ylo);
      const bool right = u > 2.0 / 3, left = u < 1.0 / 3, top = v > 0.6, bottom = v < 0.4, middle = v > 0.3 && v < 0.7;
      count[0] += right && top, count[1] += left && top, count[2] += right && bottom, count[3] += left && bottom;
      count[4] += right && middle, count[5] += left && middle;
    }
  return Corner(std::min_element(std::begin(count), std::end(count)) - std::begin(count));
}

void draw_plot(Canvas& canvas, const Typesetter& text, const Box& box, const Plot& plot) {
  const auto [xlo, xhi, ylo, yhi] = ranges_of(plot);
  const float fs = plot.font_size;
  TextStyle label;
  label.size = fs, label.paint = {{0.15f, 0.15f, 0.17f}, 1};
  // Room for the title, the tick labels and the axis labels.
  const float left = fs * 4.2f, bottom = fs * 3.2f, top = plot.title.empty() ? fs : fs * 2.6f, right = fs * 1.2f;
  const Box area{box.x + left, box.y + top, box.w - left - right, box.h - top - bottom};
  if (area.w < 20 || area.h < 20) throw std::invalid_argument("the plot's box is too small to draw in");
  const Frame2D f{area, xlo, xhi, ylo, yhi, false};
  const Vec3f ink{0.2f, 0.2f, 0.22f};
  const auto xt = nice_ticks(xlo, xhi), yt = nice_ticks(ylo, yhi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  const Stroke gridline = solid_stroke(1, {0.88f, 0.88f, 0.9f}, 1, Cap::Butt), tick = solid_stroke(1.5f, ink, 1, Cap::Butt);
  for (double x : xt) {
    const Vec2f a = f.to_canvas(x, ylo), b = f.to_canvas(x, yhi);
    if (plot.grid) { const Vec2f l[2] = {a, b}; canvas.stroke(l, gridline); }
    const Vec2f t[2] = {a, a + Vec2f{0, fs * 0.4f}};  // ticks and their gaps in proportion to the text
    canvas.stroke(t, tick);
    TextStyle s = label;
    s.halign = HAlign::Center, s.valign = VAlign::Top, s.size = fs * 0.85f;
    text.draw(canvas, a + Vec2f{0, fs * 0.6f}, tick_label(x, xstep), s);
  }
  for (double y : yt) {
    const Vec2f a = f.to_canvas(xlo, y), b = f.to_canvas(xhi, y);
    if (plot.grid) { const Vec2f l[2] = {a, b}; canvas.stroke(l, gridline); }
    const Vec2f t[2] = {a, a - Vec2f{fs * 0.4f, 0}};
    canvas.stroke(t, tick);
    TextStyle s = label;
    s.halign = HAlign::Right, s.valign = VAlign::Middle, s.size = fs * 0.85f;
    text.draw(canvas, a - Vec2f{fs * 0.6f, 0}, tick_label(y, ystep), s);
  }
  // The series; values beyond the y range are held at its edge.
  for (const Series& s : plot.series) {
    std::vector<Vec2f> pts;
    for (const auto& p : s.points)
      if (std::isfinite(p[0]) && std::isfinite(p[1])) pts.push_back(f.to_canvas(p[0], std::clamp(p[1], ylo, yhi)));
    canvas.stroke(pts, s.stroke);
  }
  const Vec2f frame[4] = {{area.x, area.y}, {area.x + area.w, area.y}, {area.x + area.w, area.y + area.h}, {area.x, area.y + area.h}};
  Stroke border = solid_stroke(1.5f, ink);
  border.join = Join::Miter;
  canvas.stroke(frame, border, true);
  if (!plot.title.empty()) {
    TextStyle s = label;
    s.size = fs * 1.15f, s.halign = HAlign::Center, s.valign = VAlign::Middle;
    text.draw(canvas, {area.x + area.w / 2, box.y + top / 2}, plot.title, s);
  }
  if (!plot.x_label.empty()) {
    TextStyle s = label;
    s.halign = HAlign::Center, s.valign = VAlign::Bottom;
    text.draw(canvas, {area.x + area.w / 2, box.y + box.h - fs * 0.3f}, plot.x_label, s);
  }
  if (!plot.y_label.empty()) {
    TextStyle s = label;
    s.halign = HAlign::Center, s.valign = VAlign::Top, s.angle = pi<float> / 2;  // reads upwards
    text.draw(canvas, {box.x + fs * 0.3f, area.y + area.h / 2}, plot.y_label, s);
  }
  if (plot.legend && !plot.series.empty()) {
    float w = 0;
    TextStyle s = label;
    s.size = fs * 0.9f, s.valign = VAlign::Middle;
    for (const Series& ser : plot.series) {
      TextStyle named = s;
      named.markup = ser.label_markup;
      w = std::max(w, text.measure(ser.label, named).width);
    }
    const float row = fs * 1.5f, lw = w + fs * 3.6f, lh = row * float(plot.series.size()) + fs * 0.6f;
    const Corner corner = plot.legend_corner ? *plot.legend_corner : quietest_corner(plot);
    const bool right = corner == Corner::TopRight || corner == Corner::BottomRight || corner == Corner::MiddleRight;
    const bool top = corner == Corner::TopRight || corner == Corner::TopLeft;
    const bool middle = corner == Corner::MiddleRight || corner == Corner::MiddleLeft;
    const float y = top ? area.y + 10 : middle ? area.y + (area.h - lh) / 2 : area.y + area.h - lh - 10;
    const Box lb{right ? area.x + area.w - lw - 10 : area.x + 10, y, lw, lh};
    canvas.fill_rect(lb.x, lb.y, lb.w, lb.h, {{1, 1, 1}, 0.88f});
    const Vec2f lf[4] = {{lb.x, lb.y}, {lb.x + lb.w, lb.y}, {lb.x + lb.w, lb.y + lb.h}, {lb.x, lb.y + lb.h}};
    canvas.stroke(lf, solid_stroke(1, {0.7f, 0.7f, 0.72f}), true);
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
      const float y = lb.y + fs * 0.3f + row * (float(i) + 0.5f);
      const Vec2f sample[2] = {{lb.x + fs * 0.5f, y}, {lb.x + fs * 2.5f, y}};
      canvas.stroke(sample, plot.series[i].stroke);
      TextStyle named = s;
      named.markup = plot.series[i].label_markup;
      text.draw(canvas, {lb.x + fs * 3.0f, y}, plot.series[i].label, named);
    }
  }
}

}  // namespace kaiten
