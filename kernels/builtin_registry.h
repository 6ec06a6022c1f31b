// ganglion/kernels/builtin_registry.h — registers ganglion's own kernels into a Registry.
//
//   models      paper_lif, cuba_lif, loihi_lif, nir_neuron
//   generators  periodic_source, poisson_source, relay_source (also usable as a group's model)
//   rules       pair_stdp, reward_stdp, and the hexapod rules literal, paper, improved
// Parameter names are the Params field names of each kernel (see its header); modulator parameters
// (reward, reward_unfired, reward_baseline) name a modulator declared in the circuit.
// Projections onto loihi_lif must have integer weight mantissas in [−256, 255] (8-bit weights).
#pragma once

#include "runtime/registry.h"

namespace ganglion::kernels {

void register_builtin_kernels(runtime::Registry& registry);

}  // namespace ganglion::kernels
