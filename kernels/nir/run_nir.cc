#include "kernels/nir/run_nir.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "kernels/builtin_registry.h"
#include "kernels/nir/importer.h"
#include "kernels/nir/npy.h"
#include "runtime/atomic_file.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/integer_flag.h"
#include "runtime/run_folder.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"
#include "runtime/workload_metrics.h"

namespace ganglion::nir {
namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitRejected = 3;

constexpr const char* kUsage = R"(usage: ganglion-run MODEL.nir --dt SECONDS --ticks N --out DIR [options]

Runs a NIR graph file (HDF5, NIR 0.2 to 1.0.7 and later; see docs/nir.md).

required:
  MODEL.nir            the graph
  --dt SECONDS         the time step; NIR files carry none (1e-4 for the NIR paper's graphs)
  --ticks N            NIR steps to run (N >= 1)
  --out DIR            run folder; created if missing, refused (exit 2) if it holds anything
  --force              empty an existing --out folder first (a fresh start)
options:
  --input FILE.npy     the array for the graph's only Input node, shape (N, *shape), values 0/1
  --input NAME=FILE    the array for the Input node NAME (repeatable)
  --threads T|auto     worker threads (default auto: one per 50 000 neurons, at most one per core of the
                       network and of the machine; results are identical at any count)
  --seed S             network seed (default 1)
  --reset MODE         value (default: v = v_reset, NIR >= 1.0.6) or subtract (v = v - v_threshold)
  --current ORDER      previous (default: NIR's reference Euler) or updated (snnTorch, Norse, Lava)
  --integration METHOD euler (default, as NIR's reference) or exact (the ODEs solved over each step,
                       input held; LI, LIF, CubaLI, CubaLIF; not with --current updated)
  --energy PROFILE     energy profile name or path (repeatable; default loihi)
  --quiet              do not print the energy report
exit codes: 0 ok, 1 run failed, 2 usage error, 3 model/input/profile rejected
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  fs::path model;
  double dt = 0.0;
  std::int64_t ticks = 0;
  fs::path out;
  std::vector<std::pair<std::string, fs::path>> inputs;  // name ("" = the only Input), file
  unsigned threads = 0;  // 0: auto (runtime::auto_thread_count)
  std::uint64_t seed = 1;
  kernels::NirNeuron::Reset reset = kernels::NirNeuron::Reset::kToValue;
  kernels::NirNeuron::Current current = kernels::NirNeuron::Current::kPrevious;
  kernels::NirNeuron::Integration integration = kernels::NirNeuron::Integration::kEuler;
  std::vector<std::string> energy;
  bool quiet = false;
  bool force = false;  // --force: empty an existing --out folder instead of refusing it
};

std::uint64_t parse_unsigned(const std::string& flag, const std::string& text, std::uint64_t min, std::uint64_t max) {
  if (const auto value = runtime::parse_integer_flag<std::uint64_t>(text, min, max)) return *value;
  throw UsageError(runtime::integer_flag_message(flag, text, min, max));
}

std::optional<Options> parse(const std::vector<std::string>& args, std::ostream& out) {
  Options o;
  bool have_ticks = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return std::nullopt;
    } else if (a == "--dt") {
      const std::string& text = value();
      std::size_t used = 0;
      try {
        o.dt = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() || !(o.dt > 0.0) || o.dt > 1e6) {
        throw UsageError("--dt expects a positive number of seconds, e.g. 1e-4; got '" + text + "'");
      }
    } else if (a == "--ticks") {
      o.ticks = static_cast<std::int64_t>(parse_unsigned(a, value(), 1, 1ULL << 32));
      have_ticks = true;
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--input") {
      const std::string& spec = value();
      const auto eq = spec.find('=');
      if (eq == 0) throw UsageError("--input expects FILE.npy or NAME=FILE.npy, got '" + spec + "'");
      if (eq == std::string::npos) {
        o.inputs.emplace_back("", spec);
      } else {
        o.inputs.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
      }
    } else if (a == "--threads") {
      const std::string text = value();
      o.threads = text == "auto" ? 0 : static_cast<unsigned>(parse_unsigned(a, text, 1, 256));
    } else if (a == "--seed") {
      o.seed = parse_unsigned(a, value(), 0, static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
    } else if (a == "--reset") {
      const std::string& mode = value();
      const auto reset = kernels::NirNeuron::parse_reset(mode);
      if (!reset) throw UsageError("--reset expects value or subtract, got '" + mode + "'");
      o.reset = *reset;
    } else if (a == "--current") {
      const std::string& order = value();
      const auto current = kernels::NirNeuron::parse_current(order);
      if (!current) throw UsageError("--current expects previous or updated, got '" + order + "'");
      o.current = *current;
    } else if (a == "--integration") {
      const std::string& method = value();
      const auto integration = kernels::NirNeuron::parse_integration(method);
      if (!integration) throw UsageError("--integration expects euler or exact, got '" + method + "'");
      o.integration = *integration;
    } else if (a == "--energy") {
      o.energy.push_back(value());
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--force") {
      o.force = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown flag '" + a + "' (see --help)");
    } else if (o.model.empty()) {
      o.model = a;
    } else {
      throw UsageError("more than one model file given: '" + o.model.string() + "' and '" + a + "'");
    }
  }
  if (o.model.empty()) throw UsageError("no model file given (see --help)");
  if (!(o.dt > 0.0)) throw UsageError("--dt SECONDS is required: NIR files carry no time step");
  if (!have_ticks) throw UsageError("--ticks N is required");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (o.integration == kernels::NirNeuron::Integration::kExact && o.current == kernels::NirNeuron::Current::kUpdated) {
    throw UsageError("--current updated is an Euler order; --integration exact moves the current and v together");
  }
  if (o.energy.empty()) o.energy.push_back("loihi");
  return o;
}

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

// The arrays for the graph's Input nodes, checked against their shapes.
std::vector<std::vector<float>> load_inputs(const Options& o, const ImportedGraph& graph) {
  std::vector<std::vector<float>> arrays(graph.inputs.size());
  std::vector<bool> given(graph.inputs.size(), false);
  for (const auto& [name, file] : o.inputs) {
    std::size_t port = graph.inputs.size();
    if (name.empty()) {
      if (graph.inputs.size() != 1) {
        throw ConfigError("--input " + file.string(), "NAME",
                          "the graph has " + std::to_string(graph.inputs.size()) + " Input nodes; name one as NAME=FILE.npy");
      }
      port = 0;
    } else {
      for (std::size_t p = 0; p < graph.inputs.size(); ++p) {
        if (graph.inputs[p].name == name) port = p;
      }
      if (port == graph.inputs.size()) throw ConfigError("--input " + name + "=" + file.string(), "NAME", "the graph has no Input node '" + name + "'");
    }
    if (given[port]) throw ConfigError("--input " + file.string(), "NAME", "Input '" + graph.inputs[port].name + "' is given twice");
    given[port] = true;
    const NpyArray array = read_npy(file);
    std::vector<std::uint64_t> expected{static_cast<std::uint64_t>(o.ticks)};
    for (auto e : graph.inputs[port].shape) expected.push_back(static_cast<std::uint64_t>(e));
    if (array.shape != expected) {
      throw ConfigError(file.string() + ": shape " + shape_text(array.shape) + "; Input '" + graph.inputs[port].name +
                        "' needs (ticks, *shape) = " + shape_text(expected));
    }
    arrays[port].assign(array.values.begin(), array.values.end());
  }
  for (std::size_t p = 0; p < graph.inputs.size(); ++p) {
    if (!given[p]) throw ConfigError("--input", "NAME", "no array for the Input node '" + graph.inputs[p].name + "'");
  }
  return arrays;
}

void write_json(const fs::path& path, const nlohmann::json& json) { runtime::write_file_atomically(path, json.dump(2) + "\n"); }

}  // namespace

int run_nir_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<Options> options;
  try {
    options = parse(args, out);
  } catch (const UsageError& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitUsage;
  }
  if (!options) return kExitOk;
  const Options& o = *options;
  ImportedGraph graph;
  std::vector<std::vector<float>> inputs;
  std::vector<runtime::EnergyProfile> profiles;
  try {
    ImportOptions import_options;
    import_options.dt = o.dt;
    import_options.reset = o.reset;
    import_options.current = o.current;
    import_options.integration = o.integration;
    import_options.seed = o.seed;
    graph = import_nir(read_nir(o.model), import_options);
    inputs = load_inputs(o, graph);
    for (const auto& name : o.energy) profiles.push_back(runtime::find_energy_profile(name));
  } catch (const ConfigError& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  }
  try {
    runtime::open_run_folder(o.out, o.force ? runtime::ExistingFolder::kReplace : runtime::ExistingFolder::kRefuse,
                             false, {"ganglion-run", "nir"});
  } catch (const runtime::RunFolderInUse& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitUsage;
  }
  try {
    const unsigned threads = o.threads != 0 ? o.threads : runtime::auto_thread_count(*graph.network);
    runtime::Simulator simulator(*graph.network, runtime::SimulatorOptions{threads});
    NirSession session(graph, simulator, std::move(inputs), o.ticks);
    const runtime::SynapticOperationObserver observer(simulator);
    // SIGINT/SIGTERM: the steps not run stay zero in the outputs, and config.json says where it stopped.
    runtime::stop_at_tick_boundary(simulator);
    const runtime::RunResult result = simulator.run(session.ticks());
    simulator.finish();
    std::vector<std::string> files;
    for (std::size_t p = 0; p < graph.outputs.size(); ++p) {
      const OutputPort& port = graph.outputs[p];
      const std::string file = graph.outputs.size() == 1 ? "output.npy" : "output_" + port.name + ".npy";
      std::vector<std::uint64_t> shape{static_cast<std::uint64_t>(o.ticks)};
      for (auto e : port.shape) shape.push_back(static_cast<std::uint64_t>(e));
      write_npy(o.out / file, shape, session.output(p));
      files.push_back(file);
    }
    const runtime::Counts counts = simulator.counts();
    std::vector<runtime::EnergyReport> reports;
    for (const auto& profile : profiles) reports.push_back(runtime::price_counts(counts, profile));
    nlohmann::json energy = runtime::energy_report_json(counts, reports);
    runtime::Registry registry;
    kernels::register_builtin_kernels(registry);
    energy["metrics"] = runtime::workload_metrics_json(
        runtime::workload_metrics(*graph.network, simulator, observer, registry));
    write_json(o.out / "energy.json", energy);
    files.push_back("energy.json");
    files.push_back("config.json");
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& g : graph.groups) {
      groups.push_back({{"node", g.node}, {"type", g.type}, {"shape", g.shape}, {"depth", g.depth},
                        {"neurons", graph.network->group(g.group).size()}, {"model", graph.network->group(g.group).model()}});
    }
    nlohmann::json projections = nlohmann::json::array();
    for (const auto& p : graph.network->projections()) projections.push_back({{"name", p.spec.name}, {"synapses", p.synapse_count}});
    nlohmann::json config = {
        {"ganglion_version", GANGLION_VERSION},
        {"model_file", o.model.string()},
        {"nir_version", graph.version},
        {"options", {{"dt", o.dt}, {"reset", o.reset == kernels::NirNeuron::Reset::kToValue ? "value" : "subtract"},
                     {"current", o.current == kernels::NirNeuron::Current::kPrevious ? "previous" : "updated"},
                     {"integration", kernels::NirNeuron::integration_name(o.integration)}}},
        {"groups", groups},
        {"projections", projections},
        {"synapses", graph.network->synapse_count()},
        {"run", {{"steps", o.ticks}, {"latency_ticks", graph.latency}, {"ticks_run", result.ticks_run},
                 {"seed", o.seed}, {"threads", threads},
                 {"threads_requested", o.threads != 0 ? nlohmann::json(o.threads) : nlohmann::json("auto")}}},
        {"energy_profiles", o.energy},
        {"files", files}};
    const int stop = runtime::stop_signal();
    if (stop != 0) config["run"]["stopped_by"] = runtime::signal_name(stop);
    write_json(o.out / "config.json", config);
    if (stop != 0) {
      err << "ganglion-run: " << runtime::signal_name(stop) << ": stopped after " << result.ticks_run << " of "
          << session.ticks() << " ticks; what they computed is in " << o.out.string() << "\n";
      return runtime::signal_exit_code(stop);
    }
    if (!o.quiet) {
      out << "nir " << o.model.string() << ": " << o.ticks << " steps (" << result.ticks_run << " ticks), " << counts.spikes
          << " spikes, " << counts.synaptic_operations << " synaptic operations\n"
          << runtime::format_energy_report(counts, reports);
    }
  } catch (const ConfigError& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  } catch (const std::bad_alloc&) {
    err << "ganglion-run: run failed: out of memory (the graph's network, inputs or outputs do not fit)\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    err << "ganglion-run: run failed: " << e.what() << '\n';
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace ganglion::nir
