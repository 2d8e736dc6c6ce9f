// kaiten renderer: the pipeline, from meshes and orientations to pixels.
//
//   vertices -> world (model matrix from a quaternion) -> clip space (camera) -> clip
//   against near, far and a guard band in homogeneous space -> snap to fixed point
//   (8 sub-pixel bits) -> bin to 64x64 tiles -> per tile, in submission order: integer
//   edge functions with the top-left rule, depth test, shade once per pixel, write the
//   covered samples -> resolve the tile (box filter) -> Image.
//
// Conventions: right-handed world, Y up, the camera looks down -Z, OpenGL clip space;
// counter-clockwise triangles (as seen) are front faces; pixel centres are at +0.5; image
// row 0 is the top. Determinism: each tile is owned by one thread and its triangles are
// processed in submission order, so any thread count gives the same bytes.
#pragma once

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../io/color.h"
#include "../io/image.h"
#include "../../math/quat.h"
#include "mesh.h"
#include "texture.h"

namespace kaiten {

struct Camera {
  Mat4f view_from_world;
  Mat4f clip_from_view;
  Vec3f eye;

  // fovy in radians, aspect = width / height.
  static Camera perspective(const Vec3f& eye, const Vec3f& target, const Vec3f& up, float fovy, float aspect,
                            float near, float far);
  // half_height: half the visible height in world units at any distance.
  static Camera orthographic(const Vec3f& eye, const Vec3f& target, const Vec3f& up, float half_height,
                             float aspect, float near, float far);
  Mat4f clip_from_world() const { return clip_from_view * view_from_world; }
};

// world_from_model = translate * rotate(orientation) * scale: the rotation matrix is built
// from the quaternion (Fig. 11d).
Mat4f model_matrix(const Quatf& orientation, const Vec3f& translation = {}, const Vec3f& scale = {1, 1, 1});

enum class Shading : std::uint8_t { Unlit, Flat, Gouraud, Phong };
enum class Cull : std::uint8_t { None, Back, Front };

struct Checker {
  float scale = 0;               // checks per UV unit; 0 = no checker
  Vec3f color{0.1f, 0.1f, 0.1f}; // the second colour (the first is the base colour)
};

struct Material {
  Vec3f base_color{0.8f, 0.8f, 0.8f};  // linear RGB
  Shading shading = Shading::Phong;
  float ambient = 0.15f, diffuse = 0.85f, specular = 0.4f, shininess = 32;
  bool vertex_colors = false;          // multiply by the mesh's per-vertex colours
  const Texture* texture = nullptr;    // multiply by the texture at the vertex UVs
  Filter filter = Filter::Bilinear;
  Checker checker;
};

struct Light {
  enum class Kind : std::uint8_t { Directional, Point };
  Kind kind = Kind::Directional;
  Vec3f vector{0.4f, 0.8f, 0.6f};  // Directional: towards the light; Point: its position
  Vec3f color{1, 1, 1};
  // The vector in the camera's frame (x right, y up, z back towards the viewer), not the
  // world's: a headlight, which lights what the camera faces from wherever it looks.
  bool follows_camera = false;
  // Casts shadows: a shadow map of the items seen from the light (orthographic round them for
  // a directional light, a perspective view of them for a point light outside them), filtered
  // by percentage-closer filtering (FrameSettings::shadow_map, shadow_softness).
  bool shadow = false;
};

struct DrawItem {
  const Mesh* mesh = nullptr;
  Mat4f world_from_model;
  Material material;
  Cull cull = Cull::Back;
  // The ground the others stand on: it casts no shadow, and under what stands on it or near
  // above it it is darkened by a soft contact shadow (ambient occlusion from the lowest
  // surface above each point, deeper the nearer it is: FrameSettings::contact_reach). Its plane is the world's
  // horizontal plane through its world position (a grid facing +Y).
  bool ground = false;
};

struct FrameSettings {
  int width = 640, height = 480;
  int samples = 1;                        // 1, 4 or 8 (MSAA at the standard D3D positions)
  int threads = 0;                        // 0: one per core
  Vec3f background{0.1f, 0.1f, 0.12f};    // linear RGB
  Encoding encoding = Encoding::Srgb;
  bool transparent = false;               // background alpha 0, coverage in alpha (for ghosts)
  bool keep_depth = false;                // keep the per-pixel depth for depth-tested marks
  // Shadows (Light::shadow, DrawItem::ground): the shadow map's side in texels, the filter's
  // radius in texels (the penumbra is about twice it), and how far above the ground an
  // occluder still darkens it, in world units (0: a quarter of the items' bounding radius).
  // Received by flat and Phong materials (Gouraud ones are lit at their vertices).
  int shadow_map = 1024;
  int shadow_softness = 2;
  float contact_reach = 0;

  static constexpr int kMaxSize = 16384;
  static constexpr int kMaxShadowMap = 8192;
  // Throws std::invalid_argument naming the bad setting.
  void validate() const;
};

struct RenderStats {
  std::size_t triangles = 0;  // submitted
  std::size_t culled = 0;     // back/front faces and zero-area triangles
  std::size_t rejected = 0;   // outside the frustum, not finite, or between the samples
  std::size_t clipped = 0;    // crossed the near, far or guard-band planes
  std::size_t rasterized = 0; // set up and binned (after clipping: may exceed submitted)
  RenderStats& operator+=(const RenderStats& o);
};

// The sample positions in 1/16 pixel, relative to the pixel centre (D3D standard patterns).
std::span<const std::array<int, 2>> sample_pattern(int samples);

// The instruction sets the tile stages (coverage, depth, shading, resolve) are compiled
// for, chosen at run time: the widest this CPU has, or the one the environment variable
// KAITEN_SIMD names. Every target gives the same bytes; "scalar" is the reference, with
// no vector code. Names, narrowest first: scalar, sse2, sse4, avx2, avx512 (x86-64; on
// other machines scalar and "vector", the compiler's baseline).
struct SimdTarget {
  std::string_view name;
  bool supported;  // by this CPU and its operating system
};
std::span<const SimdTarget> simd_targets();
// The target renders use: KAITEN_SIMD's if set (std::invalid_argument if it names no
// target or one this CPU lacks), else the widest supported. Read once per process.
std::string_view simd_target();
// "targets scalar, sse2, sse4, avx2; not on this CPU: avx512", for messages and reports.
std::string simd_target_list();

// Milliseconds per stage of one frame (Renderer::profile).
struct StageTimes {
  double transform = 0;  // vertices to world and clip space, Gouraud lighting
  double setup = 0;      // clip, snap, cull, edge functions and depth planes, bins
  double coverage = 0;   // the tiles' covered samples and their depth test
  double shading = 0;    // the fragments that passed, shaded and written
  double resolve = 0;    // samples box-filtered into the image; empty tiles filled
};

class Renderer {
 public:
  explicit Renderer(const FrameSettings& settings);  // validates
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  const FrameSettings& settings() const;
  void render(const Camera& camera, std::span<const Light> lights, std::span<const DrawItem> items, Image& out);
  const RenderStats& stats() const;  // of the last frame
  // The window depth ([0, 1], 1 = nothing) nearest the eye in each pixel of the last
  // frame, row-major: what 3D marks are depth-tested against. Empty unless
  // FrameSettings::keep_depth is set.
  const std::vector<float>& depth() const;

  // For tests of the rasterizer itself: how many triangles cover each sample, with no
  // depth test and no culling of what the items ask to keep. Index (y * width + x) *
  // samples + s.
  std::vector<std::uint16_t> coverage_counts(const Camera& camera, std::span<const DrawItem> items);

  // Renders the frame as render does (the same bytes) while timing its stages one after
  // another on the calling thread (kaiten bench --stages); set threads = 1 so that the
  // vertex and setup stages run on it too. The tiles are drawn twice: once with the
  // fragments that pass the depth test dropped (coverage and depth alone), once whole.
  StageTimes profile(const Camera& camera, std::span<const Light> lights, std::span<const DrawItem> items, Image& out);

  struct Impl;  // the pipeline's state, opaque (detail/pipeline.h): named by its stages

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kaiten
