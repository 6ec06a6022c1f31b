// ganglion/runtime/energy_report.h — prices a run's counts with energy profiles and reports the result.
//
// Contract
//   price_counts(counts, profile)  energy of each count = count × the profile's joules per operation,
//                      or "not modelled" (nullopt) when the profile does not price it. total_joules is
//                      the sum over the modelled counts only, in canonical count order, so it is
//                      deterministic. The ratios are nullopt ("n/a") when their divisor is zero:
//                      spikes_per_joule and synaptic_operations_per_joule when total_joules is 0,
//                      joules_per_tick when no tick ran. Nothing here is ever inf or NaN.
//   format_energy_report(counts, reports)  a terminal table: one row per count with its value and its
//                      energy under each profile (SI prefixes, "855.1 nJ"), then total, spikes/J,
//                      synaptic operations/J and J/tick, and a line saying which figures are estimates.
//   energy_report_json(counts, reports)  the same as JSON:
//                      { "counts": { spikes, synaptic_operations, neuron_updates_active,
//                                    neuron_updates_inactive, learning_updates, routed_messages, hops,
//                                    hops_east_west, hops_north_south, ticks },
//                        "profiles": [ { "profile", "estimate", "total_joules",
//                                        "breakdown_joules": { same keys as counts, null = not modelled },
//                                        "spikes_per_joule", "synaptic_operations_per_joule",
//                                        "joules_per_tick" } ] }      (ratios null when n/a)
//                      "hops" is hops_east_west + hops_north_south; its energy is the sum of the
//                      modelled parts, null when neither is modelled.
//   energy_report_json(counts, reports, warnings)  the same, plus
//                      "numerical_warnings": { non_finite_state, clipped_weights, saturated_updates }
//                      (runtime/numerical_warnings.h), so a report says when its run had NaNs or clipping.
//   format_si(value, unit)  4 significant digits, trailing zeros dropped, SI prefix chosen so the
//                      mantissa is in [1, 1000): format_si(8.551e-7, "J") == "855.1 nJ",
//                      format_si(0, "J") == "0 J"; non-finite values give "n/a".
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "runtime/energy_ledger.h"
#include "runtime/energy_profile.h"
#include "runtime/numerical_warnings.h"

namespace ganglion::runtime {

struct EnergyReport {
  std::string profile;  // the profile's name
  bool estimate = true;
  double total_joules = 0.0;  // J, over the modelled counts
  // breakdown_joules[k]: J spent on CountKind k; nullopt when the profile does not model it.
  std::array<std::optional<double>, kCountKindCount> breakdown_joules;
  std::optional<double> spikes_per_joule;               // spikes / total_joules
  std::optional<double> synaptic_operations_per_joule;  // synaptic_operations / total_joules
  std::optional<double> joules_per_tick;                // total_joules / ticks

  std::optional<double> joules(CountKind kind) const { return breakdown_joules.at(static_cast<std::size_t>(kind)); }
  // Energy of all hops (east-west + north-south); nullopt when neither is modelled.
  std::optional<double> hops_joules() const;
};

EnergyReport price_counts(const Counts& counts, const EnergyProfile& profile);

std::string format_si(double value, std::string_view unit);
std::string format_energy_report(const Counts& counts, std::span<const EnergyReport> reports);
nlohmann::json energy_report_json(const Counts& counts, std::span<const EnergyReport> reports);
nlohmann::json energy_report_json(const Counts& counts, std::span<const EnergyReport> reports,
                                  const NumericalWarnings& warnings);

}  // namespace ganglion::runtime
