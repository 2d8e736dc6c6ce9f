// `kaiten check-layout`: the texts of every frame of scenes checked for text printed over
// text, over a mark it does not name, and cut by a panel's edge, as `kaiten render` would
// draw them, writing nothing.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "arguments.h"
#include "print.h"
#include "render_command.h"
#include "renderer/draw/layout.h"
#include "renderer/io/errors.h"
#include "scenes/scene.h"

namespace kaiten::cli {

namespace {

struct CheckLayoutOptions {
  std::vector<std::string> scenes, sets;
  std::string lang = "en", frames;
  double scale = 1;
  bool quick = false, print = false, quiet = false, contrast = false;
  int frame = -1, threads = 0;
};

// A problem with its numbers masked: a live readout's digits change from frame to frame, its
// problem does not.
std::string shape_of(const std::string& what) {
  std::string s;
  for (char c : what) s += (c >= '0' && c <= '9') ? '#' : c;
  return s;
}

// One problem a line; the same problem in a run of consecutive frames once (as in its first
// frame), with the run.
void print_problems(const sequence::LayoutResult& r) {
  std::vector<sequence::LayoutProblem> p = r.problems;
  for (auto& x : p) x.what = shape_of(x.what);
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool first = true;  // is this the first frame of its run?
    for (std::size_t k = i; k-- > 0 && p[k].frame >= p[i].frame - 1;)
      if (p[k].frame == p[i].frame - 1 && p[k].what == p[i].what) first = false;
    if (!first) continue;
    int last = p[i].frame;
    for (std::size_t j = i + 1; j < p.size() && p[j].frame <= last + 1; ++j)
      if (p[j].what == p[i].what && p[j].frame == last + 1) last = p[j].frame;
    const std::string where = p[i].frame < 0 ? "still" : last == p[i].frame ? "frame " + std::to_string(last) : "frames " + std::to_string(p[i].frame) + "-" + std::to_string(last);
    std::cout << printable(r.scene_name + " " + where +
                           ": " + r.problems[i].what)
              << "\n";
  }
}

}  // namespace

void add_check_layout_command(CLI::App& app) {
  auto o = std::make_shared<CheckLayoutOptions>();
  auto* cmd = app.add_subcommand("check-layout", "Check every frame of scenes for text printed over text, over a mark it does not name, or cut by a panel's edge");
  cmd->add_option("scenes", o->scenes, "Scene files (TOML)")->required();
  cmd->add_option("--lang", o->lang, "The language of the scenes' texts: en, ja, ...")->capture_default_str();
  cmd->add_option("--scale", o->scale, "Check at this scale of the canvas and every size on it (as render --scale)")->check(finite_number());
  cmd->add_flag("--quick", o->quick, "At half size (as figures --quick)");
  cmd->add_flag("--print", o->print, "At twice the size (as figures --print)");
  cmd->add_option("--frames", o->frames, "Only a half-open range A:B of frames");
  cmd->add_option("--frame", o->frame, "Only frame N")->check(whole_number(0, 1000000));
  cmd->add_option("--set", o->sets, "KEY=VALUE: override one scene value (repeatable)")->allow_extra_args(false);
  cmd->add_option("--threads", o->threads, "Rasterizer threads; 0 = one per core")->check(whole_number(0, 256));
  cmd->add_flag("--contrast", o->contrast, "Also report text under WCAG 2's 4.5:1 contrast against what it is drawn on (its halo, or the pixels under it)");
  cmd->add_flag("--quiet", o->quiet, "Only the problems, no summary");
  cmd->footer("Exit status 0 when no text overlaps another or a mark or is cut (or, with --contrast, is faint), 1 otherwise.\nExample: kaiten check-layout scenes/tutorial/*.toml --lang ja --quick");
  cmd->callback([o] {
    if (int(o->quick) + int(o->print) + int(o->scale != 1) > 1) throw InputError("--scale, --quick and --print each choose a size: give one");
    sequence::RenderRequest r;
    r.sets = o->sets, r.lang = o->lang, r.threads = o->threads, r.frame = o->frame;
    r.scale = o->quick ? 0.5 : o->print ? 2 : o->scale;
    if (!o->frames.empty()) r.frames = parse_range(o->frames);
    int frames = 0, stills = 0;
    std::size_t problems = 0;
    for (const std::string& scene : o->scenes) {
      r.scene = scene;
      try {
        const sequence::LayoutResult result = sequence::check_layout(r, o->contrast ? kLeastContrast : 0);
        print_problems(result);
        frames += result.end - result.first, stills += int(result.still), problems += result.problems.size();
      } catch (const scenes::SceneError& e) {
        throw CommandError(1, e.what());
      }
    }
    if (!o->quiet)
      std::cout << "checked " << frames << (frames == 1 ? " frame" : " frames")
                << (stills ? " and " + std::to_string(stills) + (stills == 1 ? " composed still" : " composed stills") : "") << " of " << o->scenes.size() << (o->scenes.size() == 1 ? " scene" : " scenes") << ": "
                << (problems ? std::to_string(problems) + (problems == 1 ? " text problem" : " text problems")
                    : o->contrast ? "no text overlaps, is cut or is faint" : "no text overlaps or is cut") << "\n";
    if (problems) throw CommandError(1, std::to_string(problems) + (problems == 1 ? " text problem" : " text problems") + " (listed above)");
  });
}

}  // namespace kaiten::cli
