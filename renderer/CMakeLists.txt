# renderer/: three libraries, one a folder, each depending only on the ones before it.
#   io/      the one safe reader and writer, images and their codecs, colour encoding
#   raster/  3D: meshes, textures and the rasterizer (transform, clip, bin, cover, shade, resolve)
#   draw/    2D: the canvas, text, marks projected from 3D, figures (panels, diagrams, plots)
# kaiten::renderer is all three.
add_library(kaiten_io STATIC io/files.cpp io/color.cpp io/image.cpp io/png.cpp io/json.cpp io/html.cpp io/parallel.cpp io/cpu.cpp
            io/memory.cpp io/helper_program.cpp io/oiio_process.cpp io/tiff_check.cpp)
add_library(kaiten::io ALIAS kaiten_io)
target_link_libraries(kaiten_io PUBLIC kaiten::math PRIVATE PkgConfig::PNG PkgConfig::ZLIB)
set_target_properties(kaiten_io PROPERTIES EXPORT_NAME io)
# The formats other than PNG: OpenImageIO in a program of its own, kaiten-oiio
# (io/oiio_codec.h), started on first use and asked through a socket (io/oiio_process.h), so
# a command that meets only PNG never loads it and its crashes on damaged files are messages.
# Found beside an installed kaiten (LIBDIR/kaiten/), else where this build made it, else where
# it installs.
add_executable(kaiten_oiio io/oiio_program.cpp io/oiio_codec.cpp)
target_link_libraries(kaiten_oiio PRIVATE kaiten_flags PkgConfig::OIIO)
set_target_properties(kaiten_oiio PROPERTIES OUTPUT_NAME kaiten-oiio)
add_dependencies(kaiten_io kaiten_oiio)
target_compile_definitions(kaiten_io PRIVATE KAITEN_LIBDIR="${CMAKE_INSTALL_LIBDIR}" KAITEN_OIIO_PROGRAM_BUILT="$<TARGET_FILE:kaiten_oiio>"
                           KAITEN_OIIO_PROGRAM_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/kaiten/$<TARGET_FILE_NAME:kaiten_oiio>")

add_library(kaiten_raster STATIC raster/mesh.cpp raster/texture.cpp raster/raster.cpp raster/transform.cpp raster/setup.cpp raster/shadow.cpp
            raster/simd.cpp raster/simd_scalar.cpp raster/simd_sse2.cpp)
add_library(kaiten::raster ALIAS kaiten_raster)
# The tile stages and setup's triangle groups once per SIMD target (raster/simd_<target>.cpp
# from detail/tile_kernel.h and setup_kernel.h): each file turns its instruction set on with
# a pragma after its headers, so nothing shared is compiled wider than the baseline. The
# scalar reference is compiled with the vectorizers off.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(kaiten_raster PRIVATE raster/simd_sse4.cpp raster/simd_avx2.cpp raster/simd_avx512.cpp)
endif()
set_source_files_properties(raster/simd_scalar.cpp PROPERTIES COMPILE_OPTIONS
                            "$<IF:$<CXX_COMPILER_ID:Clang>,-fno-vectorize;-fno-slp-vectorize,-fno-tree-vectorize>")
target_link_libraries(kaiten_raster PUBLIC kaiten::io PRIVATE tinyobjloader::tinyobjloader)
set_target_properties(kaiten_raster PROPERTIES EXPORT_NAME raster)

add_library(kaiten_draw STATIC draw/canvas.cpp draw/text.cpp draw/layout.cpp draw/marks.cpp draw/figure.cpp draw/sheets.cpp)
add_library(kaiten::draw ALIAS kaiten_draw)
target_link_libraries(kaiten_draw PUBLIC kaiten::raster PRIVATE PkgConfig::STB)
set_target_properties(kaiten_draw PROPERTIES EXPORT_NAME draw)

add_library(kaiten_renderer INTERFACE)
add_library(kaiten::renderer ALIAS kaiten_renderer)
target_link_libraries(kaiten_renderer INTERFACE kaiten::io kaiten::raster kaiten::draw)
set_target_properties(kaiten_renderer PROPERTIES EXPORT_NAME renderer)
