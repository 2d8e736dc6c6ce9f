// libFuzzer target: the OBJ reader (kaiten's strict check, then tinyobjloader). Any input
// must give a mesh or a MeshError; and whatever kaiten's check lets through, tinyobjloader
// must accept, so a user never sees tinyobjloader's own words (issue 8, case 14).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "renderer/raster/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kaiten::Mesh mesh = kaiten::parse_obj(text, "fuzz.obj");
    mesh.validate();
  } catch (const kaiten::MeshError& e) {
    // Only this message has no line number: kaiten's check let through what tinyobjloader
    // rejects. (Messages with a line may quote the file's words, "tinyobjloader" among them.)
    if (std::string(e.what()).rfind("fuzz.obj: not a valid OBJ file (tinyobjloader:", 0) == 0) std::abort();
  }
  return 0;
}
