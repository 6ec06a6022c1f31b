// ganglion/runtime/recording.h — spike monitors, state probes, and the files they write.
//
// Monitors and probes are filled in the io phase (one thread, after each tick's barrier), so what
// they hold is deterministic. Files are meant for pandas and numpy as they are:
//   spikes CSV   header "tick,neuron", one row per spike, neuron = index within the group
//   spikes NPY   int64 array of shape (n, 2): columns tick, neuron
//   probe CSV    header "tick,<field>[<i>],...", one row per sample
//   probe NPY    float64 array of shape (samples, neurons), plus the ticks in the JSON sidecar
//   sidecar      FILE.json beside each file: group, model, field, neurons, window, count, columns
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <variant>
#include <vector>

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

// Low-level writers, shared by the recorders and the apps.
void write_npy(const std::filesystem::path& path, std::span<const std::int64_t> data, std::size_t rows,
               std::size_t columns);
void write_npy(const std::filesystem::path& path, std::span<const double> data, std::size_t rows,
               std::size_t columns);
// Any shape (C order), e.g. (ticks, *output shape) for a NIR run's outputs.
void write_npy(const std::filesystem::path& path, std::span<const double> data, std::span<const std::uint64_t> shape);

}  // namespace ganglion::runtime
