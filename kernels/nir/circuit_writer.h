// ganglion/kernels/nir/circuit_writer.h — an imported NIR graph written out as a circuit file.
//
// Contract
//   circuit_text(file, graph, options, source) is the text of a circuit file (ganglion-circuit/1,
//   docs/circuits.md) that builds the network of `graph` (import_nir of `file` with `options`) again, group for
//   group and synapse for synapse, in the same order, so that it runs bit for bit as the graph does:
//     Input node                 group {model: relay_source, size, params: {threshold: 0.5}}
//     neuron node                group {model: nir_neuron, size, params: {kind, dt, start_tick (its
//                                pipeline depth), its NIR fields, reset, current, integration}}
//     projection (composed)      connection {connectivity: {list: [[pre, post, weight, delay], ...]}}
//     Affine/Conv bias           constant inputs "<node>.bias", one per distinct value, from the
//                                group's first step
//     Output node NAME           a spike recorder into output_NAME.csv (a spiking group it passes on
//                                unchanged) or a state recorder of v into output_NAME_v.csv (a
//                                non-spiking one); a comment gives the tick of step 0
//     the graph itself           a `nir:` section: the options and every node, field and edge of `file`
//                                exactly (provenance.h), which `ganglion-nir convert` writes back as the
//                                original graph while the circuit still builds what it says
//   Group names are the flat node names (nested graphs "outer/inner"). The Input groups are driven by
//   what the circuit connects to them (a projection of weight 1 passes each spike on).
//   What a circuit file cannot say is a ConfigError naming the node and why: a neuron parameter that
//   differs between the neurons of a node (circuit files give one value per group), an Output that is
//   a weighted sum or several nodes' sum, or a text longer than the circuit loader reads (4 MiB).
#pragma once

#include <string>

#include "kernels/nir/importer.h"

namespace ganglion::nir {

std::string circuit_text(const NirFile& file, const ImportedGraph& graph, const ImportOptions& options,
                         const std::string& source);

}  // namespace ganglion::nir
