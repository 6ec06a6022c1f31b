// The built network (runtime/network.h): placement on cores, synapse ids, weight access, routing
// costs, and the builder's lifecycle.
#include <gtest/gtest.h>

#include <type_traits>
#include <utility>
#include <vector>

#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "runtime/network.h"
#include "runtime/simulator.h"

namespace ganglion {
namespace {

using runtime::Connectivity;
using runtime::NetworkBuilder;
using runtime::NetworkConfig;
using runtime::WeightInit;

// Outside the runtime, a network's cores are read-only.
static_assert(std::is_same_v<decltype(std::declval<runtime::Network&>().cores()), const std::vector<runtime::Core>&>);

NetworkConfig cores_of(std::uint32_t compartments) {
  NetworkConfig config;
  config.limits = {compartments, 0, 0};
  return config;
}

TEST(Network, GroupsFillCoresInOrderAndSplitWhereACoreIsFull) {
  NetworkBuilder b(cores_of(4));
  b.add_group<kernels::PaperLif>("a", 3, {});
  b.add_group<kernels::PaperLif>("b", 6, {});
  auto net = std::move(b).build();
  ASSERT_EQ(net.cores().size(), 3u);
  EXPECT_EQ(net.neuron_count(), 9u);
  // a = 0..2 and b[0] on core 0, b[1..4] on core 1, b[5] on core 2.
  const std::vector<std::uint32_t> local_counts = {net.cores()[0].local_count, net.cores()[1].local_count,
                                                   net.cores()[2].local_count};
  EXPECT_EQ(local_counts, (std::vector<std::uint32_t>{4, 4, 1}));
  EXPECT_EQ(net.cores()[0].segments.size(), 2u);
  EXPECT_EQ(net.core_of(3), 0u);
  EXPECT_EQ(net.core_of(4), 1u);
  EXPECT_EQ(net.core_of(8), 2u);
  EXPECT_EQ(net.local_index(6), 2u);
  EXPECT_EQ(net.group(1).first_id(), 3u);
}

// 1000 neurons on one core, a → a all to all: 10^6 synapses in 1000 rows, 17 delay slots of one receptor.
// The plan is 9 B × 10^6 + 32 B × 1000 + 21 B × 1000 + 4 B × 17 × 1000 = 9 121 000 B (8.7 MiB).
runtime::NetworkBuilder dense_thousand(std::uint64_t memory_limit) {
  runtime::NetworkConfig config;
  config.memory_limit = memory_limit;
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PaperLif>("a", 1000, {});
  b.connect("a->a", "a", "a", runtime::Connectivity::all_to_all(),
            runtime::WeightInit::constant(0.1f));
  return b;
}

TEST(NetworkMemoryPlan, ANetworkOverTheMemoryLimitIsRefusedWithWhatItNeedsBeforeItIsAllocated) {
  try {
    (void)std::move(dense_thousand(1 << 20)).build();
    FAIL() << "a 8.7 MiB plan was built under a 1 MiB limit";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "network: field 'memory': building and running it needs about 8.7 MiB (1000 neurons, 1000000 synapses, "
              "17 delay slots) beyond its groups' state, more than the 1.0 MiB allowed");
  }
}

TEST(NetworkMemoryPlan, ThePlanIsExactlyTheLimitThatBuildsItAndCoversWhatTheNetworkHolds) {
  EXPECT_THROW((void)std::move(dense_thousand(9'120'999)).build(), ConfigError);
  const runtime::Network net = std::move(dense_thousand(9'121'000)).build();
  const std::size_t accumulators = 17 * 1000 * sizeof(float);
  EXPECT_EQ(net.synapse_count(), 1'000'000u);
  EXPECT_LE(net.synapse_bytes() + accumulators, 9'121'000u);
}

TEST(NetworkMemoryPlan, BytesAreWrittenForPeopleInBinaryUnits) {
  EXPECT_EQ(runtime::format_bytes(512), "512 B");
  EXPECT_EQ(runtime::format_bytes(89'000), "86.9 KiB");
  EXPECT_EQ(runtime::format_bytes(std::uint64_t{4'617'089'843}), "4.3 GiB");
  EXPECT_GT(runtime::available_memory_bytes(), 0u);
}

TEST(Network, APlacedGroupStartsOnItsCoreAndSkippedCoresStayEmpty) {
  NetworkBuilder b(cores_of(4));
  b.add_group<kernels::PaperLif>("a", 2, {});
  const GroupId late = b.add_group<kernels::PaperLif>("b", 2, {});
  b.place(late, 3);
  auto net = std::move(b).build();
  ASSERT_EQ(net.cores().size(), 4u);
  EXPECT_EQ(net.cores()[1].local_count, 0u);
  EXPECT_EQ(net.cores()[2].local_count, 0u);
  EXPECT_EQ(net.core_of(2), 3u);
  EXPECT_EQ(net.cores()[3].first_global, 2u);
}

TEST(Network, PlacementThatWouldBreakIdOrderIsRejected) {
  NetworkBuilder b(cores_of(2));
  b.add_group<kernels::PaperLif>("a", 4, {});
  const GroupId late = b.add_group<kernels::PaperLif>("b", 1, {});
  b.place(late, 0);
  try {
    std::move(b).build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "group 'b': field 'core': placement on core 0 would break id order: earlier groups already occupy "
                 "core 1");
  }
}

TEST(Network, ListSynapsesAreNumberedInPrePostOrderWhateverOrderTheyCameIn) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  b.add_group<kernels::PaperLif>("b", 2, {});
  const auto p = b.connect("a->b", "a", "b",
                           Connectivity::explicit_list({{1, 0, 0.4f, 1}, {0, 1, 0.2f, 1}, {0, 0, 0.1f, 1}}));
  auto net = std::move(b).build();
  EXPECT_EQ(net.weights(p), (std::vector<float>{0.1f, 0.2f, 0.4f}));
  const auto ends = net.synapse_ends(p);
  ASSERT_EQ(ends.size(), 3u);
  EXPECT_EQ(std::pair(ends[1].pre, ends[1].post), std::pair(0u, 1u));
  EXPECT_EQ(std::pair(ends[2].pre, ends[2].post), std::pair(1u, 0u));
  EXPECT_EQ(net.weight(p, 2), 0.4f);
}

TEST(Network, SetWeightsReplacesEveryWeightByIdAndChecksTheCount) {
  NetworkBuilder b(cores_of(2));
  b.add_group<kernels::PaperLif>("a", 2, {});
  b.add_group<kernels::PaperLif>("b", 3, {});
  const auto p = b.connect("a->b", "a", "b", Connectivity::all_to_all(), WeightInit::uniform(0.0f, 1.0f));
  auto net = std::move(b).build();
  const std::vector<float> weights = {1, 2, 3, 4, 5, 6};
  net.set_weights(p, weights);
  EXPECT_EQ(net.weights(p), weights);
  EXPECT_EQ(net.weight(p, 4), 5.0f);
  try {
    net.set_weights(p, {1, 2});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "projection 'a->b': field 'weights': expected 6 weights, got 2");
  }
}

TEST(Network, UniformInitialWeightsDependOnTheSeedOnly) {
  auto build = [](std::uint64_t seed) {
    NetworkConfig config;
    config.seed = seed;
    NetworkBuilder b(config);
    b.add_group<kernels::PaperLif>("a", 10, {});
    b.connect("a->a", "a", "a", Connectivity::all_to_all(false), WeightInit::uniform(-1.0f, 1.0f));
    return std::move(b).build().weights(0);
  };
  const std::vector<float> first = build(5);
  ASSERT_EQ(first.size(), 90u);
  for (float w : first) {
    EXPECT_GE(w, -1.0f);
    EXPECT_LT(w, 1.0f);
  }
  EXPECT_EQ(build(5), first);
  EXPECT_NE(build(6), first);
}

TEST(Network, ASpikesMeshCostIsCountedOncePerDestinationCore) {
  NetworkConfig config = cores_of(1);
  config.mesh_width = 2;  // cores 0 1 / 2 3
  NetworkBuilder b(config);
  b.add_group<kernels::PaperLif>("src", 1, {});
  b.add_group<kernels::PaperLif>("dst", 3, {});
  b.connect("src->dst", "src", "dst", Connectivity::all_to_all());
  b.connect("src->dst again", "src", "dst", Connectivity::all_to_all());
  auto net = std::move(b).build();
  ASSERT_EQ(net.cores().size(), 4u);
  const runtime::Core::FanOut& fan = net.cores()[0].fan_out[0];
  EXPECT_EQ(net.cores()[0].fan_out[1].begin - fan.begin, 6u);  // 2 projections × 3 cores
  EXPECT_EQ(fan.routed_messages, 3u);
  EXPECT_EQ(fan.hops_east_west, 1u + 0u + 1u);    // to (1,0), (0,1), (1,1)
  EXPECT_EQ(fan.hops_north_south, 0u + 1u + 1u);
  EXPECT_EQ(net.cores()[0].routes_to_core, (std::vector<std::uint32_t>{0, 2, 2, 2}));
}

TEST(Network, ADefaultNetworkIsNotBuiltAndABuiltOneIs) {
  EXPECT_FALSE(runtime::Network{}.built());
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 1, {});
  EXPECT_TRUE(std::move(b).build().built());
}

class NetworkDeathTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE); }
};

TEST_F(NetworkDeathTest, BuildingTwiceAborts) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 1, {});
  auto net = std::move(b).build();
  EXPECT_DEATH(std::move(b).build(), "check failed: !built_: NetworkBuilder::build\\(\\) called twice");
}

TEST_F(NetworkDeathTest, ASimulatorOverANetworkThatWasNeverBuiltAborts) {
  runtime::Network never_built;
  EXPECT_DEATH({ runtime::Simulator simulator(never_built); }, "a Simulator needs a Network made by NetworkBuilder::build\\(\\)");
}

}  // namespace
}  // namespace ganglion
