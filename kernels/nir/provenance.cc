#include "kernels/nir/provenance.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <tuple>

#include "kernels/nir_neuron.h"
#include "kernels/sources.h"
#include "runtime/config_tree.h"

namespace ganglion::nir {
namespace {

using YamlNode = circuit::Node;
using kernels::NirNeuron;
using runtime::ConfigMap;
using runtime::config_fail;

// The `nir:` section is read with ConfigMap (runtime/config_tree.h): every error is located at the value or
// key it is about and names its field path.

// A required list: "expected <expected>, found a map" at the value otherwise.
const YamlNode& required_list(ConfigMap& map, std::string_view key, const std::string& expected) {
  const YamlNode& n = map.require(key, expected);
  if (n.kind != YamlNode::Kind::kSequence) {
    config_fail(n.location, map.field(key), "expected " + expected + ", found " + YamlNode::kind_name(n.kind));
  }
  return n;
}

// A required word that `parse` turns into an option: "expected value or subtract, got 'zero'".
template <typename Parse>
auto required_choice(ConfigMap& map, std::string_view key, const std::string& expected, Parse parse) {
  const YamlNode& n = map.scalar_node(key, expected);
  const auto value = parse(n.scalar);
  if (!value) config_fail(n.location, map.field(key), "expected " + expected + ", got '" + n.scalar + "'");
  return *value;
}

// {dtype, shape, values}: the values are read from the scalar text with strtof (float32) or strtod
// (float64), so they come back exactly as written.
Tensor read_tensor(const YamlNode& node, const std::string& path, const std::string& hdf5_path) {
  ConfigMap map(node, path, "a dataset {dtype, shape, values}");
  const YamlNode& dtype = map.scalar_node("dtype", "float32, float64 or int64");
  const YamlNode& shape = required_list(map, "shape", "a list of extents");
  const YamlNode& values = map.scalar_node("values", "the values, separated by spaces");
  map.reject_unknown();
  Tensor t;
  t.path = hdf5_path;
  t.dtype = dtype.scalar;
  if (t.dtype != "float32" && t.dtype != "float64" && t.dtype != "int64") {
    config_fail(dtype.location, map.field("dtype"), "expected float32, float64 or int64, got '" + t.dtype + "'");
  }
  t.integer = t.dtype == "int64";
  constexpr std::int64_t kMaxElements = std::int64_t{1} << 26;
  std::uint64_t count = 1;
  for (std::size_t k = 0; k < shape.items.size(); ++k) {
    const YamlNode& e = shape.items[k];
    const std::int64_t extent =
        runtime::scalar_integer(e, map.field("shape") + "[" + std::to_string(k) + "]", 0, kMaxElements);
    count *= static_cast<std::uint64_t>(extent);
    if (count > static_cast<std::uint64_t>(kMaxElements)) {
      config_fail(e.location, map.field("shape"), "holds more than 2^26 elements");
    }
    t.shape.push_back(extent);
  }
  const std::string values_field = map.field("values");
  const char* p = values.scalar.c_str();
  while (true) {
    while (*p == ' ') ++p;
    if (*p == '\0') break;
    if (t.values.size() == count) {
      config_fail(values.location, values_field, "holds more than the shape's " + std::to_string(count) + " values");
    }
    char* end = nullptr;
    errno = 0;
    double v = 0.0;
    if (t.integer) {
      v = static_cast<double>(std::strtoll(p, &end, 10));
    } else if (t.dtype == "float32") {
      v = static_cast<double>(std::strtof(p, &end));
    } else {
      v = std::strtod(p, &end);
    }
    if (end == p || (*end != ' ' && *end != '\0') || errno != 0 || !std::isfinite(v)) {
      config_fail(values.location, values_field,
                  "value " + std::to_string(t.values.size()) + " is not a finite " + t.dtype + " ('" +
                      std::string(p, std::strcspn(p, " ")) + "')");
    }
    t.values.push_back(v);
    p = end;
  }
  if (t.values.size() != count) {
    config_fail(values.location, values_field,
                "holds " + std::to_string(t.values.size()) + " values; the shape has " + std::to_string(count));
  }
  return t;
}

Graph read_graph(const YamlNode& node, const std::string& path, const std::string& hdf5_path, std::uint32_t depth) {
  if (depth > 8) config_fail(node.location, path, "NIRGraph nodes nest deeper than 8");
  ConfigMap map(node, path, "a NIR graph {nodes, edges}");
  const YamlNode& nodes = required_list(map, "nodes", "a list of nodes");
  const YamlNode& edges = required_list(map, "edges", "a list of [source, target] pairs");
  map.reject_unknown();
  Graph g;
  g.path = hdf5_path;
  for (std::size_t i = 0; i < nodes.items.size(); ++i) {
    ConfigMap entry(nodes.items[i], path + ".nodes[" + std::to_string(i) + "]", "a NIR node {name, type, ...}");
    nir::Node parsed;
    parsed.name = entry.text("name");
    parsed.type = entry.text("type");
    parsed.path = hdf5_path + "/nodes/" + parsed.name;
    if (parsed.type == "NIRGraph") {
      const YamlNode& nested = entry.require("graph", "a NIR graph {nodes, edges}");
      entry.reject_unknown();
      parsed.graph = std::make_shared<Graph>(read_graph(nested, entry.field("graph"), parsed.path, depth + 1));
    } else {
      const YamlNode& fields = entry.require("fields", "a map of field: {dtype, shape, values}");
      if (entry.get("padding_mode") != nullptr) parsed.padding_mode = entry.text("padding_mode");
      entry.reject_unknown();
      if (fields.kind != YamlNode::Kind::kMap) {
        config_fail(fields.location, entry.field("fields"),
                    std::string("expected a map of field: {dtype, shape, values}, found ") + YamlNode::kind_name(fields.kind));
      }
      for (const auto& [key, value] : fields.entries) {
        parsed.fields.emplace(key, read_tensor(value, entry.field("fields") + "." + key, parsed.path + "/" + key));
      }
    }
    g.nodes.push_back(std::move(parsed));
  }
  for (std::size_t e = 0; e < edges.items.size(); ++e) {
    const YamlNode& pair = edges.items[e];
    if (pair.kind != YamlNode::Kind::kSequence || pair.items.size() != 2 || pair.items[0].kind != YamlNode::Kind::kScalar ||
        pair.items[1].kind != YamlNode::Kind::kScalar) {
      config_fail(pair.location, path + ".edges[" + std::to_string(e) + "]", "expected [source, target]");
    }
    g.edges.emplace_back(pair.items[0].scalar, pair.items[1].scalar);
  }
  return g;
}

// Parameter vectors of one group compared neuron by neuron (a circuit's one value stands for every neuron).
bool same_values(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  for (std::size_t k = 0; k < n; ++k) {
    if (a[a.size() == 1 ? 0 : k] != b[b.size() == 1 ? 0 : k]) return false;
  }
  return true;
}

std::string neuron_difference(const NirNeuron::Params& a, const NirNeuron::Params& b, std::size_t n) {
  if (a.kind != b.kind) return std::string("kind is ") + NirNeuron::kind_name(b.kind) + ", not " + NirNeuron::kind_name(a.kind);
  if (a.dt != b.dt) return "dt differs";
  if (a.start_tick != b.start_tick) {
    return "start_tick is " + std::to_string(b.start_tick) + ", not " + std::to_string(a.start_tick);
  }
  // Options a kind does not use (reset without a threshold to reset at, ...) need not agree.
  using K = NirNeuron::Kind;
  const bool resets = a.kind == K::kIF || a.kind == K::kLIF || a.kind == K::kCubaLIF;
  const bool cuba = a.kind == K::kCubaLI || a.kind == K::kCubaLIF;
  if (resets && a.reset != b.reset) return "reset differs";
  if (cuba && a.current != b.current) return "current differs";
  if (a.kind != K::kThreshold && a.integration != b.integration) return "integration differs";
  const std::pair<const char*, std::vector<double> NirNeuron::Params::*> fields[] = {
      {"tau_mem", &NirNeuron::Params::tau_mem}, {"tau_syn", &NirNeuron::Params::tau_syn},
      {"r", &NirNeuron::Params::r},             {"v_leak", &NirNeuron::Params::v_leak},
      {"v_threshold", &NirNeuron::Params::v_threshold}, {"v_reset", &NirNeuron::Params::v_reset},
      {"w_in", &NirNeuron::Params::w_in}};
  for (const auto& [name, member] : fields) {
    if (!same_values(a.*member, b.*member, n)) return std::string(name) + " differs";
  }
  return "";
}

using SynapseKey = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, float>;

std::vector<SynapseKey> sorted_synapses(const std::vector<NetworkSynapse>& list) {
  std::vector<SynapseKey> keys;
  keys.reserve(list.size());
  for (const auto& s : list) keys.emplace_back(s.pre, s.post, s.delay, s.weight);
  std::sort(keys.begin(), keys.end());
  return keys;
}

using BiasKey = std::tuple<std::string, float, std::vector<std::uint32_t>, std::int64_t, std::uint32_t>;

std::string seconds(double dt) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", dt);
  return text;
}

}  // namespace

std::optional<Provenance> read_provenance(const circuit::Circuit& circuit) {
  const YamlNode* section = circuit.document.root.find("nir");
  if (section == nullptr) return std::nullopt;
  ConfigMap map(*section, "nir", "the nir section");
  Provenance out;
  const YamlNode& dt = map.require("dt", "a finite number");
  out.options.dt = runtime::scalar_number(dt, map.field("dt"));
  if (!(out.options.dt > 0.0)) config_fail(dt.location, map.field("dt"), "must be > 0");
  out.options.reset = required_choice(map, "reset", "value or subtract", NirNeuron::parse_reset);
  out.options.current = required_choice(map, "current", "previous or updated", NirNeuron::parse_current);
  out.options.integration = required_choice(map, "integration", "euler or exact", NirNeuron::parse_integration);
  NirFile recorded;
  recorded.file = section->location.to_string() + " (the nir section)";
  if (map.get("version") != nullptr) recorded.version = map.text("version");
  const YamlNode& graph = map.require("graph", "a NIR graph {nodes, edges}");
  map.reject_unknown();
  recorded.graph = read_graph(graph, map.field("graph"), "/node", 0);
  // The same checks as a file read from disk: node types, their fields, integer fields, edge names.
  out.file = parse_nir(Hdf5File{recorded.file, export_graph(recorded)});
  return out;
}

std::string provenance_difference(const Provenance& provenance, const circuit::Circuit& circuit) {
  const ImportedGraph graph = import_nir(provenance.file, provenance.options);
  const runtime::Network& expected = *graph.network;
  const runtime::Network& actual = *circuit.network;
  if (expected.group_count() != actual.group_count()) {
    return "the circuit has " + std::to_string(actual.group_count()) + " groups, the graph builds " +
           std::to_string(expected.group_count());
  }
  for (GroupId g = 0; g < expected.group_count(); ++g) {
    const runtime::GroupBase& want = expected.group(g);
    const auto id = actual.find_group(want.name());
    if (!id) return "the circuit has no group '" + want.name() + "'";
    const runtime::GroupBase& have = actual.group(*id);
    const std::string where = "group '" + want.name() + "': ";
    if (have.model() != want.model()) {
      return where + "model '" + std::string(have.model()) + "', not '" + std::string(want.model()) + "'";
    }
    if (have.size() != want.size()) return where + "size " + std::to_string(have.size()) + ", not " + std::to_string(want.size());
    if (want.model() == kernels::RelaySource::kName) {
      const auto& a = dynamic_cast<const runtime::NeuronGroup<kernels::RelaySource>&>(want).params();
      const auto& b = dynamic_cast<const runtime::NeuronGroup<kernels::RelaySource>&>(have).params();
      if (a.threshold != b.threshold) return where + "threshold differs";
      continue;
    }
    const auto& a = dynamic_cast<const runtime::NeuronGroup<NirNeuron>&>(want).params();
    const auto& b = dynamic_cast<const runtime::NeuronGroup<NirNeuron>&>(have).params();
    if (const std::string d = neuron_difference(a, b, want.size()); !d.empty()) return where + d;
  }
  if (expected.projections().size() != actual.projections().size()) {
    return "the circuit has " + std::to_string(actual.projections().size()) + " connections, the graph builds " +
           std::to_string(expected.projections().size());
  }
  const auto want_synapses = synapses_by_projection(expected);
  const auto have_synapses = synapses_by_projection(actual);
  for (ProjectionId p = 0; p < expected.projections().size(); ++p) {
    const auto& want = expected.projections()[p].spec;
    const auto& projections = actual.projections();
    const auto it = std::find_if(projections.begin(), projections.end(),
                                 [&](const runtime::Projection& q) { return q.spec.name == want.name; });
    if (it == projections.end()) return "the circuit has no connection '" + want.name + "'";
    const std::string where = "connection '" + want.name + "': ";
    const auto& have = it->spec;
    if (actual.group(have.pre).name() != expected.group(want.pre).name() ||
        actual.group(have.post).name() != expected.group(want.post).name()) {
      return where + "joins other groups";
    }
    if (have.receptor != want.receptor) return where + "receptor differs";
    if (it->rule) return where + "has a learning rule";
    const auto a = sorted_synapses(want_synapses[p]);
    const auto b = sorted_synapses(have_synapses[static_cast<std::size_t>(it - projections.begin())]);
    if (a != b) {
      return where + "its synapses differ (" + std::to_string(b.size()) + " in the circuit, " + std::to_string(a.size()) +
             " built by the graph, or the same count with other weights or delays)";
    }
  }
  std::vector<BiasKey> want_biases, have_biases;
  for (const auto& bias : graph.biases) {
    for (auto& [value, neurons] : neurons_by_value(bias)) {
      std::sort(neurons.begin(), neurons.end());
      want_biases.emplace_back(expected.group(bias.group).name(), value, neurons, bias.start_tick, 0);
    }
  }
  for (const auto& input : circuit.constant_inputs) {
    std::vector<std::uint32_t> neurons = input.neurons;
    std::sort(neurons.begin(), neurons.end());
    have_biases.emplace_back(actual.group(input.group).name(), input.value, neurons, static_cast<std::int64_t>(input.begin),
                             input.receptor);
  }
  std::sort(want_biases.begin(), want_biases.end());
  std::sort(have_biases.begin(), have_biases.end());
  if (want_biases != have_biases) {
    return "its constant inputs are not the graph's biases (" + std::to_string(have_biases.size()) + " inputs, " +
           std::to_string(want_biases.size()) + " bias values)";
  }
  return "";
}

CircuitExport export_circuit(const circuit::Circuit& circuit, const ExportOptions& options) {
  CircuitExport out;
  if (options.outputs.empty()) {
    if (const auto provenance = read_provenance(circuit)) {
      std::string difference;
      if (provenance->options.dt != options.dt) {
        difference = "it was converted with dt " + seconds(provenance->options.dt) + ", not --dt " + seconds(options.dt);
      } else {
        difference = provenance_difference(*provenance, circuit);
      }
      if (difference.empty()) {
        out.tree = export_graph(provenance->file);
        out.recorded_graph = true;
        return out;
      }
      out.note = "the circuit is no longer the NIR graph of its nir: section (" + difference +
                 "), so its network is written: Linear and Delay nodes, no biases";
    }
  }
  out.outputs = options.outputs;
  if (out.outputs.empty()) {
    for (const auto& recorder : circuit.spike_recorders) {
      if (std::find(out.outputs.begin(), out.outputs.end(), recorder.group) == out.outputs.end()) {
        out.outputs.push_back(recorder.group);
      }
    }
  }
  ExportOptions network_options = options;
  network_options.outputs = out.outputs;
  try {
    out.tree = export_nir(*circuit.network, network_options);
  } catch (const ConfigError& e) {
    if (out.note.empty()) throw;
    throw ConfigError(std::string(e.what()) + "; the recorded graph was not written because " + out.note);
  }
  return out;
}

}  // namespace ganglion::nir
