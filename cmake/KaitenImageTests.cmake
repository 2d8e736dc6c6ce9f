# Golden-image tests for CTest, with kaiten as the judge.
#
#   kaiten_add_image_test(NAME <name> [COMMAND <command> <args>...] [SCENE <file>]
#                         OUTPUT <file or folder> GOLDEN <file or folder>
#                         [TOLERANCE <preset> | TOLERANCE <kaiten verify flags>...])
#     runs COMMAND (or, with SCENE alone, `kaiten render <file> --out <OUTPUT>`), then
#     `kaiten verify OUTPUT --golden GOLDEN` with the tolerance: auto (the default: exact when
#     the goldens' FINGERPRINT, in their folder or above, is this kaiten's build, portable
#     when not), exact (not one 8-bit step), portable (one step on 0.1% of the pixels, none
#     past 1.5: goldens made with another libm), or kaiten verify's idiff-style flags
#     (--fail 0.01 --failpercent 1 ...).
#   kaiten_add_scene_tests(DIRECTORY <folder of scene files> GOLDEN <folder> [TOLERANCE ...])
#     one test per scene file, rendered in memory by `kaiten verify --scenes` against the
#     golden folder's frames of that scene.
#
# KAITEN_UPDATE_GOLDENS=1 in the environment (ctest runs with it) makes every such test write
# the goldens that are new or failing and say which; with CI=true it refuses instead.
include_guard(GLOBAL)
set(_KAITEN_IMAGE_TEST_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/kaiten_image_test.cmake")

function(_kaiten_tolerance out)
  if(NOT ARGN)
    set(flags --tolerance auto)
  elseif(ARGN STREQUAL "exact" OR ARGN STREQUAL "portable" OR ARGN STREQUAL "auto")
    set(flags --tolerance ${ARGN})
  else()
    set(flags ${ARGN})
  endif()
  set(${out} "${flags}" PARENT_SCOPE)
endfunction()

function(kaiten_add_image_test)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;OUTPUT;GOLDEN;SCENE" "COMMAND;TOLERANCE")
  if(NOT ARG_NAME OR NOT ARG_OUTPUT OR NOT ARG_GOLDEN)
    message(FATAL_ERROR "kaiten_add_image_test: NAME, OUTPUT and GOLDEN are required")
  endif()
  if(NOT ARG_COMMAND AND NOT ARG_SCENE)
    message(FATAL_ERROR "kaiten_add_image_test(${ARG_NAME}): give COMMAND, or SCENE to render")
  endif()
  if(NOT ARG_COMMAND)
    set(ARG_COMMAND $<TARGET_FILE:kaiten::kaiten> render ${ARG_SCENE} --out ${ARG_OUTPUT} --quiet)
  endif()
  # A command that names a target of this project runs its file, as add_test(COMMAND) does.
  list(GET ARG_COMMAND 0 first)
  if(TARGET ${first})
    list(REMOVE_AT ARG_COMMAND 0)
    list(PREPEND ARG_COMMAND $<TARGET_FILE:${first}>)
  endif()
  _kaiten_tolerance(flags ${ARG_TOLERANCE})
  # Lists travel to the script as one argument each: their semicolons as $<SEMICOLON>.
  string(REPLACE ";" "$<SEMICOLON>" command "${ARG_COMMAND}")
  string(REPLACE ";" "$<SEMICOLON>" flags "${flags}")
  add_test(NAME ${ARG_NAME}
           COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten::kaiten> "-DRUN=${command}" "-DOUTPUT=${ARG_OUTPUT}"
                   "-DGOLDEN=${ARG_GOLDEN}" "-DFLAGS=${flags}" -P ${_KAITEN_IMAGE_TEST_SCRIPT})
endfunction()

function(kaiten_add_scene_tests)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "DIRECTORY;GOLDEN;PREFIX" "TOLERANCE")
  if(NOT ARG_DIRECTORY OR NOT ARG_GOLDEN)
    message(FATAL_ERROR "kaiten_add_scene_tests: DIRECTORY and GOLDEN are required")
  endif()
  get_filename_component(dir "${ARG_DIRECTORY}" ABSOLUTE)
  get_filename_component(golden "${ARG_GOLDEN}" ABSOLUTE)
  file(GLOB scenes CONFIGURE_DEPENDS "${dir}/*.toml")
  _kaiten_tolerance(flags ${ARG_TOLERANCE})
  string(REPLACE ";" "$<SEMICOLON>" flags "${flags}")
  foreach(scene ${scenes})
    get_filename_component(name "${scene}" NAME_WE)
    add_test(NAME ${ARG_PREFIX}${name}
             COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten::kaiten> "-DSCENE=${scene}" "-DGOLDEN=${golden}"
                     "-DFLAGS=${flags}" -P ${_KAITEN_IMAGE_TEST_SCRIPT})
  endforeach()
endfunction()
