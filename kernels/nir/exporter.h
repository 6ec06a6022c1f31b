// ganglion/kernels/nir/exporter.h — a ganglion network as a NIR graph file that NIR's reference reader
// (github neuromorphs/NIR `nir/serialization.py::read`) accepts, and that import_nir (importer.h) reads
// back with the same spikes.
//
// Contract
//   export_nir(network, options) maps
//     relay_source group G        → Input node G, shape [size] (int64)
//     nir_neuron group G          → a node of its kind (I, IF, LI, LIF, CubaLI, CubaLIF, Threshold) named G,
//                                   every NIR field as a float64 array of shape [size], and nothing else
//     projection P: A → B         → per synaptic delay d: Linear node "P" ("P.d<d>" when it has several
//                                   delays), weight float32 (size of B, size of A) (ganglion's weights are
//                                   float32, so they are written exactly), and when needed a Delay node
//                                   "P.delay" (float64, seconds) before B
//     options.outputs             → an Output node per named group ("output", or "output_<group>" when
//                                   there are several), shape [size]
//   plus `/version` and `/node/type`, `/node/edges` as NIR writes them (hdf5_tree.h): the layout of NIR
//   1.0.7. Node names are the group and projection names with '/' replaced by '.'.
//   Timing: ganglion's synapse of delay d carries a spike from tick t to t + d. NIR's forward edge
//   carries the same step, its recurrent edge (recurrence.h) the previous one, so the Delay node holds
//   d steps on a forward edge and d − 1 on a recurrent one; step k of the file is tick k of the network.
//   What NIR cannot express is a ConfigError naming the group or projection and why: another model, a
//   learning rule, a receptor other than 0, subtractive reset or the updated-current order (NIR ≥ 1.0.6
//   has neither), exact integration of a leaky kind (a file carries no integration scheme), parameters
//   with another dt than options.dt, a group that is held before a start tick but would not stay at
//   rest there.
//   write_nir_file(path, network, options) writes it.
//   export_graph(file) writes a parsed NIR graph (graph.h) back in the same layout: /version when the file
//   had one, every node with its type and fields (same names, shapes and values; float32 fields as
//   float32, other floats as float64, integers as int64, a Conv padding string as a string), nested
//   graphs as nested groups, and each graph's edges in their order (an empty list as NIR writes it).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "kernels/nir/graph.h"
#include "kernels/nir/hdf5_tree.h"
#include "runtime/network.h"

namespace ganglion::nir {

struct ExportOptions {
  double dt = 0.0;                   // seconds per tick; every nir_neuron group must have been built with it
  std::vector<std::string> outputs;  // groups that get an Output node
  std::string version = "1.0.7";     // written to /version
};

Group export_nir(const runtime::Network& network, const ExportOptions& options);

// One synapse of a built network, group-local: pre and post neuron, weight, delay in ticks.
struct NetworkSynapse {
  std::uint32_t pre, post;
  float weight;
  std::uint32_t delay;
};
// Every synapse of every projection (indexed by ProjectionId), core by core and row by row within a core.
std::vector<std::vector<NetworkSynapse>> synapses_by_projection(const runtime::Network& network);
void write_nir_file(const std::filesystem::path& path, const runtime::Network& network, const ExportOptions& options);

Group export_graph(const NirFile& file);

}  // namespace ganglion::nir
