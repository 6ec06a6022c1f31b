// Hexapod checkpoints from someone else: forged, foreign or left half-written (docs/reliability.md).
// Each is refused with a ConfigError naming the file and the field, and nothing in the run folder changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app_test_support.h"
#include "tests/runtime/checkpoint_forgery_support.h"
#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_loop.h"
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/checkpoint_format.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using test_support::slurp;
fs::path fresh_dir(const std::string& name) { return test_support::fresh_dir("hexapod-checkpoint-test", name); }

using testing::read_checkpoint_image;

template <class T>
void forge(const fs::path& file, std::size_t offset, T value) {
  testing::forge_checkpoint(file, offset, value);
}

HexapodRunConfig paper_config() {
  HexapodRunConfig c;
  c.rule = kernels::HexapodRuleKind::kImproved;
  c.body = "paper";
  c.seed = 5;
  c.ticks = 400;
  return c;
}

std::string load_error(const fs::path& file) {
  HexapodLoop loop(paper_config());
  try {
    loop.load_checkpoint(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(loaded)";
}

class HexapodCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_dir("loop");
    fs::create_directories(dir_);
    file_ = dir_ / "checkpoint.bin";
    HexapodLoop loop(paper_config());
    loop.set_observer([](const TickRecord&) {});
    loop.run(137);
    loop.save_checkpoint(file_);
    weights_ = loop.network().cores().front().weight;
  }
  std::string prefix() const { return "checkpoint " + file_.string() + ": field "; }
  // The loop's own section: after its magic come cumulative_reward, three spike totals, two ledgers, the
  // convergence window (start, length, last legs, last tick), then the commanded legs and tick.
  std::size_t loop_offset() const {
    const std::uint64_t magic = 0x3130504F4C584548ULL;
    return testing::find_in_checkpoint(file_, std::as_bytes(std::span(&magic, 1))) + 8;
  }
  fs::path dir_;
  fs::path file_;
  std::vector<float> weights_;
};

constexpr std::size_t kTickOffset = 8 + 4 + 8 + 8 + 8 + 8;  // magic, version, hash, seed, digest, empty run id

TEST_F(HexapodCheckpoint, ForgedNegativeHugeAndPastTheRunTicksAreRefusedNamingTheField) {
  for (const std::int64_t tick : {std::int64_t{-1}, std::int64_t{990}, std::int64_t{5000}, std::int64_t{1} << 62}) {
    SetUp();
    forge(file_, kTickOffset, tick);
    EXPECT_EQ(load_error(file_), prefix() + "'tick': " + std::to_string(tick) + " is outside the run's ticks [0, 400]");
  }
}

TEST_F(HexapodCheckpoint, ForgedNanWeightIsRefusedNamingTheField) {
  ASSERT_GE(weights_.size(), 4u);
  forge(file_, testing::find_in_checkpoint(file_, std::as_bytes(std::span(weights_.data(), 4))),
        std::numeric_limits<float>::quiet_NaN());
  const std::string error = load_error(file_);
  EXPECT_EQ(error.rfind(prefix() + "'weights': core 0: projection '", 0), 0u) << error;
  EXPECT_NE(error.find("synapse 0: weight nan is not finite"), std::string::npos) << error;
}

TEST_F(HexapodCheckpoint, ForgedWeightOutsideTheClipRangeIsRefused) {
  forge(file_, testing::find_in_checkpoint(file_, std::as_bytes(std::span(weights_.data(), 4))), 7.5f);
  const std::string error = load_error(file_);
  EXPECT_NE(error.find("weight 7.5 is outside rule 'hexapod_improved''s clip range [-2, 2]"), std::string::npos) << error;
}

TEST_F(HexapodCheckpoint, ForgedLoopStateIsRefusedNamingTheField) {
  const std::size_t at = loop_offset();
  forge(file_, at, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(load_error(file_), prefix() + "'cumulative_reward': not finite (the checkpoint is at tick 137)");
  SetUp();
  forge(file_, at + 16, std::uint64_t{1} << 40);  // the spikes before the last tick, more than the total
  EXPECT_EQ(load_error(file_), prefix() + "'cpg_spikes': the spike counts disagree (the checkpoint is at tick 137)");
  SetUp();
  const std::size_t window = at + 8 + 3 * 8 + 2 * sizeof(runtime::Counts);
  forge(file_, window + 8, std::int64_t{1} << 50);  // window length
  EXPECT_EQ(load_error(file_).rfind(prefix() + "'convergence': window [", 0), 0u);
  SetUp();
  forge(file_, window + 8 + 8 + 1, std::int64_t{-7});  // last tick
  EXPECT_EQ(load_error(file_),
            prefix() + "'convergence': last tick or legs out of range (the checkpoint is at tick 137)");
  SetUp();
  forge(file_, window + 8 + 8 + 1 + 8 + 1, std::int64_t{-9});  // commanded tick
  EXPECT_EQ(load_error(file_), prefix() + "'commanded': tick or legs out of range (the checkpoint is at tick 137)");
}

TEST_F(HexapodCheckpoint, SameStateGivesTheSameCheckpointBytes) {
  const std::vector<std::byte> first = read_checkpoint_image(file_);
  SetUp();
  EXPECT_EQ(read_checkpoint_image(file_), first);
}

// ---- the program: foreign checkpoints, file offsets and stale temporaries --------------------------------

int hexapod(const std::vector<std::string>& args, std::string& error) {
  std::ostringstream out, err;
  const int code = hexapod_main(args, out, err);
  error = err.str();
  return code;
}

std::vector<std::string> learn(const fs::path& dir, const std::string& seed) {
  return {"learn", "--body", "paper", "--rule", "paper", "--seed", seed, "--ticks", "120", "--checkpoint-every", "50",
          "--quiet", "--out", dir.string()};
}

TEST(HexapodCheckpointCli, ForeignCheckpointOfTheSameNetworkIsRefusedByName) {
  const fs::path mine = fresh_dir("mine");
  const fs::path other = fresh_dir("other");
  std::string error;
  ASSERT_EQ(hexapod(learn(mine, "3"), error), 0) << error;
  ASSERT_EQ(hexapod(learn(other, "4"), error), 0) << error;
  const std::string ticks_before = slurp(mine / "ticks.csv");
  fs::copy_file(other / "checkpoint.bin", mine / "checkpoint.bin", fs::copy_options::overwrite_existing);
  EXPECT_EQ(hexapod({"learn", "--quiet", "--resume", mine.string()}, error), 1);
  EXPECT_EQ(error, "ganglion-hexapod learn: checkpoint " + (mine / "checkpoint.bin").string() +
                       ": field 'seed': it belongs to another run: 4 stored, this run's is 3\n");
  EXPECT_EQ(slurp(mine / "ticks.csv"), ticks_before);
}

TEST(HexapodCheckpointCli, EditedConfigurationIsRefusedByItsDigest) {
  const fs::path dir = fresh_dir("edited");
  std::string error;
  ASSERT_EQ(hexapod(learn(dir, "3"), error), 0) << error;
  std::string config = slurp(dir / "config.json");
  const auto at = config.find("\"ticks\": 120");
  ASSERT_NE(at, std::string::npos);
  config.replace(at, 12, "\"ticks\": 121");
  runtime::write_file_atomically(dir / "config.json", config);
  EXPECT_EQ(hexapod({"learn", "--quiet", "--resume", dir.string()}, error), 1);
  EXPECT_NE(error.find(": field 'config_digest': it belongs to another run: "), std::string::npos) << error;
}

// config.json is read as a located tree: a mistyped, out-of-range or unknown field is named with its line,
// column and path, before the run's identity is compared and before anything is written.
TEST(HexapodCheckpointCli, AMistypedOutOfRangeOrUnknownConfigFieldIsNamedWithItsLineAndPath) {
  const fs::path dir = fresh_dir("config-fields");
  std::string error;
  ASSERT_EQ(hexapod(learn(dir, "3"), error), 0) << error;
  const std::string original = slurp(dir / "config.json");
  const std::string ticks_before = slurp(dir / "ticks.csv");
  const auto line_and_column_of = [&](const std::string& text, const std::string& needle) {
    const std::size_t at = text.find(needle);
    const std::size_t line_start = text.rfind('\n', at) + 1;
    return std::to_string(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1) + ":" +
           std::to_string(at - line_start + 1 + needle.find(':') + 2);
  };
  struct Case {
    std::string from, to, field, what;
  };
  const std::vector<Case> cases = {
      {"\"refractory\": 1", "\"refractory\": \"one\"", "neuron.refractory",
       "expected an integer in [0, 2147483647], got 'one'"},
      {"\"ticks\": 120", "\"ticks\": -120", "ticks", "expected an integer in [1, 1099511627776], got '-120'"},
      {"\"balance_kept\": 5.0", "\"balance_kept\": [5]", "reward.balance_kept", "expected a finite number, found a list"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    std::string config = original;
    const auto at = config.find(c.from);
    ASSERT_NE(at, std::string::npos);
    config.replace(at, c.from.size(), c.to);
    runtime::write_file_atomically(dir / "config.json", config);
    EXPECT_EQ(hexapod({"learn", "--quiet", "--resume", dir.string()}, error), 1);
    EXPECT_EQ(error, "ganglion-hexapod learn: " + (dir / "config.json").string() + ":" + line_and_column_of(config, c.to) +
                         ": field '" + c.field + "': " + c.what + "\n");
    EXPECT_EQ(slurp(dir / "ticks.csv"), ticks_before);
  }
  std::string config = original;
  config.insert(config.find("\"ticks\": 120"), "\"tick\": 5,\n  ");
  runtime::write_file_atomically(dir / "config.json", config);
  EXPECT_EQ(hexapod({"learn", "--quiet", "--resume", dir.string()}, error), 1);
  EXPECT_NE(error.find(": field 'tick': unknown key 'tick'; expected one of: "), std::string::npos) << error;
}

TEST(HexapodCheckpointCli, FileOffsetPastTheEndIsRefusedAndNothingIsPadded) {
  const fs::path dir = fresh_dir("offsets");
  std::string error;
  ASSERT_EQ(hexapod(learn(dir, "3"), error), 0) << error;
  const fs::path file = dir / "checkpoint.bin";
  const std::size_t size = read_checkpoint_image(file).size();
  forge(file, size - 8 - 16, std::uint64_t{1'000'000'000});  // the ticks.csv offset
  const std::string ticks_before = slurp(dir / "ticks.csv");
  EXPECT_EQ(hexapod({"learn", "--quiet", "--resume", dir.string()}, error), 1);
  EXPECT_EQ(error, "ganglion-hexapod learn: checkpoint " + file.string() + ": field 'offsets.ticks.csv': 1000000000 "
                   "bytes, past the end of the file (" + std::to_string(ticks_before.size()) + " bytes)\n");
  EXPECT_EQ(slurp(dir / "ticks.csv"), ticks_before);
}

TEST(HexapodCheckpointCli, ResumeRemovesStaleTemporariesAndWritesTheSameCheckpoint) {
  const fs::path unbroken = fresh_dir("unbroken");
  const fs::path killed = fresh_dir("killed");
  const auto long_learn = [](const fs::path& dir) {
    return "learn --body paper --rule paper --seed 3 --ticks 20000 --checkpoint-every 1000 --quiet --out " + dir.string();
  };
  std::string error;
  ASSERT_EQ(test_support::run_binary(long_learn(unbroken)), 0);
  ASSERT_TRUE(test_support::run_binary_killed_past(long_learn(killed), killed, 1000));
  // What a killed writer leaves half-written; no process 4194305 exists (the kernel's pid_max is 4194304 at most).
  const fs::path stale = killed / "checkpoint.bin.tmp-4194305";
  const fs::path stale_weights = killed / "weights" / "tick_100.csv.tmp-4194305";
  runtime::write_file_atomically(stale, std::string_view("half"));
  runtime::write_file_atomically(stale_weights, std::string_view("half"));
  ASSERT_EQ(hexapod({"learn", "--quiet", "--resume", killed.string()}, error), 0) << error;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_weights));
  EXPECT_EQ(slurp(unbroken / "checkpoint.bin"), slurp(killed / "checkpoint.bin"));
  EXPECT_EQ(slurp(unbroken / "config.json"), slurp(killed / "config.json"));
}

// ---- flags: bounded before anything is allocated, with no narrowing after the check --------------------

std::string usage_error(const std::vector<std::string>& args) {
  std::string error;
  EXPECT_EQ(hexapod(args, error), 2) << error;
  return error;
}

TEST(HexapodFlagBounds, WalkSecondsAreBoundedToASimulatedDay) {
  // The range is checked as the flag is read, before the gait and the body (which builds without MuJoCo lack).
  EXPECT_EQ(usage_error({"walk", "--seconds", "1e9", "--gait", "tripod"}),
            "ganglion-hexapod: --seconds: expected a number in (0, 86400], got '1e9' "
                "(see ganglion-hexapod walk --help)\n");
  EXPECT_EQ(usage_error({"walk", "--seconds", "0", "--gait", "tripod"}),
            "ganglion-hexapod: --seconds: expected a number in (0, 86400], got '0' "
                "(see ganglion-hexapod walk --help)\n");
}

TEST(HexapodFlagBounds, FlagsThatWouldBeIgnoredAreUsageErrors) {
  EXPECT_EQ(usage_error({"learn", "--resume", "runs/r", "--seed", "5"}),
            "ganglion-hexapod: --seed does not apply to --resume: the run folder's config.json holds the run's "
            "configuration (see ganglion-hexapod learn --help)\n");
  EXPECT_EQ(usage_error({"learn", "--resume", "runs/r", "--body", "quasistatic"}),
            "ganglion-hexapod: --body does not apply to --resume: the run folder's config.json holds the run's "
            "configuration (see ganglion-hexapod learn --help)\n");
  EXPECT_EQ(usage_error({"learn", "--body", "paper", "--fake-bus"}),
            "ganglion-hexapod: --fake-bus applies to --body robot only (see ganglion-hexapod learn --help)\n");
  EXPECT_EQ(usage_error({"walk", "--body", "quasistatic", "--weights", "w.csv", "--config", "robot.yaml"}),
            "ganglion-hexapod: --config applies to --body robot only (see ganglion-hexapod walk --help)\n");
#if GANGLION_HAVE_ROBOT
  EXPECT_EQ(usage_error({"learn", "--body", "robot", "--fake-fault", "mpu6050:nack@3"}),
            "ganglion-hexapod: --fake-fault needs --fake-bus (it injects faults into the in-process bus) "
                "(see ganglion-hexapod learn --help)\n");
  // The PCA9685 is only written: a read fault on it would be accepted and never act.
  for (const std::string kind : {"short-read", "stuck"}) {
    EXPECT_EQ(usage_error({"learn", "--body", "robot", "--fake-bus", "--fake-fault", "pca9685:" + kind + "@2"}),
              "ganglion-hexapod: --fake-fault: field 'spec': 'pca9685:" + kind +
                  "@2': the PCA9685 is only written, so a read fault never acts on it; use nack or timeout (expected "
                  "pca9685|mpu6050:nack|timeout|short-read|stuck@TICK) (see ganglion-hexapod learn --help)\n");
  }
#endif
}

TEST(HexapodFlagBounds, CountsTicksAndSeedsAreBoundedAndNeverNarrowed) {
  EXPECT_EQ(usage_error({"learn", "--refractory", "4294967297"}),
            "ganglion-hexapod: --refractory: expected an integer in [0, 2147483647], got '4294967297' "
                "(see ganglion-hexapod learn --help)\n");
  EXPECT_EQ(usage_error({"sweep", "--seeds", "1000000000000"}),
            "ganglion-hexapod: --seeds: expected an integer in [1, 100000], got '1000000000000' "
                "(see ganglion-hexapod sweep --help)\n");
  EXPECT_EQ(usage_error({"learn", "--ticks", "1000000000000000"}),
            "ganglion-hexapod: --ticks: expected an integer in [1, 1099511627776], got '1000000000000000' "
                "(see ganglion-hexapod learn --help)\n");
  EXPECT_EQ(usage_error({"sweep", "--first-seed", "9223372036854775808"}),
            "ganglion-hexapod: --first-seed: expected an integer in [0, 9223372036854775807], got "
            "'9223372036854775808' (see ganglion-hexapod sweep --help)\n");
  EXPECT_EQ(usage_error({"sweep", "--first-seed", "9223372036854775807", "--seeds", "2"}),
            "ganglion-hexapod: --first-seed: 9223372036854775807 + 2 seeds passes the largest seed "
            "9223372036854775807 (see ganglion-hexapod sweep --help)\n");
  EXPECT_EQ(usage_error({"sweep", "--threads", "100000"}),
            "ganglion-hexapod: --threads: expected an integer in [0, 256], got '100000' "
                "(see ganglion-hexapod sweep --help)\n");
}

}  // namespace
}  // namespace ganglion::apps::hexapod
