// kaiten renderer: the layout of a figure's texts — labels placed where they touch no other
// text and no mark they do not name, and stay inside their panel, and a check that finds
// every text printed over another, over a mark it does not name, or cut by its panel's edge.
//
// Both work from what the canvas noted as it drew (Canvas::texts, Canvas::marks): each
// text's ink bounds, its halo, its clip and the marks it names; each mark's pixels and its
// overlay. Two texts overlap when one's ink, grown by its halo (the band of background it
// paints round its letters), meets the other's ink by a pixel or more; a text prints over a
// mark when a pixel or more of the mark lies under its ink grown by its halo (the halo would
// cut the line there); a text is clipped when its ink reaches a pixel or more past its clip.
#pragma once

#include <string>
#include <vector>

#include "canvas.h"
#include "text.h"

namespace kaiten {

struct TextProblem {
  enum class Kind : std::uint8_t { Overlap, Clipped, OverMark, Faint };
  Kind kind = Kind::Overlap;
  // Indices into Canvas::texts (second: the later text; unused for Clipped); for OverMark,
  // first is the text and second the first of the mark's records (Canvas::marks) it meets.
  std::size_t first = 0, second = 0;
  float amount = 0;  // pixels: the overlap's smaller side, how far past the clip, or how many of the mark's under the text; Faint: the contrast
};

// The least contrast a text may have against what it is drawn on: WCAG 2's AA ratio for body
// text, which keeps a light-grey note legible on a projector and in print.
constexpr float kLeastContrast = 4.5f;

// Every overlap and clip among a canvas's texts, every text over a mark it does not name
// (once per mark, its records' pixels added up) and, when least_contrast is above 0, every
// text drawn at a contrast below it (Faint), in drawing order.
std::vector<TextProblem> text_problems(const std::vector<TextRecord>& texts, const std::vector<MarkRecord>& marks = {},
                                       float least_contrast = 0);

// May a text print over a mark: is it the mark's own (an axis's letter, a label's leader),
// does it name it (a label's `for`), or is it written on a rendered surface the mark passes
// in front of (an axis cube's face name)?
bool names_mark(const TextRecord& text, const MarkRecord& mark);
// How many of a mark's pixels lie under a text's ink grown by its halo.
int over_mark(const TextRecord& text, const MarkRecord& mark);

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
  // The farthest it moves (in multiples of its distance, below) for less ink alone: where
  // its lines are marks it avoids anyway, a label stays beside what it names over a rendered
  // face (its halo keeps it legible) rather than stand off it (1: not at all past its own
  // distance).
  float ink_reach = 2.4f;
  bool leader = false;  // a leader where the author put it too, when that is over kLeaderAfter sizes off
};

// Where a label goes: the author's position when its ink touches no text already drawn (nor
// anything in `avoid`) and no mark it does not name (the canvas's owner's, Canvas::MarkOwner),
// stays inside the clip and lies mostly on background (less than `max_ink`, by default a
// fifth, of it over pixels that differ clearly from `background`: a rendered view's faces, a
// plane's grid); otherwise the best of eight positions around the anchor (to the right,
// above-right, above, above-left, left, below-left, below, below-right), at the author's
// distance, then 1.6, 2.4, 3.4 and 4.6 times as far, by fewest text overlaps and clips, then
// fewest pixels of marks it does not name, then fewest texts its leader crosses, then (up to
// `ink_reach`) least ink under the label. Returns the position and alignment to draw it with, and a leader
// when it stands off its anchor.
struct LabelPlace {
  Vec2f at;
  HAlign halign = HAlign::Left;
  VAlign valign = VAlign::Middle;
  // A label moved further than kLeaderAfter text sizes from its anchor gets a thin line from
  // the anchor to it, so the reader still sees what it names.
  static constexpr float kLeaderAfter = 1.5f;
  bool leader = false;
  Vec2f leader_from{}, leader_to{};  // from near the anchor to near the label's ink
};
LabelPlace place_label(const Canvas& canvas, const Typesetter& text, const LabelRequest& label, Vec3f background);
// Draw a placed label: its leader (if any, a thin line in the label's colour, a mark of the
// canvas's owner) and its text.
void draw_placed_label(Canvas& canvas, const Typesetter& text, const LabelRequest& label, const LabelPlace& place);

// The fraction of a rectangle's pixels that differ clearly from `background` (by more than
// a quarter in some channel, linear light): how much a label placed there would cover.
float ink_under(const Canvas& canvas, float x0, float y0, float x1, float y1, Vec3f background);

}  // namespace kaiten
