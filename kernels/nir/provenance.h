// ganglion/kernels/nir/provenance.h — the NIR graph a circuit file was converted from, kept in the circuit so
// that converting it back writes the original nodes, names, edges and datasets.
//
// Contract
//   circuit_text (circuit_writer.h) ends the circuit file with a `nir:` section (docs/nir.md, "Round
//   trips"): the import options (dt, reset, current, integration), the file's /version (left out when
//   the file has none), and the whole graph, node by node (nested graphs nested), every field with its
//   dtype, shape and values written exactly (float32 with 9 significant digits and read back with
//   strtof, float64 with 17 and strtod, integers as integers), a Conv padding string as `padding_mode`,
//   and the edges in file order. Integers of another width are recorded as int64 and floats of another
//   width as float64: the dtypes NIR's writer and write_hdf5_tree (hdf5_tree.h) use.
//   read_provenance(circuit) parses that section back (nullopt when the circuit has none) into a NirFile
//   checked as parse_nir checks a file (graph.h: node types, fields, edges), and the options; a malformed
//   section is a ConfigError "FILE:LINE:COL: field 'nir.graph.nodes[2].fields.weight.values': ...".
//   provenance_difference(provenance, circuit) imports the recorded graph (import_nir with the recorded
//   options) and compares what it builds with the circuit: every group (name, model, size, every
//   parameter bit for bit, and the reset, current order and integration where its kind uses them), every
//   projection (name, pre, post, receptor, no learning rule, the same synapses with the same float32
//   weights and delays) and the constant inputs (the biases: group, value, neurons, first tick). It
//   returns "" when they are equal, else the first difference in words. The circuit's recorders,
//   modulators and bindings are not compared: they are not part of a NIR graph.
//   export_circuit(circuit, options) is what `ganglion-nir convert CIRCUIT.yaml OUT.nir` writes: when no
//   Output groups are asked for, the circuit has a `nir:` section, options.dt is the recorded dt and the
//   circuit equals the recorded graph, the recorded graph (export_graph, exporter.h); otherwise the
//   network through export_nir (Output nodes after options.outputs, by default the groups the circuit's
//   spike recorders name), with `note` saying why the recorded graph was not written (the note is also
//   in the message of a ConfigError that export_nir throws then).
#pragma once

#include <optional>
#include <string>

#include "kernels/circuit/circuit.h"
#include "kernels/nir/exporter.h"
#include "kernels/nir/graph.h"
#include "kernels/nir/importer.h"

namespace ganglion::nir {

struct Provenance {
  NirFile file;
  ImportOptions options;  // dt, reset, current and integration as recorded; the rest default
};

std::optional<Provenance> read_provenance(const circuit::Circuit& circuit);
std::string provenance_difference(const Provenance& provenance, const circuit::Circuit& circuit);

struct CircuitExport {
  Group tree;                    // the HDF5 tree to write
  bool recorded_graph = false;   // true: the circuit's `nir:` section, checked against the circuit
  std::vector<std::string> outputs;  // export_nir's Output groups (when recorded_graph is false)
  std::string note;              // why a circuit with a `nir:` section was written from its network
};
CircuitExport export_circuit(const circuit::Circuit& circuit, const ExportOptions& options);

}  // namespace ganglion::nir
