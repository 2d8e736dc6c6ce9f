// kaiten sequence: scenes verified against goldens (`kaiten verify --scenes`): every scene
// file in a folder (or one file), and for each the frames its goldens name
// (GOLDEN/<scene>/<scene>_NNNN.png); a scene with no goldens yet stands for its first,
// middle and last frames. Frames are rendered in memory when their case is judged.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "../compare/verify.h"

namespace kaiten::sequence {

// Throws InputError (not a folder of scenes, or none in it), CommandError (a golden naming a
// frame the scene has not), scenes::SceneError.
std::vector<VerifyInput> scene_inputs(const std::filesystem::path& scenes, const std::filesystem::path& golden_root, int threads,
                                      const std::string& lang);

}  // namespace kaiten::sequence
