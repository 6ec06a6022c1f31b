// ganglion/kernels/nir/graph.h — a NIR graph file (github neuromorphs/NIR, `nir/serialization.py`) as C++ data,
// checked field by field against the primitives of NIR `nir/ir/*.py`.
//
// Contract
//   parse_nir(file) takes an HDF5 tree (hdf5_tree.h) in NIR's layout, from format 0.2 (`/version` "0.1.1",
//   "0.2.0") to 1.0.7 and the main branch after it (gzip-compressed datasets):
//     /version             optional scalar string (NIR's own reader never checks it)
//     /node                the top graph: `type` = "NIRGraph", group `nodes/`, dataset `edges` (E, 2)
//                          strings (an empty list is written as a float64 (0,) dataset), optional `metadata/`
//     /node/nodes/<name>/  `type` plus one dataset per field of the node's primitive; a nested NIRGraph
//                          repeats the graph layout.
//   Every node must have exactly its primitive's fields: a missing required field, an extra dataset or
//   group (other than `metadata`), a string where a number belongs, a float where an integer belongs
//   (shapes, strides, ...), an unknown type string, an edge naming a node its graph lacks: each is a
//   ConfigError "FILE: HDF5 path '/node/nodes/lif1/tau': what was expected". Optional fields: `v_reset`
//   (IF, LIF, CubaLIF; NIR ≥ 1.0.6, read as zeros when absent, NIR PR #143), `w_in` (CubaLI, CubaLIF;
//   default 1), `input_shape` (Conv1d, Conv2d; written since NIR 1.0), Flatten's `start_dim` (default 1),
//   `end_dim` (default −1) and `input_type`. The pre-0.2 layout (`/nodes` at the root) is rejected.
//   Metadata is accepted and not interpreted (NIR: "no backend should rely on this metadata").
//   Shapes are not checked here; the importer infers and checks them (importer.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kernels/nir/hdf5_tree.h"

namespace ganglion::nir {

// A numeric field: floats, or integers stored exactly in `values`.
struct Tensor {
  std::string path;                  // HDF5 path of the dataset
  std::vector<std::int64_t> shape;   // empty for a 0-d (scalar) dataset
  std::vector<double> values;        // C order
  std::string dtype;                 // as stored: "float32", "float64", "int64", ...
  bool integer = false;

  std::uint64_t size() const { return values.size(); }
};

struct Graph;

struct Node {
  std::string name;
  std::string path;   // HDF5 path of the node's group
  std::string type;   // NIR type string: "LIF", "Conv2d", "NIRGraph", ...
  std::map<std::string, Tensor> fields;
  std::string padding_mode;        // Conv1d/Conv2d padding given as a string: "same" or "valid"
  std::shared_ptr<Graph> graph;    // NIRGraph

  const Tensor* field(const std::string& field_name) const;
};

struct Graph {
  std::string path;  // HDF5 path of the graph's group ("/node" for the top graph)
  std::vector<Node> nodes;  // in name order
  std::vector<std::pair<std::string, std::string>> edges;  // (source, target), file order

  const Node* find(const std::string& node_name) const;
};

struct NirFile {
  std::string file;     // name used in errors
  std::string version;  // "/version", or "" when the file has none
  Graph graph;
};

// The type strings NIR can serialise (NIR `nir/ir/__init__.py`).
std::span<const char* const> nir_types();

NirFile parse_nir(const Hdf5File& file);
NirFile read_nir(const std::filesystem::path& path, const Hdf5Limits& limits = {});
NirFile read_nir_image(std::span<const std::byte> bytes, const std::string& name, const Hdf5Limits& limits = {});

}  // namespace ganglion::nir
