// kaiten scenes: framing. A view's camera fitted to what it must show — the sphere round
// every place its objects' meshes take over the timeline, so nothing leaves the panel
// mid-turn — and the warnings of a view that shows nothing or looks out from inside a mesh.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scene.h"

namespace kaiten::scenes {

struct Sphere {
  Vec3d center{0, 0, 0};
  double radius = 0;
};

// The sphere round a mesh's positions: centred on their box, out to the farthest.
Sphere bounding_sphere(const Mesh& mesh);

// The sphere holding every object of `objects`, and every object under each, that has a mesh,
// at the t of every frame of the timeline (at most kFitSamples of them, evenly spread, the
// first and the last among them). None when none of them has a mesh.
constexpr int kFitSamples = 4096;
std::optional<Sphere> swept_sphere(const Scene& scene, const std::vector<int>& objects);

// The lowest world y any vertex of these objects' meshes (and those under them) reaches at the
// t of every frame (at most 64 of them, evenly spread): where a ground goes.
double lowest_point(const Scene& scene, const std::vector<int>& objects);
// The objects of a panel (its ground left out: nothing frames or warns about it).
std::vector<int> panel_objects(const Scene& scene, std::size_t panel);

// `spec` moved so that `sphere` fits a view of this aspect (width / height), with the spec's
// margin round it: the same direction of view and up, the target at the sphere's centre, the
// distance (perspective) or the half height (orthographic) that fits it both across and up,
// and near and far round it unless the scene gave them.
CameraSpec fit_camera(const CameraSpec& spec, const Sphere& sphere, double aspect);

// A view panel's camera as it renders: fitted when the scene asks (`camera.fit`), else as given.
CameraSpec panel_camera(const Scene& scene, std::size_t panel, double aspect);

// What a view panel's camera gets wrong, a line each ("panel main: ..."): none of the
// panel's meshes in view at any frame, or the eye inside a mesh's box (in the mesh's own
// frame) at some frame, where it shows the model from within or nothing.
std::vector<std::string> view_warnings(const Scene& scene, std::size_t panel, const CameraSpec& camera, double aspect);
// The box of each mesh of a panel in its own units, found once (a model's vertices are many).
struct MeshBox {
  int object = -1;
  Vec3d lo, hi;
};
std::vector<MeshBox> mesh_boxes(const Scene& scene, std::size_t panel);
// The object whose box (in its own frame) holds `eye` where `world` places the objects; none:
// the eye is clear of them all.
std::optional<int> eye_inside(std::span<const MeshBox> boxes, const Vec3d& eye, const std::vector<Mat4d>& world);
// A view's still_camera inside an object at one of the composed still's poses (each the
// objects' world matrices): the warning that says so; none when it is clear.
std::optional<std::string> still_view_warning(const Scene& scene, std::size_t panel, const CameraSpec& camera, const std::vector<std::vector<Mat4d>>& poses);

}  // namespace kaiten::scenes
