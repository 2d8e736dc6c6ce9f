// libFuzzer target: the OBJ reader (kaiten's strict check, then tinyobjloader). Any input
// must give a mesh or a MeshError; and whatever kaiten's check lets through, tinyobjloader
// must accept, so a user never sees tinyobjloader's own words (issue 8, case 14).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "renderer/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kaiten::Mesh mesh = kaiten::parse_obj(text, "fuzz.obj");
    mesh.validate();
  } catch (const kaiten::MeshError& e) {
    if (std::string(e.what()).find("tinyobjloader") != std::string::npos) std::abort();  // the check missed a case
  }
  return 0;
}
