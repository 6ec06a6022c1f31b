#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "runtime/atomic_file.h"
#include "kernels/stdp.h"
#include "runtime/simulator.h"
#include "test_networks_support.h"

namespace ganglion {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("ganglion_rec_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(RecordingTest, SpikeMonitorRecordsOnlyItsGroupAndWindowAsCsvAndNpy) {
  runtime::NetworkBuilder b;
  b.add_group<kernels::PeriodicSource>("fast", 2, {1, 0});
  b.add_group<kernels::PeriodicSource>("slow", 3, {3, 1});
  auto net = std::move(b).build();
  runtime::Simulator sim(net);
  auto& monitor = sim.add_spike_monitor(1, 2, 8);  // "slow", ticks [2, 8): fires at 4 and 7
  sim.run(10);
  const std::vector<runtime::SpikeRecord>& s = monitor.spikes();
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].tick, 4);
  EXPECT_EQ(s[0].neuron, 0u);
  EXPECT_EQ(s[5].tick, 7);
  EXPECT_EQ(s[5].neuron, 2u);

  monitor.write_csv(dir_ / "slow.csv");
  EXPECT_EQ(slurp(dir_ / "slow.csv"), "tick,neuron\n4,0\n4,1\n4,2\n7,0\n7,1\n7,2\n");
  const auto meta = nlohmann::json::parse(slurp(dir_ / "slow.csv.json"));
  EXPECT_EQ(meta["group"], "slow");
  EXPECT_EQ(meta["count"], 6);
  EXPECT_EQ(meta["window"], nlohmann::json::array({2, 8}));

  monitor.write_npy(dir_ / "slow.npy");
  const std::string npy = slurp(dir_ / "slow.npy");
  ASSERT_EQ(npy.substr(0, 6), "\x93NUMPY");
  const std::size_t header_len = static_cast<unsigned char>(npy[8]) | (static_cast<unsigned char>(npy[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_NE(npy.find("'descr': '<i8', 'fortran_order': False, 'shape': (6, 2)"), std::string::npos);
  EXPECT_EQ(npy.size(), 10 + header_len + 6 * 2 * 8);
  std::int64_t first_tick;
  std::memcpy(&first_tick, npy.data() + 10 + header_len, 8);
  EXPECT_EQ(first_tick, 4);
}

TEST_F(RecordingTest, StateProbeSamplesEveryTickAndRejectsUnknownField) {
  runtime::NetworkBuilder b;
  b.add_group<kernels::PeriodicSource>("input", 1, {1, 0});
  b.add_group<kernels::PaperLif>("lif", 1, {2.0, 10.0, 0.0, 1});
  b.connect("in->lif", "input", "lif", runtime::Connectivity::all_to_all(), runtime::WeightInit::constant(1.0f));
  auto net = std::move(b).build();
  runtime::Simulator sim(net);
  auto& probe = sim.add_state_probe(1, "v", {0});
  sim.run(4);
  // v: 0, then v/2 + 1 each tick: 1, 1.5, 1.75
  EXPECT_EQ(probe.values(), (std::vector<double>{0.0, 1.0, 1.5, 1.75}));
  EXPECT_EQ(probe.ticks(), (std::vector<Tick>{0, 1, 2, 3}));
  probe.write_csv(dir_ / "v.csv");
  EXPECT_EQ(slurp(dir_ / "v.csv"), "tick,v[0]\n0,0\n1,1\n2,1.5\n3,1.75\n");
  try {
    sim.add_state_probe(1, "voltage", {0});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "state probe on group 'lif': field 'field': model 'paper_lif' has no state field 'voltage' (it has: "
                 "v, refractory)");
  }
}

// pre and post are relays with one STDP synapse between them: pre fires at tick 10, post at tick 12 (the
// synapse, at most 1, never makes post fire). The post spike of tick 12 potentiates in the learn step of
// tick 12, so the snapshot at tick 12 still has the initial weight and the one at 14 the new one.
TEST_F(RecordingTest, WeightMonitorSnapshotsEveryNTicksTheWeightsEachTickDeliveredWith) {
  auto pair = testing::make_relay_pair<kernels::PairStdp>({0.05, 0.06, 17.0, 23.0, 0.0f, 1.0f}, 0.5f);
  runtime::Network& net = pair.network;
  const ProjectionId p = pair.projection;
  runtime::Simulator sim(net);
  auto& monitor = sim.add_weight_monitor(p, 2);
  testing::drive_relay_pair(sim, pair, {10}, {12}, 16);
  sim.finish();
  const float potentiated = static_cast<float>(0.5 + 0.05 * std::exp(-2.0 / 17.0));
  EXPECT_EQ(net.weight(p, 0), potentiated);
  EXPECT_EQ(monitor.ticks(), (std::vector<Tick>{0, 2, 4, 6, 8, 10, 12, 14}));
  EXPECT_EQ(monitor.values(), (std::vector<float>{0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, potentiated}));

  monitor.write_csv(dir_ / "w.csv");
  char last[32];
  std::snprintf(last, sizeof last, "%.9g", static_cast<double>(potentiated));
  EXPECT_EQ(slurp(dir_ / "w.csv"),
            "tick,w[0]\n0,0.5\n2,0.5\n4,0.5\n6,0.5\n8,0.5\n10,0.5\n12,0.5\n14," + std::string(last) + "\n");
  const auto meta = nlohmann::json::parse(slurp(dir_ / "w.csv.json"));
  EXPECT_EQ(meta["kind"], "weights");
  EXPECT_EQ(meta["projection"], "pre->post");
  EXPECT_EQ(meta["pre_group"], "pre");
  EXPECT_EQ(meta["post_group"], "post");
  EXPECT_EQ(meta["rule"], "pair_stdp");
  EXPECT_EQ(meta["every"], 2);
  EXPECT_EQ(meta["snapshots"], 8);
  EXPECT_EQ(meta["pre"], nlohmann::json::array({0}));
  EXPECT_EQ(meta["post"], nlohmann::json::array({0}));

  monitor.write_npy(dir_ / "w.npy");
  const std::string npy = slurp(dir_ / "w.npy");
  const std::size_t header_len = static_cast<unsigned char>(npy[8]) | (static_cast<unsigned char>(npy[9]) << 8);
  EXPECT_NE(npy.find("'descr': '<f4', 'fortran_order': False, 'shape': (8, 1)"), std::string::npos);
  ASSERT_EQ(npy.size(), 10 + header_len + 8 * 4);
  float stored_last;
  std::memcpy(&stored_last, npy.data() + 10 + header_len + 7 * 4, 4);
  EXPECT_EQ(stored_last, potentiated);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "w.npy.json"))["ticks"], nlohmann::json::array({0, 2, 4, 6, 8, 10, 12, 14}));
}

// The saved data, read back into a recorder of a second simulator of the same network, is the first's.
// Two periodic inputs onto two paper-LIF neurons, all to all.
runtime::Network input_pair_network() {
  runtime::NetworkBuilder b;
  b.add_group<kernels::PeriodicSource>("input", 2, {1, 0});
  b.add_group<kernels::PaperLif>("lif", 2, {2.0, 10.0, 0.0, 1});
  b.connect("in->lif", "input", "lif", runtime::Connectivity::all_to_all(), runtime::WeightInit::constant(1.0f));
  return std::move(b).build();
}

TEST_F(RecordingTest, SavedRecordersRestoreTheSameSpikesSamplesAndSnapshots) {
  auto net = input_pair_network();
  runtime::Simulator sim(net);
  auto& spikes = sim.add_spike_monitor(0, 1, 5);
  auto& probe = sim.add_state_probe(1, "v", {1});
  auto& weights = sim.add_weight_monitor(0, 3);
  sim.run(7);
  runtime::CheckpointWriter out;
  spikes.save(out);
  probe.save(out);
  weights.save(out);
  const std::vector<std::byte> image = out.finish();

  auto copy = input_pair_network();
  runtime::Simulator other(copy);
  auto& spikes2 = other.add_spike_monitor(0, 1, 5);
  auto& probe2 = other.add_state_probe(1, "v", {1});
  auto& weights2 = other.add_weight_monitor(0, 3);
  runtime::CheckpointReader in(image, "saved");
  spikes2.restore(in, 7, "spikes");
  probe2.restore(in, 7, "state");
  weights2.restore(in, 7, "weights");
  in.finish();
  ASSERT_EQ(spikes2.spikes().size(), 8u);  // both inputs at ticks 1..4
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(spikes2.spikes()[k].tick, spikes.spikes()[k].tick);
    EXPECT_EQ(spikes2.spikes()[k].neuron, spikes.spikes()[k].neuron);
  }
  EXPECT_EQ(probe2.ticks(), probe.ticks());
  EXPECT_EQ(probe2.values(), probe.values());
  EXPECT_EQ(weights2.ticks(), (std::vector<Tick>{0, 3, 6}));
  EXPECT_EQ(weights2.values(), weights.values());
}

// A restore checks what it reads against the recorder and the checkpoint's tick, naming the field.
TEST_F(RecordingTest, RestoreRefusesTicksPastTheCheckpointAndCountsThatDoNotFit) {
  auto net = input_pair_network();
  runtime::Simulator sim(net);
  auto& spikes = sim.add_spike_monitor(0);
  auto& probe = sim.add_state_probe(1, "v", {0, 1});
  auto& weights = sim.add_weight_monitor(0, 3);
  const auto refusal = [](const std::function<void(runtime::CheckpointWriter&)>& write,
                          const std::function<void(runtime::CheckpointReader&)>& read) -> std::string {
    runtime::CheckpointWriter out;
    write(out);
    runtime::CheckpointReader in(out.finish(), "forged");
    try {
      read(in);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(refusal([](auto& out) { out.u64(1); out.i64(5); out.u64(0); },
                    [&](auto& in) { spikes.restore(in, 5, "spikes"); }),
            "checkpoint forged: field 'spikes.spikes': spike 0 (tick 5, neuron 0) is out of order or outside the "
            "group of 2 and the ticks [0, 5)");
  EXPECT_EQ(refusal([](auto& out) { out.u64(1); out.i64(2); out.u64(2); },
                    [&](auto& in) { spikes.restore(in, 5, "spikes"); }),
            "checkpoint forged: field 'spikes.spikes': spike 0 (tick 2, neuron 2) is out of order or outside the "
            "group of 2 and the ticks [0, 5)");
  EXPECT_EQ(refusal([](auto& out) { out.u64(11); },
                    [&](auto& in) { spikes.restore(in, 5, "spikes"); }),
            "checkpoint forged: field 'spikes.spikes': 11 spikes, more than 2 neurons can fire in the 5 ticks recorded");
  EXPECT_EQ(refusal([](auto& out) { out.vector(std::vector<Tick>{0, 1}); out.vector(std::vector<double>{0, 0, 0}); },
                    [&](auto& in) { probe.restore(in, 5, "state"); }),
            "checkpoint forged: field 'state.values': 3 values, 4 expected (2 samples of 2 neurons)");
  EXPECT_EQ(refusal([](auto& out) { out.vector(std::vector<Tick>{1, 1}); out.vector(std::vector<double>{}); },
                    [&](auto& in) { probe.restore(in, 5, "state"); }),
            "checkpoint forged: field 'state.ticks': sample 1 is at tick 1, not after the one before and before tick 5");
  EXPECT_EQ(refusal([](auto& out) { out.vector(std::vector<Tick>{0, 2}); out.vector(std::vector<float>{}); },
                    [&](auto& in) { weights.restore(in, 5, "weights"); }),
            "checkpoint forged: field 'weights.ticks': snapshot at tick 2, not a multiple of every 3");
  EXPECT_EQ(refusal([](auto& out) { out.vector(std::vector<Tick>{0, 3}); out.vector(std::vector<float>{0.5f}); },
                    [&](auto& in) { weights.restore(in, 5, "weights"); }),
            "checkpoint forged: field 'weights.values': 1 weights, 8 expected (2 snapshots of 4 synapses)");
}

TEST_F(RecordingTest, WeightMonitorRejectsAPeriodOfZeroTicks) {
  auto net = testing::make_recurrent_network(3);
  runtime::Simulator sim(net);
  try {
    sim.add_weight_monitor(0, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), ("weight recorder on projection '" + net.projections()[0].spec.name +
                            "': field 'every': must be at least 1 tick, got 0").c_str());
  }
}

TEST_F(RecordingTest, AtomicWriteReplacesWholeFileAndLeavesNoTemporary) {
  const auto path = dir_ / "w.bin";
  runtime::write_file_atomically(path, std::string_view("old contents"));
  runtime::write_file_atomically(path, std::string_view("new"));
  EXPECT_EQ(slurp(path), "new");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(runtime::write_file_atomically(dir_ / "missing" / "x", std::string_view("x")), std::runtime_error);
}

TEST_F(RecordingTest, CorruptCheckpointIsAClearError) {
  auto net = testing::make_recurrent_network(3);
  runtime::Simulator sim(net);
  sim.run(5);
  const auto path = dir_ / "c.ckpt";
  sim.save_checkpoint(path);
  std::string bytes = slurp(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  runtime::write_file_atomically(path, bytes);
  try {
    sim.load_checkpoint(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "checkpoint " + path.string() +
                                         ": field 'contents': checksum mismatch (file is corrupt or truncated)");
  }
  runtime::write_file_atomically(path, bytes.substr(0, 5));
  EXPECT_THROW(sim.load_checkpoint(path), ConfigError);
}

}  // namespace
}  // namespace ganglion
