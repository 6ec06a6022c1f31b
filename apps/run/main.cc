// ganglion-run — runs a circuit file (docs/circuits.md) and reports its energy.
// A model file ending in .nir is a NIR graph instead: kernels/nir/run_nir.h has its flags (docs/nir.md).
//
//   ganglion-run CIRCUIT --ticks N --out DIR [--seed S] [--threads T] [--realtime PERIOD]
//                [--plugin PATH]... [--set NAME=VALUE]... [--serve [ADDR:]PORT] [--quiet]
//
// Writes into DIR: what the circuit's recorders name, actuators.csv when it binds actuators,
// final_weights.csv when it has plastic connections (kernels/circuit/session.h), energy.json
// (runtime/energy_report.h, with NeuroBench's "metrics" of runtime/workload_metrics.h), config.json (the
// resolved circuit and the run's flags), and with --serve the dashboard's control token, dashboard_token
// (apps/run/run_dashboard.h).
// Prints the energy report. Exit codes: 0 success; 1 the run failed (I/O, a runtime error);
// 2 usage error (flags); 3 the circuit, a plug-in or an energy profile was rejected.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "apps/run/run_dashboard.h"
#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/circuit/plugin_loader.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/integer_flag.h"
#include "runtime/mpi/mpi_session.h"
#include "runtime/plugin_api.h"
#include "runtime/run_folder.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"
#include "runtime/tick_source.h"
#include "runtime/workload_metrics.h"
#if GANGLION_HAVE_NIR
#include "kernels/nir/circuit_graph.h"
#include "kernels/nir/run_nir.h"
#endif

namespace {

namespace fs = std::filesystem;
using namespace ganglion;

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitRejected = 3;

constexpr const char* kUsage = R"(usage: ganglion-run CIRCUIT --ticks N --out DIR [options]

Runs a ganglion circuit file (format ganglion-circuit/1, see docs/circuits.md).

required:
  CIRCUIT              the circuit file (YAML)
  --ticks N            ticks to run (N >= 1)
  --out DIR            run folder; created if missing, refused (exit 2) if it holds anything.
                       Nothing is written outside it.
options:
  --seed S             network seed (overrides the circuit's network.seed)
  --threads T|auto     worker threads (default auto: one per 50 000 neurons, at most one per core of the
                       network and of the machine; results are identical at any count)
  --realtime PERIOD    pace ticks in real time, e.g. 10ms, 500us, 1s (default: free-running)
  --plugin PATH        load a plug-in shared library first (repeatable)
  --set NAME=VALUE     override a circuit parameter from its params block (repeatable)
  --force              empty an existing --out folder first (a fresh start)
  --serve [ADDR:]PORT  the live dashboard on http://ADDR:PORT/ (loopback unless ADDR is given; port 0 picks
                       a free one): rasters of the recorded groups and the energy ledger; pause, resume and
                       stop with the token in DIR/dashboard_token (docs/dashboard.md)
  --quiet              do not print the energy report
  --help, --version
exit codes: 0 ok, 1 run failed, 2 usage error, 3 circuit/plug-in/profile rejected
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  fs::path circuit;
  std::int64_t ticks = 0;
  fs::path out;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;  // 0: auto (runtime::auto_thread_count)
  std::optional<std::chrono::nanoseconds> realtime;
  std::vector<fs::path> plugins;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool quiet = false;
  bool force = false;  // --force: empty an existing --out folder instead of refusing it
  std::optional<std::string> serve;  // --serve [ADDR:]PORT
};

std::uint64_t parse_unsigned(const std::string& flag, const std::string& text, std::uint64_t min, std::uint64_t max) {
  if (const auto value = runtime::parse_integer_flag<std::uint64_t>(text, min, max)) return *value;
  throw UsageError(runtime::integer_flag_message(flag, text, min, max));
}

std::chrono::nanoseconds parse_period(const std::string& text) {
  struct Unit {
    const char* suffix;
    double ns;
  };
  for (const Unit unit : {Unit{"ns", 1.0}, Unit{"us", 1e3}, Unit{"ms", 1e6}, Unit{"s", 1e9}}) {
    const std::string suffix = unit.suffix;
    if (text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0) {
      const std::string number = text.substr(0, text.size() - suffix.size());
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(number, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == number.size() && used > 0 && value > 0.0 && value * unit.ns <= 3.6e12) {
        return std::chrono::nanoseconds(static_cast<std::int64_t>(value * unit.ns));
      }
      break;
    }
  }
  throw UsageError("--realtime expects a positive period with a unit (ns, us, ms, s), e.g. 10ms; got '" + text + "'");
}

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  bool have_ticks = false;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return std::nullopt;
    } else if (a == "--version") {
      std::cout << "ganglion-run " << GANGLION_VERSION << " (plug-in API " << runtime::kPluginApiVersion << ")\n";
      return std::nullopt;
    } else if (a == "--ticks") {
      o.ticks = static_cast<std::int64_t>(parse_unsigned(a, value(), 1, 1ULL << 40));
      have_ticks = true;
    } else if (a == "--seed") {
      o.seed = parse_unsigned(a, value(), 0, static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
    } else if (a == "--threads") {
      const std::string text = value();
      o.threads = text == "auto" ? 0 : static_cast<unsigned>(parse_unsigned(a, text, 1, 256));
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--realtime") {
      o.realtime = parse_period(value());
    } else if (a == "--plugin") {
      o.plugins.emplace_back(value());
    } else if (a == "--set") {
      const std::string& kv = value();
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--set expects NAME=VALUE, got '" + kv + "'");
      o.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--force") {
      o.force = true;
    } else if (a == "--serve") {
      o.serve = value();
      try {
        apps::dashboard::parse_listen_address(*o.serve);
      } catch (const ConfigError& e) {
        throw UsageError(e.what());
      }
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown flag '" + a + "' (see --help)");
    } else if (o.circuit.empty()) {
      o.circuit = a;
    } else {
      throw UsageError("more than one circuit file given: '" + o.circuit.string() + "' and '" + a + "'");
    }
  }
  if (o.circuit.empty()) throw UsageError("no circuit file given (see --help)");
  if (!have_ticks) throw UsageError("--ticks N is required");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  return o;
}

void write_json(const fs::path& path, const nlohmann::json& json) {
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int run_main(int argc, char** argv, const mpi::Session& mpi) {
  runtime::install_stop_signals();
  const std::vector<std::string> args(argv + 1, argv + argc);
  const bool nir = std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return a.size() > 4 && a[0] != '-' && a.compare(a.size() - 4, 4, ".nir") == 0;
  });
  if (nir && mpi.ranks() > 1) {
    std::cerr << "ganglion-run: NIR graphs are not distributed across MPI ranks yet; run them in one process\n";
    return kExitUsage;
  }
  if (nir) {
#if GANGLION_HAVE_NIR
    return nir::run_nir_command(args, std::cout, std::cerr);
#else
    std::cerr << "ganglion-run: this build has no NIR support (it needs the HDF5 C library, libhdf5-dev)\n";
    return kExitUsage;
#endif
  }
  std::optional<Options> options;
  try {
    options = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "ganglion-run: " << e.what() << '\n';
    return kExitUsage;
  }
  if (!options) return kExitOk;
  const Options& o = *options;

  runtime::Registry registry;
  circuit::Circuit circuit;
  std::vector<runtime::EnergyProfile> profiles;
  nlohmann::json plugins = nlohmann::json::array();
  try {
    kernels::register_builtin_kernels(registry);
#if GANGLION_HAVE_NIR
    nir::register_nir_graph_format(registry);  // groups `graph: FILE.nir`
#endif
    for (const auto& path : o.plugins) {
      const auto info = circuit::load_plugin(path, registry);
      plugins.push_back({{"path", info.path}, {"name", info.name}, {"version", info.plugin_version}});
    }
    circuit::CircuitOptions copts;
    copts.document.overrides = o.overrides;
    copts.seed = o.seed;
    const std::string final_weights = circuit::CircuitSession::kFinalWeightsFile;
    copts.reserved_files = {"config.json", "energy.json", final_weights, final_weights + ".json", "dashboard_token",
                           runtime::kOwnerFile};
    circuit = circuit::load_circuit(o.circuit, registry, copts);
    // The circuit's own `plugins:` are loaded by now; list those --plugin did not name.
    for (const auto& path : circuit.plugins) {
      const std::string key = circuit::plugin_file_key(path);
      const bool listed = std::any_of(o.plugins.begin(), o.plugins.end(),
                                      [&](const fs::path& given) { return circuit::plugin_file_key(given) == key; });
      if (listed) continue;
      const auto info = circuit::load_plugin(path, registry);
      plugins.push_back({{"path", info.path}, {"name", info.name}, {"version", info.plugin_version}, {"from", "circuit"}});
    }
    for (const auto& name : circuit.energy_profiles) profiles.push_back(runtime::find_energy_profile(name));
  } catch (const ConfigError& e) {
    std::cerr << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  }

  try {
    if (mpi.is_root()) runtime::open_run_folder(o.out, o.force ? runtime::ExistingFolder::kReplace : runtime::ExistingFolder::kRefuse,
                             false, {"ganglion-run", "circuit"});
  } catch (const runtime::RunFolderInUse& e) {
    std::cerr << "ganglion-run: " << e.what() << '\n';
    return kExitUsage;
  }
  try {
    const unsigned threads = o.threads != 0 ? o.threads : runtime::auto_thread_count(*circuit.network);
    runtime::Simulator simulator(*circuit.network, runtime::SimulatorOptions{.threads = threads, .ranks = mpi.exchange()});
    circuit::CircuitSession session(circuit, simulator);
    const runtime::SynapticOperationObserver observer(simulator);
    runtime::stop_at_tick_boundary(simulator);  // SIGINT/SIGTERM: the ticks run so far are written, as below
    std::unique_ptr<apps::run::CircuitDashboard> dashboard;
    if (o.serve && mpi.is_root()) {
      try {
        dashboard = std::make_unique<apps::run::CircuitDashboard>(*o.serve, circuit, profiles, o.ticks, o.out,
                                                                  fs::path{}, std::cout);
      } catch (const ConfigError& e) {  // the port is taken, or the page is not installed
        std::cerr << "ganglion-run: " << e.what() << '\n';
        return kExitUsage;
      }
      dashboard->attach(simulator);
    }
    runtime::RunResult result;
    nlohmann::json pacing = {{"mode", "free_running"}};
    if (o.realtime) {
      runtime::RealTimeTickSource source(simulator.io_context(), *o.realtime);
      result = simulator.run(o.ticks, source);
      pacing = {{"mode", "realtime"},
                {"period_ns", o.realtime->count()},
                {"overruns", source.stats().overruns},
                {"missed_periods", source.stats().missed_periods}};
      if (source.stats().overruns > 0) {
        std::cerr << "ganglion-run: " << source.stats().overruns << " tick(s) overran the " << o.realtime->count()
                  << " ns period\n";
      }
    } else {
      result = simulator.run(o.ticks);
    }
    simulator.finish();
    if (!mpi.is_root()) return kExitOk;  // rank 0 writes what the run made
    if (dashboard) dashboard->flush(simulator, runtime::stop_signal() != 0 ? "stopped" : "finished");
    const runtime::Counts counts = simulator.counts();
    std::vector<runtime::EnergyReport> reports;
    for (const auto& profile : profiles) reports.push_back(runtime::price_counts(counts, profile));
    nlohmann::json energy = runtime::energy_report_json(counts, reports);
    energy["metrics"] = runtime::workload_metrics_json(
        runtime::workload_metrics(*circuit.network, simulator, observer, registry));
    write_json(o.out / "energy.json", energy);
    std::vector<std::string> files = session.write_outputs(o.out);
    if (session.write_final_weights(o.out)) files.push_back(circuit::CircuitSession::kFinalWeightsFile);
    files.push_back("energy.json");
    files.push_back("config.json");
    nlohmann::json config = {
        {"ganglion_version", GANGLION_VERSION},
        {"circuit_file", o.circuit.string()},
        {"circuit", circuit.resolved_json()},
        {"parameters", circuit.document.params},
        {"run", {{"ticks_requested", o.ticks}, {"ticks_run", result.ticks_run}, {"seed", circuit.network->config().seed},
                 {"threads", threads}, {"threads_requested", o.threads != 0 ? nlohmann::json(o.threads) : "auto"},
                 {"pacing", pacing}}},
        {"plugins", plugins},
        {"loihi_weights", {{"clipped", circuit.loihi_weights_clipped}, {"truncated", circuit.loihi_weights_truncated}}},
        {"files", files}};
    const int stop = runtime::stop_signal();
    if (stop != 0) config["run"]["stopped_by"] = runtime::signal_name(stop);
    write_json(o.out / "config.json", config);
    if (stop != 0) {
      std::cerr << "ganglion-run: " << runtime::signal_name(stop) << ": stopped after " << result.ticks_run << " of "
                << o.ticks << " ticks; what they recorded is in " << o.out.string() << "\n";
      return runtime::signal_exit_code(stop);
    }
    if (!o.quiet) {
      std::cout << "circuit " << (circuit.name.empty() ? o.circuit.string() : circuit.name) << ": " << result.ticks_run
                << " ticks, " << counts.spikes << " spikes, " << counts.synaptic_operations << " synaptic operations\n"
                << runtime::format_energy_report(counts, reports);
    }
  } catch (const ConfigError& e) {
    std::cerr << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  } catch (const std::bad_alloc&) {
    std::cerr << "ganglion-run: run failed: out of memory (the circuit's network, recorders or run do not fit)\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "ganglion-run: run failed: " << e.what() << '\n';
    return kExitRunFailed;
  }
  return kExitOk;
}

int main(int argc, char** argv) {
  mpi::Session mpi(argc, argv, "ganglion-run");
  return mpi.finish(run_main(argc, argv, mpi));
}
