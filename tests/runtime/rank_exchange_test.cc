// The Simulator across ranks (runtime/rank_exchange.h), with the ranks as threads of this process: every
// rank builds the same network, simulates its block of cores, and must give what one process gives.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "local_ranks_support.h"
#include "kernels/stdp.h"
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/simulator.h"
#include "runtime/workload_metrics.h"

namespace ganglion {
namespace {

using testing::LocalJob;
using testing::make_static_network;

struct Outcome {
  std::vector<std::pair<Tick, NeuronId>> spikes;  // as the output hooks saw them
  std::vector<std::pair<Tick, NeuronId>> monitored;  // the spike monitor of group lif
  runtime::Counts counts;
  std::vector<runtime::Counts> core_counts;
  std::uint64_t lif_spikes = 0;
  std::uint64_t lif_updates = 0;
  std::vector<double> probed;         // lif's v at neurons on several cores, every tick
  std::vector<std::int32_t> refractory;  // lif's refractory counters at the same neurons
  Tick ticks_run = 0;
  Tick next_tick = 0;
  bool operator==(const Outcome&) const = default;
};

// Runs 120 + 80 ticks (two runs: the gathered ledgers add up over runs); with `stop_at`, rank `stopper`'s
// hook asks to stop at that tick of the first run.
Outcome simulate(runtime::RankExchange* ranks, unsigned threads, Tick stop_at = -1, int stopper = -1) {
  runtime::Network network = make_static_network();
  runtime::Simulator sim(network, {.threads = threads, .ranks = ranks});
  Outcome out;
  sim.add_output_hook([&](runtime::IoPhase& io) {
    for (NeuronId n : io.spikes()) out.spikes.emplace_back(io.tick(), n);
    if (io.tick() == stop_at && ranks != nullptr && ranks->rank() == stopper) io.request_stop();
  });
  runtime::SpikeMonitor& monitor = sim.add_spike_monitor(1);
  const std::vector<std::uint32_t> probed = {0, 7, 45, 120, 161, 230, 299};
  runtime::StateProbe& v = sim.add_state_probe(1, "v", probed);
  runtime::StateProbe& refractory = sim.add_state_probe(1, "refractory", probed);
  out.ticks_run = sim.run(120).ticks_run;
  if (stop_at < 0) out.ticks_run += sim.run(80).ticks_run;
  out.next_tick = sim.tick();
  for (const auto& [tick, neuron] : monitor.spikes()) out.monitored.emplace_back(tick, neuron);
  out.counts = sim.counts();
  for (runtime::CoreId c = 0; c < network.cores().size(); ++c) out.core_counts.push_back(sim.core_counts(c));
  out.probed = v.values();
  for (double r : refractory.values()) out.refractory.push_back(static_cast<std::int32_t>(r));
  out.lif_spikes = sim.group_activity(1).spikes;
  out.lif_updates = sim.group_activity(1).updates_active + sim.group_activity(1).updates_inactive;
  return out;
}

std::vector<Outcome> simulate_on_ranks(int ranks, unsigned threads, Tick stop_at = -1, int stopper = -1) {
  LocalJob job(ranks);
  std::vector<Outcome> outcomes(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads_of_ranks;
  for (int r = 0; r < ranks; ++r) {
    threads_of_ranks.emplace_back([&, r] { outcomes[static_cast<std::size_t>(r)] = simulate(&job.rank(r), threads, stop_at, stopper); });
  }
  for (auto& t : threads_of_ranks) t.join();
  return outcomes;
}

TEST(Ranks, EveryRankSeesTheSpikesLedgerActivityAndProbedStateOfOneProcessAtAnyRanksAndThreads) {
  const Outcome one = simulate(nullptr, 1);
  ASSERT_GT(one.spikes.size(), 1000u);
  ASSERT_EQ(one.probed.size(), 7u * 200u);
  // The probed neurons move: their potentials take many values and some are refractory at times.
  EXPECT_GT(std::set<double>(one.probed.begin(), one.probed.end()).size(), 100u);
  EXPECT_GT(std::count_if(one.refractory.begin(), one.refractory.end(), [](std::int32_t r) { return r > 0; }), 0);
  ASSERT_EQ(one.core_counts.size(), 9u);
  EXPECT_GT(one.counts.routed_messages, 0u);
  EXPECT_EQ(one.ticks_run, 200);
  EXPECT_EQ(one.lif_updates, 300u * 200u);
  for (const auto& [ranks, threads] : {std::pair{2, 1u}, {2, 2u}, {3, 1u}, {4, 2u}, {9, 1u}, {10, 1u}}) {
    const std::vector<Outcome> outcomes = simulate_on_ranks(ranks, threads);
    for (int r = 0; r < ranks; ++r) {
      EXPECT_EQ(outcomes[static_cast<std::size_t>(r)], one) << "rank " << r << " of " << ranks << " x " << threads << " threads";
    }
  }
}

TEST(Ranks, AStopAskedOnOneRankEndsEveryRankAfterTheNextTick) {
  for (int stopper = 0; stopper < 3; ++stopper) {
    const std::vector<Outcome> outcomes = simulate_on_ranks(3, 1, 50, stopper);
    for (const Outcome& outcome : outcomes) {
      EXPECT_EQ(outcome.ticks_run, 52) << "stopped by rank " << stopper;  // ticks 0..50, and 51 to tell the others
      EXPECT_EQ(outcome.next_tick, 52);
      EXPECT_EQ(outcome.spikes, outcomes[0].spikes);
    }
  }
}

// Drive -> lif under pair STDP and lif -> lif under reward-modulated STDP, over 9 cores, with a reward
// that a hook sets each tick from the whole network's spikes.
runtime::Network make_plastic_network() {
  runtime::NetworkConfig config;
  config.seed = 23;
  config.max_delay = 5;
  config.limits = {40, 0, 0};
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", 50, {0.2, 0});
  b.add_group<kernels::PaperLif>("lif", 300, {1.2, 1.0, 0.0, 1});
  const auto drive = b.connect({"drive->lif", 0, 1, runtime::Connectivity::fixed_probability(0.1, 3),
                                runtime::WeightInit::uniform(0.1f, 0.6f), 2, 0});
  const auto recurrent = b.connect({"lif->lif", 1, 1, runtime::Connectivity::fixed_probability(0.05, 4, false),
                                    runtime::WeightInit::uniform(0.0f, 0.3f), 3, 0});
  b.set_learning_rule<kernels::PairStdp>(drive, {0.02, 0.025, 15.0, 20.0, 0.0f, 1.0f});
  const runtime::ModulatorId reward = b.add_modulator("reward");
  kernels::RewardStdpParams r_stdp;
  r_stdp.stdp = {0.03, 0.03, 10.0, 10.0, 0.0f, 1.0f};
  r_stdp.tau_eligibility = 40.0;
  r_stdp.reward = reward;
  b.set_learning_rule<kernels::RewardStdp>(recurrent, r_stdp);
  return std::move(b).build();
}

struct PlasticOutcome {
  std::vector<std::pair<Tick, NeuronId>> spikes;
  std::vector<std::vector<float>> final_weights;  // per projection, by synapse id, after finish()
  std::vector<std::vector<float>> snapshots;      // the weight monitors' values, per projection
  runtime::Counts counts;
  std::vector<runtime::Counts> core_counts;
  runtime::NumericalWarnings warnings;
  std::vector<std::uint64_t> effective_operations;  // SynapticOperationObserver's, per projection
  bool operator==(const PlasticOutcome&) const = default;
};

PlasticOutcome simulate_plastic(runtime::RankExchange* ranks, unsigned threads) {
  runtime::Network network = make_plastic_network();
  runtime::Simulator sim(network, {.threads = threads, .ranks = ranks});
  PlasticOutcome out;
  sim.add_output_hook([&](runtime::IoPhase& io) {
    for (NeuronId n : io.spikes()) out.spikes.emplace_back(io.tick(), n);
  });
  sim.add_input_hook([](runtime::IoPhase& io) {
    io.set_modulator(0, static_cast<double>(io.spikes().size() % 3) - 1.0);
  });
  runtime::SynapticOperationObserver observer(sim);
  runtime::WeightMonitor& drive = sim.add_weight_monitor(0, 25);
  runtime::WeightMonitor& recurrent = sim.add_weight_monitor(1, 40);
  sim.run(150);
  sim.run(100);
  sim.finish();
  observer.combine_ranks();
  out.effective_operations = observer.plastic_effective_operations();
  for (ProjectionId p = 0; p < network.projections().size(); ++p) out.final_weights.push_back(network.weights(p));
  out.snapshots = {drive.values(), recurrent.values()};
  out.counts = sim.counts();
  for (runtime::CoreId c = 0; c < network.cores().size(); ++c) out.core_counts.push_back(sim.core_counts(c));
  out.warnings = sim.numerical_warnings();
  return out;
}

TEST(Ranks, LearningGivesTheSpikesWeightsSnapshotsAndLedgerOfOneProcessOnEveryRank) {
  const PlasticOutcome one = simulate_plastic(nullptr, 1);
  ASSERT_GT(one.spikes.size(), 1000u);
  EXPECT_GT(one.counts.learning_updates, 0u);
  EXPECT_GT(one.effective_operations[0], 0u);
  EXPECT_GT(one.effective_operations[1], 0u);
  // Both rules moved weights away from their initial values.
  runtime::Network initial = make_plastic_network();
  for (ProjectionId p = 0; p < 2; ++p) {
    EXPECT_NE(one.final_weights[p], initial.weights(p)) << "projection " << p;
  }
  EXPECT_EQ(one.snapshots[0].size(), 10 * initial.weights(0).size());  // ticks 0, 25, ..., 225
  EXPECT_EQ(one.snapshots[1].size(), 7 * initial.weights(1).size());   // ticks 0, 40, ..., 240
  for (const auto& [ranks, threads] : {std::pair{2, 1u}, {2, 2u}, {3, 1u}, {4, 2u}, {10, 1u}}) {
    LocalJob job(ranks);
    std::vector<PlasticOutcome> outcomes(static_cast<std::size_t>(ranks));
    std::vector<std::thread> threads_of_ranks;
    for (int r = 0; r < ranks; ++r) {
      threads_of_ranks.emplace_back(
          [&, r] { outcomes[static_cast<std::size_t>(r)] = simulate_plastic(&job.rank(r), threads); });
    }
    for (auto& t : threads_of_ranks) t.join();
    for (int r = 0; r < ranks; ++r) {
      const PlasticOutcome& got = outcomes[static_cast<std::size_t>(r)];
      const std::string where = "rank " + std::to_string(r) + " of " + std::to_string(ranks) + " x " +
                                std::to_string(threads) + " threads";
      EXPECT_EQ(got.spikes, one.spikes) << where;
      EXPECT_EQ(got.final_weights, one.final_weights) << where;
      EXPECT_EQ(got.snapshots, one.snapshots) << where;
      EXPECT_EQ(got.counts, one.counts) << where;
      EXPECT_EQ(got.core_counts, one.core_counts) << where;
      EXPECT_EQ(got.warnings, one.warnings) << where;
      EXPECT_EQ(got.effective_operations, one.effective_operations) << where;
    }
  }
}

TEST(Ranks, RefusesIngressSourcesAcrossRanks) {
  LocalJob job(2);
  runtime::Network network = make_static_network();
  runtime::Simulator sim(network, {.threads = 1, .ranks = &job.rank(1)});
  EXPECT_EQ(sim.first_local_core(), 4u);  // 9 cores: rank 0 runs [0, 4), rank 1 [4, 9)
  EXPECT_EQ(sim.end_local_core(), 9u);
  sim.ingress().add_source("sensor");
  try {
    sim.run(10);
    FAIL() << "an ingress source was accepted across ranks";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "simulator: field 'ingress': 1 event source(s) feed this rank alone; event input is not distributed "
                 "across MPI ranks yet");
  }
}

// ---- checkpoints across ranks ---------------------------------------------------------------------

namespace fs = std::filesystem;

const runtime::RunIdentity kIdentity{23, 0xfeed, "ranks-resume"};
constexpr Tick kSaveTick = 150;
constexpr Tick kResumeTicks = 100;
const std::vector<std::uint32_t> kProbed = {0, 37, 99, 150, 201, 299};  // lif neurons on several cores

// What a run of the plastic network shows from the checkpoint tick on.
struct ResumedOutcome {
  std::vector<std::pair<Tick, NeuronId>> spikes;
  std::vector<std::vector<float>> final_weights;
  std::vector<float> snapshots;  // projection 1's weights every 25 ticks
  std::vector<double> probed;    // lif's v at kProbed, every tick
  runtime::Counts counts;
  std::vector<runtime::Counts> core_counts;
  std::vector<std::byte> user;
  bool operator==(const ResumedOutcome&) const = default;
};

// Runs `job` as rank r of `ranks` threads (or in this process alone when ranks is 1); returns each rank's result.
template <class Result>
std::vector<Result> on_ranks(int ranks, const std::function<Result(runtime::RankExchange*)>& job) {
  if (ranks == 1) return {job(nullptr)};
  LocalJob local(ranks);
  std::vector<Result> results(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] { results[static_cast<std::size_t>(r)] = job(&local.rank(r)); });
  }
  for (auto& t : threads) t.join();
  return results;
}

// The plastic network's hooks: every spike from `from` on is recorded, and the reward follows the spikes.
void add_plastic_hooks(runtime::Simulator& sim, ResumedOutcome& out, Tick from) {
  sim.add_output_hook([&out, from](runtime::IoPhase& io) {
    if (io.tick() < from) return;
    for (NeuronId n : io.spikes()) out.spikes.emplace_back(io.tick(), n);
  });
  sim.add_input_hook([](runtime::IoPhase& io) {
    io.set_modulator(0, static_cast<double>(io.spikes().size() % 3) - 1.0);
  });
}

void finish_outcome(runtime::Simulator& sim, ResumedOutcome& out, const runtime::WeightMonitor& monitor,
                    const runtime::StateProbe& probe, Tick from) {
  sim.finish();
  const runtime::Network& network = sim.network();
  for (ProjectionId p = 0; p < network.projections().size(); ++p) out.final_weights.push_back(network.weights(p));
  for (std::size_t k = 0; k < monitor.ticks().size(); ++k) {
    if (monitor.ticks()[k] < from) continue;
    const auto first = monitor.values().begin() + static_cast<std::ptrdiff_t>(k * monitor.synapses());
    out.snapshots.insert(out.snapshots.end(), first, first + static_cast<std::ptrdiff_t>(monitor.synapses()));
  }
  for (std::size_t k = 0; k < probe.ticks().size(); ++k) {
    if (probe.ticks()[k] < from) continue;
    const auto first = probe.values().begin() + static_cast<std::ptrdiff_t>(k * kProbed.size());
    out.probed.insert(out.probed.end(), first, first + static_cast<std::ptrdiff_t>(kProbed.size()));
  }
  out.counts = sim.counts();
  for (runtime::CoreId c = 0; c < network.cores().size(); ++c) out.core_counts.push_back(sim.core_counts(c));
}

// One process, no checkpoint: kSaveTick + kResumeTicks ticks, seen from kSaveTick on.
ResumedOutcome uninterrupted() {
  runtime::Network network = make_plastic_network();
  runtime::Simulator sim(network);
  ResumedOutcome out;
  add_plastic_hooks(sim, out, kSaveTick);
  runtime::WeightMonitor& monitor = sim.add_weight_monitor(1, 25);
  runtime::StateProbe& probe = sim.add_state_probe(1, "v", kProbed);
  sim.run(kSaveTick);
  sim.run(kResumeTicks);
  finish_outcome(sim, out, monitor, probe, kSaveTick);
  return out;
}

// The user section rank r saves: rank 0's is the one a resume returns.
std::vector<std::byte> user_of(runtime::RankExchange* ranks) {
  const int r = ranks == nullptr ? 0 : ranks->rank();
  return std::vector<std::byte>(static_cast<std::size_t>(r) + 3, static_cast<std::byte>(0x40 + r));
}

// Runs kSaveTick ticks and saves at `path` (a collective across ranks). Returns the spikes at the last tick.
std::size_t run_and_save(runtime::RankExchange* ranks, const fs::path& path, Tick ticks = kSaveTick) {
  runtime::Network network = make_plastic_network();
  runtime::Simulator sim(network, {.threads = 1, .ranks = ranks});
  ResumedOutcome ignored;
  add_plastic_hooks(sim, ignored, 0);
  sim.run(ticks);
  sim.save_checkpoint(path, user_of(ranks), kIdentity);
  return sim.last_spikes().size();
}

ResumedOutcome resume(runtime::RankExchange* ranks, const fs::path& path, unsigned threads = 1) {
  runtime::Network network = make_plastic_network();
  runtime::Simulator sim(network, {.threads = threads, .ranks = ranks});
  ResumedOutcome out;
  add_plastic_hooks(sim, out, kSaveTick);
  runtime::WeightMonitor& monitor = sim.add_weight_monitor(1, 25);
  runtime::StateProbe& probe = sim.add_state_probe(1, "v", kProbed);
  out.user = sim.load_checkpoint(path, {kIdentity, runtime::kMaxCheckpointTick});
  EXPECT_EQ(sim.tick(), kSaveTick);
  sim.run(kResumeTicks);
  finish_outcome(sim, out, monitor, probe, kSaveTick);
  return out;
}

class RankCheckpoints : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("ganglion_rank_ckpt_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::set<std::string> files(const fs::path& folder) const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
    return names;
  }
  fs::path dir_;
};

TEST_F(RankCheckpoints, ASaveOnRanksResumesBitIdenticallyAtTheSameRanksInOneProcessAndAtOtherRanks) {
  ResumedOutcome one = uninterrupted();
  ASSERT_GT(one.spikes.size(), 500u);
  EXPECT_GT(one.counts.learning_updates, 0u);
  EXPECT_EQ(one.snapshots.size(), 4 * make_plastic_network().weights(1).size());  // ticks 150, 175, 200, 225
  EXPECT_EQ(one.probed.size(), kProbed.size() * kResumeTicks);
  one.user = user_of(nullptr);
  for (int saved : {2, 3}) {
    const fs::path folder = dir_ / ("saved_on_" + std::to_string(saved));
    fs::create_directories(folder);
    const fs::path path = folder / "state.ckpt";
    const std::vector<std::size_t> last_spikes =
        on_ranks<std::size_t>(saved, [&](runtime::RankExchange* ranks) { return run_and_save(ranks, path); });
    // Spikes of the last tick before the save are rows in flight (delays 2 and 3) and the pending learn step.
    ASSERT_GT(last_spikes[0], 0u);
    std::set<std::string> expected = {"state.ckpt"};
    for (int r = 0; r < saved; ++r) expected.insert("state.ckpt.g1.t150.part" + std::to_string(r));
    EXPECT_EQ(files(folder), expected);
    for (const auto& [resumed, threads] : {std::pair{saved, 1u}, {1, 1u}, {1, 2u}, {5 - saved, 1u}, {4, 2u}}) {
      const std::vector<ResumedOutcome> outcomes = on_ranks<ResumedOutcome>(
          resumed, [&](runtime::RankExchange* ranks) { return resume(ranks, path, threads); });
      for (std::size_t r = 0; r < outcomes.size(); ++r) {
        EXPECT_EQ(outcomes[r], one) << "saved on " << saved << " ranks, resumed on rank " << r << " of " << resumed
                                    << " x " << threads << " threads";
      }
    }
  }
}

TEST_F(RankCheckpoints, AOneProcessCheckpointResumesBitIdenticallyOnRanks) {
  ResumedOutcome one = uninterrupted();
  one.user = user_of(nullptr);
  const fs::path path = dir_ / "one.ckpt";
  run_and_save(nullptr, path);
  for (int resumed : {2, 3}) {
    const std::vector<ResumedOutcome> outcomes =
        on_ranks<ResumedOutcome>(resumed, [&](runtime::RankExchange* ranks) { return resume(ranks, path); });
    for (std::size_t r = 0; r < outcomes.size(); ++r) {
      EXPECT_EQ(outcomes[r], one) << "rank " << r << " of " << resumed;
    }
  }
}

TEST_F(RankCheckpoints, ASaveThatNeverCompletedLeavesTheLastCompleteCheckpointAndTheNextSaveRemovesItsParts) {
  ResumedOutcome one = uninterrupted();
  one.user = user_of(nullptr);
  const fs::path path = dir_ / "state.ckpt";
  on_ranks<std::size_t>(2, [&](runtime::RankExchange* ranks) { return run_and_save(ranks, path); });
  // A later save that ended between its parts and its manifest: parts of generation 2 that no manifest names.
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::create_directories(elsewhere);
  on_ranks<std::size_t>(2, [&](runtime::RankExchange* ranks) { return run_and_save(ranks, elsewhere / "state.ckpt", 200); });
  for (int r = 0; r < 2; ++r) {
    fs::copy_file(elsewhere / ("state.ckpt.g1.t200.part" + std::to_string(r)),
                  dir_ / ("state.ckpt.g2.t200.part" + std::to_string(r)));
  }
  // Files that only look alike are not the checkpoint's.
  for (const char* name : {"other.ckpt.g1.t150.part0", "state.ckpt.g1.t150.part0.bak", "state.ckpt.notes"}) {
    runtime::write_file_atomically(dir_ / name, std::string_view("kept"));
  }
  for (int resumed : {2, 1}) {
    for (const ResumedOutcome& outcome :
         on_ranks<ResumedOutcome>(resumed, [&](runtime::RankExchange* ranks) { return resume(ranks, path); })) {
      EXPECT_EQ(outcome, one) << "resumed on " << resumed;
    }
  }
  // The next save takes a generation no file beside it carries, and then removes every part it does not name.
  on_ranks<std::size_t>(3, [&](runtime::RankExchange* ranks) { return run_and_save(ranks, path, 180); });
  EXPECT_EQ(files(dir_), (std::set<std::string>{"elsewhere", "other.ckpt.g1.t150.part0", "state.ckpt",
                                                "state.ckpt.g1.t150.part0.bak", "state.ckpt.notes",
                                                "state.ckpt.g3.t180.part0", "state.ckpt.g3.t180.part1",
                                                "state.ckpt.g3.t180.part2"}));
  runtime::Network network = make_plastic_network();
  runtime::Simulator sim(network);
  EXPECT_EQ(sim.load_checkpoint(path, {kIdentity, runtime::kMaxCheckpointTick}), user_of(nullptr));
  EXPECT_EQ(sim.tick(), 180);
}

TEST_F(RankCheckpoints, OneProcessSavesTheSameBytesWithOrWithoutAJobOfOne) {
  const fs::path alone = dir_ / "alone.ckpt";
  const fs::path job_of_one = dir_ / "job.ckpt";
  run_and_save(nullptr, alone);
  LocalJob job(1);
  run_and_save(&job.rank(0), job_of_one);
  EXPECT_EQ(runtime::read_bounded_bytes(alone, runtime::kCheckpointFileBound),
            runtime::read_bounded_bytes(job_of_one, runtime::kCheckpointFileBound));
  EXPECT_EQ(files(dir_), (std::set<std::string>{"alone.ckpt", "job.ckpt"}));
}

}  // namespace
}  // namespace ganglion
