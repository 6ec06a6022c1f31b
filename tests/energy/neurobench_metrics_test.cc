// NeuroBench's metrics (runtime/workload_metrics.h) of a 3-layer network counted by hand, the same at
// any thread count and placement, and effective operations that follow a plastic weight to zero.
#include <gtest/gtest.h>

#include "runtime/workload_metrics.h"
#include "kernels/builtin_registry.h"
#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "kernels/stdp.h"
#include "runtime/simulator.h"
#include "tests/runtime/test_networks_support.h"

namespace ganglion::runtime {
namespace {

constexpr Tick kTicks = 6;

runtime::Registry builtins() {
  runtime::Registry r;
  kernels::register_builtin_kernels(r);
  return r;
}

// in (2 periodic sources, every 2nd tick from 0) → hidden (3 paper LIF) → out (2 paper LIF); α 2,
// threshold 1, no refractory time, delays 1. By hand, over ticks 0..5:
//   in0, in1    spike at 0, 2, 4 (6 spikes), all delivered (at 1, 3, 5)
//   in->hidden  in0→h0 1.5, in1→h1 1.5, in0→h2 0 (3 synapses, 2 non-zero, of 2 × 3)
//   h0, h1      input 1.5 at 1, 3, 5: spike each time (6 spikes, 3 active updates each); the spikes of
//               1 and 3 are delivered, those of the last tick 5 are not
//   h2          input 0 only: never active, never spikes
//   hidden->out h0→o0 0.6, h1→o0 0.6, h1→o1 0, h2→o1 2, h0→o1 0.4 (5 synapses, 4 non-zero, of 3 × 2)
//   o0          input 1.2 at 2 and 4: spikes (2 spikes, 2 active updates)
//   o1          input 0.4 at 2 and 4: V 0.4, 0.2, 0.5, 0.25 at 2..5 (4 active updates, no spike)
runtime::Network three_layer_network(std::uint32_t compartments) {
  runtime::NetworkConfig config;
  config.limits = {compartments, 0, 0};
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PeriodicSource>("in", 2, {2, 0});
  const kernels::PaperLif::Params lif{2.0, 1.0, 0.0, 0};
  b.add_group<kernels::PaperLif>("hidden", 3, lif);
  b.add_group<kernels::PaperLif>("out", 2, lif);
  using S = runtime::Connectivity::Synapse;
  b.connect("in->hidden", "in", "hidden",
            runtime::Connectivity::explicit_list({S{0, 0, 1.5f, 1}, S{1, 1, 1.5f, 1}, S{0, 2, 0.0f, 1}}));
  b.connect("hidden->out", "hidden", "out",
            runtime::Connectivity::explicit_list(
                {S{0, 0, 0.6f, 1}, S{1, 0, 0.6f, 1}, S{1, 1, 0.0f, 1}, S{2, 1, 2.0f, 1}, S{0, 1, 0.4f, 1}}));
  return std::move(b).build();
}

WorkloadMetrics run_three_layers(std::uint32_t compartments, unsigned threads, runtime::Counts* counts = nullptr,
                                 runtime::Network* keep = nullptr) {
  runtime::Network network = three_layer_network(compartments);
  runtime::Simulator simulator(network, runtime::SimulatorOptions{threads});
  const SynapticOperationObserver observer(simulator);
  simulator.run(kTicks);
  if (counts != nullptr) *counts = simulator.counts();
  WorkloadMetrics m = workload_metrics(network, simulator, observer, builtins());
  if (keep != nullptr) *keep = std::move(network);
  return m;
}

TEST(NeuroBenchMetrics, ThreeLayerNetworkMatchesTheHandCount) {
  runtime::Counts counts;
  runtime::Network network;
  const WorkloadMetrics m = run_three_layers(1024, 1, &counts, &network);
  ASSERT_EQ(network.cores().size(), 1u);
  EXPECT_EQ(counts.spikes, 14u);
  EXPECT_EQ(counts.synaptic_operations, 17u);

  ASSERT_EQ(m.groups.size(), 3u);
  const GroupMetrics& in = m.groups[0];
  const GroupMetrics& hidden = m.groups[1];
  const GroupMetrics& out = m.groups[2];
  EXPECT_TRUE(in.input);
  EXPECT_FALSE(hidden.input);
  EXPECT_FALSE(out.input);
  EXPECT_EQ(in.spikes, 6u);
  EXPECT_EQ(hidden.spikes, 6u);
  EXPECT_EQ(out.spikes, 2u);
  EXPECT_DOUBLE_EQ(in.activation_sparsity, 1.0 - 6.0 / 12.0);
  EXPECT_DOUBLE_EQ(hidden.activation_sparsity, 1.0 - 6.0 / 18.0);
  EXPECT_DOUBLE_EQ(out.activation_sparsity, 1.0 - 2.0 / 12.0);
  EXPECT_EQ(in.membrane_updates, 0u);
  EXPECT_EQ(hidden.membrane_updates, 6u);
  EXPECT_EQ(out.membrane_updates, 6u);
  EXPECT_EQ(in.footprint_bytes, 0u);  // a periodic source keeps no state
  EXPECT_EQ(hidden.footprint_bytes, 3u * (sizeof(double) + sizeof(std::int32_t)));
  EXPECT_EQ(out.footprint_bytes, 2u * (sizeof(double) + sizeof(std::int32_t)));

  ASSERT_EQ(m.projections.size(), 2u);
  const ProjectionMetrics& first = m.projections[0];
  const ProjectionMetrics& second = m.projections[1];
  EXPECT_EQ(first.synapses, 3u);
  EXPECT_EQ(first.dense_weights, 6u);
  EXPECT_EQ(first.nonzero_weights, 2u);
  EXPECT_DOUBLE_EQ(first.connection_sparsity, 1.0 - 2.0 / 6.0);
  EXPECT_EQ(first.synaptic_operations.dense, 6u * 6u);
  EXPECT_EQ(first.synaptic_operations.delivered, 3u * 2u + 3u * 1u);  // in0's 3 spikes × 2 synapses, in1's × 1
  EXPECT_EQ(first.synaptic_operations.effective_acs, 3u + 3u);       // the zero weight in0→h2 does not count
  EXPECT_EQ(first.synaptic_operations.effective_macs, 0u);
  EXPECT_EQ(second.synapses, 5u);
  EXPECT_EQ(second.dense_weights, 6u);
  EXPECT_EQ(second.nonzero_weights, 4u);
  EXPECT_DOUBLE_EQ(second.connection_sparsity, 1.0 - 4.0 / 6.0);
  EXPECT_EQ(second.synaptic_operations.dense, 6u * 6u);
  EXPECT_EQ(second.synaptic_operations.delivered, 2u * 2u + 2u * 2u);  // h0, h1: 2 delivered spikes, 2 synapses
  EXPECT_EQ(second.synaptic_operations.effective_acs, 2u * 2u + 2u * 1u);  // h1→o1 is 0
  EXPECT_EQ(second.synaptic_operations.effective_macs, 0u);
  // Synapses 9 B, routes 16 B a row, 24 B for the projection's rows on the one core, and no row table
  // (neither projection learns): in has 2 rows, hidden 3.
  EXPECT_EQ(first.footprint_bytes, 3u * 9u + 24u + 2u * 16u);
  EXPECT_EQ(second.footprint_bytes, 5u * 9u + 24u + 3u * 16u);
  EXPECT_EQ(m.routing_bytes, 8u * 16u);  // 7 neurons' fan-out entries and one past

  EXPECT_EQ(m.ticks, kTicks);
  EXPECT_EQ(m.synaptic_operations.dense, 72u);
  EXPECT_EQ(m.synaptic_operations.delivered, 17u);
  EXPECT_EQ(m.synaptic_operations.effective_acs, 12u);
  EXPECT_EQ(m.synaptic_operations.effective_macs, 0u);
  EXPECT_DOUBLE_EQ(m.activation_sparsity, 1.0 - 8.0 / 30.0);  // hidden and out: 8 spikes in 5 × 6
  EXPECT_EQ(m.membrane_updates, 12u);
  EXPECT_DOUBLE_EQ(m.connection_sparsity, 1.0 - 6.0 / 12.0);
  EXPECT_EQ(m.neuron_state_bytes, 60u);
  EXPECT_EQ(m.synapse_bytes, 83u + 117u + 128u);
  EXPECT_EQ(m.synapse_bytes, network.synapse_bytes());
  EXPECT_EQ(m.footprint_bytes, m.synapse_bytes + m.neuron_state_bytes);
}

TEST(NeuroBenchMetrics, RunMetricsAreTheSameAtAnyThreadCountAndPlacement) {
  const WorkloadMetrics one = run_three_layers(1024, 1);
  const WorkloadMetrics spread = run_three_layers(2, 2);  // 4 cores of at most 2 neurons, 2 threads
  ASSERT_EQ(one.groups.size(), spread.groups.size());
  for (std::size_t g = 0; g < one.groups.size(); ++g) {
    EXPECT_EQ(one.groups[g].spikes, spread.groups[g].spikes) << g;
    EXPECT_EQ(one.groups[g].membrane_updates, spread.groups[g].membrane_updates) << g;
  }
  for (std::size_t p = 0; p < one.projections.size(); ++p) {
    EXPECT_EQ(one.projections[p].synaptic_operations.delivered, spread.projections[p].synaptic_operations.delivered);
    EXPECT_EQ(one.projections[p].synaptic_operations.effective_acs,
              spread.projections[p].synaptic_operations.effective_acs);
  }
  EXPECT_EQ(spread.synaptic_operations.effective_acs, 12u);
  EXPECT_EQ(spread.membrane_updates, 12u);
}

// One pair-STDP synapse between relays, w 0.5, w_min 0: pre fires at 2, post at 10, pre at 11 and 14. The
// pre spike of 11 is delivered at 12 with w 0.5, and its learn step (12) depresses w by a_minus = 1 to 0,
// so the spike of 14 is delivered onto a zero weight: 3 delivered, 2 effective.
TEST(NeuroBenchMetrics, PlasticEffectiveOperationsSkipAWeightThatLearningMadeZero) {
  auto pair = testing::make_relay_pair<kernels::PairStdp>({0.0, 1.0, 20.0, 20.0, 0.0f, 1.0f}, 0.5f);
  runtime::Network& network = pair.network;
  const ProjectionId p = pair.projection;
  runtime::Simulator simulator(network);
  const SynapticOperationObserver observer(simulator);
  testing::drive_relay_pair(simulator, pair, {2, 11, 14}, {10}, 20);
  simulator.finish();
  EXPECT_EQ(network.weight(p, 0), 0.0f);
  const WorkloadMetrics m = workload_metrics(network, simulator, observer, builtins());
  EXPECT_EQ(m.projections[0].synaptic_operations.delivered, 3u);
  EXPECT_EQ(m.projections[0].synaptic_operations.effective_acs, 2u);
  EXPECT_EQ(m.projections[0].nonzero_weights, 0u);
  EXPECT_DOUBLE_EQ(m.projections[0].connection_sparsity, 1.0);
}

TEST(NeuroBenchMetrics, JsonHasNeuroBenchsSplitPerProjectionAndInTotal) {
  const WorkloadMetrics m = run_three_layers(1024, 1);
  const nlohmann::json j = workload_metrics_json(m);
  EXPECT_EQ(j["synaptic_operations"],
            (nlohmann::json{{"Dense", 72}, {"Effective_MACs", 0}, {"Effective_ACs", 12}, {"delivered", 17}}));
  EXPECT_EQ(j["projections"][1]["synaptic_operations"],
            (nlohmann::json{{"Dense", 36}, {"Effective_MACs", 0}, {"Effective_ACs", 6}, {"delivered", 8}}));
  EXPECT_EQ(j["groups"][2]["name"], "out");
  EXPECT_EQ(j["groups"][2]["membrane_updates"], 6);
  EXPECT_EQ(j["groups"][0]["input"], true);
  EXPECT_EQ(j["membrane_updates"], 12);
  const std::string text = format_workload_metrics(m);
  EXPECT_NE(text.find("synaptic operations    Dense 72, Effective_MACs 0, Effective_ACs 12 (delivered 17)\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace ganglion::runtime
