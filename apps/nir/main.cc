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
//   Each command has its own --help (apps/common/cli.h); --dt is in (0, 1000000] seconds.
// Exit codes: 0 ok, 2 usage error (apps/common/cli.h's form), 3 a file was rejected (the message names it and
// what was expected).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/common/cli.h"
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
constexpr int kExitRejected = 3;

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

int show(const std::string& path) {
  const nir::NirFile file = nir::read_nir(path);
  std::cout << file.file << ": NIR version " << (file.version.empty() ? "(none)" : file.version) << '\n';
  show_graph(file.graph, "");
  return kExitOk;
}

struct ConvertOptions {
  std::string in, out;
  double dt = 0.0;
  std::vector<std::string> outputs;    // circuit to NIR: groups whose spikes are Output nodes
  std::vector<std::string> overrides;  // circuit to NIR: NAME=VALUE
  std::string reset, current, integration;  // NIR to circuit; empty: not given
};

void add_convert_options(CLI::App& convert, ConvertOptions& o) {
  convert.add_option("IN", o.in, "CIRCUIT.yaml or IN.nir")->required()->type_name("");
  convert.add_option("OUT", o.out, "OUT.nir or OUT.yaml")->required()->type_name("");
  cli::add_number(convert, "--dt", o.dt, 0.0, 1e6, true, "the circuit's tick in seconds (the graph's step), in (0, 1000000]")
      ->required()
      ->type_name("SECONDS");
  convert.add_option("--output", o.outputs, "circuit to NIR: a group whose spikes are an Output node (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->type_name("GROUP");
  convert.add_option("--set", o.overrides, "circuit to NIR: a circuit parameter (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::name_value())
      ->type_name("NAME=VALUE");
  convert
      .add_option("--reset", o.reset, "NIR to circuit: value (default) or subtract, as ganglion-run's")
      ->check(cli::one_of(kernels::NirNeuron::parse_reset, "value or subtract"))
      ->type_name("MODE");
  convert.add_option("--current", o.current, "NIR to circuit: previous (default) or updated")
      ->check(cli::one_of(kernels::NirNeuron::parse_current, "previous or updated"))
      ->type_name("ORDER");
  convert.add_option("--integration", o.integration, "NIR to circuit: euler (default) or exact")
      ->check(cli::one_of(kernels::NirNeuron::parse_integration, "euler or exact"))
      ->type_name("METHOD");
}

// Circuit to NIR or NIR to circuit, by the files' extensions; cli::UsageError for flags that do not apply.
int convert(const ConvertOptions& o) {
  const bool import_flags = !o.reset.empty() || !o.current.empty() || !o.integration.empty();
  const bool to_circuit = ends_with(o.in, ".nir") && (ends_with(o.out, ".yaml") || ends_with(o.out, ".yml"));
  if (to_circuit) {
    if (!o.outputs.empty() || !o.overrides.empty()) {
      throw cli::UsageError("--output and --set apply to converting a circuit, not a NIR file");
    }
    nir::ImportOptions import_options;
    import_options.dt = o.dt;
    if (!o.reset.empty()) import_options.reset = *kernels::NirNeuron::parse_reset(o.reset);
    if (!o.current.empty()) import_options.current = *kernels::NirNeuron::parse_current(o.current);
    if (!o.integration.empty()) import_options.integration = *kernels::NirNeuron::parse_integration(o.integration);
    const nir::NirFile file = nir::read_nir(o.in);
    const nir::ImportedGraph graph = nir::import_nir(file, import_options);
    runtime::write_file_atomically(o.out, nir::circuit_text(file, graph, import_options, o.in));
    std::cout << "wrote " << o.out << ": " << graph.groups.size() << " groups, " << graph.network->projections().size()
              << " connections, " << graph.biases.size() << " biased group(s), " << graph.outputs.size()
              << " recorder(s), and the graph itself in its nir: section\n";
    return kExitOk;
  }
  if (!ends_with(o.out, ".nir")) {
    throw cli::UsageError("convert writes CIRCUIT.yaml as OUT.nir, or IN.nir as OUT.yaml; got '" + o.in + "' -> '" +
                          o.out + "'");
  }
  if (import_flags) {
    throw cli::UsageError(
        "--reset, --current and --integration apply to converting a NIR file (a circuit's groups carry their own)");
  }
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const std::string& kv : o.overrides) overrides.push_back(cli::split_name_value(kv));
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  circuit::CircuitOptions options;
  options.document.overrides = overrides;
  const circuit::Circuit circuit = circuit::load_circuit(o.in, registry, options);
  const nir::CircuitExport exported = nir::export_circuit(circuit, nir::ExportOptions{o.dt, o.outputs});
  if (!exported.note.empty()) std::cerr << "ganglion-nir: note: " << exported.note << '\n';
  nir::write_hdf5_tree(o.out, exported.tree);
  if (exported.recorded_graph) {
    std::cout << "wrote " << o.out << ": the NIR graph the circuit was converted from (its nir: section), "
              << "which the circuit still builds\n";
  } else {
    std::cout << "wrote " << o.out << ": " << circuit.network->group_count() << " groups, "
              << circuit.network->projections().size() << " projections, " << exported.outputs.size()
              << " Output node(s)\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Looks at NIR graph files and writes them from circuits, and circuits from them (docs/nir.md).",
               "ganglion-nir");
  app.set_version_flag("--version", std::string("ganglion-nir ") + GANGLION_VERSION);
  app.set_help_all_flag("--help-all", "Print this help message, with every command's flags, and exit");
  app.require_subcommand(1);
  const std::string exit_codes =
      "Exit codes: 0 ok, 2 usage error, 3 a file was rejected (the message names it and what was expected).";
  app.footer("Each command has its own help: ganglion-nir show --help, ganglion-nir convert --help; --help-all prints "
             "them all.\n" + exit_codes);
  std::string show_file;
  CLI::App* show_command = app.add_subcommand(
      "show", "prints the graph's NIR version, every node (nested graphs indented) with its type and each field's "
              "dtype, shape and values (min, max, mean of larger arrays), and the edges; exit 3 when it is not a "
              "graph ganglion can run.");
  show_command->footer(exit_codes);
  show_command->add_option("FILE.nir", show_file, "the graph")->required()->type_name("");
  ConvertOptions convert_options;
  CLI::App* convert_command = app.add_subcommand(
      "convert", "writes a circuit of NIR neurons as a NIR graph (CIRCUIT.yaml OUT.nir), or a NIR graph as a circuit "
                 "file (IN.nir OUT.yaml), by the files' extensions; a circuit converted from a NIR graph that still "
                 "builds it is written back as that graph, node for node and dataset for dataset.");
  convert_command->footer(exit_codes);
  add_convert_options(*convert_command, convert_options);
  if (const auto exit = cli::parse_command_line(app, cli::arguments(argc, argv), std::cout, std::cerr)) return *exit;
  try {
    if (show_command->parsed()) return show(show_file);
    return convert(convert_options);
  } catch (const cli::UsageError& e) {
    return cli::report_usage_error(app, e.what(), std::cerr);
  } catch (const ConfigError& e) {
    std::cerr << "ganglion-nir: " << e.what() << '\n';
    return kExitRejected;
  }
}
