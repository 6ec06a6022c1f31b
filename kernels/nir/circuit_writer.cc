#include "kernels/nir/circuit_writer.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "kernels/circuit/document.h"
#include "kernels/nir/exporter.h"
#include "runtime/recording.h"

namespace ganglion::nir {
namespace {

using kernels::NirNeuron;

// A YAML double-quoted scalar.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Enough digits that the circuit loader reads back the same double (and float).
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string number(float v) { return runtime::float_text(v); }

class Writer {
 public:
  Writer(const NirFile& file, const ImportedGraph& graph, const ImportOptions& options, const std::string& source)
      : file_(file), graph_(graph), options_(options), source_(source) {}

  std::string run() {
    const runtime::Network& network = *graph_.network;
    const auto synapses = synapses_by_projection(network);
    std::uint32_t max_delay = 1;
    for (const auto& list : synapses) {
      for (const auto& s : list) max_delay = std::max(max_delay, s.delay);
    }
    out_ << "format: ganglion-circuit/1\n"
         << "name: " << quoted(stem()) << "\n"
         << "description: " << quoted("NIR graph " + source_ + " (NIR " + (graph_.version.empty() ? "version unknown" : graph_.version) +
                                      ") converted by ganglion-nir, dt = " + number(options_.dt) + " s")
         << "\n"
         << "network: {max_delay: " << max_delay << "}\n";
    for (const auto& port : graph_.outputs) output_comment(port);
    out_ << "groups:\n";
    for (const auto& g : graph_.groups) group(g);
    // Only non-zero bias values become inputs; biases of zeros (T1's Affine) give no section.
    std::ostringstream inputs;
    for (const auto& bias : graph_.biases) {
      const std::string target = network.group(bias.group).name();
      for (const auto& [value, neurons] : neurons_by_value(bias)) {
        inputs << "  - {name: " << quoted(target + ".bias") << ", generator: constant, target: " << quoted(target)
               << ", value: " << number(value) << ", neurons: [" << list(neurons) << "], begin: " << bias.start_tick << "}\n";
      }
    }
    if (!inputs.str().empty()) out_ << "inputs:\n" << inputs.str();
    if (!network.projections().empty()) out_ << "connections:\n";
    for (ProjectionId p = 0; p < network.projections().size(); ++p) {
      const auto& spec = network.projections()[p].spec;
      out_ << "  - name: " << quoted(spec.name) << "\n    pre: " << quoted(network.group(spec.pre).name())
           << "\n    post: " << quoted(network.group(spec.post).name()) << "\n    connectivity:\n      list:\n";
      for (const auto& s : synapses[p]) {
        out_ << "        - [" << s.pre << ", " << s.post << ", " << number(s.weight) << ", " << s.delay << "]\n";
      }
    }
    out_ << "recorders:\n";
    for (const auto& port : graph_.outputs) recorder(port);
    provenance();
    std::string text = out_.str();
    const std::uint64_t limit = circuit::DocumentLimits{}.max_file_bytes;
    if (text.size() > limit) {
      throw ConfigError(source_, "circuit", "the circuit file would be " + std::to_string(text.size()) + " bytes, more than the " +
                                                std::to_string(limit) + " the circuit loader reads; run the graph with "
                                                "ganglion-run or include it in a circuit as a graph group");
    }
    return text;
  }

 private:
  std::string stem() const {
    const auto slash = source_.find_last_of('/');
    std::string name = slash == std::string::npos ? source_ : source_.substr(slash + 1);
    const auto dot = name.rfind('.');
    return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
  }

  static std::string list(const std::vector<std::uint32_t>& values) {
    std::string s;
    for (std::size_t k = 0; k < values.size(); ++k) s += (k ? ", " : "") + std::to_string(values[k]);
    return s;
  }

  const ImportedGroup& node_of(GroupId id) const {
    return *std::find_if(graph_.groups.begin(), graph_.groups.end(), [id](const ImportedGroup& g) { return g.group == id; });
  }

  const OutputSource& unchanged(const OutputPort& port) const {
    const OutputSource* source = unchanged_source(port);
    if (source == nullptr) {
      throw ConfigError(source_ + ": Output node '" + port.name + "'", "recorder",
                        "is not one node's output passed on unchanged (a weighted sum, or several nodes' sum); a circuit "
                        "file records groups, not sums of them");
    }
    return *source;
  }

  void output_comment(const OutputPort& port) {
    const OutputSource& source = unchanged(port);
    out_ << "# Output " << quoted(port.name) << ": " << (source.spikes ? "the spikes" : "the state v") << " of group "
         << quoted(graph_.network->group(source.group).name()) << ", step k at tick k + " << source.depth << "\n";
  }

  void recorder(const OutputPort& port) {
    const OutputSource& source = unchanged(port);
    const std::string group = quoted(graph_.network->group(source.group).name());
    if (source.spikes) {
      out_ << "  - {kind: spikes, group: " << group << ", file: " << quoted("output_" + port.name + ".csv") << "}\n";
    } else {
      out_ << "  - {kind: state, group: " << group << ", field: v, file: " << quoted("output_" + port.name + "_v.csv") << "}\n";
    }
  }

  // The one value a node's neurons share; a circuit file cannot give one per neuron.
  double uniform(const ImportedGroup& g, const std::vector<double>& values, const char* field) const {
    if (std::any_of(values.begin(), values.end(), [&](double v) { return v != values.front(); })) {
      throw ConfigError(source_ + ": node '" + g.node + "'", field,
                        "differs between the node's neurons; a circuit file gives one value per group");
    }
    return values.front();
  }

  void group(const ImportedGroup& g) {
    const runtime::GroupBase& base = graph_.network->group(g.group);
    out_ << "  - {name: " << quoted(base.name()) << ", model: " << base.model() << ", size: " << base.size();
    if (base.model() != std::string_view(NirNeuron::kName)) {
      out_ << ", params: {threshold: 0.5}}\n";
      return;
    }
    const NirNeuron::Params& p = graph_.network->typed_group<NirNeuron>(g.group).params();
    using K = NirNeuron::Kind;
    const bool leaky = p.kind == K::kLI || p.kind == K::kLIF;
    const bool cuba = p.kind == K::kCubaLI || p.kind == K::kCubaLIF;
    const bool spiking = p.kind == K::kIF || p.kind == K::kLIF || p.kind == K::kCubaLIF;
    out_ << ", params: {kind: " << NirNeuron::kind_name(p.kind) << ", dt: " << number(p.dt);
    if (p.start_tick != 0) out_ << ", start_tick: " << p.start_tick;
    auto field = [&](const char* key, const std::vector<double>& values) { out_ << ", " << key << ": " << number(uniform(g, values, key)); };
    if (p.kind == K::kThreshold) field("threshold", p.v_threshold);
    if (p.kind != K::kThreshold) field("r", p.r);
    if (leaky) field("tau", p.tau_mem);
    if (cuba) {
      field("tau_mem", p.tau_mem);
      field("tau_syn", p.tau_syn);
      field("w_in", p.w_in);
    }
    if (leaky || cuba) field("v_leak", p.v_leak);
    if (spiking) {
      field("v_threshold", p.v_threshold);
      field("v_reset", p.v_reset);
      if (p.reset == NirNeuron::Reset::kSubtract) out_ << ", reset: subtract";
    }
    if (cuba && p.current == NirNeuron::Current::kUpdated) out_ << ", current: updated";
    if (p.kind != K::kThreshold && p.integration == NirNeuron::Integration::kExact) out_ << ", integration: exact";
    out_ << "}}\n";
  }

  // The graph itself (provenance.h), so that converting the circuit back writes the original nodes.
  void provenance() {
    out_ << "nir:\n";
    if (!file_.version.empty()) out_ << "  version: " << quoted(file_.version) << "\n";
    out_ << "  dt: " << number(options_.dt) << "\n"
         << "  reset: " << (options_.reset == NirNeuron::Reset::kSubtract ? "subtract" : "value") << "\n"
         << "  current: " << (options_.current == NirNeuron::Current::kUpdated ? "updated" : "previous") << "\n"
         << "  integration: " << NirNeuron::integration_name(options_.integration) << "\n"
         << "  graph:\n";
    graph_section(file_.graph, "    ");
  }

  void graph_section(const Graph& graph, const std::string& indent) {
    out_ << indent << "edges: [";
    for (std::size_t e = 0; e < graph.edges.size(); ++e) {
      out_ << (e ? ", " : "") << "[" << quoted(graph.edges[e].first) << ", " << quoted(graph.edges[e].second) << "]";
    }
    out_ << "]\n" << indent << "nodes:" << (graph.nodes.empty() ? " []" : "") << "\n";
    for (const Node& node : graph.nodes) {
      out_ << indent << "  - name: " << quoted(node.name) << "\n" << indent << "    type: " << quoted(node.type) << "\n";
      if (node.graph) {
        out_ << indent << "    graph:\n";
        graph_section(*node.graph, indent + "      ");
        continue;
      }
      if (!node.padding_mode.empty()) out_ << indent << "    padding_mode: " << quoted(node.padding_mode) << "\n";
      out_ << indent << "    fields:" << (node.fields.empty() ? " {}" : "") << "\n";
      for (const auto& [name, tensor] : node.fields) {
        // The dtypes export_graph writes: float32 stays float32, other floats float64, integers int64.
        const char* dtype = tensor.integer ? "int64" : tensor.dtype == "float32" ? "float32" : "float64";
        out_ << indent << "      " << name << ": {dtype: " << dtype << ", shape: [";
        for (std::size_t k = 0; k < tensor.shape.size(); ++k) out_ << (k ? ", " : "") << tensor.shape[k];
        out_ << "], values: \"";
        for (std::size_t k = 0; k < tensor.values.size(); ++k) {
          const double v = tensor.values[k];
          if (k) out_ << ' ';
          if (tensor.integer) {
            out_ << static_cast<std::int64_t>(v);
          } else if (tensor.dtype == "float32") {
            out_ << number(static_cast<float>(v));
          } else {
            out_ << number(v);
          }
        }
        out_ << "\"}\n";
      }
    }
  }

  const NirFile& file_;
  const ImportedGraph& graph_;
  const ImportOptions& options_;
  const std::string& source_;
  std::ostringstream out_;
};

}  // namespace

std::string circuit_text(const NirFile& file, const ImportedGraph& graph, const ImportOptions& options,
                         const std::string& source) {
  return Writer(file, graph, options, source).run();
}

}  // namespace ganglion::nir
