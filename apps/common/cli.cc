// ganglion/apps/common/cli.cc — see cli.h.
#include "apps/common/cli.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace ganglion::cli {
namespace {

std::optional<double> read_finite(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string round_trip(double value) {
  char buffer[32];
  const auto [ptr, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc{} ? std::string(buffer, ptr) : std::string();
}

// A bound as people write it: whole numbers below 10^15 in digits ("100000000", not "1e+08").
std::string shortest(double value) {
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    char buffer[32];
    const auto [ptr, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
    if (error == std::errc{}) return std::string(buffer, ptr);
  }
  const std::string text = round_trip(value);
  return text.empty() ? std::to_string(value) : text;
}

// "ganglion-hexapod learn": the program and the commands selected on its command line.
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  const CLI::App* at = &app;
  for (;;) {
    const auto selected = at->get_subcommands();
    if (selected.empty()) break;
    at = selected.front();
    path += " " + at->get_name();
  }
  return path;
}

}  // namespace

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = read_finite(text);
        if (!value) return "expected a finite number, got '" + text + "'";
        text = round_trip(*value);
        return {};
      },
      "", "");
}

CLI::Validator not_a_flag() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.rfind("--", 0) == 0 ? "expected a value, got the flag '" + text + "'" : std::string();
      },
      "", "");
}

CLI::Validator not_empty(std::string what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string { return text.empty() ? "expected " + what + ", got ''" : std::string(); },
      "", "");
}

CLI::Validator name_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto eq = text.find('=');
        return eq == std::string::npos || eq == 0 ? "expected NAME=VALUE, got '" + text + "'" : std::string();
      },
      "", "");
}

std::pair<std::string, std::string> split_name_value(const std::string& text) {
  const auto eq = text.find('=');
  return {text.substr(0, eq), eq == std::string::npos ? std::string() : text.substr(eq + 1)};
}

CLI::Validator number_in(double min, double max, bool min_open) {
  return CLI::Validator(
      [min, max, min_open](std::string& text) -> std::string {
        const auto value = read_finite(text);
        const bool above_min = value && (min_open ? *value > min : *value >= min);
        if (!value || !above_min || *value > max) {
          return "expected a number in " + std::string(min_open ? "(" : "[") + shortest(min) + ", " + shortest(max) +
                 "], got '" + text + "'";
        }
        text = round_trip(*value);
        return {};
      },
      "", "");
}

CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, const std::string& help) {
  return app.add_option(name, target, help)->transform(finite_number())->type_name("X");
}

CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, double min, double max,
                        bool min_open, const std::string& help) {
  return app.add_option(name, target, help)->transform(number_in(min, max, min_open))->type_name("X");
}

CLI::Validator threads_or_auto() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text == "auto") {
          text = "0";
          return {};
        }
        const auto value = runtime::parse_integer_flag<unsigned>(text, 1, runtime::kMaxThreads);
        if (!value) return "expected auto or an integer in [1, " + std::to_string(runtime::kMaxThreads) + "], got '" + text + "'";
        text = std::to_string(*value);
        return {};
      },
      "", "");
}

CLI::Option* add_threads(CLI::App& app, unsigned& threads, const std::string& help) {
  return app.add_option("--threads", threads, help)->transform(threads_or_auto())->type_name("T|auto");
}

std::optional<int> parse_command_line(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                                      std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes its arguments last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return 0;
  } catch (const CLI::ExtrasError&) {
    // CLI11's own text lists the arguments last first; they are named here in the order given.
    std::string message = "unexpected argument";
    const std::vector<std::string> extras = app.remaining(true);
    if (extras.size() > 1) message += "s";
    for (const std::string& extra : extras) message += " '" + extra + "'";
    return report_usage_error(app, message, err);
  } catch (const CLI::ParseError& e) {
    return report_usage_error(app, e.what(), err);
  }
  return std::nullopt;
}

int report_usage_error(const CLI::App& app, const std::string& message, std::ostream& err) {
  err << app.get_name() << ": " << message << " (see " << command_path(app) << " --help)\n";
  return kExitUsage;
}

std::vector<std::string> arguments(int argc, char** argv) { return {argv + std::min(argc, 1), argv + argc}; }

}  // namespace ganglion::cli
