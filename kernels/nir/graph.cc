#include "kernels/nir/graph.h"

#include <algorithm>
#include <cmath>

#include "runtime/types.h"

namespace ganglion::nir {
namespace {

enum class FieldKind { kNumber, kInteger, kPadding };

struct FieldSpec {
  const char* name;
  FieldKind kind;
  bool required;
};

struct TypeSpec {
  const char* type;
  std::vector<FieldSpec> fields;
};

const std::vector<TypeSpec>& type_specs() {
  using K = FieldKind;
  // Conv1d and Conv2d share their fields; the shapes of the arrays differ, not their names.
  static const std::vector<FieldSpec> convolution = {
      {"input_shape", K::kInteger, false}, {"weight", K::kNumber, true},   {"stride", K::kInteger, true},
      {"padding", K::kPadding, true},      {"dilation", K::kInteger, true}, {"groups", K::kInteger, true},
      {"bias", K::kNumber, true}};
  static const std::vector<TypeSpec> specs = {
      {"Input", {{"shape", K::kInteger, true}}},
      {"Output", {{"shape", K::kInteger, true}}},
      {"Affine", {{"weight", K::kNumber, true}, {"bias", K::kNumber, true}}},
      {"Linear", {{"weight", K::kNumber, true}}},
      {"Scale", {{"scale", K::kNumber, true}}},
      {"Threshold", {{"threshold", K::kNumber, true}}},
      {"Delay", {{"delay", K::kNumber, true}}},
      {"I", {{"r", K::kNumber, true}}},
      {"IF", {{"r", K::kNumber, true}, {"v_threshold", K::kNumber, true}, {"v_reset", K::kNumber, false}}},
      {"LI", {{"tau", K::kNumber, true}, {"r", K::kNumber, true}, {"v_leak", K::kNumber, true}}},
      {"LIF",
       {{"tau", K::kNumber, true},
        {"r", K::kNumber, true},
        {"v_leak", K::kNumber, true},
        {"v_threshold", K::kNumber, true},
        {"v_reset", K::kNumber, false}}},
      {"CubaLI",
       {{"tau_syn", K::kNumber, true},
        {"tau_mem", K::kNumber, true},
        {"r", K::kNumber, true},
        {"v_leak", K::kNumber, true},
        {"w_in", K::kNumber, false}}},
      {"CubaLIF",
       {{"tau_syn", K::kNumber, true},
        {"tau_mem", K::kNumber, true},
        {"r", K::kNumber, true},
        {"v_leak", K::kNumber, true},
        {"v_threshold", K::kNumber, true},
        {"v_reset", K::kNumber, false},
        {"w_in", K::kNumber, false}}},
      {"Conv1d", convolution},
      {"Conv2d", convolution},
      {"SumPool2d", {{"kernel_size", K::kInteger, true}, {"stride", K::kInteger, true}, {"padding", K::kInteger, true}}},
      {"AvgPool2d", {{"kernel_size", K::kInteger, true}, {"stride", K::kInteger, true}, {"padding", K::kInteger, true}}},
      {"Flatten", {{"start_dim", K::kInteger, false}, {"end_dim", K::kInteger, false}, {"input_type", K::kInteger, false}}},
  };
  return specs;
}

constexpr const char* kTypes[] = {"Conv1d", "Conv2d", "Delay",   "Flatten", "Input", "NIRGraph",  "Output",
                                  "Affine", "Linear", "Scale",   "CubaLI",  "CubaLIF", "I",       "IF",
                                  "LI",     "LIF",    "AvgPool2d", "SumPool2d", "Threshold"};

class Parser {
 public:
  explicit Parser(const Hdf5File& file) : file_(file.file) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(file_ + ": HDF5 path '" + path + "': " + what);
  }

  std::string read_string(const Dataset& d) const {
    if (d.kind != Dataset::Kind::kString) fail(d.path, "is " + d.dtype() + "; expected a string");
    if (!d.scalar && !(d.shape.size() == 1 && d.shape[0] == 1)) fail(d.path, "expected a scalar string");
    if (d.strings.size() != 1) fail(d.path, "expected one string");
    return d.strings[0];
  }

  Tensor read_tensor(const Dataset& d, FieldKind kind) const {
    Tensor t;
    t.path = d.path;
    t.dtype = d.dtype();
    if (d.kind == Dataset::Kind::kFloat) {
      if (kind == FieldKind::kInteger || kind == FieldKind::kPadding) {
        fail(d.path, "is " + d.dtype() + "; expected integers (int64, as NIR writes shapes, strides and sizes)");
      }
      t.values = d.floats;
    } else if (d.kind == Dataset::Kind::kInteger) {
      t.integer = true;
      t.values.reserve(d.integers.size());
      for (auto v : d.integers) t.values.push_back(static_cast<double>(v));
    } else {
      fail(d.path, "is " + d.dtype() + "; expected " +
                       std::string(kind == FieldKind::kNumber ? "a float32 or float64 array" : "integers"));
    }
    for (auto e : d.shape) t.shape.push_back(static_cast<std::int64_t>(e));
    for (std::size_t k = 0; k < t.values.size(); ++k) {
      if (!std::isfinite(t.values[k])) fail(d.path, "element " + std::to_string(k) + " is not finite");
    }
    return t;
  }

  Graph read_graph(const Group& g, std::uint32_t depth) {
    if (depth > 8) fail(g.path, "NIRGraph nodes nest deeper than 8");
    Graph graph;
    graph.path = g.path;
    const Group* nodes = g.find_group("nodes");
    if (nodes == nullptr) fail(g.path + "/nodes", "missing; a NIRGraph has a group 'nodes'");
    const Dataset* edges = g.find_dataset("edges");
    if (edges == nullptr) fail(g.path + "/edges", "missing; a NIRGraph has a dataset 'edges' of shape (E, 2)");
    for (const auto& d : g.datasets) {
      if (d.name != "type" && d.name != "edges") fail(d.path, "unexpected dataset; a NIRGraph has type, nodes, edges, metadata");
    }
    for (const auto& sub : g.groups) {
      if (sub.name != "nodes" && sub.name != "metadata") fail(sub.path, "unexpected group; a NIRGraph has type, nodes, edges, metadata");
    }
    if (!nodes->datasets.empty()) fail(nodes->datasets.front().path, "unexpected dataset; 'nodes' holds one group per node");
    for (const auto& child : nodes->groups) graph.nodes.push_back(read_node(child, depth));
    if (edges->element_count() != 0) {
      if (edges->kind != Dataset::Kind::kString || edges->shape.size() != 2 || edges->shape[1] != 2) {
        fail(edges->path, "is " + edges->dtype() + " of shape " + shape_text(edges->shape) +
                              "; expected strings of shape (E, 2), one (source, target) pair per edge");
      }
      for (std::size_t e = 0; e < edges->shape[0]; ++e) {
        const std::string& source = edges->strings[2 * e];
        const std::string& target = edges->strings[2 * e + 1];
        for (const std::string* end : {&source, &target}) {
          if (graph.find(*end) == nullptr) {
            fail(edges->path, "edge " + std::to_string(e) + " ('" + source + "' -> '" + target + "') names '" + *end +
                                  "', which is not a node of this graph");
          }
        }
        graph.edges.emplace_back(source, target);
      }
    }
    return graph;
  }

  Node read_node(const Group& g, std::uint32_t depth) {
    Node node;
    node.name = g.name;
    node.path = g.path;
    const Dataset* type = g.find_dataset("type");
    if (type == nullptr) fail(g.path + "/type", "missing; every node has a scalar string 'type'");
    node.type = read_string(*type);
    if (node.type == "NIRGraph") {
      node.graph = std::make_shared<Graph>(read_graph(g, depth + 1));
      return node;
    }
    const auto& specs = type_specs();
    const auto spec = std::find_if(specs.begin(), specs.end(), [&](const TypeSpec& s) { return node.type == s.type; });
    if (spec == specs.end()) {
      std::string known;
      for (const char* t : kTypes) known += (known.empty() ? "" : ", ") + std::string(t);
      fail(type->path, "unknown node type '" + node.type + "'; expected one of " + known);
    }
    std::string names;
    for (const auto& f : spec->fields) names += (names.empty() ? "" : ", ") + std::string(f.name);
    for (const auto& sub : g.groups) {
      if (sub.name != "metadata") fail(sub.path, "unexpected group; a " + node.type + " node has " + names + " (and metadata)");
    }
    for (const auto& d : g.datasets) {
      if (d.name == "type") continue;
      const auto field = std::find_if(spec->fields.begin(), spec->fields.end(),
                                      [&](const FieldSpec& f) { return d.name == f.name; });
      if (field == spec->fields.end()) {
        fail(d.path, "unexpected dataset; a " + node.type + " node has " + (names.empty() ? "no fields" : names));
      }
      if (field->kind == FieldKind::kPadding && d.kind == Dataset::Kind::kString) {
        node.padding_mode = read_string(d);
        if (node.padding_mode != "same" && node.padding_mode != "valid") {
          fail(d.path, "padding '" + node.padding_mode + "'; expected integers, 'same' or 'valid'");
        }
        continue;
      }
      node.fields.emplace(d.name, read_tensor(d, field->kind));
    }
    for (const auto& f : spec->fields) {
      if (!f.required) continue;
      const bool present = node.fields.count(f.name) > 0 || (f.kind == FieldKind::kPadding && !node.padding_mode.empty());
      if (!present) fail(g.path + "/" + f.name, "missing; a " + node.type + " node has " + names);
    }
    return node;
  }

  static std::string shape_text(const std::vector<std::uint64_t>& shape) {
    std::string s = "(";
    for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
    return s + (shape.size() == 1 ? ",)" : ")");
  }

 private:
  std::string file_;
};

}  // namespace

const Tensor* Node::field(const std::string& field_name) const {
  const auto it = fields.find(field_name);
  return it == fields.end() ? nullptr : &it->second;
}

const Node* Graph::find(const std::string& node_name) const {
  for (const auto& n : nodes) {
    if (n.name == node_name) return &n;
  }
  return nullptr;
}

std::span<const char* const> nir_types() { return kTypes; }

NirFile parse_nir(const Hdf5File& file) {
  Parser parser(file);
  NirFile nir;
  nir.file = file.file;
  if (const Dataset* version = file.root.find_dataset("version")) nir.version = parser.read_string(*version);
  const Group* node = file.root.find_group("node");
  if (node == nullptr) {
    if (file.root.find_group("nodes") != nullptr) {
      parser.fail("/nodes", "the NIR 0.0.x layout (nodes at the root) is not supported; expected '/node' (NIR >= 0.0.6)");
    }
    parser.fail("/node", "missing; a NIR graph file holds its graph in the group '/node'");
  }
  const Dataset* type = node->find_dataset("type");
  if (type == nullptr) parser.fail("/node/type", "missing; expected the string \"NIRGraph\"");
  const std::string top = parser.read_string(*type);
  if (top != "NIRGraph") parser.fail(type->path, "is '" + top + "'; the top node must be a NIRGraph");
  nir.graph = parser.read_graph(*node, 0);
  return nir;
}

NirFile read_nir(const std::filesystem::path& path, const Hdf5Limits& limits) {
  return parse_nir(read_hdf5_tree(path, limits));
}

NirFile read_nir_image(std::span<const std::byte> bytes, const std::string& name, const Hdf5Limits& limits) {
  return parse_nir(read_hdf5_tree_image(bytes, name, limits));
}

}  // namespace ganglion::nir
