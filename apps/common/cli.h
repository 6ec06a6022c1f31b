// ganglion/apps/common/cli.h — the command-line layer every program shares, on CLI11 (libcli11-dev).
//
// Contract
//   Each program builds a CLI::App with its options and subcommands, so every command has its own --help,
//   and parses with parse_command_line(). Typed options are added with the helpers below, so that every
//   integer flag in every program is read by the one strict reader, runtime::parse_integer_flag, and every
//   number flag by finite_number():
//     - add_integer(app, "--ticks", ticks, 1, kMaxTicks, "ticks to run") refuses "1e3", "0x10", "+5", "-1" for
//       an unsigned flag, and any value outside [min, max], before anything is allocated from it. The text
//       CLI11 converts afterwards is the canonical decimal of the checked value, so CLI11's own conversion
//       (which reads "010" as octal) never sees anything else: there is no narrowing after the check.
//     - add_number(app, "--alpha", alpha, "...") refuses non-finite and malformed numbers; the (lo, hi] form
//       refuses values outside its range.
//     - add_threads(app, threads, "...") is `--threads T|auto`: T in [1, runtime::kMaxThreads], or auto, read
//       as 0 (the program then picks runtime::auto_thread_count).
//   A refusal reads "PROGRAM: --refractory: expected an integer in [0, 2147483647], got '4294967297'" and
//   names the command's help; it is exit code 2 (kExitUsage) in every program.
//   UsageError is the one exception for usage errors found after parsing (flags that exclude each other,
//   flags that do not apply to the chosen body); parse_command_line() does not throw it, the program's own
//   checks do, and report_usage_error() prints it in the same form.
//   Cost: parsing runs once per process; nothing here is on a hot path.
#pragma once

#include <concepts>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "runtime/integer_flag.h"

namespace ganglion::cli {

inline constexpr int kExitUsage = 2;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A transform accepting a decimal integer in [min, max] (runtime::parse_integer_flag) and rewriting the text to
// the value's canonical decimal.
template <std::integral T>
CLI::Validator integer_in(T min, T max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        const auto value = runtime::parse_integer_flag<T>(text, min, max);
        if (!value) return runtime::integer_range_refusal(text, min, max);
        text = std::to_string(*value);
        return {};
      },
      "", "");
}

// A transform accepting a finite number (std::from_chars, general format) and, when given, only within
// [min, max] (min_open: (min, max]); the text is rewritten to a round-tripping decimal of the value.
CLI::Validator finite_number();
// A check for text and path values: a value that starts with "--" is refused. CLI11 takes the word after an option
// as its value whatever it is, so "--out --quiet" would otherwise name a folder "--quiet".
CLI::Validator not_a_flag();
CLI::Validator number_in(double min, double max, bool min_open = false);
// A check refusing an empty value: "expected <what>, got ''".
CLI::Validator not_empty(std::string what);
// A check for --set NAME=VALUE: a name, then the first '='. split_name_value() splits a checked value there.
CLI::Validator name_value();
std::pair<std::string, std::string> split_name_value(const std::string& text);
// A check accepting what `accepts(text)` takes (anything testable as a bool, e.g. a parser returning an
// optional): "expected <expected>, got 'TEXT'" otherwise.
template <class Accepts>
CLI::Validator one_of(Accepts accepts, std::string expected) {
  return CLI::Validator(
      [accepts, expected](std::string& text) -> std::string {
        return accepts(text) ? std::string() : "expected " + expected + ", got '" + text + "'";
      },
      "", "");
}

template <std::integral T>
CLI::Option* add_integer(CLI::App& app, const std::string& name, T& target, T min, T max, const std::string& help) {
  return app.add_option(name, target, help)->transform(integer_in<T>(min, max))->type_name("N");
}
CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, const std::string& help);
CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, double min, double max,
                        bool min_open, const std::string& help);

// `--threads T|auto` into `threads`: 0 for auto, else T in [1, runtime::kMaxThreads].
CLI::Validator threads_or_auto();
CLI::Option* add_threads(CLI::App& app, unsigned& threads, const std::string& help);

// Parses `args` (without the program name) into `app`. std::nullopt: go on and run. Otherwise the exit code the
// program returns at once: 0 after printing --help (the selected command's) or --version to `out`, kExitUsage
// after printing the refusal to `err`.
std::optional<int> parse_command_line(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                                      std::ostream& err);

// Prints a usage error found after parsing in the form parse_command_line() uses, and returns kExitUsage.
int report_usage_error(const CLI::App& app, const std::string& message, std::ostream& err);

// argv[1..argc) as strings, for parse_command_line().
std::vector<std::string> arguments(int argc, char** argv);

}  // namespace ganglion::cli
