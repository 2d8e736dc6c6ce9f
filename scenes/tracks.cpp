#include "tracks.h"

#include "gltf.h"

#include <algorithm>
#include <utility>

namespace kaiten::scenes {

double ease(Easing easing, double u) {
  switch (easing) {
    case Easing::Linear: return u;
    case Easing::EaseIn: return u * u * u;                            // cubic, from rest
    case Easing::EaseOut: return 1 - (1 - u) * (1 - u) * (1 - u);     // cubic, to rest
    case Easing::EaseInOut: return u * u * (3 - 2 * u);               // smoothstep: rest at both keys
  }
  return u;
}

namespace {

// The Euler angles of a key in convention c: as written, when written in c.
Vec3d key_angles(const Key& k, const EulerConvention& c) {
  if (k.euler && k.convention && *k.convention == c) return *k.euler;
  return to_euler(k.rotation, c).angles;
}

// The pair of keys t falls between, and how far between (eased): from the last key on, the
// last pair at its end (u = 1), so a path arrives where it went, not at the key as written.
std::pair<std::size_t, double> pair_at(const std::vector<Key>& keys, const Motion& m, double t) {
  const std::size_t i = t >= keys.back().t ? keys.size() - 2
                                           : std::size_t(std::upper_bound(keys.begin(), keys.end(), t, [](double v, const Key& k) { return v < k.t; }) -
                                                         keys.begin()) - 1;
  return {i, ease(m.easing, std::min(1.0, (t - keys[i].t) / (keys[i + 1].t - keys[i].t)))};
}

}  // namespace

std::optional<Vec3d> interpolated_angles(const Scene& scene, const Motion& m, double t) {
  if (m.track < 0 || m.interpolation != Interpolation::Euler) return std::nullopt;
  const std::vector<Key>& keys = scene.tracks[std::size_t(m.track)].keys;
  if (keys.size() == 1 || t <= keys.front().t) return key_angles(keys.front(), m.convention);
  const auto [i, u] = pair_at(keys, m, t);
  return lerp_euler(key_angles(keys[i], m.convention), key_angles(keys[i + 1], m.convention), u);
}

CameraSpec camera_at(const Scene& scene, const CameraSpec& camera, double t) {
  if (!camera.moves()) return camera;  // (a fitted camera's planes are then fit's own, for its one distance)
  CameraSpec c = camera;
  const double u = ease(camera.motion.easing, t);
  const Quatd q = Quatd::from_axis_angle(camera.turn_axis, camera.turn_angle * u) * (camera.motion.track >= 0 ? orientation(scene, camera.motion, t) : Quatd{});
  const double dolly = camera.dolly_from + (camera.dolly_to - camera.dolly_from) * u;
  const Vec3d offset = rotate(q, camera.eye - camera.target);
  c.up = rotate(q, camera.up);
  if (camera.orthographic) {  // a dolly of an orthographic view is a zoom: distance changes nothing
    c.eye = camera.target + offset, c.half_height = camera.half_height * dolly;
    return c;
  }
  c.eye = camera.target + offset * dolly;
  if (camera.fit_reach > 0) c.place_fitted_planes(length(offset) * dolly);  // round the sphere fit framed, at this distance
  return c;
}

Quatd orientation(const Scene& scene, const Motion& m, double t) {
  if (m.track < 0) return m.fixed;
  if (m.interpolation == Interpolation::File) {  // the file's own sampler, on the file's clock: t = 1 at its last key
    const GltfMotion& c = *scene.tracks[std::size_t(m.track)].file;
    return motion_rotation(c, t * c.end);
  }
  const std::vector<Key>& keys = scene.tracks[std::size_t(m.track)].keys;
  if (keys.size() == 1 || t <= keys.front().t) return keys.front().rotation;
  // From the last key on, the path's own end (u = 1 of the last pair), not the key as written:
  // slerp may have arrived at -q of it (the shorter arc, or the long one), and a readout of q
  // must not flip sign at the last frame.
  const auto [i, u] = pair_at(keys, m, t);
  const Key &a = keys[i], &b = keys[i + 1];
  switch (m.interpolation) {
    case Interpolation::Euler: return from_euler(*interpolated_angles(scene, m, t), m.convention);
    case Interpolation::Slerp: return slerp(a.rotation, b.rotation, u, m.arc);
    case Interpolation::Nlerp: return nlerp(a.rotation, b.rotation, u, m.arc);
    case Interpolation::File: break;  // sampled above
    case Interpolation::Squad: {
      std::vector<Quatd> rotations;
      for (const Key& k : keys) rotations.push_back(k.rotation);
      return Squad<double>(rotations)(double(i) + u);
    }
  }
  return a.rotation;
}

std::vector<Mat4d> world_matrices(const Scene& scene, double t) { return world_matrices(scene, t, Posed{}); }

std::vector<Mat4d> world_matrices(const Scene& scene, double t, const Posed& posed) {
  std::vector<Mat4d> world(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const Quatd own = int(i) == posed.object ? posed.own : orientation(scene, o.motion, t);
    Vec3d position = o.position, scale = o.scale;
    if (o.motion.track >= 0)
      if (const GltfMotion* file = scene.tracks[std::size_t(o.motion.track)].file.get()) {  // the file's translation and scale, from where the scene puts it
        const double time = t * file->end;
        position = position + motion_translation(*file, time) - motion_translation(*file, 0);
        const Vec3d s = motion_scale(*file, time);
        const auto sized = [](double v) { return std::clamp(v, 1e-6, 1e6); };  // a CUBICSPLINE may overshoot the keys, which are within this
        scale = {scale.x * sized(s.x), scale.y * sized(s.y), scale.z * sized(s.z)};
      }
    const Mat4d local = Mat4d::translation(position) * to_mat4(own) * Mat4d::scale(scale);
    world[i] = o.parent >= 0 ? world[std::size_t(o.parent)] * local : local;  // parents come first
  }
  return world;
}

Quatd world_orientation(const Scene& scene, int object, double t) {
  std::vector<int> chain;  // the object and its parents, the root last
  for (int i = object; i >= 0; i = scene.objects[std::size_t(i)].parent) chain.push_back(i);
  Quatd q = orientation(scene, scene.objects[std::size_t(chain.back())].motion, t);
  for (auto i = chain.rbegin() + 1; i != chain.rend(); ++i)
    q = normalize(q * orientation(scene, scene.objects[std::size_t(*i)].motion, t));  // as world_orientations: bit for bit
  return q;
}

std::vector<Quatd> world_orientations(const Scene& scene, double t) { return world_orientations(scene, t, Posed{}); }

std::vector<Quatd> world_orientations(const Scene& scene, double t, const Posed& posed) {
  std::vector<Quatd> world(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const Quatd local = int(i) == posed.object ? posed.own : orientation(scene, o.motion, t);
    world[i] = o.parent >= 0 ? normalize(world[std::size_t(o.parent)] * local) : local;  // the parent's turn comes after
  }
  return world;
}

PathMetrics<double> object_path_metrics(const Scene& scene, int object) {
  std::vector<Quatd> path(kMetricSamples);
  for (int i = 0; i < kMetricSamples; ++i) path[std::size_t(i)] = world_orientation(scene, object, double(i) / (kMetricSamples - 1));
  return path_metrics<double>(path);
}

}  // namespace kaiten::scenes
