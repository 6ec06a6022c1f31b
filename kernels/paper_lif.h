// ganglion/kernels/paper_lif.h — the seed paper's discrete LIF neuron (Lele et al., eq. 1).
//
//   V[t] = V[t−1] / alpha + I[t]        alpha > 1 is the leak divisor
//   spike when V[t] > threshold; then V = reset and the neuron is refractory
//
// Receives: one receptor, the summed weights of the spikes that arrived this tick (I in eq. 1).
// Refractory reading: the seed's "refractory period of two time units" is read as a
// minimum inter-spike interval of 2 ticks, i.e. `refractory` = 1 tick after a spike in which the
// neuron ignores input, holds V at reset and cannot fire. A tripod gait needs each neuron to fire
// every second tick, which this allows and a longer refractory would not.
// Active/inactive: a neuron with V == 0, no input and no refractory countdown is at rest (inactive).
// A NaN V (from a NaN input) never exceeds the threshold, so it never spikes and stays NaN; each such
// update is reported as non-finite (runtime/numerical_warnings.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/neuron_model.h"

namespace ganglion::kernels {

struct PaperLif {
  static constexpr const char* kName = "paper_lif";
  static constexpr std::size_t kReceptors = 1;

  struct Params {
    double alpha = 1.1;           // leak divisor (> 1)
    double threshold = 1.0;       // V_thresh
    double reset = 0.0;           // resting / reset potential
    std::int32_t refractory = 1;  // ticks after a spike with no integration and no spike (>= 0)
  };

  struct State {
    std::vector<double> v;               // membrane potential
    std::vector<std::int32_t> refractory; // ticks of refractoriness left

    void resize(std::size_t n, const Params& p, const runtime::StateInit&) {
      v.assign(n, p.reset);
      refractory.assign(n, 0);
    }
    void for_each_field(runtime::FieldVisitor& f) {
      f.field("v", v);
      f.field("refractory", refractory);
    }
  };

  static void validate(const Params& p, std::string_view where);

  static runtime::UpdateResult update(const Params& p, State& s, std::uint32_t i, const float* input,
                                      const runtime::UpdateContext&) {
    const double in = input[0];
    if (s.refractory[i] > 0) {
      --s.refractory[i];
      s.v[i] = p.reset;
      return {false, true};
    }
    const bool active = s.v[i] != p.reset || in != 0.0;
    s.v[i] = s.v[i] / p.alpha + in;
    if (s.v[i] > p.threshold) {
      s.v[i] = p.reset;
      s.refractory[i] = p.refractory;
      return {true, true};
    }
    return {false, active, !std::isfinite(s.v[i])};
  }
};

}  // namespace ganglion::kernels
