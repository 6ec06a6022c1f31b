// ganglion-run — runs a circuit file (docs/circuits.md) and reports its energy.
// A model file ending in .nir is a NIR graph instead: apps/run/nir_command.h has its flags (docs/nir.md).
//
//   ganglion-run CIRCUIT --ticks N --out DIR [--seed S] [--threads T|auto] [--realtime PERIOD]
//                [--plugin PATH]... [--set NAME=VALUE]... [--checkpoint-every TICKS] [--force]
//                [--serve [ADDR:]PORT] [--quiet]
//   ganglion-run CIRCUIT --resume DIR [--threads T|auto] [--realtime PERIOD] [--serve [ADDR:]PORT] [--quiet]
//
// Writes into DIR: what the circuit's recorders name, actuators.csv when it binds actuators,
// final_weights.csv when it has plastic connections (kernels/circuit/session.h), energy.json
// (runtime/energy_report.h, with NeuroBench's "metrics" of runtime/workload_metrics.h), config.json (the
// resolved circuit, the run's flags, its run_id and state: running, stopped or finished), and with --serve
// the dashboard's control token, dashboard_token (apps/run/run_dashboard.h).
// Checkpoints. With --checkpoint-every TICKS, config.json is written before the first tick, and
// DIR/checkpoint.bin (Simulator::save_checkpoint, atomic) before it, after every TICKS ticks and when a stop
// (a signal, the dashboard) ends the run early; its user section is CircuitSession::save_state, the recorders' data so
// far, and its identity (RunIdentity) is the seed, a digest of what makes the run's results (the resolved
// circuit, the seed, --ticks and the plug-ins' names and versions) and the run_id. `--resume DIR` takes the
// flags from DIR/config.json, refuses a circuit whose resolved form differs from the one recorded there
// (naming the first field that does), loads the checkpoint (refusing one of another run, naming the field)
// and runs on to the recorded --ticks: the files it writes are byte for byte those of an uninterrupted run,
// config.json aside (its state, and resumed_at, the ticks it resumed at). The user section also carries
// what energy.json's metrics count (SynapticOperationObserver::save). Every rank saves and loads the
// checkpoint (collectives, with one part per rank beside a manifest: runtime/simulator.h); a checkpoint of
// any rank count resumes at any; rank 0 alone writes the other files. A signal on any rank stopped every
// rank, and rank 0 reports it.
// Prints the energy report. Exit codes: 0 success; 1 the run failed (I/O, a runtime error);
// 2 usage error (flags, printed as apps/common/cli.h does, a busy --out folder, or a --resume folder that
// cannot go on); 3 the circuit, a plug-in, an energy profile or a checkpoint was rejected; after a
// SIGINT/SIGTERM stop, 130/143 (runtime/stop_signals.h).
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
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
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
  std::int64_t checkpoint_every = 0;  // 0: no checkpoints
  fs::path resume;                    // --resume DIR, or empty for a new run
};

constexpr const char* kCheckpointFile = "checkpoint.bin";
constexpr const char* kUserSectionTag = "ganglion-run circuit 1";  // the first field of the checkpoint's user section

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
  CLI::Option* ticks_flag =
      cli::add_integer<std::int64_t>(app, "--ticks", o.ticks, 1, runtime::kMaxTicks,
                                     "ticks to run, in [1, 2^40] (required, unless --resume)");
  CLI::Option* out_flag =
      app.add_option("--out", o.out,
                     "run folder (required, unless --resume); created if missing, refused (exit 2) if it holds "
                     "anything. Nothing is written outside it.")
          ->check(cli::not_a_flag())
          ->type_name("DIR");
  CLI::Option* every_flag =
      cli::add_integer<std::int64_t>(app, "--checkpoint-every", o.checkpoint_every, 1, runtime::kMaxTicks,
                                     "save DIR/checkpoint.bin every TICKS ticks, in [1, 2^40], and when a stop ends "
                                     "the run early, so that --resume DIR can go on")
          ->type_name("TICKS");
  CLI::Option* resume_flag =
      app.add_option("--resume", o.resume,
                     "go on with the run in DIR from its checkpoint, to its --ticks, with the flags of "
                     "DIR/config.json; the circuit must be the one it started with")
          ->check(cli::not_a_flag())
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
  CLI::Option* plugin_flag = app.add_option("--plugin", plugins, "load a plug-in shared library first (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->type_name("PATH");
  CLI::Option* set_flag = app.add_option("--set", overrides, "override a circuit parameter from its params block (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::name_value())
      ->type_name("NAME=VALUE");
  CLI::Option* force_flag = app.add_flag("--force", o.force, "empty an existing --out folder first (a fresh start)");
  CLI::Option* serve_flag =
      app.add_option("--serve", serve,
                     "the live dashboard on http://ADDR:PORT/ (loopback unless ADDR is given; port 0 picks a free "
                     "one): rasters of the recorded groups and the energy ledger; pause, resume and stop with the "
                     "token in DIR/dashboard_token (docs/dashboard.md)")
          ->check(cli::not_a_flag())
          ->type_name("[ADDR:]PORT");
  app.add_flag("--quiet", o.quiet, "do not print the energy report");
  // --resume takes these from the run folder's config.json.
  for (CLI::Option* flag : {ticks_flag, out_flag, every_flag, seed_flag, plugin_flag, set_flag, force_flag}) {
    flag->excludes(resume_flag);
  }
  app.footer("exit codes: 0 ok, 1 run failed, 2 usage error, 3 circuit/plug-in/profile/checkpoint rejected, "
             "130/143 stopped by SIGINT/SIGTERM");
  if (const auto exit = cli::parse_command_line(app, args, std::cout, std::cerr)) return exit;
  if (resume_flag->count() == 0) {
    for (const CLI::Option* flag : {ticks_flag, out_flag}) {
      if (flag->count() == 0) {
        return cli::report_usage_error(app, flag->get_name() + " is required (or --resume DIR)", std::cerr);
      }
    }
  }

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
  runtime::write_file_atomically(path, json.dump(2) + "\n");
}

// A resume's refusal of its folder: exit 2, "ganglion-run: --resume DIR: WHAT".
struct FolderCannotGoOn : ConfigError {
  using ConfigError::ConfigError;
};

// config.json's value at `pointer` ("/run/flags/ticks"), as T; a ConfigError naming the file and the field
// ("run.flags.ticks") when it is missing or of another type.
template <class T>
T recorded(const nlohmann::json& config, const std::string& pointer, const fs::path& file) {
  std::string field = pointer.substr(1);
  std::replace(field.begin(), field.end(), '/', '.');
  const nlohmann::json::json_pointer at(pointer);
  if (!config.contains(at)) throw ConfigError(file.string(), field, "missing");
  try {
    return config[at].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(file.string(), field, std::string("has the wrong type (") + config[at].type_name() + ")");
  }
}

// What --resume DIR takes from DIR/config.json: the run's flags into `o`, and the run as it was recorded.
nlohmann::json read_recorded_run(Options& o) {
  const fs::path dir = o.resume;
  try {
    runtime::check_run_folder_owner(dir, "ganglion-run");
  } catch (const runtime::RunFolderInUse& e) {
    throw FolderCannotGoOn(e.what());
  }
  const std::optional<runtime::RunFolderOwner> owner = runtime::run_folder_owner(dir);
  if (owner && owner->command != "circuit") {
    throw FolderCannotGoOn("the folder is a ganglion-run " + owner->command + " run; only circuit runs resume");
  }
  const fs::path file = dir / "config.json";
  if (!fs::exists(file)) throw FolderCannotGoOn("no config.json: not a ganglion-run run folder, or its run never began");
  const nlohmann::json config = runtime::read_bounded_json(file, runtime::kRunConfigFileBound);
  const auto flags = recorded<nlohmann::json>(config, "/run/flags", file);
  recorded<std::string>(config, "/run_id", file);
  if (!recorded<nlohmann::json>(config, "/circuit", file).is_object()) {
    throw ConfigError(file.string(), "circuit", "expected the resolved circuit, an object");
  }
  o.out = dir;
  o.ticks = recorded<std::int64_t>(config, "/run/flags/ticks", file);
  if (o.ticks < 1 || o.ticks > runtime::kMaxTicks) throw ConfigError(file.string(), "run.flags.ticks", "out of range");
  if (!flags.contains("seed") || !flags["seed"].is_null()) o.seed = recorded<std::uint64_t>(config, "/run/flags/seed", file);
  for (const auto& kv : recorded<std::vector<std::string>>(config, "/run/flags/set", file)) {
    if (kv.find('=') == std::string::npos) throw ConfigError(file.string(), "run.flags.set", "'" + kv + "' is not NAME=VALUE");
    o.overrides.push_back(cli::split_name_value(kv));
  }
  for (const auto& path : recorded<std::vector<std::string>>(config, "/run/flags/plugins", file)) o.plugins.emplace_back(path);
  if (!flags.contains("checkpoint_every") || !flags["checkpoint_every"].is_null()) {
    o.checkpoint_every = recorded<std::int64_t>(config, "/run/flags/checkpoint_every", file);
  }
  const auto state = recorded<std::string>(config, "/run/state", file);
  const auto ticks_run = recorded<std::int64_t>(config, "/run/ticks_run", file);
  if (state == "finished") {
    throw FolderCannotGoOn("the run finished its " + std::to_string(ticks_run) + " ticks; there is nothing to resume");
  }
  if (!fs::exists(dir / kCheckpointFile)) {
    const std::string ended = state == "stopped" ? "stopped after " + std::to_string(ticks_run) + " of " +
                                                       std::to_string(o.ticks) + " ticks"
                                                 : "ended";
    throw FolderCannotGoOn(
        "no " + std::string(kCheckpointFile) + " to resume from: the run " + ended +
        (o.checkpoint_every == 0 ? " and made no checkpoints (it ran without --checkpoint-every)"
                                 : " before its first checkpoint (--checkpoint-every " + std::to_string(o.checkpoint_every) + ")") +
        "; start it again with --force --out " + dir.string());
  }
  return config;
}

// The resolved circuit less the paths of the files it was read from: what makes the run's results.
nlohmann::json circuit_content(nlohmann::json resolved) {
  resolved.erase("files");
  return resolved;
}

// Refuses a circuit whose resolved form is not the one the run began with, naming the first field that differs.
void check_same_circuit(const nlohmann::json& recorded, const nlohmann::json& resolved, const Options& o) {
  const nlohmann::json recorded_circuit = circuit_content(recorded), circuit = circuit_content(resolved);
  if (recorded_circuit == circuit) return;
  const nlohmann::json patch = nlohmann::json::diff(recorded_circuit, circuit);
  const std::string pointer = patch.at(0).at("path").get<std::string>();
  const nlohmann::json::json_pointer at(pointer);
  const auto value = [&](const nlohmann::json& j) { return j.contains(at) ? j[at].dump() : std::string("absent"); };
  throw ConfigError(o.circuit.string() + ": not the circuit the run in " + o.resume.string() + " began with (" +
                    (o.resume / "config.json").string() + "): " + pointer + " is " + value(circuit) + ", was " +
                    value(recorded_circuit) + "; resume with that circuit, or start afresh with --force --out " +
                    o.resume.string());
}

// What a checkpoint of this run must carry: what makes its results (runtime/run_folder.h, run_identity).
nlohmann::json identifying(const circuit::Circuit& circuit, const nlohmann::json& plugins, std::int64_t ticks) {
  nlohmann::json names = nlohmann::json::array();
  for (const auto& p : plugins) names.push_back({{"name", p.at("name")}, {"version", p.at("version")}});
  return {{"seed", circuit.network->config().seed}, {"ticks", ticks}, {"circuit", circuit_content(circuit.resolved_json())},
          {"plugins", names}};
}

}  // namespace

int run_main(int argc, char** argv, const mpi::Session& mpi) {
  runtime::install_stop_signals();
  const std::vector<std::string> args = cli::arguments(argc, argv);
  const bool nir = std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return a.size() > 4 && a[0] != '-' && a.compare(a.size() - 4, 4, ".nir") == 0;
  });
  if (nir) {
#if GANGLION_HAVE_NIR
    return apps::run::run_nir_command(args, std::cout, std::cerr, mpi.exchange());
#else
    std::cerr << "ganglion-run: this build has no NIR support (it needs the HDF5 C library, libhdf5-dev)\n";
    return kExitUsage;
#endif
  }
  Options o;
  if (const auto exit = parse(args, o)) return *exit;
  nlohmann::json previous;  // a resumed run's config.json
  if (!o.resume.empty()) {
    try {
      previous = read_recorded_run(o);
    } catch (const ConfigError& e) {  // FolderCannotGoOn too
      std::cerr << "ganglion-run: --resume " << o.resume.string() << ": " << e.what() << '\n';
      return kExitUsage;
    }
  }
  const bool resume = !o.resume.empty();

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
                           runtime::kOwnerFile, kCheckpointFile};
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
    if (resume) check_same_circuit(previous.at("circuit"), circuit.resolved_json(), o);
  } catch (const ConfigError& e) {
    std::cerr << "ganglion-run: " << e.what() << '\n';
    return kExitRejected;
  }

  try {
    if (mpi.is_root() && !resume) {
      runtime::open_run_folder(o.out, o.force ? runtime::ExistingFolder::kReplace : runtime::ExistingFolder::kRefuse,
                               fs::exists(o.out / kCheckpointFile), {"ganglion-run", "circuit"});
    }
    if (mpi.is_root() && resume) runtime::remove_stale_temporaries(o.out);  // what a killed run left half-written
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
    // The run's identity, and config.json as the run goes (rank 0 writes it).
    nlohmann::json identity_json = identifying(circuit, plugins, o.ticks);
    const std::string run_id = resume ? recorded<std::string>(previous, "/run_id", o.out / "config.json")
                                      : runtime::new_run_id(identity_json.dump());
    identity_json["run_id"] = run_id;
    const runtime::RunIdentity identity = runtime::run_identity(identity_json, o.out / "config.json", "ganglion-run");
    nlohmann::json resumed_at = nlohmann::json::array();
  if (resume && previous["run"].contains("resumed_at") && previous["run"]["resumed_at"].is_array()) {
    resumed_at = previous["run"]["resumed_at"];
  }
    const fs::path checkpoint = o.out / kCheckpointFile;
    if (resume) {
      runtime::CheckpointReader user(simulator.load_checkpoint(checkpoint, {identity, o.ticks}), checkpoint.string());
      if (user.string() != kUserSectionTag) user.fail("user", "not a ganglion-run circuit run's section");
      session.restore_state(user);
      observer.restore(user);
      user.finish();
      resumed_at.push_back(simulator.tick());
    }
    nlohmann::json pacing = {{"mode", "free_running"}};
    nlohmann::json plugin_paths = nlohmann::json::array();
    for (const auto& path : o.plugins) plugin_paths.push_back(fs::absolute(path).string());
    std::vector<std::string> files;
    const auto config_json = [&](const char* state) {
      nlohmann::json set = nlohmann::json::array();
      for (const auto& [name, value] : o.overrides) set.push_back(name + "=" + value);
      nlohmann::json config = {
          {"ganglion_version", GANGLION_VERSION},
          {"circuit_file", o.circuit.string()},
          {"circuit", circuit.resolved_json()},
          {"parameters", circuit.document.params},
          {"run_id", run_id},
          {"run", {{"state", state}, {"ticks_requested", o.ticks}, {"ticks_run", simulator.tick()},
                   {"seed", circuit.network->config().seed}, {"threads", threads},
                   {"threads_requested", o.threads != 0 ? nlohmann::json(o.threads) : "auto"}, {"pacing", pacing},
                   {"flags", {{"ticks", o.ticks},
                              {"seed", o.seed ? nlohmann::json(*o.seed) : nlohmann::json()},
                              {"set", set},
                              {"plugins", plugin_paths},
                              {"checkpoint_every", o.checkpoint_every != 0 ? nlohmann::json(o.checkpoint_every)
                                                                           : nlohmann::json()}}}}},
          {"plugins", plugins},
          {"loihi_weights", {{"clipped", circuit.loihi_weights_clipped}, {"truncated", circuit.loihi_weights_truncated}}},
          {"files", files}};
      if (!resumed_at.empty()) config["run"]["resumed_at"] = resumed_at;
      return config;
    };
    // A folder that can resume says what it holds before the first tick.
    if (o.checkpoint_every != 0 && mpi.is_root()) write_json(o.out / "config.json", config_json("running"));
    const auto save_checkpoint = [&] {
      runtime::CheckpointWriter user;
      user.string(kUserSectionTag);
      session.save_state(user);
      observer.save(user);
      simulator.save_checkpoint(checkpoint, user.finish(), identity);
    };
    // A new run's first checkpoint is its tick 0: a job stopped before the first period resumes too, and a
    // build that cannot save (checkpoints across ranks) refuses before the run rather than after TICKS ticks.
    if (o.checkpoint_every != 0 && !resume) save_checkpoint();

    // Runs to the next checkpoint (or the end) at a time; every rank saves the checkpoint at the same tick.
    std::optional<runtime::RealTimeTickSource> source;
    if (o.realtime) source.emplace(simulator.io_context(), *o.realtime);
    bool stopped_early = false;
    while (simulator.tick() < o.ticks) {
      Tick chunk = o.ticks - simulator.tick();
      if (o.checkpoint_every != 0) chunk = std::min(chunk, o.checkpoint_every - simulator.tick() % o.checkpoint_every);
      const Tick end = simulator.tick() + chunk;
      if (source) {
        simulator.run(chunk, *source);
      } else {
        simulator.run(chunk);
      }
      stopped_early = simulator.tick() < end;
      if (o.checkpoint_every != 0 && (stopped_early || simulator.tick() < o.ticks)) {
        save_checkpoint();
      }
      if (stopped_early) break;
    }
    if (source) {
      pacing = {{"mode", "realtime"},
                {"period_ns", o.realtime->count()},
                {"overruns", source->stats().overruns},
                {"missed_periods", source->stats().missed_periods}};
      if (source->stats().overruns > 0) {
        std::cerr << "ganglion-run: " << source->stats().overruns << " tick(s) overran the " << o.realtime->count()
                  << " ns period\n";
      }
    }
    simulator.finish();
    observer.combine_ranks();
    const int stop = runtime::stop_signal_of_the_job(simulator);  // rank 0 reports a stop any rank received
    if (!mpi.is_root()) return kExitOk;  // rank 0 writes what the run made
    if (dashboard) dashboard->flush(simulator, stop != 0 ? "stopped" : "finished");
    const runtime::Counts counts = simulator.counts();
    std::vector<runtime::EnergyReport> reports;
    for (const auto& profile : profiles) reports.push_back(runtime::price_counts(counts, profile));
    nlohmann::json energy = runtime::energy_report_json(counts, reports);
    energy["metrics"] = runtime::workload_metrics_json(
        runtime::workload_metrics(*circuit.network, simulator, observer, registry));
    write_json(o.out / "energy.json", energy);
    files = session.write_outputs(o.out);
    if (session.write_final_weights(o.out)) files.push_back(circuit::CircuitSession::kFinalWeightsFile);
    files.push_back("energy.json");
    files.push_back("config.json");
    nlohmann::json config = config_json(stopped_early ? "stopped" : "finished");
    if (stop != 0) config["run"]["stopped_by"] = runtime::signal_name(stop);
    write_json(o.out / "config.json", config);
    if (stop != 0) {
      std::cerr << "ganglion-run: " << runtime::signal_name(stop) << ": stopped after " << simulator.tick() << " of "
                << o.ticks << " ticks; what they recorded is in " << o.out.string();
      if (o.checkpoint_every != 0) {
        std::cerr << "; go on with: ganglion-run " << o.circuit.string() << " --resume " << o.out.string();
      }
      std::cerr << "\n";
      return runtime::signal_exit_code(stop);
    }
    if (!o.quiet) {
      std::cout << "circuit " << (circuit.name.empty() ? o.circuit.string() : circuit.name) << ": " << simulator.tick()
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
