#include "canvas.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "math/scalar.h"

namespace kaiten {

Coverage::Coverage(int x0, int y0, int width, int height)
    : x0_(x0), y0_(y0), w_(std::max(0, width)), h_(std::max(0, height)), cov_(std::size_t(w_) * std::size_t(h_), 0.0f) {}

double Coverage::total() const {
  double s = 0;
  for (float c : cov_) s += c;
  return s;
}

void Coverage::combine(const Coverage& o, Combine how) {
  const int xa = std::max(x0_, o.x0_), ya = std::max(y0_, o.y0_);
  const int xb = std::min(x0_ + w_, o.x0_ + o.w_), yb = std::min(y0_ + h_, o.y0_ + o.h_);
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) {
      float& d = at(x, y);
      const float c = o.at(x, y);
      d = how == Combine::Max ? std::max(d, c) : std::min(1.0f, d + c);
    }
}

void StrokePieces::add_to(Coverage& coverage, float weight) const {
  for (const auto& b : bodies) coverage.add_polygon(b, weight, Coverage::Combine::Add);
  for (const auto& e : extras) coverage.add_polygon(e, weight, Coverage::Combine::Max);
}

void Coverage::add_polygon(std::span<const Vec2f> points, float weight, Combine combine) {
  if (points.size() < 3 || empty() || !(weight > 0)) return;
  float minx = points[0].x, maxx = minx, miny = points[0].y, maxy = miny;
  for (const Vec2f& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;  // nothing sensible to cover
    minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
  }
  // The polygon's own box inside this coverage: accumulate only there.
  const int bx = std::max(x0_, int(std::floor(minx))), by = std::max(y0_, int(std::floor(miny)));
  const int bx1 = std::min(x0_ + w_, int(std::ceil(maxx))), by1 = std::min(y0_ + h_, int(std::ceil(maxy)));
  if (bx >= bx1 || by >= by1) return;
  const int W = bx1 - bx, H = by1 - by, stride = W + 2;
  acc_.assign(std::size_t(stride) * std::size_t(H), 0.0f);

  // One edge's signed area into the accumulation rows (after font-rs, R. Levien 2016):
  // each cell receives the area the edge sweeps to its right within the row, so a prefix
  // sum along the row gives the exact covered area of every pixel.
  const auto line = [&](float xa, float ya, float xb, float yb) {
    if (ya == yb) return;
    float dir = 1;
    if (ya > yb) std::swap(xa, xb), std::swap(ya, yb), dir = -1;
    const float dxdy = (xb - xa) / (yb - ya);
    const int ystart = std::max(0, int(std::floor(ya))), yend = std::min(H, int(std::ceil(yb)));
    for (int y = ystart; y < yend; ++y) {
      const float top = std::max(float(y), ya), bottom = std::min(float(y + 1), yb);
      const float d = (bottom - top) * dir;
      const float x0 = xa + (top - ya) * dxdy, x1 = xa + (bottom - ya) * dxdy;
      const float lo = std::clamp(std::min(x0, x1), 0.0f, float(W)), hi = std::clamp(std::max(x0, x1), 0.0f, float(W));
      float* row = acc_.data() + std::size_t(y) * std::size_t(stride);
      const int c0 = int(std::floor(lo)), c1 = int(std::ceil(hi));
      if (c1 <= c0 + 1) {  // the edge stays in one column of the row
        const float xm = 0.5f * (lo + hi) - float(c0);
        row[c0] += d * (1 - xm);
        row[c0 + 1] += d * xm;
      } else {
        const float s = 1.0f / (hi - lo);
        const float f0 = lo - float(c0), a0 = 0.5f * s * (1 - f0) * (1 - f0);
        const float f1 = hi - float(c1) + 1, am = 0.5f * s * f1 * f1;
        row[c0] += d * a0;
        if (c1 == c0 + 2) {
          row[c0 + 1] += d * (1 - a0 - am);
        } else {
          const float a1 = s * (1.5f - f0);
          row[c0 + 1] += d * (a1 - a0);
          for (int c = c0 + 2; c < c1 - 1; ++c) row[c] += d * s;
          const float a2 = a1 + float(c1 - c0 - 3) * s;
          row[c1 - 1] += d * (1 - a2 - am);
        }
        row[c1] += d * am;
      }
    }
  };
  // Edges crossing the box's left or right side are split there; the outer parts then lie
  // on the side (x clamped), which keeps every pixel's winding, and so its area, exact.
  const auto edge = [&](Vec2f p, Vec2f q) {
    p = p - Vec2f{float(bx), float(by)}, q = q - Vec2f{float(bx), float(by)};
    float cuts[4] = {0, 1, 1, 1};
    int n = 1;
    for (float wall : {0.0f, float(W)})
      if ((p.x - wall) * (q.x - wall) < 0) cuts[n++] = (wall - p.x) / (q.x - p.x);
    if (n == 3 && cuts[1] > cuts[2]) std::swap(cuts[1], cuts[2]);  // both walls crossed: in order
    cuts[n] = 1;
    for (int i = 0; i < n; ++i) {
      const Vec2f a = lerp(p, q, cuts[i]), b = lerp(p, q, cuts[i + 1]);
      line(a.x, a.y, b.x, b.y);
    }
  };
  for (std::size_t i = 0; i < points.size(); ++i) edge(points[i], points[(i + 1) % points.size()]);
  for (int y = 0; y < H; ++y) {
    const float* row = acc_.data() + std::size_t(y) * std::size_t(stride);
    float* out = &at(bx, by + y);
    float sum = 0;
    for (int x = 0; x < W; ++x) {
      sum += row[x];
      const float c = std::min(1.0f, std::abs(sum)) * weight;
      out[x] = combine == Combine::Max ? std::max(out[x], c) : std::min(1.0f, out[x] + c);
    }
  }
}

std::vector<Vec2f> circle_polygon(Vec2f centre, float radius) {
  // n sides keep the outline within 0.02 px of the circle; the radius is scaled so the
  // polygon's area is exactly pi r^2.
  const int n = std::max(12, int(std::ceil(5 * pi<float> * std::sqrt(std::max(radius, 0.0f)))));
  // The unit polygon for each n is computed once per thread (trails draw thousands of discs).
  thread_local std::map<int, std::vector<Vec2f>> unit;
  auto& u = unit[n];
  if (u.empty()) {
    const double k = std::sqrt(2 * pi<double> / (n * std::sin(2 * pi<double> / n)));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * pi<double> * i / n;
      u.push_back({float(k * std::cos(a)), float(k * std::sin(a))});
    }
  }
  std::vector<Vec2f> pts(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) pts[i] = centre + u[i] * radius;
  return pts;
}

std::vector<Vec2f> ring_polygon(Vec2f centre, float radius, float width) {
  std::vector<Vec2f> ring = circle_polygon(centre, radius);
  if (width <= 0 || width >= radius) return ring;
  const std::vector<Vec2f> hole = circle_polygon(centre, radius - width);
  ring.push_back(ring.front());  // the bridge to the hole and back cancels out
  ring.insert(ring.end(), hole.rbegin(), hole.rend());
  ring.push_back(hole.back());
  return ring;
}

namespace {

// The part [t0, t1] of the segment a -> b inside the window (Liang-Barsky); empty when t0 > t1.
std::pair<float, float> inside_part(Vec2f a, Vec2f b, const Window& w) {
  float t0 = 0, t1 = 1;
  const Vec2f d = b - a;
  const auto edge = [&](float p, float q) {  // p t <= q
    if (p == 0) {
      if (q < 0) t0 = 1, t1 = 0;
      return;
    }
    const float r = q / p;
    if (p < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
  };
  edge(-d.x, a.x - w.x0), edge(d.x, w.x1 - a.x), edge(-d.y, a.y - w.y0), edge(d.y, w.y1 - a.y);
  return {t0, t1};
}

// Split a polyline into its dashes: on, off, on, off... by arc length, inside the window.
std::vector<std::vector<Vec2f>> dashes(std::span<const Vec2f> line, const std::vector<float>& pattern, float offset, const Window& window) {
  float period = 0;
  for (float d : pattern) period += std::max(d, 0.0f);
  if (pattern.empty() || !(period > 0)) return {std::vector<Vec2f>(line.begin(), line.end())};
  std::vector<std::vector<Vec2f>> out;
  std::size_t k = 0;
  float left = std::max(pattern[0], 0.0f);
  bool on = true;
  const auto next = [&] {
    k = (k + 1) % pattern.size();
    left = std::max(pattern[k], 0.0f);
    on = k % 2 == 0;
  };
  // Move along the pattern by `len` without drawing: whole periods at once.
  const auto skip = [&](float len) {
    while (len > 0) {
      if (len < left) {
        left -= len;
        return;
      }
      len -= left;
      next();
      len = std::fmod(len, period);  // at an element's start, a period comes back to it
    }
  };
  skip(std::fmod(std::max(offset, 0.0f), period));  // start partway into the pattern
  bool drawing = false;  // whether out.back() is the dash being drawn
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec2f a0 = line[i], b = line[i + 1];
    const float full = length(b - a0);
    const auto [t0, t1] = inside_part(a0, b, window);
    if (!(full > 0) || t0 > t1) {  // wholly outside: the pattern moves on
      skip(full);
      drawing = false;
      continue;
    }
    if (t0 > 0) skip(full * t0), drawing = false;
    Vec2f a = a0 + (b - a0) * t0;
    const Vec2f end = a0 + (b - a0) * t1;
    if (on && !drawing) out.push_back({a}), drawing = true;
    float seg = full * (t1 - t0);
    while (seg > 0) {
      const float step = std::min(seg, left);
      const Vec2f p = a + (end - a) * (step / seg);
      if (on) out.back().push_back(p);
      a = p, seg -= step, left -= step;
      if (left <= 0) {
        next();
        drawing = on;
        if (on) out.push_back({a});
      }
    }
    if (t1 < 1) skip(full * (1 - t1)), drawing = false;
  }
  std::erase_if(out, [](const std::vector<Vec2f>& d) { return d.size() < 2; });
  return out;
}

}  // namespace

StrokePieces stroke_pieces(std::span<const Vec2f> polyline, const Stroke& s, bool closed, const Window& window) {
  StrokePieces pieces;
  const float h = s.width / 2;
  if (polyline.empty() || !(h > 0)) return pieces;
  if (!s.dash.empty()) {
    std::vector<Vec2f> path(polyline.begin(), polyline.end());
    if (closed) path.push_back(polyline.front());
    Stroke solid = s;
    solid.dash.clear();
    for (const auto& d : dashes(path, s.dash, s.dash_offset, window)) {
      auto p = stroke_pieces(d, solid, false);
      pieces.bodies.insert(pieces.bodies.end(), p.bodies.begin(), p.bodies.end());
      pieces.extras.insert(pieces.extras.end(), p.extras.begin(), p.extras.end());
    }
    return pieces;
  }
  // Drop repeated points: a zero-length segment has no direction.
  std::vector<Vec2f> pts;
  for (const Vec2f& p : polyline)
    if (pts.empty() || length(p - pts.back()) > 1e-6f) pts.push_back(p);
  if (closed && pts.size() > 2 && length(pts.front() - pts.back()) <= 1e-6f) pts.pop_back();
  if (pts.size() == 1) {  // a dot
    if (s.cap == Cap::Round) pieces.extras.push_back(circle_polygon(pts[0], h));
    if (s.cap == Cap::Square) pieces.extras.push_back({pts[0] + Vec2f{-h, -h}, pts[0] + Vec2f{h, -h}, pts[0] + Vec2f{h, h}, pts[0] + Vec2f{-h, h}});
    return pieces;
  }
  const std::size_t n = pts.size(), segments = closed ? n : n - 1;
  const auto dir = [&](std::size_t i) { return normalize(pts[(i + 1) % n] - pts[i]); };
  for (std::size_t i = 0; i < segments; ++i) {  // the rectangle of each segment
    const Vec2f a = pts[i], b = pts[(i + 1) % n], d = dir(i), nrm{-d.y * h, d.x * h};
    pieces.bodies.push_back({a + nrm, b + nrm, b - nrm, a - nrm});
  }
  // Joins at the inner vertices (all of them when closed).
  for (std::size_t v = closed ? 0 : 1; v < (closed ? n : n - 1); ++v) {
    const Vec2f p = pts[v], d0 = dir((v + n - 1) % n), d1 = dir(v);
    const float turn = cross(d0, d1);
    if (std::abs(turn) < 1e-6f && dot(d0, d1) > 0) continue;  // straight on: the rectangles meet exactly
    if (s.join == Join::Round) {
      pieces.extras.push_back(circle_polygon(p, h));
      continue;
    }
    // The outer side is opposite the turn.
    const float side = turn > 0 ? -1.0f : 1.0f;
    const Vec2f o0 = p + Vec2f{-d0.y, d0.x} * (h * side), o1 = p + Vec2f{-d1.y, d1.x} * (h * side);
    const Vec2f bisector = normalize(normalize(o0 - p) + normalize(o1 - p));
    const float cos_half = dot(bisector, normalize(o0 - p));
    if (s.join == Join::Miter && cos_half > 0.25f) {  // miter limit 4 (as SVG's default)
      pieces.extras.push_back({p, o0, p + bisector * (h / cos_half), o1});
    } else {
      pieces.extras.push_back({p, o0, o1});
    }
  }
  if (!closed && s.cap != Cap::Butt) {  // caps at both ends
    for (int end = 0; end < 2; ++end) {
      const Vec2f p = end ? pts[n - 1] : pts[0];
      const Vec2f out = end ? dir(n - 2) : -dir(0);
      if (s.cap == Cap::Round) {
        pieces.extras.push_back(circle_polygon(p, h));
      } else {
        const Vec2f nrm{-out.y * h, out.x * h}, far = p + out * h;
        pieces.extras.push_back({p + nrm, far + nrm, far - nrm, p - nrm});
      }
    }
  }
  return pieces;
}

Canvas::Canvas(int width, int height, Vec3f background) : w_(width), h_(height), clip_x1_(width), clip_y1_(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw std::invalid_argument("canvas size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be 1 to 16384 on each side");
  blocks_x_ = (w_ + kBlock - 1) / kBlock;
  blocks_.assign(std::size_t(blocks_x_) * std::size_t((h_ + kBlock - 1) / kBlock), {});  // filled on first touch
  background_ = background;
}

Canvas Canvas::transparent(int width, int height, Vec3f background) {
  Canvas c(width, height, background);
  c.transparent_ = true;
  c.alphas_.resize(c.blocks_.size());
  return c;
}

Canvas Canvas::from_image(Image image, Encoding encoding, bool keep_alpha, Vec3f background) {
  Canvas c(1, 1, background);
  c.w_ = image.width, c.h_ = image.height;
  if (c.w_ < 1 || c.h_ < 1) throw std::invalid_argument("a canvas needs an image with pixels");
  c.reset_clip();
  c.blocks_x_ = (c.w_ + kBlock - 1) / kBlock;
  c.blocks_.assign(std::size_t(c.blocks_x_) * std::size_t((c.h_ + kBlock - 1) / kBlock), {});  // decoded on first touch
  for (std::size_t i = 3; i < image.rgba.size() && c.source_opaque_; i += 4) c.source_opaque_ = image.rgba[i] == 255;
  c.source_ = std::move(image);
  c.source_encoding_ = encoding;
  if (keep_alpha && !c.source_opaque_) c.transparent_ = true, c.alphas_.resize(c.blocks_.size());
  return c;
}

std::vector<Vec3f>& Canvas::block(int bx, int by) const {
  std::vector<Vec3f>& b = blocks_[std::size_t(by) * std::size_t(blocks_x_) + std::size_t(bx)];
  if (!b.empty()) return b;
  const std::size_t n = std::size_t(kBlock) * kBlock;
  std::vector<float>* alpha = transparent_ ? &alphas_[std::size_t(by) * std::size_t(blocks_x_) + std::size_t(bx)] : nullptr;
  if (source_.width == 0) {  // a canvas of one colour until drawn on (a transparent one: of none)
    b.assign(n, transparent_ ? Vec3f{} : background_);
    if (alpha) alpha->assign(n, 0.0f);
    return b;
  }
  b.resize(n);
  if (alpha) alpha->resize(n);
  const float* lut = decode_table(source_encoding_);
  for (int y = by * kBlock; y < std::min(h_, (by + 1) * kBlock); ++y)
    for (int x = bx * kBlock; x < std::min(w_, (bx + 1) * kBlock); ++x) {
      const std::uint8_t* p = source_.pixel(x, y);
      const Vec3f v{lut[p[0]], lut[p[1]], lut[p[2]]};
      const float a = p[3] / 255.0f;
      const std::size_t i = std::size_t(y - by * kBlock) * kBlock + std::size_t(x - bx * kBlock);
      if (alpha) {  // kept, the colour premultiplied
        b[i] = v * a, (*alpha)[i] = a;
        continue;
      }
      b[i] = p[3] == 255 ? v : Vec3f{1, 1, 1} * (1 - a) + v * a;  // an image with alpha lies over white
    }
  return b;
}

Vec3f& Canvas::at(int x, int y) {
  return block(x / kBlock, y / kBlock)[std::size_t(y % kBlock) * kBlock + std::size_t(x % kBlock)];
}

float& Canvas::alpha_at(int x, int y) {
  block(x / kBlock, y / kBlock);
  return alphas_[std::size_t(y / kBlock) * std::size_t(blocks_x_) + std::size_t(x / kBlock)][std::size_t(y % kBlock) * kBlock + std::size_t(x % kBlock)];
}

Vec3f Canvas::pixel(int x, int y) const {
  const std::size_t i = std::size_t(y % kBlock) * kBlock + std::size_t(x % kBlock);
  const Vec3f c = block(x / kBlock, y / kBlock)[i];
  if (!transparent_) return c;
  const float a = alphas_[std::size_t(y / kBlock) * std::size_t(blocks_x_) + std::size_t(x / kBlock)][i];
  return c + background_ * (1 - a);  // premultiplied, over the background
}

void Canvas::set_clip(int x0, int y0, int x1, int y1) {
  clip_x0_ = std::clamp(x0, 0, w_), clip_y0_ = std::clamp(y0, 0, h_);
  clip_x1_ = std::clamp(x1, clip_x0_, w_), clip_y1_ = std::clamp(y1, clip_y0_, h_);
}

void Canvas::blend_pixel(int x, int y, const Vec3f& color, float alpha) {
  if (x < clip_x0_ || y < clip_y0_ || x >= clip_x1_ || y >= clip_y1_ || !(alpha > 0)) return;
  Vec3f& p = at(x, y);
  const float a = std::min(alpha, 1.0f);
  p = p * (1 - a) + color * a;  // "over", in linear light (premultiplied on a transparent canvas)
  if (transparent_) {
    float& under = alpha_at(x, y);
    under = under * (1 - a) + a;
  }
}

void Canvas::note_text(TextRecord record) {
  record.owner = owner_.name, record.names = owner_.names, record.surface = owner_.surface;
  texts_.push_back(std::move(record));
}

int MarkRecord::count_in(float ax, float ay, float bx, float by) const {
  const int xa = std::max(x0, int(std::floor(ax))), ya = std::max(y0, int(std::floor(ay)));
  const int xb = std::min(x0 + width, int(std::ceil(bx))), yb = std::min(y0 + height, int(std::ceil(by)));
  int n = 0;
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) n += inked[std::size_t(y - y0) * std::size_t(width) + std::size_t(x - x0)];
  return n;
}

// The pixels of one paint, inside the clip, that show the mark clearly: its record.
void Canvas::note_mark(const Coverage& cov, const Paint& paint) {
  const int xa = std::max(clip_x0_, cov.x0()), ya = std::max(clip_y0_, cov.y0());
  const int xb = std::min(clip_x1_, cov.x0() + cov.width()), yb = std::min(clip_y1_, cov.y0() + cov.height());
  if (xa >= xb || ya >= yb) return;  // all of it outside the clip (else the bounds below come out inverted, not empty)
  int x0 = xb, y0 = yb, x1 = xa, y1 = ya;  // the bounds of the inked pixels
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x)
      if (cov.at(x, y) * paint.opacity >= MarkRecord::kInked) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
  if (x1 <= x0 || y1 <= y0) return;
  MarkRecord m{owner_.name, owner_.kind, x0, y0, x1 - x0, y1 - y0, {}};
  m.inked.resize(std::size_t(m.width) * std::size_t(m.height));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) m.inked[std::size_t(y - y0) * std::size_t(m.width) + std::size_t(x - x0)] = cov.at(x, y) * paint.opacity >= MarkRecord::kInked;
  marks_.push_back(std::move(m));
}

void Canvas::paint(const Coverage& cov, const Paint& paint) {
  if (!owner_.name.empty()) note_mark(cov, paint);
  const int xa = std::max(0, cov.x0()), ya = std::max(0, cov.y0());
  const int xb = std::min(w_, cov.x0() + cov.width()), yb = std::min(h_, cov.y0() + cov.height());
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) {
      const float c = cov.at(x, y);
      if (c > 0) blend_pixel(x, y, paint.color, c * paint.opacity);
    }
}

Coverage coverage_for(std::span<const Vec2f> points, float pad, int canvas_width, int canvas_height) {
  if (points.empty()) return {};
  float minx = points[0].x, maxx = minx, miny = points[0].y, maxy = miny;
  for (const Vec2f& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
  }
  const int x0 = std::clamp(int(std::floor(minx - pad)), 0, canvas_width), y0 = std::clamp(int(std::floor(miny - pad)), 0, canvas_height);
  const int x1 = std::clamp(int(std::ceil(maxx + pad)), 0, canvas_width), y1 = std::clamp(int(std::ceil(maxy + pad)), 0, canvas_height);
  return Coverage(x0, y0, x1 - x0, y1 - y0);
}

void Canvas::fill_polygon(std::span<const Vec2f> points, const Paint& paint) {
  Coverage cov = coverage_for(points, 1, w_, h_);
  cov.add_polygon(points);
  this->paint(cov, paint);
}

// An upright rectangle's coverage of a pixel is the product of its overlaps along x and y:
// exact, and without the polygon accumulation (a panel's background is a million pixels).
void Canvas::fill_rect(float x, float y, float width, float height, const Paint& paint) {
  const float x0 = std::min(x, x + width), x1 = std::max(x, x + width), y0 = std::min(y, y + height), y1 = std::max(y, y + height);
  if (!(x1 > x0 && y1 > y0)) return;
  const int xa = std::max(clip_x0_, int(std::floor(x0))), xb = std::min(clip_x1_, int(std::ceil(x1)));
  const int ya = std::max(clip_y0_, int(std::floor(y0))), yb = std::min(clip_y1_, int(std::ceil(y1)));
  const auto part = [](int i, float lo, float hi) { return std::clamp(std::min(float(i + 1), hi) - std::max(float(i), lo), 0.0f, 1.0f); };
  for (int py = ya; py < yb; ++py) {
    const float cy = part(py, y0, y1);
    for (int px = xa; px < xb; ++px) blend_pixel(px, py, paint.color, cy * part(px, x0, x1) * paint.opacity);
  }
}

void Canvas::fill_circle(Vec2f centre, float radius, const Paint& paint, float ring) {
  const auto pts = ring > 0 ? ring_polygon(centre, radius, ring) : circle_polygon(centre, radius);
  fill_polygon(pts, paint);
}

void Canvas::stroke(std::span<const Vec2f> polyline, const Stroke& s, bool closed) {
  const float pad = s.width * 2 + 2;  // room for caps and miters
  const auto pieces = stroke_pieces(polyline, s, closed,
                                    {float(clip_x0_) - pad, float(clip_y0_) - pad, float(clip_x1_) + pad, float(clip_y1_) + pad});
  if (pieces.empty()) return;
  Coverage cov = coverage_for(polyline, s.width * 2 + 2, w_, h_);  // room for caps and miters
  pieces.add_to(cov);
  paint(cov, s.paint);
}

void Canvas::blit(const Image& image, int x0, int y0, Encoding encoding) {
  const float* lut = decode_table(encoding);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      blend_pixel(x0 + x, y0 + y, {lut[p[0]], lut[p[1]], lut[p[2]]}, p[3] / 255.0f);
    }
}

void Canvas::put(const Image& image, int x0, int y0, Encoding encoding) {
  const float* lut = decode_table(encoding);
  for (int y = std::max(0, -y0); y < image.height && y0 + y < h_; ++y)
    for (int x = std::max(0, -x0); x < image.width && x0 + x < w_; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      const float a = p[3] / 255.0f;
      at(x0 + x, y0 + y) = Vec3f{lut[p[0]], lut[p[1]], lut[p[2]]} * (transparent_ ? a : 1.0f);
      if (transparent_) alpha_at(x0 + x, y0 + y) = a;
    }
}

void Canvas::encode_into(Image& out, Encoding encoding, bool keep_untouched) const {
  const std::uint8_t plain[3] = {encode_channel(background_.x, encoding), encode_channel(background_.y, encoding), encode_channel(background_.z, encoding)};
  for (int by = 0; by * kBlock < h_; ++by)
    for (int bx = 0; bx < blocks_x_; ++bx) {
      const bool untouched = blocks_[std::size_t(by) * std::size_t(blocks_x_) + std::size_t(bx)].empty();
      // Untouched blocks of an opaque source keep its bytes, when the encoding is the same.
      if (keep_untouched && untouched) continue;
      if (untouched && source_.width == 0) {  // the background, encoded once (nothing, on a transparent canvas)
        for (int y = by * kBlock; y < std::min(h_, (by + 1) * kBlock); ++y)
          for (int x = bx * kBlock; x < std::min(w_, (bx + 1) * kBlock); ++x) {
            std::uint8_t* p = out.pixel(x, y);
            if (transparent_) p[0] = p[1] = p[2] = p[3] = 0;
            else p[0] = plain[0], p[1] = plain[1], p[2] = plain[2], p[3] = 255;
          }
        continue;
      }
      if (untouched && transparent_ && encoding == source_encoding_) {  // the source's bytes, as they were
        for (int y = by * kBlock; y < std::min(h_, (by + 1) * kBlock); ++y)
          std::memcpy(out.pixel(bx * kBlock, y), source_.pixel(bx * kBlock, y), std::size_t(std::min(w_, (bx + 1) * kBlock) - bx * kBlock) * 4);
        continue;
      }
      const std::vector<Vec3f>& b = block(bx, by);
      const int x0 = bx * kBlock, x1 = std::min(w_, (bx + 1) * kBlock);
      if (transparent_) {
        encode_straight(b, alphas_[std::size_t(by) * std::size_t(blocks_x_) + std::size_t(bx)], bx, by, out, encoding);
        continue;
      }
      for (int y = by * kBlock; y < std::min(h_, (by + 1) * kBlock); ++y)
        encode_pixels(b.data() + std::size_t(y - by * kBlock) * kBlock, out.pixel(x0, y), std::size_t(x1 - x0), encoding);
    }
}

// A transparent block: alpha to 8 bits, and the colour divided by it (straight, as PNG keeps
// it), so where a pixel is partly covered its colour is the cover's, not darkened by nothing.
void Canvas::encode_straight(const std::vector<Vec3f>& b, const std::vector<float>& alpha, int bx, int by, Image& out, Encoding encoding) const {
  for (int y = by * kBlock; y < std::min(h_, (by + 1) * kBlock); ++y)
    for (int x = bx * kBlock; x < std::min(w_, (bx + 1) * kBlock); ++x) {
      const std::size_t i = std::size_t(y - by * kBlock) * kBlock + std::size_t(x - bx * kBlock);
      std::uint8_t* p = out.pixel(x, y);
      const float a = std::clamp(alpha[i], 0.0f, 1.0f);
      const std::uint8_t a8 = std::uint8_t(std::lround(a * 255.0f));
      if (a8 == 0) {
        p[0] = p[1] = p[2] = p[3] = 0;
        continue;
      }
      const Vec3f c = b[i] * (1.0f / a);
      encode_pixels(&c, p, 1, encoding);
      p[3] = a8;
    }
}

Image Canvas::to_image(Encoding encoding) const {
  const bool keep = source_.width > 0 && source_opaque_ && encoding == source_encoding_;
  Image out = keep ? source_ : Image(w_, h_);
  encode_into(out, encoding, keep);
  return out;
}

Image Canvas::release_image(Encoding encoding) {
  const bool keep = source_.width > 0 && source_opaque_ && encoding == source_encoding_;
  Image out = keep ? std::move(source_) : Image(w_, h_);
  encode_into(out, encoding, keep);
  source_ = {};
  return out;
}

}  // namespace kaiten
