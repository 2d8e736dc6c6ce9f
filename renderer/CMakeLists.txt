# renderer/: framebuffer, rasterizer, shading, meshes, textures, image I/O.
add_library(kaiten_renderer STATIC files.cpp color.cpp image.cpp mesh.cpp texture.cpp raster.cpp canvas.cpp
            text.cpp marks.cpp figure.cpp)
add_library(kaiten::renderer ALIAS kaiten_renderer)
target_link_libraries(kaiten_renderer
  PUBLIC kaiten::math
  PRIVATE PkgConfig::OIIO PkgConfig::STB tinyobjloader::tinyobjloader)
set_target_properties(kaiten_renderer PROPERTIES EXPORT_NAME renderer)
