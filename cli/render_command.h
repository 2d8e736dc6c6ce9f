// `kaiten render SCENE.toml`: a scene file to a PNG frame sequence, a manifest and a contact
// sheet (scenes/README.md has the format; the README the command). The job is
// sequence::render (sequence/render.h); this is its command line and its lines on screen.
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {

void add_render_command(CLI::App& app);

}  // namespace kaiten::cli
