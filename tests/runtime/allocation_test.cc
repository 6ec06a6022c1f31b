// Proves the steady state allocates nothing: a counting global operator new, switched on only
// around the measured ticks.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include <barrier>
#include <thread>
#include <vector>

#include "local_ranks_support.h"
#include "runtime/simulator.h"
#include "test_networks_support.h"

// malloc/free back this operator new, so the sized and unsized deletes below do match it.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> counting{false};
std::atomic<std::uint64_t> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ganglion {
namespace {

TEST(Allocation, NoHeapAllocationPerTickOrPerEventInSteadyState) {
  auto net = testing::make_recurrent_network(5);
  runtime::Simulator sim(net, {1});
  const auto source = sim.ingress().add_source("sensor");
  std::uint64_t events_seen = 0;
  sim.add_output_hook([&](runtime::IoPhase& io) {
    // A device posting samples and a reward every tick.
    sim.ingress().post(source, runtime::EventKind::kSensorSample, io.tick(), {1, 2, 3, 4, 5, 6});
    sim.ingress().post(source, runtime::EventKind::kReward, io.tick(), {0.5});
  });
  sim.add_input_hook([&](runtime::IoPhase& io) {
    events_seen += io.events().size();
    io.set_modulator(0, io.spikes().size() > 20 ? -1.0 : 1.0);
    io.inject(60, 0.25f);
  });
  sim.run(200);  // warm-up
  counting = true;
  sim.run(500);
  counting = false;
  EXPECT_EQ(allocations.load(), 0u);
  EXPECT_EQ(events_seen, 2u * 700u);
  EXPECT_GT(sim.counts().synaptic_operations, 0u);
}

// Across ranks the exchange packs into buffers sized at construction, and a run's end sums the ledgers in a
// buffer reserved then too: two ranks (threads here) with two threads each allocate nothing over whole runs.
TEST(Allocation, NoHeapAllocationPerTickOrPerRunAcrossRanks) {
  testing::LocalJob job(2);
  std::barrier<> lined_up(2);
  std::vector<std::uint64_t> spikes(2, 0);
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r) {
    ranks.emplace_back([&, r] {
      runtime::Network net = testing::make_static_network();
      runtime::Simulator sim(net, {.threads = 2, .ranks = &job.rank(r)});
      sim.add_output_hook([&spikes, r](runtime::IoPhase& io) { spikes[static_cast<std::size_t>(r)] += io.spikes().size(); });
      sim.run(100);  // warm-up
      lined_up.arrive_and_wait();
      if (r == 0) counting = true;
      lined_up.arrive_and_wait();
      sim.run(200);
      sim.run(100);
      lined_up.arrive_and_wait();
      if (r == 0) counting = false;
    });
  }
  for (auto& rank : ranks) rank.join();
  EXPECT_EQ(allocations.load(), 0u);
  EXPECT_GT(spikes[0], 100u);
  EXPECT_EQ(spikes[0], spikes[1]);
}

}  // namespace
}  // namespace ganglion
