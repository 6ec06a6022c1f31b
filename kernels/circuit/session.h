// ganglion/kernels/circuit/session.h — runs a built Circuit (kernels/circuit/circuit.h) on a Simulator.
//
// Contract
//   CircuitSession binds a built Circuit to a Simulator: it adds the spike monitors and state probes,
//   injects constant inputs, sets modulators from their sources each tick, turns ingress events into
//   relay input (sensor bindings) and collects actuator commands (actuator bindings). write_outputs()
//   writes what the recorders name into a run folder. spike_monitors(), state_probes() and
//   weight_monitors() are the recorders' data in memory, one per Circuit::spike_recorders,
//   Circuit::state_recorders and Circuit::weight_recorders entry, in the same order (the Python module
//   reads them as numpy arrays). write_final_weights() writes the weights of every plastic projection as
//   they are now (after Simulator::finish(), the last learn step's) into kFinalWeightsFile:
//     header "projection,synapse,pre,post,weight", one row per synapse, projections in connection order,
//     synapses by id, pre and post group-local, weight with 9 significant digits (a float exactly);
//     sidecar kFinalWeightsFile.json: kind "final_weights", tick (the next tick to run), and per
//     projection its name, pre and post groups, rule and synapse count.
//   save_state(out) writes what a checkpoint must carry beside the Simulator's state for write_outputs() to
//   write, after a resume, the files an uninterrupted run writes: every recorder's data and the actuator
//   commands so far, into a checkpoint user section being made (runtime/checkpoint_format.h).
//   restore_state(in) reads it back after Simulator::load_checkpoint: it checks that it was made by a session
//   of the same circuit (a section tag and the number of recorders of each kind) and what each recorder holds
//   (runtime/recording.h, "Checkpoints"), and that every actuator command is before the checkpoint's tick, in
//   order, and names a binding and one of its channels. A refusal is the reader's ConfigError
//   "checkpoint FILE: field 'FIELD': WHAT" (FIELD e.g. spike_recorders[0].spikes, actuator_commands); it may
//   leave the recorders partly restored, so a program that gets one writes no outputs. Under MPI ranks every
//   rank holds the same data (hooks and recorders see the whole network's spikes and the owners' values), so
//   every rank saves the same section.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "runtime/checkpoint_format.h"
#include "runtime/recording.h"
#include "runtime/simulator.h"
#include "runtime/types.h"

namespace ganglion::circuit {

struct Circuit;

struct ActuatorCommand {
  Tick tick;
  std::uint32_t binding;  // index into Circuit::actuators
  std::uint32_t channel;
};

class CircuitSession {
 public:
  // Installs hooks on `simulator`; both must outlive the session.
  CircuitSession(Circuit& circuit, runtime::Simulator& simulator);
  CircuitSession(const CircuitSession&) = delete;
  CircuitSession& operator=(const CircuitSession&) = delete;

  // Actuator commands so far, in (tick, binding, channel) order.
  const std::vector<ActuatorCommand>& actuator_commands() const { return commands_; }
  // Called for every actuator command as it happens (the hexapod drives its servos from this).
  void on_actuator(std::function<void(const ActuatorCommand&)> callback) { callback_ = std::move(callback); }

  // Writes every recorder's file (and actuators.csv when there are actuator bindings) into `dir`;
  // returns the files written, relative to `dir`.
  std::vector<std::string> write_outputs(const std::filesystem::path& dir) const;
  // Returns false, and writes nothing, when the network has no plastic projection.
  bool write_final_weights(const std::filesystem::path& dir) const;
  static constexpr const char* kFinalWeightsFile = "final_weights.csv";

  void save_state(runtime::CheckpointWriter& out) const;
  void restore_state(runtime::CheckpointReader& in);

  const std::vector<runtime::SpikeMonitor*>& spike_monitors() const { return spike_monitors_; }
  const std::vector<runtime::StateProbe*>& state_probes() const { return state_probes_; }
  const std::vector<runtime::WeightMonitor*>& weight_monitors() const { return weight_monitors_; }

 private:
  Circuit& circuit_;
  runtime::Simulator& simulator_;
  std::vector<runtime::SpikeMonitor*> spike_monitors_;
  std::vector<runtime::StateProbe*> state_probes_;
  std::vector<runtime::WeightMonitor*> weight_monitors_;
  std::vector<ActuatorCommand> commands_;
  std::function<void(const ActuatorCommand&)> callback_;
};

}  // namespace ganglion::circuit
