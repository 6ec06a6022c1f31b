// ganglion/runtime/learning_rule.h — the static interface of a plasticity rule.
//
// A rule is a type R with
//   R::kName                 rule name
//   R::Params                parameters; R::validate(params, where) throws ConfigError naming the field
//   R::learn_row(params, row) updates the weights of one synaptic row (one presynaptic neuron's
//                            synapses into one core) and returns how many weights it changed, either
//                            as a number or as a LearnResult, which also says how many of those
//                            changes it clipped to the rule's bounds (counted as numerical warnings,
//                            runtime/numerical_warnings.h).
// The learn phase of tick t hands a rule every row of its projection that carried a spike emitted at
// t−1, together with which postsynaptic neurons spiked at t and the modulators (reward, dopamine)
// set by the io phase of tick t. That is the shape of the paper's eq. 3 and of three-factor rules;
// rules with traces keep them in their own state, keyed by synapse id. The call per row is direct:
// the only virtual call is one per projection, per core, per tick.
//
// Two optional members let trace-based rules (pair STDP, R-STDP) see post-triggered events too:
//   R::kSynapseState         doubles of per-synapse state the runtime keeps for the rule: zero at
//                            build, owned by the synapse's core, saved in checkpoints. learn_row sees
//                            the row's slice as row.synapse_state, row.state_stride doubles per synapse
//                            (the stride is the largest kSynapseState in the network, >= the rule's own).
//   R::learn_every_row(params, modulators, any_post_spiked) -> bool
//                            asked once per projection, per core, per learn step. When true, learn_row
//                            is called for every row of the projection on that core, not only the
//                            rows that carried a spike; row.pre_spiked says which did. Rows are then
//                            visited in row order, otherwise in delivery order.
// Rules without them see only the rows that carried a spike: pre_spiked is always true, synapse_state empty.
//   R::weight_bounds(params) -> WeightBounds
//                            the clip range [low, high] every weight of the projection stays in. The builder
//                            refuses initial weights outside it, set_weights() too, and a checkpoint whose
//                            weights leave it is refused (docs/reliability.md).
#pragma once

#include <concepts>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include "runtime/numerical_warnings.h"
#include "runtime/types.h"

namespace ganglion::runtime {

struct LearnRow {
  Tick tick = 0;                               // post spikes are those of this tick; pre spiked at tick−1
  std::uint64_t seed = 0;                      // network seed, for counter-based draws
  NeuronId pre = 0;                            // global id of the presynaptic neuron
  std::uint32_t first_synapse = 0;             // projection-local id of the row's first synapse
  std::span<const std::uint32_t> targets;      // core-local target index per synapse
  std::span<float> weights;                    // the row's weights, updated in place
  std::span<const std::uint8_t> post_spiked;   // per core-local neuron: 1 if it spiked at `tick`
  std::span<const NeuronId> local_to_global;   // per core-local neuron: global id
  std::span<const double> modulators;          // network modulators, by ModulatorId
  bool pre_spiked = true;                      // false only for rows visited because of learn_every_row
  std::span<double> synapse_state;             // targets.size() × state_stride doubles; empty without state
  std::uint32_t state_stride = 0;              // doubles per synapse in synapse_state
};

// The clip range of a rule's weights.
struct WeightBounds {
  float low = 0.0f;
  float high = 0.0f;
};

// What learn_row did to one row.
struct LearnResult {
  std::uint64_t changed = 0;  // weights changed
  std::uint64_t clipped = 0;  // of those, changes the rule clipped to its bounds
};

template <class T>
concept LearnRowResult = std::convertible_to<T, std::uint64_t> || std::same_as<T, LearnResult>;

template <class R>
concept LearningRule = requires(const typename R::Params& params, const LearnRow& row) {
  { R::kName } -> std::convertible_to<std::string_view>;
  R::validate(params, std::string_view{});
  { R::learn_row(params, row) } -> LearnRowResult;
};

template <class R>
concept RuleWithSynapseState = requires { { R::kSynapseState } -> std::convertible_to<std::size_t>; };

template <class R>
concept RuleWithWeightBounds = requires(const typename R::Params& params) {
  { R::weight_bounds(params) } -> std::same_as<WeightBounds>;
};

template <class R>
concept RuleLearningEveryRow = requires(const typename R::Params& params, std::span<const double> modulators) {
  { R::learn_every_row(params, modulators, true) } -> std::convertible_to<bool>;
};

class LearningRuleBase {
 public:
  virtual ~LearningRuleBase() = default;
  virtual std::string_view name() const = 0;
  // Applies the rule to rows [rows.begin, rows.end) prepared by the core; returns weights changed and
  // adds the clipped ones to `warnings`.
  virtual std::uint64_t learn_rows(std::span<LearnRow> rows, NumericalWarnings& warnings) const = 0;
  // R::kSynapseState, 0 when the rule keeps no per-synapse state.
  virtual std::size_t synapse_state_size() const { return 0; }
  // Whether the rule may ever ask for every row (R::learn_every_row exists), and whether it does now.
  virtual bool may_learn_every_row() const { return false; }
  virtual bool learn_every_row(std::span<const double>, bool) const { return false; }
  // R::weight_bounds(params), empty when the rule declares none.
  virtual std::optional<WeightBounds> weight_bounds() const { return std::nullopt; }
};

template <LearningRule R>
class LearningRuleHolder final : public LearningRuleBase {
 public:
  explicit LearningRuleHolder(typename R::Params params) : params_(std::move(params)) {}
  std::string_view name() const override { return R::kName; }
  std::uint64_t learn_rows(std::span<LearnRow> rows, NumericalWarnings& warnings) const override {
    std::uint64_t changed = 0;
    std::uint64_t clipped = 0;
    for (const LearnRow& row : rows) {
      if constexpr (std::same_as<decltype(R::learn_row(params_, row)), LearnResult>) {
        const LearnResult result = R::learn_row(params_, row);
        changed += result.changed;
        clipped += result.clipped;
      } else {
        changed += R::learn_row(params_, row);
      }
    }
    warnings.clipped_weights += clipped;
    return changed;
  }
  std::size_t synapse_state_size() const override {
    if constexpr (RuleWithSynapseState<R>) {
      return R::kSynapseState;
    } else {
      return 0;
    }
  }
  bool may_learn_every_row() const override { return RuleLearningEveryRow<R>; }
  bool learn_every_row(std::span<const double> modulators, bool any_post_spiked) const override {
    if constexpr (RuleLearningEveryRow<R>) {
      return R::learn_every_row(params_, modulators, any_post_spiked);
    } else {
      return false;
    }
  }
  std::optional<WeightBounds> weight_bounds() const override {
    if constexpr (RuleWithWeightBounds<R>) {
      return R::weight_bounds(params_);
    } else {
      return std::nullopt;
    }
  }
  const typename R::Params& params() const { return params_; }

 private:
  typename R::Params params_;
};

}  // namespace ganglion::runtime
