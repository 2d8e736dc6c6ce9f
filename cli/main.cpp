// The `kaiten` command. Only this folder parses command lines (DESIGN.md).
//
// Exit codes: 0 success; 64 a bad command line (a flag, a value, a rotation token);
// 1 any other error (a file that cannot be read or written); `diff` and `verify` use
// idiff's codes (see diff_command.h). Every error is one line on stderr, and with --json
// also {"error": ..., "exit_code": ...} on stdout.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <new>

#include "arguments.h"
#include "json.h"
#include "bench_command.h"
#include "diff_command.h"
#include "figures_command.h"
#include "quat_command.h"
#include "render_command.h"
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
  add_render_command(app);
  add_figures_command(app);

  std::vector<std::string> args(argv, argv + argc);
  // With --json, every outcome is a JSON object on stdout, errors too, so scripts can
  // parse whatever happens; the line on stderr is for people.
  const bool json = std::find(args.begin(), args.end(), "--json") != args.end();
  const auto fail = [&](const std::string& raw, int code) {
    // One line whatever the names in it hold: control characters are written as \xNN.
    std::string message;
    for (unsigned char c : raw) {
      if (c >= 0x20 && c != 0x7f) {
        message += char(c);
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        message += buf;
      }
    }
    std::cerr << "kaiten: error: " << message << "\n";
    if (json) std::cout << Json::object().set("error", message).set("exit_code", code).dump() << "\n";
    return code;
  };
  try {
    reject_empty_arguments(args);
  } catch (const InputError& e) {
    return fail(e.what(), kUsage);
  }
  accept_idiff_spelling(args);
  // CLI11 would read "-heatmap" as -h followed by more letters and print the help with exit
  // 0, which diff and verify mean as PASS. kaiten has no combined short flags: a single dash
  // and a word is an unknown option (idiff's own one-dash spellings are rewritten above).
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a[0] == '-' && a[1] != '-' && std::isalpha(static_cast<unsigned char>(a[1])))
      return fail("unknown option '" + a + "' (kaiten's options take two dashes: -" + a + ")", kUsage);
  }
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
    return fail(std::string(e.what()) + " (see kaiten --help)", kUsage);
  } catch (const InputError& e) {
    return fail(e.what(), kUsage);
  } catch (const CommandError& e) {
    return fail(e.what(), e.exit_code);
  } catch (const std::bad_alloc&) {
    return fail("out of memory: the machine could not give kaiten what this job needs (try a smaller size)", 1);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  std::cout.flush();
  if (!std::cout) return fail("cannot write to standard output (a full disk, or a closed pipe?)", 1);
  return exit_code;
}
