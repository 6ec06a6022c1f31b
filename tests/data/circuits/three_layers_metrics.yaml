# The hand-counted 3-layer network of tests/energy/neurobench_metrics_test.cc as a circuit: periodic inputs
# → 3 paper LIF → 2 paper LIF, with a zero weight in each connection and absent synapses. `compartments`
# spreads it over cores (2 gives 4 cores) without changing a figure.
format: ganglion-circuit/1
name: three-layers-metrics
params: {compartments: 1024}
network:
  limits: {compartments: "${compartments}"}
inputs:
  - {name: in, generator: periodic, size: 2, params: {period: 2, phase: 0}}
groups:
  - {name: hidden, model: paper_lif, size: 3, params: {alpha: 2, threshold: 1, reset: 0, refractory: 0}}
  - {name: out, model: paper_lif, size: 2, params: {alpha: 2, threshold: 1, reset: 0, refractory: 0}}
connections:
  - {name: in->hidden, pre: in, post: hidden, connectivity: {list: [[0, 0, 1.5], [1, 1, 1.5], [0, 2, 0]]}}
  - name: hidden->out
    pre: hidden
    post: out
    connectivity: {list: [[0, 0, 0.6], [1, 0, 0.6], [1, 1, 0], [2, 1, 2], [0, 1, 0.4]]}
