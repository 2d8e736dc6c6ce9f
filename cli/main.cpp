// The `kaiten` command. Only this folder parses command lines (DESIGN.md).
//
// Exit codes: 0 success; 64 a bad command line (a flag, a value, a rotation token);
// 1 any other error (a file that cannot be read or written); `diff` and `verify` use
// idiff's codes (see diff_command.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "bench_command.h"
#include "diff_command.h"
#include "quat_command.h"
#include "sheets.h"
#include "renderer/image.h"
#include "renderer/mesh.h"

#ifndef KAITEN_VERSION
#error "KAITEN_VERSION is set by CMake"
#endif

int main(int argc, char** argv) {
  using namespace kaiten::cli;
  CLI::App app{"kaiten: render 3D rotation correctly, reproducibly and fast on a CPU", "kaiten"};
  app.set_version_flag("--version", "kaiten " KAITEN_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;  // set by the verbs whose exit code carries a verdict
  add_quat_command(app);
  add_bench_command(app);
  add_diff_command(app, exit_code);
  add_verify_command(app, exit_code);
  add_sheet_command(app);

  std::vector<std::string> args(argv, argv + argc);
  accept_idiff_spelling(args);
  std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kaiten: error: " << e.what() << " (see kaiten --help)\n";
    return kUsage;
  } catch (const InputError& e) {
    std::cerr << "kaiten: error: " << e.what() << "\n";
    return kUsage;
  } catch (const std::exception& e) {
    std::cerr << "kaiten: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
