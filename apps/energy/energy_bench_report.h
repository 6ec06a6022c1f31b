// ganglion/apps/energy/energy_bench_report.h — ganglion-energy's terminal table and JSON.
//
// Contract
//   workload_json(result, profiles)  one workload, priced with every profile, as JSON (format_version 2):
//     { "workload": "random", "name": "random-1000", "description": "...", "parameters": {...},
//       "seeds": K, "median_seed": S,
//       "counts":   { spikes, synaptic_operations, neuron_updates_active, neuron_updates_inactive,
//                     learning_updates, routed_messages, hops, hops_east_west, hops_north_south, ticks }
//                   — the median run's (energy_report_json's "counts"),
//       "profiles": [ { "profile", "estimate", "total_joules", "breakdown_joules": { same keys as counts,
//                       null = not modelled }, "spikes_per_joule", "synaptic_operations_per_joule",
//                       "joules_per_tick", "joules_per_learning_update" } ]   — of the median run; the
//                   ratios are null when their divisor is 0,
//       "metrics":  runtime::workload_metrics_json of the median run (runtime/workload_metrics.h),
//       "host":     { wall_seconds, cpu_seconds, joules, joules_source ("rapl" | "estimate"), watts,
//                     rapl_status, threads, build_seconds, synaptic_operations, neuron_updates,
//                     joules_per_synaptic_operation, joules_per_neuron_update,
//                     loihi_joules_per_synaptic_operation (2.36e-11), host_to_loihi_ratio }
//                   — over all runs of the workload (the synaptic operations are those of the whole runs),
//       "median":   { "runs": n, "counts": {…}, "total_joules": { PROFILE: J } }  — medians over the pool,
//       "learning": { converged_runs, converged_fraction, median_convergence_tick, median_cpg_spikes,
//                     median_run: { converged, convergence_tick, cpg_spikes } }   — hexapod only,
//       "runs":     [ { seed, counts, total_joules: { PROFILE: J }, and for hexapod converged,
//                       convergence_tick, cpg_spikes, run_counts } ] }
//     joules_per_learning_update = total_joules / learning_updates: the energy of the whole run
//     amortised over its weight updates.
//   energy_bench_json(results, profiles, version)  { "tool": "ganglion-energy", "version", "format_version": 2,
//     "estimate_note", "profiles": [names], "workloads": [ workload_json… ] }
//   format_workload(result, profiles)  the same for the terminal: a heading, the metrics, the energy table
//     (runtime/energy_report.h), joules per learning update, and the host figures beside Loihi's 23.6 pJ.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "apps/energy/workloads.h"
#include "runtime/energy_profile.h"

namespace ganglion::apps::energy {

inline constexpr int kEnergyBenchFormatVersion = 2;
// Davies et al., IEEE Micro 38(1), 2018, Table 2: energy per synaptic spike operation (pre-silicon, 0.75 V).
inline constexpr double kLoihiSynapticOperationJoules = 23.6e-12;

nlohmann::json workload_json(const WorkloadResult& result, std::span<const runtime::EnergyProfile> profiles);
nlohmann::json energy_bench_json(std::span<const WorkloadResult> results,
                                 std::span<const runtime::EnergyProfile> profiles, std::string_view version);
std::string format_workload(const WorkloadResult& result, std::span<const runtime::EnergyProfile> profiles);

}  // namespace ganglion::apps::energy
