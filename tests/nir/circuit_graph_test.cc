// A NIR graph as a group of a circuit file (kernels/nir/circuit_graph.h): the included graph spikes as
// the same file run alone, its Input and Output nodes bind like groups, and bad entries are errors at
// their FILE:LINE:COL.
#include "kernels/nir/circuit_graph.h"

#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/nir/importer.h"
#include "runtime/atomic_file.h"
#include "nir_test_support.h"

namespace ganglion::nir {
namespace {

using ::testing::HasSubstr;

constexpr double kDt = 1e-3;
constexpr std::int64_t kSteps = 200;

// A Poisson source drives the controller's Input; its Output drives a relay group `echo`, which spikes
// one tick after each output spike.
constexpr const char* kLoop = R"(format: ganglion-circuit/1
name: controller_loop
network: {max_delay: 8}
inputs:
  - {name: src, generator: poisson, size: 4, params: {probability: 0.3, stream: 2}}
  - {name: echo, generator: relay, size: 3}
groups:
  - {name: ctl, graph: controller.nir, params: {dt: 1e-3}}
connections:
  - {pre: src, post: ctl/input, connectivity: one_to_one, weight: 1}
  - {pre: ctl/output, post: echo, connectivity: one_to_one, weight: 1}
recorders:
  - {kind: spikes, group: src}
  - {kind: spikes, group: ctl/output}
  - {kind: spikes, group: ctl/hidden}
  - {kind: spikes, group: echo}
  - {kind: state, group: ctl/readout, field: v}
)";

runtime::Registry nir_registry() {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  register_nir_graph_format(registry);
  return registry;
}

// The circuit file, written next to the generated NIR files so that `graph: controller.nir` resolves.
// ctest runs these cases as processes side by side, and several write controller_loop.yaml: written
// atomically, no case reads another's half-written file.
std::filesystem::path write_circuit(const std::string& name, const std::string& text) {
  const auto path = testing::test_files() / name;
  runtime::write_file_atomically(path, text);
  return path;
}

circuit::Circuit load(const std::string& name, const std::string& text) {
  const runtime::Registry registry = nir_registry();
  return circuit::load_circuit(write_circuit(name, text), registry);
}

using Spikes = std::set<std::pair<Tick, std::uint32_t>>;

struct LoopRun {
  std::vector<Spikes> recorded;  // per spike recorder
  std::vector<double> readout;   // the readout's v, per tick and neuron
};

LoopRun run_loop(unsigned threads) {
  circuit::Circuit c = load("controller_loop.yaml", kLoop);
  runtime::Simulator simulator(*c.network, runtime::SimulatorOptions{threads});
  circuit::CircuitSession session(c, simulator);
  simulator.run(kSteps + 8);
  LoopRun out;
  for (const auto* monitor : session.spike_monitors()) {
    Spikes s;
    for (const auto& r : monitor->spikes()) s.insert({r.tick, r.neuron});
    out.recorded.push_back(std::move(s));
  }
  out.readout = session.state_probes().front()->values();
  return out;
}

// The same file run alone (ganglion-run's way) on the Input the circuit gave it: src's spike at tick t
// reaches the Input relay at t + 1, which is the graph's step t + 1.
std::map<std::string, Spikes> run_alone(const Spikes& source) {
  ImportOptions options;
  options.dt = kDt;
  ImportedGraph graph = import_nir(read_nir(testing::test_file("controller.nir")), options);
  std::vector<float> input(kSteps * 4, 0.0f);
  for (const auto& [tick, neuron] : source) {
    if (tick + 1 < kSteps) input[(tick + 1) * 4 + neuron] = 1.0f;
  }
  runtime::Simulator simulator(*graph.network);
  NirSession session(graph, simulator, {input}, kSteps);
  simulator.run(session.ticks());
  std::map<std::string, Spikes> out;
  for (std::size_t p = 0; p < graph.outputs.size(); ++p) {
    const OutputPort& port = graph.outputs[p];
    if (!port.sources.front().spikes) continue;
    const std::vector<double> values = session.output(p);
    // Step k of an Output whose group is at depth d is that group's tick k + d.
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (values[k] != 0.0) out[port.name].insert({static_cast<Tick>(k / port.size) + port.sources.front().depth, static_cast<std::uint32_t>(k % port.size)});
    }
  }
  return out;
}

Spikes before(const Spikes& spikes, Tick end) {
  Spikes out;
  for (const auto& s : spikes) {
    if (s.first < end) out.insert(s);
  }
  return out;
}

TEST(NirCircuitGraph, IncludedGraphSpikesAsTheFileRunAlone) {
  const LoopRun loop = run_loop(1);
  const auto alone = run_alone(loop.recorded[0]);
  // Both spiking Outputs, over the steps both runs cover (the Output layers are at depth 1 and 2).
  EXPECT_EQ(before(loop.recorded[1], kSteps), before(alone.at("output"), kSteps));
  EXPECT_EQ(before(loop.recorded[2], kSteps), before(alone.at("hidden"), kSteps));
  EXPECT_GT(alone.at("output").size(), 20u);
  EXPECT_GT(alone.at("hidden").size(), 60u);
}

TEST(NirCircuitGraph, ProjectionFromAnOutputCarriesItsSpikes) {
  const LoopRun loop = run_loop(1);
  Spikes shifted;
  for (const auto& [tick, neuron] : loop.recorded[1]) shifted.insert({tick + 1, neuron});
  EXPECT_EQ(before(loop.recorded[3], kSteps + 8), before(shifted, kSteps + 8));
  EXPECT_FALSE(loop.recorded[3].empty());
}

TEST(NirCircuitGraph, IncludedGraphIsIdenticalAtOneAndTwoThreads) {
  const LoopRun one = run_loop(1), two = run_loop(2);
  EXPECT_EQ(one.recorded, two.recorded);
  EXPECT_EQ(one.readout, two.readout);
  EXPECT_FALSE(one.readout.empty());
}

TEST(NirCircuitGraph, BiasesBecomeConstantInputsFromTheGroupsFirstStep) {
  const circuit::Circuit c = load("controller_loop.yaml", kLoop);
  std::vector<std::pair<float, std::vector<std::uint32_t>>> biases;
  for (const auto& in : c.constant_inputs) {
    EXPECT_EQ(in.name, "ctl/lif1.bias");
    EXPECT_EQ(in.group, c.network->group_id("ctl/lif1"));
    EXPECT_EQ(in.begin, 1);
    biases.emplace_back(in.value, in.neurons);
  }
  // fc1's bias, (1, 0, 2, 0, 1, 3) / 16, one input per value.
  EXPECT_EQ(biases, (std::vector<std::pair<float, std::vector<std::uint32_t>>>{
                        {0.0625f, {0, 4}}, {0.125f, {2}}, {0.1875f, {5}}}));
}

TEST(NirCircuitGraph, GraphNodesAreGroupsNamedAfterTheEntry) {
  const circuit::Circuit c = load("controller_loop.yaml", kLoop);
  for (const char* name : {"ctl/input", "ctl/lif1", "ctl/lif2", "ctl/readout"}) EXPECT_TRUE(c.network->find_group(name)) << name;
  EXPECT_EQ(c.network->group(c.network->group_id("ctl/input")).model(), "relay_source");
  EXPECT_TRUE(c.network->find_projection("ctl/input->ctl/lif1").has_value());
  EXPECT_TRUE(c.network->find_projection("ctl/output->echo").has_value());
  EXPECT_EQ(c.spike_recorders[1].group, "ctl/lif2");  // the Output `output` is lif2's spikes
}

void expect_rejected(const std::string& name, const std::string& text, const std::vector<std::string>& parts,
                     bool with_nir = true) {
  try {
    runtime::Registry registry;
    kernels::register_builtin_kernels(registry);
    if (with_nir) register_nir_graph_format(registry);
    circuit::load_circuit(write_circuit(name, text), registry);
    ADD_FAILURE() << name << " was accepted";
  } catch (const ConfigError& e) {
    for (const auto& part : parts) EXPECT_THAT(e.what(), HasSubstr(part)) << name;
  }
}

std::string with_group(const std::string& entry, const std::string& rest = "") {
  return "format: ganglion-circuit/1\ngroups:\n  - " + entry + "\n" + rest;
}

TEST(NirCircuitGraph, RejectsReadingAnOutputThatIsAStateNamingWhy) {
  expect_rejected("reads_value.yaml",
                  with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3}}",
                             "inputs:\n  - {name: echo, generator: relay, size: 2}\n"
                             "connections:\n  - {pre: ctl/value, post: echo, connectivity: one_to_one, weight: 1}\n"),
                  {"reads_value.yaml:7:", "field 'connections[0].pre'",
                   "'ctl/value' is an Output node that a circuit cannot read: it is the state v of 'readout' (LI), not spikes"});
}

TEST(NirCircuitGraph, RejectsANodeTheGraphLacks) {
  expect_rejected("no_node.yaml",
                  with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3}}",
                             "recorders:\n  - {kind: spikes, group: ctl/lif9}\n"),
                  {"no_node.yaml:5:", "field 'recorders[0].group'", "no group or input named 'ctl/lif9'"});
}

TEST(NirCircuitGraph, RejectsAMissingFileAtTheGraphField) {
  expect_rejected("missing.yaml", with_group("{name: ctl, graph: nowhere.nir, params: {dt: 1e-3}}"),
                  {"missing.yaml:3:", "field 'groups[0].graph'", "nowhere.nir"});
}

TEST(NirCircuitGraph, RejectsABadGraphFileNamingItsHdf5Path) {
  expect_rejected("bad_file.yaml", with_group("{name: ctl, graph: unknown_type.nir, params: {dt: 1e-3}}"),
                  {"bad_file.yaml:3:", "field 'groups[0].graph'", "HDF5 path '/node/nodes/1/type'", "unknown node type 'Izhikevich'"});
}

TEST(NirCircuitGraph, RejectsAFileTypeNoFormatReads) {
  expect_rejected("onnx.yaml", with_group("{name: ctl, graph: controller.onnx, params: {dt: 1e-3}}"),
                  {"onnx.yaml:3:", "field 'groups[0].graph'", "no graph format reads '.onnx' files; known: .nir"});
}

TEST(NirCircuitGraph, RejectsANirGraphInAProgramWithoutTheNirFormat) {
  expect_rejected("no_format.yaml", with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3}}"),
                  {"field 'groups[0].graph'", "no graph format reads '.nir' files in this program"}, false);
}

TEST(NirCircuitGraph, RejectsAMissingTimeStep) {
  expect_rejected("no_dt.yaml", with_group("{name: ctl, graph: controller.nir}"),
                  {"no_dt.yaml:3:", "field 'groups[0].params.dt'"});
}

TEST(NirCircuitGraph, RejectsUnknownParameterAndKeys) {
  expect_rejected("tau.yaml", with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3, tau: 2}}"),
                  {"tau.yaml:3:", "field 'groups[0].params.tau'", "dt, reset, current, integration"});
  expect_rejected("size.yaml", with_group("{name: ctl, graph: controller.nir, size: 4, params: {dt: 1e-3}}"),
                  {"size.yaml:3:", "field 'groups[0].size'", "unknown key 'size'"});
  expect_rejected("reset.yaml", with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3, reset: zero}}"),
                  {"field 'groups[0].params.reset'", "expected value or subtract, got 'zero'"});
}

TEST(NirCircuitGraph, RejectsAGraphWhoseDelaysExceedTheNetworksMaxDelay) {
  expect_rejected("max_delay.yaml",
                  "format: ganglion-circuit/1\nnetwork: {max_delay: 1}\ngroups:\n"
                  "  - {name: ctl, graph: controller.nir, params: {dt: 1e-3}}\n",
                  {"max_delay.yaml:4:", "field 'groups[0].graph'", "needs synaptic delays of up to 2 ticks, more than the network's max_delay of 1"});
}

TEST(NirCircuitGraph, RejectsAGroupNameTheGraphAlreadyUses) {
  expect_rejected("clash.yaml",
                  with_group("{name: ctl, graph: controller.nir, params: {dt: 1e-3}}",
                             "  - {name: ctl/lif1, model: nir_neuron, size: 1, params: {kind: IF, dt: 1e-3, v_threshold: 1}}\n"),
                  {"clash.yaml:4:", "field 'groups[1].name': a group named 'ctl/lif1' already exists (", "clash.yaml:3:"});
}

}  // namespace
}  // namespace ganglion::nir
