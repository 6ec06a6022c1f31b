#include "runtime/energy_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace ganglion::runtime {
namespace {

std::optional<double> ratio(double numerator, double denominator) {
  if (denominator == 0.0) return std::nullopt;
  const double value = numerator / denominator;
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

std::string format_significant(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

std::string format_ratio(const std::optional<double>& value) {
  return value ? format_significant(*value) : std::string("n/a");
}

std::string format_energy(const std::optional<double>& joules) {
  return joules ? format_si(*joules, "J") : std::string("not modelled");
}

nlohmann::json number_or_null(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return nullptr;
  return *value;
}

// Display width of a UTF-8 string ("µ" is one column).
std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string pad(std::string_view text, std::size_t width, bool left_align) {
  const std::string fill(width - std::min(width, display_width(text)), ' ');
  return left_align ? std::string(text) + fill : fill + std::string(text);
}

// One row of the table: a label, the count's value (may be empty), one cell per profile.
struct Row {
  std::string label;
  std::string value;
  std::vector<std::string> cells;
};

}  // namespace

std::optional<double> EnergyReport::hops_joules() const {
  const auto east_west = joules(CountKind::kHopsEastWest);
  const auto north_south = joules(CountKind::kHopsNorthSouth);
  if (!east_west && !north_south) return std::nullopt;
  return east_west.value_or(0.0) + north_south.value_or(0.0);
}

EnergyReport price_counts(const Counts& counts, const EnergyProfile& profile) {
  EnergyReport report;
  report.profile = profile.name;
  report.estimate = profile.estimate;
  for (const auto kind : count_kinds()) {
    const EnergyPrice* price = profile.price(kind);
    if (price == nullptr) continue;
    const double joules = static_cast<double>(count_value(counts, kind)) * price->joules;
    report.breakdown_joules[static_cast<std::size_t>(kind)] = joules;
    report.total_joules += joules;
  }
  report.spikes_per_joule = ratio(static_cast<double>(counts.spikes), report.total_joules);
  report.synaptic_operations_per_joule = ratio(static_cast<double>(counts.synaptic_operations), report.total_joules);
  report.joules_per_tick = ratio(report.total_joules, static_cast<double>(counts.ticks));
  return report;
}

std::string format_si(double value, std::string_view unit) {
  static constexpr std::array<std::string_view, 17> kPrefixes = {
      "y", "z", "a", "f", "p", "n", "\u00b5", "m", "", "k", "M", "G", "T", "P", "E", "Z", "Y"};
  constexpr int kLowestExponent = -24;
  if (!std::isfinite(value)) return "n/a";
  if (value == 0.0) return "0 " + std::string(unit);
  const double magnitude = std::fabs(value);
  int exponent = static_cast<int>(std::floor(std::log10(magnitude) / 3.0)) * 3;
  double mantissa = magnitude / std::pow(10.0, exponent);
  // log10 can land one step off near powers of 1000, and rounding to 4 digits can reach 1000.
  if (mantissa < 1.0) {
    exponent -= 3;
    mantissa *= 1000.0;
  }
  if (std::stod(format_significant(mantissa)) >= 1000.0) {
    exponent += 3;
    mantissa /= 1000.0;
  }
  const std::string sign = value < 0.0 ? "-" : "";
  const int index = (exponent - kLowestExponent) / 3;
  if (exponent < kLowestExponent || index >= static_cast<int>(kPrefixes.size())) {
    return format_significant(value) + " " + std::string(unit);
  }
  return sign + format_significant(mantissa) + " " + std::string(kPrefixes[static_cast<std::size_t>(index)]) +
         std::string(unit);
}

std::string format_energy_report(const Counts& counts, std::span<const EnergyReport> reports) {
  std::vector<Row> rows;
  Row header{"count", "value", {}};
  for (const auto& report : reports) header.cells.push_back(report.profile);
  rows.push_back(header);

  const auto add_count_row = [&](std::string label, std::uint64_t value, auto joules_of) {
    Row row{std::move(label), std::to_string(value), {}};
    for (const auto& report : reports) row.cells.push_back(format_energy(joules_of(report)));
    rows.push_back(std::move(row));
  };
  for (const auto kind : count_kinds()) {
    if (kind == CountKind::kHopsEastWest) {
      add_count_row("hops", counts.hops(), [](const EnergyReport& report) { return report.hops_joules(); });
    }
    const bool part_of_hops = kind == CountKind::kHopsEastWest || kind == CountKind::kHopsNorthSouth;
    add_count_row((part_of_hops ? "  " : "") + std::string(count_name(kind)), count_value(counts, kind),
                  [kind](const EnergyReport& report) { return report.joules(kind); });
  }

  const auto add_summary_row = [&](std::string label, auto cell_of) {
    Row row{std::move(label), "", {}};
    for (const auto& report : reports) row.cells.push_back(cell_of(report));
    rows.push_back(std::move(row));
  };
  add_summary_row("total", [](const EnergyReport& report) { return format_si(report.total_joules, "J"); });
  add_summary_row("spikes per joule", [](const EnergyReport& report) { return format_ratio(report.spikes_per_joule); });
  add_summary_row("synaptic operations per joule",
                  [](const EnergyReport& report) { return format_ratio(report.synaptic_operations_per_joule); });
  add_summary_row("joules per tick", [](const EnergyReport& report) {
    return report.joules_per_tick ? format_si(*report.joules_per_tick, "J") : std::string("n/a");
  });

  std::size_t label_width = 0;
  std::size_t value_width = 0;
  std::vector<std::size_t> cell_widths(reports.size(), 0);
  for (const auto& row : rows) {
    label_width = std::max(label_width, display_width(row.label));
    value_width = std::max(value_width, display_width(row.value));
    for (std::size_t i = 0; i < row.cells.size(); ++i) {
      cell_widths[i] = std::max(cell_widths[i], display_width(row.cells[i]));
    }
  }

  std::string out;
  const std::size_t summary_begin = rows.size() - 4;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    std::string line = pad(row.label, label_width, true) + "  " + pad(row.value, value_width, false);
    for (std::size_t i = 0; i < row.cells.size(); ++i) line += "  " + pad(row.cells[i], cell_widths[i], false);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (r == summary_begin) out += std::string(display_width(line), '-') + "\n";
    out += line + "\n";
  }

  std::vector<std::string> estimated;
  std::vector<std::string> measured;
  for (const auto& report : reports) (report.estimate ? estimated : measured).push_back(report.profile);
  if (measured.empty()) {
    out += "All energies are estimates from published per-operation figures, not measurements"
           " (sources: each profile file and docs/energy.md).\n";
  } else {
    const auto list = [](const std::vector<std::string>& names) {
      std::string text;
      for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
      return text.empty() ? std::string("none") : text;
    };
    out += "Estimated from published per-operation figures: " + list(estimated) + "; measured: " + list(measured) +
           " (sources: each profile file and docs/energy.md).\n";
  }
  return out;
}

nlohmann::json energy_report_json(const Counts& counts, std::span<const EnergyReport> reports) {
  nlohmann::json out;
  nlohmann::json& count_values = out["counts"];
  for (const auto kind : count_kinds()) count_values[std::string(count_name(kind))] = count_value(counts, kind);
  count_values["hops"] = counts.hops();

  out["profiles"] = nlohmann::json::array();
  for (const auto& report : reports) {
    nlohmann::json entry;
    entry["profile"] = report.profile;
    entry["estimate"] = report.estimate;
    entry["total_joules"] = number_or_null(report.total_joules);
    nlohmann::json& breakdown = entry["breakdown_joules"];
    for (const auto kind : count_kinds()) {
      breakdown[std::string(count_name(kind))] = number_or_null(report.joules(kind));
    }
    breakdown["hops"] = number_or_null(report.hops_joules());
    entry["spikes_per_joule"] = number_or_null(report.spikes_per_joule);
    entry["synaptic_operations_per_joule"] = number_or_null(report.synaptic_operations_per_joule);
    entry["joules_per_tick"] = number_or_null(report.joules_per_tick);
    out["profiles"].push_back(std::move(entry));
  }
  return out;
}

nlohmann::json energy_report_json(const Counts& counts, std::span<const EnergyReport> reports,
                                  const NumericalWarnings& warnings) {
  nlohmann::json out = energy_report_json(counts, reports);
  nlohmann::json& trouble = out["numerical_warnings"];
  trouble["non_finite_state"] = warnings.non_finite_state;
  trouble["clipped_weights"] = warnings.clipped_weights;
  trouble["saturated_updates"] = warnings.saturated_updates;
  return out;
}

}  // namespace ganglion::runtime
