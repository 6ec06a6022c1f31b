// The run folder's JSON files as `ganglion-hexapod serve` reads them (apps/hexapod/hexapod_dashboard.h,
// hexapod_run_folder.h): what is shown, and a damaged or mistyped file refused at FILE:LINE:COL with its field.
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "app_test_support.h"
#include "apps/hexapod/hexapod_dashboard.h"
#include "apps/hexapod/hexapod_run_folder.h"
#include "devices/body.h"

namespace ganglion::apps::hexapod {
namespace {

namespace fs = std::filesystem;

fs::path folder_with(const std::string& name, const std::map<std::string, std::string>& files) {
  const fs::path dir = test_support::fresh_dir("replay-files", name);
  fs::create_directories(dir);
  for (const auto& [file, text] : files) std::ofstream(dir / file) << text;
  return dir;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ReplayFiles, TheHeaderShowsTheRecordedBodySeedTicksRuleAndThreshold) {
  const fs::path dir = folder_with("header", {{"config.json", R"({"body": "kinematic", "seed": 7, "ticks": 300,
 "rule": "improved", "reward": {"gyro_threshold": 0.25}, "learn": true})"}});
  ReplayHeader header = read_replay_header(dir);
  EXPECT_EQ(header.shown.body, "kinematic");
  EXPECT_EQ(header.shown.seed, 7u);
  EXPECT_EQ(header.shown.ticks, 300);
  EXPECT_EQ(header.rule, "improved");
  EXPECT_EQ(header.threshold_deg, 0.25 / devices::kReportUnitsPerDegree);
  std::ofstream(dir / "calibration.json") << R"({"threshold_deg": 3.5})";
  EXPECT_EQ(read_replay_header(dir).threshold_deg, 3.5);
}

TEST(ReplayFiles, AMistypedSeedInConfigIsNamedWithItsFileLineAndField) {
  const fs::path dir = folder_with("seed", {{"config.json", "{\n  \"body\": \"kinematic\",\n  \"seed\": \"one\"\n}\n"}});
  EXPECT_EQ(error_of([&] { read_replay_header(dir); }),
            (dir / "config.json").string() + ":3:11: field 'seed': expected an integer in [0, " +
                std::to_string(std::numeric_limits<std::int64_t>::max()) + "], got 'one'");
}

TEST(ReplayFiles, AMistypedGyroThresholdIsNamedWithItsPath) {
  const fs::path dir = folder_with("reward", {{"config.json", "{\"body\": \"kinematic\",\n \"reward\": {\"gyro_threshold\": [1]}}"}});
  EXPECT_EQ(error_of([&] { read_replay_header(dir); }),
            (dir / "config.json").string() + ":2:31: field 'reward.gyro_threshold': expected a finite number, found a list");
}

TEST(ReplayFiles, EnergyTotalsAreReadPerProfileAndAMistypedTotalIsNamed) {
  const fs::path dir = folder_with("energy", {{"energy.json", R"({"run": {"profiles": [
  {"profile": "loihi2", "total_joules": 1.5e-6},
  {"profile": "cpu", "total_joules": "lots"}]}})"}});
  EXPECT_EQ(error_of([&] { read_energy_totals(dir / "energy.json"); }),
            (dir / "energy.json").string() + ":3:38: field 'run.profiles[1].total_joules': expected a finite number, got 'lots'");
  std::ofstream(dir / "energy.json")
      << R"({"run": {"profiles": [{"profile": "loihi2", "total_joules": 1.5e-6}, {"profile": "cpu", "total_joules": null}]}})";
  EXPECT_EQ(read_energy_totals(dir / "energy.json"),
            (std::map<std::string, std::optional<double>>{{"cpu", std::nullopt}, {"loihi2", 1.5e-6}}));
}

TEST(ReplayFiles, AStatusOutsideTheThreeStatesOrCutShortIsNamed) {
  const fs::path dir = folder_with("status", {{"status.json", "{\"format_version\": 1,\n \"state\": \"runing\"}"}});
  EXPECT_EQ(error_of([&] { read_run_state(dir / "status.json"); }),
            (dir / "status.json").string() + ":2:11: field 'state': expected running, stopped or finished, got 'runing'");
  std::ofstream(dir / "status.json") << "{\"format_version\": 1,\n \"state\": \"finished\"}";
  EXPECT_EQ(read_run_state(dir / "status.json"), "finished");
  std::ofstream(dir / "status.json") << "{\"format_version\": 1,\n \"state\": ";
  EXPECT_EQ(error_of([&] { read_run_state(dir / "status.json"); }),
            (dir / "status.json").string() + ":2:11: field 'state': syntax error while parsing value - unexpected end "
                                             "of input; expected '[', '{', or a literal");
}

}  // namespace
}  // namespace ganglion::apps::hexapod
