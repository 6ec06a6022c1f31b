// ganglion/runtime/neuron_model.h — the static interface of a neuron model, and the group that runs it.
//
// A model is a type M with
//   M::kName          model name (string literal), used in circuit files and error messages
//   M::kReceptors     number of input channels (e.g. 2 for separate excitatory/inhibitory currents);
//                     a model whose count depends on its parameters also gives M::receptors(params),
//                     which the group then reports instead (at least kReceptors, fixed once connected)
//   M::Params         parameters, one per group, validated once by M::validate(params, where), which
//                     throws ConfigError naming `where` and the field
//   M::State          structure-of-arrays state; State::resize(n, params, init) sizes and initialises it,
//                     State::for_each_field(f) calls f(name, std::vector<T>&) for every field (checkpoints,
//                     probes)
//   M::update(params, state, i, input, context) -> UpdateResult
//                     the update handler: integrates neuron i of the group with `input`, the kReceptors
//                     values accumulated for it this tick, and decides whether it spikes. It may report
//                     numerical trouble (runtime/numerical_warnings.h) in UpdateResult::non_finite and
//                     ::saturated; the group counts them per update range.
// Optionally, a model may also give a batch form of the update handler, so it can vectorise:
//   M::update_batch(params, state, begin, end, input, input_stride, context, spiked) -> BatchUpdateResult
//                     does exactly what M::update does for i = begin, ..., end−1 in that order (`input`
//                     points at neuron `begin`'s accumulator, `input_stride` floats per neuron), sets
//                     spiked[i − begin] to 1 or 0, and returns the numbers of active updates, of
//                     spikes and of the updates M::update would have reported as non-finite or
//                     saturated. Its results must be bit-identical to M::update's. The group calls it on
//                     chunks of at most kUpdateBatch neurons, and zeroes each chunk's input after the
//                     call (the slot's next use starts from zero), unless the model declares
//   M::kConsumesInput = true: then update_batch takes `float* input` and leaves every input value
//                     it was given zeroed itself, so the zeroing costs no second pass over the chunk.
// The synaptic handler is the runtime's: a delivered spike only adds its weight into the target's
// accumulator slot for its arrival tick (docs/runtime.md, "A tick"). A group's update loop is a template over M,
// so the per-neuron call is direct and inlinable; the only virtual call is one per group slice per tick.
#pragma once

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/energy_ledger.h"
#include "runtime/numerical_warnings.h"
#include "runtime/types.h"

namespace ganglion::runtime {

// What an update did. `active` is false for a neuron at rest with no input, which a model may skip
// lazily; the ledger prices active and inactive updates differently (Loihi's energy table).
struct UpdateResult {
  bool spiked = false;
  bool active = true;
  bool non_finite = false;  // the neuron's state is NaN or infinite after the update
  bool saturated = false;   // a fixed-point model clipped its input or state to its register range
};

struct UpdateContext {
  Tick tick = 0;
  std::uint64_t seed = 0;     // the network seed, for counter-based draws keyed by neuron id and tick
  NeuronId first_id = 0;      // global id of the group's neuron 0
};

// Initial-state options every model honours where it makes sense.
struct StateInit {
  std::uint64_t seed = 0;
  NeuronId first_id = 0;
};

// Visitor over typed state fields; checkpoint restore and probes use it.
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void field(std::string_view name, std::vector<float>& values) = 0;
  virtual void field(std::string_view name, std::vector<double>& values) = 0;
  virtual void field(std::string_view name, std::vector<std::int32_t>& values) = 0;
  virtual void field(std::string_view name, std::vector<std::uint8_t>& values) = 0;
};

// The same fields, read-only; checkpoint saving uses it.
class ConstFieldVisitor {
 public:
  virtual ~ConstFieldVisitor() = default;
  virtual void field(std::string_view name, const std::vector<float>& values) = 0;
  virtual void field(std::string_view name, const std::vector<double>& values) = 0;
  virtual void field(std::string_view name, const std::vector<std::int32_t>& values) = 0;
  virtual void field(std::string_view name, const std::vector<std::uint8_t>& values) = 0;
};

template <class M>
concept NeuronModel =
    requires(const typename M::Params& params, typename M::State& state, std::uint32_t i, const float* input,
             const UpdateContext& context, FieldVisitor& visitor, std::size_t n, const StateInit& init) {
      { M::kName } -> std::convertible_to<std::string_view>;
      { M::kReceptors } -> std::convertible_to<std::size_t>;
      M::validate(params, std::string_view{});
      state.resize(n, params, init);
      state.for_each_field(visitor);
      { M::update(params, state, i, input, context) } -> std::same_as<UpdateResult>;
    };

// Chunk size of batch updates: large enough that the per-call set-up is amortised (a Loihi-sized
// core is one chunk), small enough that a chunk's state and input stay in L1 from the update to the
// zeroing of the input.
inline constexpr std::uint32_t kUpdateBatch = 1024;

struct BatchUpdateResult {
  std::uint64_t active = 0;      // updates that count as active
  std::uint32_t spikes = 0;      // flags set to 1; when 0, the flags need not have been written
  std::uint32_t non_finite = 0;  // updates that left a non-finite state (UpdateResult::non_finite)
  std::uint32_t saturated = 0;   // updates that saturated (UpdateResult::saturated)
};

template <class M>
concept BatchNeuronModel =
    NeuronModel<M> && requires(const typename M::Params& params, typename M::State& state, std::uint32_t i,
                               float* input, std::size_t stride, const UpdateContext& context,
                               std::uint8_t* spiked) {
      { M::update_batch(params, state, i, i, input, stride, context, spiked) } -> std::same_as<BatchUpdateResult>;
    };

// Whether a batch model zeroes the input it consumed (M::kConsumesInput).
template <class M>
constexpr bool consumes_input() {
  if constexpr (requires { M::kConsumesInput; }) {
    return M::kConsumesInput;
  } else {
    return false;
  }
}

// A group as the scheduler sees it: a type-erased slice runner.
class GroupBase {
 public:
  GroupBase(std::string name, std::size_t size) : name_(std::move(name)), size_(size) {}
  virtual ~GroupBase() = default;
  GroupBase(const GroupBase&) = delete;
  GroupBase& operator=(const GroupBase&) = delete;

  const std::string& name() const { return name_; }
  std::size_t size() const { return size_; }
  NeuronId first_id() const { return first_id_; }
  virtual std::string_view model() const = 0;
  virtual std::size_t receptors() const = 0;

  // Updates neurons [begin, end) of this group. `input` points at neuron `begin`'s accumulator, with
  // `input_stride` floats per neuron (the core's receptor count); the update consumes it, leaving it
  // zeroed for the slot's next use. Local spike indices, offset by `local_offset`, are appended to
  // `spiked`; the ledger counts active and inactive updates, `warnings` what the model reported.
  virtual void update_range(std::uint32_t begin, std::uint32_t end, float* input, std::size_t input_stride,
                            Tick tick, std::uint64_t seed, std::uint32_t local_offset,
                            std::vector<std::uint32_t>& spiked, Counts& counts, NumericalWarnings& warnings) = 0;
  virtual void visit_state(FieldVisitor& visitor) = 0;
  // Read-only visit of the same fields, in the same order.
  void visit_state(ConstFieldVisitor& visitor) const;

 private:
  friend class NetworkBuilder;
  std::string name_;
  std::size_t size_;
  NeuronId first_id_ = 0;
};

namespace detail {
// Hands each field a model's for_each_field visits on to a ConstFieldVisitor, as const.
class ReadOnlyFields final : public FieldVisitor {
 public:
  explicit ReadOnlyFields(ConstFieldVisitor& visitor) : visitor_(visitor) {}
  void field(std::string_view name, std::vector<float>& values) override { visitor_.field(name, std::as_const(values)); }
  void field(std::string_view name, std::vector<double>& values) override { visitor_.field(name, std::as_const(values)); }
  void field(std::string_view name, std::vector<std::int32_t>& values) override {
    visitor_.field(name, std::as_const(values));
  }
  void field(std::string_view name, std::vector<std::uint8_t>& values) override {
    visitor_.field(name, std::as_const(values));
  }

 private:
  ConstFieldVisitor& visitor_;
};
}  // namespace detail

// A model declares for_each_field once, over its mutable fields (the NeuronModel contract), so the
// read-only visit goes through it: sound, because no group is ever created const and ReadOnlyFields
// passes every field on as const.
inline void GroupBase::visit_state(ConstFieldVisitor& visitor) const {
  detail::ReadOnlyFields fields(visitor);
  const_cast<GroupBase&>(*this).visit_state(fields);
}

template <NeuronModel M>
class NeuronGroup final : public GroupBase {
 public:
  NeuronGroup(std::string name, std::size_t size, typename M::Params params)
      : GroupBase(std::move(name), size), params_(std::move(params)) {}

  std::string_view model() const override { return M::kName; }
  std::size_t receptors() const override {
    if constexpr (requires { M::receptors(params_); }) {
      return M::receptors(params_);
    } else {
      return M::kReceptors;
    }
  }
  const typename M::Params& params() const { return params_; }
  // For wiring that adds receptors while connecting (before NetworkBuilder::build); the caller
  // validates the result again with M::validate.
  typename M::Params& params_for_wiring() { return params_; }
  typename M::State& state() { return state_; }
  const typename M::State& state() const { return state_; }

  void initialise(std::uint64_t seed) { state_.resize(size(), params_, StateInit{seed, first_id()}); }

  void update_range(std::uint32_t begin, std::uint32_t end, float* input, std::size_t input_stride, Tick tick,
                    std::uint64_t seed, std::uint32_t local_offset, std::vector<std::uint32_t>& spiked,
                    Counts& counts, NumericalWarnings& warnings) override {
    const UpdateContext context{tick, seed, first_id()};
    std::uint64_t active = 0;
    std::uint64_t non_finite = 0;
    std::uint64_t saturated = 0;
    if constexpr (BatchNeuronModel<M>) {
      // The batch writes flags [0, n) when it reports spikes; the eight after n are zeroed before the
      // scan reads them. Nothing else is read, so the array needs no initialising.
      std::uint8_t flags[kUpdateBatch + 8];
      for (std::uint32_t first = begin; first < end; first += kUpdateBatch) {
        const std::uint32_t n = std::min(end - first, kUpdateBatch);
        float* const chunk = input + (first - begin) * input_stride;
        const BatchUpdateResult result =
            M::update_batch(params_, state_, first, first + n, chunk, input_stride, context, flags);
        if constexpr (!consumes_input<M>()) clear_input(chunk, n * input_stride);
        active += result.active;
        non_finite += result.non_finite;
        saturated += result.saturated;
        if (result.spikes == 0) continue;
        // Spikes are sparse: read the flags eight at a time, find the set ones by bit scan, and stop
        // once all of them are found.
        std::memset(flags + n, 0, 8);
        const std::uint32_t local = local_offset + (first - begin);
        std::uint32_t left = result.spikes;
        for (std::uint32_t k = 0; left > 0 && k < n; k += 8) {
          std::uint64_t eight = 0;
          std::memcpy(&eight, flags + k, sizeof eight);
          while (eight != 0 && left > 0) {
            const auto byte = static_cast<std::uint32_t>(std::countr_zero(eight)) / 8;
            spiked.push_back(local + k + byte);
            eight &= ~(std::uint64_t{0xff} << (8 * byte));
            --left;
          }
        }
      }
    } else {
      float* const range = input;
      for (std::uint32_t i = begin; i < end; ++i, input += input_stride) {
        const UpdateResult result = M::update(params_, state_, i, input, context);
        active += result.active ? 1 : 0;
        non_finite += result.non_finite ? 1 : 0;
        saturated += result.saturated ? 1 : 0;
        if (result.spiked) spiked.push_back(local_offset + (i - begin));
      }
      clear_input(range, (end - begin) * input_stride);
    }
    counts.neuron_updates_active += active;
    counts.neuron_updates_inactive += (end - begin) - active;
    warnings.non_finite_state += non_finite;
    warnings.saturated_updates += saturated;
  }

  using GroupBase::visit_state;
  void visit_state(FieldVisitor& visitor) override { state_.for_each_field(visitor); }

 private:
  // Zeroes input the update has consumed, right after the update read it: a batch chunk is still in
  // L1 then, where a second pass over the whole slot would not be.
  static void clear_input(float* input, std::size_t n) { std::memset(input, 0, sizeof(float) * n); }

  typename M::Params params_;
  typename M::State state_;
};

}  // namespace ganglion::runtime
