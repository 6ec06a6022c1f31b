// ganglion/apps/energy/workloads.h — the standard workloads of ganglion-energy, run and counted.
//
// Contract
//   run_workload(spec, meter) runs one workload kind for spec.seeds seeds (first_seed, first_seed+1, …)
//   and returns one WorkloadResult per network (the random workload without --size gives one per size
//   10^3, 10^4, 10^5, 10^6; everything else gives one). Host figures cover the runs (Simulator::run or the
//   hexapod loop), not the network builds, whose wall time is reported apart as build_seconds.
//   Kinds:
//     cuba     kernels/cuba_network.h: Brette et al. 2007 benchmark 2, 4000 neurons, dt 0.1 ms, default
//              10000 ticks (1 s). --size N scales it (scale = N/4000, fixed in-degree 80); above 4000
//              neurons fan-in and fan-out are unlimited and a core holds max(800, ⌈N/16⌉) neurons.
//     random   apps/energy/random_network.h at --activity (default 0.01), default 100 ticks.
//     hexapod  the CPG learning on the `paper` body with the `paper` rule and learning rate 0.1
//              (apps/hexapod, run_sweep with one thread), default 1000 ticks a run. A run's priced counts
//              are those of learning: the whole-network ledger up to the start of the convergence window
//              when the run converged (as the paper's "spikes during learning" and the hexapod sweep's
//              summary), the whole run otherwise. Throws WorkloadUnavailable ("… not available in this
//              build …") when ganglion was built without the hexapod app.
//     circuit  a circuit file (kernels/circuit/circuit.h: load_circuit with the built-in kernels, the
//              plug-ins in `plugins` and those the file names under `plugins:`, then a
//              CircuitSession for its inputs and modulator sources), default 1000 ticks. One seed keeps the
//              file's own network seed; --seeds K > 1 runs seeds first_seed.. in its place. Errors in the
//              file are ConfigErrors naming FILE:LINE:COL. "not available in this build"
//              (WorkloadUnavailable) without the circuit loader.
//   Networks run on one thread (SimulatorOptions{}), so the host figures are those of one core.
//   The median run: the runs are ordered by spikes (hexapod: CPG spikes during learning; ties by seed)
//   over the pool (hexapod: the converged runs, or every run when none converged), and the median run is
//   the lower middle one, so it is a real run whose counts are exact. `median_counts` holds the median of
//   each count over the pool (mean of the middle two for an even pool, rounded down).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/energy/host_meter.h"
#include "runtime/workload_metrics.h"
#include "runtime/energy_ledger.h"
#include "runtime/types.h"

namespace ganglion::apps::energy {

struct WorkloadSpec {
  std::string kind = "random";          // hexapod | cuba | random | circuit
  std::filesystem::path circuit_file;   // circuit
  std::vector<std::filesystem::path> plugins;  // circuit: plug-ins loaded before the file (and its own `plugins:`)
  std::optional<std::uint64_t> size;    // neurons (cuba, random)
  std::uint64_t seeds = 1;
  std::uint64_t first_seed = 1;
  std::optional<Tick> ticks;            // default per kind (above)
  double activity = 0.01;               // random
};

struct SeedRun {
  std::uint64_t seed = 0;
  runtime::Counts counts{};       // the counts priced for this run
  runtime::WorkloadMetrics metrics{};
  // hexapod only
  bool has_learning_outcome = false;
  bool converged = false;
  Tick convergence_tick = -1;
  std::uint64_t cpg_spikes = 0;   // CPG spikes during learning (the paper's figure)
  runtime::Counts run_counts{};   // the whole run's ledger
};

struct WorkloadResult {
  std::string kind;         // as given
  std::string name;         // e.g. "random-1000", "cuba", "hexapod", "circuit:file.json"
  std::string description;  // one line
  nlohmann::json parameters = nlohmann::json::object();
  Tick ticks = 0;           // ticks a run was asked for
  std::vector<SeedRun> runs;
  std::vector<std::size_t> median_pool;  // indices of the runs the median is over
  std::size_t median_run = 0;            // index into runs
  runtime::Counts median_counts{};
  HostFigures host{};
  double build_seconds = 0.0;

  const SeedRun& median() const { return runs.at(median_run); }
};

// `watts` and `powercap_root` configure the HostMeter around the runs.
std::vector<WorkloadResult> run_workload(const WorkloadSpec& spec, double watts = kDefaultHostWatts,
                                         const std::filesystem::path& powercap_root = "/sys/class/powercap");

// Orders `runs` by `key` (ties by seed) over `pool` and sets median_run and median_counts.
void choose_median(WorkloadResult& result);

// Thrown for a workload this build cannot run (built without the hexapod app or the circuit loader).
class WorkloadUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

bool hexapod_available();
bool circuit_available();

}  // namespace ganglion::apps::energy
