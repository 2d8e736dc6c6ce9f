#include "sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <tuple>
#include <vector>

#include "renderer/draw/canvas.h"
#include "renderer/draw/text.h"
#include "renderer/io/files.h"

namespace kaiten::sequence {

std::set<int> sheet_indices(int frames_total, const SheetSpec& spec) {
  std::set<int> out;
  const int most = std::max(1, spec.frames);
  if (frames_total <= most) {
    for (int k = 0; k < frames_total; ++k) out.insert(k);
    return out;
  }
  if (most == 1) return {0};
  // The least step that leaves room for the last frame too: k, 2k, ... and frames_total - 1.
  const std::int64_t last = frames_total - 1, step = (last + most - 2) / (most - 1);
  for (std::int64_t i = 0; i < last; i += step) out.insert(int(i));
  out.insert(int(last));
  return out;
}

std::pair<int, int> thumb_size(const scenes::Scene& s, const SheetSpec& spec) {
  const double scale = double(spec.size) / std::max(s.width, s.height);
  return {std::max(1, int(std::lround(s.width * scale))), std::max(1, int(std::lround(s.height * scale)))};
}

namespace {

// Where a sheet of `shown` thumbnails puts them: six a row, each cell wide enough for its caption.
struct Layout {
  int cols, rows, tw, th, cell, width, height;
  static constexpr int label = 24, gap = 12;
  Layout(const scenes::Scene& s, std::size_t shown, const SheetSpec& spec)
      : cols(int(std::min<std::size_t>(shown, 6))), rows(int((shown + std::size_t(cols) - 1) / std::size_t(cols))) {
    std::tie(tw, th) = thumb_size(s, spec);
    cell = std::max(tw, 130);  // room for the caption under a narrow frame
    width = cols * cell + (cols + 1) * gap, height = rows * (th + label) + (rows + 1) * gap;
  }
};

// A frame with alpha lies on a checkerboard in its cell, as image editors show what is clear.
void draw_checker_under(Canvas& canvas, const Image& thumb, int x, int y) {
  bool clear = false;
  for (std::size_t i = 3; i < thumb.rgba.size() && !clear; i += 4) clear = thumb.rgba[i] != 255;
  if (!clear) return;
  constexpr int kSquare = 8;
  for (int cy = 0; cy < thumb.height; cy += kSquare)
    for (int cx = (cy / kSquare % 2) * kSquare; cx < thumb.width; cx += 2 * kSquare)
      canvas.fill_rect(float(x + cx), float(y + cy), float(std::min(kSquare, thumb.width - cx)), float(std::min(kSquare, thumb.height - cy)), {{0.6f, 0.6f, 0.6f}, 1});
}

}  // namespace

bool could_be_sheet(const scenes::Scene& s, int width, int height, const SheetSpec& spec) {
  if (width == 1 && height == 1) return true;  // no frame shown
  for (std::size_t shown = 1; shown <= sheet_indices(s.frames, spec).size(); ++shown)
    if (const Layout l(s, shown, spec); l.width == width && l.height == height) return true;
  return false;
}

Image contact_sheet(const scenes::Scene& s, const std::map<int, FrameRecord>& frames, const std::filesystem::path& folder,
                    const std::map<int, Image>& thumbs, const SheetSpec& spec) {
  std::vector<const FrameRecord*> chosen;
  for (int i : sheet_indices(s.frames, spec))
    if (const auto it = frames.find(i); it != frames.end()) chosen.push_back(&it->second);
  if (chosen.empty()) return Image(1, 1);
  const Layout layout(s, chosen.size(), spec);
  const int cols = layout.cols, tw = layout.tw, th = layout.th, cell = layout.cell, label = Layout::label, gap = Layout::gap;
  Canvas canvas(layout.width, layout.height, {1, 1, 1});
  const Typesetter text = Typesetter::standard();
  TextStyle style;
  style.size = 14, style.halign = HAlign::Center, style.valign = VAlign::Middle;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const int x = gap + int(k % std::size_t(cols)) * (cell + gap) + (cell - tw) / 2, y = gap + int(k / std::size_t(cols)) * (th + label + gap);
    const auto it = thumbs.find(chosen[k]->index);
    Image thumb;
    if (it != thumbs.end()) {
      thumb = it->second;  // rendered by this run
    } else {  // rendered by another process into this folder
      try {
        thumb = downscale(read_image(folder / chosen[k]->file), tw, th, Encoding::Srgb);
      } catch (const FileError&) {
        continue;  // a frame another process has not written yet: its cell stays empty
      }
    }
    draw_checker_under(canvas, thumb, x, y);
    canvas.blit(thumb, x, y, Encoding::Srgb);
    char caption[64];
    std::snprintf(caption, sizeof caption, "%d   t = %.3f", chosen[k]->index, chosen[k]->t);
    text.draw(canvas, {float(x + tw / 2), float(y + th + label / 2)}, caption, style);
  }
  return canvas.to_image(Encoding::Srgb);
}

}  // namespace kaiten::sequence
