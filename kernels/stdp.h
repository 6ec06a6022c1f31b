// ganglion/kernels/stdp.h — pair STDP with traces, and reward-modulated STDP with eligibility traces.
//
// Both are trace rules on the runtime's learning interface (runtime/learning_rule.h): the runtime keeps
// per-synapse state for them (kSynapseState) and, on ticks where a postsynaptic neuron of the core spiked
// (or, for R-STDP, the reward is non-zero), hands them every row of the projection (learn_every_row).
// The learn step of tick t sees pre spikes of t−1 (rows with pre_spiked) and post spikes of t.
// Traces decay lazily: each keeps its value and the tick it was last brought up to date, so a synapse
// costs nothing on ticks where neither end spiked.
//
// PairStdp (additive, all-to-all pairing through traces; Song, Miller & Abbott 2000; Morrison et al. 2008):
//   x (pre trace)  decays with tau_plus;  +1 at each pre spike
//   y (post trace) decays with tau_minus; +1 at each post spike
//   at a pre spike at t_pre:   w −= a_minus · y(t_pre)      (pairs with earlier posts: −A−·exp(−Δt/τ−))
//   at a post spike at t_post: w += a_plus · x(t_post)      (pairs with earlier pres:  +A+·exp(−Δt/τ+))
//   then w is clipped to [w_min, w_max]. Times are emission ticks (delays do not shift them).
//   A pre and a post in the same tick pair as post-before-pre with Δt = 0 (−A−): the pre is seen one
//   learn step later, after the post has entered y.
// RewardStdp (Izhikevich 2007, "Solving the distal reward problem"; Lava's RewardModulatedSTDP):
//   the same STDP pairings change an eligibility trace c instead of w; c decays with tau_eligibility;
//   every tick t: w += learning_rate · reward(t) · c(t), with c(t) including tick t's pairings and
//   reward(t) the modulator named by `reward` (set by the io phase of t). Then w is clipped.
// Units: ticks for all time constants (> 0); amplitudes and weights in the post model's input units.
// Per-synapse state (doubles): [x, tick of x, y, tick of y] and, for R-STDP, [c, tick of c].
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>

#include "runtime/learning_rule.h"
#include "runtime/network.h"

namespace ganglion::kernels {

struct StdpParams {
  double a_plus = 0.01;     // potentiation amplitude A+
  double a_minus = 0.012;   // depression amplitude A−
  double tau_plus = 20.0;   // ticks
  double tau_minus = 20.0;  // ticks
  float w_min = 0.0f;
  float w_max = 1.0f;
};

void validate(const StdpParams& p, std::string_view where);

namespace detail {
// Advances the synapse's traces for this learn step; returns the STDP change (before any reward).
inline double stdp_pairings(const StdpParams& p, const runtime::LearnRow& row, double* s, bool post_spiked) {
  const double t = static_cast<double>(row.tick);
  double change = 0.0;
  if (row.pre_spiked) {
    const double t_pre = t - 1.0;
    change -= p.a_minus * s[2] * std::exp(-(t_pre - s[3]) / p.tau_minus);
    s[0] = s[0] * std::exp(-(t_pre - s[1]) / p.tau_plus) + 1.0;
    s[1] = t_pre;
  }
  if (post_spiked) {
    change += p.a_plus * s[0] * std::exp(-(t - s[1]) / p.tau_plus);
    s[2] = s[2] * std::exp(-(t - s[3]) / p.tau_minus) + 1.0;
    s[3] = t;
  }
  return change;
}

// w rounded to float and clipped to [low, high]; `clipped` counts the values the bounds changed.
inline float clip(double w, float low, float high, std::uint64_t& clipped) {
  const auto f = static_cast<float>(w);
  clipped += (f < low || f > high) ? 1 : 0;
  return f < low ? low : (f > high ? high : f);
}
}  // namespace detail

struct PairStdp {
  static constexpr const char* kName = "pair_stdp";
  static constexpr std::size_t kSynapseState = 4;
  using Params = StdpParams;
  static void validate(const Params& p, std::string_view where) { kernels::validate(p, where); }
  static bool learn_every_row(const Params&, std::span<const double>, bool any_post_spiked) { return any_post_spiked; }
  static runtime::WeightBounds weight_bounds(const Params& p) { return {p.w_min, p.w_max}; }
  static runtime::LearnResult learn_row(const Params& p, const runtime::LearnRow& row) {
    runtime::LearnResult result;
    for (std::size_t k = 0; k < row.targets.size(); ++k) {
      const bool post = row.post_spiked[row.targets[k]] != 0;
      if (!row.pre_spiked && !post) continue;
      double* s = row.synapse_state.data() + k * row.state_stride;
      const double change = detail::stdp_pairings(p, row, s, post);
      if (change == 0.0) continue;
      row.weights[k] = detail::clip(static_cast<double>(row.weights[k]) + change, p.w_min, p.w_max, result.clipped);
      ++result.changed;
    }
    return result;
  }
};

struct RewardStdpParams {
  StdpParams stdp{};
  double tau_eligibility = 200.0;  // ticks
  double learning_rate = 1.0;
  runtime::ModulatorId reward = 0;
};

void validate(const RewardStdpParams& p, std::string_view where);

struct RewardStdp {
  static constexpr const char* kName = "reward_stdp";
  static constexpr std::size_t kSynapseState = 6;
  using Params = RewardStdpParams;
  static void validate(const Params& p, std::string_view where) { kernels::validate(p, where); }
  static bool learn_every_row(const Params& p, std::span<const double> modulators, bool any_post_spiked) {
    return any_post_spiked || modulators[p.reward] != 0.0;
  }
  static runtime::WeightBounds weight_bounds(const Params& p) { return {p.stdp.w_min, p.stdp.w_max}; }
  static runtime::LearnResult learn_row(const Params& p, const runtime::LearnRow& row) {
    const double reward = row.modulators[p.reward];
    const double t = static_cast<double>(row.tick);
    runtime::LearnResult result;
    for (std::size_t k = 0; k < row.targets.size(); ++k) {
      const bool post = row.post_spiked[row.targets[k]] != 0;
      if (!row.pre_spiked && !post && reward == 0.0) continue;
      double* s = row.synapse_state.data() + k * row.state_stride;
      const double pairing = (row.pre_spiked || post) ? detail::stdp_pairings(p.stdp, row, s, post) : 0.0;
      s[4] = s[4] * std::exp(-(t - s[5]) / p.tau_eligibility) + pairing;
      s[5] = t;
      if (reward == 0.0 || s[4] == 0.0) continue;
      row.weights[k] = detail::clip(static_cast<double>(row.weights[k]) + p.learning_rate * reward * s[4],
                                    p.stdp.w_min, p.stdp.w_max, result.clipped);
      ++result.changed;
    }
    return result;
  }
};

}  // namespace ganglion::kernels
