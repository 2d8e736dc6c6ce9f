#include "bench_command.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include <sys/resource.h>

#include "arguments.h"
#include "print.h"
#include "renderer/io/json.h"
#include "math/interpolate.h"
#include "renderer/draw/marks.h"
#include "renderer/raster/raster.h"
#include "renderer/io/errors.h"

namespace kaiten::cli {

namespace {

struct BenchOptions {
  std::string mesh, torus, size = "1280x720", output, write_obj;
  int samples = 1, frames = 60, threads = 0;
  bool no_encode = false;
  bool overlay = false;
  bool shadows = false, ground = false;
  bool targets = false;
  bool stages = false;
};

// The SIMD targets, one a line: name, then "yes" where this CPU runs it, "active" for the
// one renders use (raster.h, simd_targets).
void print_targets() {
  const std::string_view active = simd_target();
  for (const SimdTarget& t : simd_targets())
    std::cout << t.name << " " << (t.name == active ? "active" : t.supported ? "yes" : "no") << "\n";
}

// A JSON value on one line: machines read it with a JSON parser, people with grep.
std::string one_line(const Json& j) {
  std::string flat;
  for (char c : j.dump())
    if (c != '\n') flat += c;
  std::string squeezed;
  for (std::size_t i = 0; i < flat.size(); ++i)
    if (!(flat[i] == ' ' && i > 0 && (flat[i - 1] == ' ' || flat[i - 1] == '{' || flat[i - 1] == ',')))
      squeezed += flat[i];
  return squeezed;
}

// The peak resident memory of this process so far, in MB (getrusage's ru_maxrss is in KB).
double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void run_bench(const BenchOptions& o) {
  if (o.targets) return print_targets();
  const auto size = parse_size(o.size, "--size", 1 << 20);  // FrameSettings says what it renders
  const int width = size.first, height = size.second;
  FrameSettings settings;
  settings.width = width, settings.height = height, settings.samples = o.samples, settings.threads = o.threads;
  settings.background = {0.1f, 0.1f, 0.12f};
  settings.encoding = Encoding::Raw;  // as OpenGL writes without GL_FRAMEBUFFER_SRGB
  settings.keep_depth = o.overlay;    // the overlay's trail is depth-tested
  try {
    settings.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  Outputs outputs;  // the output is checked before the work, not after it
  if (!o.mesh.empty()) outputs.add_input(o.mesh);
  try {
    if (!o.output.empty()) outputs.plan(o.output), require_png_name(o.output);
    if (!o.write_obj.empty()) outputs.plan(o.write_obj);
  } catch (const FileError& e) {
    throw InputError(std::string(o.write_obj.empty() ? "--output " : "") + e.what());
  }
  if (!o.mesh.empty() && !o.torus.empty()) throw InputError("--mesh and --torus both give the mesh: name one");
  if (o.shadows && o.ground) throw InputError("--shadows draws the ground and shadows it; --ground draws it unshadowed, to time against: give one");
  // The workload's torus: major radius 1, tube 0.4, U segments around and V around the tube.
  const auto segments = parse_size(o.torus.empty() ? "96x48" : o.torus, "--torus", 4096);
  const Mesh mesh = o.mesh.empty() ? make_torus(1.0f, 0.4f, segments.first, segments.second) : load_obj(o.mesh);
  if (!o.write_obj.empty()) {  // the same mesh for the llvmpipe peer
    outputs.write(o.write_obj, obj_text(mesh));
    std::cout << "wrote " << printable(o.write_obj) << " (" << mesh.triangle_count() << " triangles)\n";
    return;
  }
  const std::string mesh_name = (o.mesh.empty() ? "torus:" + std::to_string(segments.first) + "x" + std::to_string(segments.second) : o.mesh) + (o.shadows ? "+shadows" : o.ground ? "+ground" : "");

  // The workload: eye (0, 0, 4) looking at the origin, 45° vertical field of view.
  const Camera camera = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, radians(45.0f),
                                            float(width) / float(height), 0.1f, 100.0f);
  Light light{Light::Kind::Directional, normalize(Vec3f{0.4f, 0.8f, 0.6f}), {1, 1, 1}};
  light.shadow = o.shadows;  // --shadows: the light's shadow map and, on a ground under the torus, the contact shadow
  const Mesh ground_mesh = make_grid(12, 1);
  DrawItem ground{.mesh = &ground_mesh, .world_from_model = Mat4f::translation({0, -1.45f, 0}), .material = {}, .cull = Cull::None, .ground = o.shadows};
  ground.material.specular = 0;
  DrawItem item;
  item.mesh = &mesh;
  Material& m = item.material;  // colour = base (0.15 + 0.85 N·L) + 0.4 (N·H)^32
  m.base_color = {0.9f, 0.55f, 0.2f}, m.shading = Shading::Phong;
  m.ambient = 0.15f, m.diffuse = 0.85f, m.specular = 0.4f, m.shininess = 32;
  item.cull = Cull::Back;
  const Quatf q0 = Quatf::from_axis_angle({1, 0, 0}, radians(20.0f));
  const Quatf q1 = Quatf::from_axis_angle(normalize(Vec3f{0.3f, 1, 0.2f}), radians(160.0f));

  Renderer renderer(settings);
  Image image;
  const auto frame = [&](int i) {
    const float t = o.frames > 1 ? float(i) / float(o.frames - 1) : 0.0f;
    item.world_from_model = model_matrix(slerp(q0, q1, t));  // the rotation matrix of the slerped quaternion
    const std::array<DrawItem, 2> items{item, ground};
    renderer.render(camera, std::span(&light, 1), std::span(items.data(), o.shadows || o.ground ? 2 : 1), image);
  };
  // --overlay: the marks of a figure on every frame, a trail of 1,000 points (a point on
  // the torus, over the slerp path) and 20 labels, composited in linear light.
  Trail trail;
  for (int i = 0; i < 1000; ++i) trail.add(rotate(slerp(q0, q1, float(i) / 999.0f), Vec3f{1.4f, 0, 0}));
  const std::optional<Typesetter> typesetter = o.overlay ? std::optional(Typesetter::standard()) : std::nullopt;
  const auto draw_overlay = [&] {
    Canvas canvas = Canvas::from_image(std::move(image), Encoding::Raw);
    View view;
    view.camera = camera, view.width = width, view.height = height, view.depth = &renderer.depth();
    trail.draw(canvas, view, mark_3d(solid_stroke(3, {0.2f, 0.75f, 1.0f}), DepthMode::Tested, 0.3f));
    TextStyle style;
    style.size = 16, style.paint = {{1, 1, 1}, 1};
    for (int k = 0; k < 20; ++k)
      label_3d(canvas, view, *typesetter, trail.points()[std::size_t(k) * 50], "q_{" + std::to_string(k) + "} = slerp(q_0, q_1, t)", style);
    image = canvas.release_image(Encoding::Raw);
  };
  frame(0);  // warm-up
  if (o.overlay) draw_overlay();
  double render_ms = 0, encode_ms = 0, overlay_ms = 0;
  std::size_t png_bytes = 0;
  for (int i = 0; i < o.frames; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    frame(i);
    render_ms += ms_since(t0);
    if (o.overlay) {
      t0 = std::chrono::steady_clock::now();
      draw_overlay();
      overlay_ms += ms_since(t0);
    }
    if (o.no_encode) continue;
    t0 = std::chrono::steady_clock::now();
    png_bytes = encode_png(image).size();
    encode_ms += ms_since(t0);
  }
  if (!o.output.empty()) write_png(outputs, o.output, image);

  const double per_frame = render_ms / o.frames;
  const double tris = double(mesh.triangle_count());
  const double mtri = tris / (per_frame * 1e-3) / 1e6;
  const double msamples = double(width) * height * o.samples / (per_frame * 1e-3) / 1e6;
  const int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  char line[512];
  std::snprintf(line, sizeof line,
                "kaiten %s %dx%d samples=%d frames=%d triangles=%zu threads=%d simd=%s render_ms_per_frame=%.3f "
                "encode_ms_per_frame=%.3f overlay_ms_per_frame=%.3f mtri_per_s=%.2f msamples_per_s=%.1f peak_rss_mb=%.1f",
                mesh_name.c_str(), width, height, o.samples, o.frames, mesh.triangle_count(), threads,
                std::string(simd_target()).c_str(), per_frame, encode_ms / o.frames, overlay_ms / o.frames, mtri, msamples,
                peak_rss_mb());
  std::cout << line << "\n";
  Json j = Json::object()
               .set("mesh", mesh_name)
               .set("width", width)
               .set("height", height)
               .set("samples", o.samples)
               .set("frames", o.frames)
               .set("threads", threads)
               .set("simd", std::string(simd_target()))
               .set("triangles", mesh.triangle_count())
               .set("render_ms_per_frame", per_frame)
               .set("encode_ms_per_frame", encode_ms / o.frames)
               .set("overlay_ms_per_frame", overlay_ms / o.frames)
               .set("png_bytes", png_bytes)
               .set("mtri_per_s", mtri)
               .set("msamples_per_s", msamples)
               .set("peak_rss_mb", peak_rss_mb());
  std::cout << one_line(j) << "\n";
  if (!o.stages) return;

  // --stages: the same frames again on one thread, each stage timed on its own
  // (Renderer::profile), per frame.
  FrameSettings one = settings;
  one.threads = 1;
  Renderer single(one);
  StageTimes sum;
  for (int i = 0; i < o.frames; ++i) {
    const float t = o.frames > 1 ? float(i) / float(o.frames - 1) : 0.0f;
    item.world_from_model = model_matrix(slerp(q0, q1, t));
    const StageTimes s = single.profile(camera, std::span(&light, 1), std::span(&item, 1), image);
    sum.transform += s.transform, sum.setup += s.setup, sum.coverage += s.coverage, sum.shading += s.shading,
        sum.resolve += s.resolve;
  }
  const std::pair<const char*, double> rows[] = {{"transform (vertices to clip space, lighting)", sum.transform},
                                                 {"setup (clip, snap, cull, edges, bins)", sum.setup},
                                                 {"coverage and depth test", sum.coverage},
                                                 {"shading (and writing the samples)", sum.shading},
                                                 {"resolve (and empty tiles)", sum.resolve}};
  double total = 0;
  for (const auto& row : rows) total += row.second;
  std::printf("stages on one thread, simd=%s, ms per frame:\n", std::string(simd_target()).c_str());
  for (const auto& [name, ms] : rows)
    std::printf("  %-46s %8.3f  %5.1f %%\n", name, ms / o.frames, total > 0 ? 100.0 * ms / total : 0.0);
  std::printf("  %-46s %8.3f\n", "sum", total / o.frames);
  std::cout << one_line(Json::object()
                   .set("stages_ms_per_frame", Json::object()
                                                   .set("transform", sum.transform / o.frames)
                                                   .set("setup", sum.setup / o.frames)
                                                   .set("coverage", sum.coverage / o.frames)
                                                   .set("shading", sum.shading / o.frames)
                                                   .set("resolve", sum.resolve / o.frames))) << "\n";
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* bench = app.add_subcommand("bench", "Render the standard benchmark workload and report timings");
  bench->add_option("--mesh", o->mesh, "An OBJ mesh instead of the built-in torus");
  bench->add_flag("--shadows", o->shadows, "The light casts shadows (a 1024-texel shadow map, PCF), onto the torus and a ground under it with a contact shadow");
  bench->add_flag("--ground", o->ground, "The same ground under the torus, unshadowed: what --shadows costs is its time over this one's");
  bench->add_option("--torus", o->torus, "The built-in torus, UxV segments (default 96x48: 9,216 triangles; 512x256: 262,144)");
  bench->add_option("--write-obj", o->write_obj, "Write the mesh as an OBJ for the llvmpipe peer and stop");
  bench->add_option("--size", o->size, "WIDTHxHEIGHT")->capture_default_str();
  bench->add_option("--samples", o->samples, "1, 4 or 8")->check(whole_number(1, 8))->capture_default_str();
  bench->add_option("--frames", o->frames, "Frames timed after one warm-up frame")->check(whole_number(1, 1000000))->capture_default_str();
  bench->add_option("--threads", o->threads, "Threads; 0 = one per core")->check(whole_number(0, 256))->capture_default_str();
  bench->add_option("--output", o->output, "Write the last frame to this file (.png)");
  bench->add_flag("--no-encode", o->no_encode, "Skip timing the PNG encoder (for profiling the renderer)");
  bench->add_flag("--overlay", o->overlay, "Also draw and time a figure's marks: a 1,000-point trail and 20 labels");
  bench->add_flag("--stages", o->stages,
                  "Then time each stage of the same frames on one thread: transform, setup, coverage, shading, resolve");
  bench->add_flag("--targets", o->targets,
                  "List the SIMD targets (active, yes or no on this CPU) and stop; KAITEN_SIMD=NAME forces one");
  bench->callback([o] { run_bench(*o); });
}

}  // namespace kaiten::cli
