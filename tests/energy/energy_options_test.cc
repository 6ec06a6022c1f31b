// The command line: every flag, and errors that name the flag.
#include "apps/energy/energy_options.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ganglion::apps::energy {
namespace {

EnergyOptions parse(std::vector<std::string_view> args) { return parse_energy_options(args); }

std::string error_of(std::vector<std::string_view> args) {
  try {
    parse(std::move(args));
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EnergyOptions, ParsesEveryFlag) {
  const auto o = parse({"--workload", "random", "--size", "1000", "--seeds", "5", "--profile", "loihi", "--profile=x.json",
                        "--json", "out.json", "--ticks", "50", "--activity", "0.02", "--watts=30"});
  EXPECT_EQ(o.workload.kind, "random");
  EXPECT_EQ(o.workload.size, 1000u);
  EXPECT_EQ(o.workload.seeds, 5u);
  EXPECT_EQ(o.profiles, (std::vector<std::string>{"loihi", "x.json"}));
  EXPECT_EQ(o.json_file, "out.json");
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
  EXPECT_EQ(error_of({"--workload", "circuit:c.yaml", "--plugin="}), "--plugin: expected a plug-in library path, got ''");
}

TEST(EnergyOptions, HelpAndVersionNeedNoWorkload) {
  EXPECT_TRUE(parse({"--help"}).help);
  EXPECT_TRUE(parse({"--version"}).version);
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

TEST(EnergyOptions, RejectsBadFlagsNamingTheFlag) {
  EXPECT_EQ(error_of({"--workload", "random", "--sise", "3"}), "unknown flag '--sise'");
  EXPECT_EQ(error_of({}), "--workload: required (hexapod, cuba, random or circuit:FILE)");
  EXPECT_EQ(error_of({"--workload", "walk"}), "--workload: expected hexapod, cuba, random or circuit:FILE, got 'walk'");
  EXPECT_EQ(error_of({"--workload", "random", "--size", "ten"}), "--size: expected an integer in [1, 4194304], got 'ten'");
  EXPECT_EQ(error_of({"--workload", "random", "--size", "0"}), "--size: expected an integer in [1, 4194304], got '0'");
  EXPECT_EQ(error_of({"--workload", "random", "--seeds", "-1"}), "--seeds: expected an integer in [1, 100000], got '-1'");
  EXPECT_EQ(error_of({"--workload", "random", "--ticks"}), "--ticks: missing value");
  EXPECT_EQ(error_of({"--workload", "random", "--activity", "1.5"}), "--activity: expected a number in [0, 1], got '1.5'");
  EXPECT_EQ(error_of({"--workload", "random", "--activity", "lots"}), "--activity: expected a number, got 'lots'");
  EXPECT_EQ(error_of({"--workload", "random", "--watts", "0"}), "--watts: expected a number > 0, got '0'");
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
