// SIGINT and SIGTERM stop ganglion-hexapod at a tick boundary: learning state is saved, one line says where
// it stopped, the exit code is 128 + signal, and a resume gives the unbroken run (docs/reliability.md).
#include <signal.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_test_support.h"
#include "apps/hexapod/hexapod_cli.h"
#include "tests/pending_signal_support.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using test_support::slurp;

fs::path fresh_dir(const std::string& name) { return test_support::fresh_dir("hexapod-signal-test", name); }

std::string join(const std::vector<std::string>& args) {
  std::string line;
  for (const auto& a : args) line += (line.empty() ? "" : " ") + a;
  return line;
}

std::vector<std::string> learn(const fs::path& dir) {
  return {"learn", "--body", "paper", "--rule", "paper", "--seed", "4", "--ticks", "150", "--checkpoint-every", "50",
          "--quiet", "--out", dir.string()};
}

TEST(HexapodSignals, SigtermStopsLearningAtATickBoundaryAndTheResumeIsTheUnbrokenRun) {
  const fs::path unbroken = fresh_dir("unbroken");
  const fs::path stopped = fresh_dir("stopped");
  std::ostringstream out, err;
  ASSERT_EQ(hexapod_main(learn(unbroken), out, err), 0) << err.str();
  const fs::path log = stopped.parent_path() / "stopped.log";
  const std::string command = std::string(GANGLION_HEXAPOD_BINARY) + " " + join(learn(stopped)) + " > /dev/null 2> " +
                              log.string();
  ASSERT_EQ(ganglion::test_support::run_with_pending_signal(command, SIGTERM), 143) << slurp(log);
  EXPECT_EQ(slurp(log), "ganglion-hexapod learn: SIGTERM: stopped at tick 1 of 150; checkpoint " +
                            (stopped / "checkpoint.bin").string() +
                            "; go on with: ganglion-hexapod learn --resume " + stopped.string() + "\n");
  const nlohmann::json status = nlohmann::json::parse(slurp(stopped / "status.json"));
  EXPECT_EQ(status.at("state"), "stopped");
  EXPECT_EQ(status.at("tick"), 1);
  EXPECT_EQ(status.at("stop"), "received SIGTERM");
  EXPECT_TRUE(fs::exists(stopped / "weights" / "tick_1.csv"));

  std::ostringstream resumed_out, resumed_err;
  ASSERT_EQ(hexapod_main({"learn", "--quiet", "--resume", stopped.string()}, resumed_out, resumed_err), 0)
      << resumed_err.str();
  EXPECT_EQ(slurp(unbroken / "checkpoint.bin"), slurp(stopped / "checkpoint.bin"));
  EXPECT_EQ(slurp(unbroken / "ticks.csv"), slurp(stopped / "ticks.csv"));
  EXPECT_EQ(slurp(unbroken / "spikes.csv"), slurp(stopped / "spikes.csv"));
  EXPECT_EQ(slurp(unbroken / "weights" / "final.csv"), slurp(stopped / "weights" / "final.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(stopped / "status.json")).at("state"), "finished");
}

TEST(HexapodSignals, SigintEndsASweepWithAPartialSummaryThatSaysSo) {
  const fs::path dir = fresh_dir("sweep");
  const fs::path log = dir.parent_path() / "sweep.log";
  const std::string command = std::string(GANGLION_HEXAPOD_BINARY) +
                              " sweep --body paper --seeds 4 --lr 0.1 --ticks 100 --threads 2 --quiet --out " +
                              dir.string() + " > /dev/null 2> " + log.string();
  ASSERT_EQ(ganglion::test_support::run_with_pending_signal(command, SIGINT), 130) << slurp(log);
  EXPECT_EQ(slurp(log), "ganglion-hexapod sweep: SIGINT: stopped after 0 of 4 runs; the finished ones are in " +
                            (dir / "runs.csv").string() + " and " + (dir / "summary.json").string() + "\n");
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("stopped").at("signal"), "SIGINT");
  EXPECT_EQ(summary.at("stopped").at("runs_requested"), 4);
  EXPECT_EQ(summary.at("runs"), 0);
  std::istringstream csv(slurp(dir / "runs.csv"));
  std::string header, row;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_FALSE(std::getline(csv, row)) << row;
}

}  // namespace
}  // namespace ganglion::apps::hexapod
