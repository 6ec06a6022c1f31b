#include "kernels/circuit/session.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "kernels/circuit/circuit.h"
#include "runtime/atomic_file.h"
#include "runtime/recording.h"

namespace ganglion::circuit {
namespace fs = std::filesystem;
namespace {

// Writes what recorders[i] asked for from outputs[i] (a spike monitor or state probe), as .npy or
// .csv, into its file under `dir`, and appends the file to `written`.
template <class Recorder, class Output>
void write_recorded(const fs::path& dir, const std::vector<Recorder>& recorders, const std::vector<Output*>& outputs,
                    std::vector<std::string>& written) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const Recorder& rec = recorders[i];
    const fs::path path = dir / rec.file;
    // The loader kept rec.file inside the folder by name; a symbolic link already in the folder could still
    // lead out of it, so the resolved path is checked too.
    const fs::path root = fs::weakly_canonical(dir);
    const fs::path resolved = fs::weakly_canonical(path);
    if (std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end()).first != root.end()) {
      throw std::runtime_error(path.string() + ": resolves to " + resolved.string() + ", outside the run folder " +
                               root.string());
    }
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    if (rec.npy) {
      outputs[i]->write_npy(path);
    } else {
      outputs[i]->write_csv(path);
    }
    written.push_back(rec.file);
  }
}

// `text` as one CSV field: quoted, with quotes doubled, when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The first field of a session's checkpoint section.
constexpr const char* kSessionTag = "ganglion circuit session 1";

template <class Recorder>
void save_recorders(runtime::CheckpointWriter& out, const std::vector<Recorder*>& recorders) {
  out.u64(recorders.size());
  for (const Recorder* r : recorders) r->save(out);
}

template <class Recorder>
void restore_recorders(runtime::CheckpointReader& in, const std::vector<Recorder*>& recorders, Tick next_tick,
                       const std::string& kind) {
  const std::uint64_t count = in.u64();
  if (count != recorders.size()) {
    in.fail(kind, std::to_string(count) + " stored, the circuit has " + std::to_string(recorders.size()));
  }
  for (std::size_t i = 0; i < recorders.size(); ++i) recorders[i]->restore(in, next_tick, kind + "[" + std::to_string(i) + "]");
}

}  // namespace

CircuitSession::CircuitSession(Circuit& circuit, runtime::Simulator& simulator)
    : circuit_(circuit), simulator_(simulator) {
  runtime::Network& net = simulator.network();
  for (const auto& rec : circuit.spike_recorders) {
    spike_monitors_.push_back(&simulator.add_spike_monitor(net.group_id(rec.group), rec.begin, rec.end));
  }
  for (const auto& rec : circuit.state_recorders) {
    state_probes_.push_back(&simulator.add_state_probe(net.group_id(rec.group), rec.field, rec.neurons));
  }
  for (const auto& rec : circuit.weight_recorders) {
    weight_monitors_.push_back(&simulator.add_weight_monitor(*net.find_projection(rec.connection), rec.every));
  }
  // Modulators: constants once; schedules and events every tick.
  for (const auto& source : circuit.modulator_sources) {
    if (source.kind == ModulatorSource::Kind::kConstant) simulator.set_modulator(source.modulator, source.constant);
    if (source.kind == ModulatorSource::Kind::kSchedule && !source.schedule.empty() && source.schedule.front().first == 0) {
      simulator.set_modulator(source.modulator, source.schedule.front().second);
    }
  }
  // Constant inputs for tick 0 go in before the run; the io phase of t injects those for t+1.
  auto inject_constants = [this](runtime::Simulator& sim, Tick tick) {
    runtime::Network& network = sim.network();
    for (const auto& in : circuit_.constant_inputs) {
      if (tick < in.begin || tick >= in.end) continue;
      const NeuronId first = network.group(in.group).first_id();
      for (std::uint32_t n : in.neurons) sim.inject(first + n, in.value, in.receptor);
    }
  };
  if (simulator.tick() == 0) inject_constants(simulator, 0);
  // The io phase's work, only for a circuit that has some: a hook costs a call every tick (about 2 % of a
  // small CUBA network's run, bench/python_overhead.py).
  const bool per_tick_modulators = std::any_of(circuit.modulator_sources.begin(), circuit.modulator_sources.end(),
                                               [](const ModulatorSource& m) {
                                                 return m.kind == ModulatorSource::Kind::kEvent ||
                                                        m.kind == ModulatorSource::Kind::kSchedule;
                                               });
  if (per_tick_modulators || !circuit.sensors.empty() || !circuit.constant_inputs.empty()) {
    simulator.add_input_hook([this, inject_constants](runtime::IoPhase& io) {
      runtime::Simulator& sim = io.simulator();
      runtime::Network& network = sim.network();
      const Tick next = io.tick() + 1;
      for (const auto& source : circuit_.modulator_sources) {
        if (source.kind == ModulatorSource::Kind::kEvent) {
          double value = 0.0;
          for (const auto& e : io.events()) {
            if (e.kind == source.event && (!source.code || e.code == *source.code)) value += e.value[0];
          }
          io.set_modulator(source.modulator, value);
        } else if (source.kind == ModulatorSource::Kind::kSchedule) {
          // The value for the learn step of tick t is set in the io phase of t.
          double value = sim.modulator(source.modulator);
          for (const auto& [from, v] : source.schedule) {
            if (from <= io.tick()) value = v;
          }
          io.set_modulator(source.modulator, value);
        }
      }
      for (const auto& sensor : circuit_.sensors) {
        for (const auto& e : io.events()) {
          if (e.kind != sensor.event || (sensor.code && e.code != *sensor.code)) continue;
          io.inject(network.group(sensor.group).first_id() + sensor.neuron, sensor.value);
        }
      }
      inject_constants(sim, next);
    });
  }
  if (!circuit.actuators.empty()) {
    simulator.add_output_hook([this](runtime::IoPhase& io) {
      const runtime::Network& network = io.simulator().network();
      for (std::uint32_t b = 0; b < circuit_.actuators.size(); ++b) {
        const auto& binding = circuit_.actuators[b];
        const auto& group = network.group(binding.group);
        const NeuronId first = group.first_id();
        const auto spikes = io.spikes();
        auto it = std::lower_bound(spikes.begin(), spikes.end(), first);
        for (; it != spikes.end() && *it < first + group.size(); ++it) {
          const ActuatorCommand command{io.tick(), b, binding.channels[*it - first]};
          commands_.push_back(command);
          if (callback_) callback_(command);
        }
      }
    });
  }
}

std::vector<std::string> CircuitSession::write_outputs(const fs::path& dir) const {
  std::vector<std::string> written;
  fs::create_directories(dir);
  write_recorded(dir, circuit_.spike_recorders, spike_monitors_, written);
  write_recorded(dir, circuit_.state_recorders, state_probes_, written);
  write_recorded(dir, circuit_.weight_recorders, weight_monitors_, written);
  if (!circuit_.actuators.empty()) {
    std::ofstream out(dir / "actuators.csv");
    out << "tick,binding,channel\n";
    for (const auto& c : commands_) out << c.tick << ',' << circuit_.actuators[c.binding].name << ',' << c.channel << '\n';
    if (!out) throw std::runtime_error("cannot write " + (dir / "actuators.csv").string());
    written.push_back("actuators.csv");
  }
  return written;
}

void CircuitSession::save_state(runtime::CheckpointWriter& out) const {
  out.string(kSessionTag);
  save_recorders(out, spike_monitors_);
  save_recorders(out, state_probes_);
  save_recorders(out, weight_monitors_);
  out.u64(commands_.size());
  for (const ActuatorCommand& c : commands_) {
    out.i64(c.tick);
    out.u64(c.binding);
    out.u64(c.channel);
  }
}

void CircuitSession::restore_state(runtime::CheckpointReader& in) {
  if (in.string() != kSessionTag) in.fail("user", "not a circuit session's section (made by another program?)");
  const Tick next_tick = simulator_.tick();
  restore_recorders(in, spike_monitors_, next_tick, "spike_recorders");
  restore_recorders(in, state_probes_, next_tick, "state_recorders");
  restore_recorders(in, weight_monitors_, next_tick, "weight_recorders");
  const std::uint64_t count = in.u64();
  std::vector<ActuatorCommand> commands;
  for (std::uint64_t k = 0; k < count; ++k) {
    const Tick tick = in.i64();
    const std::uint64_t binding = in.u64();
    const std::uint64_t channel = in.u64();
    const bool known = binding < circuit_.actuators.size() &&
                       std::find(circuit_.actuators[binding].channels.begin(), circuit_.actuators[binding].channels.end(),
                                 channel) != circuit_.actuators[binding].channels.end();
    const bool ordered = commands.empty() || tick > commands.back().tick ||
                         (tick == commands.back().tick && binding >= commands.back().binding);
    if (tick < 0 || tick >= next_tick || !known || !ordered) {
      in.fail("actuator_commands", "command " + std::to_string(k) + " (tick " + std::to_string(tick) + ", binding " +
                                       std::to_string(binding) + ", channel " + std::to_string(channel) +
                                       ") is out of order, after tick " + std::to_string(next_tick - 1) +
                                       " or names no binding's channel");
    }
    commands.push_back({tick, static_cast<std::uint32_t>(binding), static_cast<std::uint32_t>(channel)});
  }
  commands_ = std::move(commands);
}

bool CircuitSession::write_final_weights(const fs::path& dir) const {
  const runtime::Network& network = simulator_.network();
  std::string text = "projection,synapse,pre,post,weight\n";
  nlohmann::json projections = nlohmann::json::array();
  for (ProjectionId p = 0; p < network.projections().size(); ++p) {
    const runtime::Projection& projection = network.projections()[p];
    if (!projection.rule) continue;
    const std::vector<float> weights = network.weights(p);
    const auto ends = network.synapse_ends(p);
    for (std::size_t s = 0; s < weights.size(); ++s) {
      text += csv_field(projection.spec.name) + "," + std::to_string(s) + "," + std::to_string(ends[s].pre) + "," +
              std::to_string(ends[s].post) + "," + runtime::float_text(weights[s]) + "\n";
    }
    projections.push_back({{"name", projection.spec.name},
                           {"pre_group", network.group(projection.spec.pre).name()},
                           {"post_group", network.group(projection.spec.post).name()},
                           {"rule", std::string(projection.rule->name())},
                           {"synapses", weights.size()}});
  }
  if (projections.empty()) return false;
  fs::create_directories(dir);
  const fs::path path = dir / kFinalWeightsFile;
  runtime::write_file_atomically(path, text);
  runtime::write_sidecar(path, {{"kind", "final_weights"},
                                {"tick", simulator_.tick()},
                                {"columns", {"projection", "synapse", "pre", "post", "weight"}},
                                {"projections", std::move(projections)},
                                {"format", "csv"}});
  return true;
}

}  // namespace ganglion::circuit
