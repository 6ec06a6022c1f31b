// Ranks as threads of one process, for the runtime tests of the Simulator across ranks
// (runtime/rank_exchange.h): every rank builds the same network and runs its own Simulator on its thread.
#pragma once

#include <barrier>
#include <cstring>
#include <span>
#include <vector>

#include "runtime/rank_exchange.h"
#include "test_networks_support.h"

namespace ganglion::testing {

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
    const std::byte* broadcast = nullptr;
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
      total_.assign(values.size(), 0);  // allocates only when a sum is longer than any before
      for (const Published& from : job_.published_) {
        for (std::size_t i = 0; i < total_.size(); ++i) total_[i] += from.values[i];
      }
      job_.barrier_.arrive_and_wait();
      std::copy(total_.begin(), total_.end(), values.begin());
    }
    void broadcast(std::byte* data, std::size_t bytes, int root) override {
      if (rank_ == root) job_.published_[static_cast<std::size_t>(rank_)].broadcast = data;
      job_.barrier_.arrive_and_wait();
      if (rank_ != root && bytes > 0) std::memcpy(data, job_.published_[static_cast<std::size_t>(root)].broadcast, bytes);
      job_.barrier_.arrive_and_wait();
    }

   private:
    LocalJob& job_;
    int rank_;
    std::vector<std::uint64_t> total_;
  };

  std::barrier<> barrier_;
  std::vector<Published> published_;
  std::vector<Rank> ranks_;
};

// Poisson-driven recurrent LIF network over 9 cores with delays 2 and 3, and no learning rule.
inline runtime::Network make_static_network() {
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

}  // namespace ganglion::testing
