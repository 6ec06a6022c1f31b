// A NIR graph written as a circuit file (kernels/nir/circuit_writer.h): the circuit loader builds the
// same network from it, which runs bit for bit as the graph, and what a circuit file cannot say is an
// error naming the node.
#include "kernels/nir/circuit_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "nir_test_support.h"
#include "runtime/random.h"

namespace ganglion::nir {
namespace {

using ::testing::HasSubstr;

constexpr std::int64_t kSteps = 150;

ImportOptions options_at(double dt) {
  ImportOptions options;
  options.dt = dt;
  return options;
}

std::vector<float> input_spikes(std::size_t size) {
  std::vector<float> x(kSteps * size);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = runtime::random_uniform(21, 3, k) < 0.3 ? 1.0f : 0.0f;
  return x;
}

// Every spike of every group, as (tick, global id), and every group's v after the run.
struct Trace {
  std::vector<std::pair<Tick, NeuronId>> spikes;
  std::vector<std::vector<double>> v;
};

Trace record(runtime::Simulator& simulator, std::int64_t ticks) {
  Trace trace;
  simulator.add_output_hook([&](runtime::IoPhase& phase) {
    for (NeuronId id : phase.spikes()) trace.spikes.emplace_back(phase.tick(), id);
  });
  simulator.run(ticks);
  const runtime::Network& network = simulator.network();
  for (GroupId g = 0; g < network.group_count(); ++g) {
    if (network.group(g).model() == std::string_view(kernels::NirNeuron::kName)) {
      trace.v.push_back(dynamic_cast<const runtime::NeuronGroup<kernels::NirNeuron>&>(network.group(g)).state().v);
    }
  }
  return trace;
}

// The graph run as ganglion-run does, and its circuit file run with the same Input spikes injected into
// the same relay groups at the same ticks (CircuitSession injects the biases).
// min_spikes: the runs compared are active (Input relays' spikes included).
void expect_circuit_runs_as_the_graph(const std::string& file, double dt, ImportOptions options, unsigned threads,
                                      std::size_t min_spikes) {
  options.dt = dt;
  const NirFile nir_file = read_nir(testing::test_file(file));
  const ImportedGraph graph = import_nir(nir_file, options);
  const std::string text = circuit_text(nir_file, graph, options, file);
  ASSERT_EQ(graph.inputs.size(), 1u);
  const std::vector<float> x = input_spikes(graph.inputs[0].size);
  const std::int64_t ticks = kSteps + graph.latency;
  Trace alone;
  {
    ImportedGraph fresh = import_nir(read_nir(testing::test_file(file)), options);
    runtime::Simulator simulator(*fresh.network, runtime::SimulatorOptions{threads});
    NirSession session(fresh, simulator, {x}, kSteps);
    alone = record(simulator, ticks);
  }
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  circuit::Circuit c = circuit::parse_circuit(text, file + ".yaml", registry);
  runtime::Simulator simulator(*c.network, runtime::SimulatorOptions{threads});
  circuit::CircuitSession session(c, simulator);
  const GroupId input = c.network->group_id(graph.inputs[0].name);
  auto inject = [&](std::int64_t tick) {
    if (tick >= kSteps) return;
    const NeuronId first = c.network->group(input).first_id();
    for (std::uint32_t k = 0; k < graph.inputs[0].size; ++k) {
      if (x[tick * graph.inputs[0].size + k] != 0.0f) simulator.inject(first + k, 1.0f);
    }
  };
  inject(0);
  simulator.add_input_hook([&](runtime::IoPhase& phase) { inject(phase.tick() + 1); });
  const Trace converted = record(simulator, ticks);
  EXPECT_EQ(c.network->group_count(), graph.network->group_count());
  EXPECT_EQ(c.network->synapse_count(), graph.network->synapse_count());
  EXPECT_EQ(converted.spikes, alone.spikes);
  EXPECT_EQ(converted.v, alone.v);
  EXPECT_GT(alone.spikes.size(), min_spikes);
}

// The controller: Affine bias, a skip connection of delay 2, an LI readout.
TEST(NirToCircuit, CircuitFileRunsBitForBitAsTheGraph) {
  expect_circuit_runs_as_the_graph("controller.nir", 1e-3, {}, 1, 300);
}

TEST(NirToCircuit, CircuitFileOfANestedRecurrentGraphRunsAsTheGraphAtTwoThreads) {
  ImportOptions options;
  options.reset = kernels::NirNeuron::Reset::kSubtract;
  options.integration = kernels::NirNeuron::Integration::kExact;
  expect_circuit_runs_as_the_graph("nested_rleaky.nir", 1e-4, options, 2, 120);
}

TEST(NirToCircuit, WritesGroupsConnectionsBiasesAndRecorders) {
  const ImportOptions options = options_at(1e-3);
  const NirFile file = read_nir(testing::test_file("controller.nir"));
  const std::string text = circuit_text(file, import_nir(file, options), options, "controller.nir");
  EXPECT_THAT(text, HasSubstr("name: \"controller\"\n"));
  EXPECT_THAT(text, HasSubstr("network: {max_delay: 2}\n"));
  EXPECT_THAT(text, HasSubstr("  - {name: \"input\", model: relay_source, size: 4, params: {threshold: 0.5}}\n"));
  EXPECT_THAT(text, HasSubstr("  - {name: \"lif1\", model: nir_neuron, size: 6, params: {kind: LIF, dt: 0.001, start_tick: 1, "
                              "r: 5, tau: 0.0050000000000000001, v_leak: 0, v_threshold: 1, v_reset: 0}}\n"));
  EXPECT_THAT(text, HasSubstr("  - {name: \"lif1.bias\", generator: constant, target: \"lif1\", value: 0.125, neurons: [2], begin: 1}\n"));
  EXPECT_THAT(text, HasSubstr("# Output \"output\": the spikes of group \"lif2\", step k at tick k + 2\n"));
  EXPECT_THAT(text, HasSubstr("  - {kind: state, group: \"readout\", field: v, file: \"output_value_v.csv\"}\n"));
}

void expect_not_written(const std::string& file, const std::string& message) {
  const ImportOptions options = options_at(1e-4);
  const NirFile nir_file = read_nir(testing::test_file(file));
  const ImportedGraph graph = import_nir(nir_file, options);
  try {
    circuit_text(nir_file, graph, options, file);
    ADD_FAILURE() << file << " was written";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
}

TEST(NirToCircuit, RejectsParametersThatDifferBetweenANodesNeurons) {
  expect_not_written("per_neuron_tau.nir", "per_neuron_tau.nir: node 'lif': field 'tau': differs between the node's neurons");
}

TEST(NirToCircuit, RejectsAnOutputThatIsAWeightedSum) {
  expect_not_written("weighted_output.nir",
                     "weighted_output.nir: Output node 'output': field 'recorder': is not one node's output passed on unchanged");
}

}  // namespace
}  // namespace ganglion::nir
