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
// Receives (Lava's PyDenseModelBitAcc, lava-nc/lava src/lava/proc/dense/models.py, per tick and neuron):
//   a_in = Σ over projections p of shift(Σ_p w, e_p), shift(x, e) = x << e, or x >> −e (floor) for e < 0,
// with each projection's w its weight mantissas after quantise_weights(). Receptor 0 takes every
// projection with e ≥ 0 (weights pre-scaled by 2^e, which is linear and so exact) and injected input;
// receptors 1 .. shifted_receptors each take one projection with e < 0 (its unscaled mantissas) and
// are shifted separately, as Lava shifts each Dense's sum. add_shifted_receptor() adds one while
// connecting (the circuit loader does this). Each receptor's float sum is floored to an integer; it is
// Lava's integer sum exactly when the sum of |w·2^max(e, 0)| onto a neuron per receptor is at most
// 2^24 (every partial sum is then an exact float, in any order), which the circuit loader checks.
// The synaptic 1-tick delay is the runtime's delay 1 (Lava's Dense sends at t the accumulation of
// spikes from t−1). a_in is not wrapped to Lava's nominal int16 port width.
// Parameters (Lava's names and ranges): du, dv in [0, 4095]; vth in [0, 131071]; bias_mantissa in
// [−4096, 4095]; bias_exponent in [−7, 7]; u0, v0 the initial state (24-bit); shifted_receptors in
// [0, 15] with receptor_shift[r − 1] in [1, 8] for receptor r (set by add_shifted_receptor).
// Active/inactive: a neuron with u = v = 0, no bias and no input is at rest.
// Numerical warnings: an update whose input was clipped to ±2^40 (which keeps the shifts inside int64)
// or whose v was clipped is reported as saturated; a non-finite input is reported as non-finite, and a
// NaN input adds nothing (an infinite one is clipped).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/neuron_model.h"

namespace ganglion::kernels {

struct LoihiLif {
  static constexpr const char* kName = "loihi_lif";
  static constexpr std::size_t kReceptors = 1;
  static constexpr std::int64_t kHalfRange = 1 << 23;  // 2^23: 24-bit signed bound
  static constexpr std::size_t kMaxShiftedReceptors = 15;
  static constexpr double kExactInputBound = 16777216.0;  // 2^24: floats hold every integer up to it

  struct Params {
    std::int32_t du = 4095;
    std::int32_t dv = 0;
    std::int32_t vth = 10;
    std::int32_t bias_mantissa = 0;
    std::int32_t bias_exponent = 0;
    std::int32_t u0 = 0;
    std::int32_t v0 = 0;
    // Receptors 1 .. shifted_receptors: one projection each with a negative weight exponent;
    // receptor_shift[r − 1] is −e of receptor r's projection.
    std::uint32_t shifted_receptors = 0;
    std::array<std::uint8_t, kMaxShiftedReceptors> receptor_shift{};
  };
  static std::size_t receptors(const Params& p) { return 1 + p.shifted_receptors; }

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

  // Gives a projection with weight exponent `exponent` < 0 a receptor of its own; returns it. Throws
  // ConfigError (field "weight_exponent") when the exponent is outside [−8, −1] or the group has
  // kMaxShiftedReceptors already.
  static std::uint32_t add_shifted_receptor(Params& p, int exponent, std::string_view where);

  // Lava's sign modes of a weight matrix (src/lava/utils/weightutils.py): excitatory when no weight
  // is negative, inhibitory when none is positive (and some is negative), mixed otherwise.
  enum class SignMode { kExcitatory, kInhibitory, kMixed };
  struct Quantised {
    SignMode mode = SignMode::kExcitatory;
    std::uint64_t clipped = 0;    // weights moved by the clip
    std::uint64_t truncated = 0;  // weights moved by the truncation
  };
  // Quantises one projection's integer weight mantissas in place as PyDenseModelBitAcc does before
  // its first step, with its default 8 weight bits: clip to [0, 255] (excitatory), [−255, 0]
  // (inhibitory) or [−256, 255] (mixed), then, when mixed, clear the lowest bit (floor to even: the
  // sign takes one of the 8 bits). So an inhibitory −256 becomes −255, and a mixed 101 becomes 100,
  // −3 becomes −4.
  static Quantised quantise_weights(std::span<double> mantissas);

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

  // A receptor's sum as an integer: floored, and bounded so that the shifts stay inside int64.
  // A receptor's sum as an integer, floored and clipped to ±2^40 (which keeps the shifts inside int64). NaN has
  // no integer value: it is flagged, and adds nothing; an infinity is flagged and clipped.
  static std::int64_t integer_input(float value, bool& non_finite, bool& clipped) {
    constexpr double kInputBound = 1099511627776.0;  // 2^40
    double in = std::floor(static_cast<double>(value));
    non_finite |= !std::isfinite(in);
    if (std::isnan(in)) in = 0.0;
    clipped |= in > kInputBound || in < -kInputBound;
    in = in > kInputBound ? kInputBound : (in < -kInputBound ? -kInputBound : in);
    return static_cast<std::int64_t>(in);
  }

  static runtime::UpdateResult update(const Params& p, State& s, std::uint32_t i, const float* input,
                                      const runtime::UpdateContext&) {
    constexpr std::int64_t kInputBound = std::int64_t{1} << 40;
    bool non_finite = false;
    bool input_clipped = false;
    std::int64_t a_in = integer_input(input[0], non_finite, input_clipped);
    for (std::uint32_t r = 0; r < p.shifted_receptors; ++r) {
      a_in += integer_input(input[1 + r], non_finite, input_clipped) >> p.receptor_shift[r];
    }
    a_in = a_in > kInputBound ? kInputBound : (a_in < -kInputBound ? -kInputBound : a_in);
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
