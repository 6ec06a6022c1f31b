// ganglion/runtime/workload_metrics.h — NeuroBench's workload and static metrics of a network and a run,
// per group, per projection and in total, and their JSON and terminal forms. ganglion-energy's "metrics"
// and ganglion-run's energy.json "metrics" (circuits and NIR graphs) are both made here.
//
// Definitions follow NeuroBench (Yik et al. 2024, "NeuroBench: A Framework for Benchmarking Neuromorphic
// Computing Algorithms and Systems"; the NeuroBench/neurobench harness, docs/metrics/). A projection is a
// NeuroBench connection layer (its |pre| × |post| weight matrix, absent synapses being zeros); a group of a
// neuron model is an activation layer; an input generator group (a Registry generator: poisson, periodic,
// relay, plug-in generators) is the data fed to the network, as NeuroBench's input tensors, so it is a layer's
// input but not an activation layer. Every figure covers one run; NeuroBench divides by the samples, here 1.
//
//   synaptic_operations   per projection, over the ticks run:
//     Dense          ticks × |pre| × |post|: every (pre, post) pair of the dense matrix every tick, zero
//                    activations and zero weights included (hardware that exploits no sparsity)
//     Effective_ACs  delivered spikes × the non-zero weights of their synapses at delivery: NeuroBench's
//                    binarised forward pass. ganglion's projections carry binary spikes only, so every
//                    effective operation is an accumulate
//     Effective_MACs operations with a non-binary activation: always 0 here (reported for the structure)
//     delivered      one per delivered spike per target synapse, zero weights included: the ledger's
//                    synaptic_operations (runtime/energy_ledger.h), which energy profiles price
//                    A spike is delivered the tick after it is emitted, so a run's last-tick spikes are not.
//   activation_sparsity   per group: 1 − spikes / (neurons × ticks); total over the neuron-model groups:
//                    1 − Σ spikes / Σ (neurons × ticks). 0 when there is no activation (no tick, or no such
//                    group), as NeuroBench's.
//   membrane_updates  per neuron-model group: its active updates (Simulator::group_activity), the updates
//                    with input or a state away from rest, which change the membrane (a model may count a
//                    tick it holds the membrane, as PaperLif's refractory ticks); total: their sum. Input
//                    generators have no membrane and report 0.
//   connection_sparsity  per projection: 1 − non-zero weights / (|pre| × |post|), the weights as the run
//                    left them; total: 1 − Σ non-zero / Σ |pre| × |post| (0 without projections).
//   footprint_bytes  per group its state fields; per projection its synapses (9 B), routes (16 B a row),
//                    a ProjectionRows entry (24 B) on each core it reaches and, when it learns, a learned-row
//                    table entry (16 B a row); total = synapse_bytes + neuron_state_bytes, where synapse_bytes
//                    (Network::synapse_bytes) is the projections' bytes plus routing_bytes, the per-neuron
//                    fan-out table shared by all. Accumulator rings and outboxes are the simulator's working
//                    memory, not the model's, and are not included.
//
//   workload_metrics_json(metrics)  the figures as JSON:
//     { neurons, synapses, possible_synapses, ticks,
//       synaptic_operations: { Dense, Effective_MACs, Effective_ACs, delivered },
//       activation_sparsity, membrane_updates, connection_sparsity,
//       footprint_bytes, synapse_bytes, neuron_state_bytes, routing_bytes,
//       groups: [ { name, model, input, neurons, spikes, activation_sparsity, membrane_updates,
//                   footprint_bytes } ],
//       projections: [ { name, pre, post, plastic, synapses, dense_weights, nonzero_weights,
//                        connection_sparsity, synaptic_operations: {…}, footprint_bytes } ] }
//   format_workload_metrics(metrics)  the same for the terminal: the totals, then a row per group and per
//     projection.
//
// SynapticOperationObserver watches a Simulator's io phase: at tick t the spikes of t − 1 have just been
// delivered, with the weights the learn step of t − 1 left, which are the weights it sees then. It counts
// each neuron's delivered spikes, and for plastic projections the non-zero weights of the rows they reached,
// from a row table made once (no allocation per spike); a static projection's effective operations are
// found after the run from its fixed weights. Deterministic: the io phase runs on one thread. Across MPI
// ranks (SimulatorOptions::ranks) a rank holds only its own cores' learned weights, so each counts the rows
// its cores received; combine_ranks(), which every rank calls at the same point once the run is over (after
// Simulator::finish()), sums the counts over the ranks, giving every rank the one-process figures.
// Checkpoints: save(out) writes, into a checkpoint user section being made (runtime/checkpoint_format.h), what
// the observer counted so far and each group's activity (Simulator::group_activity, which a checkpoint does
// not hold) with what a restore carried before; across ranks it is a collective, called at the same point on
// every rank between runs, and sums the plastic counts first, so every rank writes the same. restore(in)
// reads it back after Simulator::load_checkpoint, checking every count against the network (one per neuron,
// projection and group; the last tick's spikes ascending neuron ids); the rank that simulates core 0 holds
// the carried plastic counts, so combine_ranks() still gives the job's totals. carried_activity(g) is group
// g's activity before the restore (zero without one); workload_metrics() adds it to Simulator::group_activity.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "runtime/energy_ledger.h"
#include "runtime/network.h"
#include "runtime/registry.h"
#include "runtime/simulator.h"

namespace ganglion::runtime {

class SynapticOperationObserver {
 public:
  // Adds an output hook; `simulator` must outlive the observer, and run no tick before it is made.
  explicit SynapticOperationObserver(Simulator& simulator);
  SynapticOperationObserver(const SynapticOperationObserver&) = delete;
  SynapticOperationObserver& operator=(const SynapticOperationObserver&) = delete;

  // Per global neuron id: spikes delivered so far.
  const std::vector<std::uint64_t>& delivered_spikes() const { return delivered_; }
  // Per projection: effective (non-zero weight) operations of plastic projections; 0 for static ones.
  const std::vector<std::uint64_t>& plastic_effective_operations() const { return plastic_effective_; }
  // A collective across the simulator's ranks (see above); nothing in one process.
  void combine_ranks();
  void save(CheckpointWriter& out) const;
  void restore(CheckpointReader& in);
  GroupActivity carried_activity(GroupId group) const {
    return carried_activity_.empty() ? GroupActivity{} : carried_activity_.at(group);
  }

 private:
  struct PlasticRow {
    CoreId core;
    std::uint32_t begin, end;  // synapses in Core::weight
    ProjectionId projection;
  };
  void on_io(IoPhase& io);

  Simulator& simulator_;
  const Network& network_;
  std::vector<std::uint32_t> plastic_begin_;  // per neuron + 1: its rows in plastic_rows_
  std::vector<PlasticRow> plastic_rows_;
  std::vector<NeuronId> previous_;            // spikes of the last tick, delivered by the next
  std::vector<std::uint64_t> delivered_;
  std::vector<std::uint64_t> plastic_effective_;
  std::vector<GroupActivity> carried_activity_;  // per group, from a restore; empty without one
};

// NeuroBench's split of synaptic operations, plus the ledger's count (`delivered`).
struct SynapticOperations {
  std::uint64_t dense = 0;
  std::uint64_t effective_macs = 0;
  std::uint64_t effective_acs = 0;
  std::uint64_t delivered = 0;
  SynapticOperations& operator+=(const SynapticOperations& o);
};

struct GroupMetrics {
  std::string name;
  std::string model;
  bool input = false;  // an input generator: not an activation layer
  std::uint64_t neurons = 0;
  std::uint64_t spikes = 0;
  double activation_sparsity = 0.0;
  std::uint64_t membrane_updates = 0;
  std::uint64_t footprint_bytes = 0;
};

struct ProjectionMetrics {
  std::string name;
  std::string pre, post;  // group names
  bool plastic = false;
  std::uint64_t synapses = 0;
  std::uint64_t dense_weights = 0;    // |pre| × |post|
  std::uint64_t nonzero_weights = 0;  // at the end of the run
  double connection_sparsity = 0.0;
  SynapticOperations synaptic_operations{};
  std::uint64_t footprint_bytes = 0;
};

struct WorkloadMetrics {
  std::uint64_t neurons = 0;
  std::uint64_t synapses = 0;
  std::uint64_t possible_synapses = 0;  // Σ |pre| × |post|
  std::uint64_t ticks = 0;
  double activation_sparsity = 0.0;
  std::uint64_t membrane_updates = 0;
  double connection_sparsity = 0.0;
  SynapticOperations synaptic_operations{};
  std::uint64_t synapse_bytes = 0;
  std::uint64_t neuron_state_bytes = 0;
  std::uint64_t routing_bytes = 0;
  std::uint64_t footprint_bytes = 0;
  std::vector<GroupMetrics> groups;            // in group order
  std::vector<ProjectionMetrics> projections;  // in projection order
};

std::uint64_t neuron_state_bytes(Network& network);
// After `simulator` ran its ticks on `network` (from tick 0) with `observer` attached from the start.
// `registry` tells input generators from neuron models (Registry::find_generator by model name).
WorkloadMetrics workload_metrics(Network& network, const Simulator& simulator,
                                 const SynapticOperationObserver& observer, const Registry& registry);
nlohmann::json workload_metrics_json(const WorkloadMetrics& metrics);
std::string format_workload_metrics(const WorkloadMetrics& metrics);

}  // namespace ganglion::runtime
