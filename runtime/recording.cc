#include "runtime/recording.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"

namespace ganglion::runtime {
namespace {

// NPY format 1.0: magic, version, little-endian header length, a Python dict literal padded with
// spaces to a multiple of 64 bytes and ended by '\n', then the raw data in C order.
template <class T>
void write_npy_array(const std::filesystem::path& path, std::span<const T> data, std::span<const std::uint64_t> shape,
                     const char* descr) {
  std::uint64_t count = 1;
  std::string dims;  // a Python tuple: "", "5,", "2, 3"
  for (std::size_t k = 0; k < shape.size(); ++k) {
    count *= shape[k];
    dims += (k ? ", " : "") + std::to_string(shape[k]);
  }
  if (shape.size() == 1) dims += ",";
  if (data.size() != count) throw std::logic_error("write_npy: data size does not match its shape");
  std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  const std::size_t preamble = 10;
  const std::size_t total = ((preamble + header.size() + 1 + 63) / 64) * 64;
  header.append(total - preamble - header.size() - 1, ' ');
  header.push_back('\n');
  std::string bytes = "\x93NUMPY";
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(header.size() & 0xff));
  bytes.push_back(static_cast<char>(header.size() >> 8));
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
  write_file_atomically(path, bytes);
}

// Reads a vector of at most `bound` elements, and never more than a checkpoint file could hold.
template <class T>
void read_vector(CheckpointReader& in, std::vector<T>& v, std::uint64_t bound, const std::string& field) {
  const std::uint64_t most = std::min<std::uint64_t>(bound, kCheckpointFileBound.max_bytes / sizeof(T));
  in.vector_bounded(v, static_cast<std::size_t>(most), field);
}

// Ticks in [0, next_tick), strictly ascending.
void check_sample_ticks(const CheckpointReader& in, const std::vector<Tick>& ticks, Tick next_tick,
                        const std::string& field) {
  for (std::size_t s = 0; s < ticks.size(); ++s) {
    if (ticks[s] < 0 || ticks[s] >= next_tick || (s > 0 && ticks[s] <= ticks[s - 1])) {
      in.fail(field, "sample " + std::to_string(s) + " is at tick " + std::to_string(ticks[s]) +
                         ", not after the one before and before tick " + std::to_string(next_tick));
    }
  }
}

}  // namespace

std::string float_text(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(value));
  return text;
}

void write_sidecar(const std::filesystem::path& path, const nlohmann::json& meta) {
  write_file_atomically(path.string() + ".json", meta.dump(2) + "\n");
}

void write_npy(const std::filesystem::path& path, std::span<const std::int64_t> data, std::size_t rows,
               std::size_t columns) {
  const std::uint64_t shape[] = {rows, columns};
  write_npy_array(path, data, std::span<const std::uint64_t>(shape), "<i8");
}

void write_npy(const std::filesystem::path& path, std::span<const double> data, std::size_t rows,
               std::size_t columns) {
  const std::uint64_t shape[] = {rows, columns};
  write_npy_array(path, data, std::span<const std::uint64_t>(shape), "<f8");
}

void write_npy(const std::filesystem::path& path, std::span<const double> data, std::span<const std::uint64_t> shape) {
  write_npy_array(path, data, shape, "<f8");
}

void write_npy(const std::filesystem::path& path, std::span<const float> data, std::size_t rows, std::size_t columns) {
  const std::uint64_t shape[] = {rows, columns};
  write_npy_array(path, data, std::span<const std::uint64_t>(shape), "<f4");
}

void SpikeMonitor::record(Tick tick, std::span<const NeuronId> spikes) {
  if (tick < begin_ || tick >= end_) return;
  const NeuronId first = group_.first_id();
  const NeuronId last = first + static_cast<NeuronId>(group_.size());
  auto lo = std::lower_bound(spikes.begin(), spikes.end(), first);
  auto hi = std::lower_bound(lo, spikes.end(), last);
  for (auto it = lo; it != hi; ++it) spikes_.push_back({tick, *it - first});
}

void SpikeMonitor::save(CheckpointWriter& out) const {
  out.u64(spikes_.size());
  for (const SpikeRecord& r : spikes_) {
    out.i64(r.tick);
    out.u64(r.neuron);
  }
}

void SpikeMonitor::restore(CheckpointReader& in, Tick next_tick, const std::string& field) {
  const std::uint64_t count = in.u64();
  const Tick window = std::max<Tick>(0, std::min(end_, next_tick) - begin_);
  if (count > static_cast<std::uint64_t>(window) * group_.size() || count > kCheckpointFileBound.max_bytes / 16) {
    in.fail(field + ".spikes", std::to_string(count) + " spikes, more than " + std::to_string(group_.size()) +
                                   " neurons can fire in the " + std::to_string(window) + " ticks recorded");
  }
  std::vector<SpikeRecord> spikes(count);
  for (std::uint64_t k = 0; k < count; ++k) {
    const Tick tick = in.i64();
    const std::uint64_t neuron = in.u64();
    if (tick < begin_ || tick >= std::min(end_, next_tick) || neuron >= group_.size() ||
        (k > 0 && (tick < spikes[k - 1].tick || (tick == spikes[k - 1].tick && neuron <= spikes[k - 1].neuron)))) {
      in.fail(field + ".spikes", "spike " + std::to_string(k) + " (tick " + std::to_string(tick) + ", neuron " +
                                     std::to_string(neuron) + ") is out of order or outside the group of " +
                                     std::to_string(group_.size()) + " and the ticks [" + std::to_string(begin_) +
                                     ", " + std::to_string(std::min(end_, next_tick)) + ")");
    }
    spikes[k] = {tick, static_cast<std::uint32_t>(neuron)};
  }
  spikes_ = std::move(spikes);
}

void SpikeMonitor::write_csv(const std::filesystem::path& path) const {
  std::string text = "tick,neuron\n";
  for (const auto& s : spikes_) text += std::to_string(s.tick) + "," + std::to_string(s.neuron) + "\n";
  write_file_atomically(path, text);
  write_sidecar(path, {{"kind", "spikes"},
                       {"group", group_.name()},
                       {"model", std::string(group_.model())},
                       {"size", group_.size()},
                       {"window", {begin_, end_ == std::numeric_limits<Tick>::max() ? -1 : end_}},
                       {"count", spikes_.size()},
                       {"columns", {"tick", "neuron"}},
                       {"format", "csv"}});
}

void SpikeMonitor::write_npy(const std::filesystem::path& path) const {
  std::vector<std::int64_t> data;
  data.reserve(spikes_.size() * 2);
  for (const auto& s : spikes_) {
    data.push_back(s.tick);
    data.push_back(s.neuron);
  }
  runtime::write_npy(path, std::span<const std::int64_t>(data), spikes_.size(), 2);
  write_sidecar(path, {{"kind", "spikes"},
                       {"group", group_.name()},
                       {"model", std::string(group_.model())},
                       {"size", group_.size()},
                       {"window", {begin_, end_ == std::numeric_limits<Tick>::max() ? -1 : end_}},
                       {"count", spikes_.size()},
                       {"columns", {"tick", "neuron"}},
                       {"format", "npy"}});
}

namespace {

class FindField final : public FieldVisitor {
 public:
  explicit FindField(std::string_view name) : name_(name) {}
  void field(std::string_view name, std::vector<float>& v) override { take(name, &v); }
  void field(std::string_view name, std::vector<double>& v) override { take(name, &v); }
  void field(std::string_view name, std::vector<std::int32_t>& v) override { take(name, &v); }
  void field(std::string_view name, std::vector<std::uint8_t>& v) override { take(name, &v); }

  std::variant<std::monostate, std::vector<float>*, std::vector<double>*, std::vector<std::int32_t>*,
               std::vector<std::uint8_t>*>
      found;
  std::vector<std::string> names;

 private:
  template <class V>
  void take(std::string_view name, V* v) {
    names.emplace_back(name);
    if (name == name_) found = v;
  }
  std::string_view name_;
};

}  // namespace

StateProbe::StateProbe(GroupBase& group, std::string field, std::vector<std::uint32_t> neurons)
    : group_(group), field_(std::move(field)), neurons_(std::move(neurons)) {
  FindField finder(field_);
  group_.visit_state(finder);
  const std::string where = "state probe on group '" + group_.name() + "'";
  if (finder.found.index() == 0) {
    std::string known;
    for (const auto& n : finder.names) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(where, "field", "model '" + std::string(group_.model()) + "' has no state field '" + field_ +
                                          "' (it has: " + known + ")");
  }
  std::visit(
      [this](auto v) {
        if constexpr (!std::is_same_v<decltype(v), std::monostate>) ref_ = v;
      },
      finder.found);
  for (auto n : neurons_) {
    if (n >= group_.size()) {
      throw ConfigError(where, "neurons",
                        std::to_string(n) + " is out of range for a group of " + std::to_string(group_.size()));
    }
  }
}

void StateProbe::sample(Tick tick) {
  ticks_.push_back(tick);
  std::visit(
      [this](auto* v) {
        for (auto n : neurons_) values_.push_back(static_cast<double>((*v)[n]));
      },
      ref_);
}

void StateProbe::save(CheckpointWriter& out) const {
  out.vector(ticks_);
  out.vector(values_);
}

void StateProbe::restore(CheckpointReader& in, Tick next_tick, const std::string& field) {
  std::vector<Tick> ticks;
  std::vector<double> values;
  read_vector(in, ticks, static_cast<std::uint64_t>(std::max<Tick>(next_tick, 0)), field + ".ticks");
  check_sample_ticks(in, ticks, next_tick, field + ".ticks");
  read_vector(in, values, ticks.size() * neurons_.size(), field + ".values");
  if (values.size() != ticks.size() * neurons_.size()) {
    in.fail(field + ".values", std::to_string(values.size()) + " values, " +
                                   std::to_string(ticks.size() * neurons_.size()) + " expected (" +
                                   std::to_string(ticks.size()) + " samples of " + std::to_string(neurons_.size()) +
                                   " neurons)");
  }
  ticks_ = std::move(ticks);
  values_ = std::move(values);
}

void StateProbe::write_csv(const std::filesystem::path& path) const {
  std::string text = "tick";
  for (auto n : neurons_) text += "," + field_ + "[" + std::to_string(n) + "]";
  text += "\n";
  char buffer[32];
  for (std::size_t s = 0; s < ticks_.size(); ++s) {
    text += std::to_string(ticks_[s]);
    for (std::size_t k = 0; k < neurons_.size(); ++k) {
      std::snprintf(buffer, sizeof buffer, ",%.17g", values_[s * neurons_.size() + k]);
      text += buffer;
    }
    text += "\n";
  }
  write_file_atomically(path, text);
  write_sidecar(path, {{"kind", "state"},
                       {"group", group_.name()},
                       {"model", std::string(group_.model())},
                       {"field", field_},
                       {"neurons", neurons_},
                       {"samples", ticks_.size()},
                       {"format", "csv"}});
}

void StateProbe::write_npy(const std::filesystem::path& path) const {
  runtime::write_npy(path, std::span<const double>(values_), ticks_.size(), neurons_.size());
  write_sidecar(path, {{"kind", "state"},
                       {"group", group_.name()},
                       {"model", std::string(group_.model())},
                       {"field", field_},
                       {"neurons", neurons_},
                       {"samples", ticks_.size()},
                       {"ticks", ticks_},
                       {"format", "npy"}});
}

WeightMonitor::WeightMonitor(const Network& network, ProjectionId projection, Tick every)
    : network_(network), projection_(projection), every_(every) {
  const Projection& p = network.projections().at(projection);
  if (every <= 0) {
    throw ConfigError("weight recorder on projection '" + p.spec.name + "'", "every",
                      "must be at least 1 tick, got " + std::to_string(every));
  }
  where_ = network.synapse_slots(projection);
}

void WeightMonitor::sample(Tick tick) {
  if (tick % every_ != 0) return;
  ticks_.push_back(tick);
  const std::vector<Core>& cores = network_.cores();
  for (const Network::SynapseSlot& slot : where_) values_.push_back(cores[slot.core].weight[slot.index]);
}

void WeightMonitor::save(CheckpointWriter& out) const {
  out.vector(ticks_);
  out.vector(values_);
}

void WeightMonitor::restore(CheckpointReader& in, Tick next_tick, const std::string& field) {
  std::vector<Tick> ticks;
  std::vector<float> values;
  read_vector(in, ticks, static_cast<std::uint64_t>(std::max<Tick>(next_tick, 0)), field + ".ticks");
  check_sample_ticks(in, ticks, next_tick, field + ".ticks");
  for (const Tick t : ticks) {
    if (t % every_ != 0) in.fail(field + ".ticks", "snapshot at tick " + std::to_string(t) + ", not a multiple of every " + std::to_string(every_));
  }
  read_vector(in, values, ticks.size() * where_.size(), field + ".values");
  if (values.size() != ticks.size() * where_.size()) {
    in.fail(field + ".values", std::to_string(values.size()) + " weights, " +
                                   std::to_string(ticks.size() * where_.size()) + " expected (" +
                                   std::to_string(ticks.size()) + " snapshots of " + std::to_string(where_.size()) +
                                   " synapses)");
  }
  ticks_ = std::move(ticks);
  values_ = std::move(values);
}

nlohmann::json WeightMonitor::sidecar(const char* format) const {
  const Projection& p = network_.projections()[projection_];
  nlohmann::json pre = nlohmann::json::array(), post = nlohmann::json::array();
  for (const auto& ends : network_.synapse_ends(projection_)) {
    pre.push_back(ends.pre);
    post.push_back(ends.post);
  }
  return {{"kind", "weights"},
          {"projection", p.spec.name},
          {"pre_group", network_.group(p.spec.pre).name()},
          {"post_group", network_.group(p.spec.post).name()},
          {"rule", p.rule ? nlohmann::json(std::string(p.rule->name())) : nlohmann::json(nullptr)},
          {"synapses", where_.size()},
          {"every", every_},
          {"snapshots", ticks_.size()},
          {"ticks", ticks_},
          {"pre", std::move(pre)},
          {"post", std::move(post)},
          {"format", format}};
}

void WeightMonitor::write_csv(const std::filesystem::path& path) const {
  std::string text = "tick";
  for (std::size_t s = 0; s < where_.size(); ++s) text += ",w[" + std::to_string(s) + "]";
  text += "\n";
  for (std::size_t k = 0; k < ticks_.size(); ++k) {
    text += std::to_string(ticks_[k]);
    for (std::size_t s = 0; s < where_.size(); ++s) {
      text += ',';
      text += float_text(values_[k * where_.size() + s]);
    }
    text += "\n";
  }
  write_file_atomically(path, text);
  write_sidecar(path, sidecar("csv"));
}

void WeightMonitor::write_npy(const std::filesystem::path& path) const {
  runtime::write_npy(path, std::span<const float>(values_), ticks_.size(), where_.size());
  write_sidecar(path, sidecar("npy"));
}

}  // namespace ganglion::runtime
