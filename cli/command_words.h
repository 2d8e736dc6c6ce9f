// The command line's words before CLI11 reads them (command_words.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace kaiten::cli {

// How far the words of a command line go down the verbs ("kaiten quat slerp"), and the first
// word that names no verb where one is required ("kaiten quat inverse"), with the verbs there.
struct CommandPath {
  std::string path = "kaiten";
  std::string unknown;
  CLI::App* at = nullptr;
  std::size_t next = 1;  // the index of the first word after the verbs
};
CommandPath command_path(CLI::App& app, const std::vector<std::string>& args);

// The options of a command and its verbs that take no value (flags).
void collect_flags(CLI::App& app, std::set<std::string>& flags);

// After `kaiten quat VERB`, the words that are not its options go behind "--", so an operand
// such as -i or -1,2,3,4 is never read as a flag.
void operands_after_dashes(std::vector<std::string>& args, const CommandPath& c);

// The messages: a word that is no verb there (with the nearest), an option the command does
// not have (with what does that), and memory running out, said for the command.
std::string unknown_verb(const CommandPath& c);
std::string unknown_option(const CommandPath& c, const std::string& name);
std::string out_of_memory(const std::string& path);

}  // namespace kaiten::cli
