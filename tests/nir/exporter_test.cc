#include "kernels/nir/exporter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/cuba_lif.h"
#include "kernels/nir/importer.h"
#include "kernels/sources.h"
#include "nir_test_support.h"
#include "runtime/random.h"

namespace ganglion::nir {
namespace {

using kernels::NirNeuron;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

NirNeuron::Params neuron(NirNeuron::Kind kind, std::size_t n, double tau_mem, double r, double threshold) {
  NirNeuron::Params p;
  p.kind = kind;
  p.dt = kDt;
  p.r.assign(n, r);
  p.v_threshold.assign(n, threshold);
  p.v_reset.assign(n, 0.0);
  if (kind != NirNeuron::Kind::kIF) {
    p.tau_mem.assign(n, tau_mem);
    p.v_leak.assign(n, 0.0);
  }
  if (kind == NirNeuron::Kind::kCubaLIF) {
    p.tau_syn.assign(n, 2e-3);
    p.w_in.assign(n, 2.0);
  }
  return p;
}

runtime::Connectivity dense(std::uint32_t pre, std::uint32_t post, std::uint32_t delay, std::uint64_t seed, float low, float high) {
  std::vector<runtime::Connectivity::Synapse> list;
  for (std::uint32_t i = 0; i < pre; ++i) {
    for (std::uint32_t o = 0; o < post; ++o) {
      const double u = runtime::random_uniform(seed, i, o);
      list.push_back({i, o, static_cast<float>(low + (high - low) * u), delay});
    }
  }
  return runtime::Connectivity::explicit_list(std::move(list));
}

// A network with a self-recurrence, a two-group loop (a → b → a), mixed delays and three neuron kinds.
runtime::Network make_network() {
  runtime::NetworkConfig config;
  config.max_delay = 4;
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::RelaySource>("in", 3, kernels::RelaySource::Params{0.5});
  b.add_group<NirNeuron>("a", 4, neuron(NirNeuron::Kind::kLIF, 4, 5e-3, 5.0, 1.0));
  b.add_group<NirNeuron>("b", 3, neuron(NirNeuron::Kind::kCubaLIF, 3, 4e-3, 4.0, 1.0));
  b.add_group<NirNeuron>("c", 2, neuron(NirNeuron::Kind::kIF, 2, 0.0, 1000.0, 1.0));
  b.connect("in->a", "in", "a", dense(3, 4, 1, 11, 0.2f, 1.2f));
  b.connect("a->a", "a", "a", dense(4, 4, 1, 12, -0.3f, 0.3f));
  b.connect("a->b", "a", "b", dense(4, 3, 2, 13, 0.1f, 0.9f));
  b.connect("b->a", "b", "a", dense(3, 4, 2, 14, -0.5f, 0.2f));
  b.connect("a->c", "a", "c", dense(4, 2, 3, 15, 0.0f, 0.6f));
  b.connect("b->c", "b", "c", dense(3, 2, 1, 16, 0.0f, 0.6f));
  return std::move(b).build();
}

constexpr std::int64_t kTicks = 120;

std::vector<float> input_spikes() {
  std::vector<float> x(kTicks * 3);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = runtime::random_uniform(5, 0, k) < 0.3 ? 1.0f : 0.0f;
  return x;
}

// Spikes per (tick, neuron) of groups a, b, c, running the network directly with the inputs injected.
std::vector<std::vector<double>> run_directly(runtime::Network& network) {
  const auto x = input_spikes();
  runtime::Simulator simulator(network);
  auto inject = [&](std::int64_t tick) {
    if (tick >= kTicks) return;
    for (std::uint32_t i = 0; i < 3; ++i) {
      if (x[tick * 3 + i] != 0.0f) simulator.inject(network.group(0).first_id() + i, 1.0f);
    }
  };
  inject(0);
  simulator.add_input_hook([&](runtime::IoPhase& phase) { inject(phase.tick() + 1); });
  std::vector<std::vector<double>> spikes;
  for (GroupId g = 1; g <= 3; ++g) spikes.emplace_back(kTicks * network.group(g).size(), 0.0);
  simulator.add_output_hook([&](runtime::IoPhase& phase) {
    for (NeuronId id : phase.spikes()) {
      for (GroupId g = 1; g <= 3; ++g) {
        const auto& group = network.group(g);
        if (id >= group.first_id() && id < group.first_id() + group.size()) {
          spikes[g - 1][phase.tick() * group.size() + (id - group.first_id())] = 1.0;
        }
      }
    }
  });
  simulator.run(kTicks);
  return spikes;
}

TEST(NirExport, NetworkToNirAndBackGivesIdenticalSpikesEveryTick) {
  runtime::Network network = make_network();
  const auto expected = run_directly(network);
  const auto file = testing::test_files() / "exported_loop.nir";
  write_nir_file(file, network, ExportOptions{kDt, {"a", "b", "c"}});
  ImportOptions options;
  options.dt = kDt;
  ImportedGraph graph = import_nir(read_nir(file), options);
  runtime::Simulator simulator(*graph.network);
  NirSession session(graph, simulator, {input_spikes()}, kTicks);
  simulator.run(session.ticks());
  ASSERT_EQ(graph.outputs.size(), 3u);
  double total = 0.0;
  for (std::size_t p = 0; p < 3; ++p) {
    EXPECT_EQ(graph.outputs[p].name, std::string("output_") + "abc"[p]);
    EXPECT_EQ(session.output(p), expected[p]) << graph.outputs[p].name;
    for (double s : expected[p]) total += s;
  }
  EXPECT_GT(total, 40.0);  // the comparison is between active networks
}

// The circuit tests/data/circuits/nir_chain.yaml (nir_neuron groups in YAML) run directly and through
// ganglion-nir's conversion: the same spikes of its recorded group at every tick.
TEST(NirExport, CircuitToNirAndBackGivesIdenticalSpikes) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  circuit::Circuit circuit = circuit::load_circuit(std::string(GANGLION_TEST_DATA_DIR) + "/circuits/nir_chain.yaml", registry);
  runtime::Network& network = *circuit.network;
  const GroupId in = network.group_id("in"), out = network.group_id("out");
  std::vector<float> x(kTicks * 3);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = runtime::random_uniform(9, 1, k) < 0.4 ? 1.0f : 0.0f;
  std::vector<double> expected(kTicks * 2, 0.0);
  {
    runtime::Simulator simulator(network);
    auto inject = [&](std::int64_t tick) {
      if (tick >= kTicks) return;
      for (std::uint32_t i = 0; i < 3; ++i) {
        if (x[tick * 3 + i] != 0.0f) simulator.inject(network.group(in).first_id() + i, 1.0f);
      }
    };
    inject(0);
    simulator.add_input_hook([&](runtime::IoPhase& phase) { inject(phase.tick() + 1); });
    simulator.add_output_hook([&](runtime::IoPhase& phase) {
      const NeuronId first = network.group(out).first_id();
      for (NeuronId id : phase.spikes()) {
        if (id >= first && id < first + 2) expected[phase.tick() * 2 + (id - first)] = 1.0;
      }
    });
    simulator.run(kTicks);
  }
  const auto file = testing::test_files() / "nir_chain.nir";
  write_nir_file(file, network, ExportOptions{kDt, {"out"}});
  ImportOptions options;
  options.dt = kDt;
  ImportedGraph graph = import_nir(read_nir(file), options);
  runtime::Simulator simulator(*graph.network);
  NirSession session(graph, simulator, {x}, kTicks);
  simulator.run(session.ticks());
  EXPECT_EQ(session.output(0), expected);
  double total = 0.0;
  for (double s : expected) total += s;
  EXPECT_GT(total, 10.0);
}

TEST(NirExport, WritesTheReferenceWritersDtypes) {
  runtime::Network network = make_network();
  const auto file = testing::test_files() / "exported_dtypes.nir";
  write_nir_file(file, network, ExportOptions{kDt, {"c"}});
  const Hdf5File tree = read_hdf5_tree(file);
  const Group& nodes = *tree.root.find_group("node")->find_group("nodes");
  EXPECT_EQ(tree.root.find_dataset("version")->strings, std::vector<std::string>{"1.0.7"});
  EXPECT_EQ(nodes.find_group("in")->find_dataset("shape")->dtype(), "int64");
  EXPECT_EQ(nodes.find_group("a->b")->find_dataset("weight")->dtype(), "float32");
  EXPECT_EQ(nodes.find_group("a->b")->find_dataset("weight")->shape, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(nodes.find_group("a->b.delay")->find_dataset("delay")->floats, std::vector<double>(3, 2 * kDt));
  EXPECT_EQ(nodes.find_group("b->a.delay")->find_dataset("delay")->floats, std::vector<double>(4, kDt));
  EXPECT_EQ(nodes.find_group("a->a.delay"), nullptr);  // recurrent with delay 1: NIR's previous step
  const Group& b = *nodes.find_group("b");
  std::vector<std::string> fields;
  for (const auto& d : b.datasets) fields.push_back(d.name + ":" + d.dtype());
  EXPECT_EQ(fields, (std::vector<std::string>{"r:float64", "tau_mem:float64", "tau_syn:float64", "type:string",
                                              "v_leak:float64", "v_reset:float64", "v_threshold:float64", "w_in:float64"}));
  EXPECT_EQ(nodes.find_group("output")->find_dataset("shape")->integers, std::vector<std::int64_t>{2});
}

TEST(NirExport, RejectsGroupWithoutNirEquivalentNamingIt) {
  runtime::NetworkBuilder b;
  b.add_group<kernels::CubaLif>("exc", 2);
  const runtime::Network network = std::move(b).build();
  try {
    export_nir(network, ExportOptions{kDt, {}});
    ADD_FAILURE() << "exported a cuba_lif group";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("group 'exc': field 'model': 'cuba_lif' has no NIR equivalent"));
  }
}

TEST(NirExport, RejectsSubtractiveResetNamingTheGroup) {
  runtime::NetworkBuilder b;
  auto p = neuron(NirNeuron::Kind::kLIF, 1, 5e-3, 1.0, 1.0);
  p.reset = NirNeuron::Reset::kSubtract;
  b.add_group<NirNeuron>("lif", 1, p);
  const runtime::Network network = std::move(b).build();
  try {
    export_nir(network, ExportOptions{kDt, {}});
    ADD_FAILURE() << "exported subtractive reset";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("group 'lif': field 'reset': subtractive reset cannot be written"));
  }
}

}  // namespace
}  // namespace ganglion::nir
