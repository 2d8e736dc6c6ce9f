cmake_minimum_required(VERSION 3.25)
project(kaiten VERSION 0.2.0 DESCRIPTION "CPU software rasterizer for quaternion tutorials" LANGUAGES CXX)

include(CTest)  # defines BUILD_TESTING (ON by default)

option(KAITEN_WERROR "Treat compiler warnings as errors" OFF)
option(KAITEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KAITEN_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies the sanitizers)" OFF)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR OR CMAKE_BINARY_DIR MATCHES "/out(/|$)")
  message(FATAL_ERROR "Build in build/ (cmake --preset release), not in the source tree or out/")
endif()

# Flags every kaiten target shares. Images must be reproducible to the byte: no
# -ffast-math, no -march=native, and no contraction of a*b+c into an FMA, which would
# round differently on machines with and without FMA. -fno-math-errno changes no result
# (sqrt stays correctly rounded); it only drops the errno branch that keeps loops with
# sqrt from vectorizing.
add_library(kaiten_flags INTERFACE)
add_library(kaiten::flags ALIAS kaiten_flags)
target_compile_features(kaiten_flags INTERFACE cxx_std_20)
# What a consumer of the installed headers keeps too: the math's reproducibility flags. The
# warnings (and -Werror) are kaiten's own business: build interface only.
# -Wno-restrict: GCC 12 reports std::string concatenations falsely (GCC bug 105329).
target_compile_options(kaiten_flags INTERFACE -ffp-contract=off -fno-math-errno
                       $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${KAITEN_WERROR}>:-Werror>>)
set_target_properties(kaiten_flags PROPERTIES EXPORT_NAME flags)
if(KAITEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KAITEN_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
  endif()
  set(KAITEN_SANITIZE ON)
  target_compile_options(kaiten_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(KAITEN_SANITIZE)
  target_compile_options(kaiten_flags INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all>)
  # Installed from a sanitized build, the static libraries are instrumented: whoever links
  # them links the sanitizers' runtimes too (the compile flags stay kaiten's own).
  target_link_options(kaiten_flags INTERFACE -fsanitize=address,undefined)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
# OpenImageIO through pkg-config: its CMake package config on Debian 12 names
# /usr/include/opencv4, which is absent unless OpenCV is installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# PNG, the format kaiten renders to, read and written through libpng directly.
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)  # a TIFF's zip strips inflated before OpenImageIO decodes them (renderer/io/tiff_check.h)
# xxHash (libxxhash-dev), header only: sequence/manifest.cpp compiles it in.
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
# stb from Debian's libstb: the headers and the compiled implementations (stb_truetype).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

include(GNUInstallDirs)
add_subdirectory(math)
add_subdirectory(renderer)
add_subdirectory(calc)
add_subdirectory(compare)
add_subdirectory(scenes)
add_subdirectory(sequence)
add_subdirectory(cli)

include(cmake/install.cmake)  # cmake --install, the CMake package, pkg-config, CPack

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(tests/bench)  # the llvmpipe peer, when OSMesa is installed
if(KAITEN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
