// kaiten scenes: orientation tracks evaluated at a time t.
//
// Between two keys the local parameter u = (t - t_i) / (t_{i+1} - t_i) is eased, then the
// rotation interpolated: slerp and nlerp between the two keys (the shortest arc unless the
// motion asks for the long one), squad through all the keys (Shoemake's spline, C1 in the key index), euler
// linearly in the angles of the motion's convention — the angles the keys were written in
// when they were written in that convention, so (170°, 10°, 0°) -> (-170°, 10°, 0°) travels
// the 340° the article warns about, otherwise the keys' own decomposition. Before the first
// key and after the last, the rotation holds.
#pragma once

#include <optional>

#include "../math/metrics.h"
#include "scene.h"

namespace kaiten::scenes {

double ease(Easing easing, double u);

// The orientation a motion gives at t (unit, double).
Quatd orientation(const Scene& scene, const Motion& motion, double t);

// The Euler angles an `euler` motion runs through at t, in its convention (radians), as its
// keys wrote them — (200°, 150°, 160°) stays that, where a decomposition of the same
// orientation gives (20°, 30°, -20°): what orientation() turns into a rotation. None for any
// other interpolation and for a fixed orientation.
std::optional<Vec3d> interpolated_angles(const Scene& scene, const Motion& motion, double t);

// A view's camera at t: the rig about its target turned by its track's orientation, then by
// its turn, its distance scaled by its dolly (CameraSpec::moves); as given when it does not
// move. A fitted camera's near and far move with the distance, so what it framed stays in.
CameraSpec camera_at(const Scene& scene, const CameraSpec& camera, double t);

// The world matrix of every object at t, parents first (Scene keeps parents earlier).
std::vector<Mat4d> world_matrices(const Scene& scene, double t);

// An object posed by hand, as a composed still's ghost given as a rotation poses it: its own
// rotation `own` (in its parent's frame) instead of the one its motion gives.
struct Posed {
  int object = -1;  // -1: none, the scene as its motions leave it
  Quatd own;
};
// The world matrices at t with `posed` in its pose (the objects under it follow).
std::vector<Mat4d> world_matrices(const Scene& scene, double t, const Posed& posed);

// The world orientation of an object at t (its parents' rotations composed with its own).
Quatd world_orientation(const Scene& scene, int object, double t);
// The same for every object at once, parents first: one pass, however deep the hierarchy.
std::vector<Quatd> world_orientations(const Scene& scene, double t);
std::vector<Quatd> world_orientations(const Scene& scene, double t, const Posed& posed);

// The path metrics (math/metrics.h) of an object's world orientation over the whole
// timeline, sampled at kMetricSamples evenly spaced t: radians, radians per unit t.
constexpr int kMetricSamples = 1001;
PathMetrics<double> object_path_metrics(const Scene& scene, int object);

}  // namespace kaiten::scenes
