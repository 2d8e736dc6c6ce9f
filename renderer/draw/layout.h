// kaiten renderer: the layout of a figure's texts — labels placed where they touch no other
// text and stay inside their panel, and a check that finds every text printed over another
// or cut by its panel's edge.
//
// Both work from what the canvas noted as it drew (Canvas::texts): each text's ink bounds,
// its halo and its clip. Two texts overlap when one's ink, grown by its halo (the band of
// background it paints round its letters), meets the other's ink by a pixel or more; a text
// is clipped when its ink reaches a pixel or more past its clip.
#pragma once

#include <string>
#include <vector>

#include "canvas.h"
#include "text.h"

namespace kaiten {

struct TextProblem {
  enum class Kind : std::uint8_t { Overlap, Clipped };
  Kind kind = Kind::Overlap;
  std::size_t first = 0, second = 0;  // indices into Canvas::texts (second: the later text; unused for Clipped)
  float amount = 0;                    // pixels: the overlap's smaller side, or how far past the clip
};

// Every overlap and clip among a canvas's texts, in drawing order.
std::vector<TextProblem> text_problems(const std::vector<TextRecord>& texts);

// Do two records' inks meet (each grown by its own halo), by at least a pixel each way?
float overlap(const TextRecord& a, const TextRecord& b);
// How far a record's ink reaches past its clip (0: inside).
float clipped_by(const TextRecord& r);

// A label to place near a point: its text, style (size, paint, halo) and the position the
// author asked for (anchor + offset with the style's alignment).
struct LabelRequest {
  std::string text;
  TextStyle style;
  Vec2f anchor;       // the point the label names
  Vec2f offset;       // the author's choice, from the anchor
  bool movable = true;
  std::vector<TextRecord> avoid = {};  // more to keep clear of, as if texts (a legend's box)
  float max_ink = 0.2f;                // the most of its box that may lie over marks where it stands
};

// Where a label goes: the author's position when its ink touches no text already drawn (nor
// anything in `avoid`), stays inside the clip and lies mostly on background (less than
// `max_ink`, by default a fifth, of it over marks that differ clearly from `background`);
// otherwise the best of eight positions around the anchor (to the right, above-right, above,
// above-left, left, below-left, below, below-right), at the author's distance, then 1.6 and
// 2.4 times as far, by fewest text overlaps and clips, then least ink under the label.
// Returns the position and alignment to draw it with.
struct LabelPlace {
  Vec2f at;
  HAlign halign = HAlign::Left;
  VAlign valign = VAlign::Middle;
};
LabelPlace place_label(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, Vec3f background);

// The fraction of a rectangle's pixels that differ clearly from `background` (by more than
// a quarter in some channel, linear light): how much a label placed there would cover.
float ink_under(const Canvas& canvas, float x0, float y0, float x1, float y1, Vec3f background);

}  // namespace kaiten
