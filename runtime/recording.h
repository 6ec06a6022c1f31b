// ganglion/runtime/recording.h — spike monitors, state probes, and the files they write.
//
// Monitors and probes are filled in the io phase (one thread, after each tick's barrier), so what
// they hold is deterministic. Files are meant for pandas and numpy as they are:
//   spikes CSV   header "tick,neuron", one row per spike, neuron = index within the group
//   spikes NPY   int64 array of shape (n, 2): columns tick, neuron
//   probe CSV    header "tick,<field>[<i>],...", one row per sample
//   probe NPY    float64 array of shape (samples, neurons), plus the ticks in the JSON sidecar
//   weights CSV  header "tick,w[<s>],...", one row per snapshot, s = synapse id within the projection
//   weights NPY  float32 array of shape (snapshots, synapses), plus the ticks in the JSON sidecar
//   sidecar      FILE.json beside each file: group, model, field, neurons, window, count, columns; for
//                weights: projection, pre and post groups, every, snapshots, and each synapse's pre and post
//                (group-local indices, by synapse id)
//
// A weight snapshot labelled tick t is taken in the io phase of t: the weights tick t delivered with, after
// the learn steps of every tick before t (so the snapshot at tick 0 is the initial weights). Final weights,
// after the last learn step, are Network::weights() after Simulator::finish().
//
// Checkpoints. save(out) writes what a monitor or probe holds into a checkpoint's user section
// (runtime/checkpoint_format.h); restore(in, next_tick, field) replaces it with what save() wrote, so a resumed
// run's files are those of an uninterrupted one. restore() checks what it reads against the recorder it
// restores, before it keeps any of it: every tick is below next_tick (the tick the checkpoint resumes at) and
// the ticks are in order (a spike monitor's inside its window, a weight monitor's multiples of its every),
// neurons are inside the group, and there is one value per sample and neuron (or synapse). A refusal is the
// reader's ConfigError, "checkpoint <file>: field '<field>.<part>': <what>".
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "runtime/checkpoint_format.h"
#include "runtime/network.h"
#include "runtime/neuron_model.h"
#include "runtime/types.h"

namespace ganglion::runtime {

struct SpikeRecord {
  Tick tick;
  std::uint32_t neuron;  // index within the group
};

class SpikeMonitor {
 public:
  SpikeMonitor(const GroupBase& group, Tick begin, Tick end) : group_(group), begin_(begin), end_(end) {}

  // Called by the simulator with spikes(t) (global ids, ascending).
  void record(Tick tick, std::span<const NeuronId> spikes);

  const std::vector<SpikeRecord>& spikes() const { return spikes_; }
  const GroupBase& group() const { return group_; }
  void clear() { spikes_.clear(); }
  void save(CheckpointWriter& out) const;
  void restore(CheckpointReader& in, Tick next_tick, const std::string& field);

  void write_csv(const std::filesystem::path& path) const;
  void write_npy(const std::filesystem::path& path) const;

 private:
  const GroupBase& group_;
  Tick begin_, end_;
  std::vector<SpikeRecord> spikes_;
};

class StateProbe {
 public:
  // Throws ConfigError naming the group and field if the field does not exist or a neuron is out of range.
  StateProbe(GroupBase& group, std::string field, std::vector<std::uint32_t> neurons);

  void sample(Tick tick);

  const std::vector<Tick>& ticks() const { return ticks_; }
  // Row-major (sample, neuron).
  const std::vector<double>& values() const { return values_; }
  const std::vector<std::uint32_t>& neurons() const { return neurons_; }
  const std::string& field() const { return field_; }
  void save(CheckpointWriter& out) const;
  void restore(CheckpointReader& in, Tick next_tick, const std::string& field);
  // The last sample's values, one per neuron (empty before the first sample): across MPI ranks the
  // Simulator replaces those of other ranks' neurons with their owners'.
  std::span<double> last_sample() {
    if (ticks_.empty()) return {};
    return std::span<double>(values_).subspan(values_.size() - neurons_.size());
  }

  void write_csv(const std::filesystem::path& path) const;
  void write_npy(const std::filesystem::path& path) const;

 private:
  using FieldRef = std::variant<std::vector<float>*, std::vector<double>*, std::vector<std::int32_t>*,
                                std::vector<std::uint8_t>*>;
  GroupBase& group_;
  std::string field_;
  std::vector<std::uint32_t> neurons_;
  FieldRef ref_;
  std::vector<Tick> ticks_;
  std::vector<double> values_;
};

class WeightMonitor {
 public:
  // Throws ConfigError naming the projection if `every` is 0. Snapshots every synapse of the projection.
  WeightMonitor(const Network& network, ProjectionId projection, Tick every);

  // Called by the simulator in the io phase of each tick; snapshots when tick % every == 0. Copies the
  // weights through a (core, index) table built once, so a snapshot allocates only when the storage grows.
  void sample(Tick tick);

  const std::vector<Tick>& ticks() const { return ticks_; }
  // Row-major (snapshot, synapse id).
  const std::vector<float>& values() const { return values_; }
  std::size_t synapses() const { return where_.size(); }
  ProjectionId projection() const { return projection_; }
  Tick every() const { return every_; }
  void save(CheckpointWriter& out) const;
  void restore(CheckpointReader& in, Tick next_tick, const std::string& field);

  void write_csv(const std::filesystem::path& path) const;
  void write_npy(const std::filesystem::path& path) const;

 private:
  nlohmann::json sidecar(const char* format) const;
  const Network& network_;
  ProjectionId projection_;
  Tick every_;
  std::vector<Network::SynapseSlot> where_;  // by synapse id
  std::vector<Tick> ticks_;
  std::vector<float> values_;
};

// Low-level writers, shared by the recorders and the apps.
void write_npy(const std::filesystem::path& path, std::span<const std::int64_t> data, std::size_t rows,
               std::size_t columns);
void write_npy(const std::filesystem::path& path, std::span<const double> data, std::size_t rows,
               std::size_t columns);
// Any shape (C order), e.g. (ticks, *output shape) for a NIR run's outputs.
void write_npy(const std::filesystem::path& path, std::span<const double> data, std::span<const std::uint64_t> shape);
void write_npy(const std::filesystem::path& path, std::span<const float> data, std::size_t rows, std::size_t columns);
// A float as text that reads back as the same float: "%.9g" (nine significant digits).
std::string float_text(float value);
// Writes `meta` as JSON to PATH.json, the sidecar beside the file at `path`.
void write_sidecar(const std::filesystem::path& path, const nlohmann::json& meta);

}  // namespace ganglion::runtime
