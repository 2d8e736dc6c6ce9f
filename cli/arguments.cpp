#include "arguments.h"

#include <algorithm>
#include <charconv>
#include <set>

#include <CLI/CLI.hpp>

#include "renderer/io/image.h"

namespace kaiten::cli {

namespace {

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// CLI11 validators return an error text, or "" when the value is good.
template <class F> CLI::Validator validator(F check, std::string description) {
  return CLI::Validator(
      [check](std::string& value) -> std::string {
        try {
          check(value);
        } catch (const InputError& e) {
          std::string why = e.what();  // "value: 'abc' is not a number" -> "'abc' is not a number"
          return why.rfind("value: ", 0) == 0 ? why.substr(7) : why;
        }
        return {};
      },
      std::move(description));
}

}  // namespace

std::uint64_t parse_count(std::string_view text, std::string_view what, std::uint64_t lo, std::uint64_t hi) {
  const std::string range = hi == UINT64_MAX ? " (a whole number of at least " + std::to_string(lo) + ")"
                                             : " (a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ")";
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos)
    throw InputError(std::string(what) + ": " + quoted(text) + " is not a whole number written in digits" + range);
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range || value < lo || value > hi)
    throw InputError(std::string(what) + ": " + std::string(text) + " is out of range" + range);
  if (ec != std::errc() || ptr != text.data() + text.size())
    throw InputError(std::string(what) + ": " + quoted(text) + " is not a whole number");
  return value;
}

std::pair<int, int> parse_size(std::string_view text, std::string_view what, int max_side) {
  const auto x = text.find('x');
  if (x == std::string_view::npos)
    throw InputError(std::string(what) + ": " + quoted(text) + " is not WIDTHxHEIGHT, e.g. 1280x720");
  const std::string w = std::string(what) + " width", h = std::string(what) + " height";
  return {int(parse_count(text.substr(0, x), w, 1, std::uint64_t(max_side))),
          int(parse_count(text.substr(x + 1), h, 1, std::uint64_t(max_side)))};
}

double parse_length_mm(std::string_view text, std::string_view what) {
  const std::optional<double> mm = length_mm(text);
  if (!mm) throw InputError(std::string(what) + ": " + quoted(text) + " is not a width with its unit, e.g. 80mm, 8cm or 3.15in");
  if (*mm > kMaxPrintMm) throw InputError(std::string(what) + ": " + quoted(text) + " is wider than a metre");
  return *mm;
}

CLI::Validator whole_number(std::uint64_t lo, std::uint64_t hi) {
  return validator([lo, hi](const std::string& v) { parse_count(v, "value", lo, hi); },
                   "UINT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator one_of_counts(std::vector<std::uint64_t> allowed) {
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? (i + 1 == allowed.size() ? " or " : ", ") : "") + std::to_string(allowed[i]);
  return validator([allowed, list](const std::string& v) {
    const std::uint64_t n = parse_count(v, "value");
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end()) throw InputError("value: must be " + list + ", got " + v);
  }, list);
}

CLI::Validator finite_number() {
  return validator([](const std::string& v) { calc::parse_number(v, "value"); }, "NUMBER");
}

CLI::Validator number_or_infinity() {
  return validator([](const std::string& v) {
    if (v != "inf") calc::parse_number(v, "value");
  }, "NUMBER or inf");
}

void reject_empty_arguments(const std::vector<std::string>& args, const std::set<std::string>& flags) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos && eq + 1 == a.size())
      throw InputError(a.substr(0, eq) + ": the value is empty");
    if (!a.empty()) continue;
    if (i > 1 && args[i - 1].size() > 1 && args[i - 1][0] == '-' && !flags.count(args[i - 1]))
      throw InputError(args[i - 1] + ": the value is empty");
    throw InputError("argument " + std::to_string(i) + " is empty: an empty name is not a file, a number or a rotation");
  }
}

}  // namespace kaiten::cli
