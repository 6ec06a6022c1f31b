// ganglion/kernels/loihi_lif.h — Loihi CUBA LIF, bit-accurate with Lava's PyLifModelBitAcc.
//
// State: u (current) and v (voltage), signed 24-bit values held in int32. Per tick, with a_in the summed
// integer weights that arrived this tick:
//   u' = sign(u·(4096 − du − 1)) · (|u·(4096 − du − 1)| >> 12) + (a_in << 6)     wrapped into (−2^23, 2^23]
//   v' = sign(v·(4096 − dv)) · (|v·(4096 − dv)| >> 12) + u' + bias              clipped to [−2^23+1, 2^23−1]
//   spike when v' > vth << 6; then v' = 0 (u keeps its value)
//   bias = bias_mantissa << bias_exponent (>> −bias_exponent when negative)
// The "− 1" on the current decay is Loihi 1's ds_offset register (Lava sets ds_offset = 1, dm_offset = 0),
// so du = 4095 empties u every tick and du = 0 decays it by 4095/4096. The wrap of u follows Lava exactly
// (x > 2^23 → x − 2^24, x ≤ −2^23 → x + 2^24), generalised to a modular reduction for larger sums.
//
// Receives: one receptor, a_in. The synaptic 1-tick delay is the runtime's delay 1 (Lava's Dense sends at
// t the accumulation of spikes from t−1). Weights are 8-bit integer mantissas in [−256, 255] (the circuit
// loader checks this for projections onto loihi_lif); a connection's weight_exponent scales them by 2^e at
// connect time. The summed input is floored to an integer, so a negative exponent gives Lava's
// (Σw) >> −e whenever the float sum is exact (|Σw·2^e| < 2^24). Injected non-integer input is floored too.
// Parameters (Lava's names and ranges): du, dv in [0, 4095]; vth in [0, 131071]; bias_mantissa in
// [−4096, 4095]; bias_exponent in [−7, 7]; u0, v0 the initial state (24-bit).
// Active/inactive: a neuron with u = v = 0, no bias and no input is at rest.
// Numerical warnings: an update whose input was clipped to ±2^40 (which keeps the shifts inside int64)
// or whose v was clipped is reported as saturated; a non-finite input is reported as non-finite, and a
// NaN input adds nothing (an infinite one is clipped).
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include "runtime/neuron_model.h"

namespace ganglion::kernels {

struct LoihiLif {
  static constexpr const char* kName = "loihi_lif";
  static constexpr std::size_t kReceptors = 1;
  static constexpr std::int64_t kHalfRange = 1 << 23;  // 2^23: 24-bit signed bound

  struct Params {
    std::int32_t du = 4095;
    std::int32_t dv = 0;
    std::int32_t vth = 10;
    std::int32_t bias_mantissa = 0;
    std::int32_t bias_exponent = 0;
    std::int32_t u0 = 0;
    std::int32_t v0 = 0;
  };

  struct State {
    std::vector<std::int32_t> u;  // 24-bit current
    std::vector<std::int32_t> v;  // 24-bit voltage

    void resize(std::size_t n, const Params& p, const runtime::StateInit&) {
      u.assign(n, p.u0);
      v.assign(n, p.v0);
    }
    void for_each_field(runtime::FieldVisitor& f) {
      f.field("u", u);
      f.field("v", v);
    }
  };

  static void validate(const Params& p, std::string_view where);

  static constexpr std::int64_t bias(const Params& p) {
    return p.bias_exponent >= 0 ? static_cast<std::int64_t>(p.bias_mantissa) * (std::int64_t{1} << p.bias_exponent)
                                : static_cast<std::int64_t>(p.bias_mantissa) >> -p.bias_exponent;
  }
  // sign(x·factor) · (|x·factor| >> 12): the hardware's decay, truncating toward zero.
  static constexpr std::int64_t decay(std::int64_t x, std::int64_t factor) {
    const std::int64_t product = x * factor;
    return product < 0 ? -((-product) >> 12) : product >> 12;
  }
  // Into (−2^23, 2^23], as Lava's wrap of u.
  static constexpr std::int64_t wrap24(std::int64_t x) {
    const std::int64_t span = 2 * kHalfRange;
    std::int64_t r = (x + kHalfRange - 1) % span;
    if (r < 0) r += span;
    return r - kHalfRange + 1;
  }

  static runtime::UpdateResult update(const Params& p, State& s, std::uint32_t i, const float* input,
                                      const runtime::UpdateContext&) {
    constexpr double kInputBound = 1099511627776.0;  // 2^40: keeps the shifts inside int64
    double in = std::floor(static_cast<double>(input[0]));
    const bool non_finite = !std::isfinite(in);
    if (std::isnan(in)) in = 0.0;  // NaN has no integer value: it is counted, and adds nothing
    const bool input_clipped = in > kInputBound || in < -kInputBound;
    in = in > kInputBound ? kInputBound : (in < -kInputBound ? -kInputBound : in);
    const auto a_in = static_cast<std::int64_t>(in);
    const std::int64_t b = bias(p);
    const bool active = s.u[i] != 0 || s.v[i] != 0 || a_in != 0 || b != 0;
    const std::int64_t u = wrap24(decay(s.u[i], 4096 - p.du - 1) + a_in * 64);
    std::int64_t v = decay(s.v[i], 4096 - p.dv) + u + b;
    const bool v_clipped = v < -kHalfRange + 1 || v > kHalfRange - 1;
    v = v < -kHalfRange + 1 ? -kHalfRange + 1 : (v > kHalfRange - 1 ? kHalfRange - 1 : v);
    const bool spiked = v > (static_cast<std::int64_t>(p.vth) << 6);
    s.u[i] = static_cast<std::int32_t>(u);
    s.v[i] = spiked ? 0 : static_cast<std::int32_t>(v);
    return {spiked, active, non_finite, input_clipped || v_clipped};
  }
};

}  // namespace ganglion::kernels
