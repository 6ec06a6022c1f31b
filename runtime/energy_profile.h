// ganglion/runtime/energy_profile.h — hardware energy profiles: what one counted operation costs.
//
// Contract
//   A profile is a JSON data file (format in docs/energy.md) that prices some of the ledger's counts
//   (runtime/energy_ledger.h) in joules per operation and cites a source for each price:
//
//     { "format_version": 1, "name": "loihi", "description": "...", "estimate": true,
//       "prices": { "synaptic_operations": { "joules": 2.36e-11, "source": "...", "note": "..." }, ... } }
//
//   Counts a profile does not price are absent from `prices` and are reported as "not modelled",
//   never as zero. Prices are finite and non-negative; `note` is optional, everything else required.
//
//   load_energy_profile(file)   reads and validates one file. Every problem throws ConfigError whose
//                               message reads "FILE:LINE:COL: field 'prices.spikes.joules': what":
//                               syntax errors, duplicate keys, unknown keys (top level, in a price,
//                               unknown count names), missing keys, wrong types, negative or
//                               non-finite prices, a format_version other than 1. LINE and COL are
//                               1-based; COL counts UTF-8 code points. The file is read into a
//                               located tree (runtime/config_tree.h): at most kEnergyProfileFileBound
//                               bytes, 10^6 nodes, 64 levels of nesting. A file that cannot be read
//                               throws "FILE: cannot read energy profile: REASON".
//   find_energy_profile(x)      x containing '/' or ending in ".json" is a path and is loaded as is;
//                               otherwise x is a profile name, looked up as x + ".json" in each
//                               directory of the search path in order, first match wins. An unknown
//                               name throws ConfigError listing the names that can be found.
//   energy_profile_search_path(data_directory)  $GANGLION_PROFILE_DIR (if set and non-empty), then
//                               profiles/ in each shipped-data directory (runtime/data_directory.h:
//                               --data-dir, $GANGLION_DATA_DIR, <exe>/../share/ganglion).
//
// The shipped profiles (runtime/profiles/*.json) are estimates from published figures; each file and
// docs/energy.md give each figure's source.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/energy_ledger.h"

namespace ganglion::runtime {

// The ledger's counts, in the field order of Counts (GANGLION_ENERGY_COUNTS). The names are the keys
// of profile files and reports.
enum class CountKind : std::size_t {
#define GANGLION_COUNT_KIND(field, kind) kind,
  GANGLION_ENERGY_COUNTS(GANGLION_COUNT_KIND)
#undef GANGLION_COUNT_KIND
};
#define GANGLION_COUNT_ONE(field, kind) +1
inline constexpr std::size_t kCountKindCount = 0 GANGLION_ENERGY_COUNTS(GANGLION_COUNT_ONE);
#undef GANGLION_COUNT_ONE

// Every CountKind, in canonical order, and their names ("spikes", "synaptic_operations", ...) in the same order.
std::span<const CountKind> count_kinds();
std::span<const std::string_view> count_names();
std::string_view count_name(CountKind kind);
std::optional<CountKind> count_kind_from_name(std::string_view name);
std::uint64_t count_value(const Counts& counts, CountKind kind);

inline constexpr int kEnergyProfileFormatVersion = 1;

struct EnergyPrice {
  double joules = 0.0;  // energy of one operation, J; finite, >= 0
  std::string source;   // citation of the figure
  std::string note;     // caveats (empty when the file gives none)
};

struct EnergyProfile {
  std::string name;
  std::string description;
  std::filesystem::path file;  // where it was loaded from; empty for a profile built in code
  bool estimate = true;        // false only for measured figures
  // prices[k] prices CountKind k; nullopt means the profile does not model that count.
  std::array<std::optional<EnergyPrice>, kCountKindCount> prices;

  // nullptr when `kind` is not modelled.
  const EnergyPrice* price(CountKind kind) const;
};

EnergyProfile load_energy_profile(const std::filesystem::path& file);

// `data_directory`: a program's --data-dir, or empty.
std::vector<std::filesystem::path> energy_profile_search_path(const std::filesystem::path& data_directory = {});
EnergyProfile find_energy_profile(std::string_view name_or_path);
EnergyProfile find_energy_profile(std::string_view name_or_path,
                                  std::span<const std::filesystem::path> search_path);

// Sorted, unique names of the *.json files in the given directories (missing directories are skipped).
std::vector<std::string> energy_profile_names(std::span<const std::filesystem::path> search_path);
// The names of the profiles in the shipped-data directories (runtime/data_directory.h), sorted.
std::vector<std::string> shipped_energy_profile_names(const std::filesystem::path& data_directory = {});

}  // namespace ganglion::runtime
