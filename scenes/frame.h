// kaiten scenes: one frame of a scene, as pixels.
//
//   the tracks at t -> world matrices (parents first) -> each panel: its objects through the
//   rasterizer, pasted on the canvas -> overlays (trails, axes, arrows, labels depth-tested
//   against the panel; text with live values) -> titles, caption -> Image.
//
// A frame depends only on its index: trails are rebuilt from the timeline, not carried
// over from the frame before, so frame 57 of a split render is byte for byte frame 57 of
// the whole one, for any thread count.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene.h"

namespace kaiten::scenes {

class FrameRenderer {
 public:
  // threads: the rasterizer's (0 = one per core). Throws SceneError when the canvas is too
  // small for the layout, FontError when a font is missing.
  FrameRenderer(const Scene& scene, int threads = 0);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  Image render(int frame);
  // The figure's still ([figure] poster, or still.at): that frame, and when the scene composes
  // its still (figure.still, an object's still), with the ghosts of other moments, their
  // numbers and turns, and the still's own caption. The animation's frames never show them.
  Image render_still(bool as_image = true);

  // What the views' cameras get wrong, a line each ("scene.toml: panel main: none of its
  // objects is in view at any frame ..."): found once, before any frame; empty when none.
  const std::vector<std::string>& warnings() const;
  // The frame drawn as render() draws it, its texts noted, but not made an image: what a
  // layout check needs.
  void draw(int frame);
  void draw_still();  // the same for the still (render_still)

  // The texts of the frame rendered last, in the order drawn, as its canvas noted them (each
  // one's words, ink box and halo): the axis cubes' face names and a still's numbers among them.
  const std::vector<TextRecord>& texts() const;
  // The texts of the frame rendered last printed over one another, over an overlay's mark
  // they do not name, or cut by their panel's edge (renderer/draw/layout.h), a line each
  // naming the texts (and marks), where they are and by how many pixels: "panel 'slerp':
  // label "p_{t}" prints over "p_{2}" (6 px)", "panel 'view': "n" prints over the arrow
  // 'r' (14 px)". Empty: clean.
  std::vector<std::string> text_problems(float least_contrast = 0) const;

  // The camera panel `panel` renders with (fitted where the scene asks) and the width over the
  // height of its picture: what a glTF of the scene carries (gltf_out.h).
  const CameraSpec& camera(std::size_t panel) const;
  double aspect(std::size_t panel) const;

  // About how many bytes of memory rendering one frame of the scene takes (panel images and
  // depth, the canvas, the scene's meshes as the rasterizer holds them), for refusing a
  // size the machine cannot hold before any work.
  static std::uint64_t bytes_per_frame(const Scene& scene);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kaiten::scenes
