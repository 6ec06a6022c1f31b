# The MPI tests' CUBA network over 6 cores (tests/mpi) with learning: pair STDP on the input and
# reward-modulated STDP on the recurrent excitation under a scheduled reward, and a weight recorder on each,
# so weights learned on one rank are read by rank 0.
format: ganglion-circuit/1
name: mpi-plastic-cores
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
modulators:
  - name: dopamine
    source: {schedule: [[0, 0.0], [80, 1.0], [120, 0.0], [200, -0.5], [230, 0.0]]}
connections:
  - name: drive->exc
    pre: drive
    post: exc
    connectivity: {fixed_probability: 0.3, seed: 5}
    weight: 4.0
    delay: 2
    rule:
      name: pair_stdp
      params: {a_plus: 0.2, a_minus: 0.25, tau_plus: 15, tau_minus: 20, w_min: 0, w_max: 8}
  - name: exc->exc
    pre: exc
    post: exc
    connectivity: {fixed_probability: "${p}", seed: 1}
    weight: 1.62
    delay: 1
    rule:
      name: reward_stdp
      params: {a_plus: 0.1, a_minus: 0.12, tau_plus: 10, tau_minus: 10, tau_eligibility: 50,
               learning_rate: 0.5, w_min: 0, w_max: 3, reward: dopamine}
  - {name: exc->inh, pre: exc, post: inh, connectivity: {fixed_probability: "${p}", seed: 2}, weight: 1.62, delay: 3}
  - {name: inh->exc, pre: inh, post: exc, connectivity: {fixed_probability: "${p}", seed: 3}, weight: -9.0, receptor: 1, delay: 2}
  - {name: inh->inh, pre: inh, post: inh, connectivity: {fixed_probability: "${p}", seed: 4}, weight: -9.0, receptor: 1}
recorders:
  - {kind: spikes, group: exc, file: exc_spikes.csv}
  - {kind: weights, connection: drive->exc, every: 50, file: drive_exc_weights.csv}
  - {kind: weights, connection: exc->exc, every: 100, file: exc_exc_weights.csv}
energy:
  profiles: [loihi]
