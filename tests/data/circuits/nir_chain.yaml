format: ganglion-circuit/1
name: nir_chain
description: A relay input into a recurrent LIF group and a CubaLIF readout, in nir_neuron groups (docs/nir.md).
groups:
  - {name: exc, model: nir_neuron, size: 4, params: {kind: LIF, dt: 1e-3, tau: 5e-3, r: 5, v_threshold: 1}}
  - {name: out, model: nir_neuron, size: 2, params: {kind: CubaLIF, dt: 1e-3, tau_mem: 4e-3, tau_syn: 2e-3, r: 4, w_in: 2, v_threshold: 1}}
inputs:
  - {name: in, generator: relay, size: 3, params: {threshold: 0.5}}
connections:
  - {pre: in, post: exc, connectivity: all_to_all, weight: 0.6}
  - {pre: exc, post: exc, connectivity: {all_to_all: true, allow_self: false}, weight: 0.1}
  - {pre: exc, post: out, connectivity: all_to_all, weight: 0.4, delay: 2}
recorders:
  - {kind: spikes, group: out, file: out_spikes.csv}
