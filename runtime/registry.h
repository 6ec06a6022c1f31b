// ganglion/runtime/registry.h — neuron models, input generators and learning rules, by name.
//
// Contract
//   A Registry is an ordinary object that the caller creates and passes in explicitly (no singleton):
//   the circuit loader looks names up in it, kernels/builtin_registry.h fills it with the built-ins,
//   and plug-ins (runtime/plugin_api.h) register into the one they are handed.
//   Each entry is a type-erased factory:
//     model / generator  (builder, group name, size, params) -> GroupId   adds a group to a NetworkBuilder
//     rule               (builder, projection, params)                   sets a rule on a projection
//     graph format       (builder, group name, file, params) -> IncludedGraph   adds a graph file's groups
//                        (a circuit group entry `graph: FILE`, picked by FILE's extension, e.g. ".nir")
//   A factory reads its parameters from a ParamMap and must reject the keys it does not know
//   (ParamMap::reject_unknown); add_model<M>() / add_rule<R>() do that for you and translate the
//   model's ConfigError (naming a field) into one at that field's file:line:col.
//   Registering a name twice throws ConfigError naming both origins (e.g. "builtin" and a plug-in path).
//
//   ParamMap holds the parameters as written: each value's text, its SourceLocation and its field path
//   ("groups[2].params.du"). Typed getters parse strictly (whole text, finite numbers, integers in
//   range, true/false) and throw ConfigError(where = "FILE:LINE:COL", field = path, what = expected).
//   The map remembers which keys were read; reject_unknown() throws on the first unread key, listing
//   every key a getter asked for (the accepted ones).
//   Modulator parameters name a modulator; ParamMap::modulator() resolves the name through the
//   resolver the loader installs, so a rule's factory gets a ModulatorId.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/config_tree.h"
#include "runtime/network.h"
#include "runtime/types.h"

namespace ganglion::runtime {

struct ParamValue {
  std::string text;         // the scalar as written, after ${} substitution
  SourceLocation location;  // where the value is
  std::string path;         // field path, e.g. "groups[0].params.du"
  SourceLocation key_location;  // where its name is (unknown-parameter errors point here); may be empty
};

class ParamMap {
 public:
  ParamMap() = default;
  ParamMap(std::string path, SourceLocation location) : path_(std::move(path)), location_(std::move(location)) {}

  // Adds a value; a duplicate name throws ConfigError at the value's location.
  void set(std::string name, ParamValue value);
  bool has(std::string_view name) const { return find(name) != nullptr; }
  const ParamValue* find(std::string_view name) const;
  const std::string& path() const { return path_; }
  const SourceLocation& location() const { return location_; }
  std::size_t size() const { return entries_.size(); }

  // Typed reads; the fallback is used when the key is absent. Every read marks the key used.
  double number(std::string_view name, double fallback) const;
  double number(std::string_view name) const;  // required
  std::int64_t integer(std::string_view name, std::int64_t fallback, std::int64_t min, std::int64_t max) const;
  std::int64_t integer(std::string_view name, std::int64_t min, std::int64_t max) const;  // required
  bool boolean(std::string_view name, bool fallback) const;
  std::string text(std::string_view name, std::string fallback) const;
  ModulatorId modulator(std::string_view name) const;  // required; resolved by name

  // Throws ConfigError at the first key no getter read, listing the keys that were read.
  void reject_unknown() const;
  // Throws ConfigError at `name`'s location (or the map's, if absent) with field path path.name.
  [[noreturn]] void fail(std::string_view name, const std::string& what) const;
  // Field path of `name` inside this map.
  std::string field_path(std::string_view name) const;

  using ModulatorResolver = std::function<std::optional<ModulatorId>(std::string_view)>;
  void set_modulator_resolver(ModulatorResolver resolver) { resolver_ = std::move(resolver); }

 private:
  const ParamValue& required(std::string_view name, const char* expected) const;
  std::string path_;
  SourceLocation location_;
  std::vector<std::pair<std::string, ParamValue>> entries_;
  mutable std::vector<bool> used_;
  mutable std::vector<std::string> queried_;  // every name a getter asked for, in order
  ModulatorResolver resolver_;
};

using GroupFactory = std::function<GroupId(NetworkBuilder&, const std::string& name, std::size_t size, const ParamMap&)>;
using RuleFactory = std::function<void(NetworkBuilder&, ProjectionId, const ParamMap&)>;
// Checks one initial weight of a projection onto a group of this model; returns what is wrong, if anything.
using WeightCheck = std::function<std::optional<std::string>(double weight)>;

struct ModelEntry {
  std::string name;
  std::string description;
  std::string origin;      // "builtin" or the plug-in path
  std::size_t receptors = 1;
  GroupFactory add;
  WeightCheck check_weight;  // optional
};

struct RuleEntry {
  std::string name;
  std::string description;
  std::string origin;
  RuleFactory set;
};

// What a graph format's factory added for a circuit group G: groups named "G/<node>", and what the
// circuit binds to them.
struct IncludedGraph {
  struct Group {
    std::string name;   // "G/<node>"
    GroupId id = 0;
    std::string model;  // the registered model or generator it is a group of
  };
  struct Output {
    std::string name;              // "G/<Output node>"
    std::optional<GroupId> group;  // the group whose spikes the Output is, unchanged
    std::string unbound;           // else: why a circuit cannot read it
  };
  struct Bias {  // `value` injected into `neurons` of `group` every tick from `begin` on
    GroupId group = 0;
    float value = 0.0f;
    std::vector<std::uint32_t> neurons;
    Tick begin = 0;
  };
  std::vector<Group> groups;  // every group added, in order
  std::vector<Output> outputs;
  std::vector<Bias> biases;
};

using GraphFactory = std::function<IncludedGraph(NetworkBuilder&, const std::string& group,
                                                 const std::filesystem::path& file, const ParamMap&)>;

struct GraphEntry {
  std::string name;  // the file extension it reads, with its dot: ".nir"
  std::string description;
  std::string origin;
  GraphFactory add;
};

class Registry {
 public:
  enum class Kind { kModel, kGenerator, kRule };

  void add_model(ModelEntry entry) { add(models_, std::move(entry), "model"); }
  void add_generator(ModelEntry entry) { add(generators_, std::move(entry), "generator"); }
  void add_rule(RuleEntry entry) { add(rules_, std::move(entry), "rule"); }
  void add_graph_format(GraphEntry entry) { add(graph_formats_, std::move(entry), "graph format"); }

  // Registers model M under `name` (M::kName when empty); `parse` reads M::Params from a ParamMap.
  template <NeuronModel M, class Parse>
  void add_model(Parse parse, std::string description, std::string origin = "builtin", std::string name = {},
                 Kind kind = Kind::kModel, WeightCheck check_weight = {}) {
    ModelEntry entry;
    entry.name = name.empty() ? std::string(M::kName) : std::move(name);
    entry.description = std::move(description);
    entry.origin = std::move(origin);
    entry.receptors = M::kReceptors;
    entry.check_weight = std::move(check_weight);
    entry.add = [parse](NetworkBuilder& builder, const std::string& group, std::size_t size, const ParamMap& params) {
      typename M::Params p = parse(params);
      params.reject_unknown();
      return rethrow_at_field(params, [&] { return builder.add_group<M>(group, size, std::move(p)); });
    };
    if (kind == Kind::kGenerator) {
      add_generator(std::move(entry));
    } else {
      add_model(std::move(entry));
    }
  }

  template <LearningRule R, class Parse>
  void add_rule(Parse parse, std::string description, std::string origin = "builtin", std::string name = {}) {
    RuleEntry entry;
    entry.name = name.empty() ? std::string(R::kName) : std::move(name);
    entry.description = std::move(description);
    entry.origin = std::move(origin);
    entry.set = [parse](NetworkBuilder& builder, ProjectionId projection, const ParamMap& params) {
      typename R::Params p = parse(params);
      params.reject_unknown();
      rethrow_at_field(params, [&] {
        builder.set_learning_rule<R>(projection, std::move(p));
        return 0;
      });
    };
    add_rule(std::move(entry));
  }

  const ModelEntry* find_model(std::string_view name) const { return find(models_, name); }
  const ModelEntry* find_generator(std::string_view name) const { return find(generators_, name); }
  const RuleEntry* find_rule(std::string_view name) const { return find(rules_, name); }
  const GraphEntry* find_graph_format(std::string_view extension) const { return find(graph_formats_, extension); }
  std::vector<std::string> model_names() const { return names(models_); }
  std::vector<std::string> generator_names() const { return names(generators_); }
  std::vector<std::string> rule_names() const { return names(rules_); }
  std::vector<std::string> graph_format_names() const { return names(graph_formats_); }

  // Plug-in files registered into this registry (circuit::load_plugin records each by its canonical
  // path), so that a file named twice (--plugin and a circuit's `plugins:`) registers once.
  void add_plugin_file(std::string path) { plugin_files_.insert(std::move(path)); }
  bool has_plugin_file(std::string_view path) const { return plugin_files_.count(path) != 0; }

  // A ConfigError thrown by `f` whose field is a key of `params` is re-thrown at that key's location.
  template <class F>
  static auto rethrow_at_field(const ParamMap& params, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const ConfigError& e) {
      if (params.has(e.field())) params.fail(e.field(), strip_prefix(e));
      throw;
    }
  }

 private:
  static std::string strip_prefix(const ConfigError& e);
  template <class Entry>
  static void add(std::map<std::string, Entry, std::less<>>& table, Entry entry, const char* kind);
  template <class Entry>
  static const Entry* find(const std::map<std::string, Entry, std::less<>>& table, std::string_view name) {
    const auto it = table.find(name);
    return it == table.end() ? nullptr : &it->second;
  }
  template <class Entry>
  static std::vector<std::string> names(const std::map<std::string, Entry, std::less<>>& table) {
    std::vector<std::string> out;
    for (const auto& [name, entry] : table) out.push_back(name);
    return out;
  }

  std::map<std::string, ModelEntry, std::less<>> models_;
  std::map<std::string, ModelEntry, std::less<>> generators_;
  std::map<std::string, RuleEntry, std::less<>> rules_;
  std::map<std::string, GraphEntry, std::less<>> graph_formats_;
  std::set<std::string, std::less<>> plugin_files_;
};

}  // namespace ganglion::runtime
