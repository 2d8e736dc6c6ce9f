#include "gltf_out.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "../renderer/io/color.h"
#include "../renderer/io/image.h"
#include "framing.h"
#include "gltf.h"
#include "tracks.h"

namespace kaiten::scenes {

namespace {

// The model being built, its one buffer growing as accessors are added.
class Builder {
 public:
  tinygltf::Model model;

  Builder() {
    model.buffers.emplace_back();
    model.asset.version = "2.0";
  }

  // An accessor over `values` (floats, `type` of them each: VEC3, VEC4, SCALAR, ...); min and
  // max given where the specification asks (positions, animation times).
  int floats(const std::vector<float>& values, int type, bool bounds = false, int target = 0) {
    const int comps = tinygltf::GetNumComponentsInType(std::uint32_t(type));
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = values.size() / std::size_t(comps);
    if (bounds && a.count > 0) {
      a.minValues.assign(std::size_t(comps), INFINITY), a.maxValues.assign(std::size_t(comps), -INFINITY);
      for (std::size_t i = 0; i < values.size(); ++i) {
        double& lo = a.minValues[i % std::size_t(comps)];
        double& hi = a.maxValues[i % std::size_t(comps)];
        lo = std::min(lo, double(values[i])), hi = std::max(hi, double(values[i]));
      }
    }
    model.accessors.push_back(a);
    return int(model.accessors.size()) - 1;
  }

  int indices(const std::vector<std::uint32_t>& values) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = values.size();
    model.accessors.push_back(a);
    return int(model.accessors.size()) - 1;
  }

  // A buffer view of the bytes, aligned to 4 as accessors of floats and ints need.
  int view(const void* data, std::size_t size, int target = 0) {
    std::vector<unsigned char>& b = model.buffers[0].data;
    b.resize((b.size() + 3) & ~std::size_t(3));
    tinygltf::BufferView v;
    v.buffer = 0, v.byteOffset = b.size(), v.byteLength = size, v.target = target;
    b.insert(b.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + size);
    model.bufferViews.push_back(v);
    return int(model.bufferViews.size()) - 1;
  }
};

std::vector<double> xyzw(const Quatd& q) { return {q.x, q.y, q.z, q.w}; }

// A texture's texels as an sRGB PNG, glTF's encoding of a base colour.
std::vector<std::uint8_t> texture_png(const Texture& t) {
  Image image(t.width(), t.height());
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) {
      const Vec3f c = t.texel(x, y);
      std::uint8_t* p = image.pixel(x, y);
      for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::lround(255 * std::clamp(linear_to_srgb(k == 0 ? c.x : k == 1 ? c.y : c.z), 0.0f, 1.0f)));
      p[3] = 255;
    }
  return encode_png(image);
}

// The mesh of one object: its arrays (shared between objects of the same mesh) and a
// primitive of its own material.
class Meshes {
 public:
  explicit Meshes(Builder& b) : b_(b) {}

  int add(const Object& o) {
    const Mesh& mesh = *o.mesh;
    Arrays& a = arrays(mesh, o.texture != nullptr);
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.indices = a.indices;
    prim.attributes["POSITION"] = a.positions;
    prim.attributes["NORMAL"] = a.normals;
    if (o.material.vertex_colors && a.colors >= 0) prim.attributes["COLOR_0"] = a.colors;
    if (o.texture && a.uvs >= 0) prim.attributes["TEXCOORD_0"] = a.uvs;
    tinygltf::Material m;
    m.name = o.name;
    m.pbrMetallicRoughness.baseColorFactor = {o.material.base_color.x, o.material.base_color.y, o.material.base_color.z, 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0;
    m.pbrMetallicRoughness.roughnessFactor = 0.6;
    m.doubleSided = o.cull == Cull::None;
    if (o.texture && a.uvs >= 0) m.pbrMetallicRoughness.baseColorTexture.index = texture(*o.texture);
    b_.model.materials.push_back(m);
    prim.material = int(b_.model.materials.size()) - 1;
    tinygltf::Mesh out;
    out.name = o.name;
    out.primitives.push_back(prim);
    b_.model.meshes.push_back(out);
    return int(b_.model.meshes.size()) - 1;
  }

 private:
  struct Arrays {
    int positions = -1, normals = -1, colors = -1, uvs = -1, indices = -1;
  };

  Arrays& arrays(const Mesh& mesh, bool uvs) {
    if (const auto it = arrays_.find(&mesh); it != arrays_.end()) return it->second;
    Arrays a;
    std::vector<float> p, n, c, t;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      p.insert(p.end(), {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z});
      const Vec3f nn = mesh.normals[i];
      const float len = length(nn);
      const Vec3f unit = len > 0 ? nn / len : Vec3f{0, 0, 1};  // the specification asks unit normals
      n.insert(n.end(), {unit.x, unit.y, unit.z});
    }
    for (const Vec3f& col : mesh.colors) c.insert(c.end(), {col.x, col.y, col.z});
    for (const Vec2f& uv : mesh.uvs) t.insert(t.end(), {uv.x, 1 - uv.y});  // glTF's v runs down the image
    std::vector<std::uint32_t> idx;
    for (const auto& tri : mesh.triangles) idx.insert(idx.end(), tri.begin(), tri.end());
    a.positions = b_.floats(p, TINYGLTF_TYPE_VEC3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
    a.normals = b_.floats(n, TINYGLTF_TYPE_VEC3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!c.empty()) a.colors = b_.floats(c, TINYGLTF_TYPE_VEC3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (uvs && !t.empty()) a.uvs = b_.floats(t, TINYGLTF_TYPE_VEC2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    a.indices = b_.indices(idx);
    return arrays_.emplace(&mesh, a).first->second;
  }

  int texture(const Texture& t) {
    if (const auto it = textures_.find(&t); it != textures_.end()) return it->second;
    const std::vector<std::uint8_t> png = texture_png(t);
    tinygltf::Image image;
    image.mimeType = "image/png";
    image.bufferView = b_.view(png.data(), png.size());
    b_.model.images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR, sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    b_.model.samplers.push_back(sampler);
    tinygltf::Texture tex;
    tex.source = int(b_.model.images.size()) - 1, tex.sampler = int(b_.model.samplers.size()) - 1;
    b_.model.textures.push_back(tex);
    return textures_[&t] = int(b_.model.textures.size()) - 1;
  }

  Builder& b_;
  std::map<const Mesh*, Arrays> arrays_;
  std::map<const Texture*, int> textures_;
};

// One channel of the animation: its keys' times, values and interpolation.
struct Channel {
  std::string path, interpolation = "LINEAR";
  std::vector<float> times, values;
};

// The rotation keys of object `i`'s motion, on the scene's clock of `seconds`.
Channel rotation_channel(const Scene& s, std::size_t i, double seconds, bool every_frame) {
  const Motion& m = s.objects[i].motion;
  const Track& track = s.tracks[std::size_t(m.track)];
  Channel c;
  c.path = "rotation";
  const GltfRotation* file = track.file && track.file->rotation ? &*track.file->rotation : nullptr;
  if (m.interpolation == Interpolation::File && file && !every_frame) {  // the file's own keys, on the scene's clock
    const double scale = track.file->end > 0 ? seconds / track.file->end : 0;
    c.interpolation = file->sampling == GltfSampling::Step ? "STEP" : file->sampling == GltfSampling::CubicSpline ? "CUBICSPLINE" : "LINEAR";
    for (std::size_t k = 0; k < file->times.size(); ++k) {
      c.times.push_back(float(file->times[k] * scale));
      const auto put = [&](const Quatd& q, double by) {
        for (const double v : xyzw(q)) c.values.push_back(float(v * by));
      };
      // A tangent is a rate a second: on a clock `scale` times as long, 1/scale of it.
      if (file->sampling == GltfSampling::CubicSpline) put(file->in_tangents[k], scale > 0 ? 1 / scale : 0);
      put(file->values[k], 1);
      if (file->sampling == GltfSampling::CubicSpline) put(file->out_tangents[k], scale > 0 ? 1 / scale : 0);
    }
    return c;
  }
  if (m.interpolation == Interpolation::Slerp && m.arc == Arc::Shortest && m.easing == Easing::Linear && !every_frame) {  // glTF's LINEAR is this slerp
    for (const Key& k : track.keys) {
      c.times.push_back(float(k.t * seconds));
      for (const double v : xyzw(k.rotation)) c.values.push_back(float(v));
    }
    return c;
  }
  Quatd before{1, 0, 0, 0};
  for (int f = 0; f < s.frames; ++f) {  // sampled at every frame, each on the side of the one before
    Quatd q = orientation(s, m, s.time(f));
    if (f > 0 && dot(q, before) < 0) q = Quatd{-q.w, -q.x, -q.y, -q.z};
    before = q;
    c.times.push_back(float(s.time(f) * seconds));
    for (const double v : xyzw(q)) c.values.push_back(float(v));
  }
  return c;
}

// How far a viewer that blends a rotation's numbers between keys (normalized, as Blender
// does) strays from slerp's path between the keys: the largest angle, radians.
double blending_strays(const std::vector<Key>& keys) {
  double worst = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const Quatd a = keys[k].rotation;
    Quatd b = keys[k + 1].rotation;
    if (dot(a, b) < 0) b = Quatd{-b.w, -b.x, -b.y, -b.z};  // the short way, as slerp goes
    for (int i = 1; i < 64; ++i) {
      const double u = i / 64.0;
      const Quatd blend = normalize(Quatd{a.w + u * (b.w - a.w), a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)});
      const double d = std::min(1.0, std::abs(dot(blend, slerp(a, b, u, Arc::Shortest))));
      worst = std::max(worst, 2 * std::acos(d));
    }
  }
  return worst;
}

// A glTF track's translation or scale, at every frame, as the scene poses the object.
Channel vector_channel(const Scene& s, std::size_t i, double seconds, bool scale) {
  const Object& o = s.objects[i];
  const GltfMotion& file = *s.tracks[std::size_t(o.motion.track)].file;
  Channel c;
  c.path = scale ? "scale" : "translation";
  for (int f = 0; f < s.frames; ++f) {
    const double time = s.time(f) * file.end;
    Vec3d v;
    if (scale) {
      const Vec3d k = motion_scale(file, time);
      v = {o.scale.x * std::clamp(k.x, 1e-6, 1e6), o.scale.y * std::clamp(k.y, 1e-6, 1e6), o.scale.z * std::clamp(k.z, 1e-6, 1e6)};  // as world_matrices sizes it
    } else {
      v = o.position + motion_translation(file, time) - motion_translation(file, 0);
    }
    c.times.push_back(float(s.time(f) * seconds));
    c.values.insert(c.values.end(), {float(v.x), float(v.y), float(v.z)});
  }
  return c;
}

// The node of a camera: placed at the eye, looking down its -Z at the target with +Y up.
tinygltf::Node camera_node(const CameraSpec& cam, const std::string& name, int camera) {
  const Vec3d z = normalize(cam.eye - cam.target);
  const Vec3d x = normalize(cross(cam.up, z));
  const Vec3d y = cross(z, x);
  Mat3d m;
  m.cols = {x, y, z};
  tinygltf::Node n;
  n.name = name;
  n.camera = camera;
  n.translation = {cam.eye.x, cam.eye.y, cam.eye.z};
  n.rotation = xyzw(normalize(from_matrix(m)));
  return n;
}

// A name for a node kaiten adds (a camera, a panel) that no object has: "camera", else
// "camera (2)", ... so that a node picked by name is the one meant.
std::string unused_name(const Scene& s, const std::string& name) {
  const auto taken = [&](const std::string& n) { return std::any_of(s.objects.begin(), s.objects.end(), [&](const Object& o) { return o.name == n; }); };
  std::string out = name;
  for (int k = 2; taken(out); ++k) out = name + " (" + std::to_string(k) + ")";
  return out;
}

// Panels side by side: one world in the file, so each 3D panel's objects and camera under a
// node of its own ("panel NAME"), the panels' spheres in a row along +X, apart by half the
// largest radius; a scene of one 3D panel keeps its objects where they are. The node each
// panel's objects go under (-1: the scene's root).
std::vector<int> panel_holders(const Scene& s, const std::vector<std::size_t>& views, tinygltf::Model& model, tinygltf::Scene& scene) {
  std::vector<int> holder(s.panels.size(), -1);
  if (views.size() < 2) return holder;
  std::vector<Sphere> spheres;
  double largest = 0;
  for (const std::size_t p : views) {
    std::vector<int> roots;
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      if (s.objects[i].parent < 0 && s.objects[i].panel == int(p)) roots.push_back(int(i));
    spheres.push_back(swept_sphere(s, roots).value_or(Sphere{{0, 0, 0}, 1}));
    largest = std::max(largest, spheres.back().radius);
  }
  double x = spheres[0].center.x;
  for (std::size_t k = 0; k < views.size(); ++k) {
    if (k > 0) x += spheres[k - 1].radius + spheres[k].radius + largest / 2;
    tinygltf::Node n;
    n.name = unused_name(s, "panel " + s.panels[views[k]].name);
    n.translation = {x - spheres[k].center.x, 0, 0};
    model.nodes.push_back(n);
    holder[views[k]] = int(model.nodes.size()) - 1;
    scene.nodes.push_back(holder[views[k]]);
  }
  return holder;
}

}  // namespace

GltfOut scene_gltf(const Scene& s, const FrameRenderer& frames, bool binary, const std::string& generator, bool every_frame) {
  if (s.objects.empty()) throw SceneError(s.file.string() + ": the scene has no object to write as glTF");
  Builder b;
  b.model.asset.generator = generator;
  // How to play it at kaiten's pace: glTF counts seconds, a viewer its own frames.
  tinygltf::Value::Object timing{{"fps", tinygltf::Value(s.fps)}, {"frames", tinygltf::Value(s.frames)}};
  b.model.asset.extras = tinygltf::Value(tinygltf::Value::Object{{"kaiten", tinygltf::Value(timing)}});
  Meshes meshes(b);
  tinygltf::Scene scene;
  scene.name = s.name;
  GltfOut result;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {  // one node an object, its index the object's
    const Object& o = s.objects[i];
    tinygltf::Node n;
    n.name = o.name;
    if (o.mesh && !o.mesh->triangles.empty()) n.mesh = meshes.add(o);
    n.translation = {o.position.x, o.position.y, o.position.z};
    n.rotation = xyzw(orientation(s, o.motion, 0));
    n.scale = {o.scale.x, o.scale.y, o.scale.z};
    b.model.nodes.push_back(n);
    if (o.parent >= 0) b.model.nodes[std::size_t(o.parent)].children.push_back(int(i));
  }
  std::vector<std::size_t> views;
  for (std::size_t p = 0; p < s.panels.size(); ++p)
    if (s.panels[p].kind == PanelKind::View) views.push_back(p);
  const std::vector<int> holder = panel_holders(s, views, b.model, scene);  // the node a panel's objects and camera go under
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].parent < 0) {
      const int h = holder[std::size_t(s.objects[i].panel)];
      (h >= 0 ? b.model.nodes[std::size_t(h)].children : scene.nodes).push_back(int(i));
    }
  for (const std::size_t p : views) {  // a camera a 3D panel
    const CameraSpec cam = camera_at(s, frames.camera(p), 0);
    if (frames.camera(p).moves())
      result.notes.push_back("the camera of panel " + s.panels[p].name + " is written where it stands at t = 0: its move (camera.track, turn, dolly) is not");
    tinygltf::Camera c;
    c.name = s.panels[p].name;
    if (cam.orthographic) {
      c.type = "orthographic";
      c.orthographic.ymag = cam.half_height, c.orthographic.xmag = cam.half_height * frames.aspect(p);
      c.orthographic.znear = cam.near, c.orthographic.zfar = cam.far;
    } else {
      c.type = "perspective";
      c.perspective.yfov = cam.fov, c.perspective.aspectRatio = frames.aspect(p);
      c.perspective.znear = cam.near, c.perspective.zfar = cam.far;
    }
    c.extras = tinygltf::Value(tinygltf::Value::Object{{"kaiten", tinygltf::Value(tinygltf::Value::Object{{"aspect", tinygltf::Value(frames.aspect(p))}})}});
    b.model.cameras.push_back(c);
    const std::string name = unused_name(s, s.panels[p].name.empty() ? "camera" : "camera " + s.panels[p].name);  // a scene of one unnamed panel: "camera"
    b.model.nodes.push_back(camera_node(cam, name, int(b.model.cameras.size()) - 1));
    const int h = holder[p];
    (h >= 0 ? b.model.nodes[std::size_t(h)].children : scene.nodes).push_back(int(b.model.nodes.size()) - 1);
  }
  // The animation: each object on a track, over the scene's seconds.
  const double seconds = s.frames > 1 ? s.seconds() : 0;
  double strays = 0;  // the most a viewer that blends numbers strays from the slerp keys written
  std::string strays_object;
  int keyed = 0;
  tinygltf::Animation anim;
  anim.name = "kaiten";
  if (seconds > 0)
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& o = s.objects[i];
      if (o.motion.track < 0) continue;
      std::vector<Channel> channels{rotation_channel(s, i, seconds, every_frame)};
      if (channels[0].times.size() < std::size_t(s.frames) && channels[0].interpolation == "LINEAR") {  // slerp's keys, as they are
        ++keyed;
        if (const double d = blending_strays(s.tracks[std::size_t(o.motion.track)].keys); d > strays) strays = d, strays_object = o.name;
      }
      if (const GltfMotion* file = s.tracks[std::size_t(o.motion.track)].file.get()) {
        if (file->translation) channels.push_back(vector_channel(s, i, seconds, false));
        if (file->scale) channels.push_back(vector_channel(s, i, seconds, true));
      }
      for (const Channel& c : channels) {
        for (const float v : c.values)  // glTF holds floats: a value past their range is written as none
          if (!std::isfinite(v))
            throw SceneError(s.file.string() + ": object " + o.name + "'s " + c.path + " reaches past what a glTF float holds: nothing was written");
        tinygltf::AnimationSampler sampler;
        sampler.input = b.floats(c.times, TINYGLTF_TYPE_SCALAR, true);
        sampler.output = b.floats(c.values, c.path == "rotation" ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3);
        sampler.interpolation = c.interpolation;
        anim.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(anim.samplers.size()) - 1;
        channel.target_node = int(i);
        channel.target_path = c.path;
        anim.channels.push_back(channel);
      }
    }
  if (!anim.channels.empty()) b.model.animations.push_back(anim);
  b.model.scenes.push_back(scene);
  b.model.defaultScene = 0;
  b.model.buffers[0].data.resize((b.model.buffers[0].data.size() + 3) & ~std::size_t(3));
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&b.model, out, !binary, binary))
    throw SceneError(s.file.string() + ": the glTF writer could not write the scene");
  const std::string bytes = std::move(out).str();
  result.bytes.assign(bytes.begin(), bytes.end());
  if (strays > radians(0.5)) {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.1f", degrees(strays));
    result.notes.push_back(std::string(keyed == 1 ? "the rotation of " + strays_object + " is" : std::to_string(keyed) + " objects' rotations are") +
                           " written as slerp's keys (LINEAR, which glTF samples by slerp); a viewer that blends the numbers between keys instead (Blender) strays up to " +
                           angle + "° from the path (" + strays_object + "): --gltf-every-frame writes a key at every frame for it");
  }
  return result;
}

}  // namespace kaiten::scenes
