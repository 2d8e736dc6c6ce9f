// kaiten scenes: built-in models of the tutorial that are more than a mesh primitive.
#pragma once

#include <memory>

#include "../renderer/raster/mesh.h"
#include "../renderer/raster/texture.h"

namespace kaiten::scenes {

// A cube whose faces say which axis they face: "+X" on a red face, "-X" cyan, "+Y" green,
// "-Y" magenta, "+Z" blue, "-Z" yellow (make_cube's colours), each face with a dark edge.
// Face k is vertices 4k..4k+3 (counter-clockwise from outside), in make_cube's order. The
// UVs address axis_cube_colors(), a 3 x 2 atlas. The names are not in the texture: a frame
// writes them upright on the screen over the faces that face the camera (scenes/faces.cpp),
// where a letter turned with its face would lie sideways or shrink to a smear.
Mesh make_axis_cube(float half_size);
// The atlas of the faces' colours and edges, drawn once and shared by every axis cube.
std::shared_ptr<const Texture> axis_cube_colors();
// Face k's name: "+X", "\u2212X" (a real minus), "+Y", ... in make_cube's face order.
const char* axis_cube_face_name(int face);

}  // namespace kaiten::scenes
