// The command line: every flag, and refusals that name the flag in the one form (apps/common/cli.h).
#include "apps/energy/energy_options.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace ganglion::apps::energy {
namespace {

EnergyOptions parse(const std::vector<std::string>& args) {
  EnergyCommandLine command_line;
  std::ostringstream out, err;
  const auto exit = command_line.parse(args, out, err);
  EXPECT_EQ(exit, std::nullopt) << err.str();
  return command_line.options();
}

// The refusal printed on stderr, without the program's prefix and the pointer to --help, after checking both
// and exit code 2; "(no error)" when the arguments were accepted.
std::string error_of(const std::vector<std::string>& args) {
  EnergyCommandLine command_line;
  std::ostringstream out, err;
  const auto exit = command_line.parse(args, out, err);
  if (!exit) return "(no error)";
  EXPECT_EQ(*exit, 2);
  EXPECT_EQ(out.str(), "");
  const std::string text = err.str();
  const std::string prefix = "ganglion-energy: ", suffix = " (see ganglion-energy --help)\n";
  if (!text.starts_with(prefix) || !text.ends_with(suffix)) return "(not in the shared form) " + text;
  return text.substr(prefix.size(), text.size() - prefix.size() - suffix.size());
}

TEST(EnergyOptions, ParsesEveryFlag) {
  const auto o = parse({"--workload", "random", "--size", "1000", "--seeds", "5", "--profile", "loihi", "--profile=x.json",
                        "--json", "out.json", "--ticks", "50", "--activity", "0.02", "--watts=30", "--data-dir", "d"});
  EXPECT_EQ(o.workload.kind, "random");
  EXPECT_EQ(o.workload.size, 1000u);
  EXPECT_EQ(o.workload.seeds, 5u);
  EXPECT_EQ(o.profiles, (std::vector<std::string>{"loihi", "x.json"}));
  EXPECT_EQ(o.json_file, "out.json");
  EXPECT_EQ(o.data_directory, "d");
  EXPECT_EQ(o.workload.ticks, 50);
  EXPECT_DOUBLE_EQ(o.workload.activity, 0.02);
  EXPECT_DOUBLE_EQ(o.watts, 30.0);
}

TEST(EnergyOptions, DefaultsAreEveryShippedProfileOneSeedAndFifteenWatts) {
  const auto o = parse({"--workload", "cuba"});
  EXPECT_TRUE(o.profiles.empty());
  EXPECT_EQ(o.workload.seeds, 1u);
  EXPECT_FALSE(o.workload.size.has_value());
  EXPECT_FALSE(o.workload.ticks.has_value());
  EXPECT_DOUBLE_EQ(o.workload.activity, 0.01);
  EXPECT_DOUBLE_EQ(o.watts, 15.0);
}

TEST(EnergyOptions, CircuitWorkloadTakesItsFile) {
  const auto o = parse({"--workload", "circuit:tests/data/x.circuit"});
  EXPECT_EQ(o.workload.kind, "circuit");
  EXPECT_EQ(o.workload.circuit_file, "tests/data/x.circuit");
  EXPECT_EQ(error_of({"--workload", "circuit:"}), "--workload: circuit: needs a file, as in circuit:FILE");
}

TEST(EnergyOptions, CircuitWorkloadTakesPluginsInOrder) {
  const auto o = parse({"--workload", "circuit:c.yaml", "--plugin", "lib/a.so", "--plugin=b.so"});
  EXPECT_EQ(o.workload.plugins, (std::vector<std::filesystem::path>{"lib/a.so", "b.so"}));
  EXPECT_EQ(error_of({"--workload", "random", "--plugin", "a.so"}), "--plugin: only the circuit:FILE workload loads plug-ins");
  EXPECT_EQ(error_of({"--workload", "circuit:c.yaml", "--plugin="}), "--plugin: 1 required PATH missing");
  EXPECT_EQ(error_of({"--workload", "circuit:c.yaml", "--plugin", ""}), "--plugin: expected a plug-in library path, got ''");
}

TEST(EnergyOptions, HelpAndVersionNeedNoWorkloadAndGoToStdoutWithExitZero) {
  for (const char* flag : {"--help", "--version"}) {
    EnergyCommandLine command_line;
    std::ostringstream out, err;
    EXPECT_EQ(command_line.parse({flag}, out, err), 0) << flag;
    EXPECT_EQ(err.str(), "") << flag;
    EXPECT_TRUE(out.str().starts_with(flag == std::string("--help") ? "Counts every operation" : "ganglion-energy "))
        << out.str();
  }
}

TEST(EnergyOptions, SizeSeedsAndTicksAreBoundedBeforeAnythingIsAllocated) {
  EXPECT_EQ(error_of({"--workload", "random", "--size", "16777216"}),
            "--size: expected an integer in [1, 4194304], got '16777216'");
  EXPECT_EQ(error_of({"--workload", "hexapod", "--seeds", "1000000000000"}),
            "--seeds: expected an integer in [1, 100000], got '1000000000000'");
  EXPECT_EQ(error_of({"--workload", "random", "--ticks", "1000000000000000"}),
            "--ticks: expected an integer in [1, 1099511627776], got '1000000000000000'");
  EXPECT_EQ(parse({"--workload", "random", "--size", "4194304"}).workload.size, 4194304u);
}

TEST(EnergyOptions, AnIntegerThatDoesNotFitItsTypeIsRefusedNotWrapped) {
  EXPECT_EQ(error_of({"--workload", "random", "--ticks", "99999999999999999999"}),
            "--ticks: expected an integer in [1, 1099511627776], got '99999999999999999999'");
  EXPECT_EQ(error_of({"--workload", "random", "--size", "18446744073709551617"}),
            "--size: expected an integer in [1, 4194304], got '18446744073709551617'");
}

TEST(EnergyOptions, RejectsBadFlagsNamingTheFlag) {
  EXPECT_EQ(error_of({"--workload", "random", "--sise", "3"}), "unexpected arguments '--sise' '3'");
  EXPECT_EQ(error_of({}), "--workload is required");
  EXPECT_EQ(error_of({"--workload", "walk"}), "--workload: expected hexapod, cuba, random or circuit:FILE, got 'walk'");
  EXPECT_EQ(error_of({"--workload", "random", "--size", "ten"}), "--size: expected an integer in [1, 4194304], got 'ten'");
  EXPECT_EQ(error_of({"--workload", "random", "--size", "0"}), "--size: expected an integer in [1, 4194304], got '0'");
  EXPECT_EQ(error_of({"--workload", "random", "--seeds", "-1"}), "--seeds: expected an integer in [1, 100000], got '-1'");
  EXPECT_EQ(error_of({"--workload", "random", "--ticks"}), "--ticks: 1 required T missing");
  EXPECT_EQ(error_of({"--workload", "random", "--activity", "1.5"}), "--activity: expected a number in [0, 1], got '1.5'");
  EXPECT_EQ(error_of({"--workload", "random", "--activity", "lots"}), "--activity: expected a number in [0, 1], got 'lots'");
  EXPECT_EQ(error_of({"--workload", "random", "--watts", "0"}), "--watts: expected a number in (0, 100000], got '0'");
  EXPECT_EQ(error_of({"--workload", "random", "--watts", "1e9"}),
            "--watts: expected a number in (0, 100000], got '1e9'");
  EXPECT_EQ(error_of({"--workload", "random", "--watts", "inf"}), "--watts: expected a number in (0, 100000], got 'inf'");
  EXPECT_EQ(error_of({"--workload", "random", "--json", ""}), "--json: expected a file name, got ''");
  EXPECT_EQ(error_of({"--workload", "hexapod", "--size", "100"}), "--size: the hexapod workload has a fixed size (8 neurons)");
  // A flag the workload would ignore is refused, not dropped.
  EXPECT_EQ(error_of({"--workload", "hexapod", "--activity", "0.2"}),
            "--activity: only the random workload has a set activity (the hexapod workload's comes from its own "
            "network)");
  EXPECT_EQ(error_of({"--activity", "0.2", "--workload", "cuba"}),
            "--activity: only the random workload has a set activity (the cuba workload's comes from its own network)");
}

}  // namespace
}  // namespace ganglion::apps::energy
