// ganglion/runtime/energy_ledger.h — operation counts that energy profiles price.
//
// Each core keeps one Counts and adds to it only from its own worker thread; totals are the sum
// over cores, so they do not depend on the thread count. Where NeuroBench has a name for a count,
// it is NeuroBench's ("synaptic operations"), so results line up with that benchmark.
//
//   spikes                   spikes emitted by neurons (including input generators)
//   synaptic_operations      one per delivered spike per target synapse
//   neuron_updates_active    compartment updates that had input or non-rest state
//   neuron_updates_inactive  compartment updates of neurons at rest with no input
//   learning_updates         synaptic weight updates made by a learning rule
//   routed_messages          spike messages sent from one core to another
//   hops_east_west           mesh hops along x of those messages (Loihi: 3.0 pJ each)
//   hops_north_south         mesh hops along y of those messages (Loihi: 4.0 pJ each)
//   ticks                    barriers, one per tick
//
// GANGLION_ENERGY_COUNTS is the one list of the counts, in canonical order: the Counts fields, their
// arithmetic, CountKind (runtime/energy_profile.h), the names in profiles and reports, and the
// checkpoint's ledger section are all expanded from it. X(field, Kind) is called once per count.
// Adding a count here changes the checkpoint layout, so it needs a new kCheckpointVersion.
#pragma once

#include <cstdint>

#define GANGLION_ENERGY_COUNTS(X)                     \
  X(spikes, kSpikes)                                  \
  X(synaptic_operations, kSynapticOperations)         \
  X(neuron_updates_active, kNeuronUpdatesActive)      \
  X(neuron_updates_inactive, kNeuronUpdatesInactive)  \
  X(learning_updates, kLearningUpdates)               \
  X(routed_messages, kRoutedMessages)                 \
  X(hops_east_west, kHopsEastWest)                    \
  X(hops_north_south, kHopsNorthSouth)                \
  X(ticks, kTicks)

namespace ganglion::runtime {

struct Counts {
#define GANGLION_COUNT_FIELD(field, kind) std::uint64_t field = 0;
  GANGLION_ENERGY_COUNTS(GANGLION_COUNT_FIELD)
#undef GANGLION_COUNT_FIELD

  std::uint64_t hops() const { return hops_east_west + hops_north_south; }

  Counts& operator+=(const Counts& o) {
#define GANGLION_COUNT_ADD(field, kind) field += o.field;
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_ADD)
#undef GANGLION_COUNT_ADD
    return *this;
  }
  friend Counts operator+(Counts a, const Counts& b) { return a += b; }
  friend Counts operator-(Counts a, const Counts& b) {
#define GANGLION_COUNT_SUBTRACT(field, kind) a.field -= b.field;
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_SUBTRACT)
#undef GANGLION_COUNT_SUBTRACT
    return a;
  }
  friend bool operator==(const Counts&, const Counts&) = default;
};

}  // namespace ganglion::runtime
