# calc/: the quaternion calculator behind `kaiten quat`: rotations as the command line writes
# them (rotation_spec.h), and verbs that write a result with the article's steps, or JSON.
add_library(kaiten_calc STATIC rotation_spec.cpp quat_verbs.cpp quat_algebra.cpp)
add_library(kaiten::calc ALIAS kaiten_calc)
target_link_libraries(kaiten_calc PUBLIC kaiten::math kaiten::io)
set_target_properties(kaiten_calc PROPERTIES EXPORT_NAME calc)
