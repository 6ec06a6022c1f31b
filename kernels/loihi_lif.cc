#include "kernels/loihi_lif.h"

#include <algorithm>
#include <string>

#include "runtime/types.h"

namespace ganglion::kernels {

void LoihiLif::validate(const Params& p, std::string_view where) {
  auto in_range = [&](std::int64_t value, std::int64_t low, std::int64_t high, const char* field) {
    if (value < low || value > high) {
      throw ConfigError(std::string(where), field,
                        "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
                            std::to_string(value));
    }
  };
  in_range(p.du, 0, 4095, "du");
  in_range(p.dv, 0, 4095, "dv");
  in_range(p.vth, 0, 131071, "vth");
  in_range(p.bias_mantissa, -4096, 4095, "bias_mantissa");
  in_range(p.bias_exponent, -7, 7, "bias_exponent");
  in_range(p.u0, -kHalfRange + 1, kHalfRange, "u0");
  in_range(p.v0, -kHalfRange + 1, kHalfRange - 1, "v0");
  in_range(p.shifted_receptors, 0, static_cast<std::int64_t>(kMaxShiftedReceptors), "shifted_receptors");
  for (std::uint32_t r = 0; r < p.shifted_receptors; ++r) in_range(p.receptor_shift[r], 1, 8, "receptor_shift");
}

std::uint32_t LoihiLif::add_shifted_receptor(Params& p, int exponent, std::string_view where) {
  if (exponent < -8 || exponent > -1) {
    throw ConfigError(std::string(where), "weight_exponent",
                      "a shifted receptor needs an exponent in [-8, -1], got " + std::to_string(exponent));
  }
  if (p.shifted_receptors == kMaxShiftedReceptors) {
    throw ConfigError(std::string(where), "weight_exponent",
                      "loihi_lif sums each projection with a negative weight_exponent separately, and takes at most " +
                          std::to_string(kMaxShiftedReceptors) + " of them per group");
  }
  p.receptor_shift[p.shifted_receptors] = static_cast<std::uint8_t>(-exponent);
  return ++p.shifted_receptors;
}

LoihiLif::Quantised LoihiLif::quantise_weights(std::span<double> mantissas) {
  Quantised q;
  if (mantissas.empty()) return q;
  const auto [low, high] = std::minmax_element(mantissas.begin(), mantissas.end());
  q.mode = *low >= 0.0 ? SignMode::kExcitatory : (*high <= 0.0 ? SignMode::kInhibitory : SignMode::kMixed);
  const double clip_low = q.mode == SignMode::kExcitatory ? 0.0 : (q.mode == SignMode::kInhibitory ? -255.0 : -256.0);
  const double clip_high = q.mode == SignMode::kInhibitory ? 0.0 : 255.0;
  for (double& w : mantissas) {
    const double clipped = std::clamp(w, clip_low, clip_high);
    q.clipped += clipped != w ? 1 : 0;
    // Mixed: the sign takes one of the 8 bits, so the lowest bit goes (an arithmetic shift: floor to even).
    const double truncated = q.mode == SignMode::kMixed ? 2.0 * std::floor(clipped / 2.0) : clipped;
    q.truncated += truncated != clipped ? 1 : 0;
    w = truncated;
  }
  return q;
}

}  // namespace ganglion::kernels
