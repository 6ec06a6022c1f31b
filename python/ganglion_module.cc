// ganglion/python/ganglion_module.cc — the `ganglion._ganglion` extension: the C++ runtime seen from Python.
//
// Contract (docs/python.md has the whole API)
//   Network         a built circuit on its Simulator and CircuitSession: load(path, ...) reads a circuit file
//                   through circuit::load_circuit; from_dict(description, ...) builds the same Node tree the
//                   YAML reader makes, so circuit::build_circuit checks it and its errors name the field.
//                   run(ticks) releases the GIL and runs in chunks; between chunks (about every 50 ms of wall
//                   time, and at every progress tick) it takes the GIL back, calls the progress callback and
//                   PyErr_CheckSignals(), so Ctrl-C raises KeyboardInterrupt with the simulator at a tick
//                   boundary. Chunking does not change results: run(a); run(b) is run(a + b) bit for bit.
//                   spikes(), probe(), weights() copy out (the monitors grow while running); state() is a
//                   read-only view of the group's own array, kept alive by the Network.
//                   on_io(callback) calls Python in the io phase of every tick, with the GIL (slower).
//   hexapod_*       the hexapod loop (apps/hexapod) in memory: flags parsed by parse_hexapod_args, so a bad
//                   value is a UsageError naming the flag; the summary is summary.json's keys.
//   Exceptions      ConfigError (ValueError) carries the loader's "FILE:LINE:COL: field 'PATH': ..." message
//                   unchanged; UsageError (ValueError) a flag's; DeviceFault (RuntimeError) a body's.
//   Threads         each Network owns its Simulator; two Networks run from two Python threads at once. One
//                   Network is used by one thread at a time: run() on a running Network is a RuntimeError.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/hexapod/hexapod_bodies.h"
#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_loop.h"
#include "apps/hexapod/hexapod_summary.h"
#include "apps/hexapod/hexapod_sweep.h"
#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/circuit/plugin_loader.h"
#include "kernels/cuba_network.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/recording.h"
#include "runtime/simulator.h"
#if GANGLION_HAVE_NIR
#include "kernels/nir/circuit_graph.h"
#endif

namespace ganglion::python {
namespace {

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;

// About how long a chunk of run() holds the GIL released before it looks for Ctrl-C: short enough to feel
// immediate, long enough that restarting the workers costs nothing measurable. Chunks are sized from the
// last one's pace (no clock read inside the run, no hook per tick); where a run is cut changes nothing in it.
constexpr std::chrono::duration<double> kSignalCheckInterval{0.05};
constexpr Tick kFirstChunk = 256;
constexpr Tick kLargestChunk = Tick{1} << 24;

py::object to_python(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(value.get<bool>());
    case json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(value.get<double>());
    case json::value_t::string: return py::str(value.get<std::string>());
    case json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(to_python(item));
      return list;
    }
    case json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return dict;
    }
    default: return py::none();
  }
}

// A Python value as a circuit Node, located at `file` (no line: it was not read from text). Scalars are
// written as the YAML reader would hold them: floats by repr() (the shortest text that reads back exactly).
class NodeMaker {
 public:
  explicit NodeMaker(std::string file) : file_(std::move(file)) {
    const py::module_ numpy = py::module_::import("numpy");
    numpy_bool_ = numpy.attr("bool_");
    numpy_floating_ = numpy.attr("floating");
    numpy_integer_ = numpy.attr("integer");
  }

  circuit::Node operator()(py::handle value) const {
    circuit::Node node;
    node.location = runtime::SourceLocation{file_, 0, 0};
    if (value.is_none()) return node;
    if (py::isinstance<py::array>(value)) return (*this)(value.attr("tolist")());
    if (py::isinstance<py::dict>(value)) {
      node.kind = circuit::Node::Kind::kMap;
      for (const auto& [key, item] : py::reinterpret_borrow<py::dict>(value)) {
        node.entries.push_back({py::str(key).cast<std::string>(), (*this)(item)});
        node.key_locations.push_back(node.location);
      }
      return node;
    }
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
      node.kind = circuit::Node::Kind::kSequence;
      for (const auto& item : value) node.items.push_back((*this)(item));
      return node;
    }
    node.kind = circuit::Node::Kind::kScalar;
    if (py::isinstance<py::bool_>(value) || py::isinstance(value, numpy_bool_)) {
      node.scalar = value.cast<bool>() ? "true" : "false";
    } else if (py::isinstance<py::float_>(value) || py::isinstance(value, numpy_floating_)) {
      node.scalar = py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    } else if (py::isinstance<py::int_>(value) || py::isinstance(value, numpy_integer_)) {
      node.scalar = py::str(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    } else {
      node.scalar = py::str(value).cast<std::string>();
      node.quoted = true;
    }
    return node;
  }

 private:
  std::string file_;
  py::object numpy_bool_, numpy_floating_, numpy_integer_;
};

// Finds a group's state field by name for a read-only numpy view of it (no copy); `base` keeps the owner alive.
class FieldView final : public runtime::ConstFieldVisitor {
 public:
  FieldView(std::string_view wanted, py::handle base) : wanted_(wanted), base_(base) {}
  void field(std::string_view name, const std::vector<float>& values) override { take(name, values); }
  void field(std::string_view name, const std::vector<double>& values) override { take(name, values); }
  void field(std::string_view name, const std::vector<std::int32_t>& values) override { take(name, values); }
  void field(std::string_view name, const std::vector<std::uint8_t>& values) override { take(name, values); }
  bool found() const { return found_.has_value(); }
  const py::array& array() const { return *found_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  template <class T>
  void take(std::string_view name, const std::vector<T>& values) {
    names_.emplace_back(name);
    if (name != wanted_) return;
    py::array view = py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data(), base_);
    view.attr("setflags")(py::arg("write") = false);
    found_ = std::move(view);
  }
  std::string_view wanted_;
  py::handle base_;
  std::optional<py::array> found_;
  std::vector<std::string> names_;
};

std::vector<runtime::EnergyProfile> find_profiles(const std::vector<std::string>& names) {
  std::vector<runtime::EnergyProfile> profiles;
  for (const auto& name : names) profiles.push_back(runtime::find_energy_profile(name));
  return profiles;
}

// Every spike recorder's (n, 2) int64 array: columns tick, group-local neuron (the NPY recorder's layout).
py::array_t<std::int64_t> spike_array(const runtime::SpikeMonitor& monitor) {
  const auto& spikes = monitor.spikes();
  py::array_t<std::int64_t> array({static_cast<py::ssize_t>(spikes.size()), py::ssize_t{2}});
  auto out = array.mutable_unchecked<2>();
  for (std::size_t i = 0; i < spikes.size(); ++i) {
    out(i, 0) = spikes[i].tick;
    out(i, 1) = spikes[i].neuron;
  }
  return array;
}

// A vector handed to numpy without a copy: numpy owns it through a capsule.
template <class T>
py::array_t<T> adopt(std::vector<T> values) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(owned->size()), owned->data(), free);
}

class Network {
 public:
  struct Options {
    std::vector<std::pair<std::string, std::string>> overrides;
    std::optional<std::uint64_t> seed;
    std::vector<fs::path> plugins;
    std::optional<unsigned> threads;  // nullopt: auto (runtime::auto_thread_count)
    bool plastic = true;
  };

  static std::unique_ptr<Network> load(const fs::path& path, Options options) {
    auto network = std::unique_ptr<Network>(new Network(options));
    network->circuit_ = circuit::load_circuit(path, network->registry_, network->circuit_options(options));
    network->start(options);
    return network;
  }

  static std::unique_ptr<Network> from_dict(const py::dict& description, const std::string& name, Options options) {
    auto network = std::unique_ptr<Network>(new Network(options));
    circuit::Document document;
    document.root = NodeMaker(name)(description);
    if (const circuit::Node* params = document.root.find("params"); params != nullptr) {
      for (const auto& entry : params->entries) document.params[entry.first] = entry.second.scalar;
    }
    network->circuit_ = circuit::build_circuit(std::move(document), network->registry_, network->circuit_options(options));
    network->start(options);
    return network;
  }

  // The CUBA benchmark network of ganglion-cuba (kernels/cuba_network.h), with no recorders: the same network
  // for the same seed and core size, for benchmarks that compare the two.
  static std::unique_ptr<Network> cuba(std::uint64_t seed, std::optional<std::uint32_t> core_size, double scale,
                                       Options options) {
    auto network = std::unique_ptr<Network>(new Network(options));
    kernels::CubaNetworkOptions cuba;
    cuba.seed = seed;
    cuba.scale = scale;
    cuba.limits = kernels::cuba_core_limits(scale, core_size.value_or(kernels::default_cuba_core_size(scale)));
    network->circuit_.name = "cuba";
    network->circuit_.network = std::make_unique<runtime::Network>(kernels::build_cuba_network(cuba));
    network->start(options);
    return network;
  }

  Tick tick() const { return simulator_->tick(); }
  unsigned threads() const { return simulator_->threads(); }
  const circuit::Circuit& circuit() const { return circuit_; }

  Tick run(Tick ticks, const std::function<void(Tick, Tick)>& progress, Tick progress_every) {
    if (ticks < 0) throw py::value_error("run: ticks must be >= 0, got " + std::to_string(ticks));
    if (progress_every < 1) throw py::value_error("run: progress_every must be >= 1");
    begin_run();
    const Tick start = simulator_->tick();
    const Tick end = start + ticks;
    try {
      while (simulator_->tick() < end) {
        const Tick next_progress = (simulator_->tick() / progress_every + 1) * progress_every;
        Tick chunk_end = std::min(end, simulator_->tick() + chunk_);
        if (progress) chunk_end = std::min(chunk_end, next_progress);
        runtime::RunResult result;
        {
          py::gil_scoped_release release;
          const auto began = std::chrono::steady_clock::now();
          const Tick ticks_asked = chunk_end - simulator_->tick();
          result = simulator_->run(ticks_asked);
          const std::chrono::duration<double> took = std::chrono::steady_clock::now() - began;
          // The next chunk lasts about kSignalCheckInterval at this pace, growing at most 4-fold at a time.
          if (ticks_asked == chunk_) {
            const double scale = took.count() > 0.0 ? kSignalCheckInterval / took : 4.0;
            chunk_ = std::clamp(static_cast<Tick>(static_cast<double>(chunk_) * std::min(4.0, scale)), Tick{1},
                                kLargestChunk);
          }
        }
        if (progress && (simulator_->tick() == chunk_end)) progress(simulator_->tick() - start, ticks);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (result.stopped_by_source || user_stop_) break;
      }
    } catch (...) {
      end_run();
      throw;
    }
    end_run();
    return simulator_->tick() - start;
  }

  void finish() {
    check_idle("finish");
    simulator_->finish();
  }

  // (n, 2) int64: tick, group-local neuron; from the first spike recorder of `group`.
  py::array_t<std::int64_t> spikes(const std::string& group) const {
    check_readable();
    const auto& recorders = circuit_.spike_recorders;
    for (std::size_t i = 0; i < recorders.size(); ++i) {
      if (recorders[i].group == group) return spike_array(*session_->spike_monitors()[i]);
    }
    throw ConfigError("circuit '" + circuit_.name + "'", "recorders",
                      "no spike recorder of group '" + group + "' (add {kind: spikes, group: " + group + "})");
  }

  py::array_t<std::uint32_t> last_spikes() const {
    check_readable();
    const auto spikes = simulator_->last_spikes();
    return adopt(std::vector<std::uint32_t>(spikes.begin(), spikes.end()));
  }

  // A state recorder's samples: (ticks, values[sample, neuron]).
  py::tuple probe(const std::string& group, const std::string& field) const {
    check_readable();
    const auto& recorders = circuit_.state_recorders;
    for (std::size_t i = 0; i < recorders.size(); ++i) {
      if (recorders[i].group != group || recorders[i].field != field) continue;
      const runtime::StateProbe& probe = *session_->state_probes()[i];
      auto ticks = adopt(std::vector<std::int64_t>(probe.ticks().begin(), probe.ticks().end()));
      py::array values = adopt(std::vector<double>(probe.values().begin(), probe.values().end()));
      return py::make_tuple(ticks, values.attr("reshape")(probe.ticks().size(), probe.neurons().size()));
    }
    throw ConfigError("circuit '" + circuit_.name + "'", "recorders",
                      "no state recorder of group '" + group + "' field '" + field + "'");
  }

  // A weight recorder's snapshots: (ticks, values[snapshot, synapse id]); from the first recorder of
  // `connection`. A snapshot at tick t holds the weights tick t delivered with, as the CSV ganglion-run writes.
  py::tuple weight_snapshots(const std::string& connection) const {
    check_readable();
    const auto& recorders = circuit_.weight_recorders;
    for (std::size_t i = 0; i < recorders.size(); ++i) {
      if (recorders[i].connection != connection) continue;
      const runtime::WeightMonitor& monitor = *session_->weight_monitors()[i];
      auto ticks = adopt(std::vector<std::int64_t>(monitor.ticks().begin(), monitor.ticks().end()));
      py::array values = adopt(std::vector<float>(monitor.values().begin(), monitor.values().end()));
      return py::make_tuple(ticks, values.attr("reshape")(monitor.ticks().size(), monitor.synapses()));
    }
    throw ConfigError("circuit '" + circuit_.name + "'", "recorders",
                      "no weight recorder of connection '" + connection + "' (add {kind: weights, connection: " +
                          connection + ", every: N})");
  }

  // The group's own array of `field`, read-only, without a copy; `self` keeps the Network alive.
  py::array state(py::object self, const std::string& group, const std::string& field) const {
    check_readable();
    const runtime::GroupBase& g = circuit_.network->group(circuit_.network->group_id(group));
    FieldView view(field, self);
    g.visit_state(view);
    if (!view.found()) {
      std::string known;
      for (const auto& name : view.names()) known += (known.empty() ? "" : ", ") + name;
      throw ConfigError("group '" + group + "'", "field",
                        "'" + field + "' is not a state field of model '" + std::string(g.model()) + "' (it has " +
                            known + ")");
    }
    return view.array();
  }

  // Weights by synapse id; the pending learning step of the last tick is applied first (as ganglion-run does).
  py::array_t<float> weights(const std::string& projection) {
    check_idle("weights");
    simulator_->finish();
    return adopt(circuit_.network->weights(projection_id(projection)));
  }

  py::tuple synapses(const std::string& projection) const {
    check_readable();
    const auto ends = circuit_.network->synapse_ends(projection_id(projection));
    std::vector<std::uint32_t> pre(ends.size()), post(ends.size());
    for (std::size_t i = 0; i < ends.size(); ++i) {
      pre[i] = ends[i].pre;
      post[i] = ends[i].post;
    }
    return py::make_tuple(adopt(std::move(pre)), adopt(std::move(post)));
  }

  void set_weights(const std::string& projection, py::array_t<float, py::array::c_style | py::array::forcecast> weights) {
    check_idle("set_weights");
    simulator_->finish();
    circuit_.network->set_weights(projection_id(projection),
                                  std::vector<float>(weights.data(), weights.data() + weights.size()));
  }

  void set_modulator(const std::string& name, double value) {
    check_readable();
    simulator_->set_modulator(modulator_id(name), value);
  }
  double modulator(const std::string& name) const {
    check_readable();
    return simulator_->modulator(modulator_id(name));
  }

  void inject(const std::string& group, std::uint32_t neuron, float value, std::uint32_t receptor) {
    check_readable();
    const runtime::GroupBase& g = circuit_.network->group(circuit_.network->group_id(group));
    if (neuron >= g.size()) {
      throw ConfigError("group '" + group + "'", "neuron",
                        std::to_string(neuron) + " is out of range [0, " + std::to_string(g.size()) + ")");
    }
    simulator_->inject(g.first_id() + neuron, value, receptor);
  }

  py::object energy(const std::optional<std::vector<std::string>>& profile_names) const {
    check_readable();
    const auto profiles = profile_names ? find_profiles(*profile_names) : profiles_;
    const runtime::Counts counts = simulator_->counts();
    std::vector<runtime::EnergyReport> reports;
    for (const auto& profile : profiles) reports.push_back(runtime::price_counts(counts, profile));
    return to_python(runtime::energy_report_json(counts, reports, simulator_->numerical_warnings()));
  }

  void save_checkpoint(const fs::path& path) const {
    check_idle("save_checkpoint");  // not from the io callback either: a run holds messages in flight apart
    simulator_->save_checkpoint(path);
  }
  void load_checkpoint(const fs::path& path) {
    check_idle("load_checkpoint");
    simulator_->load_checkpoint(path);
  }

  std::vector<std::string> write_outputs(const fs::path& dir) const {
    check_readable();
    fs::create_directories(dir);
    return session_->write_outputs(dir);
  }

  py::list groups() const {
    py::list list;
    const runtime::Network& net = *circuit_.network;
    for (GroupId g = 0; g < net.group_count(); ++g) {
      const auto& group = net.group(g);
      py::dict entry;
      entry["name"] = group.name();
      entry["model"] = std::string(group.model());
      entry["size"] = group.size();
      entry["first"] = group.first_id();
      list.append(entry);
    }
    return list;
  }
  std::vector<std::string> projections() const {
    std::vector<std::string> names;
    for (const auto& p : circuit_.network->projections()) names.push_back(p.spec.name);
    return names;
  }
  std::vector<std::string> modulators() const { return circuit_.network->modulator_names(); }

  // callback(tick, spikes) in the io phase of every tick; spikes are global ids. Returning True stops the
  // run after this tick. One callback per Network; None removes it.
  void on_io(std::function<py::object(Tick, py::array_t<std::uint32_t>)> callback) {
    check_idle("on_io");
    io_callback_ = std::move(callback);
    // The hook goes in with the first callback (between runs), so a run without one has no call per tick.
    if (io_callback_ && !io_hook_added_) {
      simulator_->add_input_hook([this](runtime::IoPhase& phase) { io_phase(phase); });
      io_hook_added_ = true;
    }
  }

 private:
  explicit Network(const Options& options) {
    kernels::register_builtin_kernels(registry_);
#if GANGLION_HAVE_NIR
    nir::register_nir_graph_format(registry_);  // groups `graph: FILE.nir`
#endif
    for (const auto& path : options.plugins) circuit::load_plugin(path, registry_);
  }

  circuit::CircuitOptions circuit_options(const Options& options) const {
    circuit::CircuitOptions copts;
    copts.document.overrides = options.overrides;
    copts.seed = options.seed;
    copts.plastic = options.plastic;
    return copts;
  }

  void start(const Options& options) {
    profiles_ = find_profiles(circuit_.energy_profiles);
    const unsigned threads = options.threads ? *options.threads : runtime::auto_thread_count(*circuit_.network);
    simulator_ = std::make_unique<runtime::Simulator>(*circuit_.network, runtime::SimulatorOptions{threads});
    session_ = std::make_unique<circuit::CircuitSession>(circuit_, *simulator_);
  }

  void io_phase(runtime::IoPhase& phase) {
    if (io_callback_) {
      py::gil_scoped_acquire acquire;
      in_hook_ = true;
      struct Leave {
        std::atomic<bool>& flag;
        ~Leave() { flag = false; }
      } leave{in_hook_};
      const auto spikes = phase.spikes();
      const py::object stop = io_callback_(phase.tick(), adopt(std::vector<std::uint32_t>(spikes.begin(), spikes.end())));
      if (!stop.is_none() && stop.cast<bool>()) {
        user_stop_ = true;
        phase.request_stop();
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  void begin_run() {
    bool expected = false;
    if (!running_.compare_exchange_strong(expected, true)) {
      throw std::runtime_error("run: this Network is already running (from another thread or from its io callback)");
    }
    user_stop_ = false;
  }
  void end_run() { running_ = false; }

  void check_idle(const char* what) const {
    if (running_) throw std::runtime_error(std::string(what) + ": not while this Network runs");
  }
  // Reading (and inject/set_modulator) is allowed between runs and from the io callback.
  void check_readable() const {
    if (running_ && !in_hook_) throw std::runtime_error("not while this Network runs, except from its io callback");
  }

  ProjectionId projection_id(const std::string& name) const {
    if (const auto id = circuit_.network->find_projection(name)) return *id;
    std::string known;
    for (const auto& p : circuit_.network->projections()) known += (known.empty() ? "" : ", ") + p.spec.name;
    throw ConfigError("circuit '" + circuit_.name + "'", "projection", "no projection '" + name + "' (it has " + known + ")");
  }
  runtime::ModulatorId modulator_id(const std::string& name) const {
    if (const auto id = circuit_.network->find_modulator(name)) return *id;
    throw ConfigError("circuit '" + circuit_.name + "'", "modulator", "no modulator '" + name + "'");
  }

  runtime::Registry registry_;  // first: the circuit's factories (plug-ins among them) outlive it
  circuit::Circuit circuit_;
  std::vector<runtime::EnergyProfile> profiles_;
  std::unique_ptr<runtime::Simulator> simulator_;
  std::unique_ptr<circuit::CircuitSession> session_;
  std::function<py::object(Tick, py::array_t<std::uint32_t>)> io_callback_;
  std::atomic<bool> running_{false};
  std::atomic<bool> in_hook_{false};
  // Written before each chunk (GIL released, no run in progress) and read in the io phase of that chunk.
  Tick chunk_ = kFirstChunk;  // ticks per GIL-released chunk of run()
  bool io_hook_added_ = false;
  bool user_stop_ = false;  // the io callback asked to stop (written in the io phase, read after the chunk)
};

// ---- the hexapod loop ---------------------------------------------------------------------------------

apps::hexapod::HexapodCommand parse_command(const std::string& subcommand, const std::vector<std::string>& flags) {
  std::vector<std::string> args{subcommand};
  args.insert(args.end(), flags.begin(), flags.end());
  apps::hexapod::HexapodCommand command = apps::hexapod::parse_hexapod_args(args);
  // What writes or reads run folders, records video or drives hardware stays with ganglion-hexapod.
  const auto refuse = [](bool given, const std::string& what) {
    if (given) throw cli::UsageError(what + " is for ganglion-hexapod; the Python module runs in memory");
  };
  refuse(!command.out.empty(), "--out");
  refuse(!command.resume.empty(), "--resume");
  refuse(!command.gait.empty(), "--gait");
  refuse(!command.record.empty() || !command.frames.empty(), "--record/--frames");
  refuse(command.run.body == "robot" || command.fake_bus, "--body robot");
  refuse(!command.runs.empty(), "--runs");
  refuse(!command.serve.empty(), "--serve (the dashboard)");
  refuse(command.progress_every != 0, "--progress-every (give progress= instead)");
  return command;
}

py::object hexapod_run(const std::string& subcommand, const std::vector<std::string>& flags,
                       const std::optional<std::vector<std::vector<float>>>& initial_weights,
                       const std::function<void(Tick, Tick)>& progress, Tick progress_every) {
  using namespace apps::hexapod;
  const HexapodCommand command = parse_command(subcommand, flags);
  const auto profiles = default_profiles(command.data_directory);
  HexapodRunConfig config = command.run;
  std::optional<HexapodLoop> loop_storage;
  double body_start_seconds = 0.0;
  {
    py::gil_scoped_release release;
    PreparedBody prepared = prepare_body(config.body, config.seed, config.calibrate, config.randomize);
    apply_calibration(config, prepared);
    body_start_seconds = body_seconds(*prepared.body);
    loop_storage.emplace(config, std::move(prepared.body));
  }
  HexapodLoop& loop = *loop_storage;
  if (initial_weights) {
    loop.set_weight_matrix(*initial_weights);
  } else if (!command.weights.empty()) {
    loop.set_weight_matrix(read_weights_csv(command.weights));
  }
  while (loop.tick() < config.ticks) {
    const Tick chunk_end = std::min<Tick>(config.ticks, (loop.tick() / progress_every + 1) * progress_every);
    {
      py::gil_scoped_release release;
      loop.run(chunk_end - loop.tick());
    }
    if (progress) progress(loop.tick(), config.ticks);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  RunOutcome outcome;
  json summary;
  {
    py::gil_scoped_release release;
    outcome = loop.finish();
    summary = run_summary_json(config, outcome, profiles, loop.body(), body_start_seconds);
  }
  py::dict result(to_python(summary));
  const auto matrix = loop.weight_matrix();
  py::array_t<float> weights({static_cast<py::ssize_t>(matrix.size()), static_cast<py::ssize_t>(matrix.at(0).size())});
  auto out = weights.mutable_unchecked<2>();
  for (std::size_t i = 0; i < matrix.size(); ++i) {
    for (std::size_t j = 0; j < matrix[i].size(); ++j) out(i, j) = matrix[i][j];
  }
  result["weights"] = weights;
  return result;
}

py::object hexapod_sweep(const std::vector<std::string>& flags, const std::function<void(std::size_t, std::size_t)>& progress) {
  using namespace apps::hexapod;
  const HexapodCommand command = parse_command("sweep", flags);
  const auto profiles = default_profiles(command.data_directory);
  std::vector<SweepRun> runs;
  json summary;
  {
    py::gil_scoped_release release;
    std::function<void(std::size_t, std::size_t)> report;
    if (progress) {
      report = [&](std::size_t done, std::size_t total) {
        py::gil_scoped_acquire acquire;
        progress(done, total);
      };
    }
    runs = run_sweep(command.sweep, report);
    summary = sweep_summary(command.sweep, runs, profiles);
  }
  py::list rows;
  for (const auto& r : runs) {
    json row = outcome_json(HexapodRunConfig{r.body, r.rule, r.seed}, r.outcome, profiles);
    row["rule"] = rule_label(command.sweep.base.circuit, r.rule);
    row["learning_rate"] = r.learning_rate;
    if (!r.physics.is_null()) row.update(r.physics);
    if (!r.fault.empty()) row["device_fault"] = r.fault;
    rows.append(to_python(row));
  }
  py::dict result(to_python(summary));
  result["per_run"] = rows;
  return result;
}

}  // namespace
}  // namespace ganglion::python

PYBIND11_MODULE(_ganglion, m) {
  using namespace ganglion;
  using namespace ganglion::python;
  namespace fs = std::filesystem;
  namespace py = pybind11;
  m.doc() = "ganglion's C++ runtime (docs/python.md); import it as `ganglion`.";
  m.attr("__version__") = GANGLION_VERSION;

  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<cli::UsageError> usage_error(m, "UsageError", PyExc_ValueError);
  static py::exception<DeviceFault> device_fault(m, "DeviceFault", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const cli::UsageError& e) {
      usage_error(e.what());
    } catch (const DeviceFault& e) {
      device_fault(e.what());
    }
  });

  py::class_<Network>(m, "Network", "A circuit built and ready to run (docs/python.md).")
      .def_static(
          "load",
          [](const fs::path& path, const std::vector<std::pair<std::string, std::string>>& overrides,
             std::optional<std::uint64_t> seed, const std::vector<fs::path>& plugins, std::optional<unsigned> threads,
             bool plastic) {
            return Network::load(path, {overrides, seed, plugins, threads, plastic});
          },
          py::arg("path"), py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{},
          py::arg("seed") = py::none(), py::arg("plugins") = std::vector<fs::path>{}, py::arg("threads") = py::none(),
          py::arg("plastic") = true, "Loads a circuit file (YAML, format ganglion-circuit/1).")
      .def_static(
          "from_dict",
          [](const py::dict& description, const std::string& name, std::optional<std::uint64_t> seed,
             const std::vector<fs::path>& plugins, std::optional<unsigned> threads, bool plastic) {
            return Network::from_dict(description, name, {{}, seed, plugins, threads, plastic});
          },
          py::arg("description"), py::arg("name") = "<python>", py::arg("seed") = py::none(),
          py::arg("plugins") = std::vector<fs::path>{}, py::arg("threads") = py::none(), py::arg("plastic") = true,
          "Builds a circuit from a dict with the keys of a circuit file.")
      .def_static(
          "cuba",
          [](std::uint64_t seed, std::optional<std::uint32_t> core_size, double scale, std::optional<unsigned> threads) {
            return Network::cuba(seed, core_size, scale, {{}, {}, {}, threads, true});
          },
          py::arg("seed") = 1, py::arg("core_size") = py::none(), py::arg("scale") = 1.0, py::arg("threads") = py::none(),
          "The CUBA benchmark network of ganglion-cuba (same seed, scale and core size: the same network); "
          "core_size None is ganglion-cuba's default for the scale.")
      .def_property_readonly("tick", &Network::tick, "The next tick to run.")
      .def_property_readonly("threads", &Network::threads)
      .def_property_readonly("name", [](const Network& n) { return n.circuit().name; })
      .def_property_readonly("groups", &Network::groups)
      .def_property_readonly("projections", &Network::projections)
      .def_property_readonly("modulators", &Network::modulators)
      .def("run", &Network::run, py::arg("ticks"), py::arg("progress") = nullptr, py::arg("progress_every") = 1000,
           "Runs `ticks` ticks with the GIL released; returns the ticks run.")
      .def("finish", &Network::finish)
      .def("spikes", &Network::spikes, py::arg("group"))
      .def("last_spikes", &Network::last_spikes)
      .def("probe", &Network::probe, py::arg("group"), py::arg("field"))
      .def(
          "state", [](py::object self, const std::string& group, const std::string& field) {
            return self.cast<const Network&>().state(self, group, field);
          },
          py::arg("group"), py::arg("field"))
      .def("weight_snapshots", &Network::weight_snapshots, py::arg("connection"))
      .def("weights", &Network::weights, py::arg("projection"))
      .def("synapses", &Network::synapses, py::arg("projection"))
      .def("set_weights", &Network::set_weights, py::arg("projection"), py::arg("weights"))
      .def("set_modulator", &Network::set_modulator, py::arg("name"), py::arg("value"))
      .def("modulator", &Network::modulator, py::arg("name"))
      .def("inject", &Network::inject, py::arg("group"), py::arg("neuron"), py::arg("value"), py::arg("receptor") = 0)
      .def("energy", &Network::energy, py::arg("profiles") = py::none())
      .def("save_checkpoint", &Network::save_checkpoint, py::arg("path"))
      .def("load_checkpoint", &Network::load_checkpoint, py::arg("path"))
      .def("write_outputs", &Network::write_outputs, py::arg("dir"))
      .def("on_io", &Network::on_io, py::arg("callback"));

  m.def("energy_profiles", [] { return runtime::shipped_energy_profile_names(); },
        "The names of the shipped energy profiles.");
  m.def("hexapod_run", &hexapod_run, py::arg("subcommand"), py::arg("flags"), py::arg("weights") = py::none(),
        py::arg("progress") = nullptr, py::arg("progress_every") = 100);
  m.def("hexapod_sweep", &hexapod_sweep, py::arg("flags"), py::arg("progress") = nullptr);
}
