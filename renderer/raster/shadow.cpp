// kaiten rasterizer, shadows: before a frame's own stages, a depth map of the items seen from
// each light that casts shadows, and, when an item is the ground, one seen from just under the
// ground looking up for its contact shadow. Each map is a render of its own by a second Renderer (one sample,
// unlit, nothing culled), so it is as deterministic as every frame: the same bytes for any
// thread count. Shading (tile_kernel.h) looks them up, lane by lane, through the functions
// here, compiled once: every SIMD target gets the same values.
#include "detail/pipeline.h"

namespace kaiten {

using namespace pipeline;

namespace {

constexpr int kContactMap = 256;        // texels a side of the contact shadow's map: it is blurred anyway
constexpr float kContactStrength = 0.7f;  // how dark the ground is right under an object resting on it

struct Bounds {
  Vec3f lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  bool empty() const { return !(hi.x >= lo.x); }
  Vec3f center() const { return (lo + hi) * 0.5f; }
  float radius() const { return length(hi - lo) * 0.5f; }
};

// The box round what casts shadows: every item but the ground, its mesh's box corners carried
// into the world.
Bounds caster_bounds(std::span<const DrawItem> draw) {
  Bounds b;
  for (const DrawItem& item : draw) {
    if (item.ground || !item.mesh || item.mesh->positions.empty()) continue;
    Vec3f lo = item.mesh->positions[0], hi = lo;
    for (const Vec3f& p : item.mesh->positions) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    for (int k = 0; k < 8; ++k) {
      const Vec3f corner{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
      const Vec3f w = transform_point(item.world_from_model, corner);
      if (!is_finite(w)) continue;
      b.lo = {std::min(b.lo.x, w.x), std::min(b.lo.y, w.y), std::min(b.lo.z, w.z)};
      b.hi = {std::max(b.hi.x, w.x), std::max(b.hi.y, w.y), std::max(b.hi.z, w.z)};
    }
  }
  return b;
}

// Some direction not along d, for a camera's up.
Vec3f up_for(const Vec3f& d) { return std::abs(d.y) < 0.9f ? Vec3f{0, 1, 0} : Vec3f{0, 0, 1}; }

// The sum of (2r + 1)^2 bilinear taps one texel apart round texel coordinates (x, y) (pixel
// centres at whole + 0.5) of `value(depth)`, over their count: a separable tent over 2r + 2
// texels a side, weights 1 - f, 1, ..., 1, f along each axis. Outside the map, `outside`.
// R >= 0 is the radius known when compiled (the common ones, unrolled); -1, `radius`.
template <int R, class F> float tent(const ShadowMap& m, float x, float y, int radius, float outside, F value) {
  if constexpr (R >= 0) radius = R;
  const float fx = x - 0.5f, fy = y - 0.5f;
  const float bx = std::floor(fx), by = std::floor(fy);
  const float ax = fx - bx, ay = fy - by;
  const int x0 = int(bx) - radius, y0 = int(by) - radius, n = 2 * radius + 2;
  if (x0 >= m.size || y0 >= m.size || x0 + n <= 0 || y0 + n <= 0) return outside;  // wholly outside
  const bool inside = x0 >= 0 && y0 >= 0 && x0 + n <= m.size && y0 + n <= m.size;
  float sum = 0;
  for (int j = 0; j < n; ++j) {
    const float wy = j == 0 ? 1 - ay : j == n - 1 ? ay : 1.0f;
    const int ty = y0 + j;
    float row = 0;
    if (inside) {  // the whole footprint in the map: no texel to check
      const float* d = m.depth.data() + std::size_t(ty) * std::size_t(m.size) + std::size_t(x0);
      row = (1 - ax) * value(d[0]);
      for (int i = 1; i < n - 1; ++i) row += value(d[i]);
      row += ax * value(d[n - 1]);
    } else {
      for (int i = 0; i < n; ++i) {
        const float wx = i == 0 ? 1 - ax : i == n - 1 ? ax : 1.0f;
        const int tx = x0 + i;
        const float v = tx < 0 || ty < 0 || tx >= m.size || ty >= m.size ? outside : value(m.depth[std::size_t(ty) * std::size_t(m.size) + std::size_t(tx)]);
        row += wx * v;
      }
    }
    sum += wy * row;
  }
  return sum / (float(2 * radius + 1) * float(2 * radius + 1));
}
template <class F> float tent_any(const ShadowMap& m, float x, float y, int radius, float outside, F value) {
  switch (radius) {
    case 0: return tent<0>(m, x, y, 0, outside, value);
    case 1: return tent<1>(m, x, y, 1, outside, value);
    case 2: return tent<2>(m, x, y, 2, outside, value);
    default: return tent<-1>(m, x, y, radius, outside, value);
  }
}

}  // namespace

namespace pipeline {

void ShadowMap::summarize() {
  blocks = (size + kSpan - 1) / kSpan;
  nearest.assign(std::size_t(blocks) * std::size_t(blocks), 1.0f), farthest.assign(nearest.size(), 0.0f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float d = depth[std::size_t(y) * std::size_t(size) + std::size_t(x)];
      const std::size_t b = std::size_t(y / kSpan) * std::size_t(blocks) + std::size_t(x / kSpan);
      nearest[b] = std::min(nearest[b], d), farthest[b] = std::max(farthest[b], d);
    }
}

float ShadowMap::visibility(float x, float y, float z, float nx, float ny, float nz) const {
  // Moved off the surface along its normal, so it does not shadow itself (acne).
  const float wx = x + nx * offset, wy = y + ny * offset, wz = z + nz * offset;
  const Vec4f c = clip_from_world * Vec4f{wx, wy, wz, 1};
  if (!(c.w > 0)) return 1;
  const float iw = 1.0f / c.w;
  const float sx = (c.x * iw * 0.5f + 0.5f) * float(size), sy = (0.5f - c.y * iw * 0.5f) * float(size);
  if (!(sx > -1e6f && sx < 1e6f && sy > -1e6f && sy < 1e6f)) return 1;
  const float d = std::min(c.z * iw * 0.5f + 0.5f, 1.0f);
  const float bias = perspective ? 2e-5f : 2e-4f;
  const float limit = d - bias;
  // The blocks the filter's texels lie in: all in front (in shadow), or all behind (lit).
  const int tx0 = int(std::floor(sx - 0.5f)) - radius, ty0 = int(std::floor(sy - 0.5f)) - radius, n = 2 * radius + 2;
  if (tx0 >= 0 && ty0 >= 0 && tx0 + n <= size && ty0 + n <= size) {
    float front = 0, back = 1;  // the farthest of the nearest... and the nearest depth of the blocks
    for (int by = ty0 / kSpan; by <= (ty0 + n - 1) / kSpan; ++by)
      for (int bx = tx0 / kSpan; bx <= (tx0 + n - 1) / kSpan; ++bx) {
        const std::size_t b = std::size_t(by) * std::size_t(blocks) + std::size_t(bx);
        front = std::max(front, farthest[b]), back = std::min(back, nearest[b]);
      }
    if (front < limit) return 0;
    if (back >= limit) return 1;
  }
  return tent_any(*this, sx, sy, radius, 1.0f, [limit](float occluder) { return float(occluder >= limit); });
}

float ContactShadow::darkness(float x, float z) const {
  const Vec4f c = map.clip_from_world * Vec4f{x, ground_y, z, 1};
  const float sx = (c.x * 0.5f + 0.5f) * float(map.size), sy = (0.5f - c.y * 0.5f) * float(map.size);
  if (!(sx > 0 && sy > 0 && sx < float(map.size) && sy < float(map.size))) return 0;
  return tent<0>(map, sx, sy, 0, 0.0f, [](float v) { return v; });
}

}  // namespace pipeline

void Renderer::Impl::make_shadows(std::span<const Light> in, std::span<const DrawItem> draw) {
  shadows.clear(), contact.reset();
  const bool any_light = std::any_of(in.begin(), in.end(), [](const Light& l) { return l.shadow; });
  const bool any_ground = std::any_of(draw.begin(), draw.end(), [](const DrawItem& i) { return i.ground; });
  if (!any_light && !any_ground) return;
  const Bounds b = caster_bounds(draw);
  if (b.empty()) return;
  const Vec3f centre = b.center();
  const float radius = std::max(b.radius(), 1e-6f);
  std::vector<DrawItem> casters;
  for (const DrawItem& item : draw) {
    if (item.ground || !item.mesh) continue;
    DrawItem d = item;
    d.material = {};
    d.material.shading = Shading::Unlit;  // depth is all a map keeps
    d.cull = Cull::None;
    casters.push_back(d);
  }
  // Render the casters' depth from a camera into a map of `size` texels a side.
  const auto depth_map = [&](const Camera& camera, int size) {
    FrameSettings fs;
    fs.width = fs.height = size, fs.samples = 1, fs.threads = settings.threads, fs.keep_depth = true, fs.encoding = Encoding::Raw;
    if (!shadow_renderer || shadow_renderer->settings().width != size) shadow_renderer = std::make_unique<Renderer>(fs);
    Image scratch;
    shadow_renderer->render(camera, {}, casters, scratch);
    return shadow_renderer->depth();
  };
  for (std::size_t k = 0; k < in.size(); ++k) {
    if (!in[k].shadow) continue;
    ShadowMap m;
    m.size = settings.shadow_map, m.radius = settings.shadow_softness;
    const FrameLight& l = lights[k];
    Camera cam;
    float texel = 0;
    // A point light far off (beyond 64 radii, where a perspective map's depths would no longer
    // tell the casters apart in floats) casts as a directional light from where it is.
    const Vec3f to = l.point ? centre - l.vector : Vec3f{};
    const float d = length(to);
    const bool parallel = !l.point || d > 64 * radius;
    if (parallel) {  // orthographic along the light, round the casters' sphere
      const Vec3f towards = l.point ? to * (-1 / d) : l.vector;
      const Vec3f eye = centre + towards * (2 * radius);
      cam = Camera::orthographic(eye, centre, up_for(towards), radius, 1, 0.5f * radius, 3.5f * radius);
      texel = 2 * radius / float(m.size);
    } else {
      // A perspective view from the light of the casters' sphere, at most 150° wide; a light
      // inside them looks down (towards the ground, where their shadows fall), or towards their
      // centre when it is not at it.
      const Vec3f dir = d > 1e-3f * radius ? to * (1 / d) : Vec3f{0, -1, 0};
      const float half = d > radius ? std::min(std::asin(std::min(radius / d, 0.99f)) * 1.05f, radians(75.0f)) : radians(75.0f);
      const float near = d > radius ? std::max(d - radius, d * 0.01f) : 1e-3f * radius, far = d + radius;
      cam = Camera::perspective(l.vector, l.vector + dir, up_for(dir), 2 * half, 1, near, far);
      texel = 2 * std::max(d, radius) * std::tan(half) / float(m.size);
      m.perspective = true;
    }
    m.clip_from_world = cam.clip_from_world();
    m.offset = 1.5f * texel * float(std::max(1, m.radius));
    m.depth = depth_map(cam, m.size);
    m.summarize();
    shadows.push_back(std::move(m));
    lights[k].shadow = &shadows.back();
  }
  const auto ground = std::find_if(draw.begin(), draw.end(), [](const DrawItem& i) { return i.ground; });
  if (ground == draw.end()) return;
  // The contact shadow: the casters seen from just below the ground, looking up, so each texel
  // holds the lowest surface above it (a foot, a cube's base); that surface's height above the
  // ground made a darkness (1 resting on it, 0 at `reach` above it or higher), then blurred.
  auto c = std::make_unique<ContactShadow>();
  c->ground_y = ground->world_from_model(1, 3);
  c->reach = settings.contact_reach > 0 ? settings.contact_reach : 0.25f * radius;
  const float half = radius + c->reach;
  const float bottom = c->ground_y - 0.01f * radius;  // the eye, just under the ground
  c->top = std::max(b.hi.y, c->ground_y) + 0.01f * radius;
  c->depth_range = c->top - bottom;
  const Camera below = Camera::orthographic({centre.x, bottom, centre.z}, {centre.x, c->top, centre.z}, {0, 0, 1}, half, 1, 0, c->depth_range);
  ShadowMap& m = c->map;
  m.size = kContactMap, m.clip_from_world = below.clip_from_world();
  const std::vector<float> d = depth_map(below, m.size);
  std::vector<float> dark(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    const float height = d[i] < 1 ? bottom + d[i] * c->depth_range - c->ground_y : 1e30f;
    dark[i] = std::clamp(1 - std::max(height, 0.0f) / c->reach, 0.0f, 1.0f);
  }
  // Blurred twice by a box (a tent), rows then columns, in double sums: once as wide as the
  // reach, a soft shadow that spreads as far from the object as it is near the ground, and
  // once an eighth as wide, which keeps a foot's or an edge's own dark close under it; the
  // darker of the two.
  const int n = m.size;
  const auto blurred = [&](std::vector<float> v, int r) {
    std::vector<float> tmp(v.size());
    const auto box = [&](const std::vector<float>& from, std::vector<float>& to, bool rows) {
      for (int line = 0; line < n; ++line) {
        const auto at = [&](int k) -> float { k = std::clamp(k, 0, n - 1); return rows ? from[std::size_t(line) * std::size_t(n) + std::size_t(k)] : from[std::size_t(k) * std::size_t(n) + std::size_t(line)]; };
        double sum = 0;
        for (int k = -r; k <= r; ++k) sum += at(k);
        for (int k = 0; k < n; ++k) {
          (rows ? to[std::size_t(line) * std::size_t(n) + std::size_t(k)] : to[std::size_t(k) * std::size_t(n) + std::size_t(line)]) = float(sum / double(2 * r + 1));
          sum += double(at(k + r + 1)) - double(at(k - r));
        }
      }
    };
    for (int pass = 0; pass < 2; ++pass) box(v, tmp, true), box(tmp, v, false);
    return v;
  };
  const int r = std::max(1, int(std::lround(c->reach / (2 * half / float(n)))));
  const std::vector<float> wide = blurred(dark, r), near = blurred(dark, std::max(1, r / 8));
  for (std::size_t i = 0; i < dark.size(); ++i) dark[i] = kContactStrength * std::max(wide[i], near[i]);
  m.depth = std::move(dark);
  contact = std::move(c);
}

}  // namespace kaiten
