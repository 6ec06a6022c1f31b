#include "apps/energy/energy_bench_report.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <vector>

#include "runtime/energy_report.h"

namespace ganglion::apps::energy {
namespace {

using nlohmann::json;

json ratio(double numerator, double divisor) {
  if (divisor == 0.0) return nullptr;
  return numerator / divisor;
}

json counts_json(const runtime::Counts& counts) { return runtime::energy_report_json(counts, {})["counts"]; }

std::vector<runtime::EnergyReport> price_all(const runtime::Counts& counts,
                                             std::span<const runtime::EnergyProfile> profiles) {
  std::vector<runtime::EnergyReport> reports;
  for (const auto& p : profiles) reports.push_back(runtime::price_counts(counts, p));
  return reports;
}

double median_double(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  if (n == 0) return 0.0;
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct HostTotals {
  std::uint64_t synaptic_operations = 0;
  std::uint64_t neuron_updates = 0;
};

HostTotals host_totals(const WorkloadResult& result) {
  HostTotals t;
  for (const auto& run : result.runs) {
    t.synaptic_operations += run.run_counts.synaptic_operations;
    t.neuron_updates += run.run_counts.neuron_updates_active + run.run_counts.neuron_updates_inactive;
  }
  return t;
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace

json workload_json(const WorkloadResult& result, std::span<const runtime::EnergyProfile> profiles) {
  const SeedRun& median = result.median();
  const auto reports = price_all(median.counts, profiles);
  json report = runtime::energy_report_json(median.counts, reports);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    report["profiles"][i]["joules_per_learning_update"] =
        ratio(reports[i].total_joules, static_cast<double>(median.counts.learning_updates));
  }

  json out = json::object();
  out["workload"] = result.kind;
  out["name"] = result.name;
  out["description"] = result.description;
  out["parameters"] = result.parameters;
  out["seeds"] = result.runs.size();
  out["median_seed"] = median.seed;
  out["counts"] = report["counts"];
  out["profiles"] = report["profiles"];

  out["metrics"] = runtime::workload_metrics_json(median.metrics);

  const HostTotals totals = host_totals(result);
  const json host_per_synop = ratio(result.host.joules, static_cast<double>(totals.synaptic_operations));
  out["host"] = {{"wall_seconds", result.host.wall_seconds},
                 {"cpu_seconds", result.host.cpu_seconds},
                 {"joules", result.host.joules},
                 {"joules_source", result.host.joules_source},
                 {"watts", result.host.watts},
                 {"rapl_status", result.host.rapl_status},
                 {"threads", 1},
                 {"build_seconds", result.build_seconds},
                 {"synaptic_operations", totals.synaptic_operations},
                 {"neuron_updates", totals.neuron_updates},
                 {"joules_per_synaptic_operation", host_per_synop},
                 {"joules_per_neuron_update", ratio(result.host.joules, static_cast<double>(totals.neuron_updates))},
                 {"loihi_joules_per_synaptic_operation", kLoihiSynapticOperationJoules},
                 {"host_to_loihi_ratio", host_per_synop.is_null()
                                             ? json(nullptr)
                                             : json(host_per_synop.get<double>() / kLoihiSynapticOperationJoules)}};

  json median_totals = json::object();
  for (const auto& p : profiles) {
    std::vector<double> totals_j;
    for (std::size_t i : result.median_pool) totals_j.push_back(runtime::price_counts(result.runs[i].counts, p).total_joules);
    median_totals[p.name] = median_double(std::move(totals_j));
  }
  out["median"] = {{"runs", result.median_pool.size()},
                   {"counts", counts_json(result.median_counts)},
                   {"total_joules", median_totals}};

  if (median.has_learning_outcome) {
    std::vector<double> ticks;
    std::vector<double> spikes;
    std::size_t converged = 0;
    for (const auto& run : result.runs) {
      if (!run.converged) continue;
      ++converged;
      ticks.push_back(static_cast<double>(run.convergence_tick));
      spikes.push_back(static_cast<double>(run.cpg_spikes));
    }
    out["learning"] = {
        {"converged_runs", converged},
        {"converged_fraction", static_cast<double>(converged) / static_cast<double>(result.runs.size())},
        {"median_convergence_tick", converged > 0 ? json(median_double(ticks)) : json(nullptr)},
        {"median_cpg_spikes", converged > 0 ? json(median_double(spikes)) : json(nullptr)},
        {"median_run",
         {{"converged", median.converged}, {"convergence_tick", median.convergence_tick}, {"cpg_spikes", median.cpg_spikes}}}};
  }

  json runs = json::array();
  for (const auto& run : result.runs) {
    json entry = {{"seed", run.seed}, {"counts", counts_json(run.counts)}};
    json totals_j = json::object();
    for (const auto& p : profiles) totals_j[p.name] = runtime::price_counts(run.counts, p).total_joules;
    entry["total_joules"] = totals_j;
    if (run.has_learning_outcome) {
      entry["converged"] = run.converged;
      entry["convergence_tick"] = run.convergence_tick;
      entry["cpg_spikes"] = run.cpg_spikes;
      entry["run_counts"] = counts_json(run.run_counts);
    }
    runs.push_back(std::move(entry));
  }
  out["runs"] = std::move(runs);
  return out;
}

json energy_bench_json(std::span<const WorkloadResult> results, std::span<const runtime::EnergyProfile> profiles,
                       std::string_view version) {
  json names = json::array();
  for (const auto& p : profiles) names.push_back(p.name);
  json workloads = json::array();
  for (const auto& r : results) workloads.push_back(workload_json(r, profiles));
  return {{"tool", "ganglion-energy"},
          {"version", std::string(version)},
          {"format_version", kEnergyBenchFormatVersion},
          {"estimate_note",
           "Profile energies are estimates: published per-operation figures multiplied by ganglion's exact counts, "
           "not measurements on the chips (docs/energy.md)."},
          {"profiles", names},
          {"workloads", workloads}};
}

std::string format_workload(const WorkloadResult& result, std::span<const runtime::EnergyProfile> profiles) {
  const SeedRun& median = result.median();
  const runtime::WorkloadMetrics& m = median.metrics;
  std::string out;
  out += "== " + result.name + " ==\n" + result.description + "\n";
  out += "runs: " + std::to_string(result.runs.size()) + " (seeds " + std::to_string(result.runs.front().seed) + ".." +
         std::to_string(result.runs.back().seed) + "); the figures below are the median run's, seed " +
         std::to_string(median.seed) + "\n";
  if (median.has_learning_outcome) {
    std::size_t converged = 0;
    for (const auto& run : result.runs) converged += run.converged ? 1 : 0;
    out += "learning: " + std::to_string(converged) + " of " + std::to_string(result.runs.size()) +
           " runs converged; median run: " +
           (median.converged ? "converged at tick " + std::to_string(median.convergence_tick)
                             : std::string("did not converge")) +
           ", " + std::to_string(median.cpg_spikes) + " CPG spikes during learning\n";
  }
  out += "\n" + runtime::format_workload_metrics(m) + "\n";

  const auto reports = price_all(median.counts, profiles);
  out += runtime::format_energy_report(median.counts, reports);
  out += "joules per learning update:";
  for (const auto& r : reports) {
    out += "  " + r.profile + " " +
           (median.counts.learning_updates > 0
                ? runtime::format_si(r.total_joules / static_cast<double>(median.counts.learning_updates), "J")
                : std::string("n/a"));
  }
  out += "\n\n";

  const HostTotals totals = host_totals(result);
  const bool estimate = result.host.joules_source != "rapl";
  out += "host (all runs, 1 thread; network builds " + fixed(result.build_seconds, 3) + " s not included)\n";
  out += "  wall time              " + fixed(result.host.wall_seconds, 6) + " s\n";
  out += "  CPU time               " + fixed(result.host.cpu_seconds, 6) + " s\n";
  out += "  host energy            " + runtime::format_si(result.host.joules, "J") +
         (estimate ? " (estimate: CPU seconds × " + fixed(result.host.watts, 1) + " W; RAPL: " + result.host.rapl_status + ")"
                   : std::string(" (measured, RAPL ") + result.host.rapl_status + ")") +
         "\n";
  if (totals.synaptic_operations > 0) {
    const double per = result.host.joules / static_cast<double>(totals.synaptic_operations);
    out += "  per synaptic operation " + runtime::format_si(per, "J") + " (" + std::string(estimate ? "estimate" : "measured") +
           ") vs Loihi 23.6 pJ: " + fixed(per / kLoihiSynapticOperationJoules, 1) + "× (" +
           std::to_string(totals.synaptic_operations) + " synaptic operations)\n";
  } else {
    out += "  per synaptic operation n/a (no synaptic operations)\n";
  }
  return out;
}

}  // namespace ganglion::apps::energy
