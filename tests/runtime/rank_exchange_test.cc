// The Simulator across ranks (runtime/rank_exchange.h), with the ranks as threads of this process: every
// rank builds the same network, simulates its block of cores, and must give what one process gives.
#include <gtest/gtest.h>

#include <barrier>
#include <cstring>
#include <thread>
#include <vector>

#include "runtime/simulator.h"
#include "test_networks_support.h"

namespace ganglion {
namespace {

// A job of `ranks` ranks inside one process; the collectives meet at a barrier, each rank copying what the
// others published for it.
class LocalJob {
 public:
  explicit LocalJob(int ranks) : barrier_(ranks), published_(static_cast<std::size_t>(ranks)) {
    for (int r = 0; r < ranks; ++r) ranks_.emplace_back(*this, r);
  }
  runtime::RankExchange& rank(int r) { return ranks_[static_cast<std::size_t>(r)]; }
  int size() const { return static_cast<int>(ranks_.size()); }

 private:
  struct Published {
    const std::byte* send = nullptr;
    std::span<const int> counts, offsets;
    std::span<const std::uint64_t> values;
  };
  class Rank final : public runtime::RankExchange {
   public:
    Rank(LocalJob& job, int rank) : job_(job), rank_(rank) {}
    int rank() const override { return rank_; }
    int ranks() const override { return job_.size(); }
    void exchange(const std::byte* send, std::span<const int> send_counts, std::span<const int> send_offsets,
                  std::byte* receive, std::span<int> receive_counts, std::span<const int> receive_offsets) override {
      job_.published_[static_cast<std::size_t>(rank_)] = {send, send_counts, send_offsets, {}};
      job_.barrier_.arrive_and_wait();
      for (std::size_t q = 0; q < job_.published_.size(); ++q) {
        const Published& from = job_.published_[q];
        const auto me = static_cast<std::size_t>(rank_);
        receive_counts[q] = q == me ? 0 : from.counts[me];
        if (receive_counts[q] > 0) {
          std::memcpy(receive + receive_offsets[q], from.send + from.offsets[me], static_cast<std::size_t>(receive_counts[q]));
        }
      }
      job_.barrier_.arrive_and_wait();
    }
    void sum(std::span<std::uint64_t> values) override {
      job_.published_[static_cast<std::size_t>(rank_)].values = values;
      job_.barrier_.arrive_and_wait();
      std::vector<std::uint64_t> total(values.size(), 0);
      for (const Published& from : job_.published_) {
        for (std::size_t i = 0; i < total.size(); ++i) total[i] += from.values[i];
      }
      job_.barrier_.arrive_and_wait();
      std::copy(total.begin(), total.end(), values.begin());
    }

   private:
    LocalJob& job_;
    int rank_;
  };

  std::barrier<> barrier_;
  std::vector<Published> published_;
  std::vector<Rank> ranks_;
};

// Poisson-driven recurrent LIF network over 9 cores with delays 2 and 3, and no learning rule.
runtime::Network make_static_network() {
  runtime::NetworkConfig config;
  config.seed = 11;
  config.max_delay = 5;
  config.limits = {40, 0, 0};
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", 50, {0.2, 0});
  b.add_group<kernels::PaperLif>("lif", 300, {1.2, 1.0, 0.0, 1});
  b.connect({"drive->lif", 0, 1, runtime::Connectivity::fixed_probability(0.1, 3), runtime::WeightInit::uniform(0.1f, 0.6f), 2, 0});
  b.connect({"lif->lif", 1, 1, runtime::Connectivity::fixed_probability(0.05, 4, false),
             runtime::WeightInit::uniform(-0.4f, 0.5f), 3, 0});
  return std::move(b).build();
}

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
