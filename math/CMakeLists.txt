# math/: vectors, matrices, quaternions, Euler angles, interpolation, path metrics.
# Header-only and templated on the scalar: float for rendering, double for reference.
add_library(kaiten_math INTERFACE)
add_library(kaiten::math ALIAS kaiten_math)
target_include_directories(kaiten_math INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)  # <kaiten/math/quat.h>
set_target_properties(kaiten_math PROPERTIES EXPORT_NAME math)
target_link_libraries(kaiten_math INTERFACE kaiten::flags)
