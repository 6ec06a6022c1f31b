// Counts are exact: constructed networks against hand arithmetic, CUBA and the random network against
// Σ over spikes of each source's out-degree, the CPG against a hand-computed run, and the paper profile
// against the seed's spikes × 1.7 nJ.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "apps/energy/random_network.h"
#include "runtime/workload_metrics.h"
#include "apps/energy/workloads.h"
#include "kernels/builtin_registry.h"
#include "kernels/cuba_network.h"
#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/simulator.h"

#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
#include "apps/hexapod/hexapod_loop.h"
#endif

namespace ganglion::apps::energy {
namespace {

// Out-degree of every global neuron, from the built network's synapse ends.
std::vector<std::uint64_t> out_degrees(const runtime::Network& network) {
  std::vector<std::uint64_t> degree(network.neuron_count(), 0);
  for (ProjectionId p = 0; p < network.projections().size(); ++p) {
    const NeuronId pre_first = network.group(network.projections()[p].spec.pre).first_id();
    for (const auto& end : network.synapse_ends(p)) ++degree[pre_first + end.pre];
  }
  return degree;
}

// Records every spike (global id, tick) through an output hook.
struct SpikeLog {
  std::vector<std::pair<Tick, NeuronId>> spikes;
  void attach(runtime::Simulator& simulator) {
    simulator.add_output_hook([this](runtime::IoPhase& phase) {
      for (NeuronId n : phase.spikes()) spikes.emplace_back(phase.tick(), n);
    });
  }
};

// A spike of tick t is delivered at t+1, whatever its delay (the delay picks the accumulator slot), so
// the spikes of the last tick are still in flight when the run ends and cost no synaptic operation yet.
std::uint64_t expected_synaptic_operations(const runtime::Network& network, const SpikeLog& log, Tick ticks) {
  const auto degree = out_degrees(network);
  std::uint64_t total = 0;
  for (const auto& [tick, neuron] : log.spikes) {
    if (tick < ticks - 1) total += degree[neuron];
  }
  return total;
}

// src (1 PeriodicSource, period 1) → a (2 PaperLif), all-to-all weight 0.6, no other synapse.
// V: tick 1: 0.6; tick 2: 0.6/1.1 + 0.6 = 1.145 > 1, spike; tick 3 refractory; tick 4: 0.6; tick 5 spike.
runtime::Network make_two_neuron_network(std::uint32_t compartments) {
  runtime::NetworkConfig config;
  config.limits = {compartments, 0, 0};
  config.mesh_width = 2;
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PeriodicSource>("src", 1, {1, 0});
  b.add_group<kernels::PaperLif>("a", 2, {});
  b.connect("src->a", "src", "a", runtime::Connectivity::all_to_all(), runtime::WeightInit::constant(0.6f));
  return std::move(b).build();
}

TEST(ExactCounts, ConstructedNetworkMatchesHandArithmetic) {
  runtime::Network network = make_two_neuron_network(1024);
  runtime::Simulator simulator(network);
  const runtime::SynapticOperationObserver observer(simulator);
  simulator.run(6);
  const runtime::Counts c = simulator.counts();
  EXPECT_EQ(c.spikes, 6u + 2u * 2u);               // src every tick; a0, a1 at ticks 2 and 5
  EXPECT_EQ(c.synaptic_operations, 5u * 2u);       // src's spikes of ticks 0..4, 2 targets each
  EXPECT_EQ(c.neuron_updates_active, 6u + 5u * 2u);  // src spikes each tick; a active from tick 1
  EXPECT_EQ(c.neuron_updates_inactive, 2u);        // a at rest at tick 0
  EXPECT_EQ(c.learning_updates, 0u);
  EXPECT_EQ(c.routed_messages, 0u);
  EXPECT_EQ(c.hops(), 0u);
  EXPECT_EQ(c.ticks, 6u);

  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const runtime::WorkloadMetrics m = runtime::workload_metrics(network, simulator, observer, registry);
  EXPECT_EQ(m.neurons, 3u);
  EXPECT_EQ(m.synapses, 2u);
  EXPECT_EQ(m.possible_synapses, 2u);
  EXPECT_DOUBLE_EQ(m.connection_sparsity, 0.0);
  EXPECT_DOUBLE_EQ(m.activation_sparsity, 1.0 - 4.0 / 12.0);  // a's 4 spikes in 2 × 6; src is the input
  EXPECT_EQ(m.membrane_updates, 10u);                         // a's active updates
  EXPECT_EQ(m.synaptic_operations.delivered, 10u);
  EXPECT_EQ(m.synaptic_operations.effective_acs, 10u);
  EXPECT_EQ(m.synaptic_operations.dense, 6u * 2u);
  EXPECT_EQ(m.neuron_state_bytes, 2u * (sizeof(double) + sizeof(std::int32_t)));  // PaperLif v, refractory
  EXPECT_EQ(m.footprint_bytes, m.synapse_bytes + m.neuron_state_bytes);
  EXPECT_EQ(m.synapse_bytes, network.synapse_bytes());
}

TEST(ExactCounts, RoutedMessagesAndHopsOnAThreeCoreMesh) {
  // One neuron a core on a 2-wide mesh: src on (0,0), a0 on (1,0), a1 on (0,1).
  runtime::Network network = make_two_neuron_network(1);
  ASSERT_EQ(network.cores().size(), 3u);
  runtime::Simulator simulator(network);
  simulator.run(6);
  const runtime::Counts c = simulator.counts();
  EXPECT_EQ(c.spikes, 10u);
  EXPECT_EQ(c.synaptic_operations, 10u);
  EXPECT_EQ(c.routed_messages, 12u);  // each src spike goes to two other cores
  EXPECT_EQ(c.hops_east_west, 6u);
  EXPECT_EQ(c.hops_north_south, 6u);
}

TEST(ExactCounts, CubaSynapticOperationsAreTheSumOfOutDegreesOverDeliveredSpikes) {
  runtime::Network network = kernels::build_cuba_network({});
  runtime::Simulator simulator(network);
  SpikeLog log;
  log.attach(simulator);
  constexpr Tick kTicks = 400;
  simulator.run(kTicks);
  const runtime::Counts c = simulator.counts();
  ASSERT_GT(log.spikes.size(), 100u);  // the benchmark is active within 40 ms
  EXPECT_EQ(c.spikes, log.spikes.size());
  EXPECT_EQ(c.synaptic_operations, expected_synaptic_operations(network, log, kTicks));
  EXPECT_EQ(c.neuron_updates_active + c.neuron_updates_inactive, 4000u * kTicks);
  EXPECT_EQ(c.ticks, static_cast<std::uint64_t>(kTicks));
}

TEST(ExactCounts, RandomNetworkSynapticOperationsAreTheSumOfOutDegreesOverDeliveredSpikes) {
  RandomNetworkOptions options;
  options.neurons = 2000;
  options.activity = 0.05;
  options.compartments = 300;  // several cores, so routing is exercised too
  runtime::Network network = build_random_network(options);
  runtime::Simulator simulator(network);
  SpikeLog log;
  log.attach(simulator);
  constexpr Tick kTicks = 50;
  simulator.run(kTicks);
  const runtime::Counts c = simulator.counts();
  EXPECT_EQ(c.spikes, log.spikes.size());
  EXPECT_EQ(c.synaptic_operations, expected_synaptic_operations(network, log, kTicks));
  EXPECT_EQ(c.neuron_updates_active + c.neuron_updates_inactive, 2000u * kTicks);
  // The activity is what was asked for: sources at 0.05, LIF neurons at 0.05·0.95 (± sampling noise).
  const double activity = static_cast<double>(c.spikes) / (2000.0 * kTicks);
  EXPECT_NEAR(activity, 0.5 * 0.05 + 0.5 * 0.05 * 0.95, 0.01);
  // The expected out-degree of a LIF neuron is the fan-out, 100.
  const double lif_synapses = static_cast<double>(network.projections()[1].synapse_count);
  EXPECT_NEAR(lif_synapses / 1000.0, 100.0, 2.0);
}

TEST(ExactCounts, RandomNetworkIsDeterministicPerSeed) {
  RandomNetworkOptions options;
  options.neurons = 1000;
  runtime::Network a = build_random_network(options);
  runtime::Network b = build_random_network(options);
  EXPECT_EQ(a.synapse_count(), b.synapse_count());
  options.seed = 2;
  runtime::Network c = build_random_network(options);
  EXPECT_NE(a.synapse_count(), c.synapse_count());
}

TEST(PaperProfile, ReproducesTheSeedArithmeticSpikesTimesOnePointSevenNanojoules) {
  const runtime::EnergyProfile paper = runtime::find_energy_profile("paper");
  runtime::Network network = make_two_neuron_network(1024);
  runtime::Simulator simulator(network);
  simulator.run(6);
  const runtime::Counts c = simulator.counts();
  const runtime::EnergyReport report = runtime::price_counts(c, paper);
  EXPECT_EQ(report.total_joules, static_cast<double>(c.spikes) * 1.7e-9);
  runtime::Counts seed{};
  seed.spikes = 503;
  EXPECT_NEAR(runtime::price_counts(seed, paper).total_joules, 855.1e-9, 855.1e-9 * 1e-15);
}

TEST(ProfileLoading, EveryShippedProfileLoadsAndAnUnknownNameListsThem) {
  const auto names = runtime::shipped_energy_profile_names();
  for (const char* expected : {"loihi", "paper", "spinnaker", "spinnaker2", "truenorth"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& name : names) EXPECT_EQ(runtime::find_energy_profile(name).name, name);
  try {
    runtime::find_energy_profile("loihii");
    FAIL() << "an unknown profile loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("loihii"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("loihi"), std::string::npos) << e.what();
  }
  EXPECT_THROW(runtime::find_energy_profile("/nonexistent/profile.json"), ConfigError);
}

#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
// Static weights chosen so the gait is a tripod from tick 1: the input drives cpg1,3,5 (1.5 > threshold),
// cpg1,3,5 drive cpg2,4,6 (1.5), every other weight is 0. Hand-computed, tick by tick:
//   t=0  input fires; every CPG neuron at rest (6 inactive); nothing delivered
//   t=1  input's row delivered (6 synaptic operations); cpg1,3,5 reach 1.5 and fire; cpg2,4,6 get 0 (inactive)
//   t≥2  input's row (6) + the rows of the 3 CPG neurons that fired at t−1 (5 each, no self-synapse) = 21;
//        the tripod that fired is refractory (active, no spike), the other fires: 3 spikes, 6 active
//   the gyro neuron never fires (a tripod keeps balance on the paper body) and is inactive every tick.
TEST(ExactCounts, HexapodCpgMatchesAHandComputedRun) {
  hexapod::HexapodRunConfig config;
  config.learn = false;
  config.ticks = 8;
  hexapod::HexapodLoop loop(config);
  const float nan = std::nanf("");
  std::vector<std::vector<float>> w(8, std::vector<float>(6, 0.0f));
  for (int k : {0, 2, 4}) w[0][k] = 1.5f;
  for (int pre : {0, 2, 4}) {
    for (int post : {1, 3, 5}) w[2 + pre][post] = 1.5f;
  }
  for (int k = 0; k < 6; ++k) w[2 + k][k] = nan;
  loop.set_weight_matrix(w);
  std::vector<std::uint8_t> legs;
  loop.set_observer([&](const hexapod::TickRecord& r) { legs.push_back(r.legs); });
  constexpr Tick kTicks = 8;
  ASSERT_EQ(loop.run(kTicks), kTicks);
  const runtime::Counts c = loop.simulator().counts();
  constexpr std::uint64_t T = kTicks;
  EXPECT_EQ(c.spikes, T + 3 * (T - 1));
  EXPECT_EQ(c.synaptic_operations, 6 + 21 * (T - 2));
  EXPECT_EQ(c.neuron_updates_active, T + 3 + 6 * (T - 2));
  EXPECT_EQ(c.neuron_updates_inactive, T + 6 + 3);
  EXPECT_EQ(c.learning_updates, 0u);
  EXPECT_EQ(c.ticks, T);
  ASSERT_EQ(legs.size(), static_cast<std::size_t>(kTicks));
  EXPECT_EQ(legs[0], 0u);
  for (std::size_t t = 1; t < legs.size(); ++t) EXPECT_EQ(legs[t], t % 2 == 1 ? 0b010101u : 0b101010u) << t;
}

TEST(ExactCounts, HexapodWorkloadCountsAreTheLearningPhaseOfEachRun) {
  WorkloadSpec spec;
  spec.kind = "hexapod";
  spec.seeds = 3;
  spec.ticks = 400;
  const auto results = run_workload(spec);
  ASSERT_EQ(results.size(), 1u);
  const WorkloadResult& r = results[0];
  ASSERT_EQ(r.runs.size(), 3u);
  for (const SeedRun& run : r.runs) {
    ASSERT_TRUE(run.has_learning_outcome);
    const std::uint64_t ticks = run.counts.ticks;
    if (run.converged) EXPECT_EQ(ticks, static_cast<std::uint64_t>(run.convergence_tick));
    else EXPECT_EQ(ticks, 400u);
    EXPECT_EQ(run.counts.neuron_updates_active + run.counts.neuron_updates_inactive, 8 * ticks);
    EXPECT_GE(run.counts.spikes, run.cpg_spikes + ticks);  // the input neuron fires every tick
    EXPECT_GT(run.counts.learning_updates, 0u);
    EXPECT_EQ(run.run_counts.ticks, 400u);
  }
}
#else
TEST(Hexapod, WorkloadIsReportedUnavailableInThisBuild) {
  WorkloadSpec spec;
  spec.kind = "hexapod";
  EXPECT_THROW(run_workload(spec), WorkloadUnavailable);
}
#endif

// The circuit of ConstructedNetworkMatchesHandArithmetic, as a circuit file: the same hand-computed counts.
constexpr const char* kTwoNeuronCircuit = R"(format: ganglion-circuit/1
name: two-neurons
inputs:
  - name: src
    generator: periodic
    size: 1
    params: {period: 1}
groups:
  - name: a
    model: paper_lif
    size: 2
connections:
  - pre: src
    post: a
    connectivity: all_to_all
    weight: 0.6
)";

#ifdef GANGLION_ENERGY_HAVE_CIRCUIT
TEST(ExactCounts, CircuitWorkloadCountsMatchHandArithmetic) {
  const auto file = std::filesystem::temp_directory_path() / "ganglion-energy-two-neurons.circuit.yaml";
  std::ofstream(file) << kTwoNeuronCircuit;
  WorkloadSpec spec;
  spec.kind = "circuit";
  spec.circuit_file = file;
  spec.ticks = 6;
  const auto results = run_workload(spec);
  std::filesystem::remove(file);
  ASSERT_EQ(results.size(), 1u);
  const runtime::Counts& c = results[0].median().counts;
  EXPECT_EQ(c.spikes, 10u);
  EXPECT_EQ(c.synaptic_operations, 10u);
  EXPECT_EQ(c.neuron_updates_active, 16u);
  EXPECT_EQ(c.neuron_updates_inactive, 2u);
  EXPECT_EQ(c.ticks, 6u);
  EXPECT_EQ(results[0].median().metrics.neurons, 3u);
}

// A circuit of the example Izhikevich plug-in's model (RS neuron, I = 10): priced once with --plugin
// and once with the file's own `plugins:`, relative to it. Both count the model's own spikes.
constexpr const char* kIzhikevichCircuit = R"(format: ganglion-circuit/1
groups:
  - {name: rs, model: izhikevich, size: 1}
inputs:
  - {name: drive, generator: constant, target: rs, value: 10}
)";

TEST(ExactCounts, CircuitWorkloadPricesAPluginModelGivenByFlagOrByTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "ganglion-energy-plugin-circuit";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "lib");
  const auto plugin = dir / "lib" / "libizhikevich_plugin.so";
  std::filesystem::copy_file(std::filesystem::path(GANGLION_BINARY_DIR) / "examples" / "izhikevich_plugin" / "libizhikevich_plugin.so",
                             plugin);
  const auto by_flag = dir / "by_flag.circuit.yaml";
  std::ofstream(by_flag) << kIzhikevichCircuit;
  const auto by_file = dir / "by_file.circuit.yaml";
  std::ofstream(by_file) << kIzhikevichCircuit << "plugins: [lib/libizhikevich_plugin.so]\n";
  WorkloadSpec spec;
  spec.kind = "circuit";
  spec.ticks = 300;
  spec.circuit_file = by_flag;
  spec.plugins = {plugin};
  const auto flagged = run_workload(spec);
  spec.circuit_file = by_file;
  spec.plugins.clear();
  const auto named = run_workload(spec);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(flagged.size(), 1u);
  ASSERT_EQ(named.size(), 1u);
  const runtime::Counts& a = flagged[0].median().counts;
  EXPECT_EQ(a.spikes, 7u);  // ticks 3, 30, 78, 140, 194, 242, 291: tests/circuit/plugin_test.cc's reference
  EXPECT_EQ(a.spikes, named[0].median().counts.spikes);
  EXPECT_EQ(a.ticks, 300u);
  EXPECT_EQ(a.neuron_updates_active + a.neuron_updates_inactive, 300u);
}

TEST(ExactCounts, CircuitWorkloadReportsTheFileOfABadCircuit) {
  const auto file = std::filesystem::temp_directory_path() / "ganglion-energy-bad.circuit.yaml";
  std::ofstream(file) << "format: ganglion-circuit/1\ngroups:\n  - name: a\n    model: no_such_model\n    size: 2\n";
  WorkloadSpec spec;
  spec.kind = "circuit";
  spec.circuit_file = file;
  try {
    run_workload(spec);
    FAIL() << "a bad circuit ran";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ganglion-energy-bad.circuit.yaml:4:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_model"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}
#else
TEST(Circuit, WorkloadIsReportedUnavailableInThisBuild) {
  WorkloadSpec spec;
  spec.kind = "circuit";
  spec.circuit_file = "x.yaml";
  EXPECT_THROW(run_workload(spec), WorkloadUnavailable);
  EXPECT_NE(std::string(kTwoNeuronCircuit).find("paper_lif"), std::string::npos);
}
#endif

}  // namespace
}  // namespace ganglion::apps::energy
