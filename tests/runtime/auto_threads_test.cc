#include <thread>

#include <gtest/gtest.h>

#include "kernels/sources.h"
#include "runtime/network.h"
#include "runtime/simulator.h"
#include "test_networks_support.h"

namespace ganglion::runtime {
namespace {

Network sources(std::uint32_t neurons, std::uint32_t per_core) {
  NetworkConfig config;
  config.limits = {per_core, 0, 0};
  NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", neurons, {0.1, 0});
  return std::move(b).build();
}

TEST(AutoThreads, ASmallNetworkRunsOnOneThreadWhateverTheMachine) {
  const Network small = ganglion::testing::make_recurrent_network(3);
  EXPECT_EQ(auto_thread_count(small, 1), 1u);
  EXPECT_EQ(auto_thread_count(small, 64), 1u);
  EXPECT_EQ(auto_thread_count(small), 1u);
}

TEST(AutoThreads, OneThreadPerShareOfNeuronsBoundedByCoresAndCapacity) {
  const Network big = sources(250000, 25000);  // 10 cores
  EXPECT_EQ(auto_thread_count(big, 64), 5u);   // 250 000 / 50 000
  EXPECT_EQ(auto_thread_count(big, 3), 3u);
  EXPECT_EQ(auto_thread_count(big, 1), 1u);
  const Network one_core = sources(250000, 250000);
  EXPECT_EQ(auto_thread_count(one_core, 64), 1u);
}

TEST(AutoThreads, TheMeasuredCapacityIsBetweenOneAndTheHardwareThreads) {
  const unsigned capacity = parallel_capacity();
  EXPECT_GE(capacity, 1u);
  EXPECT_LE(capacity, std::max(1u, std::min(8u, std::thread::hardware_concurrency())));
  EXPECT_EQ(parallel_capacity(), capacity);  // measured once
}

}  // namespace
}  // namespace ganglion::runtime
