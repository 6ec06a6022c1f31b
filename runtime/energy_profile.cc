#include "runtime/energy_profile.h"

#include <charconv>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>

#include "runtime/bounded_file.h"
#include "runtime/check.h"
#include "runtime/config_tree.h"
#include "runtime/data_directory.h"
#include "runtime/types.h"

namespace ganglion::runtime {
namespace {

constexpr std::array<CountKind, kCountKindCount> kAllCountKinds = {
#define GANGLION_COUNT_KIND(field, kind) CountKind::kind,
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_KIND)
#undef GANGLION_COUNT_KIND
};

constexpr std::array<std::string_view, kCountKindCount> kCountNames = {
#define GANGLION_COUNT_NAME(field, kind) #field,
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_NAME)
#undef GANGLION_COUNT_NAME
};

std::string join(std::span<const std::string_view> items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::vector<std::string_view> views(items.begin(), items.end());
  return join(views);
}

// A value as the profile's JSON reader sees it, for messages: "string \"NaN\"", "boolean true", "-2.36e-11".
std::string describe_found(const ConfigNode& value) {
  switch (value.kind) {
    case ConfigNode::Kind::kNull: return "null";
    case ConfigNode::Kind::kSequence: return "array";
    case ConfigNode::Kind::kMap: return "object";
    case ConfigNode::Kind::kScalar: break;
  }
  if (value.quoted) return "string " + nlohmann::json(value.scalar).dump();
  if (parse_boolean(value.scalar)) return "boolean " + value.scalar;
  return value.scalar;
}

bool is_boolean(const ConfigNode& value) {
  return value.kind == ConfigNode::Kind::kScalar && !value.quoted && parse_boolean(value.scalar).has_value();
}

bool is_number(const ConfigNode& value) {
  return value.kind == ConfigNode::Kind::kScalar && !value.quoted && !is_boolean(value);
}

std::string read_string(const ConfigNode& value, const std::string& field, bool allow_empty) {
  if (value.kind != ConfigNode::Kind::kScalar || !value.quoted) {
    config_fail(value.location, field, "expected a string, found " + describe_found(value));
  }
  if (!allow_empty && value.scalar.empty()) config_fail(value.location, field, "expected a non-empty string");
  return value.scalar;
}

// The format version comes first: a file of another version may legitimately have other keys.
void check_format_version(ConfigMap& top) {
  const ConfigNode& version = top.require("format_version", "the integer " + std::to_string(kEnergyProfileFormatVersion));
  std::int64_t number = 0;
  const std::string& text = version.scalar;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (!is_number(version) || error != std::errc() || end != text.data() + text.size()) {
    config_fail(version.location, "format_version", "expected an integer, found " + describe_found(version));
  }
  if (number != kEnergyProfileFormatVersion) {
    config_fail(version.location, "format_version",
                "unsupported version " + text + "; this build reads version " +
                    std::to_string(kEnergyProfileFormatVersion));
  }
}

EnergyPrice read_price(const ConfigNode& node, const std::string& field) {
  ConfigMap price(node, field, "a price object");
  EnergyPrice result;
  const ConfigNode& joules = price.require("joules", "a finite non-negative number");
  const auto value = is_number(joules) ? parse_number(joules.scalar) : std::nullopt;
  if (!value || *value < 0.0) {
    config_fail(joules.location, price.field("joules"),
                "expected a finite non-negative number, found " + describe_found(joules));
  }
  result.joules = *value + 0.0;  // + 0.0 turns -0 into 0
  result.source = read_string(price.require("source", "a non-empty string"), price.field("source"), false);
  if (const ConfigNode* note = price.get("note")) result.note = read_string(*note, price.field("note"), true);
  price.reject_unknown();
  return result;
}

void read_prices(const ConfigNode& prices, EnergyProfile& profile) {
  if (prices.kind != ConfigNode::Kind::kMap) {
    config_fail(prices.location, "prices", "expected an object, found " + describe_found(prices));
  }
  if (prices.entries.empty()) config_fail(prices.location, "prices", "expected at least one priced count");
  for (std::size_t i = 0; i < prices.entries.size(); ++i) {
    const auto& [name, price] = prices.entries[i];
    const std::string field = "prices." + name;
    const auto kind = count_kind_from_name(name);
    if (!kind) {
      config_fail(prices.key_locations[i], field, "unknown count name; expected one of " + join(count_names()));
    }
    profile.prices[static_cast<std::size_t>(*kind)] = read_price(price, field);
  }
}

EnergyProfile read_profile(const ConfigNode& root, const std::filesystem::path& file) {
  if (root.kind != ConfigNode::Kind::kMap) {
    config_fail(root.location, "", "expected an object, found " + describe_found(root));
  }
  ConfigMap top(root, "", "an energy profile");
  check_format_version(top);
  const ConfigNode& name = top.require("name", "a non-empty string");
  const ConfigNode& description = top.require("description", "a string");
  const ConfigNode& estimate = top.require("estimate", "true or false");
  const ConfigNode& prices = top.require("prices", "an object of prices");
  top.reject_unknown();

  EnergyProfile profile;
  profile.file = file;
  profile.name = read_string(name, "name", false);
  profile.description = read_string(description, "description", true);
  if (!is_boolean(estimate)) {
    config_fail(estimate.location, "estimate", "expected true or false, found " + describe_found(estimate));
  }
  profile.estimate = estimate.scalar == "true";
  read_prices(prices, profile);
  return profile;
}

}  // namespace

std::span<const CountKind> count_kinds() { return kAllCountKinds; }

std::span<const std::string_view> count_names() { return kCountNames; }

std::string_view count_name(CountKind kind) { return kCountNames.at(static_cast<std::size_t>(kind)); }

std::optional<CountKind> count_kind_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kCountKindCount; ++i) {
    if (kCountNames[i] == name) return kAllCountKinds[i];
  }
  return std::nullopt;
}

std::uint64_t count_value(const Counts& counts, CountKind kind) {
  switch (kind) {
#define GANGLION_COUNT_CASE(field, kind) \
  case CountKind::kind: return counts.field;
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_CASE)
#undef GANGLION_COUNT_CASE
  }
  invariant_failure("count_value", "not a CountKind");
}

const EnergyPrice* EnergyProfile::price(CountKind kind) const {
  const auto& entry = prices.at(static_cast<std::size_t>(kind));
  return entry ? &*entry : nullptr;
}

EnergyProfile load_energy_profile(const std::filesystem::path& file) {
  return read_profile(read_json_file(file, kEnergyProfileFileBound), file);
}

std::vector<std::filesystem::path> energy_profile_search_path(const std::filesystem::path& data_directory) {
  std::vector<std::filesystem::path> path;
  if (const char* directory = std::getenv("GANGLION_PROFILE_DIR"); directory != nullptr && *directory != '\0') {
    path.emplace_back(directory);
  }
  for (const auto& directory : data_directories(data_directory)) path.push_back(directory / "profiles");
  return path;
}

EnergyProfile find_energy_profile(std::string_view name_or_path) {
  const auto search_path = energy_profile_search_path();
  return find_energy_profile(name_or_path, search_path);
}

EnergyProfile find_energy_profile(std::string_view name_or_path, std::span<const std::filesystem::path> search_path) {
  if (name_or_path.find('/') != std::string_view::npos || name_or_path.ends_with(".json")) {
    return load_energy_profile(std::filesystem::path(name_or_path));
  }
  if (!name_or_path.empty()) {
    for (const auto& directory : search_path) {
      const auto candidate = directory / (std::string(name_or_path) + ".json");
      std::error_code error;
      if (std::filesystem::is_regular_file(candidate, error)) return load_energy_profile(candidate);
    }
  }
  std::vector<std::string> directories;
  for (const auto& directory : search_path) directories.push_back(directory.string());
  const auto names = energy_profile_names(search_path);
  throw ConfigError("energy profile '" + std::string(name_or_path) + "'", "name",
                    "unknown profile; known profiles: " + (names.empty() ? std::string("(none)") : join(names)) +
                        " (searched " + join(directories) + ")");
}

std::vector<std::string> energy_profile_names(std::span<const std::filesystem::path> search_path) {
  std::set<std::string> names;
  for (const auto& directory : search_path) {
    std::error_code error;
    std::filesystem::directory_iterator entries(directory, error);
    if (error) continue;
    for (const auto& entry : entries) {
      std::error_code entry_error;
      if (entry.path().extension() == ".json" && entry.is_regular_file(entry_error)) {
        names.insert(entry.path().stem().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

std::vector<std::string> shipped_energy_profile_names(const std::filesystem::path& data_directory) {
  std::vector<std::filesystem::path> shipped;
  for (const auto& directory : data_directories(data_directory)) shipped.push_back(directory / "profiles");
  return energy_profile_names(shipped);
}

}  // namespace ganglion::runtime
