// Helpers for the renderer's tests: a camera that maps pixel coordinates straight to the
// screen, and small meshes built from pixel-space points.
#pragma once

#include "renderer/raster/raster.h"
#include "test_support.h"

namespace kaiten::test {

// Orthographic, view = identity: a vertex (x, y, 0) lands on screen pixel coordinates
// (x, y) with y down, exactly when the size is a power of two.
inline Camera pixel_camera(int width, int height) {
  return {Mat4f{}, Mat4f::orthographic(0, float(width), float(height), 0, -10, 10), {0, 0, 0}};
}

inline Mesh mesh_from(std::vector<Vec3f> points, std::vector<std::array<std::uint32_t, 3>> triangles) {
  Mesh m;
  m.normals.assign(points.size(), Vec3f{0, 0, 1});
  m.positions = std::move(points);
  m.triangles = std::move(triangles);
  return m;
}

inline DrawItem unlit(const Mesh& mesh, Vec3f color = {1, 1, 1}, Cull cull = Cull::None) {
  DrawItem d;
  d.mesh = &mesh;
  d.material.shading = Shading::Unlit;
  d.material.base_color = color;
  d.cull = cull;
  return d;
}

inline FrameSettings settings(int w, int h, int samples = 1, int threads = 1) {
  FrameSettings s;
  s.width = w, s.height = h, s.samples = samples, s.threads = threads;
  s.background = {0, 0, 0};
  s.encoding = Encoding::Raw;
  return s;
}

}  // namespace kaiten::test
