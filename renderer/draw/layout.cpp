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

bool names_mark(const TextRecord& text, const MarkRecord& mark) {
  if (text.surface) return true;
  if (!text.owner.empty() && text.owner == mark.name) return true;
  return std::find(text.names.begin(), text.names.end(), mark.name) != text.names.end();
}

int over_mark(const TextRecord& t, const MarkRecord& m) {
  if (t.empty()) return 0;
  return m.count_in(t.x0 - t.halo, t.y0 - t.halo, t.x1 + t.halo, t.y1 + t.halo);
}

namespace {

// The marks a text prints over that it does not name: per mark (its records added up, in
// the order the marks were first drawn), the first record's index and the pixels.
std::vector<std::pair<std::size_t, int>> foreign_marks_under(const TextRecord& t, const std::vector<MarkRecord>& marks) {
  std::vector<std::pair<std::size_t, int>> hits;
  for (std::size_t m = 0; m < marks.size(); ++m) {
    if (names_mark(t, marks[m])) continue;
    const int n = over_mark(t, marks[m]);
    if (n == 0) continue;
    const auto same = std::find_if(hits.begin(), hits.end(), [&](const auto& h) { return marks[h.first].name == marks[m].name; });
    if (same != hits.end()) same->second += n;
    else hits.emplace_back(m, n);
  }
  return hits;
}

}  // namespace

std::vector<TextProblem> text_problems(const std::vector<TextRecord>& texts, const std::vector<MarkRecord>& marks,
                                       float least_contrast) {
  std::vector<TextProblem> out;
  for (std::size_t j = 0; j < texts.size(); ++j) {
    if (const float c = clipped_by(texts[j]); c > 0) out.push_back({TextProblem::Kind::Clipped, j, j, c});
    for (std::size_t i = 0; i < j; ++i)
      if (const float o = overlap(texts[i], texts[j]); o > 0) out.push_back({TextProblem::Kind::Overlap, i, j, o});
    for (const auto& [m, n] : foreign_marks_under(texts[j], marks)) out.push_back({TextProblem::Kind::OverMark, j, m, float(n)});
    if (texts[j].contrast > 0 && texts[j].contrast < least_contrast) out.push_back({TextProblem::Kind::Faint, j, j, texts[j].contrast});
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
  int marks = 0;      // pixels of marks it does not name under it
  int crossings = 0;  // texts its leader runs through
  float ink = 0;
  bool clear(float max_ink) const { return overlaps == 0 && !clipped && marks == 0 && crossings == 0 && ink < max_ink; }
};

// Does the segment a-b pass through the rectangle [x0, x1] x [y0, y1]? (Liang and Barsky's clipping)
bool crosses(Vec2f a, Vec2f b, float x0, float y0, float x1, float y1) {
  float t0 = 0, t1 = 1;
  const Vec2f d = b - a;
  const float p[4] = {-d.x, d.x, -d.y, d.y}, q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const float r = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
  }
  return t0 <= t1;
}

// A leader for a label placed away from its anchor: from a little off the anchor (past a dot
// drawn there) to a little short of the label's ink, when the gap is over kLeaderAfter sizes.
void add_leader(LabelPlace& place, const TextRecord& r, Vec2f anchor, float size) {
  const float h = r.halo + 2;
  const Vec2f near{std::clamp(anchor.x, r.x0 - h, r.x1 + h), std::clamp(anchor.y, r.y0 - h, r.y1 + h)};
  const float gap = length(near - anchor);
  if (gap <= LabelPlace::kLeaderAfter * size) return;
  const Vec2f dir = (near - anchor) / gap;
  place.leader = true;
  place.leader_from = anchor + dir * std::max(3.0f, 0.3f * size);
  place.leader_to = near;
}

Candidate judge(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, const LabelPlace& place, Vec3f background,
                bool moved) {
  TextStyle s = label.style;
  s.halign = place.halign, s.valign = place.valign;
  TextRecord r = text.ink_box(place.at, label.text, s);
  const Canvas::Clip c = canvas.clip();
  r.clip_x0 = c.x0, r.clip_y0 = c.y0, r.clip_x1 = c.x1, r.clip_y1 = c.y1;
  r.owner = canvas.owner().name, r.names = canvas.owner().names;
  Candidate k{place};
  for (const TextRecord& other : canvas.texts()) k.overlaps += overlap(other, r) > 0;
  for (const TextRecord& other : label.avoid) k.overlaps += overlap(other, r) > 0;
  k.clipped = clipped_by(r) > 0;
  for (const auto& hit : foreign_marks_under(r, canvas.marks())) k.marks += hit.second;
  if ((moved || label.leader) && !r.empty()) add_leader(k.place, r, label.anchor, label.style.size);
  if (k.place.leader)
    for (const TextRecord& other : canvas.texts())
      k.crossings += !other.empty() && crosses(k.place.leader_from, k.place.leader_to, other.x0 - other.halo, other.y0 - other.halo,
                                               other.x1 + other.halo, other.y1 + other.halo);
  k.ink = ink_under(canvas, r.x0 - r.halo, r.y0 - r.halo, r.x1 + r.halo, r.y1 + r.halo, background);
  return k;
}

}  // namespace

LabelPlace place_label(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, Vec3f background) {
  const LabelPlace asked{label.anchor + label.offset, label.style.halign, label.style.valign};
  const Candidate first = judge(canvas, text, label, asked, background, false);
  if (!label.movable || first.clear(label.max_ink)) return first.place;
  // Eight positions round the anchor, the label's near side or corner at distance d.
  const float d = std::max(std::hypot(label.offset.x, label.offset.y), 0.55f * label.style.size + 4);
  constexpr std::array<std::array<int, 2>, 8> kAround{{{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}}};
  Candidate best = first;
  // Beyond ink_reach times the distance a label goes only to leave a text or a mark: lying
  // over a rendered face is better than standing far from what it names.
  const auto better = [](const Candidate& a, const Candidate& b, bool for_ink) {
    const int fa = a.overlaps + int(a.clipped), fb = b.overlaps + int(b.clipped);  // a cut label is as bad as one printed over
    if (fa != fb) return fa < fb;
    if (a.marks != b.marks) return a.marks < b.marks;
    if (a.crossings != b.crossings) return a.crossings < b.crossings;
    return for_ink && a.ink < b.ink - 0.02f;  // a clear improvement, or the earlier (the author's) stays
  };
  for (float reach : {1.0f, 1.6f, 2.4f, 3.4f, 4.6f}) {
    for (const auto& [cx, cy] : kAround) {
      const float diagonal = (cx != 0 && cy != 0) ? 0.75f : 1.0f;
      LabelPlace p;
      p.at = label.anchor + Vec2f{float(cx), float(cy)} * (d * reach * diagonal);
      p.halign = cx > 0 ? HAlign::Left : cx < 0 ? HAlign::Right : HAlign::Center;
      p.valign = cy > 0 ? VAlign::Top : cy < 0 ? VAlign::Bottom : VAlign::Middle;
      const Candidate k = judge(canvas, text, label, p, background, true);
      if (better(k, best, reach <= label.ink_reach)) best = k;
    }
    if (best.clear(reach < label.ink_reach ? label.max_ink : 2.0f)) break;  // past ink_reach, any ink will do
  }
  return best.place;
}

void draw_placed_label(Canvas& canvas, const Typesetter& text, const LabelRequest& label, const LabelPlace& place) {
  if (place.leader) {
    const Canvas::MarkOwner owner = canvas.owner();
    Canvas::MarkOwner leader = owner;
    leader.kind = "leader";
    canvas.set_owner(leader);
    const Vec2f line[2] = {place.leader_from, place.leader_to};
    const Paint& p = label.style.paint;
    canvas.stroke(line, solid_stroke(std::max(1.0f, label.style.size / 16), p.color, 0.7f * p.opacity, Cap::Butt));
    canvas.set_owner(owner);
  }
  TextStyle s = label.style;
  s.halign = place.halign, s.valign = place.valign;
  text.draw(canvas, place.at, label.text, s);
}

}  // namespace kaiten
