// ganglion/kernels/cuba_network.h — the CUBA benchmark network (Brette et al. 2007, benchmark 2).
//
// Builds Brian2's examples/CUBA.py as a ganglion Network:
//   groups      "exc" (3200 CubaLif) then "inh" (800 CubaLif), so global ids 0..3199 are excitatory
//               and 3200..3999 inhibitory, as Brian2's single group with i < 3200 excitatory
//   projections "exc->exc", "exc->inh": fixed probability p = 0.02, weight we = +1.62 mV
//               (60·0.27/10) onto receptor 0 (ge); "inh->exc", "inh->inh": p = 0.02, wi = −9 mV
//               (−20·4.5/10) onto receptor 1 (gi); self-connections allowed, as Brian2's connect(p=...)
//   delay       1 tick. Brian2's default schedule runs `ge += we` in the spike's own step, after that
//               step's state update, so the weight first shapes the integration of the next step.
//               Here a spike of tick t is delivered at t+1 and added to ge before t+1's integration:
//               the same step sees it first.
//   neurons     tau_m 20 ms, tau_e 5 ms, tau_i 10 ms, El −49 mV, Vt −50 mV, Vr −60 mV, refractory
//               5 ms, dt 0.1 ms, v uniform in [Vr, Vt] drawn from the network seed (CubaLif).
//   placement   800 neurons a core: 5 cores, each receiving 4000 rows (one per presynaptic neuron and
//               projection reaching it) and sending 4000 routes (each neuron reaches 5 cores). That is
//               the largest split that keeps Loihi's 4096 fan-in and fan-out per core; the default
//               1024 compartments a core would need 7700 rows on the core that holds the end of "exc"
//               and the start of "inh".
//   max_delay   1, so the accumulator ring has 2 slots (all delays are 1 tick).
//
// Scaling: `scale` multiplies both group sizes and divides p by the same factor, so every neuron
// keeps its 80 expected inputs (64 excitatory, 16 inhibitory) and the dynamics stay those of the
// benchmark. Networks larger than 4000 neurons break Loihi's 4096 fan-in at 800 neurons a core; pass
// limits with fan_in = fan_out = 0 (unlimited) and the compartments a core you want.
#pragma once

#include <cstdint>

#include "kernels/cuba_lif.h"
#include "runtime/network.h"

namespace ganglion::kernels {

struct CubaNetworkOptions {
  double scale = 1.0;                   // sizes × scale, p / scale (fixed in-degree)
  std::uint32_t excitatory = 3200;      // neurons of "exc" at scale 1
  std::uint32_t inhibitory = 800;       // neurons of "inh" at scale 1
  double connection_probability = 0.02;
  float excitatory_weight_mv = 1.62f;   // we = 60·0.27/10 mV
  float inhibitory_weight_mv = -9.0f;   // wi = −20·4.5/10 mV
  std::uint64_t seed = 1;               // network seed: initial v and connectivity
  runtime::CoreLimits limits{800, 4096, 4096};
  CubaLif::Params neuron{};
};

// The layout ganglion-cuba and the Python module give CUBA at `scale`. core_size 0 is one core without
// limits. Otherwise a core holds core_size neurons, within Loihi's 4096 fan-in and fan-out at scale 1 and
// without fan limits above it: a core of C neurons receives rows from about 4000·scale·(1 − e^(−0.02·C/scale))
// sources, which stays under 4096 above scale 1 only for cores of a few dozen neurons. The default core size
// is 800 at scale 1 (5 cores, the Loihi layout) and min(2000·scale, 16000) above: at least 2 cores, for
// threads to split, and no more cores than make it fast (docs/benchmarks.md, "CUBA at scale").
std::uint32_t default_cuba_core_size(double scale);
runtime::CoreLimits cuba_core_limits(double scale, std::uint32_t core_size);

// Throws ConfigError (naming the field) for a non-positive or non-finite scale, an empty group or a
// probability that scaling takes outside [0, 1]; core limits that cannot hold the network throw
// from NetworkBuilder::build, naming the core and the limit.
runtime::Network build_cuba_network(const CubaNetworkOptions& options = {});

}  // namespace ganglion::kernels
