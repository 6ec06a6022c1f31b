# CUBA × 16 (Brette et al. 2007 benchmark 2 at 64 000 neurons, fixed in-degree: p = 0.02 / 16) on 16 cores
# of 4000 neurons, for bench/mpi/run_cuba_x16.sh.
format: ganglion-circuit/1
name: cuba-x16
params:
  excitatory: 51200
  inhibitory: 12800
  p: 0.00125
network:
  max_delay: 1
  limits: {compartments: 4000, fan_in: 0, fan_out: 0}
groups:
  - {name: exc, model: cuba_lif, size: "${excitatory}"}
  - {name: inh, model: cuba_lif, size: "${inhibitory}"}
connections:
  - {name: exc->exc, pre: exc, post: exc, connectivity: {fixed_probability: "${p}", seed: 1}, weight: 1.62, receptor: 0}
  - {name: exc->inh, pre: exc, post: inh, connectivity: {fixed_probability: "${p}", seed: 2}, weight: 1.62, receptor: 0}
  - {name: inh->exc, pre: inh, post: exc, connectivity: {fixed_probability: "${p}", seed: 3}, weight: -9.0, receptor: 1}
  - {name: inh->inh, pre: inh, post: inh, connectivity: {fixed_probability: "${p}", seed: 4}, weight: -9.0, receptor: 1}
energy:
  profiles: [loihi]
