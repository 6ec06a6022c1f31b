// ganglion/runtime/numerical_warnings.h — counts of numerical trouble, as MuJoCo counts its warnings
// (mjData::warning): the run goes on, and the counts say how often something went wrong.
//
//   non_finite_state   neuron updates that left a neuron's state NaN or infinite (or, for a
//                      fixed-point model, were given non-finite input). Such a neuron does not spike
//                      because of it: every model's threshold comparison is false for NaN.
//   clipped_weights    weight updates by a learning rule that the rule clipped to its bounds.
//   saturated_updates  neuron updates of a fixed-point model that clipped its input accumulator or
//                      its state to the register range (LoihiLif: input to ±2^40, v to ±(2^23 − 1)).
//
// Each core keeps one NumericalWarnings and adds to it from its own worker thread, once per update
// range or rule call; the Simulator sums them over cores. Models and rules
// report what they can see (runtime/neuron_model.h, runtime/learning_rule.h): a plug-in model that
// reports nothing counts nothing. They are not saved in checkpoints: a resumed run counts from zero.
#pragma once

#include <cstdint>

namespace ganglion::runtime {

struct NumericalWarnings {
  std::uint64_t non_finite_state = 0;
  std::uint64_t clipped_weights = 0;
  std::uint64_t saturated_updates = 0;

  NumericalWarnings& operator+=(const NumericalWarnings& o) {
    non_finite_state += o.non_finite_state;
    clipped_weights += o.clipped_weights;
    saturated_updates += o.saturated_updates;
    return *this;
  }
  std::uint64_t total() const { return non_finite_state + clipped_weights + saturated_updates; }
  friend bool operator==(const NumericalWarnings&, const NumericalWarnings&) = default;
};

}  // namespace ganglion::runtime
