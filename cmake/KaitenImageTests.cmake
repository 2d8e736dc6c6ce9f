# Golden-image tests for CTest, with kaiten as the judge.
#
#   kaiten_add_image_test(NAME <name> [COMMAND <command> <args>...] [SCENE <file>]
#                         OUTPUT <file or folder> GOLDEN <file or folder>
#                         [TOLERANCE <preset> | TOLERANCE <kaiten verify flags>...])
#     runs COMMAND (or, with SCENE alone, `kaiten render <file> --out <OUTPUT>`), then
#     `kaiten verify OUTPUT --golden GOLDEN` with the tolerance: auto (the default: exact when
#     the goldens' FINGERPRINT, in their folder itself, is this kaiten's build, portable
#     when not), exact (not one 8-bit step), portable (one step on 0.1% of the pixels, none
#     past 1.5: goldens made with another libm), or kaiten verify's idiff-style flags
#     (--fail 0.01 --failpercent 1 ...), or flip: the perceptual FLIP metric (mean error at most
#     0.01 at 67 pixels per degree), optionally followed by its flags (flip --flip-max 0.3 --ppd 40).
#   kaiten_add_scene_tests(DIRECTORY <folder of scene files> GOLDEN <folder> [TOLERANCE ...])
#     one test per scene file, rendered in memory by `kaiten verify --scenes` against the
#     golden folder's frames of that scene.
#
# KAITEN_UPDATE_GOLDENS=1 in the environment (ctest runs with it) makes every such test write
# the goldens that are new or failing and say which; with CI=true it refuses instead.
include_guard(GLOBAL)
set(_KAITEN_IMAGE_TEST_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/kaiten_image_test.cmake")

# TOLERANCE: a preset (exact, portable, auto, flip), optionally followed by kaiten verify flags
# that override its values, or flags alone; nothing: auto.
function(_kaiten_tolerance out caller)
  set(words ${ARGN})
  if(NOT words)
    set(${out} --tolerance auto PARENT_SCOPE)
    return()
  endif()
  list(GET words 0 first)
  if(first STREQUAL "exact" OR first STREQUAL "portable" OR first STREQUAL "auto")
    list(REMOVE_AT words 0)
    set(flags --tolerance ${first} ${words})
  elseif(first STREQUAL "flip")
    list(REMOVE_AT words 0)
    set(flags --metric flip ${words})
  elseif(first MATCHES "^--")
    set(flags ${words})
  else()
    message(FATAL_ERROR "${caller}: TOLERANCE ${first}: give exact, portable, auto or flip, or kaiten verify's flags (--fail 0.01 ...)")
  endif()
  set(${out} "${flags}" PARENT_SCOPE)
endfunction()

function(_kaiten_require caller)
  foreach(key ${ARGN})
    if("${ARG_${key}}" STREQUAL "")
      message(FATAL_ERROR "${caller}: ${key} is required")
    endif()
  endforeach()
endfunction()

function(kaiten_add_image_test)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;OUTPUT;GOLDEN;SCENE" "COMMAND;TOLERANCE")
  set(caller "kaiten_add_image_test(${ARG_NAME})")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${caller}: unknown arguments: ${ARG_UNPARSED_ARGUMENTS} (NAME, COMMAND, SCENE, OUTPUT, GOLDEN, TOLERANCE)")
  endif()
  _kaiten_require(kaiten_add_image_test NAME OUTPUT GOLDEN)
  list(LENGTH ARG_COMMAND command_words)
  if(command_words EQUAL 0 AND "${ARG_SCENE}" STREQUAL "")
    message(FATAL_ERROR "${caller}: give COMMAND, or SCENE to render")
  endif()
  if(command_words GREATER 0 AND NOT "${ARG_SCENE}" STREQUAL "")
    message(FATAL_ERROR "${caller}: give COMMAND or SCENE, not both")
  endif()
  if(command_words EQUAL 0)
    set(ARG_COMMAND $<TARGET_FILE:kaiten::kaiten> render ${ARG_SCENE} --out ${ARG_OUTPUT} --quiet)
  else()
    # A first word that names a target of the project (declared before or after this call)
    # runs its file, as add_test(COMMAND) does: decided when the build is generated.
    list(GET ARG_COMMAND 0 first)
    if(NOT first MATCHES "^\\$<" AND NOT IS_ABSOLUTE "${first}")
      list(REMOVE_AT ARG_COMMAND 0)
      list(PREPEND ARG_COMMAND "$<IF:$<TARGET_EXISTS:${first}>,$<TARGET_FILE:${first}>,${first}>")
    endif()
  endif()
  _kaiten_tolerance(flags "${caller}" ${ARG_TOLERANCE})
  # Lists travel to the script as one argument each: their semicolons as $<SEMICOLON> (an
  # argument of COMMAND cannot itself hold a semicolon: CMake lists cannot).
  string(REPLACE ";" "$<SEMICOLON>" command "${ARG_COMMAND}")
  string(REPLACE ";" "$<SEMICOLON>" flags "${flags}")
  add_test(NAME ${ARG_NAME}
           COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten::kaiten> "-DRUN=${command}" "-DOUTPUT=${ARG_OUTPUT}"
                   "-DGOLDEN=${ARG_GOLDEN}" "-DFLAGS=${flags}" -P ${_KAITEN_IMAGE_TEST_SCRIPT})
endfunction()

function(kaiten_add_scene_tests)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "DIRECTORY;GOLDEN;PREFIX" "TOLERANCE")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "kaiten_add_scene_tests: unknown arguments: ${ARG_UNPARSED_ARGUMENTS} (DIRECTORY, GOLDEN, PREFIX, TOLERANCE)")
  endif()
  _kaiten_require(kaiten_add_scene_tests DIRECTORY GOLDEN)
  get_filename_component(dir "${ARG_DIRECTORY}" ABSOLUTE)
  get_filename_component(golden "${ARG_GOLDEN}" ABSOLUTE)
  file(GLOB scenes CONFIGURE_DEPENDS "${dir}/*.toml")
  if(NOT scenes)  # a misspelt folder must not make a green run of no tests
    message(FATAL_ERROR "kaiten_add_scene_tests: ${ARG_DIRECTORY} holds no .toml scene files")
  endif()
  _kaiten_tolerance(flags kaiten_add_scene_tests ${ARG_TOLERANCE})
  string(REPLACE ";" "$<SEMICOLON>" flags "${flags}")
  foreach(scene ${scenes})
    get_filename_component(name "${scene}" NAME_WE)
    add_test(NAME ${ARG_PREFIX}${name}
             COMMAND ${CMAKE_COMMAND} -DKAITEN=$<TARGET_FILE:kaiten::kaiten> "-DSCENE=${scene}" "-DGOLDEN=${golden}"
                     "-DFLAGS=${flags}" -P ${_KAITEN_IMAGE_TEST_SCRIPT})
  endforeach()
endfunction()
