#include "runtime/registry.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace ganglion::runtime {

void ParamMap::set(std::string name, ParamValue value) {
  const bool duplicate = std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == name; });
  if (duplicate) {
    throw ConfigError(value.location.to_string(), value.path, "duplicate key '" + name + "'");
  }
  entries_.emplace_back(std::move(name), std::move(value));
  used_.push_back(false);
}

const ParamValue* ParamMap::find(std::string_view name) const {
  if (std::find(queried_.begin(), queried_.end(), name) == queried_.end()) queried_.emplace_back(name);
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].first == name) {
      used_[i] = true;
      return &entries_[i].second;
    }
  }
  return nullptr;
}

std::string ParamMap::field_path(std::string_view name) const {
  return path_.empty() ? std::string(name) : path_ + "." + std::string(name);
}

void ParamMap::fail(std::string_view name, const std::string& what) const {
  for (const auto& [key, value] : entries_) {
    if (key == name) throw ConfigError(value.location.to_string(), value.path, what);
  }
  throw ConfigError(location_.to_string(), field_path(name), what);
}

const ParamValue& ParamMap::required(std::string_view name, const char* expected) const {
  const ParamValue* value = find(name);
  if (value == nullptr) fail(name, std::string("is required (") + expected + ")");
  return *value;
}

double ParamMap::number(std::string_view name, double fallback) const {
  return has(name) ? number(name) : fallback;
}

double ParamMap::number(std::string_view name) const {
  const ParamValue& value = required(name, "a finite number");
  const auto parsed = parse_number(value.text);
  if (!parsed) fail(name, "expected a finite number, got '" + value.text + "'");
  return *parsed;
}

std::int64_t ParamMap::integer(std::string_view name, std::int64_t fallback, std::int64_t min, std::int64_t max) const {
  return has(name) ? integer(name, min, max) : fallback;
}

std::int64_t ParamMap::integer(std::string_view name, std::int64_t min, std::int64_t max) const {
  const ParamValue& value = required(name, "an integer");
  const auto parsed = parse_integer(value.text);
  std::string range = "[";  // appended, not one chain of +: GCC 12 -O3 warns falsely (-Wrestrict) on the chain
  range += std::to_string(min);
  range += ", ";
  range += std::to_string(max);
  range += ']';
  if (!parsed) fail(name, "expected an integer in " + range + ", got '" + value.text + "'");
  if (*parsed < min || *parsed > max) fail(name, "expected an integer in " + range + ", got " + value.text);
  return *parsed;
}

bool ParamMap::boolean(std::string_view name, bool fallback) const {
  const ParamValue* value = find(name);
  if (value == nullptr) return fallback;
  const auto parsed = parse_boolean(value->text);
  if (!parsed) fail(name, "expected true or false, got '" + value->text + "'");
  return *parsed;
}

std::string ParamMap::text(std::string_view name, std::string fallback) const {
  const ParamValue* value = find(name);
  return value == nullptr ? fallback : value->text;
}

ModulatorId ParamMap::modulator(std::string_view name) const {
  const ParamValue& value = required(name, "a modulator name");
  if (!resolver_) fail(name, "modulators cannot be named here");
  const auto id = resolver_(value.text);
  if (!id) fail(name, "no modulator named '" + value.text + "' (declare it under 'modulators')");
  return *id;
}

void ParamMap::reject_unknown() const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (used_[i]) continue;
    std::string known;
    for (const auto& name : queried_) known += (known.empty() ? "" : ", ") + name;
    const auto& [key, value] = entries_[i];
    const SourceLocation& at = value.key_location.line != 0 ? value.key_location : value.location;
    throw ConfigError(at.to_string(), value.path,
                      "unknown parameter '" + key + "'" + (known.empty() ? "; this takes no parameters" : "; expected one of: " + known));
  }
}

std::string Registry::strip_prefix(const ConfigError& e) {
  const std::string message = e.what();
  const std::string prefix = e.where() + ": field '" + e.field() + "': ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

template <class Entry>
void Registry::add(std::map<std::string, Entry, std::less<>>& table, Entry entry, const char* kind) {
  if (entry.name.empty()) throw ConfigError("registry", kind, "a name must not be empty");
  if (const auto it = table.find(entry.name); it != table.end()) {
    throw ConfigError("registry", kind,
                      "'" + entry.name + "' from " + entry.origin + " is already registered by " + it->second.origin);
  }
  std::string name = entry.name;
  table.emplace(std::move(name), std::move(entry));
}

template void Registry::add(std::map<std::string, ModelEntry, std::less<>>&, ModelEntry, const char*);
template void Registry::add(std::map<std::string, RuleEntry, std::less<>>&, RuleEntry, const char*);
template void Registry::add(std::map<std::string, GraphEntry, std::less<>>&, GraphEntry, const char*);

}  // namespace ganglion::runtime
