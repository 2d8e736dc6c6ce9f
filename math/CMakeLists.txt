# math/: vectors, matrices, quaternions, Euler angles, interpolation, path metrics.
# Header-only and templated on the scalar: float for rendering, double for reference.
add_library(kaiten_math INTERFACE)
add_library(kaiten::math ALIAS kaiten_math)
target_include_directories(kaiten_math INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(kaiten_math INTERFACE kaiten::flags)
