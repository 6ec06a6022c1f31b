// ganglion/kernels/nir/importer.h — a NIR graph (graph.h) as a ganglion Network, and a session that runs it.
//
// Contract
//   import_nir(file, options) flattens nested NIRGraphs (a nested graph's single Input and Output nodes
//   are its ports; flat names are "outer/inner"), infers and checks every shape along the edges (NIR
//   `nir/ir/graph.py` rules: Conv output floor((N + 2p − d(k−1) − 1)/s + 1), pools the same with d = 1,
//   0-d neuron parameters broadcast to the incoming shape), and builds the network:
//     * Input nodes become relay_source groups (one neuron per element, C order) that spike when their
//       input value is 1; IF, LIF, CubaLIF, Threshold, I, LI and CubaLI nodes become nir_neuron groups
//       (kernels/nir_neuron.h, dt, reset, current order and integration from the options).
//     * Everything between two groups is linear: Affine, Linear, Scale, Conv1d, Conv2d, SumPool2d,
//       AvgPool2d, Flatten, Delay (and nested-graph ports). The chain is composed into one explicit
//       synapse list per (source group, target group), every (pre, post, delay) the chain connects,
//       weights multiplied along it and summed where routes meet, so a convolution costs exactly its
//       kernel's synapses per output (padding connects nothing) and multiple edges into a node add.
//       Affine and Conv biases become a constant input to the target neurons. A Delay of τ is
//       round(τ/dt) extra ticks (τ/dt must be a whole number).
//     * Timing follows NIRTorch's executor (github neuromorphs/NIRTorch `nirtorch/nir_interpreter.py`): a
//       forward edge carries the value of the same step; an edge back to a node on the path from the
//       inputs (a recurrence) carries the previous step's. ganglion's synapses take at least a tick, so
//       a group at depth d (longest forward chain of groups from an Input) handles step k at tick k + d:
//       a forward synapse's delay is d(post) − d(pre), a recurrent one's d(post) − d(pre) + 1 (recurrence.h
//       decides which), plus the Delay nodes on the way; it must be at least 1, so a recurrence through
//       more than one group needs Delay nodes on it (one step per extra layer), else it is rejected.
//     * Non-spiking groups (I, LI, CubaLI) output their v; spikes are 0/1. Only Output nodes may follow
//       a non-spiking group (ganglion's spikes carry no value). An Output is computed on the host from
//       the recorded outputs of the groups that reach it, through its linear chain.
//   Every problem is a ConfigError naming the HDF5 path and what was expected; sizes, synapse counts
//   and delays are bounded (ImportLimits) before anything large is allocated.
//
//   NirSession(graph, simulator, inputs, steps) drives a run of `steps` NIR steps: each input port gets
//   an array of steps × its size (values 0 or 1, else a ConfigError naming the port, step and index),
//   injected one step per tick; biases are injected from each group's first tick. ticks() is how long
//   to run (steps + latency). outputs() gives each Output node's values, steps × its size.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "kernels/nir/graph.h"
#include "kernels/nir_neuron.h"
#include "runtime/network.h"
#include "runtime/simulator.h"

namespace ganglion::nir {

struct ImportLimits {
  std::uint64_t max_nodes = 10000;          // after flattening; linear routes between groups: 16 × this
  std::uint64_t max_neurons = 1ULL << 24;
  std::uint64_t max_synapses = 1ULL << 28;  // also bounds every composed map on the way
  std::uint32_t max_delay = 255;            // ticks (the runtime stores delays in 8 bits)
  std::uint64_t max_recorded_values = 1ULL << 28;  // NirSession: steps × outputs recorded
};

struct ImportOptions {
  double dt = 0.0;  // seconds per step, required (NIR files carry none)
  kernels::NirNeuron::Reset reset = kernels::NirNeuron::Reset::kToValue;
  kernels::NirNeuron::Current current = kernels::NirNeuron::Current::kPrevious;
  kernels::NirNeuron::Integration integration = kernels::NirNeuron::Integration::kEuler;
  runtime::CoreLimits core_limits{};
  std::uint64_t seed = 1;
  ImportLimits limits{};
};

using Shape = std::vector<std::int64_t>;

struct MapEntry {
  std::uint32_t out = 0;
  std::uint32_t in = 0;
  std::uint32_t delay = 0;  // extra ticks from Delay nodes
  double weight = 0.0;
};

struct InputPort {
  std::string name;
  Shape shape;
  std::uint64_t size = 0;
  GroupId group = 0;
};

struct OutputSource {
  GroupId group = 0;
  bool spikes = true;          // false: the group's state v
  std::int64_t depth = 0;      // the tick offset of the group's step 0
  std::vector<MapEntry> map;   // group neuron (in) → output element (out)
};

struct OutputPort {
  std::string name;
  Shape shape;
  std::uint64_t size = 0;
  std::vector<OutputSource> sources;
  std::vector<double> bias;  // constant part (Affine/Conv biases on the way), size elements
};

struct BiasInput {
  GroupId group = 0;
  std::vector<float> values;  // per neuron, every tick from start_tick on
  std::int64_t start_tick = 0;
};

struct ImportedGroup {
  std::string node;  // flat node name
  std::string type;  // NIR type
  GroupId group = 0;
  Shape shape;
  std::int64_t depth = 0;
};

struct ImportedGraph {
  std::unique_ptr<runtime::Network> network;
  std::string version;
  std::vector<InputPort> inputs;
  std::vector<OutputPort> outputs;
  std::vector<BiasInput> biases;
  std::vector<ImportedGroup> groups;
  std::int64_t latency = 0;  // ticks from a step's input to its output
};

ImportedGraph import_nir(const NirFile& file, const ImportOptions& options);
// The source an Output node passes on unchanged (one source; element k is its neuron k, weight 1, no
// delay, no bias), or nullptr when the Output is any other sum.
const OutputSource* unchanged_source(const OutputPort& port);
// A bias as constant inputs, one per distinct non-zero value: value → the neurons that take it.
std::map<float, std::vector<std::uint32_t>> neurons_by_value(const BiasInput& bias);
// The same graph added to another network's builder (a circuit's): every group is named
// prefix + "/" + its flat node name, every projection "PRE->POST" with those names, and the group ids
// in the result are the builder's; `network` stays empty. The builder's max_delay must cover the
// graph's synaptic delays (else a ConfigError saying how many ticks it needs); options.core_limits and
// options.seed are the builder's concern and unused.
ImportedGraph import_nir_into(runtime::NetworkBuilder& builder, const std::string& prefix, const NirFile& file,
                              const ImportOptions& options);

class NirSession {
 public:
  // inputs[p]: steps × inputs[p].size values for graph.inputs[p]. Installs hooks; graph and simulator
  // must outlive the session. Injects step 0 at once, so the simulator must be at tick 0.
  NirSession(const ImportedGraph& graph, runtime::Simulator& simulator, std::vector<std::vector<float>> inputs,
             std::int64_t steps, const ImportLimits& limits = {});
  NirSession(const NirSession&) = delete;
  NirSession& operator=(const NirSession&) = delete;

  std::int64_t ticks() const { return steps_ + graph_.latency; }
  // Output port p as steps × size values, row-major.
  std::vector<double> output(std::size_t port) const;

 private:
  // A group whose spikes or state v an Output reads: spikes kept here, tick × neuron; v sampled by a state
  // probe of the simulator's, which across MPI ranks takes each neuron's value from the rank that owns it.
  struct Recorded {
    GroupId group = 0;
    std::vector<double> spikes;                // ticks × size, for a spiking group
    runtime::StateProbe* probe = nullptr;      // every neuron's v each tick, for a state group
  };
  void inject_tick(runtime::Simulator& simulator, std::int64_t tick);
  void record(runtime::IoPhase& phase);
  // Group r's value for neuron `in` at `tick`, 0 for a tick the run did not reach (a stop).
  double recorded_value(const Recorded& r, std::int64_t tick, std::uint32_t in) const;

  const ImportedGraph& graph_;
  std::vector<std::vector<float>> inputs_;
  std::int64_t steps_;
  std::vector<Recorded> recorded_;
};

}  // namespace ganglion::nir
