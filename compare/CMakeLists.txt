# compare/: image comparison (idiff's rules and more), the engine of kaiten diff and verify and
# of the tests' golden checks. It renders nothing; it reads images through renderer/io's
# one reader.
add_library(kaiten_compare STATIC compare.cpp flip.cpp verify.cpp report.cpp)
add_library(kaiten::compare ALIAS kaiten_compare)
# ꟻLIP's filter taps once per wide SIMD target (detail/flip_kernel.h), chosen as the
# rasterizer's stages are (renderer/io/cpu.h: the CPU's widest, or KAITEN_SIMD's); the others
# run the baseline's loop in flip.cpp.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(kaiten_compare PRIVATE flip_simd_avx2.cpp flip_simd_avx512.cpp)
  target_compile_definitions(kaiten_compare PRIVATE KAITEN_FLIP_WIDE=1)
endif()
target_link_libraries(kaiten_compare PUBLIC kaiten::io)
# OpenImageIO's version for the build's fingerprint (verify.h): its header only, nothing linked.
target_include_directories(kaiten_compare PRIVATE $<TARGET_PROPERTY:PkgConfig::OIIO,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(kaiten_compare PROPERTIES EXPORT_NAME compare)
