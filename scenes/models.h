// kaiten scenes: built-in models of the tutorial that are more than a mesh primitive.
#pragma once

#include <memory>

#include "../renderer/raster/mesh.h"
#include "../renderer/raster/texture.h"

namespace kaiten::scenes {

// A cube whose faces say which axis they face: "+X" on a red face, "-X" cyan, "+Y" green,
// "-Y" magenta, "+Z" blue, "-Z" yellow (make_cube's colours; white or black letters,
// whichever reads), each label upright as seen from outside with the face's up towards +Y (for ±Y
// faces, towards -Z and +Z). The UVs address axis_cube_labels(), a 3 x 2 atlas.
Mesh make_axis_cube(float half_size);
// The atlas, drawn once with kaiten's own text and shared by every axis cube. Throws
// FontError when DejaVu Sans is missing.
std::shared_ptr<const Texture> axis_cube_labels();

}  // namespace kaiten::scenes
