#include "layout.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace kaiten {

float overlap(const TextRecord& a, const TextRecord& b) {
  if (a.empty() || b.empty()) return 0;
  // One text's halo clears the background round its letters: it hides another's ink as
  // surely as its letters do.
  const auto meet = [](const TextRecord& grown, const TextRecord& ink) {
    const float w = std::min(grown.x1 + grown.halo, ink.x1) - std::max(grown.x0 - grown.halo, ink.x0);
    const float h = std::min(grown.y1 + grown.halo, ink.y1) - std::max(grown.y0 - grown.halo, ink.y0);
    return std::min(w, h);
  };
  const float m = std::max(meet(a, b), meet(b, a));
  return m >= 1 ? m : 0;
}

float clipped_by(const TextRecord& r) {
  if (r.empty()) return 0;
  const float past = std::max({float(r.clip_x0) - r.x0, r.x1 - float(r.clip_x1), float(r.clip_y0) - r.y0, r.y1 - float(r.clip_y1)});
  return past >= 1 ? past : 0;
}

std::vector<TextProblem> text_problems(const std::vector<TextRecord>& texts) {
  std::vector<TextProblem> out;
  for (std::size_t j = 0; j < texts.size(); ++j) {
    if (const float c = clipped_by(texts[j]); c > 0) out.push_back({TextProblem::Kind::Clipped, j, j, c});
    for (std::size_t i = 0; i < j; ++i)
      if (const float o = overlap(texts[i], texts[j]); o > 0) out.push_back({TextProblem::Kind::Overlap, i, j, o});
  }
  return out;
}

float ink_under(const Canvas& canvas, float x0, float y0, float x1, float y1, Vec3f background) {
  const int xa = std::max(0, int(std::floor(x0))), ya = std::max(0, int(std::floor(y0)));
  const int xb = std::min(canvas.width(), int(std::ceil(x1))), yb = std::min(canvas.height(), int(std::ceil(y1)));
  if (xb <= xa || yb <= ya) return 0;
  int inked = 0;
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x) {
      const Vec3f d = canvas.pixel(x, y) - background;
      if (std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > 0.25f) ++inked;
    }
  return float(inked) / float((xb - xa) * (yb - ya));
}

namespace {

struct Candidate {
  LabelPlace place;
  int overlaps = 0;
  bool clipped = false;
  float ink = 0;
};

Candidate judge(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, const LabelPlace& place, Vec3f background) {
  TextStyle s = label.style;
  s.halign = place.halign, s.valign = place.valign;
  TextRecord r = text.ink_box(place.at, label.text, s);
  const Canvas::Clip c = canvas.clip();
  r.clip_x0 = c.x0, r.clip_y0 = c.y0, r.clip_x1 = c.x1, r.clip_y1 = c.y1;
  Candidate k{place};
  for (const TextRecord& other : canvas.texts()) k.overlaps += overlap(other, r) > 0;
  for (const TextRecord& other : label.avoid) k.overlaps += overlap(other, r) > 0;
  k.clipped = clipped_by(r) > 0;
  k.ink = ink_under(canvas, r.x0 - r.halo, r.y0 - r.halo, r.x1 + r.halo, r.y1 + r.halo, background);
  return k;
}

}  // namespace

LabelPlace place_label(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, Vec3f background) {
  const LabelPlace asked{label.anchor + label.offset, label.style.halign, label.style.valign};
  const Candidate first = judge(canvas, text, label, asked, background);
  if (!label.movable || (first.overlaps == 0 && !first.clipped && first.ink < label.max_ink)) return asked;
  // Eight positions round the anchor, the label's near side or corner at distance d.
  const float d = std::max(std::hypot(label.offset.x, label.offset.y), 0.55f * label.style.size + 4);
  constexpr std::array<std::array<int, 2>, 8> kAround{{{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}}};
  Candidate best = first;
  const auto better = [](const Candidate& a, const Candidate& b) {
    const int fa = a.overlaps + int(a.clipped), fb = b.overlaps + int(b.clipped);  // a cut label is as bad as one printed over
    if (fa != fb) return fa < fb;
    return a.ink < b.ink - 0.02f;  // a clear improvement, or the earlier (the author's) stays
  };
  for (float reach : {1.0f, 1.6f, 2.4f}) {
    for (const auto& [cx, cy] : kAround) {
      const float diagonal = (cx != 0 && cy != 0) ? 0.75f : 1.0f;
      LabelPlace p;
      p.at = label.anchor + Vec2f{float(cx), float(cy)} * (d * reach * diagonal);
      p.halign = cx > 0 ? HAlign::Left : cx < 0 ? HAlign::Right : HAlign::Center;
      p.valign = cy > 0 ? VAlign::Top : cy < 0 ? VAlign::Bottom : VAlign::Middle;
      const Candidate k = judge(canvas, text, label, p, background);
      if (better(k, best)) best = k;
    }
    if (best.overlaps == 0 && !best.clipped && best.ink < label.max_ink) break;
  }
  return best.place;
}

}  // namespace kaiten
