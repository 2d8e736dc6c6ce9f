// `kaiten figures`: every tutorial scene (scenes/tutorial/*.toml) rendered into one folder —
// stills as PNG, animations as frame folders with their contact sheets and, when ffmpeg is
// installed, a video each — and a gallery, index.html, that shows them with their titles,
// what they show and the article's figures they belong to.
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {

void add_figures_command(CLI::App& app);

}  // namespace kaiten::cli
