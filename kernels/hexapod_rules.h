// ganglion/kernels/hexapod_rules.h — the three learning rules of the hexapod CPG (runtime/learning_rule.h).
//
// All three see, per learn step of tick t, the rows of presynaptic neurons j that spiked at t−1 (input, gyro
// and CPG neurons), which CPG neurons i spiked at t, and the modulators the io phase of t set from the
// movement's reward (kernels/hexapod_reward.h). η ~ U(0, 1) is a counter-based draw keyed by (network seed,
// synapse (j, i), tick), so runs are identical at any thread count and after a resume. Weights are clipped to
// [weight_min, weight_max] = [−2, 2] ("the weights saturate"). θ = learning_rate, 0.1 in the paper.
//
//   HexapodLiteralRule  eq. 3 as written: for post i spiked at t and pre j spiked at t−1,
//                       W_ij += θ·η·R_total[t]. Nothing else changes.
//   HexapodPaperRule    eq. 3, plus the reading that reproduces the paper's figures (docs/paper-reproduction.md,
//                       "literal and paper"; eq. 3 alone converges in about 20% of runs): for post
//                       i that did NOT spike at t, and pre j that spiked at t−1, W_ij += θ·η·R_unfired[t]
//                       (the leg-count part of the gyro reward: +2 if balance was lost with fewer than 3
//                       legs, −2 with more than 3, −2 to the idle tripod when a tripod moved).
//   HexapodImprovedRule the paper rule with complete credit assignment: the two outcomes that give the paper
//                       rule no learning signal get one. (a) Balance lost with exactly 3 legs (Algorithm 2
//                       assigns no gyro reward): the fired neurons also get lost_three_legs_fired (−2), as a
//                       loss with more legs would, so a wrong 3-leg set is unlearnt instead of drifting on the
//                       small ramped visual penalty. (b) No leg moved: the unfired neurons get
//                       empty_unfired (+2), as fewer than 3 legs do when balance is lost, so silence is left.
//                       It reads the "hexapod.lost_legs" (legs moved if balance was lost, else −1) and
//                       "hexapod.legs_moved" modulators.
//                       See docs/paper-reproduction.md for the measurements behind it.
// The row call is direct (static learn_row), no virtual call per synapse.
#pragma once

#include <cstdint>
#include <string_view>

#include "runtime/learning_rule.h"
#include "runtime/network.h"
#include "runtime/random.h"

namespace ganglion::kernels {

enum class HexapodRuleKind { kLiteral, kPaper, kImproved };
std::string_view hexapod_rule_name(HexapodRuleKind kind);                 // "literal", "paper", "improved"
HexapodRuleKind parse_hexapod_rule(std::string_view name);                // ConfigError listing the names

struct HexapodRuleParams {
  double learning_rate = 0.1;   // θ (> 0)
  float weight_min = -2.0f;     // clip range
  float weight_max = 2.0f;
  runtime::ModulatorId reward = 0;           // R_total[t]
  runtime::ModulatorId reward_unfired = 0;   // R_unfired[t] (paper, improved)
  runtime::ModulatorId lost_legs = 0;        // legs moved when balance was lost, −1 when kept (improved)
  runtime::ModulatorId legs_moved = 0;       // legs moved at t (improved)
  double lost_three_legs_fired = -2.0;       // improved: extra reward to fired neurons, balance lost with 3 legs
  double empty_unfired = 2.0;                // improved: extra reward to unfired neurons when no leg moved
  double few_legs_unfired = 2.0;             // improved: the same when 1 or 2 legs moved and the reward gave none
};

// η for synapse (pre → post) at learn tick `tick`, in [0, 1).
inline double hexapod_eta(std::uint64_t seed, NeuronId pre, NeuronId post, Tick tick) {
  const std::uint64_t synapse = (static_cast<std::uint64_t>(pre) << 24) | post;
  return runtime::random_uniform(seed, runtime::stream_id(runtime::RandomStream::kUserStreamBase, synapse),
                                 static_cast<std::uint64_t>(tick));
}

void validate(const HexapodRuleParams& params, std::string_view where);

namespace detail {
// The shared row kernel: fired posts move by θ·η·fired_reward, unfired ones by θ·η·unfired_reward.
template <bool kUpdateUnfired>
runtime::LearnResult hexapod_learn_row(const HexapodRuleParams& p, const runtime::LearnRow& row, double fired_reward,
                                       double unfired_reward) {
  runtime::LearnResult result;
  for (std::size_t k = 0; k < row.targets.size(); ++k) {
    const std::uint32_t local = row.targets[k];
    const bool fired = row.post_spiked[local] != 0;
    if (!kUpdateUnfired && !fired) continue;
    const double reward = fired ? fired_reward : unfired_reward;
    if (reward == 0.0) continue;
    const double eta = hexapod_eta(row.seed, row.pre, row.local_to_global[local], row.tick);
    float w = static_cast<float>(row.weights[k] + p.learning_rate * eta * reward);
    result.clipped += (w < p.weight_min || w > p.weight_max) ? 1 : 0;
    w = w < p.weight_min ? p.weight_min : (w > p.weight_max ? p.weight_max : w);
    row.weights[k] = w;
    ++result.changed;
  }
  return result;
}
}  // namespace detail

struct HexapodLiteralRule {
  static constexpr const char* kName = "hexapod_literal";
  using Params = HexapodRuleParams;
  static void validate(const Params& p, std::string_view where) { kernels::validate(p, where); }
  static runtime::WeightBounds weight_bounds(const Params& p) { return {p.weight_min, p.weight_max}; }
  static runtime::LearnResult learn_row(const Params& p, const runtime::LearnRow& row) {
    return detail::hexapod_learn_row<false>(p, row, row.modulators[p.reward], 0.0);
  }
};

struct HexapodPaperRule {
  static constexpr const char* kName = "hexapod_paper";
  using Params = HexapodRuleParams;
  static void validate(const Params& p, std::string_view where) { kernels::validate(p, where); }
  static runtime::WeightBounds weight_bounds(const Params& p) { return {p.weight_min, p.weight_max}; }
  static runtime::LearnResult learn_row(const Params& p, const runtime::LearnRow& row) {
    return detail::hexapod_learn_row<true>(p, row, row.modulators[p.reward], row.modulators[p.reward_unfired]);
  }
};

struct HexapodImprovedRule {
  static constexpr const char* kName = "hexapod_improved";
  using Params = HexapodRuleParams;
  static void validate(const Params& p, std::string_view where) { kernels::validate(p, where); }
  static runtime::WeightBounds weight_bounds(const Params& p) { return {p.weight_min, p.weight_max}; }
  static runtime::LearnResult learn_row(const Params& p, const runtime::LearnRow& row) {
    const double lost_legs = row.modulators[p.lost_legs];
    const double fired = row.modulators[p.reward] + (lost_legs == 3.0 ? p.lost_three_legs_fired : 0.0);
    double unfired = row.modulators[p.reward_unfired];
    const double legs = row.modulators[p.legs_moved];
    if (legs == 0.0) unfired += p.empty_unfired;
    // Fewer than three legs always recruits, as Algorithm 2 does when they lose balance: on a body where a
    // pair can keep its balance and still advance (physics), the paper rule gives the silent neurons nothing.
    if ((legs == 1.0 || legs == 2.0) && row.modulators[p.reward_unfired] == 0.0) unfired += p.few_legs_unfired;
    return detail::hexapod_learn_row<true>(p, row, fired, unfired);
  }
};

struct HexapodCpg;
// Sets `kind`'s rule on the circuit's three plastic projections, with the circuit's modulator ids filled in.
void set_hexapod_rule(runtime::NetworkBuilder& builder, const HexapodCpg& cpg, HexapodRuleKind kind,
                      HexapodRuleParams params);

}  // namespace ganglion::kernels
