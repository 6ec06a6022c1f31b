// ganglion-nir — looks at NIR graph files and writes them from circuits (docs/nir.md).
//
//   ganglion-nir show FILE.nir
//       prints the NIR version, every node (nested graphs indented) with its type and each field's dtype,
//       shape and values (min, max, mean of larger arrays), and the edges.
//   ganglion-nir convert CIRCUIT.yaml OUT.nir --dt SECONDS [--output GROUP]... [--set NAME=VALUE]...
//       builds the circuit and writes its network as a NIR graph (kernels/nir/exporter.h): relay inputs
//       become Input nodes, nir_neuron groups NIR neurons, projections Linear (and Delay) nodes. Output
//       nodes go after the --output groups, by default the groups the circuit's spike recorders name.
//       What the circuit's YAML drives from outside the network (constant inputs, sensor bindings) is
//       not part of the graph: feed the Input nodes instead. A circuit converted from a NIR file keeps
//       that graph in its `nir:` section; without --output, while the circuit still builds that graph
//       (same groups, parameters, synapses and biases), the original graph is written instead, node for
//       node and dataset for dataset (kernels/nir/provenance.h), else a note says why not.
//   ganglion-nir convert IN.nir OUT.yaml --dt SECONDS [--reset MODE] [--current ORDER] [--integration METHOD]
//       imports the graph as ganglion-run does and writes its network as a circuit file
//       (kernels/nir/circuit_writer.h), with the graph itself in its `nir:` section.
// Exit codes: 0 ok, 2 usage error, 3 a file was rejected (the message names it and what was expected).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/nir/circuit_writer.h"
#include "kernels/nir/exporter.h"
#include "kernels/nir/graph.h"
#include "kernels/nir/importer.h"
#include "kernels/nir/provenance.h"
#include "runtime/atomic_file.h"

namespace {

using namespace ganglion;

constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
constexpr int kExitRejected = 3;

constexpr const char* kUsage = R"(usage: ganglion-nir show FILE.nir
       ganglion-nir convert CIRCUIT.yaml OUT.nir --dt SECONDS [--output GROUP]... [--set NAME=VALUE]...
       ganglion-nir convert IN.nir OUT.yaml --dt SECONDS [--reset MODE] [--current ORDER] [--integration METHOD]
       ganglion-nir --help | --version
)";

bool ends_with(const std::string& text, const char* tail) {
  const std::string t(tail);
  return text.size() > t.size() && text.compare(text.size() - t.size(), t.size(), t) == 0;
}

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string summary(const nir::Tensor& t) {
  std::string s = t.dtype + " " + shape_text(t.shape);
  if (t.values.empty()) return s;
  if (t.values.size() <= 4) {
    s += " [";
    for (std::size_t k = 0; k < t.values.size(); ++k) s += (k ? ", " : "") + number(t.values[k]);
    return s + "]";
  }
  double sum = 0.0;
  for (double v : t.values) sum += v;
  const auto [low, high] = std::minmax_element(t.values.begin(), t.values.end());
  return s + " min " + number(*low) + " max " + number(*high) + " mean " + number(sum / static_cast<double>(t.values.size()));
}

void show_graph(const nir::Graph& graph, const std::string& indent) {
  std::cout << indent << "nodes (" << graph.nodes.size() << "):\n";
  for (const auto& node : graph.nodes) {
    std::cout << indent << "  " << node.name << "  " << node.type << '\n';
    if (node.graph) {
      show_graph(*node.graph, indent + "    ");
      continue;
    }
    for (const auto& [field, tensor] : node.fields) std::cout << indent << "      " << field << ": " << summary(tensor) << '\n';
    if (!node.padding_mode.empty()) std::cout << indent << "      padding: '" << node.padding_mode << "'\n";
  }
  std::cout << indent << "edges (" << graph.edges.size() << "):\n";
  for (const auto& [from, to] : graph.edges) std::cout << indent << "  " << from << " -> " << to << '\n';
}

int show(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << kUsage;
    return kExitUsage;
  }
  const nir::NirFile file = nir::read_nir(args[0]);
  std::cout << file.file << ": NIR version " << (file.version.empty() ? "(none)" : file.version) << '\n';
  show_graph(file.graph, "");
  return kExitOk;
}

int convert(const std::vector<std::string>& args) {
  std::vector<std::string> positional, outputs;
  std::vector<std::pair<std::string, std::string>> overrides;
  double dt = 0.0;
  nir::ImportOptions import_options;
  bool import_flags = false;  // --reset, --current, --integration: for a .nir input only
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool takes_value = a == "--dt" || a == "--output" || a == "--set" || a == "--reset" || a == "--current" ||
                             a == "--integration";
    if (takes_value && i + 1 >= args.size()) {
      std::cerr << "ganglion-nir: " << a << " needs a value\n";
      return kExitUsage;
    }
    if (a == "--dt") {
      std::size_t used = 0;
      try {
        dt = std::stod(args[++i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != args[i].size() || !(dt > 0.0)) {
        std::cerr << "ganglion-nir: --dt expects a positive number of seconds, got '" << args[i] << "'\n";
        return kExitUsage;
      }
    } else if (a == "--output") {
      outputs.push_back(args[++i]);
    } else if (a == "--set") {
      const std::string& kv = args[++i];
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::cerr << "ganglion-nir: --set expects NAME=VALUE, got '" << kv << "'\n";
        return kExitUsage;
      }
      overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--reset" || a == "--current" || a == "--integration") {
      const std::string& word = args[++i];
      bool known = false;
      if (a == "--reset") {
        const auto reset = kernels::NirNeuron::parse_reset(word);
        if ((known = reset.has_value())) import_options.reset = *reset;
      } else if (a == "--current") {
        const auto current = kernels::NirNeuron::parse_current(word);
        if ((known = current.has_value())) import_options.current = *current;
      } else {
        const auto integration = kernels::NirNeuron::parse_integration(word);
        if ((known = integration.has_value())) import_options.integration = *integration;
      }
      if (!known) {
        std::cerr << "ganglion-nir: " << a << " does not take '" << word << "' (see docs/nir.md)\n";
        return kExitUsage;
      }
      import_flags = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "ganglion-nir: unknown flag '" << a << "'\n" << kUsage;
      return kExitUsage;
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2 || !(dt > 0.0)) {
    std::cerr << kUsage;
    return kExitUsage;
  }
  const bool to_circuit = ends_with(positional[0], ".nir") && (ends_with(positional[1], ".yaml") || ends_with(positional[1], ".yml"));
  if (to_circuit) {
    if (!outputs.empty() || !overrides.empty()) {
      std::cerr << "ganglion-nir: --output and --set apply to converting a circuit, not a NIR file\n";
      return kExitUsage;
    }
    import_options.dt = dt;
    const nir::NirFile file = nir::read_nir(positional[0]);
    const nir::ImportedGraph graph = nir::import_nir(file, import_options);
    runtime::write_file_atomically(positional[1], nir::circuit_text(file, graph, import_options, positional[0]));
    std::cout << "wrote " << positional[1] << ": " << graph.groups.size() << " groups, " << graph.network->projections().size()
              << " connections, " << graph.biases.size() << " biased group(s), " << graph.outputs.size()
              << " recorder(s), and the graph itself in its nir: section\n";
    return kExitOk;
  }
  if (!ends_with(positional[1], ".nir")) {
    std::cerr << "ganglion-nir: convert writes CIRCUIT.yaml as OUT.nir, or IN.nir as OUT.yaml; got '" << positional[0]
              << "' -> '" << positional[1] << "'\n";
    return kExitUsage;
  }
  if (import_flags) {
    std::cerr << "ganglion-nir: --reset, --current and --integration apply to converting a NIR file (a circuit's groups carry their own)\n";
    return kExitUsage;
  }
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  circuit::CircuitOptions options;
  options.document.overrides = overrides;
  const circuit::Circuit circuit = circuit::load_circuit(positional[0], registry, options);
  const nir::CircuitExport exported = nir::export_circuit(circuit, nir::ExportOptions{dt, outputs});
  if (!exported.note.empty()) std::cerr << "ganglion-nir: note: " << exported.note << '\n';
  nir::write_hdf5_tree(positional[1], exported.tree);
  if (exported.recorded_graph) {
    std::cout << "wrote " << positional[1] << ": the NIR graph the circuit was converted from (its nir: section), "
              << "which the circuit still builds\n";
  } else {
    std::cout << "wrote " << positional[1] << ": " << circuit.network->group_count() << " groups, "
              << circuit.network->projections().size() << " projections, " << exported.outputs.size() << " Output node(s)\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "ganglion-nir " << GANGLION_VERSION << "\n";
    return kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  // COMMAND --help: that command's own usage.
  if ((args[0] == "show" || args[0] == "convert") && !rest.empty() && (rest[0] == "--help" || rest[0] == "-h")) {
    if (args[0] == "show") {
      std::cout << "usage: ganglion-nir show FILE.nir\n\nthe graph's nodes and edges; "
                   "exit 3 when it is not a graph ganglion can run (docs/nir.md)\n";
    } else {
      std::cout << "usage: ganglion-nir convert CIRCUIT.yaml OUT.nir --dt SECONDS [--output GROUP]... [--set NAME=VALUE]...\n"
                   "       ganglion-nir convert IN.nir OUT.yaml --dt SECONDS [--reset MODE] [--current ORDER] [--integration METHOD]\n\n"
                   "writes a circuit of NIR neurons as a NIR graph, or a NIR graph as a circuit file, by the\n"
                   "files' extensions (docs/nir.md); a circuit converted from a NIR graph that still builds it\n"
                   "is written back as that graph, node for node and dataset for dataset\n"
                   "  --dt SECONDS        the circuit's tick in seconds (the graph's step)\n"
                   "  --output GROUP      circuit to NIR: a group whose spikes are an Output node (repeatable)\n"
                   "  --set NAME=VALUE    circuit to NIR: a circuit parameter (repeatable)\n"
                   "  --reset MODE        NIR to circuit: value (default) or subtract, as ganglion-run's\n"
                   "  --current ORDER     NIR to circuit: previous (default) or updated\n"
                   "  --integration METHOD  NIR to circuit: euler (default) or exact\n";
    }
    return kExitOk;
  }
  try {
    if (args[0] == "show") return show(rest);
    if (args[0] == "convert") return convert(rest);
  } catch (const ConfigError& e) {
    std::cerr << "ganglion-nir: " << e.what() << '\n';
    return kExitRejected;
  }
  std::cerr << "ganglion-nir: unknown command '" << args[0] << "'\n" << kUsage;
  return kExitUsage;
}
