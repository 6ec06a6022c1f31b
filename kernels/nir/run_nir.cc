#include "kernels/nir/run_nir.h"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <new>
#include <nlohmann/json.hpp>

#include "kernels/builtin_registry.h"
#include "kernels/nir/importer.h"
#include "kernels/nir/npy.h"
#include "runtime/atomic_file.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/run_folder.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"
#include "runtime/workload_metrics.h"

namespace ganglion::nir {
namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;  // the --out folder is busy or another program's
constexpr int kExitRejected = 3;

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

// The arrays for the graph's Input nodes, checked against their shapes.
std::vector<std::vector<float>> load_inputs(const NirRunOptions& o, const ImportedGraph& graph) {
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

int run_nir(const NirRunOptions& o, std::ostream& out, std::ostream& err) {
  const std::vector<std::string> profile_names = o.energy.empty() ? std::vector<std::string>{"loihi"} : o.energy;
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
    for (const auto& name : profile_names) profiles.push_back(runtime::find_energy_profile(name));
  } catch (const ConfigError& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  }
  const bool root = o.ranks == nullptr || o.ranks->rank() == 0;
  try {
    if (root) {
      runtime::open_run_folder(o.out, o.force ? runtime::ExistingFolder::kReplace : runtime::ExistingFolder::kRefuse,
                               false, {"ganglion-run", "nir"});
    }
  } catch (const runtime::RunFolderInUse& e) {
    err << "ganglion-run: " << e.what() << '\n';
    return kExitUsage;
  }
  try {
    const unsigned threads = o.threads != 0 ? o.threads : runtime::auto_thread_count(*graph.network);
    runtime::Simulator simulator(*graph.network, runtime::SimulatorOptions{.threads = threads, .ranks = o.ranks});
    NirSession session(graph, simulator, std::move(inputs), o.ticks);
    runtime::SynapticOperationObserver observer(simulator);
    // SIGINT/SIGTERM: the steps not run stay zero in the outputs, and config.json says where it stopped.
    runtime::stop_at_tick_boundary(simulator);
    const runtime::RunResult result = simulator.run(session.ticks());
    simulator.finish();
    observer.combine_ranks();
    const int stop = runtime::stop_signal_of_the_job(simulator);  // rank 0 reports a stop any rank received
    if (!root) return kExitOk;  // rank 0 writes what the run made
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
        {"energy_profiles", profile_names},
        {"files", files}};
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
