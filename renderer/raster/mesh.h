// kaiten renderer: indexed triangle meshes, procedural primitives and OBJ loading.
//
// Counter-clockwise triangles (seen from outside) are front faces, in a right-handed
// model space. Every vertex has a position and a normal; UVs and colours are optional
// (empty vectors) and default to (0, 0) and white.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../../math/vec.h"
#include "../io/errors.h"

namespace kaiten {

struct MeshError : WholeMessage {
  using WholeMessage::WholeMessage;
};

struct Mesh {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;                       // one per position
  std::vector<Vec2f> uvs;                           // empty, or one per position
  std::vector<Vec3f> colors;                        // empty, or one per position (linear RGB)
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  // Throws MeshError when an index is out of range or an attribute array has the wrong length.
  void validate() const;
};

// Vertex normals from the triangles (replacing any there are): each face's normal weighted by
// its angle at the corner, as Blender shades a mesh smooth, so a vertex's normal does not lean
// toward whichever side happens to be cut into more triangles.
void compute_normals(Mesh& mesh);
// The share of triangles (0 to 1) whose stored normals point, on average, against the normal
// their winding gives (counter-clockwise seen from the front): near 1 for a model whose
// normals were written for the other winding, which then renders dark.
double normals_against_winding(const Mesh& mesh);

// Primitives, centred on the origin unless said otherwise.
Mesh make_cube(float half_size = 1.0f);  // 24 vertices; faces coloured +X red, -X cyan, +Y green,
                                         // -Y magenta, +Z blue, -Z yellow, so orientation reads
Mesh make_uv_sphere(float radius, int segments, int rings);
Mesh make_torus(float major_radius, float minor_radius, int major_segments, int minor_segments);
Mesh make_cylinder(float radius, float height, int segments);  // along +Y, capped
Mesh make_cone(float radius, float height, int segments);      // base at y = 0, tip at +Y
Mesh make_arrow(float length, float shaft_radius, float head_radius, float head_length, int segments);  // along +Y from the origin
Mesh make_grid(float size, int cells);  // in the XZ plane facing +Y, UVs 0..1

// The largest OBJ file kaiten reads: about 10 million triangles.
constexpr std::uint64_t kMaxObjBytes = std::uint64_t(512) << 20;

// Load an OBJ file (a regular file of at most kMaxObjBytes, through the one reader) with
// tinyobjloader: polygons are triangulated, normals computed when the file has none. A
// missing, unreadable or malformed file throws MeshError naming the file and, for what is
// in it, the line. More than max_triangles triangles (after triangulation) is an error found
// while the file is checked, before any of it is built.
// Its materials' diffuse colours (`mtllib` files beside it, `usemtl`, `Kd`) become the
// vertices' colours; a material library that is not there is said in `notes` (when given)
// and the faces drawn without it. `read`, when given, gets every file read.
struct ObjNotes {
  std::vector<std::string> warnings;
  std::vector<std::filesystem::path> read;  // the OBJ and the material libraries it named
};
Mesh load_obj(const std::filesystem::path& path, std::size_t max_triangles = SIZE_MAX, ObjNotes* notes = nullptr);
// The mesh as OBJ text (positions, normals, faces; 9 significant digits): what load_obj reads back.
std::string obj_text(const Mesh& mesh);
// The same from text in memory; `name` stands for the file in messages; `materials` is the
// text of its material libraries, one after another.
Mesh parse_obj(std::string_view text, const std::string& name, std::size_t max_triangles = SIZE_MAX, std::string_view materials = {});

}  // namespace kaiten
