// ganglion-run — runs a circuit file (docs/circuits.md) and reports its energy.
// A model file ending in .nir is a NIR graph instead: apps/run/nir_command.h has its flags (docs/nir.md).
//
//   ganglion-run CIRCUIT --ticks N --out DIR [--seed S] [--threads T|auto] [--realtime PERIOD]
//                [--plugin PATH]... [--set NAME=VALUE]... [--force] [--serve [ADDR:]PORT] [--quiet]
//
// Writes into DIR: what the circuit's recorders name, actuators.csv when it binds actuators,
// final_weights.csv when it has plastic connections (kernels/circuit/session.h), energy.json
// (runtime/energy_report.h, with NeuroBench's "metrics" of runtime/workload_metrics.h), config.json (the
// resolved circuit and the run's flags), and with --serve the dashboard's control token, dashboard_token
// (apps/run/run_dashboard.h).
// Prints the energy report. Exit codes: 0 success; 1 the run failed (I/O, a runtime error);
// 2 usage error (flags, printed as apps/common/cli.h does, or a busy --out folder); 3 the circuit, a plug-in
// or an energy profile was rejected.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/common/cli.h"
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
#include "apps/run/nir_command.h"
#endif

namespace {

namespace fs = std::filesystem;
using namespace ganglion;

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitRejected = 3;
using cli::kExitUsage;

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

constexpr double kMaxPeriodNs = 3.6e12;  // an hour a tick

// "10ms": a positive number (std::from_chars) with a unit, ns, us, ms or s, at most an hour.
std::optional<std::chrono::nanoseconds> read_period(const std::string& text) {
  struct Unit {
    const char* suffix;
    double ns;
  };
  for (const Unit unit : {Unit{"ns", 1.0}, Unit{"us", 1e3}, Unit{"ms", 1e6}, Unit{"s", 1e9}}) {
    const std::string_view suffix = unit.suffix;
    if (!text.ends_with(suffix) || text.size() == suffix.size()) continue;
    const char* end = text.data() + text.size() - suffix.size();
    double value = 0.0;
    const auto [ptr, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc{} || ptr != end || !(value > 0.0) || value * unit.ns > kMaxPeriodNs) return std::nullopt;
    return std::chrono::nanoseconds(static_cast<std::int64_t>(value * unit.ns));
  }
  return std::nullopt;
}

// --realtime PERIOD, rewritten to its whole nanoseconds.
CLI::Validator period() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = read_period(text);
        if (!value || value->count() == 0) {
          return "expected a positive period with a unit (ns, us, ms, s) of at most 1 hour, e.g. 10ms, got '" + text +
                 "'";
        }
        text = std::to_string(value->count());
        return {};
      },
      "", "");
}

// The flags of a circuit run (the file's header has them); std::nullopt: go on and run, else the exit code.
std::optional<int> parse(const std::vector<std::string>& args, Options& o) {
  CLI::App app("Runs a ganglion circuit file (format ganglion-circuit/1, see docs/circuits.md). A MODEL.nir in "
               "place of the circuit runs a NIR graph instead: ganglion-run MODEL.nir --help has its flags "
               "(docs/nir.md).",
               "ganglion-run");
  app.set_version_flag("--version", std::string("ganglion-run ") + GANGLION_VERSION + " (plug-in API " +
                                        std::to_string(runtime::kPluginApiVersion) + ")");
  std::uint64_t seed = 0;
  std::int64_t realtime_ns = 0;
  std::vector<std::string> plugins, overrides;
  std::string serve;
  app.add_option("CIRCUIT", o.circuit, "the circuit file (YAML)")->required()->type_name("");
  cli::add_integer<std::int64_t>(app, "--ticks", o.ticks, 1, runtime::kMaxTicks, "ticks to run, in [1, 2^40]")
      ->required();
  app.add_option("--out", o.out,
                 "run folder; created if missing, refused (exit 2) if it holds anything. Nothing is written outside it.")
      ->check(cli::not_a_flag())
      ->required()
      ->type_name("DIR");
  CLI::Option* seed_flag =
      cli::add_integer<std::uint64_t>(app, "--seed", seed, 0, std::numeric_limits<std::int64_t>::max(),
                                      "network seed, in [0, 2^63 - 1] (overrides the circuit's network.seed)")
          ->type_name("S");
  cli::add_threads(app, o.threads,
                   "worker threads (default auto: one per 50 000 neurons, at most one per core of the network and of "
                   "the machine; results are identical at any count)");
  CLI::Option* realtime_flag =
      app.add_option("--realtime", realtime_ns,
                     "pace ticks in real time, e.g. 10ms, 500us, 1s; at most 1 hour (default: free-running)")
          ->transform(period())
          ->type_name("PERIOD");
  app.add_option("--plugin", plugins, "load a plug-in shared library first (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->type_name("PATH");
  app.add_option("--set", overrides, "override a circuit parameter from its params block (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::name_value())
      ->type_name("NAME=VALUE");
  app.add_flag("--force", o.force, "empty an existing --out folder first (a fresh start)");
  CLI::Option* serve_flag =
      app.add_option("--serve", serve,
                     "the live dashboard on http://ADDR:PORT/ (loopback unless ADDR is given; port 0 picks a free "
                     "one): rasters of the recorded groups and the energy ledger; pause, resume and stop with the "
                     "token in DIR/dashboard_token (docs/dashboard.md)")
          ->check(cli::not_a_flag())
          ->type_name("[ADDR:]PORT");
  app.add_flag("--quiet", o.quiet, "do not print the energy report");
  app.footer("exit codes: 0 ok, 1 run failed, 2 usage error, 3 circuit/plug-in/profile rejected");
  if (const auto exit = cli::parse_command_line(app, args, std::cout, std::cerr)) return exit;

  if (seed_flag->count() > 0) o.seed = seed;
  if (realtime_flag->count() > 0) o.realtime = std::chrono::nanoseconds(realtime_ns);
  o.plugins.assign(plugins.begin(), plugins.end());
  for (const std::string& kv : overrides) o.overrides.push_back(cli::split_name_value(kv));
  if (serve_flag->count() > 0) {
    try {
      apps::dashboard::parse_listen_address(serve);
    } catch (const ConfigError& e) {
      return cli::report_usage_error(app, e.what(), std::cerr);
    }
    o.serve = serve;
  }
  return std::nullopt;
}

void write_json(const fs::path& path, const nlohmann::json& json) {
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int run_main(int argc, char** argv, const mpi::Session& mpi) {
  runtime::install_stop_signals();
  const std::vector<std::string> args = cli::arguments(argc, argv);
  const bool nir = std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return a.size() > 4 && a[0] != '-' && a.compare(a.size() - 4, 4, ".nir") == 0;
  });
  if (nir && mpi.ranks() > 1) {
    std::cerr << "ganglion-run: NIR graphs are not distributed across MPI ranks yet; run them in one process\n";
    return kExitUsage;
  }
  if (nir) {
#if GANGLION_HAVE_NIR
    return apps::run::run_nir_command(args, std::cout, std::cerr);
#else
    std::cerr << "ganglion-run: this build has no NIR support (it needs the HDF5 C library, libhdf5-dev)\n";
    return kExitUsage;
#endif
  }
  Options o;
  if (const auto exit = parse(args, o)) return *exit;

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
    runtime::SynapticOperationObserver observer(simulator);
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
    observer.combine_ranks();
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
