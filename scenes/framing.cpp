#include "framing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tracks.h"

namespace kaiten::scenes {

namespace {

Vec3d point_through(const Mat4d& m, const Vec3d& p) {
  const Vec4d v = m * Vec4d{p.x, p.y, p.z, 1};
  return {v.x, v.y, v.z};
}

// How much a matrix stretches a length at most: its longest column (scales and rotations).
double stretch(const Mat4d& m) {
  double most = 0;
  for (int c = 0; c < 3; ++c) most = std::max(most, length(Vec3d{m(0, c), m(1, c), m(2, c)}));
  return most;
}

// The frames a framing looks at: every frame of the timeline, or kFitSamples of them evenly
// spread, the first and the last among them.
std::vector<int> sampled_frames(const Scene& scene, int most) {
  const int n = std::max(1, scene.frames), k = std::min(n, most);
  std::vector<int> frames;
  for (int i = 0; i < k; ++i) frames.push_back(k == 1 ? 0 : int((std::int64_t(i) * (n - 1) + (k - 1) / 2) / (k - 1)));
  return frames;
}

// The objects drawn for `objects`: each of them and every object under one, with a mesh.
std::vector<int> meshes_of(const Scene& scene, const std::vector<int>& objects) {
  std::vector<bool> in(scene.objects.size(), false);
  for (int o : objects) in[std::size_t(o)] = true;
  std::vector<int> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {  // parents come first
    const Object& o = scene.objects[i];
    if (o.parent >= 0 && in[std::size_t(o.parent)]) in[i] = true;
    if (in[i] && o.mesh && !o.ground) out.push_back(int(i));
  }
  return out;
}


std::string panel_named(const Scene& scene, std::size_t panel) {
  const std::string& name = scene.panels[panel].name;
  return name.empty() ? "the view" : "panel " + name;
}

std::string shown(const Vec3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.3g, %.3g, %.3g]", v.x, v.y, v.z);
  return buf;
}
std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The view's frame: right, up and forward (towards the target) unit vectors, from the eye.
struct ViewFrame {
  Vec3d eye, right, up, forward;
  explicit ViewFrame(const CameraSpec& c) : eye(c.eye), forward(normalize(c.target - c.eye)) {
    right = normalize(cross(forward, c.up));
    up = cross(right, forward);
  }
};

// Whether a sphere reaches into the camera's view volume (a sphere against each of its six
// planes: it may report a sphere beside a corner as inside, never one inside as outside).
bool reaches_view(const CameraSpec& c, double aspect, const ViewFrame& v, const Sphere& s) {
  const Vec3d d = s.center - v.eye;
  const double x = dot(d, v.right), y = dot(d, v.up), z = dot(d, v.forward), r = s.radius;
  if (z + r < c.near || z - r > c.far) return false;
  if (c.orthographic) return std::abs(x) <= c.half_height * aspect + r && std::abs(y) <= c.half_height + r;
  const double av = c.fov / 2, ah = std::atan(std::tan(av) * aspect);
  return std::abs(y) * std::cos(av) - z * std::sin(av) <= r && std::abs(x) * std::cos(ah) - z * std::sin(ah) <= r;
}

// The box round a mesh's positions, in its own frame.
std::pair<Vec3d, Vec3d> box_of(const Mesh& mesh) {
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3d p{mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z};
    lo = i ? Vec3d{std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)} : p;
    hi = i ? Vec3d{std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)} : p;
  }
  return {lo, hi};
}

}  // namespace

std::vector<int> panel_objects(const Scene& scene, std::size_t panel) {
  std::vector<int> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].panel == int(panel)) out.push_back(int(i));
  return out;
}

Sphere bounding_sphere(const Mesh& mesh) {
  if (mesh.positions.empty()) return {};
  Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec3d hi = -lo;
  for (const Vec3f& p : mesh.positions)
    lo = {std::min(lo.x, double(p.x)), std::min(lo.y, double(p.y)), std::min(lo.z, double(p.z))},
    hi = {std::max(hi.x, double(p.x)), std::max(hi.y, double(p.y)), std::max(hi.z, double(p.z))};
  Sphere s;
  s.center = (lo + hi) * 0.5;
  for (const Vec3f& p : mesh.positions) s.radius = std::max(s.radius, length(Vec3d{p.x, p.y, p.z} - s.center));
  return s;
}

double lowest_point(const Scene& scene, const std::vector<int>& objects) {
  const std::vector<int> drawn = meshes_of(scene, objects);
  double lowest = std::numeric_limits<double>::infinity();
  for (int frame : sampled_frames(scene, 64)) {
    const std::vector<Mat4d> world = world_matrices(scene, scene.time(frame));
    for (int o : drawn) {
      const Mat4d& m = world[std::size_t(o)];
      for (const Vec3f& p : scene.objects[std::size_t(o)].mesh->positions) lowest = std::min(lowest, m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2) * p.z + m(1, 3));
    }
  }
  return std::isfinite(lowest) ? lowest : 0.0;
}

std::optional<Sphere> swept_sphere(const Scene& scene, const std::vector<int>& objects) {
  const std::vector<int> drawn = meshes_of(scene, objects);
  if (drawn.empty()) return std::nullopt;
  std::vector<Sphere> local;
  for (int o : drawn) local.push_back(bounding_sphere(*scene.objects[std::size_t(o)].mesh));
  std::vector<Sphere> placed;  // each mesh's sphere at each sampled frame
  for (int frame : sampled_frames(scene, kFitSamples)) {
    const std::vector<Mat4d> world = world_matrices(scene, scene.time(frame));
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      const Mat4d& m = world[std::size_t(drawn[k])];
      placed.push_back({point_through(m, local[k].center), local[k].radius * stretch(m)});
    }
  }
  // Centred on the box round them all, out to the farthest: not the least sphere, but one
  // that never leaves any out, and the same for the same scene.
  Vec3d lo = placed.front().center, hi = lo;
  for (const Sphere& s : placed) {
    const Vec3d r{s.radius, s.radius, s.radius};
    const Vec3d a = s.center - r, b = s.center + r;
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)}, hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }
  Sphere all;
  all.center = (lo + hi) * 0.5;
  for (const Sphere& s : placed) all.radius = std::max(all.radius, length(s.center - all.center) + s.radius);
  return all;
}

CameraSpec fit_camera(const CameraSpec& spec, const Sphere& sphere, double aspect) {
  CameraSpec c = spec;
  const double r = std::max(sphere.radius, 1e-6) * (1 + spec.margin);
  const Vec3d back = normalize(spec.eye - spec.target);
  double distance;
  if (spec.orthographic) {
    c.half_height = r * std::max(1.0, 1 / aspect);
    distance = 2 * r;
  } else {
    const double half = std::min(spec.fov / 2, std::atan(std::tan(spec.fov / 2) * aspect));  // the narrower way
    distance = r / std::sin(half);
  }
  c.target = sphere.center;
  c.eye = sphere.center + back * distance;
  if (!spec.depth_given) {
    c.fit_reach = 1.02 * r;
    c.place_fitted_planes(distance);
  }
  return c;
}

CameraSpec panel_camera(const Scene& scene, std::size_t panel, double aspect) {
  const CameraSpec& spec = scene.panels[panel].camera;
  if (!spec.fit_scene && spec.fit.empty()) return spec;
  const std::optional<Sphere> sphere = swept_sphere(scene, spec.fit_scene ? panel_objects(scene, panel) : spec.fit);
  if (!sphere) return spec;  // nothing to fit: view_warnings says so
  // Fitted at the dolly's nearest: a camera turning about the target sees the sphere the same
  // from every side, so the whole move keeps it in view.
  CameraSpec fitted = fit_camera(spec, *sphere, aspect);
  const double nearest = std::min(spec.dolly_from, spec.dolly_to);
  if (nearest != 1) {  // the rig's own distance (or height) is the fitted one over the nearest dolly; camera_at sets the planes
    if (fitted.orthographic) fitted.half_height /= nearest;
    else fitted.eye = fitted.target + (fitted.eye - fitted.target) * (1 / nearest);
  }
  return fitted;
}

std::vector<std::string> view_warnings(const Scene& scene, std::size_t panel, const CameraSpec& camera, double aspect) {
  std::vector<std::string> out;
  const CameraSpec& spec = scene.panels[panel].camera;
  if ((spec.fit_scene || !spec.fit.empty()) && meshes_of(scene, spec.fit_scene ? panel_objects(scene, panel) : spec.fit).empty())
    out.push_back(panel_named(scene, panel) + ": camera.fit has no mesh to frame (its objects draw nothing); the camera stays where it was placed");
  const std::vector<int> drawn = meshes_of(scene, panel_objects(scene, panel));
  for (const Object& g : scene.objects) {  // its ground: under something, below it, and seen from above
    if (!g.ground || g.panel != int(panel)) continue;
    if (drawn.empty()) {
      out.push_back(panel_named(scene, panel) + ": its ground has no object with a mesh to stand under; it lies at y = 0");
      break;
    }
    const double lowest = lowest_point(scene, panel_objects(scene, panel));
    if (g.position.y > lowest + 1e-9 * std::max(1.0, std::abs(lowest)))
      out.push_back(panel_named(scene, panel) + ": its ground, at y = " + shown(g.position.y) + ", is above its objects' lowest point (y = " + shown(lowest) +
                    "): they stand in it; ground = true places it there");
    for (int frame : sampled_frames(scene, 1024))
      if (const Vec3d eye = camera_at(scene, camera, scene.time(frame)).eye; eye.y < g.position.y) {
        out.push_back(panel_named(scene, panel) + ": the camera (at " + shown(eye) + ") is below its ground (y = " + shown(g.position.y) + ") at frame " +
                      std::to_string(frame) + ": it sees the ground's underside");
        break;
      }
  }
  if (drawn.empty()) return out;  // marks only: nothing a mesh could hide or miss
  std::vector<Sphere> local;
  for (int o : drawn) local.push_back(bounding_sphere(*scene.objects[std::size_t(o)].mesh));
  bool seen = false;
  for (int frame : sampled_frames(scene, 1024)) {
    const std::vector<Mat4d> world = world_matrices(scene, scene.time(frame));
    const CameraSpec now = camera_at(scene, camera, scene.time(frame));  // a moving camera where it is then
    const ViewFrame view(now);
    for (std::size_t k = 0; k < drawn.size() && !seen; ++k) {
      const Mat4d& m = world[std::size_t(drawn[k])];
      seen = reaches_view(now, aspect, view, {point_through(m, local[k].center), local[k].radius * stretch(m)});
    }
    if (seen) break;
  }
  if (!seen) {
    out.push_back(panel_named(scene, panel) + ": none of its objects is in view at any frame (the camera at " + shown(camera.eye) +
                  " looks at " + shown(camera.target) + ")" +
                  (spec.fit_scene || !spec.fit.empty() ? "; camera.fit placed it, but the near and far given cut them off"
                                                       : "; camera = { fit = true } frames them"));
    return out;
  }
  // Inside a model: the eye within a mesh's box at any sampled frame. A model round the
  // camera fills the view with the backs or insides of its faces, or shows nothing where they
  // are culled.
  const std::vector<MeshBox> boxes = mesh_boxes(scene, panel);  // once: a model's box is its own, whatever the frame
  for (int frame : sampled_frames(scene, 1024)) {
    const Vec3d eye = camera_at(scene, camera, scene.time(frame)).eye;
    if (const std::optional<int> o = eye_inside(boxes, eye, world_matrices(scene, scene.time(frame)))) {
      char t[32];
      std::snprintf(t, sizeof t, "%.3f", scene.time(frame));
      const auto [lo, hi] = box_of(*scene.objects[std::size_t(*o)].mesh);
      const std::string& name = scene.objects[std::size_t(*o)].name;
      out.push_back(panel_named(scene, panel) + ": the camera (at " + shown(eye) + ") is inside object " + name + " at frame " +
                    std::to_string(frame) + " (t = " + t + "), within its box " + shown(lo) + " to " + shown(hi) +
                    " (its own units): it shows the model from within, or nothing; camera = { fit = \"" + name + "\" } frames it");
      return out;
    }
  }
  return out;
}

std::vector<MeshBox> mesh_boxes(const Scene& scene, std::size_t panel) {
  std::vector<MeshBox> boxes;
  for (int o : meshes_of(scene, panel_objects(scene, panel))) {
    const auto [lo, hi] = box_of(*scene.objects[std::size_t(o)].mesh);
    boxes.push_back({o, lo, hi});
  }
  return boxes;
}

std::optional<int> eye_inside(std::span<const MeshBox> boxes, const Vec3d& eye, const std::vector<Mat4d>& world) {
  // In each mesh's own frame, so the box turns with it.
  for (const MeshBox& b : boxes) {
    const std::optional<Mat4d> to_local = inverse(world[std::size_t(b.object)]);
    if (!to_local) continue;
    const Vec3d e = point_through(*to_local, eye);
    if (e.x > b.lo.x && e.y > b.lo.y && e.z > b.lo.z && e.x < b.hi.x && e.y < b.hi.y && e.z < b.hi.z) return b.object;
  }
  return std::nullopt;
}

std::optional<std::string> still_view_warning(const Scene& scene, std::size_t panel, const CameraSpec& camera, const std::vector<std::vector<Mat4d>>& poses) {
  const std::vector<MeshBox> boxes = mesh_boxes(scene, panel);
  for (const std::vector<Mat4d>& world : poses)
    if (const std::optional<int> o = eye_inside(boxes, camera.eye, world)) {
      const auto [lo, hi] = box_of(*scene.objects[std::size_t(*o)].mesh);
      return panel_named(scene, panel) + ": the still_camera (at " + shown(camera.eye) + ") is inside object " + scene.objects[std::size_t(*o)].name +
             " as the composed still poses it, within its box " + shown(lo) + " to " + shown(hi) + " (its own units): the still shows it from within; move the still_camera's eye out";
    }
  return std::nullopt;
}

}  // namespace kaiten::scenes
