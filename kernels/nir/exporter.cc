#include "kernels/nir/exporter.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "kernels/nir/recurrence.h"
#include "kernels/nir_neuron.h"
#include "kernels/sources.h"

namespace ganglion::nir {
namespace {

using kernels::NirNeuron;

std::string node_name(std::string name) {
  std::replace(name.begin(), name.end(), '/', '.');
  return name;
}

Dataset string_dataset(const std::string& parent, const std::string& name, const std::string& value) {
  Dataset d;
  d.name = name;
  d.path = parent + "/" + name;
  d.kind = Dataset::Kind::kString;
  d.scalar = true;
  d.strings = {value};
  return d;
}

Dataset float_dataset(const std::string& parent, const std::string& name, std::vector<std::uint64_t> shape,
                      std::vector<double> values, std::size_t bytes) {
  Dataset d;
  d.name = name;
  d.path = parent + "/" + name;
  d.kind = Dataset::Kind::kFloat;
  d.element_bytes = bytes;
  d.shape = std::move(shape);
  d.floats = std::move(values);
  return d;
}

Dataset shape_dataset(const std::string& parent, std::uint64_t size) {
  Dataset d;
  d.name = "shape";
  d.path = parent + "/shape";
  d.kind = Dataset::Kind::kInteger;
  d.element_bytes = 8;
  d.shape = {1};
  d.integers = {static_cast<std::int64_t>(size)};
  return d;
}

Dataset edges_dataset(const std::string& graph_path, const std::vector<std::pair<std::string, std::string>>& edges) {
  Dataset d;
  d.name = "edges";
  d.path = graph_path + "/edges";
  if (edges.empty()) {
    d.kind = Dataset::Kind::kFloat;  // what NIR's writer gives an empty edge list
    d.element_bytes = 8;
    d.shape = {0};
    return d;
  }
  d.kind = Dataset::Kind::kString;
  d.shape = {edges.size(), 2};
  for (const auto& [from, to] : edges) {
    d.strings.push_back(from);
    d.strings.push_back(to);
  }
  return d;
}

Dataset tensor_dataset(const std::string& parent, const std::string& name, const Tensor& t) {
  Dataset d;
  d.name = name;
  d.path = parent + "/" + name;
  d.scalar = t.shape.empty();
  for (auto e : t.shape) d.shape.push_back(static_cast<std::uint64_t>(e));
  d.element_bytes = t.dtype == "float32" ? 4 : 8;
  if (t.integer) {
    d.kind = Dataset::Kind::kInteger;
    d.integers.reserve(t.values.size());
    for (double v : t.values) d.integers.push_back(static_cast<std::int64_t>(v));
  } else {
    d.kind = Dataset::Kind::kFloat;
    d.floats = t.values;
  }
  return d;
}

// A graph's group: type, edges and one group per node under nodes/, nested graphs recursively.
Group graph_group(const Graph& graph, const std::string& name, const std::string& path) {
  Group g;
  g.name = name;
  g.path = path;
  g.datasets.push_back(edges_dataset(path, graph.edges));
  g.datasets.push_back(string_dataset(path, "type", "NIRGraph"));
  Group nodes;
  nodes.name = "nodes";
  nodes.path = path + "/nodes";
  for (const Node& node : graph.nodes) {
    const std::string node_path = nodes.path + "/" + node.name;
    if (node.graph) {
      nodes.groups.push_back(graph_group(*node.graph, node.name, node_path));
      continue;
    }
    Group n;
    n.name = node.name;
    n.path = node_path;
    for (const auto& [field, tensor] : node.fields) n.datasets.push_back(tensor_dataset(node_path, field, tensor));
    if (!node.padding_mode.empty()) n.datasets.push_back(string_dataset(node_path, "padding", node.padding_mode));
    n.datasets.push_back(string_dataset(node_path, "type", node.type));
    std::sort(n.datasets.begin(), n.datasets.end(), [](const Dataset& a, const Dataset& b) { return a.name < b.name; });
    nodes.groups.push_back(std::move(n));
  }
  std::sort(nodes.groups.begin(), nodes.groups.end(), [](const Group& a, const Group& b) { return a.name < b.name; });
  g.groups.push_back(std::move(nodes));
  return g;
}

class Exporter {
 public:
  Exporter(const runtime::Network& network, const ExportOptions& options) : network_(network), options_(options) {}

  Group run() {
    if (!std::isfinite(options_.dt) || options_.dt <= 0.0) throw ConfigError("NIR export", "dt", "must be given, finite and > 0");
    Group root;
    root.path = "/";
    root.datasets.push_back(string_dataset("", "version", options_.version));
    Group graph;
    graph.name = "node";
    graph.path = "/node";
    Group nodes;
    nodes.name = "nodes";
    nodes.path = "/node/nodes";
    std::vector<std::pair<std::string, std::string>> edges;
    std::vector<std::string> group_names(network_.group_count());
    for (GroupId g = 0; g < network_.group_count(); ++g) {
      group_names[g] = node_name(network_.group(g).name());
      nodes.groups.push_back(group_node(g, group_names[g]));
    }
    // Which links are recurrent, with the importer's rule over the names as they will be read.
    std::vector<GroupId> by_name(network_.group_count());
    for (GroupId g = 0; g < by_name.size(); ++g) by_name[g] = g;
    std::sort(by_name.begin(), by_name.end(), [&](GroupId a, GroupId b) { return group_names[a] < group_names[b]; });
    std::vector<std::size_t> rank(by_name.size());
    for (std::size_t k = 0; k < by_name.size(); ++k) rank[by_name[k]] = k;
    std::vector<std::vector<std::size_t>> successors(by_name.size());
    std::vector<bool> is_input(by_name.size());
    for (GroupId g = 0; g < by_name.size(); ++g) is_input[rank[g]] = network_.group(g).model() == kernels::RelaySource::kName;
    for (const auto& p : network_.projections()) successors[rank[p.spec.pre]].push_back(rank[p.spec.post]);
    for (auto& s : successors) {
      std::sort(s.begin(), s.end());
      s.erase(std::unique(s.begin(), s.end()), s.end());
    }
    const auto recurrent = recurrent_links(is_input, successors);
    const auto synapses = synapses_by_projection(network_);
    for (ProjectionId p = 0; p < network_.projections().size(); ++p) {
      const auto& projection = network_.projections()[p];
      const std::string where = "projection '" + projection.spec.name + "'";
      if (projection.rule) throw ConfigError(where, "rule", "a learning rule has no NIR equivalent (NIR graphs hold fixed weights)");
      if (projection.spec.receptor != 0) throw ConfigError(where, "receptor", "NIR nodes have one input; only receptor 0 can be written");
      const bool back = recurrent.count({rank[projection.spec.pre], rank[projection.spec.post]}) > 0;
      std::map<std::uint32_t, std::vector<const NetworkSynapse*>> by_delay;
      for (const auto& s : synapses[p]) by_delay[s.delay].push_back(&s);
      const std::uint64_t rows = network_.group(projection.spec.post).size();
      const std::uint64_t cols = network_.group(projection.spec.pre).size();
      if (rows * cols > (1ULL << 26)) {
        throw ConfigError(where, "synapses", "a dense " + std::to_string(rows) + " × " + std::to_string(cols) +
                                                 " weight matrix is more than NIR export writes (2^26)");
      }
      for (const auto& [delay, list] : by_delay) {
        std::string linear = node_name(projection.spec.name);
        if (by_delay.size() > 1) linear += ".d" + std::to_string(delay);
        std::vector<double> weight(rows * cols, 0.0);
        for (const NetworkSynapse* s : list) weight[std::size_t{s->post} * cols + s->pre] += s->weight;
        Group node;
        node.name = linear;
        node.path = "/node/nodes/" + linear;
        node.datasets.push_back(string_dataset(node.path, "type", "Linear"));
        node.datasets.push_back(float_dataset(node.path, "weight", {rows, cols}, std::move(weight), 4));
        nodes.groups.push_back(std::move(node));
        edges.emplace_back(group_names[projection.spec.pre], linear);
        const std::uint32_t steps = back ? delay - 1 : delay;
        if (steps == 0) {
          edges.emplace_back(linear, group_names[projection.spec.post]);
          continue;
        }
        Group delay_node;
        delay_node.name = linear + ".delay";
        delay_node.path = "/node/nodes/" + delay_node.name;
        delay_node.datasets.push_back(string_dataset(delay_node.path, "type", "Delay"));
        delay_node.datasets.push_back(
            float_dataset(delay_node.path, "delay", {rows}, std::vector<double>(rows, steps * options_.dt), 8));
        nodes.groups.push_back(std::move(delay_node));
        edges.emplace_back(linear, linear + ".delay");
        edges.emplace_back(linear + ".delay", group_names[projection.spec.post]);
      }
    }
    for (const auto& output : options_.outputs) {
      const auto g = network_.find_group(output);
      if (!g) throw ConfigError("NIR export", "outputs", "no group named '" + output + "'");
      const std::string name = options_.outputs.size() == 1 ? "output" : "output_" + node_name(output);
      Group node;
      node.name = name;
      node.path = "/node/nodes/" + name;
      node.datasets.push_back(string_dataset(node.path, "type", "Output"));
      node.datasets.push_back(shape_dataset(node.path, network_.group(*g).size()));
      nodes.groups.push_back(std::move(node));
      edges.emplace_back(group_names[*g], name);
    }
    for (std::size_t a = 0; a < nodes.groups.size(); ++a) {
      for (std::size_t b = a + 1; b < nodes.groups.size(); ++b) {
        if (nodes.groups[a].name == nodes.groups[b].name) {
          throw ConfigError("NIR export", "names", "two nodes would be named '" + nodes.groups[a].name + "'");
        }
      }
    }
    std::sort(nodes.groups.begin(), nodes.groups.end(), [](const Group& a, const Group& b) { return a.name < b.name; });
    graph.datasets.push_back(string_dataset(graph.path, "type", "NIRGraph"));
    graph.datasets.push_back(edges_dataset(graph.path, edges));
    graph.groups.push_back(std::move(nodes));
    root.groups.push_back(std::move(graph));
    return root;
  }

 private:
  Group group_node(GroupId g, const std::string& name) const {
    const runtime::GroupBase& group = network_.group(g);
    const std::string where = "group '" + group.name() + "'";
    Group node;
    node.name = name;
    node.path = "/node/nodes/" + name;
    const std::uint64_t n = group.size();
    if (group.model() == kernels::RelaySource::kName) {
      const auto& relay = dynamic_cast<const runtime::NeuronGroup<kernels::RelaySource>&>(group);
      if (relay.params().threshold < 0.0 || relay.params().threshold >= 1.0) {
        throw ConfigError(where, "threshold", "an Input carries 0/1 spikes; a relay threshold outside [0, 1) changes them");
      }
      node.datasets.push_back(string_dataset(node.path, "type", "Input"));
      node.datasets.push_back(shape_dataset(node.path, n));
      return node;
    }
    if (group.model() != NirNeuron::kName) {
      throw ConfigError(where, "model", "'" + std::string(group.model()) + "' has no NIR equivalent; NIR export writes "
                                            "nir_neuron and relay_source groups");
    }
    const auto& p = dynamic_cast<const runtime::NeuronGroup<NirNeuron>&>(group).params();
    if (std::fabs(p.dt - options_.dt) > 1e-12 * options_.dt) {
      throw ConfigError(where, "dt", "built with dt " + std::to_string(p.dt) + ", not the export's " + std::to_string(options_.dt));
    }
    const bool spiking = p.kind == NirNeuron::Kind::kIF || p.kind == NirNeuron::Kind::kLIF || p.kind == NirNeuron::Kind::kCubaLIF;
    if (spiking && p.reset == NirNeuron::Reset::kSubtract) {
      throw ConfigError(where, "reset", "subtractive reset cannot be written: NIR >= 1.0.6 resets to v_reset");
    }
    const bool cuba = p.kind == NirNeuron::Kind::kCubaLI || p.kind == NirNeuron::Kind::kCubaLIF;
    if (cuba && p.current == NirNeuron::Current::kUpdated) {
      throw ConfigError(where, "current", "the updated-current order is not NIR's (its reference Euler uses I[t-1])");
    }
    const bool leaky = cuba || p.kind == NirNeuron::Kind::kLI || p.kind == NirNeuron::Kind::kLIF;
    if (leaky && p.integration == NirNeuron::Integration::kExact) {
      throw ConfigError(where, "integration", "exact integration is not stored in a NIR file, which reads back with "
                                              "Euler steps; export with euler (and run the file with --integration exact)");
    }
    if (p.start_tick > 0) {
      const bool leaks = std::any_of(p.v_leak.begin(), p.v_leak.end(), [](double v) { return v != 0.0; });
      const bool fires = p.kind == NirNeuron::Kind::kThreshold &&
                         std::any_of(p.v_threshold.begin(), p.v_threshold.end(), [](double v) { return v < 0.0; });
      if (leaks || fires) {
        throw ConfigError(where, "start_tick", "is held until tick " + std::to_string(p.start_tick) +
                                                   " but would not stay at rest there; NIR has no start tick");
      }
    }
    node.datasets.push_back(string_dataset(node.path, "type", NirNeuron::kind_name(p.kind)));
    auto add = [&](const char* field, const std::vector<double>& values) {
      // One value for every neuron (a circuit's scalar parameter) is written per neuron, as NIR has it.
      std::vector<double> expanded = values.size() == 1 ? std::vector<double>(n, values[0]) : values;
      node.datasets.push_back(float_dataset(node.path, field, {n}, std::move(expanded), 8));
    };
    switch (p.kind) {
      case NirNeuron::Kind::kI: add("r", p.r); break;
      case NirNeuron::Kind::kIF: add("r", p.r); add("v_threshold", p.v_threshold); add("v_reset", p.v_reset); break;
      case NirNeuron::Kind::kLI: add("tau", p.tau_mem); add("r", p.r); add("v_leak", p.v_leak); break;
      case NirNeuron::Kind::kLIF:
        add("tau", p.tau_mem); add("r", p.r); add("v_leak", p.v_leak); add("v_threshold", p.v_threshold); add("v_reset", p.v_reset);
        break;
      case NirNeuron::Kind::kCubaLI:
        add("tau_syn", p.tau_syn); add("tau_mem", p.tau_mem); add("r", p.r); add("v_leak", p.v_leak); add("w_in", p.w_in);
        break;
      case NirNeuron::Kind::kCubaLIF:
        add("tau_syn", p.tau_syn); add("tau_mem", p.tau_mem); add("r", p.r); add("v_leak", p.v_leak);
        add("v_threshold", p.v_threshold); add("v_reset", p.v_reset); add("w_in", p.w_in);
        break;
      case NirNeuron::Kind::kThreshold: add("threshold", p.v_threshold); break;
    }
    std::sort(node.datasets.begin(), node.datasets.end(), [](const Dataset& a, const Dataset& b) { return a.name < b.name; });
    return node;
  }

  const runtime::Network& network_;
  const ExportOptions& options_;
};

}  // namespace

std::vector<std::vector<NetworkSynapse>> synapses_by_projection(const runtime::Network& network) {
  std::vector<std::vector<NetworkSynapse>> out(network.projections().size());
  std::vector<runtime::Network::RowView> rows;
  for (ProjectionId p = 0; p < network.projections().size(); ++p) {
    const auto& spec = network.projections()[p].spec;
    const NeuronId pre_first = network.group(spec.pre).first_id();
    const NeuronId post_first = network.group(spec.post).first_id();
    rows.clear();
    network.for_each_row(p, [&](const runtime::Network::RowView& row) { rows.push_back(row); });
    std::sort(rows.begin(), rows.end(), [](const runtime::Network::RowView& a, const runtime::Network::RowView& b) {
      return std::pair(a.core, a.row) < std::pair(b.core, b.row);
    });
    for (const runtime::Network::RowView& row : rows) {
      const runtime::Core& core = network.cores()[row.core];
      for (std::uint32_t s = row.begin; s < row.end; ++s) {
        out[p].push_back({row.pre - pre_first, core.first_global + core.target[s] - post_first, core.weight[s],
                          core.delay[s]});
      }
    }
  }
  return out;
}

Group export_nir(const runtime::Network& network, const ExportOptions& options) { return Exporter(network, options).run(); }

Group export_graph(const NirFile& file) {
  Group root;
  root.path = "/";
  if (!file.version.empty()) root.datasets.push_back(string_dataset("", "version", file.version));
  root.groups.push_back(graph_group(file.graph, "node", "/node"));
  return root;
}

void write_nir_file(const std::filesystem::path& path, const runtime::Network& network, const ExportOptions& options) {
  write_hdf5_tree(path, export_nir(network, options));
}

}  // namespace ganglion::nir
