# compare/: image comparison (idiff's rules and more), the engine of kaiten diff and verify and
# of the tests' golden checks. It renders nothing; it reads images through renderer/io's
# one reader.
add_library(kaiten_compare STATIC compare.cpp flip.cpp flip_simd_baseline.cpp verify.cpp report.cpp)
add_library(kaiten::compare ALIAS kaiten_compare)
# ꟻLIP's row functions (detail/flip_kernel.h) once for the baseline and once per wide SIMD
# target, chosen as the rasterizer's stages are (renderer/io/cpu.h: the CPU's widest, or
# KAITEN_SIMD's). -fno-trapping-math lets the compiler compute both sides of a choice and pick
# one, so that the loops become SIMD; no value changes, only floating-point exception flags,
# which kaiten never reads.
set_source_files_properties(flip_simd_baseline.cpp flip_simd_avx2.cpp flip_simd_avx512.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(kaiten_compare PRIVATE flip_simd_avx2.cpp flip_simd_avx512.cpp)
  target_compile_definitions(kaiten_compare PRIVATE KAITEN_FLIP_WIDE=1)
endif()
target_link_libraries(kaiten_compare PUBLIC kaiten::io)
# OpenImageIO's version for the build's fingerprint (verify.h): its header only, nothing linked.
target_include_directories(kaiten_compare PRIVATE $<TARGET_PROPERTY:PkgConfig::OIIO,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(kaiten_compare PROPERTIES EXPORT_NAME compare)
