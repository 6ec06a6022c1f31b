# A small CUBA network over 6 cores, for the MPI tests (tests/mpi): Poisson and constant input, delays
# 1 to 3, a spike recorder and a weight recorder, so messages cross between every pair of ranks.
format: ganglion-circuit/1
name: mpi-cuba-cores
params:
  p: 0.2
network:
  max_delay: 3
  limits: {compartments: 80}
groups:
  - {name: exc, model: cuba_lif, size: 320}
  - {name: inh, model: cuba_lif, size: 80}
inputs:
  - {name: drive, generator: poisson, size: 40, params: {probability: 0.05, stream: 7}}
  - {name: bias, generator: constant, target: inh, value: 2.0, neurons: [0, 1, 2, 3], begin: 10, end: 200}
connections:
  - {name: drive->exc, pre: drive, post: exc, connectivity: {fixed_probability: 0.3, seed: 5}, weight: 4.0, delay: 2}
  - {name: exc->exc, pre: exc, post: exc, connectivity: {fixed_probability: "${p}", seed: 1}, weight: 1.62, delay: 1}
  - {name: exc->inh, pre: exc, post: inh, connectivity: {fixed_probability: "${p}", seed: 2}, weight: 1.62, delay: 3}
  - {name: inh->exc, pre: inh, post: exc, connectivity: {fixed_probability: "${p}", seed: 3}, weight: -9.0, receptor: 1, delay: 2}
  - {name: inh->inh, pre: inh, post: inh, connectivity: {fixed_probability: "${p}", seed: 4}, weight: -9.0, receptor: 1}
recorders:
  - {kind: spikes, group: exc, file: exc_spikes.csv}
  - {kind: spikes, group: inh, file: inh_spikes.csv, begin: 50, end: 250}
  - {kind: weights, connection: inh->exc, every: 100, file: inh_exc_weights.csv}
energy:
  profiles: [loihi, spinnaker]
