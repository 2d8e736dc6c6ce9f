// The `kaiten` command. Only this folder parses command lines (DESIGN.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "bench_command.h"
#include "quat_command.h"

#ifndef KAITEN_VERSION
#error "KAITEN_VERSION is set by CMake"
#endif

int main(int argc, char** argv) {
  CLI::App app{"kaiten: render 3D rotation correctly, reproducibly and fast on a CPU", "kaiten"};
  app.set_version_flag("--version", "kaiten " KAITEN_VERSION);
  app.require_subcommand(1);
  kaiten::cli::add_quat_command(app);
  kaiten::cli::add_bench_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kaiten: error: " << e.what() << " (see kaiten --help)\n";
    return 2;
  } catch (const kaiten::cli::InputError& e) {
    std::cerr << "kaiten: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kaiten: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
