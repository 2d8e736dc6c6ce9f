// libFuzzer target: the scene loader. Any text must give a scene or a SceneError (never a
// crash, a hang or another exception), and a scene that loads must name only what exists.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scenes/load.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kaiten::scenes::Scene s = kaiten::scenes::parse_scene(text, "/nonexistent/fuzz.toml");
    for (const auto& o : s.objects)  // a mesh may be missing (shape "none"), a texture never without one
      if (o.panel < 0 || o.panel >= int(s.panels.size()) || o.parent >= int(s.objects.size()) || (o.texture && !o.mesh)) std::abort();
    for (const auto& ov : s.overlays)
      if (ov.panel >= int(s.panels.size()) || ov.object >= int(s.objects.size()) || (ov.panel >= 0 && s.panels[std::size_t(ov.panel)].plot())) std::abort();
    if (s.frames < 1 || s.width < 1 || s.height < 1) std::abort();
  } catch (const kaiten::scenes::SceneError&) {
  }
  return 0;
}
