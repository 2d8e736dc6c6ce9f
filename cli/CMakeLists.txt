# cli/: the `kaiten` command: options in, a library call, lines out. The verbs live in a
# library so the tests can call them.
add_library(kaiten_cli STATIC arguments.cpp command_words.cpp compare_flags.cpp quat_command.cpp bench_command.cpp diff_command.cpp verify_command.cpp sheet_command.cpp
            render_command.cpp check_layout_command.cpp figures_command.cpp help_command.cpp print.cpp)
add_library(kaiten::cli ALIAS kaiten_cli)
target_link_libraries(kaiten_cli PUBLIC kaiten::math kaiten::calc kaiten::renderer kaiten::compare kaiten::scenes kaiten::sequence CLI11::CLI11)
target_compile_definitions(kaiten_cli PRIVATE KAITEN_VERSION="${PROJECT_VERSION}")

add_executable(kaiten main.cpp large_pages.cpp)
target_compile_definitions(kaiten PRIVATE KAITEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(kaiten PRIVATE kaiten::cli)
set_target_properties(kaiten PROPERTIES EXPORT_NAME kaiten)

# The man pages, kaiten(1) and kaiten-VERB(1), written by the command from the option tables it
# parses with (kaiten help --man), so they cannot drift from it; installed with it.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/man/kaiten.1
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
                   COMMAND kaiten help --man ${CMAKE_CURRENT_BINARY_DIR}/man
                   DEPENDS kaiten COMMENT "Writing the man pages" VERBATIM)
add_custom_target(kaiten_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/man/kaiten.1)
