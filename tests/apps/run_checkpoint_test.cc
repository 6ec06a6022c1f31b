// ganglion-run --checkpoint-every and --resume DIR (apps/run/main.cc): a run stopped by SIGTERM, or killed after
// a checkpoint, and resumed writes the files of an uninterrupted run byte for byte (a plastic circuit with spike,
// state and weight recorders, final_weights.csv and energy.json); a folder that cannot go on, a changed
// circuit, a checkpoint of another run and bad flag values are refused with exit codes and messages that say
// which file and field.
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "runtime/checkpoint_format.h"
#include "tests/apps/app_test_support.h"
#include "tests/pending_signal_support.h"

namespace ganglion::apps::run {
namespace {
namespace fs = std::filesystem;
using hexapod::test_support::fresh_dir;
using hexapod::test_support::slurp;

const std::string kCircuit = std::string(GANGLION_SOURCE_DIR) + "/tests/data/circuits/stdp_weights.yaml";

// Runs ganglion-run ARGS with stderr into `log`; its exit code, or -1 when it did not exit.
int run(const std::string& args, const fs::path& log) {
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + args + " > /dev/null 2> " + log.string();
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The same with SIGTERM pending from the start: the run stops after its first tick.
int run_stopped(const std::string& args, const fs::path& log) {
  return test_support::run_with_pending_signal(
      std::string(GANGLION_RUN_BINARY) + " " + args + " > /dev/null 2> " + log.string(), SIGTERM);
}

// Every file of `expected` but config.json is in `actual` with the same bytes, and `actual` has no other files
// but checkpoint.bin.
void expect_same_outputs(const fs::path& expected, const fs::path& actual) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(expected)) names.insert(entry.path().filename().string());
  std::set<std::string> actual_names;
  for (const auto& entry : fs::directory_iterator(actual)) actual_names.insert(entry.path().filename().string());
  actual_names.erase("checkpoint.bin");
  EXPECT_EQ(actual_names, names);
  ASSERT_TRUE(names.count("final_weights.csv") && names.count("out_v.csv") && names.count("weights.npy"));
  for (const std::string& name : names) {
    if (name == "config.json") continue;
    EXPECT_EQ(slurp(actual / name), slurp(expected / name)) << name << " differs";
  }
}

class GanglionRunResume : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fresh_dir("run-resume", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(root_);
    ASSERT_EQ(run(kCircuit + " --ticks 300 --quiet --out " + (root_ / "whole").string(), root_ / "whole.log"), 0)
        << slurp(root_ / "whole.log");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(GanglionRunResume, SigtermStoppedRunResumedWritesTheUninterruptedRunsFiles) {
  const fs::path out = root_ / "stopped";
  const fs::path log = root_ / "stopped.log";
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(), log), 143)
      << slurp(log);
  EXPECT_EQ(slurp(log), "ganglion-run: SIGTERM: stopped after 1 of 300 ticks; what they recorded is in " +
                            out.string() + "; go on with: ganglion-run " + kCircuit + " --resume " + out.string() +
                            "\n");
  const nlohmann::json stopped = nlohmann::json::parse(slurp(out / "config.json"));
  EXPECT_EQ(stopped.at("run").at("state"), "stopped");
  EXPECT_EQ(stopped.at("run").at("ticks_run"), 1);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));

  ASSERT_EQ(run(kCircuit + " --resume " + out.string() + " --quiet", root_ / "resume.log"), 0)
      << slurp(root_ / "resume.log");
  expect_same_outputs(root_ / "whole", out);
  const nlohmann::json finished = nlohmann::json::parse(slurp(out / "config.json"));
  EXPECT_EQ(finished.at("run").at("state"), "finished");
  EXPECT_EQ(finished.at("run").at("ticks_run"), 300);
  EXPECT_EQ(finished.at("run").at("resumed_at"), nlohmann::json::array({1}));
  EXPECT_EQ(finished.at("run_id"), stopped.at("run_id"));
}

// A run killed (SIGKILL) right after its checkpoint at tick 200 leaves config.json "running", the checkpoint
// and no outputs: the folder a finished run with --checkpoint-every 100 leaves, less its outputs and with its
// state put back to running.
TEST_F(GanglionRunResume, RunKilledAfterAPeriodicCheckpointResumesFromItsTick) {
  const fs::path out = root_ / "killed";
  ASSERT_EQ(run(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(), root_ / "first.log"), 0)
      << slurp(root_ / "first.log");
  nlohmann::json config = nlohmann::json::parse(slurp(out / "config.json"));
  config["run"]["state"] = "running";
  std::ofstream(out / "config.json") << config.dump(2);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (name != "config.json" && name != "checkpoint.bin" && name != "made_by.json") fs::remove(entry.path());
  }
  ASSERT_EQ(run(kCircuit + " --resume " + out.string() + " --quiet --threads 2", root_ / "resume.log"), 0)
      << slurp(root_ / "resume.log");
  expect_same_outputs(root_ / "whole", out);
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "config.json")).at("run").at("resumed_at"), nlohmann::json::array({200}));
}

TEST_F(GanglionRunResume, StoppedRunWithoutCheckpointIsRefused) {
  const fs::path out = root_ / "plain";
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 300 --quiet --out " + out.string(), root_ / "plain.log"), 143);
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(kCircuit + " --resume " + out.string(), log), 2);
  EXPECT_EQ(slurp(log), "ganglion-run: --resume " + out.string() +
                            ": no checkpoint.bin to resume from: the run stopped after 1 of 300 ticks and made no "
                            "checkpoints (it ran without --checkpoint-every); start it again with --force --out " +
                            out.string() + "\n");
}

TEST_F(GanglionRunResume, FinishedRunIsNotResumed) {
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(kCircuit + " --resume " + (root_ / "whole").string(), log), 2);
  EXPECT_EQ(slurp(log), "ganglion-run: --resume " + (root_ / "whole").string() +
                            ": the run finished its 300 ticks; there is nothing to resume\n");
}

TEST_F(GanglionRunResume, ChangedCircuitIsRefusedNamingTheField) {
  const fs::path out = root_ / "stopped";
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(),
                        root_ / "stopped.log"),
            143);
  std::string text = slurp(kCircuit);
  text.replace(text.find("probability: 0.1"), 16, "probability: 0.2");
  const fs::path changed = root_ / "changed.yaml";
  std::ofstream(changed) << text;
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(changed.string() + " --resume " + out.string(), log), 3);
  EXPECT_EQ(slurp(log), "ganglion-run: " + changed.string() + ": not the circuit the run in " + out.string() +
                            " began with (" + (out / "config.json").string() +
                            "): /inputs/0/params/probability is 0.2, was 0.1; resume with that circuit, or start "
                            "afresh with --force --out " + out.string() + "\n");
  // The same circuit from another path is the same run.
  const fs::path copy = root_ / "copy.yaml";
  fs::copy_file(kCircuit, copy);
  EXPECT_EQ(run(copy.string() + " --resume " + out.string() + " --quiet", log), 0) << slurp(log);
}

TEST_F(GanglionRunResume, CheckpointOfAnotherRunIsRefusedNamingFileAndField) {
  const fs::path out = root_ / "stopped";
  const fs::path other = root_ / "other";
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(),
                        root_ / "stopped.log"),
            143);
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 400 --checkpoint-every 100 --quiet --out " + other.string(),
                        root_ / "other.log"),
            143);
  fs::copy_file(other / "checkpoint.bin", out / "checkpoint.bin", fs::copy_options::overwrite_existing);
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(kCircuit + " --resume " + out.string(), log), 3);
  const std::string message = slurp(log);
  EXPECT_EQ(message.rfind("ganglion-run: checkpoint " + (out / "checkpoint.bin").string() +
                              ": field 'config_digest': it belongs to another run: ",
                          0),
            0u)
      << message;
}

// Writes the checksum of `image`, a checkpoint image, again (runtime/checkpoint_format.h).
void rechecksum(std::string& image) {
  const std::size_t body = image.size() - sizeof(std::uint64_t);
  const std::uint64_t sum = runtime::fnv1a(std::as_bytes(std::span(image.data(), body)));
  std::memcpy(image.data() + body, &sum, sizeof sum);
}

// A checkpoint whose user section is well formed, with both checksums right, but records a spike of a neuron
// the group does not have.
TEST_F(GanglionRunResume, ForgedRecorderDataIsRefusedNamingFileAndField) {
  const fs::path out = root_ / "forged";
  ASSERT_EQ(run(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(), root_ / "first.log"), 0);
  nlohmann::json config = nlohmann::json::parse(slurp(out / "config.json"));
  config["run"]["state"] = "running";
  std::ofstream(out / "config.json") << config.dump(2);
  std::string image = slurp(out / "checkpoint.bin");
  // The user section is a checkpoint image of its own: magic, version, ganglion-run's tag string (u64 length,
  // text), the session's tag string, the spike recorders' count, then the first recorder's spike count and its
  // first spike (i64 tick, u64 neuron).
  const std::string tag = "ganglion-run circuit 1";
  const std::size_t tag_at = image.find(tag);
  ASSERT_NE(tag_at, std::string::npos);
  const std::size_t user_at = tag_at - sizeof(std::uint64_t) - 12;
  std::uint64_t user_size = 0;
  std::memcpy(&user_size, image.data() + user_at - sizeof user_size, sizeof user_size);
  std::string user = image.substr(user_at, user_size);
  const std::string session_tag = "ganglion circuit session 1";
  const std::size_t session_at = user.find(session_tag);
  ASSERT_NE(session_at, std::string::npos);
  const std::size_t first_neuron = session_at + session_tag.size() + 2 * sizeof(std::uint64_t) + sizeof(std::int64_t);
  std::int64_t first_tick = 0;
  std::memcpy(&first_tick, user.data() + first_neuron - sizeof first_tick, sizeof first_tick);
  const std::uint64_t neuron = 99;
  std::memcpy(user.data() + first_neuron, &neuron, sizeof neuron);
  rechecksum(user);
  image.replace(user_at, user_size, user);
  rechecksum(image);
  std::ofstream(out / "checkpoint.bin", std::ios::binary) << image;
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(kCircuit + " --resume " + out.string(), log), 3);
  EXPECT_EQ(slurp(log), "ganglion-run: checkpoint " + (out / "checkpoint.bin").string() +
                            ": field 'spike_recorders[0].spikes': spike 0 (tick " + std::to_string(first_tick) +
                            ", neuron 99) is out of order or outside the group of 12 and the ticks [0, 200)\n");
}

TEST_F(GanglionRunResume, DamagedConfigIsRefusedNamingTheField) {
  const fs::path out = root_ / "stopped";
  ASSERT_EQ(run_stopped(kCircuit + " --ticks 300 --checkpoint-every 100 --quiet --out " + out.string(),
                        root_ / "stopped.log"),
            143);
  nlohmann::json config = nlohmann::json::parse(slurp(out / "config.json"));
  config["run"]["flags"]["ticks"] = "many";
  std::ofstream(out / "config.json") << config.dump(2);
  const fs::path log = root_ / "resume.log";
  EXPECT_EQ(run(kCircuit + " --resume " + out.string(), log), 2);
  EXPECT_EQ(slurp(log), "ganglion-run: --resume " + out.string() + ": " + (out / "config.json").string() +
                            ": field 'run.flags.ticks': has the wrong type (string)\n");
}

TEST(GanglionRunCheckpointFlags, BadCheckpointEveryValuesAreUsageErrors) {
  const fs::path root = fresh_dir("run-resume", "flags");
  fs::create_directories(root);
  for (const std::string value : {"0", "-1", "1e3", "1099511627777", "ten"}) {
    const fs::path log = root / "log";
    EXPECT_EQ(run(kCircuit + " --ticks 10 --out " + (root / "out").string() + " --checkpoint-every " + value, log), 2);
    EXPECT_EQ(slurp(log), "ganglion-run: --checkpoint-every: expected an integer in [1, 1099511627776], got '" + value +
                              "' (see ganglion-run --help)\n");
  }
  const fs::path log = root / "log";
  EXPECT_EQ(run(kCircuit + " --resume " + (root / "out").string() + " --ticks 5", log), 2);
  EXPECT_EQ(slurp(log), "ganglion-run: --ticks excludes --resume (see ganglion-run --help)\n");
  EXPECT_EQ(run(kCircuit + " --out " + (root / "out").string(), log), 2);
  EXPECT_EQ(slurp(log), "ganglion-run: --ticks is required (or --resume DIR) (see ganglion-run --help)\n");
  EXPECT_FALSE(fs::exists(root / "out"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace ganglion::apps::run
