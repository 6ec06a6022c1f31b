// Checkpoints whose checksum is right but whose content is forged or foreign (runtime/simulator.h,
// load_checkpoint): each is a ConfigError naming the file and the field, never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "kernels/stdp.h"
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/checkpoint_format.h"
#include "runtime/simulator.h"

#include "checkpoint_forgery_support.h"
#include "test_networks_support.h"
#include "tests/fuzz/checkpoint_fuzz_network.h"

namespace ganglion {
namespace {

namespace fs = std::filesystem;
using runtime::CheckpointExpectation;
using runtime::RunIdentity;
using runtime::Simulator;

// Byte offsets of the fixed fields at the head of a version-2 checkpoint.
constexpr std::size_t kRunIdOffset = 8 + 4 + 8 + 8 + 8;  // magic, version, structure hash, seed, digest

std::size_t tick_offset(const std::string& run_id) { return kRunIdOffset + 8 + run_id.size(); }

std::size_t first_core_with_synapses(const runtime::Network& net) {
  for (std::size_t c = 0; c < net.cores().size(); ++c) {
    if (net.cores()[c].weight.size() >= 4) return c;
  }
  ADD_FAILURE() << "no core with 4 synapses";
  return 0;
}

// The projection-local id of the synapse core `c` stores first, and its projection.
std::pair<ProjectionId, std::uint32_t> first_synapse_of_core(const runtime::Network& net, std::size_t c) {
  const ProjectionId p = net.cores()[c].projection_rows.front().projection;
  const auto slots = net.synapse_slots(p);
  for (std::uint32_t s = 0; s < slots.size(); ++s) {
    if (slots[s].core == c && slots[s].index == 0) return {p, s};
  }
  ADD_FAILURE() << "core " << c << " stores no synapse first";
  return {p, 0};
}

class CheckpointValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ganglion_ckpt_validation_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    path_ = dir_ / "state.ckpt";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::byte> image() const { return testing::read_checkpoint_image(path_); }
  template <class T>
  void forge(std::size_t offset, T value) const {
    testing::forge_checkpoint(path_, offset, value);
  }
  std::size_t find(std::span<const std::byte> needle) const { return testing::find_in_checkpoint(path_, needle); }
  // The recurrent test network, run for `ticks` and checkpointed; sim_ is left at that tick.
  Simulator& run_and_save(Tick ticks, const RunIdentity& identity = {}) {
    sim_ = std::make_unique<Simulator>(net_);
    sim_->run(ticks);
    sim_->save_checkpoint(path_, {}, identity);
    return *sim_;
  }
  std::string load_error(Simulator& sim, const CheckpointExpectation& expected = {}) const {
    try {
      sim.load_checkpoint(path_, expected);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(loaded)";
  }
  std::string prefix() const { return "checkpoint " + path_.string() + ": field "; }

  fs::path dir_;
  fs::path path_;
  runtime::Network net_ = testing::make_recurrent_network(3);
  std::unique_ptr<Simulator> sim_;
};

TEST_F(CheckpointValidation, NegativeTickIsRefusedNamingTheField) {
  Simulator& sim = run_and_save(20);
  forge<std::int64_t>(tick_offset(""), -5);
  EXPECT_EQ(load_error(sim), prefix() + "'tick': -5 is outside the run's ticks [0, 1099511627776]");
}

TEST_F(CheckpointValidation, HugeTickAndTickPastTheRunAreRefused) {
  Simulator& sim = run_and_save(20);
  EXPECT_EQ(load_error(sim, {.identity = {}, .max_tick = 10}), prefix() + "'tick': 20 is outside the run's ticks [0, 10]");
  forge<std::int64_t>(tick_offset(""), std::int64_t{1} << 62);
  EXPECT_EQ(load_error(sim), prefix() + "'tick': 4611686018427387904 is outside the run's ticks [0, 1099511627776]");
}

TEST_F(CheckpointValidation, TickThatDisagreesWithTheBarrierCountIsRefused) {
  Simulator& sim = run_and_save(20);
  forge<std::int64_t>(tick_offset(""), 19);
  EXPECT_EQ(load_error(sim), prefix() + "'barriers': 20, but the tick is 19");
}

TEST_F(CheckpointValidation, NanModulatorIsRefused) {
  Simulator& sim = run_and_save(20);
  // tick, learn_pending, barriers, then the modulator vector's length and its first value.
  forge(tick_offset("") + 8 + 1 + 8 + 8, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(load_error(sim), prefix() + "'modulators': modulator[0] = nan is not finite");
}

TEST_F(CheckpointValidation, NanWeightIsRefusedNamingCoreProjectionAndSynapse) {
  Simulator& sim = run_and_save(20);
  const runtime::Core& core = net_.cores()[first_core_with_synapses(net_)];
  const auto first = first_synapse_of_core(net_, first_core_with_synapses(net_));
  const std::size_t at = find(std::as_bytes(std::span(core.weight.data(), 4)));
  forge(at, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(load_error(sim), prefix() + "'weights': core " + std::to_string(first_core_with_synapses(net_)) +
                                 ": projection '" + net_.projections()[first.first].spec.name + "' synapse " +
                                 std::to_string(first.second) + ": weight nan is not finite");
}

runtime::Network make_stdp_network() {
  runtime::NetworkConfig config;
  config.seed = 5;
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", 20, {0.3, 0});
  b.add_group<kernels::PaperLif>("lif", 10, {1.2, 1.0, 0.0, 1});
  const auto p = b.connect({"drive->lif", 0, 1, runtime::Connectivity::all_to_all(),
                            runtime::WeightInit::uniform(0.2f, 0.8f), 1, 0});
  b.set_learning_rule<kernels::PairStdp>(p, {});
  return std::move(b).build();
}

TEST_F(CheckpointValidation, WeightOutsideTheRulesClipRangeIsRefused) {
  auto net = make_stdp_network();
  Simulator sim(net);
  sim.run(20);
  sim.save_checkpoint(path_);
  const std::size_t c = first_core_with_synapses(net);
  const runtime::Core& core = net.cores()[c];
  forge(find(std::as_bytes(std::span(core.weight.data(), 4))), 5.0f);
  EXPECT_EQ(load_error(sim), prefix() + "'weights': core " + std::to_string(c) + ": projection 'drive->lif' synapse " +
                                 std::to_string(first_synapse_of_core(net, c).second) +
                                 ": weight 5 is outside rule 'pair_stdp''s clip range [0, 1]");
}

TEST_F(CheckpointValidation, BuilderRefusesInitialWeightsOutsideTheRulesClipRange) {
  runtime::NetworkBuilder b(runtime::NetworkConfig{});
  b.add_group<kernels::PoissonSource>("drive", 2, {0.3, 0});
  b.add_group<kernels::PaperLif>("lif", 1, {1.2, 1.0, 0.0, 1});
  const auto p = b.connect({"drive->lif", 0, 1, runtime::Connectivity::all_to_all(), runtime::WeightInit::constant(1.5f), 1, 0});
  b.set_learning_rule<kernels::PairStdp>(p, {});
  try {
    std::move(b).build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "network build: projection 'drive->lif' synapse 0: weight 1.5 is outside rule "
                           "'pair_stdp''s clip range [0, 1]");
  }
}

TEST_F(CheckpointValidation, ForeignRunIsRefusedByTheFieldThatDiffers) {
  const RunIdentity mine{7, 0x1234, "run-a"};
  Simulator& sim = run_and_save(20, mine);
  EXPECT_EQ(load_error(sim, {.identity = {8, 0x1234, "run-a"}}),
            prefix() + "'seed': it belongs to another run: 7 stored, this run's is 8");
  EXPECT_EQ(load_error(sim, {.identity = {7, 0x99, "run-a"}}),
            prefix() + "'config_digest': it belongs to another run: 4660 stored, this run's is 153");
  EXPECT_EQ(load_error(sim, {.identity = {7, 0x1234, "run-b"}}),
            prefix() + "'run_id': it belongs to another run: 'run-a' stored, this run's is 'run-b'");
  EXPECT_EQ(load_error(sim, {.identity = mine}), "(loaded)");
}

// A message in flight names a row of its destination core, and the row must be one the sending core's routes feed:
// a forged row id that exists there but is fed from another core is refused, as is one that does not exist.
TEST_F(CheckpointValidation, AnInFlightRowThatTheSendingCoreDoesNotFeedIsRefused) {
  runtime::NetworkConfig config;
  config.limits = {40, 0, 0};
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::RelaySource>("a", 40, {});
  b.add_group<kernels::PaperLif>("b", 2, {1.1, 1.0, 0.0, 1});
  b.connect("a->b", "a", "b", runtime::Connectivity::all_to_all(), runtime::WeightInit::constant(0.5f));
  b.connect("b->b", "b", "b", runtime::Connectivity::one_to_one(), runtime::WeightInit::constant(0.5f));
  auto net = std::move(b).build();
  ASSERT_EQ(net.cores().size(), 2u);
  // Core 1's rows: a[i]->b are rows 0..39, fed from core 0; b[i]->b[i] are rows 40 and 41, fed from core 1.
  ASSERT_EQ(net.cores()[1].rows(), 42u);
  Simulator sim(net);
  sim.inject(37, 1.0f);  // a[37] spikes at tick 0; its message to core 1 is in flight after that tick
  sim.run(1);
  sim.save_checkpoint(path_);
  // Core 0's outbox to core 1: one message, row 37 (a u64 count, then the row ids).
  std::vector<std::byte> needle(12);
  const std::uint64_t one = 1;
  const std::uint32_t row = 37;
  std::memcpy(needle.data(), &one, sizeof one);
  std::memcpy(needle.data() + 8, &row, sizeof row);
  // The same bytes come first as core 0's spikes(t) ([37]); the outbox is saved after them.
  const std::vector<std::byte> bytes = image();
  const auto spiked = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(spiked, bytes.end());
  const auto in_flight = std::search(spiked + 1, bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(in_flight, bytes.end());
  const std::size_t at = static_cast<std::size_t>(in_flight - bytes.begin()) + 8;
  EXPECT_EQ(load_error(sim), "(loaded)");

  forge<std::uint32_t>(at, 40);
  EXPECT_EQ(load_error(sim), "checkpoint " + path_.string() + ": field 'contents': core 0 outbox to core 1: row 40 is not fed from core 0");
  forge<std::uint32_t>(at, 42);
  EXPECT_EQ(load_error(sim), "checkpoint " + path_.string() + ": field 'contents': core 0 outbox to core 1: no row 42");
}

TEST_F(CheckpointValidation, SameStateGivesTheSameCheckpointBytes) {
  std::vector<std::vector<std::byte>> images;
  for (unsigned threads : {1u, 2u}) {
    auto net = testing::make_recurrent_network(3);
    Simulator sim(net, {threads});
    sim.run(50);
    sim.save_checkpoint(path_, {}, {3, 42, "run"});
    images.push_back(image());
  }
  EXPECT_EQ(images[0], images[1]);
}

TEST_F(CheckpointValidation, RunAfterARefusedCheckpointAborts) {
  GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE);
  Simulator& sim = run_and_save(20);
  const std::vector<float>& weights = net_.cores()[first_core_with_synapses(net_)].weight;
  forge(find(std::as_bytes(std::span(weights.data(), 4))), std::numeric_limits<float>::infinity());
  EXPECT_THROW(sim.load_checkpoint(path_), ConfigError);
  EXPECT_DEATH(sim.run(1), "after a refused checkpoint");
}

TEST_F(CheckpointValidation, DirectoryAndFifoAsCheckpointAreRefusedWithoutBlocking) {
  Simulator sim(net_);
  path_ = dir_ / "folder";
  fs::create_directories(path_);
  EXPECT_EQ(load_error(sim), path_.string() + ": cannot read checkpoint: is a directory, not a regular file");
  path_ = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(path_.c_str(), 0600), 0);
  EXPECT_EQ(load_error(sim), path_.string() + ": cannot read checkpoint: is a FIFO, not a regular file");
}

TEST_F(CheckpointValidation, StaleTemporariesOfGoneProcessesAreRemovedAndLiveOnesKept) {
  // No process 4194305 exists: the kernel's pid_max is 4194304 at most.
  const fs::path gone = dir_ / "checkpoint.bin.tmp-4194305";
  const fs::path live = dir_ / ("summary.json.tmp-" + std::to_string(::getpid()));
  const fs::path other = dir_ / "notes.tmp-abc";
  for (const fs::path& file : {gone, live, other}) runtime::write_file_atomically(file, std::string_view("x"));
  EXPECT_EQ(runtime::remove_stale_temporaries(dir_), std::vector<fs::path>{gone});
  EXPECT_FALSE(fs::exists(gone));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(runtime::remove_stale_temporaries(dir_ / "missing").empty());
}

// The fuzz target's seeds (tests/fuzz/checkpoint_corpus) are the checkpoints of its network at ticks 0, 7
// and 40 without their checksum. When the format changes, this fails and writes the new seeds to the
// build folder, to be copied over the committed ones.
TEST(CheckpointFuzzSeeds, CommittedSeedsAreTheFuzzNetworksCheckpointsAndLoad) {
  const fs::path committed = fs::path(GANGLION_SOURCE_DIR) / "tests" / "fuzz" / "checkpoint_corpus";
  const fs::path fresh = fs::path(GANGLION_BINARY_DIR) / "checkpoint_corpus";
  fs::create_directories(fresh);
  for (const Tick tick : {0, 7, 40}) {
    auto net = fuzz::make_checkpoint_fuzz_network();
    Simulator sim(net);
    sim.run(tick);
    const fs::path name = "tick_" + std::to_string(tick) + ".ckpt";
    sim.save_checkpoint(fresh / name);
    std::vector<std::byte> image = runtime::read_bounded_bytes(fresh / name, runtime::kCheckpointFileBound);
    image.resize(image.size() - 8);
    runtime::write_file_atomically(fresh / name, image);
    if (!fs::exists(committed / name)) {
      ADD_FAILURE() << "copy " << (fresh / name) << " to " << committed;
      continue;
    }
    std::vector<std::byte> seed = runtime::read_bounded_bytes(committed / name, runtime::kCheckpointFileBound);
#if defined(__x86_64__)
    // The seeds hold x86-64's floating-point state. An aarch64 build rounds the STDP traces differently in
    // their last bits (fused multiply-adds, its libm), so there only the load below is checked.
    EXPECT_EQ(seed, image) << "the format changed: copy " << (fresh / name) << " to " << committed;
#endif
    // As the fuzz target takes it: the checksum appended, loaded into a fresh simulator, then run.
    seed = testing::with_checksum(std::move(seed));
    auto other = fuzz::make_checkpoint_fuzz_network();
    Simulator resumed(other);
    resumed.load_checkpoint_image(std::move(seed), name.string(), {{}, 1000});
    EXPECT_EQ(resumed.tick(), tick);
    resumed.run(2);
  }
}

}  // namespace
}  // namespace ganglion
