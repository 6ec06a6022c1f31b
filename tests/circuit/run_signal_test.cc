// SIGTERM stops ganglion-run at a tick boundary: what the ticks run recorded is written, config.json says
// where and why it stopped, one line says so, and the exit code is 143 (docs/reliability.md, "Signals").
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/pending_signal_support.h"

namespace ganglion::circuit {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RunSignals, SigtermWritesTheTicksRunAndSaysWhereItStopped) {
  const fs::path root = fs::temp_directory_path() / ("ganglion-run-signal-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "drive.yaml") << "format: ganglion-circuit/1\n"
                                        "groups:\n"
                                        "  - {name: drive, model: poisson_source, size: 4, params: {probability: 0.5}}\n"
                                        "recorders:\n"
                                        "  - {kind: spikes, group: drive}\n";
  const fs::path out = root / "run";
  const fs::path log = root / "run.log";
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + (root / "drive.yaml").string() +
                              " --ticks 100000 --quiet --out " + out.string() + " > /dev/null 2> " + log.string();
  ASSERT_EQ(ganglion::test_support::run_with_pending_signal(command, SIGTERM), 143) << slurp(log);
  EXPECT_EQ(slurp(log), "ganglion-run: SIGTERM: stopped after 1 of 100000 ticks; what they recorded is in " +
                            out.string() + "\n");
  const nlohmann::json config = nlohmann::json::parse(slurp(out / "config.json"));
  EXPECT_EQ(config.at("run").at("ticks_run"), 1);
  EXPECT_EQ(config.at("run").at("stopped_by"), "SIGTERM");
  EXPECT_TRUE(fs::exists(out / "energy.json"));
  EXPECT_TRUE(fs::exists(out / "drive_spikes.csv"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace ganglion::circuit
