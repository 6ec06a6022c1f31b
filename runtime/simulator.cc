#include "runtime/simulator.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/check.h"
#include "runtime/checkpoint_format.h"
#include "runtime/random.h"

namespace ganglion::runtime {

void IoPhase::set_modulator(ModulatorId id, double value) { simulator_.set_modulator(id, value); }
void IoPhase::inject(NeuronId neuron, float value, std::uint32_t receptor) {
  simulator_.inject(neuron, value, receptor);
}

namespace {

// A chain of dependent multiply-adds that the compiler cannot fold or vectorise: the same work on any thread.
std::uint64_t busy_loop(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (std::uint32_t i = 0; i < (1u << 22); ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
  return x;
}

double seconds_of(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

unsigned measure_parallel_capacity() {
  const unsigned k = std::min(8u, std::max(1u, std::thread::hardware_concurrency()));
  if (k == 1) return 1;
  std::atomic<std::uint64_t> sink{0};
  // The best of three of each: a shared machine's speed moves, and the best run is the one it was not busy.
  double one = std::numeric_limits<double>::infinity();
  double together = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 3; ++round) {
    one = std::min(one, seconds_of([&] { sink += busy_loop(1); }));
    together = std::min(together, seconds_of([&] {
      std::vector<std::thread> threads;
      for (unsigned t = 0; t < k; ++t) threads.emplace_back([&sink, t] { sink += busy_loop(t + 2); });
      for (auto& thread : threads) thread.join();
    }));
  }
  if (!(together > 0.0)) return k;
  const double capacity = std::round(static_cast<double>(k) * one / together);
  return static_cast<unsigned>(std::clamp(capacity, 1.0, static_cast<double>(k)));
}

}  // namespace

unsigned parallel_capacity() {
  static const unsigned capacity = measure_parallel_capacity();
  return capacity;
}

unsigned auto_thread_count(const Network& network, unsigned capacity) {
  const std::size_t by_size = network.neuron_count() / kAutoNeuronsPerThread;
  const std::size_t most = std::min<std::size_t>({std::max(1u, capacity), network.cores().size(), by_size});
  return static_cast<unsigned>(std::max<std::size_t>(1, most));
}

unsigned auto_thread_count(const Network& network) {
  if (network.neuron_count() / kAutoNeuronsPerThread < 2 || network.cores().size() < 2) return 1;
  return auto_thread_count(network, parallel_capacity());
}

Simulator::Simulator(Network& network, SimulatorOptions options)
    : network_(network),
      cores_(network.cores().size()),
      slots_(network.config().max_delay + 1),
      core_state_(cores_),
      outboxes_(2 * cores_ * cores_),
      modulators_(network.modulator_count(), 0.0),
      ingress_(options.ingress_reserve),
      barrier_(static_cast<std::ptrdiff_t>(std::max(1u, options.threads)), Completion{this}),
      finish_barrier_(static_cast<std::ptrdiff_t>(std::max(1u, options.threads))) {
  if (options.threads < 1) throw ConfigError("simulator", "threads", "must be at least 1");
  GANGLION_CHECK(network.built(), "a Simulator needs a Network made by NetworkBuilder::build()");
  end_core_ = static_cast<CoreId>(cores_);
  if (options.ranks != nullptr && options.ranks->ranks() > 1) {
    ranks_ = options.ranks;
    const auto ranks = static_cast<std::size_t>(ranks_->ranks());
    for (std::size_t r = 0; r <= ranks; ++r) rank_first_core_.push_back(static_cast<CoreId>(cores_ * r / ranks));
    first_core_ = rank_first_core_[static_cast<std::size_t>(ranks_->rank())];
    end_core_ = rank_first_core_[static_cast<std::size_t>(ranks_->rank()) + 1];
  }
  for (const auto& p : network_.projections()) {
    plastic_.push_back(p.rule != nullptr);
    every_row_.push_back(p.rule != nullptr && p.rule->may_learn_every_row());
    if (p.rule) state_stride_ = std::max(state_stride_, static_cast<std::uint32_t>(p.rule->synapse_state_size()));
  }
  const bool any_every_row = std::find(every_row_.begin(), every_row_.end(), true) != every_row_.end();
  for (CoreId c = 0; c < cores_; ++c) {
    const Core& core = network_.cores()[c];
    CoreState& state = core_state_[c];
    state.segment_activity.assign(core.segments.size(), GroupActivity{});
    // Outboxes that this rank fills or reads: from its cores, or to them (filled by the exchange).
    for (CoreId to = 0; to < cores_; ++to) {
      if (!local(c) && !local(to)) continue;
      outbox(0, c, to).reserve(core.routes_to_core[to]);
      outbox(1, c, to).reserve(core.routes_to_core[to]);
    }
    // Another rank's core keeps only its ledger and activity here, gathered at the end of each run.
    if (!local(c)) continue;
    state.accumulators.assign(slots_ * core.local_count * core.receptors, 0.0f);
    state.spiked.reserve(core.local_count);
    state.spiked_flag.assign(core.local_count, 0);
    std::size_t plastic_rows = 0;
    for (const Core::ProjectionRows& rows : core.projection_rows) {
      if (plastic_[rows.projection]) plastic_rows += rows.end_row - rows.first_row;
    }
    state.arrived_rows.reserve(plastic_rows);
    state.learn_rows.reserve(plastic_rows);
    // Delays are structure (fixed once the network is built, and part of the checkpoint's structure
    // hash); if all of a core's are equal, deliver() uses one slot per tick for it.
    if (!core.delay.empty() &&
        std::all_of(core.delay.begin(), core.delay.end(), [&](std::uint8_t d) { return d == core.delay.front(); })) {
      state.uniform_delay = core.delay.front();
    }
    state.synapse_state.assign(core.synapses() * state_stride_, 0.0);
    if (any_every_row) {
      state.row_arrived.assign(core.rows(), 0);
      state.learns_every_row = std::any_of(core.projection_rows.begin(), core.projection_rows.end(),
                                           [&](const Core::ProjectionRows& rows) { return every_row_[rows.projection]; });
      state.learn_rows.reserve(core.rows());
    }
  }
  deliver_from_spikes_ = options.threads == 1 && ranks_ == nullptr;
  spikes_.reserve(network_.neuron_count());
  if (ranks_ != nullptr) plan_exchange();
  for (unsigned t = 1; t < options.threads; ++t) workers_.emplace_back([this, t] { worker_loop(t); });
}

Simulator::~Simulator() {
  quit_ = true;
  start_.release(static_cast<std::ptrdiff_t>(workers_.size()));
  for (auto& w : workers_) w.join();
}

void Simulator::set_modulator(ModulatorId id, double value) {
  if (id >= modulators_.size()) {
    throw ConfigError("simulator", "modulator", "no modulator with id " + std::to_string(id));
  }
  modulators_[id] = value;
}

void Simulator::inject(NeuronId neuron, float value, std::uint32_t receptor) {
  if (neuron >= network_.neuron_count()) {
    throw ConfigError("simulator", "neuron", "no neuron with id " + std::to_string(neuron));
  }
  const CoreId c = network_.core_of(neuron);
  const Core& core = network_.cores()[c];
  if (receptor >= core.receptors) {
    throw ConfigError("simulator", "receptor", "receptor " + std::to_string(receptor) + " out of range");
  }
  if (!local(c)) return;  // another rank's core: its owner runs the same hooks and injects it
  const std::size_t slot = static_cast<std::size_t>(tick_ % static_cast<Tick>(slots_));
  const std::uint32_t local = neuron - core.first_global;
  core_state_[c].accumulators[(slot * core.local_count + local) * core.receptors + receptor] += value;
}

NumericalWarnings Simulator::numerical_warnings() const {
  NumericalWarnings total;
  for (const auto& s : core_state_) total += s.warnings;
  return total;
}

Counts Simulator::counts() const {
  Counts total;
  for (const auto& s : core_state_) total += s.counts;
  total.ticks = barriers_;
  return total;
}

void Simulator::add_output_hook(IoHook hook) {
  GANGLION_CHECK(!running_, "hooks are added between runs, not from a hook");
  output_hooks_.push_back(std::move(hook));
}

void Simulator::add_input_hook(IoHook hook) {
  GANGLION_CHECK(!running_, "hooks are added between runs, not from a hook");
  input_hooks_.push_back(std::move(hook));
}

SpikeMonitor& Simulator::add_spike_monitor(GroupId group, Tick begin, Tick end) {
  GANGLION_CHECK(!running_, "monitors are added between runs, not from a hook");
  spike_monitors_.push_back(std::make_unique<SpikeMonitor>(network_.group(group), begin, end));
  return *spike_monitors_.back();
}

StateProbe& Simulator::add_state_probe(GroupId group, std::string field, std::vector<std::uint32_t> neurons) {
  GANGLION_CHECK(!running_, "probes are added between runs, not from a hook");
  state_probes_.push_back(std::make_unique<StateProbe>(network_.group(group), std::move(field), std::move(neurons)));
  if (ranks_ != nullptr) {
    const StateProbe& probe = *state_probes_.back();
    const NeuronId first = network_.group(group).first_id();
    std::vector<std::uint8_t> owned;
    for (std::uint32_t n : probe.neurons()) owned.push_back(local(network_.core_of(first + n)) ? 1 : 0);
    probe_shares_.push_back({std::move(owned), std::vector<std::uint64_t>(probe.neurons().size(), 0)});
  }
  return *state_probes_.back();
}

GroupActivity Simulator::group_activity(GroupId group) const {
  const GroupBase* target = &network_.group(group);
  GroupActivity total;
  for (CoreId c = 0; c < cores_; ++c) {
    const auto& segments = network_.cores()[c].segments;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      if (segments[s].group != target) continue;
      const GroupActivity& part = core_state_[c].segment_activity[s];
      total.spikes += part.spikes;
      total.updates_active += part.updates_active;
      total.updates_inactive += part.updates_inactive;
    }
  }
  return total;
}

WeightMonitor& Simulator::add_weight_monitor(ProjectionId projection, Tick every) {
  GANGLION_CHECK(!running_, "weight monitors are added between runs, not from a hook");
  weight_monitors_.push_back(std::make_unique<WeightMonitor>(network_, projection, every));
  return *weight_monitors_.back();
}

// ---- phases ---------------------------------------------------------------------------------------

void Simulator::learn(CoreId c) {
  Core& core = network_.mutable_cores()[c];
  CoreState& state = core_state_[c];
  if (state.arrived_rows.empty() && !state.learns_every_row) return;
  const Tick learned_tick = tick_ - 1;
  const auto& projections = network_.projections();
  const bool any_post_spiked = !state.spiked.empty();  // spikes of the learned tick; update(t+1) has not run
  auto make_row = [&](const Core::ProjectionRows& rows, std::uint32_t r, bool pre_spiked) {
    const Core::LearnedRow& learned = core.learned_row(rows, r);
    const std::uint32_t begin = learned.begin;
    const std::uint32_t n = learned.end - begin;
    LearnRow row{learned_tick, network_.config().seed, learned.pre, learned.first_synapse,
                 std::span<const std::uint32_t>(core.target.data() + begin, n),
                 std::span<float>(core.weight.data() + begin, n), state.spiked_flag, core.local_to_global,
                 modulators_, pre_spiked, {}, 0};
    if (state_stride_ > 0) {
      row.synapse_state = std::span<double>(state.synapse_state.data() + std::size_t{begin} * state_stride_,
                                            std::size_t{n} * state_stride_);
      row.state_stride = state_stride_;
    }
    return row;
  };
  for (std::uint32_t r : state.arrived_rows) {
    if (!state.row_arrived.empty()) state.row_arrived[r] = 1;
  }
  // arrived_rows are in delivery order; learn per projection in projection order.
  for (ProjectionId p = 0; p < projections.size(); ++p) {
    if (!plastic_[p]) continue;
    const Core::ProjectionRows* rows = core.rows_of(p);
    if (rows == nullptr) continue;
    state.learn_rows.clear();
    if (every_row_[p] && projections[p].rule->learn_every_row(modulators_, any_post_spiked)) {
      for (std::uint32_t r = rows->first_row; r < rows->end_row; ++r) {
        state.learn_rows.push_back(make_row(*rows, r, state.row_arrived[r] != 0));
      }
    } else {
      for (std::uint32_t r : state.arrived_rows) {
        if (r >= rows->first_row && r < rows->end_row) state.learn_rows.push_back(make_row(*rows, r, true));
      }
    }
    if (!state.learn_rows.empty()) {
      state.counts.learning_updates += projections[p].rule->learn_rows(state.learn_rows, state.warnings);
    }
  }
  for (std::uint32_t r : state.arrived_rows) {
    if (!state.row_arrived.empty()) state.row_arrived[r] = 0;
  }
}

// Slot of the emitting tick t−1; a delay d in [1, max_delay] lands in base + d, wrapped once, which
// is (t−1+d) mod slots without a division per synapse.
std::size_t Simulator::emitted_slot() const {
  const Tick slot = (tick_ - 1) % static_cast<Tick>(slots_);
  return static_cast<std::size_t>(slot < 0 ? slot + static_cast<Tick>(slots_) : slot);
}

// Adds row m's weights into the accumulators of the slots its delays reach from the emitting tick's
// slot `base`.
inline void Simulator::add_row(const Core& core, CoreState& state, const RowMessage& m, std::size_t base) {
  const std::size_t stride = core.local_count * core.receptors;
  const std::size_t receptors = core.receptors;
  const std::size_t slots = slots_;
  float* const acc_receptor = state.accumulators.data() + m.receptor;
  const std::uint32_t* const targets = core.target.data();
  const float* const weights = core.weight.data();
  if (state.uniform_delay != 0) {
    // Every synapse of this core has the same delay: one slot for the whole row, no delay loads.
    std::size_t slot = base + state.uniform_delay;
    if (slot >= slots) slot -= slots;
    float* const acc_slot = acc_receptor + slot * stride;
    for (std::uint32_t k = m.begin; k < m.end; ++k) {
      GANGLION_DCHECK(targets[k] < core.local_count, "a synapse targets a neuron outside its core");
      acc_slot[targets[k] * receptors] += weights[k];
    }
  } else {
    const std::uint8_t* const delays = core.delay.data();
    for (std::uint32_t k = m.begin; k < m.end; ++k) {
      GANGLION_DCHECK(targets[k] < core.local_count, "a synapse targets a neuron outside its core");
      GANGLION_DCHECK(delays[k] >= 1 && delays[k] < slots, "a synapse delay is outside [1, max_delay]");
      std::size_t slot = base + delays[k];
      if (slot >= slots) slot -= slots;
      acc_receptor[slot * stride + targets[k] * receptors] += weights[k];
    }
  }
}

void Simulator::deliver(CoreId c) {
  const Core& core = network_.cores()[c];
  CoreState& state = core_state_[c];
  state.arrived_rows.clear();
  const unsigned parity = static_cast<unsigned>((tick_ - 1) & 1);
  const std::size_t stride = core.local_count * core.receptors;
  const std::size_t receptors = core.receptors;
  const std::size_t slots = slots_;
  const std::size_t base = emitted_slot();
  const std::uint32_t* const targets = core.target.data();
  const float* const weights = core.weight.data();
  const std::uint8_t* const delays = core.delay.data();
  GANGLION_CHECK(state.accumulators.size() == slots * stride, "accumulator ring does not match the core");
  std::uint64_t synaptic_operations = 0;
  // The few rows of a tick are scattered over the core's synapse arrays, and each outbox holds only a
  // couple: first prefetch every arriving row's synapses (routing already prefetched their first
  // lines), so their misses overlap, then add. Each message carries its row's range and receptor, so
  // no row table is read here. Prefetches change no value.
  for (CoreId from = 0; from < cores_; ++from) {
    for (const RowMessage& m : outbox(parity, from, c)) {
      if (m.end == m.begin) continue;
      __builtin_prefetch(targets + m.end - 1);
      __builtin_prefetch(weights + m.end - 1);
      if (state.uniform_delay == 0) __builtin_prefetch(delays + m.begin);
    }
  }
  for (CoreId from = 0; from < cores_; ++from) {
    auto& box = outbox(parity, from, c);
    for (const RowMessage& m : box) {
      GANGLION_DCHECK(m.core == c, "a message was delivered to a core it was not routed to");
      GANGLION_DCHECK(m.begin <= m.end && m.end <= core.synapses(), "a message's row is outside the core's synapses");
      GANGLION_DCHECK(m.receptor < receptors, "a message's receptor is outside the core's receptors");
      add_row(core, state, m, base);
      synaptic_operations += m.end - m.begin;
      if (m.plastic != 0) state.arrived_rows.push_back(m.row);
    }
    box.clear();
  }
  state.counts.synaptic_operations += synaptic_operations;
}

void Simulator::update(CoreId c) {
  const Core& core = network_.cores()[c];
  CoreState& state = core_state_[c];
  const std::size_t slot = static_cast<std::size_t>(tick_ % static_cast<Tick>(slots_));
  float* const acc = state.accumulators.data() + slot * core.local_count * core.receptors;
  // spiked_flag is 1 exactly at the previous tick's spikes (also after a checkpoint restore, which
  // reloads both): clear those few instead of the whole array.
  for (std::uint32_t local : state.spiked) state.spiked_flag[local] = 0;
  state.spiked.clear();
  for (std::size_t s = 0; s < core.segments.size(); ++s) {
    const Core::Segment& segment = core.segments[s];
    const std::size_t spiked = state.spiked.size();
    const std::uint64_t active = state.counts.neuron_updates_active;
    const std::uint64_t inactive = state.counts.neuron_updates_inactive;
    segment.group->update_range(segment.begin, segment.end, acc + segment.local_offset * core.receptors,
                                core.receptors, tick_, network_.config().seed, segment.local_offset, state.spiked,
                                state.counts, state.warnings);
    GroupActivity& activity = state.segment_activity[s];
    activity.spikes += state.spiked.size() - spiked;
    activity.updates_active += state.counts.neuron_updates_active - active;
    activity.updates_inactive += state.counts.neuron_updates_inactive - inactive;
  }
  GANGLION_CHECK(state.spiked.size() <= core.local_count, "a core reported more spikes than it has neurons");
  state.counts.spikes += state.spiked.size();
  // The spiking neurons' routing entries are cold (a neuron spikes every few thousand ticks): start
  // fetching them now, and route() once the thread has updated all its cores.
  for (std::uint32_t local : state.spiked) {
    state.spiked_flag[local] = 1;
    __builtin_prefetch(core.fan_out.data() + local);
  }
}

void Simulator::prefetch_routes(CoreId c) const {
  const Core& core = network_.cores()[c];
  for (std::uint32_t local : core_state_[c].spiked) {
    const std::uint32_t begin = core.fan_out[local].begin;
    const std::uint32_t end = core.fan_out[local + 1].begin;
    if (end == begin) continue;
    __builtin_prefetch(core.routes.data() + begin);
    __builtin_prefetch(core.routes.data() + end - 1);
  }
}

void Simulator::route(CoreId c, unsigned parity, bool into_outboxes) {
  const Core& core = network_.cores()[c];
  CoreState& state = core_state_[c];
  for (std::uint32_t local : state.spiked) {
    const Core::FanOut& fan = core.fan_out[local];
    state.counts.routed_messages += fan.routed_messages;
    state.counts.hops_east_west += fan.hops_east_west;
    state.counts.hops_north_south += fan.hops_north_south;
    const std::uint32_t end = core.fan_out[local + 1].begin;
    GANGLION_DCHECK(local < core.local_count && fan.begin <= end && end <= core.routes.size(),
                    "a spiking neuron's routes are outside the core's route table");
    for (std::uint32_t k = fan.begin; k < end; ++k) {
      const RowMessage& route = core.routes[k];
      if (into_outboxes) {
        std::vector<RowMessage>& box = outbox(parity, c, route.core);
        // Outboxes are reserved to the routes between each pair of cores, so this never allocates.
        GANGLION_DCHECK(box.size() < box.capacity(), "an outbox holds more messages than routes lead to its core");
        box.push_back(route);
      }
      // deliver() at t+1 reads this row: start fetching its first synapses now, so they arrive while
      // the other cores update (prefetches change no value).
      const Core& dest = network_.cores()[route.core];
      __builtin_prefetch(dest.target.data() + route.begin);
      __builtin_prefetch(dest.weight.data() + route.begin);
    }
  }
}

void Simulator::fill_outboxes(CoreId c, unsigned parity) {
  const Core& core = network_.cores()[c];
  for (std::uint32_t local : core_state_[c].spiked) {
    const std::uint32_t end = core.fan_out[local + 1].begin;
    for (std::uint32_t k = core.fan_out[local].begin; k < end; ++k) {
      const RowMessage& route = core.routes[k];
      std::vector<RowMessage>& box = outbox(parity, c, route.core);
      GANGLION_DCHECK(box.size() < box.capacity(), "an outbox holds more messages than routes lead to its core");
      box.push_back(route);
    }
  }
}

void Simulator::section(unsigned thread) {
  const unsigned threads = this->threads();
  const CoreId first = first_core_ + thread;
  if (learn_pending_) {
    for (CoreId c = first; c < end_core_; c += threads) learn(c);
  }
  if (in_outboxes_) {
    for (CoreId c = first; c < end_core_; c += threads) deliver(c);
  } else {
    deliver_spikes();
  }
  for (CoreId c = first; c < end_core_; c += threads) update(c);
  // Routing comes after all of this thread's updates, in two passes, so the cache misses on the
  // spiking neurons' routes overlap instead of following one another. A core's outboxes get the same
  // messages in the same order as if it routed right after its update. One thread with every core
  // needs no outboxes: routing then only counts and prefetches, and the next deliver walks the spikes.
  const unsigned parity = static_cast<unsigned>(tick_ & 1);
  for (CoreId c = first; c < end_core_; c += threads) prefetch_routes(c);
  for (CoreId c = first; c < end_core_; c += threads) route(c, parity, !deliver_from_spikes_);
  // Only a run on one thread delivers from the spikes, so only that thread ever writes the flag; with more
  // threads it stays true from run() on, and the workers only read it.
  if (deliver_from_spikes_) in_outboxes_ = false;
}

void Simulator::deliver_spikes() {
  const std::size_t base = emitted_slot();
  const auto& cores = network_.cores();
  for (CoreId c = 0; c < cores_; ++c) core_state_[c].arrived_rows.clear();
  // The rows of a tick, prefetched all before any is added, as deliver() does.
  for (CoreId from = 0; from < cores_; ++from) {
    const Core& source = cores[from];
    for (std::uint32_t local : core_state_[from].spiked) {
      const std::uint32_t end = source.fan_out[local + 1].begin;
      for (std::uint32_t k = source.fan_out[local].begin; k < end; ++k) {
        const RowMessage& m = source.routes[k];
        if (m.end == m.begin) continue;
        const Core& dest = cores[m.core];
        __builtin_prefetch(dest.target.data() + m.end - 1);
        __builtin_prefetch(dest.weight.data() + m.end - 1);
        if (core_state_[m.core].uniform_delay == 0) __builtin_prefetch(dest.delay.data() + m.begin);
      }
    }
  }
  // Source core, then spike, then route: each destination core gets its rows in the order its outboxes
  // would give them (source core, then routing order), so every accumulator adds the same weights in the
  // same order as deliver().
  for (CoreId from = 0; from < cores_; ++from) {
    const Core& source = cores[from];
    for (std::uint32_t local : core_state_[from].spiked) {
      const std::uint32_t end = source.fan_out[local + 1].begin;
      for (std::uint32_t k = source.fan_out[local].begin; k < end; ++k) {
        const RowMessage& m = source.routes[k];
        const Core& dest = cores[m.core];
        CoreState& state = core_state_[m.core];
        GANGLION_DCHECK(m.begin <= m.end && m.end <= dest.synapses(), "a message's row is outside the core's synapses");
        GANGLION_DCHECK(m.receptor < dest.receptors, "a message's receptor is outside the core's receptors");
        add_row(dest, state, m, base);
        state.counts.synaptic_operations += m.end - m.begin;
        if (m.plastic != 0) state.arrived_rows.push_back(m.row);
      }
    }
  }
}

// ---- ranks ----------------------------------------------------------------------------------------

namespace {

void put_bytes(std::byte*& at, const void* data, std::size_t size) {
  if (size > 0) std::memcpy(at, data, size);
  at += size;
}
void put_u32(std::byte*& at, std::uint32_t value) { put_bytes(at, &value, sizeof value); }
std::uint32_t take_u32(const std::byte*& at) {
  std::uint32_t value = 0;
  std::memcpy(&value, at, sizeof value);
  at += sizeof value;
  return value;
}

// Per core: the ledger's counts and the three numerical warnings; then three counts per segment.
#define GANGLION_COUNT_ONE(field, kind) +1
constexpr std::size_t kCountsPerCore = 0 GANGLION_ENERGY_COUNTS(GANGLION_COUNT_ONE) + 3;
#undef GANGLION_COUNT_ONE

}  // namespace

void Simulator::plan_exchange() {
  const auto ranks = static_cast<std::size_t>(ranks_->ranks());
  const auto me = static_cast<std::size_t>(ranks_->rank());
  // Room for the largest block each way: every neuron of the sender's cores spiking, and every route
  // between the two blocks carrying a message.
  const auto block_bound = [&](std::size_t from_rank, std::size_t to_rank) {
    std::uint64_t bytes = 2 * sizeof(std::uint32_t);
    for (CoreId c = rank_first_core_[from_rank]; c < rank_first_core_[from_rank + 1]; ++c) {
      const Core& core = network_.cores()[c];
      bytes += sizeof(std::uint32_t) * std::uint64_t{core.local_count};
      for (CoreId to = rank_first_core_[to_rank]; to < rank_first_core_[to_rank + 1]; ++to) {
        bytes += sizeof(std::uint32_t) + sizeof(RowMessage) * std::uint64_t{core.routes_to_core[to]};
      }
    }
    return bytes;
  };
  send_counts_.assign(ranks, 0);
  send_offsets_.assign(ranks, 0);
  receive_counts_.assign(ranks, 0);
  receive_offsets_.assign(ranks, 0);
  std::uint64_t send_total = 0;
  std::uint64_t receive_total = 0;
  constexpr std::uint64_t kMost = std::numeric_limits<int>::max();
  for (std::size_t q = 0; q < ranks; ++q) {
    if (q == me) continue;
    send_offsets_[q] = static_cast<int>(std::min(send_total, kMost));
    receive_offsets_[q] = static_cast<int>(std::min(receive_total, kMost));
    send_total += block_bound(me, q);
    receive_total += block_bound(q, me);
  }
  if (send_total > kMost || receive_total > kMost) {
    throw ConfigError("simulator", "ranks",
                      "rank " + std::to_string(me) + "'s exchange would need " +
                          std::to_string(std::max(send_total, receive_total)) +
                          " bytes a tick at most, more than one MPI call moves (2 GiB): use more ranks");
  }
  send_buffer_.resize(send_total);
  receive_buffer_.resize(receive_total);
  std::size_t gathered = 0;
  for (const CoreState& state : core_state_) gathered += kCountsPerCore + 3 * state.segment_activity.size();
  gathered_.reserve(gathered);
}

void Simulator::exchange_with_ranks() {
  const auto ranks = static_cast<std::size_t>(ranks_->ranks());
  const auto me = static_cast<std::size_t>(ranks_->rank());
  const unsigned parity = static_cast<unsigned>(tick_ & 1);
  std::uint32_t local_spikes = 0;
  for (CoreId c = first_core_; c < end_core_; ++c) local_spikes += static_cast<std::uint32_t>(core_state_[c].spiked.size());
  for (std::size_t q = 0; q < ranks; ++q) {
    if (q == me) continue;
    std::byte* const begin = send_buffer_.data() + send_offsets_[q];
    std::byte* at = begin;
    put_u32(at, stop_requested_ ? 1 : 0);
    put_u32(at, local_spikes);
    for (CoreId c = first_core_; c < end_core_; ++c) {
      const NeuronId first_global = network_.cores()[c].first_global;
      for (std::uint32_t local : core_state_[c].spiked) put_u32(at, first_global + local);
    }
    for (CoreId c = first_core_; c < end_core_; ++c) {
      for (CoreId to = rank_first_core_[q]; to < rank_first_core_[q + 1]; ++to) {
        const std::vector<RowMessage>& box = outbox(parity, c, to);
        put_u32(at, static_cast<std::uint32_t>(box.size()));
        put_bytes(at, box.data(), box.size() * sizeof(RowMessage));
      }
    }
    send_counts_[q] = static_cast<int>(at - begin);
  }
  for (CoreId c = first_core_; c < end_core_; ++c) {
    for (CoreId to = 0; to < cores_; ++to) {
      if (!local(to)) outbox(parity, c, to).clear();
    }
  }
  ranks_->exchange(send_buffer_.data(), send_counts_, send_offsets_, receive_buffer_.data(), receive_counts_,
                   receive_offsets_);
  // Blocks in rank order hold ascending core ranges, so spikes(t) comes out ascending, as in one process.
  stop_agreed_ = stop_requested_;
  spikes_.clear();
  for (std::size_t q = 0; q < ranks; ++q) {
    if (q == me) {
      for (CoreId c = first_core_; c < end_core_; ++c) {
        const NeuronId first_global = network_.cores()[c].first_global;
        for (std::uint32_t local : core_state_[c].spiked) spikes_.push_back(first_global + local);
      }
      continue;
    }
    const std::byte* at = receive_buffer_.data() + receive_offsets_[q];
    const std::byte* const end = at + receive_counts_[q];
    stop_agreed_ = take_u32(at) != 0 || stop_agreed_;
    const std::uint32_t spikes = take_u32(at);
    GANGLION_CHECK(spikes_.size() + spikes <= network_.neuron_count(), "a rank sent more spikes than there are neurons");
    for (std::uint32_t i = 0; i < spikes; ++i) spikes_.push_back(take_u32(at));
    for (CoreId c = rank_first_core_[q]; c < rank_first_core_[q + 1]; ++c) {
      for (CoreId to = first_core_; to < end_core_; ++to) {
        const std::uint32_t messages = take_u32(at);
        std::vector<RowMessage>& box = outbox(parity, c, to);
        // deliver(t) emptied it; reserved to the routes between the two cores, so this never allocates.
        GANGLION_CHECK(box.empty() && messages <= box.capacity(), "a rank sent more messages than routes lead to a core");
        box.resize(messages);
        if (messages > 0) std::memcpy(box.data(), at, messages * sizeof(RowMessage));  // data() may be null else
        at += messages * sizeof(RowMessage);
      }
    }
    GANGLION_CHECK(at == end, "a rank's exchange block does not match its layout");
  }
}

void Simulator::gather_core_results() {
  std::vector<std::uint64_t>& values = gathered_;  // reserved by plan_exchange(): a run's end allocates nothing
  values.clear();
  const auto each_value = [&](auto&& visit) {
    for (CoreId c = 0; c < cores_; ++c) {
      CoreState& state = core_state_[c];
#define GANGLION_COUNT_VISIT(field, kind) visit(c, state.counts.field);
      GANGLION_ENERGY_COUNTS(GANGLION_COUNT_VISIT)
#undef GANGLION_COUNT_VISIT
      visit(c, state.warnings.non_finite_state);
      visit(c, state.warnings.clipped_weights);
      visit(c, state.warnings.saturated_updates);
      for (GroupActivity& activity : state.segment_activity) {
        visit(c, activity.spikes);
        visit(c, activity.updates_active);
        visit(c, activity.updates_inactive);
      }
    }
  };
  // Each core's values from its owner: the other ranks add zeros.
  each_value([&](CoreId c, std::uint64_t& value) { values.push_back(local(c) ? value : 0); });
  ranks_->sum(values);
  std::size_t i = 0;
  each_value([&](CoreId c, std::uint64_t& value) {
    if (!local(c)) value = values[i];
    ++i;
  });
}

void Simulator::share_weights(std::optional<ProjectionId> projection) {
  for (CoreId c = 0; c < cores_; ++c) {
    // The owner of core c: the last rank whose block starts at or before it (empty blocks share a start).
    const auto owner = std::upper_bound(rank_first_core_.begin(), rank_first_core_.end(), c) - rank_first_core_.begin() - 1;
    Core& core = network_.mutable_cores()[c];
    for (const Core::ProjectionRows& rows : core.projection_rows) {
      if (!plastic_[rows.projection] || (projection && rows.projection != *projection)) continue;
      ranks_->broadcast(reinterpret_cast<std::byte*>(core.weight.data() + rows.first_synapse),
                        sizeof(float) * (rows.end_synapse - rows.first_synapse), static_cast<int>(owner));
    }
  }
}

void Simulator::share_probe_sample(std::size_t probe) {
  // Each value's bits from its owner and zeros from the others: their sum is the owner's bits exactly.
  ProbeShare& share = probe_shares_[probe];
  const std::span<double> values = state_probes_[probe]->last_sample();
  for (std::size_t k = 0; k < values.size(); ++k) {
    share.bits[k] = 0;
    if (share.local[k] != 0) std::memcpy(&share.bits[k], &values[k], sizeof(double));
  }
  ranks_->sum(share.bits);
  for (std::size_t k = 0; k < values.size(); ++k) std::memcpy(&values[k], &share.bits[k], sizeof(double));
}

void Simulator::io_phase() noexcept {
  try {
    if (ranks_ != nullptr) {
      exchange_with_ranks();
    } else {
      spikes_.clear();
      for (CoreId c = 0; c < cores_; ++c) {
        const Core& core = network_.cores()[c];
        for (std::uint32_t local : core_state_[c].spiked) spikes_.push_back(core.first_global + local);
      }
    }
    ++barriers_;
    learn_pending_ = true;
    const Tick t = tick_;
    for (auto& m : spike_monitors_) m->record(t, spikes_);
    for (std::size_t p = 0; p < state_probes_.size(); ++p) {
      state_probes_[p]->sample(t);
      if (ranks_ != nullptr) share_probe_sample(p);
    }
    // The learn step of t is still pending here, so these are the weights tick t delivered with.
    for (auto& w : weight_monitors_) {
      if (t % w->every() != 0) continue;
      if (ranks_ != nullptr) share_weights(w->projection());
      w->sample(t);
    }
    IoPhase phase(*this, t, spikes_);
    // Injections made by hooks land at t+1.
    tick_ = t + 1;
    for (auto& hook : output_hooks_) hook(phase);
    const bool keep_going = source_->pace(io_);
    phase.events_ = ingress_.drain(t);
    for (auto& hook : input_hooks_) hook(phase);
    ++run_ticks_;
    if (!keep_going) result_.stopped_by_source = true;
    if (phase.stop_) result_.stopped_by_hook = true;
    const bool stop_here = !keep_going || phase.stop_;
    if (ranks_ != nullptr) {
      // Every rank must leave the loop after the same tick: a stop waits for the next exchange.
      stop_requested_ = stop_requested_ || stop_here;
      done_ = stop_agreed_ || tick_ >= run_end_;
    } else {
      done_ = stop_here || tick_ >= run_end_;
    }
  } catch (...) {
    error_ = std::current_exception();
    done_ = true;
  }
}

void Simulator::worker_loop(unsigned thread) {
  for (;;) {
    start_.acquire();
    if (quit_) return;
    do {
      section(thread);
      barrier_.arrive_and_wait();
    } while (!done_);
    finish_barrier_.arrive_and_wait();
  }
}

RunResult Simulator::run(Tick ticks, TickSource& source) {
  GANGLION_CHECK(!running_, "Simulator::run() called during a run (from a hook)");
  GANGLION_CHECK(!damaged_, "Simulator::run() after a refused checkpoint left the state partly overwritten");
  if (ticks <= 0) return {};
  if (ranks_ != nullptr && ingress_.source_count() > 0) {
    throw ConfigError("simulator", "ingress",
                      std::to_string(ingress_.source_count()) +
                          " event source(s) feed this rank alone; event input is not distributed across MPI ranks yet");
  }
  stop_requested_ = false;
  stop_agreed_ = false;
  running_ = true;
  source_ = &source;
  run_end_ = tick_ + ticks;
  run_ticks_ = 0;
  result_ = {};
  error_ = nullptr;
  done_ = false;
  in_outboxes_ = true;  // between runs the outboxes hold the last tick's messages (checkpoints save them)
  if (workers_.empty()) {
    while (!done_) {
      section(0);
      io_phase();
    }
  } else {
    start_.release(static_cast<std::ptrdiff_t>(workers_.size()));
    do {
      section(0);
      barrier_.arrive_and_wait();
    } while (!done_);
    finish_barrier_.arrive_and_wait();
  }
  if (!in_outboxes_) {
    // The last tick was routed without outboxes: put its messages there now.
    const unsigned parity = static_cast<unsigned>((tick_ - 1) & 1);
    for (CoreId c = first_core_; c < end_core_; ++c) fill_outboxes(c, parity);
    in_outboxes_ = true;
  }
  source_ = nullptr;
  running_ = false;
  if (error_) std::rethrow_exception(error_);
  if (ranks_ != nullptr) gather_core_results();
  result_.ticks_run = run_ticks_;
  return result_;
}

RunResult Simulator::run(Tick ticks) {
  FreeRunningTickSource free_running;
  return run(ticks, free_running);
}

void Simulator::finish() {
  GANGLION_CHECK(!running_, "Simulator::finish() called during a run (from a hook)");
  if (learn_pending_) {
    for (CoreId c = first_core_; c < end_core_; ++c) learn(c);
    for (auto& s : core_state_) s.arrived_rows.clear();
    learn_pending_ = false;
  }
  if (ranks_ != nullptr) {
    // The last learn step's ledger and warnings, and every learned weight, from the cores' owners.
    gather_core_results();
    share_weights(std::nullopt);
  }
}

// ---- checkpoints ----------------------------------------------------------------------------------

namespace {

// Identifies the network structure, so a checkpoint is only ever loaded into the same network.
std::uint64_t structure_hash(const Network& net) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto add = [&h](std::uint64_t v) { h = mix64(h ^ v); };
  add(net.neuron_count());
  add(net.cores().size());
  add(net.config().max_delay);
  for (std::size_t g = 0; g < net.group_count(); ++g) {
    add(net.group(static_cast<GroupId>(g)).size());
    for (char ch : net.group(static_cast<GroupId>(g)).model()) add(static_cast<unsigned char>(ch));
  }
  for (const Core& c : net.cores()) {
    add(c.synapses());
    add(c.rows());
    for (auto t : c.target) add(t);
    for (auto d : c.delay) add(d);
  }
  return h;
}


// One group's per-neuron fields, neurons [begin, end) of the group: all of them in a one-process image, the
// neurons of its cores in a rank's part. Every field of a model's state has one value per neuron
// (runtime/neuron_model.h), and a slice has the bytes of a whole field of its length.
class StateSliceWriter final : public ConstFieldVisitor {
 public:
  StateSliceWriter(CheckpointWriter& out, std::size_t size, std::size_t begin, std::size_t end)
      : out_(out), size_(size), begin_(begin), end_(end) {}
  void field(std::string_view name, const std::vector<float>& v) override { put(name, v); }
  void field(std::string_view name, const std::vector<double>& v) override { put(name, v); }
  void field(std::string_view name, const std::vector<std::int32_t>& v) override { put(name, v); }
  void field(std::string_view name, const std::vector<std::uint8_t>& v) override { put(name, v); }

 private:
  template <class T>
  void put(std::string_view name, const std::vector<T>& v) {
    GANGLION_CHECK(v.size() == size_, "a neuron model's state field does not hold one value per neuron");
    out_.string(name);
    out_.values(std::span<const T>(v).subspan(begin_, end_ - begin_));
  }
  CheckpointWriter& out_;
  std::size_t size_, begin_, end_;
};

// Reads what StateSliceWriter wrote for neurons [begin, end) and keeps neurons [keep_begin, keep_end) of them;
// a whole field (a one-process image) is read in place.
class StateSliceReader final : public FieldVisitor {
 public:
  StateSliceReader(CheckpointReader& in, const std::string& group, std::size_t begin, std::size_t end,
                   std::size_t keep_begin, std::size_t keep_end)
      : in_(in), group_(group), begin_(begin), end_(end), keep_begin_(keep_begin), keep_end_(keep_end) {}
  void field(std::string_view name, std::vector<float>& v) override { get(name, v); }
  void field(std::string_view name, std::vector<double>& v) override { get(name, v); }
  void field(std::string_view name, std::vector<std::int32_t>& v) override { get(name, v); }
  void field(std::string_view name, std::vector<std::uint8_t>& v) override { get(name, v); }

 private:
  template <class T>
  void get(std::string_view name, std::vector<T>& v) {
    const std::string stored = in_.string();
    const std::string what = "group '" + group_ + "' field '" + std::string(name) + "'";
    if (stored != name) in_.fail(what + " expected, found '" + stored + "'");
    if (begin_ == 0 && end_ == v.size() && keep_begin_ == 0 && keep_end_ == v.size()) return in_.vector_exact(v, what);
    std::vector<T> values(end_ - begin_);
    in_.vector_exact(values, what + " (neurons " + std::to_string(begin_) + " to " + std::to_string(end_) + ")");
    std::copy(values.begin() + static_cast<std::ptrdiff_t>(keep_begin_ - begin_),
              values.begin() + static_cast<std::ptrdiff_t>(keep_end_ - begin_),
              v.begin() + static_cast<std::ptrdiff_t>(keep_begin_));
  }
  CheckpointReader& in_;
  const std::string& group_;
  std::size_t begin_, end_, keep_begin_, keep_end_;
};

// The first element of `values` that is not finite, as "<what>[i] = nan"; empty when all are.
template <class T>
std::string first_non_finite(const std::vector<T>& values, const std::string& what) {
  const auto it = std::find_if(values.begin(), values.end(), [](T v) { return !std::isfinite(v); });
  if (it == values.end()) return {};
  return what + "[" + std::to_string(it - values.begin()) + "] = " + std::to_string(*it) + " is not finite";
}

void refuse_identity(const CheckpointReader& in, const RunIdentity& stored, const RunIdentity& expected) {
  const auto differs = [&](const std::string& field, const std::string& found, const std::string& wanted) {
    in.fail(field, "it belongs to another run: " + found + " stored, this run's is " + wanted);
  };
  if (stored.seed != expected.seed) differs("seed", std::to_string(stored.seed), std::to_string(expected.seed));
  if (stored.config_digest != expected.config_digest) {
    differs("config_digest", std::to_string(stored.config_digest), std::to_string(expected.config_digest));
  }
  if (stored.run_id != expected.run_id) differs("run_id", "'" + stored.run_id + "'", "'" + expected.run_id + "'");
}

void write_identity(CheckpointWriter& out, std::uint64_t structure, const RunIdentity& identity) {
  out.u64(structure);
  out.u64(identity.seed);
  out.u64(identity.config_digest);
  out.string(identity.run_id);
}

// Reads and checks what every image starts with: the structure hash, the identity and the tick.
Tick read_identity_and_tick(CheckpointReader& in, std::uint64_t structure, const CheckpointExpectation& expected) {
  if (in.u64() != structure) in.fail("it was saved from a different network (structure hash differs)");
  RunIdentity identity;
  identity.seed = in.u64();
  identity.config_digest = in.u64();
  identity.run_id = in.string();
  if (identity != expected.identity) refuse_identity(in, identity, expected.identity);
  const Tick tick = in.i64();
  if (tick < 0 || tick > expected.max_tick) {
    in.fail("tick", std::to_string(tick) + " is outside the run's ticks [0, " + std::to_string(expected.max_tick) + "]");
  }
  return tick;
}

std::uint8_t read_learn_pending(CheckpointReader& in, Tick tick) {
  const std::uint8_t pending = in.u8();
  if (pending > 1 || (pending == 1 && tick == 0)) {
    in.fail("learn_pending", std::to_string(pending) + " at tick " + std::to_string(tick) + " (0 or 1, and 0 at tick 0)");
  }
  return pending;
}

std::uint64_t read_barriers(CheckpointReader& in, Tick tick) {
  const std::uint64_t barriers = in.u64();
  if (barriers != static_cast<std::uint64_t>(tick)) {
    in.fail("barriers", std::to_string(barriers) + ", but the tick is " + std::to_string(tick));
  }
  return barriers;
}

// The io phase drains the ingress, which moves its tick on to the next; a hook that ended the run before
// the drain leaves it one behind.
Tick read_ingress_tick(CheckpointReader& in, Tick tick) {
  const Tick entry_tick = in.i64();
  if (entry_tick != tick && entry_tick != std::max<Tick>(tick - 1, 0)) {
    in.fail("ingress_tick", std::to_string(entry_tick) + ", but the tick is " + std::to_string(tick));
  }
  return entry_tick;
}

// The neurons of the cores [first, end): cores hold contiguous global ranges in core order.
std::pair<NeuronId, NeuronId> neurons_of_cores(const Network& net, CoreId first, CoreId end) {
  const auto start = [&](CoreId c) {
    return c < net.cores().size() ? net.cores()[c].first_global : static_cast<NeuronId>(net.neuron_count());
  };
  return {start(first), start(std::max(first, end))};
}

// Neurons [begin, end) of group g that lie in the global range `neurons`, as indices into the group.
std::pair<std::size_t, std::size_t> group_slice(const GroupBase& group, std::pair<NeuronId, NeuronId> neurons) {
  const std::size_t first = group.first_id();
  const std::size_t begin = std::clamp<std::size_t>(neurons.first, first, first + group.size()) - first;
  const std::size_t end = std::clamp<std::size_t>(neurons.second, first, first + group.size()) - first;
  return {begin, std::max(begin, end)};
}

std::size_t plastic_row_count(const Core& core, const std::vector<bool>& plastic) {
  std::size_t rows = 0;
  for (const Core::ProjectionRows& r : core.projection_rows) {
    if (plastic[r.projection]) rows += r.end_row - r.first_row;
  }
  return rows;
}

// Part files of the checkpoint at `path`: "<file name of path>.g<generation>.t<tick>.part<rank>", beside it.
std::string part_file_name(const std::filesystem::path& path, std::uint64_t generation, Tick tick, std::size_t rank) {
  return path.filename().string() + ".g" + std::to_string(generation) + ".t" + std::to_string(tick) + ".part" +
         std::to_string(rank);
}

// The generation in `name` if it is a part file name of the checkpoint named `checkpoint`.
std::optional<std::uint64_t> part_generation(const std::string& name, const std::string& checkpoint) {
  std::size_t at = 0;
  const auto literal = [&](std::string_view text) {
    if (name.compare(at, text.size(), text) != 0) return false;
    at += text.size();
    return true;
  };
  const auto number = [&]() -> std::optional<std::uint64_t> {
    std::uint64_t value = 0;
    const char* const begin = name.data() + at;
    const auto [end, error] = std::from_chars(begin, name.data() + name.size(), value);
    if (error != std::errc() || end == begin) return std::nullopt;
    at += static_cast<std::size_t>(end - begin);
    return value;
  };
  if (!literal(checkpoint) || !literal(".g")) return std::nullopt;
  const std::optional<std::uint64_t> generation = number();
  if (!generation || !literal(".t") || !number() || !literal(".part") || !number() || at != name.size()) return std::nullopt;
  return generation;
}

std::filesystem::path folder_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

}  // namespace

void Simulator::write_core(CheckpointWriter& out, CoreId c) const {
  const CoreState& state = core_state_[c];
  out.vector(network_.cores()[c].weight);
  out.vector(state.accumulators);
  out.vector(state.spiked);
  out.vector(state.spiked_flag);
  out.vector(state.arrived_rows);
  if (state_stride_ > 0) out.vector(state.synapse_state);
  out.counts(state.counts);
}

void Simulator::write_in_flight(CheckpointWriter& out, CoreId from, CoreId to) const {
  // In-flight messages are saved as their rows; load_checkpoint() rebuilds the rest from the network.
  const unsigned parity = static_cast<unsigned>((tick_ - 1) & 1);
  std::vector<std::uint32_t> rows;
  rows.reserve(outbox(parity, from, to).size());
  for (const RowMessage& m : outbox(parity, from, to)) rows.push_back(m.row);
  out.vector(rows);
}

void Simulator::save_checkpoint(const std::filesystem::path& path, std::span<const std::byte> user,
                                const RunIdentity& identity) const {
  GANGLION_CHECK(!damaged_, "Simulator::save_checkpoint() after a refused checkpoint left the state partly overwritten");
  // In a run the messages in flight may be only in the spike lists (one thread routes without outboxes).
  GANGLION_CHECK(!running_, "Simulator::save_checkpoint() called during a run (from a hook)");
  if (ranks_ != nullptr) return save_part_and_manifest(path, user, identity);
  CheckpointWriter out;
  write_identity(out, structure_hash(network_), identity);
  out.i64(tick_);
  out.u8(learn_pending_ ? 1 : 0);
  out.u64(barriers_);
  out.vector(modulators_);
  for (std::size_t g = 0; g < network_.group_count(); ++g) {
    const GroupBase& group = std::as_const(network_).group(static_cast<GroupId>(g));
    StateSliceWriter writer(out, group.size(), 0, group.size());
    group.visit_state(writer);
  }
  for (CoreId c = 0; c < cores_; ++c) {
    write_core(out, c);
    for (CoreId to = 0; to < cores_; ++to) write_in_flight(out, c, to);
  }
  out.i64(ingress_.entry_tick());
  out.vector(ingress_.sequence_numbers());
  out.bytes(user);
  write_file_atomically(path, out.finish());
}

// A rank's part: what it owns. The neurons of its cores, then per core its section and the rows in flight
// to it from every core (the ones its next deliver reads; a rank keeps no rows it has sent to another).
std::vector<std::byte> Simulator::part_image(std::uint64_t generation, const RunIdentity& identity) const {
  CheckpointWriter out(kCheckpointPart);
  write_identity(out, structure_hash(network_), identity);
  out.i64(tick_);
  out.u64(generation);
  out.u64(static_cast<std::uint64_t>(ranks_->rank()));
  out.u64(static_cast<std::uint64_t>(ranks_->ranks()));
  out.u64(first_core_);
  out.u64(end_core_);
  const auto neurons = neurons_of_cores(network_, first_core_, end_core_);
  for (std::size_t g = 0; g < network_.group_count(); ++g) {
    const GroupBase& group = std::as_const(network_).group(static_cast<GroupId>(g));
    const auto [begin, end] = group_slice(group, neurons);
    StateSliceWriter writer(out, group.size(), begin, end);
    group.visit_state(writer);
  }
  for (CoreId c = first_core_; c < end_core_; ++c) {
    write_core(out, c);
    for (CoreId from = 0; from < cores_; ++from) write_in_flight(out, from, c);
  }
  return out.finish();
}

void Simulator::save_part_and_manifest(const std::filesystem::path& path, std::span<const std::byte> user,
                                       const RunIdentity& identity) const {
  namespace fs = std::filesystem;
  const auto ranks = static_cast<std::size_t>(ranks_->ranks());
  const auto me = static_cast<std::size_t>(ranks_->rank());
  const fs::path folder = folder_of(path);
  const std::string checkpoint = path.filename().string();
  // A generation no part file beside `path` carries yet, so this save overwrites no file of an earlier one.
  std::uint64_t generation = 1;
  if (me == 0) {
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
      if (const auto g = part_generation(it->path().filename().string(), checkpoint)) generation = std::max(generation, *g + 1);
    }
  }
  ranks_->broadcast(reinterpret_cast<std::byte*>(&generation), sizeof generation, 0);
  // Per rank: 1 once its part is durable, then its part's checksum (the others add zeros).
  std::vector<std::uint64_t> written(2 * ranks, 0);
  std::string failure;
  try {
    const std::vector<std::byte> image = part_image(generation, identity);
    write_file_atomically(folder / part_file_name(path, generation, tick_, me), image);
    written[me] = 1;
    written[ranks + me] = fnv1a(image);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  ranks_->sum(written);
  for (std::size_t q = 0; q < ranks; ++q) {
    if (written[q] == 1) continue;
    throw ConfigError(path.string(), "parts",
                      "rank " + std::to_string(q) + " could not write its part" + (q == me ? ": " + failure : std::string()) +
                          "; the last complete checkpoint is kept");
  }
  std::uint64_t manifest_written = 0;
  std::vector<std::string> parts;
  if (me == 0) {
    try {
      CheckpointWriter out(kCheckpointManifest);
      write_identity(out, structure_hash(network_), identity);
      out.i64(tick_);
      out.u8(learn_pending_ ? 1 : 0);
      out.u64(barriers_);
      out.vector(modulators_);
      out.u64(generation);
      out.u64(ranks);
      for (std::size_t q = 0; q < ranks; ++q) {
        parts.push_back(part_file_name(path, generation, tick_, q));
        out.string(parts.back());
        out.u64(rank_first_core_[q]);
        out.u64(rank_first_core_[q + 1]);
        out.u64(written[ranks + q]);
      }
      out.i64(ingress_.entry_tick());
      out.vector(ingress_.sequence_numbers());
      out.bytes(user);
      write_file_atomically(path, out.finish());
      manifest_written = 1;
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  ranks_->sum(std::span(&manifest_written, 1));
  if (manifest_written != 1) {
    throw ConfigError(path.string(), "manifest",
                      "rank 0 could not write it" + (me == 0 ? ": " + failure : std::string()) +
                          "; the last complete checkpoint is kept");
  }
  if (me != 0) return;
  // The new manifest is in place: the parts of earlier saves (and of failed ones) are no longer named.
  std::error_code error;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (part_generation(name, checkpoint) && std::find(parts.begin(), parts.end(), name) == parts.end()) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& file : stale) fs::remove(file, error);
}

std::vector<std::byte> Simulator::load_checkpoint(const std::filesystem::path& path, const CheckpointExpectation& expected) {
  GANGLION_CHECK(!running_, "Simulator::load_checkpoint() called during a run (from a hook)");
  return load_collectively(path.string(), [&] {
    return load_any(read_bounded_bytes(path, kCheckpointFileBound), path.string(), expected);
  });
}

std::vector<std::byte> Simulator::load_checkpoint_image(std::vector<std::byte> image, const std::string& name,
                                                        const CheckpointExpectation& expected) {
  GANGLION_CHECK(!running_, "Simulator::load_checkpoint() called during a run (from a hook)");
  return load_collectively(name, [&] { return load_any(std::move(image), name, expected); });
}

std::vector<std::byte> Simulator::load_collectively(const std::string& name,
                                                    const std::function<std::vector<std::byte>()>& load) {
  if (ranks_ == nullptr) return load();
  const auto ranks = static_cast<std::size_t>(ranks_->ranks());
  const auto me = static_cast<std::size_t>(ranks_->rank());
  std::vector<std::byte> user;
  std::exception_ptr error;
  try {
    user = load();
  } catch (const std::exception&) {
    error = std::current_exception();
  }
  // Per rank: whether it refused, then whether its state changed (loaded, or partly overwritten).
  std::vector<std::uint64_t> refused(2 * ranks, 0);
  refused[me] = error ? 1 : 0;
  refused[ranks + me] = !error || damaged_ ? 1 : 0;
  ranks_->sum(refused);
  const auto any = [](auto first, auto last) { return std::any_of(first, last, [](std::uint64_t v) { return v != 0; }); };
  const auto middle = refused.begin() + static_cast<std::ptrdiff_t>(ranks);
  // A refusal anywhere after a change anywhere leaves the job's state mixed: no rank may run on.
  if (any(refused.begin(), middle) && any(middle, refused.end())) damaged_ = true;
  if (error) std::rethrow_exception(error);
  for (std::size_t q = 0; q < ranks; ++q) {
    if (refused[q] != 0) {
      throw ConfigError("checkpoint " + name, "ranks",
                        "rank " + std::to_string(q) + " refused it (its error names the field), so every rank does");
    }
  }
  // Every rank's copy of the other cores' ledgers and learned weights becomes the owners' (as after finish()).
  gather_core_results();
  share_weights(std::nullopt);
  return user;
}

std::vector<std::byte> Simulator::load_any(std::vector<std::byte> image, const std::string& name,
                                           const CheckpointExpectation& expected) {
  if (has_magic(image, kCheckpointManifest)) return load_manifest(std::move(image), name, expected);
  return load_image(std::move(image), name, expected);
}

void Simulator::read_core(CheckpointReader& in, CoreId c, CoreState& scratch) {
  Core& core = network_.mutable_cores()[c];
  CoreState* kept = &core_state_[c];
  if (!local(c)) {
    scratch.accumulators.assign(slots_ * core.local_count * core.receptors, 0.0f);
    scratch.spiked_flag.assign(core.local_count, 0);
    scratch.synapse_state.assign(core.synapses() * state_stride_, 0.0);
    kept = &scratch;
  }
  CoreState& state = *kept;
  const std::string where = "core " + std::to_string(c);
  in.vector_exact(core.weight, where + " weights");
  if (std::string bad = network_.weight_violation(c); !bad.empty()) in.fail("weights", where + ": " + bad);
  in.vector_exact(state.accumulators, where + " accumulators");
  in.vector_bounded(state.spiked, core.local_count, where + " spikes");
  in.vector_exact(state.spiked_flag, where + " spike flags");
  // update() clears only the flags of the listed spikes: the two must agree exactly.
  bool flags_agree = static_cast<std::size_t>(std::count(state.spiked_flag.begin(), state.spiked_flag.end(), 1)) ==
                         state.spiked.size() &&
                     std::all_of(state.spiked_flag.begin(), state.spiked_flag.end(), [](std::uint8_t f) { return f <= 1; });
  for (std::uint32_t local : state.spiked) flags_agree = flags_agree && local < core.local_count && state.spiked_flag[local] == 1;
  if (!flags_agree) in.fail(where + " spikes and spike flags disagree");
  in.vector_bounded(state.arrived_rows, plastic_row_count(core, plastic_), where + " rows");
  for (std::uint32_t row : state.arrived_rows) {
    const Core::ProjectionRows* held = core.rows_holding(row);
    if (held == nullptr || !plastic_[held->projection]) {
      in.fail(where + " rows: row " + std::to_string(row) + " is not a plastic row of the core");
    }
  }
  if (state_stride_ > 0) {
    in.vector_exact(state.synapse_state, where + " rule state");
    if (std::string bad = first_non_finite(state.synapse_state, where + " rule state"); !bad.empty()) {
      in.fail("rule_state", bad);
    }
  }
  state.counts = in.counts();
}

void Simulator::read_in_flight(CheckpointReader& in, CoreId from, CoreId to, unsigned parity,
                               std::vector<std::vector<std::uint32_t>>& routes_by_row, std::vector<std::uint32_t>& rows) {
  const Core& core = network_.cores()[from];
  const std::string where = "core " + std::to_string(from) + " outbox to core " + std::to_string(to);
  in.vector_bounded(rows, core.routes_to_core[to], where);
  // A message in an outbox of core `from` is one of its routes: it is found by (destination, row) among
  // the routes sorted so, once the checkpoint holds any message of the core.
  const auto destination_row = [&](std::uint32_t k) {
    return std::pair<CoreId, std::uint32_t>(core.routes[k].core, core.routes[k].row);
  };
  std::vector<std::uint32_t>& sorted = routes_by_row[from];
  if (!rows.empty() && sorted.empty()) {
    sorted.resize(core.routes.size());
    std::iota(sorted.begin(), sorted.end(), 0u);
    std::sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) { return destination_row(a) < destination_row(b); });
  }
  for (std::uint32_t row : rows) {
    if (row >= network_.cores()[to].rows()) in.fail(where + ": no row " + std::to_string(row));
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), std::pair(to, row),
                                     [&](std::uint32_t k, const std::pair<CoreId, std::uint32_t>& wanted) {
                                       return destination_row(k) < wanted;
                                     });
    if (it == sorted.end() || destination_row(*it) != std::pair(to, row)) {
      in.fail(where + ": row " + std::to_string(row) + " is not fed from core " + std::to_string(from));
    }
    if (local(to)) outbox(parity, from, to).push_back(core.routes[*it]);
  }
}

std::vector<std::byte> Simulator::load_image(std::vector<std::byte> image, const std::string& name,
                                             const CheckpointExpectation& expected) {
  CheckpointReader in(std::move(image), name);
  const Tick tick = read_identity_and_tick(in, structure_hash(network_), expected);
  const std::uint8_t pending = read_learn_pending(in, tick);
  const std::uint64_t barriers = read_barriers(in, tick);
  // From here on the live state is overwritten; a refusal leaves it damaged until a checkpoint loads.
  damaged_ = true;
  for (std::vector<RowMessage>& box : outboxes_) box.clear();
  for (CoreState& state : core_state_) state.segment_activity.assign(state.segment_activity.size(), GroupActivity{});
  in.vector_exact(modulators_, "modulators");
  if (std::string bad = first_non_finite(modulators_, "modulator"); !bad.empty()) in.fail("modulators", bad);
  for (std::size_t g = 0; g < network_.group_count(); ++g) {
    auto& group = network_.group(static_cast<GroupId>(g));
    StateSliceReader reader(in, group.name(), 0, group.size(), 0, group.size());
    group.visit_state(reader);
  }
  // Across ranks every rank reads the whole image and keeps its cores and the rows in flight to them.
  const unsigned parity = static_cast<unsigned>((tick - 1) & 1);
  std::vector<std::vector<std::uint32_t>> routes_by_row(cores_);
  std::vector<std::uint32_t> rows;
  CoreState scratch;
  for (CoreId c = 0; c < cores_; ++c) {
    read_core(in, c, scratch);
    for (CoreId to = 0; to < cores_; ++to) read_in_flight(in, c, to, parity, routes_by_row, rows);
  }
  const Tick entry_tick = read_ingress_tick(in, tick);
  std::vector<std::uint64_t> sequences;
  in.vector_bounded(sequences, ingress_.source_count(), "ingress sequence numbers");
  std::vector<std::byte> user = in.bytes();
  in.finish();
  ingress_.set_entry_tick(entry_tick);
  ingress_.restore_sequence_numbers(sequences);
  tick_ = tick;
  learn_pending_ = pending == 1;
  barriers_ = barriers;
  damaged_ = false;
  return user;
}

std::vector<std::byte> Simulator::load_manifest(std::vector<std::byte> image, const std::string& name,
                                                const CheckpointExpectation& expected) {
  namespace fs = std::filesystem;
  const std::uint64_t structure = structure_hash(network_);
  CheckpointReader in(std::move(image), name, kCheckpointManifest);
  const Tick tick = read_identity_and_tick(in, structure, expected);
  const std::uint8_t pending = read_learn_pending(in, tick);
  const std::uint64_t barriers = read_barriers(in, tick);
  std::vector<double> modulators(modulators_.size());
  in.vector_exact(modulators, "modulators");
  if (std::string bad = first_non_finite(modulators, "modulator"); !bad.empty()) in.fail("modulators", bad);
  const std::uint64_t generation = in.u64();
  const std::uint64_t ranks = in.u64();
  if (ranks == 0 || ranks > kMaxCores) {
    in.fail("ranks", std::to_string(ranks) + " parts (1 to " + std::to_string(kMaxCores) + ")");
  }
  struct Part {
    std::string file;
    CoreId first = 0, end = 0;
    std::uint64_t checksum = 0;
    std::vector<std::byte> image;
  };
  std::vector<Part> parts(ranks);
  CoreId covered = 0;  // the parts' core ranges cover [0, C) in rank order, without gap or overlap
  for (std::size_t q = 0; q < ranks; ++q) {
    Part& part = parts[q];
    const std::string field = "parts[" + std::to_string(q) + "].";
    part.file = in.string();
    if (part.file.empty() || part.file == "." || part.file == ".." || part.file.find('/') != std::string::npos) {
      in.fail(field + "file", "'" + part.file + "' is not the name of a file beside the manifest");
    }
    const std::uint64_t first = in.u64();
    const std::uint64_t end = in.u64();
    part.checksum = in.u64();
    if (first != covered) {
      in.fail(field + "first_core", std::to_string(first) + ", but the parts before it end at core " + std::to_string(covered) +
                                        ": the parts' core ranges must cover the cores in order, without gap or overlap");
    }
    if (end < first || end > cores_) {
      in.fail(field + "end_core", std::to_string(end) + " is outside cores [" + std::to_string(first) + ", " +
                                      std::to_string(cores_) + "]");
    }
    part.first = static_cast<CoreId>(first);
    part.end = static_cast<CoreId>(end);
    covered = part.end;
  }
  if (covered != cores_) {
    in.fail("parts[" + std::to_string(ranks - 1) + "].end_core",
            std::to_string(covered) + ", but the network has " + std::to_string(cores_) + " cores: the parts miss cores");
  }
  const Tick entry_tick = read_ingress_tick(in, tick);
  std::vector<std::uint64_t> sequences;
  in.vector_bounded(sequences, ingress_.source_count(), "ingress sequence numbers");
  std::vector<std::byte> user = in.bytes();
  in.finish();
  // The parts that hold this rank's cores, checked against the manifest before any state is overwritten.
  const fs::path folder = fs::path(name).parent_path();
  const auto needed = [&](const Part& part) { return part.first < part.end && part.first < end_core_ && first_core_ < part.end; };
  for (std::size_t q = 0; q < ranks; ++q) {
    Part& part = parts[q];
    if (!needed(part)) continue;
    const std::string field = "parts[" + std::to_string(q) + "].";
    const fs::path file = folder / part.file;
    try {
      part.image = read_bounded_bytes(file, kCheckpointFileBound);
    } catch (const std::exception& e) {
      in.fail(field + "file", "part '" + file.string() + "' cannot be read: " + e.what());
    }
    if (const std::uint64_t sum = fnv1a(part.image); sum != part.checksum) {
      in.fail(field + "checksum", "part '" + file.string() + "' has checksum " + std::to_string(sum) + ", the manifest names " +
                                      std::to_string(part.checksum) + " (the part is damaged or belongs to another save)");
    }
  }
  damaged_ = true;
  for (std::vector<RowMessage>& box : outboxes_) box.clear();
  for (CoreState& state : core_state_) state.segment_activity.assign(state.segment_activity.size(), GroupActivity{});
  modulators_ = modulators;
  const auto mine = neurons_of_cores(network_, first_core_, end_core_);
  const unsigned parity = static_cast<unsigned>((tick - 1) & 1);
  std::vector<std::vector<std::uint32_t>> routes_by_row(cores_);
  std::vector<std::uint32_t> rows;
  CoreState scratch;
  for (std::size_t q = 0; q < ranks; ++q) {
    Part& part = parts[q];
    if (!needed(part)) continue;
    CheckpointReader in_part(std::move(part.image), (folder / part.file).string(), kCheckpointPart);
    if (read_identity_and_tick(in_part, structure, expected) != tick) {
      in_part.fail("tick", "differs from manifest '" + name + "''s tick " + std::to_string(tick));
    }
    const auto expect = [&](const char* field, std::uint64_t wanted) {
      const std::uint64_t stored = in_part.u64();
      if (stored != wanted) {
        in_part.fail(field, std::to_string(stored) + ", but manifest '" + name + "' names " + std::to_string(wanted) +
                                " for it (a part of another save)");
      }
    };
    expect("generation", generation);
    expect("rank", q);
    expect("ranks", ranks);
    expect("first_core", part.first);
    expect("end_core", part.end);
    const auto held = neurons_of_cores(network_, part.first, part.end);
    const std::pair<NeuronId, NeuronId> kept{std::max(held.first, mine.first), std::max(std::max(held.first, mine.first), std::min(held.second, mine.second))};
    for (std::size_t g = 0; g < network_.group_count(); ++g) {
      auto& group = network_.group(static_cast<GroupId>(g));
      const auto [begin, end] = group_slice(group, held);
      const auto [keep_begin, keep_end] = group_slice(group, kept);
      StateSliceReader reader(in_part, group.name(), begin, end, keep_begin, keep_end);
      group.visit_state(reader);
    }
    for (CoreId c = part.first; c < part.end; ++c) {
      read_core(in_part, c, scratch);
      for (CoreId from = 0; from < cores_; ++from) read_in_flight(in_part, from, c, parity, routes_by_row, rows);
    }
    in_part.finish();
  }
  ingress_.set_entry_tick(entry_tick);
  ingress_.restore_sequence_numbers(sequences);
  tick_ = tick;
  learn_pending_ = pending == 1;
  barriers_ = barriers;
  damaged_ = false;
  return user;
}

}  // namespace ganglion::runtime
