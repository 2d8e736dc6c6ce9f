#include "scene_goldens.h"

#include <cstdio>
#include <memory>
#include <map>
#include <set>

#include "renderer/io/errors.h"
#include "scenes/frame.h"
#include "scenes/load.h"

namespace kaiten::sequence {

namespace fs = std::filesystem;

namespace {

// The frames of `scene` its golden folder names (empty: none, or no folder). A golden past
// the scene's last frame stands for no frame: it is put in `past_end`, with why.
std::set<int> golden_frames(const scenes::Scene& scene, const fs::path& file, const fs::path& dir,
                            std::map<std::string, std::string>& past_end) {
  std::set<int> frames;
  if (path_kind(dir) != PathKind::Folder) return frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string(), prefix = scene.name + "_";
    if (n.rfind(prefix, 0) != 0 || e.path().extension() != ".png") continue;
    const std::string digits = n.substr(prefix.size(), n.size() - prefix.size() - 4);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long f = std::stol(digits);
    if (f >= scene.frames) {
      past_end[scene.name + "/" + n] = "it names frame " + digits + ", but " + file.string() + " has " + std::to_string(scene.frames) + " frames";
      continue;
    }
    frames.insert(int(f));
  }
  return frames;
}

}  // namespace

std::vector<VerifyInput> scene_inputs(const fs::path& folder, const fs::path& golden_root, int threads, const std::string& lang,
                                      std::map<std::string, std::string>* past_end) {
  std::map<std::string, std::string> unused_past_end;
  const bool one = path_kind(folder) == PathKind::RegularFile && folder.extension() == ".toml";  // one scene file
  if (path_kind(folder) != PathKind::Folder && !one)
    throw InputError("verify: --scenes " + folder.string() + " is " + describe_path(folder) + ", not a folder of scene files (or one .toml)");
  const std::vector<fs::path> files = one ? std::vector<fs::path>{folder} : scenes::scene_files(folder);
  if (files.empty()) throw InputError("verify: --scenes " + folder.string() + " holds no .toml scene files");
  const bool unfinished = first_update_unfinished(golden_root);
  std::vector<VerifyInput> inputs;
  for (const fs::path& file : files) {
    auto scene = std::make_shared<scenes::Scene>(scenes::load_scene(file, {}, lang));
    const auto renderer = std::make_shared<std::unique_ptr<scenes::FrameRenderer>>();  // made at the first frame judged
    std::set<int> frames = golden_frames(*scene, file, golden_root / scene->name, past_end ? *past_end : unused_past_end);
    // A scene with no goldens stands for its first, middle and last frames; so does one whose
    // goldens a stopped first update left part-written (a kill -9 between its frames), which
    // otherwise would be finished with only the frames it had.
    if (frames.empty() || unfinished) frames.insert({0, (scene->frames - 1) / 2, scene->frames - 1});
    for (int f : frames) {
      char name[32];
      std::snprintf(name, sizeof name, "_%04d.png", f);
      inputs.push_back({scene->name + "/" + scene->name + name, {}, [scene, renderer, f, threads] {
                          if (!*renderer) *renderer = std::make_unique<scenes::FrameRenderer>(*scene, threads);
                          FileBytes b;
                          b.path = scene->name + "/frame " + std::to_string(f);
                          b.bytes = encode_png((*renderer)->render(f), {.compression = 9});
                          return b;
                        }});
    }
  }
  return inputs;
}

}  // namespace kaiten::sequence
