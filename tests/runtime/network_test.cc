// The built network (runtime/network.h): placement on cores, synapse ids, weight access, routing
// costs, and the builder's lifecycle.
#include <gtest/gtest.h>

#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "kernels/stdp.h"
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

// 1000 neurons on one core, a → a all to all: 10^6 synapses in 1000 rows of one static projection, 17 delay
// slots of one receptor. The plan is 9 B × 10^6 + 16 B × 1000 (routes) + 24 B (the projection's rows on the
// core) + 21 B × 1000 + 4 B × 17 × 1000 = 9 105 024 B (8.7 MiB).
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
  EXPECT_THROW((void)std::move(dense_thousand(9'105'023)).build(), ConfigError);
  const runtime::Network net = std::move(dense_thousand(9'105'024)).build();
  const std::size_t accumulators = 17 * 1000 * sizeof(float);
  EXPECT_EQ(net.synapse_count(), 1'000'000u);
  EXPECT_LE(net.synapse_bytes() + accumulators, 9'105'024u);
}

// The dense network with a learning rule: its 1000 rows add a 16 B learned-row table entry each, and each
// synapse PairStdp's 4 learning-state values of 8 B: 9 105 024 + 16 000 + 32 000 000 B.
TEST(NetworkMemoryPlan, ALearningProjectionAddsItsRowTablesAndLearningStateToThePlan) {
  runtime::NetworkBuilder refused = dense_thousand(41'121'023);
  refused.set_learning_rule<kernels::PairStdp>(0, {});
  EXPECT_THROW((void)std::move(refused).build(), ConfigError);
  runtime::NetworkBuilder fits = dense_thousand(41'121'024);
  fits.set_learning_rule<kernels::PairStdp>(0, {});
  const runtime::Network net = std::move(fits).build();
  EXPECT_EQ(net.cores()[0].learned_rows.size(), 1000u);
}

TEST(NetworkMemoryPlan, BytesAreWrittenForPeopleInBinaryUnits) {
  EXPECT_EQ(runtime::format_bytes(512), "512 B");
  EXPECT_EQ(runtime::format_bytes(89'000), "86.9 KiB");
  EXPECT_EQ(runtime::format_bytes(std::uint64_t{4'617'089'843}), "4.3 GiB");
  EXPECT_GT(runtime::available_memory_bytes(), 0u);
}

// a (2 neurons) on core 0 and b (2) on core 1; a → b all to all (static), b → b one to one, learning or not.
// Core 1 holds rows 0 and 1 (a[i] → b, 2 synapses each), then rows 2 and 3 (b[i] → b[i]).
runtime::Network two_projections(bool b_learns) {
  NetworkBuilder b(cores_of(2));
  b.add_group<kernels::PaperLif>("a", 2, {});
  b.add_group<kernels::PaperLif>("b", 2, {});
  b.connect("a->b", "a", "b", Connectivity::all_to_all(), WeightInit::constant(1.0f));
  const auto recurrent = b.connect("b->b", "b", "b", Connectivity::one_to_one(), WeightInit::constant(0.5f));
  if (b_learns) b.set_learning_rule<kernels::PairStdp>(recurrent, {});
  return std::move(b).build();
}

bool same_rows(const runtime::Core::ProjectionRows& x, const runtime::Core::ProjectionRows& y) {
  return std::tie(x.projection, x.first_row, x.end_row, x.first_synapse, x.end_synapse, x.first_learned) ==
         std::tie(y.projection, y.first_row, y.end_row, y.first_synapse, y.end_synapse, y.first_learned);
}

// Static: 6 synapses × 9 B + 2 ProjectionRows × 24 B + 6 fan-out entries × 16 B + 4 routes × 16 B = 262 B,
// no row table. Learning b → b adds its 2 rows' table entries, 16 B each.
TEST(Network, RowsOfAProjectionThatNeverLearnsHoldNoRowTable) {
  const runtime::Network fixed = two_projections(false);
  ASSERT_EQ(fixed.cores().size(), 2u);
  EXPECT_EQ(fixed.synapse_bytes(), 262u);
  EXPECT_TRUE(fixed.cores()[1].learned_rows.empty());
  ASSERT_EQ(fixed.cores()[1].projection_rows.size(), 2u);
  EXPECT_TRUE(same_rows(fixed.cores()[1].projection_rows[0], {0, 0, 2, 0, 4, 0}));
  EXPECT_TRUE(same_rows(fixed.cores()[1].projection_rows[1], {1, 2, 4, 4, 6, 0}));
  EXPECT_TRUE(fixed.cores()[0].projection_rows.empty());

  const runtime::Network learning = two_projections(true);
  EXPECT_EQ(learning.synapse_bytes(), 262u + 2u * 16u);
  const auto& learned = learning.cores()[1].learned_rows;
  ASSERT_EQ(learned.size(), 2u);
  // Rows 2 and 3: synapses [4, 5) and [5, 6), from b[0] and b[1] (global ids 2 and 3), synapse ids 0 and 1.
  EXPECT_EQ(std::tie(learned[0].begin, learned[0].end, learned[0].pre, learned[0].first_synapse),
            std::make_tuple(4u, 5u, 2u, 0u));
  EXPECT_EQ(std::tie(learned[1].begin, learned[1].end, learned[1].pre, learned[1].first_synapse),
            std::make_tuple(5u, 6u, 3u, 1u));
  EXPECT_EQ(learning.cores()[1].learned_row(learning.cores()[1].projection_rows[1], 3).pre, 3u);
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
