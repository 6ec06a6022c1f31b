#include "kernels/circuit/circuit.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "kernels/circuit/plugin_loader.h"
#include "kernels/circuit/run_folder.h"
#include "kernels/loihi_lif.h"
#include "runtime/random.h"

namespace ganglion::circuit {
namespace fs = std::filesystem;
using runtime::ParamMap;
using runtime::ParamValue;

namespace {

[[noreturn]] void fail(const SourceLocation& at, const std::string& field, const std::string& what) {
  throw ConfigError(at.to_string(), field, what);
}

// True for "FILE:LINE:COL", the form of every error that already points into a circuit file.
bool has_location(const std::string& where) {
  std::size_t end = where.size();
  for (int part = 0; part < 2; ++part) {
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(where[begin - 1])) != 0) --begin;
    if (begin == end || begin == 0 || where[begin - 1] != ':') return false;
    end = begin - 1;
  }
  return true;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

using runtime::ConfigMap;

const Node& expect_list(const Node& n, const std::string& path, const char* of) {
  if (n.kind != Node::Kind::kSequence) {
    fail(n.location, path, std::string("expected a list of ") + of + ", found " + Node::kind_name(n.kind));
  }
  return n;
}

std::string item_path(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

using runtime::scalar_integer;
using runtime::scalar_number;

// A `params:` map of scalars, as the registry's factories read it.
ParamMap param_map(const Node* node, const std::string& path, const SourceLocation& owner) {
  ParamMap map(path, node != nullptr ? node->location : owner);
  if (node == nullptr || node->kind == Node::Kind::kNull) return map;
  if (node->kind != Node::Kind::kMap) fail(node->location, path, std::string("expected a map of parameters, found ") + Node::kind_name(node->kind));
  for (std::size_t i = 0; i < node->entries.size(); ++i) {
    const auto& [key, value] = node->entries[i];
    if (value.kind != Node::Kind::kScalar) {
      fail(value.location, path + "." + key, std::string("expected a scalar parameter value, found ") + Node::kind_name(value.kind));
    }
    map.set(key, ParamValue{value.scalar, value.location, path + "." + key, node->key_locations[i]});
  }
  return map;
}

// Recorder and output files stay inside the run folder: the normal form of a relative name (run_folder.h).
std::string checked_file(const Node& n, const std::string& path) {
  const auto normal = normal_run_file(n.scalar);
  if (!normal) {
    fail(n.location, path, "expected a relative file name inside the run folder, got '" + n.scalar + "'");
  }
  return *normal;
}

// A plug-in a circuit names under `plugins:`, with its path resolved against the directory of the file
// that names it (an included file's plug-ins are relative to that file).
struct NamedPlugin {
  fs::path path;
  SourceLocation location;
  std::string field;
};

// A file named in a circuit, relative to the directory of the file that names it.
fs::path relative_to_naming_file(const Node& item) {
  const fs::path given(item.scalar);
  return given.is_absolute() ? given : (fs::path(item.location.file).parent_path() / given).lexically_normal();
}

std::vector<NamedPlugin> named_plugins(const Node& root) {
  std::vector<NamedPlugin> out;
  const Node* list = root.find("plugins");
  if (list == nullptr) return out;
  expect_list(*list, "plugins", "plug-in library paths");
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const Node& item = list->items[i];
    const std::string field = item_path("plugins", i);
    if (item.kind != Node::Kind::kScalar || item.scalar.empty()) fail(item.location, field, "expected a plug-in library path");
    out.push_back({relative_to_naming_file(item), item.location, field});
  }
  return out;
}

// Whether the plug-in at `path` was loaded into `registry` (circuit::load_plugin records it).
bool plugin_loaded(const fs::path& path, const runtime::Registry& registry) {
  return registry.has_plugin_file(plugin_file_key(path));
}

bool format_is_npy(ConfigMap& r, const std::string& file) {
  const Node* f = r.get("format");
  if (f == nullptr) return file.size() >= 4 && file.compare(file.size() - 4, 4, ".npy") == 0;
  if (f->kind == Node::Kind::kScalar && f->scalar == "csv") return false;
  if (f->kind == Node::Kind::kScalar && f->scalar == "npy") return true;
  fail(f->location, r.field("format"), "expected csv or npy, got '" + f->scalar + "'");
}

struct GroupInfo {
  GroupId id;
  std::uint64_t size;
  const runtime::ModelEntry* entry;
  SourceLocation location;
};

class Builder {
 public:
  Builder(Document document, const runtime::Registry& registry, const CircuitOptions& options)
      : registry_(registry), options_(options) {
    circuit_.document = std::move(document);
  }

  Circuit build() {
    const Node& root = circuit_.document.root;
    ConfigMap top(root, "", "a circuit");
    top.get("format");
    top.get("include");
    top.get("params");
    top.get("plugins");
    top.get("nir");  // the NIR graph a converted circuit came from: read by the NIR exporter, not here
    for (const NamedPlugin& plugin : named_plugins(root)) {
      if (!plugin_loaded(plugin.path, registry_)) {
        fail(plugin.location, plugin.field,
             "plug-in '" + plugin.path.string() + "' is not loaded: load the circuit with a registry it can be loaded into");
      }
      circuit_.plugins.push_back(plugin.path);
    }
    circuit_.name = top.text("name", "");
    circuit_.description = top.text("description", "");
    if (!circuit_.document.files.empty()) circuit_.file = circuit_.document.files.front();

    runtime::NetworkConfig config = network_config(top.get("network"));
    builder_ = std::make_unique<runtime::NetworkBuilder>(rethrow(root.location, "network", [&] {
      return runtime::NetworkBuilder(config);
    }));
    if (const Node* n = top.get("modulators")) modulators(*n);
    // Neuron ids follow the file: the groups and inputs sections in the order they appear, each in list order.
    bool inputs_first = false;
    for (const auto& entry : root.entries) {
      if (entry.first == "groups" || entry.first == "inputs") {
        inputs_first = entry.first == "inputs";
        break;
      }
    }
    for (const bool inputs : {inputs_first, !inputs_first}) {
      const char* section = inputs ? "inputs" : "groups";
      if (const Node* n = top.get(section)) groups(*n, section, inputs);
    }
    if (const Node* n = top.get("cores")) cores(*n);
    check_cores(root);
    if (const Node* n = top.get("connections")) connections(*n);
    if (const Node* n = top.get("recorders")) recorders(*n);
    if (const Node* n = top.get("bindings")) bindings(*n);
    if (const Node* n = top.get("energy")) energy(*n);
    if (circuit_.energy_profiles.empty()) circuit_.energy_profiles.push_back("loihi");
    top.reject_unknown();

    const Node* net_node = root.find("network");
    const SourceLocation& build_at = net_node != nullptr ? net_node->location : root.location;
    circuit_.network = std::make_unique<runtime::Network>(
        rethrow(build_at, "network", [&] { return std::move(*builder_).build(); }));
    return std::move(circuit_);
  }

 private:
  template <class F>
  auto rethrow(const SourceLocation& at, const std::string& path, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const ConfigError& e) {
      if (has_location(e.where())) throw;
      fail(at, path, e.what());
    }
  }

  runtime::NetworkConfig network_config(const Node* node) {
    runtime::NetworkConfig c;
    c.max_synapses = options_.limits.max_synapses;
    if (node != nullptr) {
      ConfigMap r(*node, "network", "network settings");
      c.max_delay = static_cast<std::uint32_t>(r.integer("max_delay", c.max_delay, 1, 255));
      c.mesh_width = static_cast<std::uint32_t>(r.integer("mesh_width", c.mesh_width, 1, 1 << 16));
      c.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
      c.max_synapses = static_cast<std::uint64_t>(
          r.integer("max_synapses", static_cast<std::int64_t>(c.max_synapses), 1, static_cast<std::int64_t>(options_.limits.max_synapses)));
      if (const Node* limits = r.get("limits")) {
        if (limits->kind == Node::Kind::kScalar && limits->scalar == "unlimited") {
          c.limits = runtime::CoreLimits::unlimited();
        } else {
          ConfigMap l(*limits, "network.limits", "core limits or 'unlimited'");
          constexpr std::int64_t kMax = std::numeric_limits<std::uint32_t>::max();
          c.limits.compartments = static_cast<std::uint32_t>(l.integer("compartments", c.limits.compartments, 0, kMax));
          c.limits.fan_in = static_cast<std::uint32_t>(l.integer("fan_in", c.limits.fan_in, 0, kMax));
          c.limits.fan_out = static_cast<std::uint32_t>(l.integer("fan_out", c.limits.fan_out, 0, kMax));
          l.reject_unknown();
        }
      }
      r.reject_unknown();
    }
    if (options_.seed) c.seed = *options_.seed;
    config_ = c;
    return c;
  }

  void modulators(const Node& node) {
    expect_list(node, "modulators", "modulators");
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string path = item_path("modulators", i);
      ConfigMap r(node.items[i], path, "a modulator");
      const Node& name = r.scalar_node("name", "a modulator name");
      ModulatorSource source;
      source.name = name.scalar;
      source.modulator = rethrow(name.location, path + ".name", [&] { return builder_->add_modulator(name.scalar); });
      modulator_ids_[name.scalar] = source.modulator;
      if (const Node* s = r.get("source")) {
        ConfigMap sr(*s, path + ".source", "a modulator source");
        const Node* constant = sr.get("constant");
        const Node* event = sr.get("event");
        const Node* schedule = sr.get("schedule");
        const int given = (constant != nullptr) + (event != nullptr) + (schedule != nullptr);
        if (given != 1) fail(s->location, path + ".source", "expected exactly one of: constant, event, schedule");
        if (constant != nullptr) {
          source.kind = ModulatorSource::Kind::kConstant;
          source.constant = scalar_number(*constant, path + ".source.constant");
        } else if (event != nullptr) {
          source.kind = ModulatorSource::Kind::kEvent;
          if (event->kind != Node::Kind::kScalar || !parse_event_kind(event->scalar)) {
            fail(event->location, path + ".source.event",
                 "expected an event kind (sensor_sample, movement_done, reward, stop, fault, frame, spike_input, or a number >= 1000)");
          }
          source.event = *parse_event_kind(event->scalar);
          if (sr.get("channel") != nullptr) source.code = sr.integer("channel", std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
        } else {
          source.kind = ModulatorSource::Kind::kSchedule;
          expect_list(*schedule, path + ".source.schedule", "[tick, value] pairs");
          Tick last = -1;
          for (std::size_t k = 0; k < schedule->items.size(); ++k) {
            const Node& pair = schedule->items[k];
            const std::string pp = item_path(path + ".source.schedule", k);
            if (pair.kind != Node::Kind::kSequence || pair.items.size() != 2) fail(pair.location, pp, "expected [tick, value]");
            const Tick t = scalar_integer(pair.items[0], pp + "[0]", 0, std::numeric_limits<std::int64_t>::max());
            if (t <= last) fail(pair.items[0].location, pp + "[0]", "ticks must be strictly ascending");
            last = t;
            source.schedule.emplace_back(t, scalar_number(pair.items[1], pp + "[1]"));
          }
        }
        sr.reject_unknown();
      }
      r.reject_unknown();
      circuit_.modulator_sources.push_back(std::move(source));
    }
  }

  std::optional<runtime::ModulatorId> find_modulator(std::string_view name) const {
    const auto it = modulator_ids_.find(std::string(name));
    if (it == modulator_ids_.end()) return std::nullopt;
    return it->second;
  }

  void groups(const Node& node, const std::string& section, bool inputs) {
    expect_list(node, section, inputs ? "inputs" : "neuron groups");
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string path = item_path(section, i);
      ConfigMap r(node.items[i], path, inputs ? "an input" : "a neuron group");
      const Node& name = r.scalar_node("name", "a group name");
      if (name.scalar.empty()) fail(name.location, path + ".name", "must not be empty");
      if (group_info_.count(name.scalar) != 0) {
        fail(name.location, path + ".name", "a group named '" + name.scalar + "' already exists (" +
                                               group_info_.at(name.scalar).location.to_string() + ")");
      }
      if (const Node* graph = inputs ? nullptr : r.get("graph")) {
        include_graph(r, name, *graph, path);
        continue;
      }
      const runtime::ModelEntry* entry = nullptr;
      const Node* kind_node = nullptr;
      std::string kind;
      if (inputs) {
        kind_node = &r.scalar_node("generator", "a generator: constant, periodic, poisson, device, or a registered generator");
        kind = kind_node->scalar;
        if (kind == "constant") {
          constant_input(r, name, path);
          r.reject_unknown();
          continue;
        }
        const std::string generator = kind == "periodic" ? "periodic_source"
                                      : kind == "poisson" ? "poisson_source"
                                      : (kind == "device" || kind == "relay") ? "relay_source"
                                                                              : kind;
        entry = registry_.find_generator(generator);
        if (entry == nullptr) entry = registry_.find_model(generator);
        if (entry == nullptr) {
          fail(kind_node->location, path + ".generator",
               "unknown generator '" + kind + "'; expected constant, periodic, poisson, device, or one of: " +
                   join(registry_.generator_names()));
        }
      } else {
        kind_node = &r.scalar_node("model", "a neuron model name");
        entry = registry_.find_model(kind_node->scalar);
        if (entry == nullptr) entry = registry_.find_generator(kind_node->scalar);
        if (entry == nullptr) {
          std::vector<std::string> names = registry_.model_names();
          for (auto& g : registry_.generator_names()) names.push_back(g);
          fail(kind_node->location, path + ".model",
               "unknown model '" + kind_node->scalar + "'; registered models: " + join(names) +
                   " (a plug-in can add more: --plugin PATH)");
        }
      }
      const Node& size_node = r.scalar_node("size", "a neuron count");
      const std::int64_t max_size = static_cast<std::int64_t>(options_.limits.max_neurons);
      const auto size = runtime::parse_integer(size_node.scalar);
      if (!size || *size < 1) fail(size_node.location, path + ".size", "expected a neuron count >= 1, got '" + size_node.scalar + "'");
      if (*size > max_size || neurons_ + static_cast<std::uint64_t>(*size) > options_.limits.max_neurons) {
        fail(size_node.location, path + ".size",
             size_node.scalar + " neurons would take the circuit past the limit of " +
                 std::to_string(options_.limits.max_neurons) + " neurons");
      }
      const ParamMap params = param_map(r.get("params"), path + ".params", r.location());
      std::optional<std::int64_t> core;
      if (r.get("core") != nullptr) core = r.integer("core", 0, options_.limits.max_cores - 1);
      r.reject_unknown();
      const GroupId id = rethrow(name.location, path, [&] {
        return entry->add(*builder_, name.scalar, static_cast<std::size_t>(*size), params);
      });
      neurons_ += static_cast<std::uint64_t>(*size);
      group_info_.emplace(name.scalar, GroupInfo{id, static_cast<std::uint64_t>(*size), entry, name.location});
      if (core) place(id, static_cast<std::uint32_t>(*core), node.items[i].location, path + ".core");
    }
  }

  // A group entry `graph: FILE` with `params`: the graph format registered for FILE's extension adds the
  // graph's groups, named NAME/<node>; its bindable Output nodes become other names of the groups whose
  // spikes they are, and its biases constant inputs.
  void include_graph(ConfigMap& r, const Node& name, const Node& graph, const std::string& path) {
    const std::string field = path + ".graph";
    if (graph.kind != Node::Kind::kScalar || graph.scalar.empty()) {
      fail(graph.location, field, "expected a graph file, e.g. controller.nir");
    }
    const fs::path file = relative_to_naming_file(graph);
    const std::string extension = file.extension().string();
    const runtime::GraphEntry* format = registry_.find_graph_format(extension);
    if (format == nullptr) {
      const std::vector<std::string> known = registry_.graph_format_names();
      fail(graph.location, field, "no graph format reads '" + extension + "' files" +
                                      (known.empty() ? " in this program" : "; known: " + join(known)));
    }
    const ParamMap params = param_map(r.get("params"), path + ".params", r.location());
    r.reject_unknown();
    const runtime::IncludedGraph included =
        rethrow(graph.location, field, [&] { return format->add(*builder_, name.scalar, file, params); });
    std::map<GroupId, GroupInfo> by_id;
    for (const auto& g : included.groups) {
      const runtime::ModelEntry* entry = registry_.find_model(g.model);
      if (entry == nullptr) entry = registry_.find_generator(g.model);
      if (entry == nullptr) fail(graph.location, field, "its group '" + g.name + "' is of model '" + g.model + "', which is not registered");
      const GroupInfo info{g.id, builder_->group(g.id).size(), entry, graph.location};
      neurons_ += info.size;
      if (neurons_ > options_.limits.max_neurons) {
        fail(graph.location, field, "the graph's groups take the circuit past the limit of " +
                                        std::to_string(options_.limits.max_neurons) + " neurons");
      }
      add_group_name(g.name, info, field);
      by_id.emplace(g.id, info);
    }
    for (const auto& output : included.outputs) {
      if (output.group) {
        add_group_name(output.name, by_id.at(*output.group), field);
      } else {
        unbound_outputs_.emplace(output.name, output.unbound);
      }
    }
    for (const auto& bias : included.biases) {
      circuit_.constant_inputs.push_back({builder_->group(bias.group).name() + ".bias", bias.group, bias.neurons, bias.value,
                                          0, bias.begin, runtime::Simulator::kForever});
    }
  }

  void add_group_name(const std::string& name, const GroupInfo& info, const std::string& field) {
    if (group_info_.count(name) != 0) {
      fail(info.location, field, "a group named '" + name + "' already exists (" + group_info_.at(name).location.to_string() + ")");
    }
    group_info_.emplace(name, info);
  }

  void place(GroupId id, std::uint32_t core, const SourceLocation& at, const std::string& path) {
    placements_[id] = core;
    rethrow(at, path, [&] {
      builder_->place(id, core);
      return 0;
    });
  }

  const GroupInfo& group_ref(const Node& n, const std::string& path) {
    if (n.kind != Node::Kind::kScalar) fail(n.location, path, "expected a group name");
    const auto it = group_info_.find(n.scalar);
    if (const auto unbound = unbound_outputs_.find(n.scalar); it == group_info_.end() && unbound != unbound_outputs_.end()) {
      fail(n.location, path, "'" + n.scalar + "' is an Output node that a circuit cannot read: " + unbound->second);
    }
    if (it == group_info_.end()) {
      std::vector<std::string> names;
      for (const auto& [k, v] : group_info_) names.push_back(k);
      fail(n.location, path, "no group or input named '" + n.scalar + "'" + (names.empty() ? "" : "; known: " + join(names)));
    }
    return it->second;
  }

  // Explicit indices in [0, size), or all of them (the first `default_cap` when the group is larger).
  std::vector<std::uint32_t> neuron_list(const Node* n, const std::string& path, std::uint64_t size,
                                         std::uint64_t default_cap = std::numeric_limits<std::uint64_t>::max()) {
    std::vector<std::uint32_t> out;
    if (n == nullptr || n->kind == Node::Kind::kNull) {
      for (std::uint64_t i = 0; i < std::min(size, default_cap); ++i) out.push_back(static_cast<std::uint32_t>(i));
      return out;
    }
    expect_list(*n, path, "neuron indices");
    for (std::size_t k = 0; k < n->items.size(); ++k) {
      out.push_back(static_cast<std::uint32_t>(
          scalar_integer(n->items[k], item_path(path, k), 0, static_cast<std::int64_t>(size) - 1)));
    }
    return out;
  }

  void constant_input(ConfigMap& r, const Node& name, const std::string& path) {
    ConstantInput in;
    in.name = name.scalar;
    const GroupInfo& target = group_ref(r.require("target", "the group that receives the input"), path + ".target");
    in.group = target.id;
    in.value = static_cast<float>(r.number("value"));
    in.receptor = static_cast<std::uint32_t>(r.integer("receptor", 0, 0, static_cast<std::int64_t>(target.entry->receptors) - 1));
    in.neurons = neuron_list(r.get("neurons"), path + ".neurons", target.size);
    in.begin = r.integer("begin", 0, 0, std::numeric_limits<std::int64_t>::max());
    in.end = r.integer("end", runtime::Simulator::kForever, 0, std::numeric_limits<std::int64_t>::max());
    circuit_.constant_inputs.push_back(std::move(in));
  }

  void cores(const Node& node) {
    ConfigMap r(node, "cores", "a map of group name: first core");
    for (std::size_t i = 0; i < node.entries.size(); ++i) {
      const auto& [group, value] = node.entries[i];
      r.get(group);
      const std::string path = "cores." + group;
      const auto it = group_info_.find(group);
      if (it == group_info_.end()) fail(node.key_locations[i], path, "no group or input named '" + group + "'");
      const auto core = scalar_integer(value, path, 0, options_.limits.max_cores - 1);
      place(it->second.id, static_cast<std::uint32_t>(core), value.location, path);
    }
  }

  // Upper bound of the cores the partition can use, checked before the builder allocates any.
  void check_cores(const Node& root) {
    const std::uint64_t capacity = config_.limits.compartments;
    std::uint64_t estimate = 1;
    std::uint32_t highest = 0;
    for (const auto& [name, info] : group_info_) {
      if (builder_->group(info.id).name() != name) continue;  // a graph's Output: another name of a group
      if (capacity != 0) estimate += (info.size + capacity - 1) / capacity;
    }
    for (const auto& [group, core] : placements_) highest = std::max(highest, core);
    estimate += highest;
    if (estimate > options_.limits.max_cores) {
      fail(root.location, "network.limits.compartments",
           "the groups need up to " + std::to_string(estimate) + " cores of " + std::to_string(capacity) +
               " compartments, over the limit of " + std::to_string(options_.limits.max_cores) + " cores");
    }
  }

  void connections(const Node& node) {
    expect_list(node, "connections", "connections");
    for (std::size_t i = 0; i < node.items.size(); ++i) connection(node.items[i], item_path("connections", i));
  }

  void connection(const Node& node, const std::string& path) {
    ConfigMap r(node, path, "a connection");
    const Node& pre_node = r.require("pre", "the presynaptic group");
    const Node& post_node = r.require("post", "the postsynaptic group");
    const GroupInfo& pre = group_ref(pre_node, path + ".pre");
    const GroupInfo& post = group_ref(post_node, path + ".post");
    runtime::ProjectionSpec spec;
    spec.name = r.text("name", pre_node.scalar + "->" + post_node.scalar);
    spec.pre = pre.id;
    spec.post = post.id;
    spec.delay = static_cast<std::uint32_t>(r.integer("delay", 1, 1, config_.max_delay));
    spec.receptor = static_cast<std::uint32_t>(r.integer("receptor", 0, 0, static_cast<std::int64_t>(post.entry->receptors) - 1));
    const int exponent = static_cast<int>(r.integer("weight_exponent", 0, -8, 7));
    const double scale = std::ldexp(1.0, exponent);
    // loihi_lif quantises each projection's mantissas as a whole, and scales them after (loihi_wiring).
    auto* loihi = dynamic_cast<runtime::NeuronGroup<kernels::LoihiLif>*>(&builder_->group(post.id));
    const Node* weight_node = r.get("weight");
    double low = 0.0, high = 0.0;
    bool uniform = false;
    const std::string weight_path = path + ".weight";
    if (weight_node != nullptr && weight_node->kind == Node::Kind::kMap) {
      ConfigMap w(*weight_node, weight_path, "a weight");
      const Node& range = w.require("uniform", "[low, high]");
      if (range.kind != Node::Kind::kSequence || range.items.size() != 2) fail(range.location, weight_path + ".uniform", "expected [low, high]");
      low = scalar_number(range.items[0], weight_path + ".uniform[0]");
      high = scalar_number(range.items[1], weight_path + ".uniform[1]");
      if (low > high) fail(range.location, weight_path + ".uniform", "expected low <= high");
      uniform = true;
      w.reject_unknown();
    } else if (weight_node != nullptr) {
      low = high = scalar_number(*weight_node, weight_path);
    }
    auto check_weight = [&](double w, const SourceLocation& at, const std::string& at_path) {
      if (post.entry->check_weight) {
        if (auto problem = post.entry->check_weight(w)) fail(at, at_path, *problem);
      }
      const double scaled = loihi != nullptr ? w : w * scale;
      if (!std::isfinite(static_cast<float>(w * scale))) fail(at, at_path, "the weight does not fit a float");
      return static_cast<float>(scaled);
    };
    const Node& conn = r.require("connectivity", "all_to_all, one_to_one, or a map with fixed_probability, list or matrix");
    const std::string conn_path = path + ".connectivity";
    const double pre_n = static_cast<double>(pre.size), post_n = static_cast<double>(post.size);
    double expected = 0.0;
    bool generated = true;
    if (conn.kind == Node::Kind::kScalar && conn.scalar == "all_to_all") {
      spec.connectivity = runtime::Connectivity::all_to_all();
      expected = pre_n * post_n;
    } else if (conn.kind == Node::Kind::kScalar && conn.scalar == "one_to_one") {
      if (pre.size != post.size) fail(conn.location, conn_path, "one_to_one needs groups of equal size (" + std::to_string(pre.size) + " and " + std::to_string(post.size) + ")");
      spec.connectivity = runtime::Connectivity::one_to_one();
      expected = pre_n;
    } else if (conn.kind == Node::Kind::kMap) {
      ConfigMap c(conn, conn_path, "connectivity");
      const Node* all = c.get("all_to_all");
      const Node* probability = c.get("fixed_probability");
      const Node* list = c.get("list");
      const Node* matrix = c.get("matrix");
      if ((all != nullptr) + (probability != nullptr) + (list != nullptr) + (matrix != nullptr) != 1) {
        fail(conn.location, conn_path, "expected exactly one of: all_to_all, fixed_probability, list, matrix");
      }
      const bool allow_self = c.boolean("allow_self", true);
      if (all != nullptr) {
        if (all->kind != Node::Kind::kNull && !(all->kind == Node::Kind::kScalar && all->scalar == "true")) {
          fail(all->location, conn_path + ".all_to_all", "expected true (or nothing)");
        }
        spec.connectivity = runtime::Connectivity::all_to_all(allow_self);
        expected = pre_n * post_n;
      } else if (probability != nullptr) {
        const double p = scalar_number(*probability, conn_path + ".fixed_probability");
        if (p < 0.0 || p > 1.0) fail(probability->location, conn_path + ".fixed_probability", "expected a probability in [0, 1], got " + probability->scalar);
        const auto seed = static_cast<std::uint64_t>(c.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
        spec.connectivity = runtime::Connectivity::fixed_probability(p, seed, allow_self);
        // Bound by the expectation plus six standard deviations, so a legal draw never trips it.
        expected = p * pre_n * post_n + 6.0 * std::sqrt(p * (1.0 - p) * pre_n * post_n);
      } else {
        generated = false;
        std::vector<runtime::Connectivity::Synapse> synapses;
        if (list != nullptr) {
          list_synapses(*list, conn_path + ".list", pre, post, spec.delay, check_weight, synapses);
        } else {
          matrix_synapses(*matrix, conn_path + ".matrix", pre, post, spec.delay, check_weight, synapses);
        }
        expected = static_cast<double>(synapses.size());
        spec.connectivity = runtime::Connectivity::explicit_list(std::move(synapses));
      }
      c.reject_unknown();
    } else {
      fail(conn.location, conn_path, "expected all_to_all, one_to_one, or a map with fixed_probability, list or matrix");
    }
    if (generated) {
      if (weight_node == nullptr) fail(node.location, weight_path, "is required for generated connectivity (a number or {uniform: [low, high]})");
      if (uniform && post.entry->check_weight) {
        fail(weight_node->location, weight_path, "uniform weights cannot be used here: " + *post.entry->check_weight(0.5));
      }
      spec.weight = runtime::WeightInit::uniform(check_weight(low, weight_node->location, weight_path),
                                                  check_weight(high, weight_node->location, weight_path));
    } else if (weight_node != nullptr) {
      fail(weight_node->location, weight_path, "an explicit list or matrix carries its own weights");
    }
    synapses_ += expected;
    if (synapses_ > static_cast<double>(config_.max_synapses)) {
      fail(conn.location, conn_path, "would take the circuit to about " + std::to_string(static_cast<std::uint64_t>(synapses_)) +
                                         " synapses, over the limit of " + std::to_string(config_.max_synapses));
    }
    check_fan_out(pre, post, expected, conn.location, conn_path);
    if (loihi != nullptr) {
      const SourceLocation& weight_at = weight_node != nullptr ? weight_node->location : conn.location;
      const Node* exponent_node = r.get("weight_exponent");
      loihi_wiring(*loihi, spec, exponent, pre, post, weight_at, generated ? weight_path : conn_path,
                   exponent_node != nullptr ? exponent_node->location : node.location, path + ".weight_exponent");
    }
    const Node* rule = r.get("rule");
    r.reject_unknown();
    const std::string name = spec.name;
    const ProjectionId id = rethrow(node.location, path, [&] { return builder_->connect(std::move(spec)); });
    connection_names_.push_back(name);
    if (rule != nullptr) learning_rule(*rule, path + ".rule", id);
  }

  // A connection onto loihi_lif, as Lava's PyDenseModelBitAcc takes it (kernels/loihi_lif.h): the
  // projection's mantissas are quantised together, then scaled by 2^e when e >= 0 (receptor 0), or
  // given a receptor of their own that the neuron shifts right by -e. Each receptor's sum onto a neuron
  // must stay within 2^24 to be exact in float; counted here with every pre neuron of a generated
  // connection (an upper bound for fixed_probability), including constant inputs on receptor 0.
  void loihi_wiring(runtime::NeuronGroup<kernels::LoihiLif>& group, runtime::ProjectionSpec& spec, int exponent,
                    const GroupInfo& pre, const GroupInfo& post, const SourceLocation& weight_at,
                    const std::string& weight_path, const SourceLocation& exponent_at, const std::string& exponent_path) {
    using Kind = runtime::Connectivity::Kind;
    const bool listed = spec.connectivity.kind == Kind::kList;
    std::vector<double> mantissas;
    if (listed) {
      for (const auto& synapse : spec.connectivity.list) mantissas.push_back(synapse.weight);
    } else {
      mantissas.push_back(spec.weight.low);
    }
    const kernels::LoihiLif::Quantised q = kernels::LoihiLif::quantise_weights(mantissas);
    circuit_.loihi_weights_clipped += q.clipped;
    circuit_.loihi_weights_truncated += q.truncated;
    const double scale = exponent >= 0 ? std::ldexp(1.0, exponent) : 1.0;
    if (exponent < 0) {
      auto& params = group.params_for_wiring();
      spec.receptor = rethrow(exponent_at, exponent_path, [&] {
        return kernels::LoihiLif::add_shifted_receptor(params, exponent, "group '" + group.name() + "'");
      });
    }
    if (listed) {
      for (std::size_t k = 0; k < mantissas.size(); ++k) spec.connectivity.list[k].weight = static_cast<float>(mantissas[k] * scale);
    } else {
      spec.weight = runtime::WeightInit::constant(static_cast<float>(mantissas[0] * scale));
    }
    // Per post neuron: receptor 0's running sum of |input| (kept across connections), or this
    // projection's own on a shifted receptor.
    std::vector<double> own;
    std::vector<double>* sums = &own;
    if (exponent >= 0) {
      auto [it, added] = loihi_input_.try_emplace(post.id, post.size, 0.0);
      if (added) {
        for (const ConstantInput& in : circuit_.constant_inputs) {
          if (in.group != post.id) continue;
          for (std::uint32_t n : in.neurons) it->second[n] += std::abs(static_cast<double>(in.value));
        }
      }
      sums = &it->second;
    } else {
      own.assign(post.size, 0.0);
    }
    if (listed) {
      for (const auto& synapse : spec.connectivity.list) (*sums)[synapse.post] += std::abs(static_cast<double>(synapse.weight));
    } else {
      const double magnitude = std::abs(static_cast<double>(spec.weight.low));
      const double per_neuron = spec.connectivity.kind == Kind::kOneToOne ? magnitude : magnitude * static_cast<double>(pre.size);
      for (double& sum : *sums) sum += per_neuron;
    }
    const auto worst = std::max_element(sums->begin(), sums->end());
    if (worst != sums->end() && *worst > kernels::LoihiLif::kExactInputBound) {
      fail(weight_at, weight_path,
           "loihi_lif sums its input exactly only up to 2^24 per neuron, receptor and tick; with this connection, "
           "neuron " + std::to_string(worst - sums->begin()) + " of '" + group.name() + "' could receive " +
               std::to_string(static_cast<std::uint64_t>(*worst)) + " in one tick");
    }
  }

  // Fan-out over core capacity, for a connection on its own: the routes out of one core are at least
  // the pre neurons on it times the destination cores of its targets.
  void check_fan_out(const GroupInfo& pre, const GroupInfo& post, double expected, const SourceLocation& at, const std::string& path) {
    const std::uint64_t fan_out = config_.limits.fan_out;
    const std::uint64_t capacity = config_.limits.compartments;
    if (fan_out == 0 || capacity == 0 || expected == 0.0) return;
    const double pre_on_core = static_cast<double>(std::min<std::uint64_t>(pre.size, capacity));
    const double dest_cores = std::ceil(static_cast<double>(post.size) / static_cast<double>(capacity));
    const double per_pre = std::min(dest_cores, expected / static_cast<double>(pre.size));
    if (pre_on_core * std::max(1.0, std::floor(per_pre)) > static_cast<double>(fan_out)) {
      fail(at, path, "needs about " + std::to_string(static_cast<std::uint64_t>(pre_on_core * std::floor(per_pre))) +
                         " outgoing routes from one core, over the core's fan-out capacity of " + std::to_string(fan_out));
    }
  }

  template <class Check>
  void list_synapses(const Node& list, const std::string& path, const GroupInfo& pre, const GroupInfo& post,
                     std::uint32_t delay, Check& check_weight, std::vector<runtime::Connectivity::Synapse>& out) {
    expect_list(list, path, "[pre, post, weight, delay?] entries");
    if (list.items.size() > options_.limits.max_list_entries) fail(list.location, path, "more than " + std::to_string(options_.limits.max_list_entries) + " entries");
    for (std::size_t k = 0; k < list.items.size(); ++k) {
      const Node& e = list.items[k];
      const std::string ep = item_path(path, k);
      if (e.kind != Node::Kind::kSequence || e.items.size() < 3 || e.items.size() > 4) fail(e.location, ep, "expected [pre, post, weight] or [pre, post, weight, delay]");
      runtime::Connectivity::Synapse s;
      s.pre = static_cast<std::uint32_t>(scalar_integer(e.items[0], ep + "[0]", 0, static_cast<std::int64_t>(pre.size) - 1));
      s.post = static_cast<std::uint32_t>(scalar_integer(e.items[1], ep + "[1]", 0, static_cast<std::int64_t>(post.size) - 1));
      s.weight = check_weight(scalar_number(e.items[2], ep + "[2]"), e.items[2].location, ep + "[2]");
      s.delay = e.items.size() == 4 ? static_cast<std::uint32_t>(scalar_integer(e.items[3], ep + "[3]", 1, config_.max_delay)) : delay;
      out.push_back(s);
    }
  }

  template <class Check>
  void matrix_synapses(const Node& matrix, const std::string& path, const GroupInfo& pre, const GroupInfo& post,
                       std::uint32_t delay, Check& check_weight, std::vector<runtime::Connectivity::Synapse>& out) {
    expect_list(matrix, path, "rows (one per presynaptic neuron)");
    if (matrix.items.size() != pre.size) fail(matrix.location, path, "expected " + std::to_string(pre.size) + " rows (the pre group's size), found " + std::to_string(matrix.items.size()));
    if (pre.size * post.size > options_.limits.max_list_entries) fail(matrix.location, path, "more than " + std::to_string(options_.limits.max_list_entries) + " entries");
    for (std::size_t j = 0; j < matrix.items.size(); ++j) {
      const Node& row = matrix.items[j];
      const std::string rp = item_path(path, j);
      if (row.kind != Node::Kind::kSequence || row.items.size() != post.size) {
        fail(row.location, rp, "expected a row of " + std::to_string(post.size) + " weights (the post group's size; ~ for no synapse)");
      }
      for (std::size_t i = 0; i < row.items.size(); ++i) {
        if (row.items[i].kind == Node::Kind::kNull) continue;
        const std::string wp = item_path(rp, i);
        out.push_back({static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(i),
                       check_weight(scalar_number(row.items[i], wp), row.items[i].location, wp), delay});
      }
    }
  }

  void learning_rule(const Node& node, const std::string& path, ProjectionId projection) {
    const Node* name_node = nullptr;
    const Node* params_node = nullptr;
    std::optional<ConfigMap> r;
    if (node.kind == Node::Kind::kScalar) {
      name_node = &node;
    } else {
      r.emplace(node, path, "a learning rule (a name, or {name, params})");
      name_node = &r->scalar_node("name", "a learning rule name");
      params_node = r->get("params");
      r->reject_unknown();
    }
    const runtime::RuleEntry* entry = registry_.find_rule(name_node->scalar);
    if (entry == nullptr) {
      fail(name_node->location, r ? path + ".name" : path,
           "unknown learning rule '" + name_node->scalar + "'; registered rules: " + join(registry_.rule_names()));
    }
    ParamMap params = param_map(params_node, path + ".params", node.location);
    params.set_modulator_resolver([this](std::string_view name) { return find_modulator(name); });
    rethrow(node.location, path, [&] {
      entry->set(*builder_, projection, params);
      if (!options_.plastic) builder_->clear_learning_rule(projection);
      return 0;
    });
  }

  void recorders(const Node& node) {
    expect_list(node, "recorders", "recorders");
    RunFolderNames files;
    for (const std::string& reserved : options_.reserved_files) files.claim(reserved, "the runner's own file", false);
    files.claim("actuators.csv", "the actuator log", false);
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const std::string path = item_path("recorders", i);
      ConfigMap r(node.items[i], path, "a recorder");
      const Node& kind = r.scalar_node("kind", "spikes, state or weights");
      const Node* file_node = r.get("file");
      std::string file;
      if (kind.scalar == "spikes") {
        const Node& group_node = r.require("group", "a group name");
        const GroupInfo& group = group_ref(group_node, path + ".group");
        SpikeRecorder rec;
        rec.group = builder_->group(group.id).name();
        file = file_node ? checked_file(*file_node, path + ".file") : file_name_part(group_node.scalar) + "_spikes.csv";
        rec.file = file;
        rec.npy = format_is_npy(r, file);
        rec.begin = r.integer("begin", 0, 0, std::numeric_limits<std::int64_t>::max());
        rec.end = r.integer("end", runtime::Simulator::kForever, 0, std::numeric_limits<std::int64_t>::max());
        circuit_.spike_recorders.push_back(std::move(rec));
      } else if (kind.scalar == "state") {
        const Node& group_node = r.require("group", "a group name");
        const GroupInfo& group = group_ref(group_node, path + ".group");
        StateRecorder rec;
        rec.group = builder_->group(group.id).name();
        rec.field = r.text("field");
        rec.neurons = neuron_list(r.get("neurons"), path + ".neurons", group.size, 1u << 16);
        file = file_node ? checked_file(*file_node, path + ".file")
                         : file_name_part(group_node.scalar) + "_" + file_name_part(rec.field) + ".csv";
        rec.file = file;
        rec.npy = format_is_npy(r, file);
        // The field must exist; StateProbe checks it against the built group at attach time too.
        circuit_.state_recorders.push_back(std::move(rec));
      } else if (kind.scalar == "weights") {
        const Node& connection = r.scalar_node("connection", "a connection name");
        if (std::find(connection_names_.begin(), connection_names_.end(), connection.scalar) == connection_names_.end()) {
          fail(connection.location, path + ".connection",
               "no connection named '" + connection.scalar + "'" +
                   (connection_names_.empty() ? "" : "; known: " + join(connection_names_)));
        }
        WeightRecorder rec;
        rec.connection = connection.scalar;
        rec.every = r.integer("every", 1, 1, std::numeric_limits<std::int64_t>::max());
        file = file_node ? checked_file(*file_node, path + ".file") : file_name_part(connection.scalar) + "_weights.csv";
        rec.file = file;
        rec.npy = format_is_npy(r, file);
        circuit_.weight_recorders.push_back(std::move(rec));
      } else {
        fail(kind.location, path + ".kind", "expected spikes, state or weights, got '" + kind.scalar + "'");
      }
      if (const auto earlier = files.claim(file, path + ".file", true)) {
        fail(file_node ? file_node->location : node.items[i].location, path + ".file",
             "'" + file + "' or its sidecar '" + file + ".json' is the same file as " + *earlier +
                 " (names in the run folder are compared after resolving './' and without case)");
      }
      r.reject_unknown();
    }
  }

  void bindings(const Node& node) {
    ConfigMap r(node, "bindings", "bindings (actuators, sensors)");
    if (const Node* a = r.get("actuators")) {
      expect_list(*a, "bindings.actuators", "actuator bindings");
      for (std::size_t i = 0; i < a->items.size(); ++i) {
        const std::string path = item_path("bindings.actuators", i);
        ConfigMap b(a->items[i], path, "an actuator binding");
        ActuatorBinding binding;
        binding.name = b.text("name");
        const GroupInfo& group = group_ref(b.require("group", "the group whose spikes drive the actuator"), path + ".group");
        binding.group = group.id;
        if (const Node* ch = b.get("channels")) {
          expect_list(*ch, path + ".channels", "channel numbers, one per neuron");
          if (ch->items.size() != group.size) fail(ch->location, path + ".channels", "expected " + std::to_string(group.size) + " channels (one per neuron of the group)");
          for (std::size_t k = 0; k < ch->items.size(); ++k) {
            binding.channels.push_back(static_cast<std::uint32_t>(scalar_integer(ch->items[k], item_path(path + ".channels", k), 0, 65535)));
          }
        } else {
          if (group.size > 65536) fail(a->items[i].location, path + ".channels", "a group this large needs explicit channels");
          for (std::uint64_t k = 0; k < group.size; ++k) binding.channels.push_back(static_cast<std::uint32_t>(k));
        }
        if (circuit_.find_actuator(binding.name)) fail(a->items[i].location, path + ".name", "duplicate actuator binding '" + binding.name + "'");
        b.reject_unknown();
        circuit_.actuators.push_back(std::move(binding));
      }
    }
    if (const Node* s = r.get("sensors")) {
      expect_list(*s, "bindings.sensors", "sensor bindings");
      for (std::size_t i = 0; i < s->items.size(); ++i) {
        const std::string path = item_path("bindings.sensors", i);
        ConfigMap b(s->items[i], path, "a sensor binding");
        SensorBinding binding;
        binding.name = b.text("name");
        const Node& event = b.scalar_node("event", "an event kind");
        const auto kind = parse_event_kind(event.scalar);
        if (!kind) fail(event.location, path + ".event", "expected an event kind (sensor_sample, movement_done, reward, stop, fault, frame, spike_input, or a number >= 1000), got '" + event.scalar + "'");
        binding.event = *kind;
        if (b.get("code") != nullptr) binding.code = b.integer("code", std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
        const GroupInfo& group = group_ref(b.require("group", "the relay group the event drives"), path + ".group");
        binding.group = group.id;
        binding.neuron = static_cast<std::uint32_t>(b.integer("neuron", 0, 0, static_cast<std::int64_t>(group.size) - 1));
        binding.value = static_cast<float>(b.number("value", 1.0));
        if (circuit_.find_sensor(binding.name)) fail(s->items[i].location, path + ".name", "duplicate sensor binding '" + binding.name + "'");
        b.reject_unknown();
        circuit_.sensors.push_back(std::move(binding));
      }
    }
    r.reject_unknown();
  }

  void energy(const Node& node) {
    ConfigMap r(node, "energy", "energy settings");
    if (const Node* p = r.get("profiles")) {
      expect_list(*p, "energy.profiles", "energy profile names");
      for (std::size_t i = 0; i < p->items.size(); ++i) {
        const Node& item = p->items[i];
        if (item.kind != Node::Kind::kScalar || item.scalar.empty()) fail(item.location, item_path("energy.profiles", i), "expected a profile name or path");
        if (std::find(circuit_.energy_profiles.begin(), circuit_.energy_profiles.end(), item.scalar) == circuit_.energy_profiles.end()) {
          circuit_.energy_profiles.push_back(item.scalar);
        }
      }
    }
    r.reject_unknown();
  }

  const runtime::Registry& registry_;
  const CircuitOptions& options_;
  Circuit circuit_;
  runtime::NetworkConfig config_;
  std::unique_ptr<runtime::NetworkBuilder> builder_;
  std::map<std::string, GroupInfo> group_info_;      // groups, inputs, and the bindable Outputs of graphs
  std::map<std::string, std::string> unbound_outputs_;  // the other Outputs of graphs: why not
  std::map<std::string, runtime::ModulatorId> modulator_ids_;
  std::vector<std::string> connection_names_;  // in file order, for weight recorders
  std::map<GroupId, std::uint32_t> placements_;
  std::map<GroupId, std::vector<double>> loihi_input_;  // loihi_wiring's receptor-0 sums per post neuron
  std::uint64_t neurons_ = 0;
  double synapses_ = 0.0;
};

// Scalars typed for JSON: integer, number, true/false, null, else string.
nlohmann::json to_json(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull: return nullptr;
    case Node::Kind::kScalar: {
      if (auto b = runtime::parse_boolean(n.scalar)) return *b;
      std::int64_t i = 0;
      const auto [end, ec] = std::from_chars(n.scalar.data(), n.scalar.data() + n.scalar.size(), i);
      if (ec == std::errc() && end == n.scalar.data() + n.scalar.size()) return i;
      if (auto d = runtime::parse_number(n.scalar)) return *d;
      return n.scalar;
    }
    case Node::Kind::kSequence: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& item : n.items) out.push_back(to_json(item));
      return out;
    }
    case Node::Kind::kMap: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& [k, v] : n.entries) out[k] = to_json(v);
      return out;
    }
  }
  return nullptr;
}

}  // namespace

const ActuatorBinding* Circuit::find_actuator(std::string_view binding) const {
  for (const auto& a : actuators) {
    if (a.name == binding) return &a;
  }
  return nullptr;
}

const SensorBinding* Circuit::find_sensor(std::string_view binding) const {
  for (const auto& s : sensors) {
    if (s.name == binding) return &s;
  }
  return nullptr;
}

nlohmann::json Circuit::resolved_json() const {
  nlohmann::json out = to_json(document.root);
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : document.files) files.push_back(f.string());
  out["files"] = files;
  return out;
}

std::optional<runtime::EventKind> parse_event_kind(std::string_view text) {
  using runtime::EventKind;
  if (text == "sensor_sample") return EventKind::kSensorSample;
  if (text == "movement_done") return EventKind::kMovementDone;
  if (text == "reward") return EventKind::kReward;
  if (text == "stop") return EventKind::kStop;
  if (text == "fault") return EventKind::kFault;
  if (text == "frame") return EventKind::kFrame;
  if (text == "spike_input") return EventKind::kSpikeInput;
  const auto number = runtime::parse_integer(text);
  if (number && *number >= static_cast<std::int64_t>(EventKind::kUser) && *number <= std::numeric_limits<std::uint32_t>::max()) {
    return static_cast<EventKind>(*number);
  }
  return std::nullopt;
}

Circuit build_circuit(Document document, const runtime::Registry& registry, const CircuitOptions& options) {
  return Builder(std::move(document), registry, options).build();
}

Circuit load_circuit(const fs::path& path, const runtime::Registry& registry, const CircuitOptions& options) {
  return build_circuit(load_document(path, options.document), registry, options);
}

Circuit parse_circuit(const std::string& text, const std::string& name, const runtime::Registry& registry,
                      const CircuitOptions& options) {
  return build_circuit(parse_document(text, name, options.document), registry, options);
}

Circuit build_circuit(Document document, runtime::Registry& registry, const CircuitOptions& options) {
  for (const NamedPlugin& plugin : named_plugins(document.root)) {
    try {
      load_plugin(plugin.path, registry);
    } catch (const ConfigError& e) {
      fail(plugin.location, plugin.field, e.what());
    }
  }
  return build_circuit(std::move(document), std::as_const(registry), options);
}

Circuit load_circuit(const fs::path& path, runtime::Registry& registry, const CircuitOptions& options) {
  return build_circuit(load_document(path, options.document), registry, options);
}

Circuit parse_circuit(const std::string& text, const std::string& name, runtime::Registry& registry,
                      const CircuitOptions& options) {
  return build_circuit(parse_document(text, name, options.document), registry, options);
}

}  // namespace ganglion::circuit
