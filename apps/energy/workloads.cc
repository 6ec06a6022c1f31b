#include "apps/energy/workloads.h"

#include <algorithm>
#include <cmath>

#include "apps/energy/random_network.h"
#include "kernels/builtin_registry.h"
#include "kernels/cuba_network.h"
#include "runtime/check.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"

#ifdef GANGLION_ENERGY_HAVE_CIRCUIT
#include "kernels/circuit/circuit.h"
#include "kernels/circuit/plugin_loader.h"
#include "runtime/registry.h"
#endif
#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
#include "apps/hexapod/hexapod_loop.h"
#include "apps/hexapod/hexapod_sweep.h"
#endif
#if GANGLION_HAVE_NIR
#include "kernels/nir/circuit_graph.h"
#endif

namespace ganglion::apps::energy {
namespace {

constexpr Tick kCubaTicks = 10000;    // 1 s at dt 0.1 ms
constexpr Tick kRandomTicks = 100;
constexpr Tick kHexapodTicks = 1000;

std::uint64_t median_of(std::vector<std::uint64_t> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  if (n == 0) return 0;
  if (n % 2 == 1) return v[n / 2];
  return v[n / 2 - 1] / 2 + v[n / 2] / 2 + ((v[n / 2 - 1] % 2 + v[n / 2] % 2) / 2);
}

const runtime::Registry& builtin_registry() {
  static const runtime::Registry registry = [] {
    runtime::Registry r;
    kernels::register_builtin_kernels(r);
    return r;
  }();
  return registry;
}

std::uint64_t order_key(const SeedRun& run) {
  return run.has_learning_outcome ? run.cpg_spikes : run.counts.spikes;
}

// Runs `seeds` simulations of networks from `make(seed)` for `ticks` ticks each.
template <class Make>
void run_seeds(WorkloadResult& result, const WorkloadSpec& spec, Tick ticks, HostMeter& meter, Make make) {
  HostFigures total{};
  for (std::uint64_t s = 0; s < spec.seeds; ++s) {
    const std::uint64_t seed = spec.first_seed + s;
    const double build_start = monotonic_seconds();
    runtime::Network network = make(seed);
    runtime::Simulator simulator(network);
    const runtime::SynapticOperationObserver observer(simulator);
    runtime::stop_at_tick_boundary(simulator);
    result.build_seconds += monotonic_seconds() - build_start;
    meter.start();
    simulator.run(ticks);
    const HostFigures host = meter.stop();
    if (runtime::stop_signal() != 0) return;  // SIGINT/SIGTERM: main prints no report
    total.wall_seconds += host.wall_seconds;
    total.cpu_seconds += host.cpu_seconds;
    total.joules += host.joules;
    total.joules_source = total.joules_source.empty() || total.joules_source == host.joules_source
                              ? host.joules_source
                              : std::string("estimate");
    total.watts = host.watts;
    total.rapl_status = host.rapl_status;
    SeedRun run;
    run.seed = seed;
    run.counts = simulator.counts();
    run.run_counts = run.counts;
    run.metrics = runtime::workload_metrics(network, simulator, observer, builtin_registry());
    result.runs.push_back(run);
    result.median_pool.push_back(result.runs.size() - 1);
  }
  result.host = total;
}

WorkloadResult run_cuba(const WorkloadSpec& spec, HostMeter& meter) {
  WorkloadResult result;
  result.kind = "cuba";
  result.name = "cuba";
  const std::uint64_t size = spec.size.value_or(4000);
  if (size < 5) throw ConfigError("workload cuba", "size", "must be at least 5 neurons, got " + std::to_string(size));
  result.ticks = spec.ticks.value_or(kCubaTicks);
  kernels::CubaNetworkOptions options;
  options.scale = static_cast<double>(size) / 4000.0;
  if (size > 4000) {
    options.limits = {static_cast<std::uint32_t>(std::max<std::uint64_t>(800, (size + 15) / 16)), 0, 0};
  }
  result.description = "CUBA benchmark (Brette et al. 2007, benchmark 2): " + std::to_string(size) +
                       " current-based LIF neurons, 80% excitatory, in-degree 80, dt 0.1 ms";
  result.parameters = {{"neurons", size}, {"scale", options.scale}, {"ticks", result.ticks},
                       {"dt_ms", options.neuron.dt_ms}, {"compartments_per_core", options.limits.compartments}};
  run_seeds(result, spec, result.ticks, meter, [&](std::uint64_t seed) {
    auto o = options;
    o.seed = seed;
    return kernels::build_cuba_network(o);
  });
  return result;
}

WorkloadResult run_random(const WorkloadSpec& spec, std::uint64_t size, HostMeter& meter) {
  WorkloadResult result;
  result.kind = "random";
  result.name = "random-" + std::to_string(size);
  result.ticks = spec.ticks.value_or(kRandomTicks);
  RandomNetworkOptions options;
  options.neurons = size;
  options.activity = spec.activity;
  options.fan_out = std::min<double>(options.fan_out, static_cast<double>(size - size / 2 - 1));
  result.description = "random sparse network: " + std::to_string(size) + " neurons (half Poisson sources, half LIF), " +
                       "activity " + std::to_string(spec.activity) + ", expected fan-out " +
                       std::to_string(static_cast<long long>(options.fan_out));
  result.parameters = {{"neurons", size},          {"activity", spec.activity},
                       {"fan_out", options.fan_out}, {"ticks", result.ticks},
                       {"compartments_per_core", options.compartments}};
  run_seeds(result, spec, result.ticks, meter, [&](std::uint64_t seed) {
    auto o = options;
    o.seed = seed;
    return build_random_network(o);
  });
  return result;
}

#ifdef GANGLION_ENERGY_HAVE_CIRCUIT
constexpr Tick kCircuitTicks = 1000;

WorkloadResult run_circuit(const WorkloadSpec& spec, HostMeter& meter) {
  WorkloadResult result;
  result.kind = "circuit";
  result.name = "circuit:" + spec.circuit_file.string();
  result.ticks = spec.ticks.value_or(kCircuitTicks);
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
#if GANGLION_HAVE_NIR
  nir::register_nir_graph_format(registry);  // groups `graph: FILE.nir`
#endif
  for (const auto& plugin : spec.plugins) circuit::load_plugin(plugin, registry);
  HostFigures total{};
  for (std::uint64_t s = 0; s < spec.seeds; ++s) {
    // One seed keeps the file's own network seed; several run seeds first_seed.. in its place.
    circuit::CircuitOptions options;
    if (spec.seeds > 1) options.seed = spec.first_seed + s;
    const double build_start = monotonic_seconds();
    circuit::Circuit c = circuit::load_circuit(spec.circuit_file, registry, options);
    runtime::Simulator simulator(*c.network);
    circuit::CircuitSession session(c, simulator);
    const runtime::SynapticOperationObserver observer(simulator);
    runtime::stop_at_tick_boundary(simulator);
    result.build_seconds += monotonic_seconds() - build_start;
    if (s == 0) {
      result.description = "circuit " + (c.name.empty() ? spec.circuit_file.filename().string() : c.name) +
                           (c.description.empty() ? std::string() : ": " + c.description);
      result.parameters = {{"file", spec.circuit_file.string()}, {"ticks", result.ticks},
                           {"seed_override", spec.seeds > 1}};
    }
    meter.start();
    simulator.run(result.ticks);
    const HostFigures host = meter.stop();
    if (runtime::stop_signal() != 0) return result;  // SIGINT/SIGTERM: main prints no report
    total.wall_seconds += host.wall_seconds;
    total.cpu_seconds += host.cpu_seconds;
    total.joules += host.joules;
    total.joules_source = host.joules_source;
    total.watts = host.watts;
    total.rapl_status = host.rapl_status;
    simulator.finish();
    SeedRun run;
    run.seed = c.network->config().seed;
    run.counts = simulator.counts();
    run.run_counts = run.counts;
    run.metrics = runtime::workload_metrics(*c.network, simulator, observer, registry);
    result.runs.push_back(run);
    result.median_pool.push_back(result.runs.size() - 1);
  }
  result.host = total;
  return result;
}
#endif

#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
namespace hx = ganglion::apps::hexapod;

// The median run once more, observed (workload_metrics.h), over the ticks its priced counts cover: up to
// the start of the convergence window when it converged, the whole run otherwise. Runs are deterministic,
// so the counts are the sweep's; that is checked.
void observe_hexapod_median(WorkloadResult& result, const hx::SweepSpec& sweep) {
  SeedRun& median = result.runs.at(result.median_run);
  hx::HexapodRunConfig config = sweep.base;
  config.body = sweep.bodies.front();
  config.rule = sweep.rules.front();
  config.rule_params.learning_rate = sweep.learning_rates.front();
  config.seed = median.seed;
  hx::HexapodLoop loop(config);
  const runtime::SynapticOperationObserver observer(loop.simulator());
  if (median.converged) {
    loop.run(median.convergence_tick);
  } else {
    loop.run(config.ticks);
    loop.finish();
  }
  GANGLION_CHECK(loop.simulator().counts() == median.counts, "the hexapod run observed again gave other counts");
  median.metrics = runtime::workload_metrics(loop.network(), loop.simulator(), observer, builtin_registry());
}

WorkloadResult run_hexapod(const WorkloadSpec& spec, HostMeter& meter) {
  WorkloadResult result;
  result.kind = "hexapod";
  result.name = "hexapod";
  result.ticks = spec.ticks.value_or(kHexapodTicks);
  hx::SweepSpec sweep;
  sweep.base.body = "paper";
  sweep.base.rule = kernels::HexapodRuleKind::kPaper;
  sweep.base.ticks = result.ticks;
  sweep.bodies = {"paper"};
  sweep.rules = {kernels::HexapodRuleKind::kPaper};
  sweep.learning_rates = {0.1};
  sweep.seeds = spec.seeds;
  sweep.first_seed = spec.first_seed;
  sweep.threads = 1;
  result.description = "hexapod CPG learning on the paper body (paper rule, learning rate 0.1), " +
                       std::to_string(result.ticks) + " ticks a run; counts up to convergence";
  result.parameters = {{"body", "paper"}, {"rule", "paper"}, {"learning_rate", 0.1}, {"ticks", result.ticks},
                       {"window_ticks", sweep.base.window_ticks}};
  const double build_start = monotonic_seconds();
  { hx::HexapodLoop probe(sweep.base); }  // what building one loop costs
  result.build_seconds = monotonic_seconds() - build_start;
  meter.start();
  const std::vector<hx::SweepRun> runs = hx::run_sweep(sweep);
  result.host = meter.stop();
  for (const auto& r : runs) {
    SeedRun run;
    run.seed = r.seed;
    run.has_learning_outcome = true;
    run.converged = r.outcome.converged;
    run.convergence_tick = r.outcome.convergence_tick;
    run.run_counts = r.outcome.counts;
    run.counts = r.outcome.converged ? r.outcome.counts_to_convergence : r.outcome.counts;
    run.cpg_spikes = r.outcome.converged ? r.outcome.spikes_to_convergence : r.outcome.cpg_spikes;
    result.runs.push_back(run);
  }
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    if (result.runs[i].converged) result.median_pool.push_back(i);
  }
  if (result.median_pool.empty()) {
    for (std::size_t i = 0; i < result.runs.size(); ++i) result.median_pool.push_back(i);
  }
  if (runtime::stop_signal() != 0) return result;  // SIGINT/SIGTERM: main prints no report
  choose_median(result);
  observe_hexapod_median(result, sweep);
  return result;
}

#endif

}  // namespace

bool hexapod_available() {
#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
  return true;
#else
  return false;
#endif
}

bool circuit_available() {
#ifdef GANGLION_ENERGY_HAVE_CIRCUIT
  return true;
#else
  return false;
#endif
}

void choose_median(WorkloadResult& result) {
  if (result.median_pool.empty()) return;
  std::vector<std::size_t> order = result.median_pool;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto ka = order_key(result.runs[a]);
    const auto kb = order_key(result.runs[b]);
    return ka != kb ? ka < kb : result.runs[a].seed < result.runs[b].seed;
  });
  result.median_run = order[(order.size() - 1) / 2];
  const auto median_field = [&](auto field) {
    std::vector<std::uint64_t> v;
    for (std::size_t i : result.median_pool) v.push_back(result.runs[i].counts.*field);
    return median_of(std::move(v));
  };
  runtime::Counts& m = result.median_counts;
  m.spikes = median_field(&runtime::Counts::spikes);
  m.synaptic_operations = median_field(&runtime::Counts::synaptic_operations);
  m.neuron_updates_active = median_field(&runtime::Counts::neuron_updates_active);
  m.neuron_updates_inactive = median_field(&runtime::Counts::neuron_updates_inactive);
  m.learning_updates = median_field(&runtime::Counts::learning_updates);
  m.routed_messages = median_field(&runtime::Counts::routed_messages);
  m.hops_east_west = median_field(&runtime::Counts::hops_east_west);
  m.hops_north_south = median_field(&runtime::Counts::hops_north_south);
  m.ticks = median_field(&runtime::Counts::ticks);
}

std::vector<WorkloadResult> run_workload(const WorkloadSpec& spec, double watts,
                                         const std::filesystem::path& powercap_root) {
  if (spec.seeds < 1) throw ConfigError("workload " + spec.kind, "seeds", "must be at least 1");
  if (spec.ticks && *spec.ticks < 1) throw ConfigError("workload " + spec.kind, "ticks", "must be at least 1");
  HostMeter meter(watts, powercap_root);
  std::vector<WorkloadResult> results;
  if (spec.kind == "cuba") {
    results.push_back(run_cuba(spec, meter));
  } else if (spec.kind == "random") {
    if (spec.size) {
      if (*spec.size < 4) throw ConfigError("workload random", "size", "must be at least 4 neurons");
      results.push_back(run_random(spec, *spec.size, meter));
    } else {
      for (std::uint64_t size : {1000ULL, 10000ULL, 100000ULL, 1000000ULL}) results.push_back(run_random(spec, size, meter));
    }
  } else if (spec.kind == "hexapod") {
#ifdef GANGLION_ENERGY_HAVE_HEXAPOD
    results.push_back(run_hexapod(spec, meter));
#else
    throw WorkloadUnavailable(
        "workload hexapod: not available in this build: ganglion was built without the hexapod app (apps/hexapod)");
#endif
  } else if (spec.kind == "circuit") {
#ifdef GANGLION_ENERGY_HAVE_CIRCUIT
    results.push_back(run_circuit(spec, meter));
#else
    throw WorkloadUnavailable("workload circuit:" + spec.circuit_file.string() +
                              ": not available in this build: ganglion was built without the circuit loader "
                              "(kernels/circuit)");
#endif
  } else {
    throw ConfigError("workload", "workload", "unknown workload '" + spec.kind + "'; expected hexapod, cuba, random or circuit:FILE");
  }
  for (auto& r : results) choose_median(r);
  return results;
}

}  // namespace ganglion::apps::energy
