// The Simulator across ranks (runtime/rank_exchange.h), with the ranks as threads of this process: every
// rank builds the same network, simulates its block of cores, and must give what one process gives.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "local_ranks_support.h"
#include "runtime/simulator.h"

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
  out.ticks_run = sim.run(120).ticks_run;
  if (stop_at < 0) out.ticks_run += sim.run(80).ticks_run;
  out.next_tick = sim.tick();
  for (const auto& [tick, neuron] : monitor.spikes()) out.monitored.emplace_back(tick, neuron);
  out.counts = sim.counts();
  for (runtime::CoreId c = 0; c < network.cores().size(); ++c) out.core_counts.push_back(sim.core_counts(c));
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

TEST(Ranks, EveryRankSeesTheSpikesLedgerAndActivityOfOneProcessAtAnyRanksAndThreads) {
  const Outcome one = simulate(nullptr, 1);
  ASSERT_GT(one.spikes.size(), 1000u);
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

TEST(Ranks, RefusesLearningRulesAcrossRanks) {
  LocalJob job(2);
  runtime::Network network = testing::make_recurrent_network(5);
  try {
    runtime::Simulator sim(network, {.threads = 1, .ranks = &job.rank(0)});
    FAIL() << "a plastic network was accepted across ranks";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "projection 'lif->lif': field 'rule': learning is not distributed across MPI ranks yet; run this "
                 "network in one process");
  }
}

TEST(Ranks, RefusesStateProbesCheckpointsAndIngressSourcesAcrossRanks) {
  LocalJob job(2);
  runtime::Network network = make_static_network();
  runtime::Simulator sim(network, {.threads = 1, .ranks = &job.rank(1)});
  EXPECT_EQ(sim.first_local_core(), 4u);  // 9 cores: rank 0 runs [0, 4), rank 1 [4, 9)
  EXPECT_EQ(sim.end_local_core(), 9u);
  EXPECT_THROW(sim.add_state_probe(1, "v", {0}), ConfigError);
  EXPECT_THROW(sim.save_checkpoint(::testing::TempDir() + "ranks.ckpt"), ConfigError);
  EXPECT_THROW(sim.load_checkpoint_image({}, "ranks.ckpt"), ConfigError);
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

}  // namespace
}  // namespace ganglion
