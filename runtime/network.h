// ganglion/runtime/network.h — describing a network, and the built, partitioned form the scheduler runs.
//
// NetworkBuilder collects groups, projections, learning rules, modulators and placement, and build()
// validates everything once, so wiring that cannot work fails here, not mid-run. Every
// error is a ConfigError naming the group or projection and the field, e.g.
//   projection 'exc->all': field 'delay': 0 is out of range [1, 16]
//
// The built Network is structure-of-arrays throughout:
//   * neurons are numbered globally in group order; each group's state is the model's SoA State;
//   * neurons are placed on cores in contiguous id ranges (Loihi-like capacity limits per core);
//   * synapses live in the core that owns their target, as compressed rows, one row per
//     (presynaptic neuron, projection, core): target (u32, core-local), weight (f32), delay (u8);
//     a projection's rows on a core are one contiguous range (Core::ProjectionRows), and only the
//     rows of a projection that learns have a row table (Core::learned_rows);
//   * each neuron has a fan-out list of (destination core, row message) routes: a spike becomes one
//     message per route, and a message to another core is counted as routed, with Manhattan hops on a
//     2D mesh. The message carries the row's synapse range and receptor, as a Loihi axon carries its
//     synapse pointer, so the destination reads no row table to deliver it. Each row has exactly one
//     route, so the routes are also where a static row's range is kept (Network::for_each_row).
//
// Who owns which mutable state. A built Network is the model: its structure (cores, rows, targets,
// delays, routes, projections, placement) never changes after build(). Two parts of it do change
// while a network runs, and both belong to the Network but are written only by the Simulator that
// runs it, each core's part from that core's worker thread:
//   * synaptic weights (Core::weight), changed by learning rules in the learn phase, and by
//     set_weights() and checkpoint restore between runs;
//   * each group's neuron state (the model's State, reached through group()), changed by the
//     group's update handler in the update phase, and by checkpoint restore.
// Everything else that changes per tick (accumulators, spike flags, outboxes, rule state per
// synapse, ledgers, modulators) is the Simulator's (runtime/simulator.h). So cores() is read-only
// to everyone else; a checkpoint reads group state through visit_state(ConstFieldVisitor&).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/energy_ledger.h"
#include "runtime/learning_rule.h"
#include "runtime/neuron_model.h"
#include "runtime/types.h"

namespace ganglion::runtime {

using ModulatorId = std::uint32_t;
using CoreId = std::uint32_t;

// Per-core capacity; 0 means unlimited. Defaults are Loihi's (Davies et al. 2018).
struct CoreLimits {
  std::uint32_t compartments = 1024;
  std::uint32_t fan_in = 4096;   // incoming rows (axons) per core
  std::uint32_t fan_out = 4096;  // outgoing routes per core
  static CoreLimits unlimited() { return {0, 0, 0}; }
};

struct NetworkConfig {
  std::uint32_t max_delay = 16;  // ticks; delay rings have max_delay + 1 slots
  CoreLimits limits{};
  std::uint32_t mesh_width = 8;  // cores per mesh row, for hop counting
  std::uint64_t seed = 1;
  std::uint64_t max_synapses = 1ULL << 31;  // refuse networks whose synapse storage would exceed this
  // Bytes that building and running the network may plan for beyond its groups' state, which the groups
  // already hold (NetworkBuilder's memory plan: synapses, rows, routes, fan-out, accumulators, learning
  // state). A larger plan is a ConfigError naming its size, before any of it is allocated.
  // 0: the memory this machine has available when build() runs (available_memory_bytes()).
  std::uint64_t memory_limit = 0;
};

// The memory this machine has available now: MemAvailable from /proc/meminfo, else the free physical
// pages (sysconf); 0 when neither can be read (then no plan is refused).
std::uint64_t available_memory_bytes();
// "86.9 KiB", "4.3 GiB": a byte count for people, one decimal, binary units.
std::string format_bytes(std::uint64_t bytes);

// How a projection's synapses are chosen.
struct Connectivity {
  enum class Kind { kAllToAll, kOneToOne, kFixedProbability, kList };
  Kind kind = Kind::kAllToAll;
  bool allow_self = true;    // all-to-all and fixed-probability within one group
  double probability = 0.0;  // fixed-probability
  std::uint64_t seed = 0;    // fixed-probability; combined with the network seed and projection id

  struct Synapse {
    std::uint32_t pre = 0;   // index within the pre group
    std::uint32_t post = 0;  // index within the post group
    float weight = 0.0f;
    std::uint32_t delay = 1;
  };
  std::vector<Synapse> list;  // kList: explicit synapses (weights and delays taken from here)

  static Connectivity all_to_all(bool allow_self = true) { return {Kind::kAllToAll, allow_self, 0.0, 0, {}}; }
  static Connectivity one_to_one() { return {Kind::kOneToOne, true, 0.0, 0, {}}; }
  static Connectivity fixed_probability(double p, std::uint64_t seed = 0, bool allow_self = true) {
    return {Kind::kFixedProbability, allow_self, p, seed, {}};
  }
  static Connectivity explicit_list(std::vector<Synapse> synapses) {
    return {Kind::kList, true, 0.0, 0, std::move(synapses)};
  }
};

// Initial weights: constant, or uniform in [low, high) drawn per synapse id.
struct WeightInit {
  float low = 0.0f;
  float high = 0.0f;
  static WeightInit constant(float w) { return {w, w}; }
  static WeightInit uniform(float low, float high) { return {low, high}; }
};

struct ProjectionSpec {
  std::string name;
  GroupId pre = 0;
  GroupId post = 0;
  Connectivity connectivity{};
  WeightInit weight{};
  std::uint32_t delay = 1;     // ticks, for generated connectivity
  std::uint32_t receptor = 0;  // input channel of the post model
};

// A built projection: where its synapses ended up.
struct Projection {
  ProjectionSpec spec;
  std::uint64_t synapse_count = 0;
  std::shared_ptr<const LearningRuleBase> rule;  // null for static projections
};

// What a spike sends along one route: the row it feeds on the destination core, with everything
// deliver() needs of that row, so delivering reads no row table of the destination. 16 bytes, which
// is why a network has at most 65536 cores and a projection's receptor is below 256.
struct RowMessage {
  std::uint32_t row = 0;
  std::uint32_t begin = 0;    // the row's synapses on the destination core: [begin, end)
  std::uint32_t end = 0;
  std::uint16_t core = 0;     // the destination core
  std::uint8_t receptor = 0;  // the projection's receptor
  std::uint8_t plastic = 0;   // 1 if the projection has a learning rule (its rows are learned)
};
static_assert(sizeof(RowMessage) == 16);
inline constexpr std::size_t kMaxCores = 65536;
inline constexpr std::uint32_t kMaxReceptor = 255;

// One core's partition: its neurons, their incoming synapses and accumulators, its outgoing routes.
struct Core {
  struct Segment {
    GroupBase* group = nullptr;
    std::uint32_t begin = 0;  // first neuron of the group on this core
    std::uint32_t end = 0;
    std::uint32_t local_offset = 0;
  };

  CoreId id = 0;
  std::uint32_t x = 0, y = 0;  // mesh position
  std::vector<Segment> segments;
  std::uint32_t local_count = 0;
  std::uint32_t receptors = 1;  // accumulator floats per neuron per slot
  NeuronId first_global = 0;    // cores hold contiguous global ranges
  std::vector<NeuronId> local_to_global;

  // Incoming synapses, compressed rows. Rows are numbered per core in build order, which is projection
  // order and, within a projection, presynaptic order (synapse ids are pre-major, post ascending), so the
  // rows of one projection on a core are contiguous, and so are their synapses: one ProjectionRows entry
  // per projection with synapses here, in projection order, stands for all of them. A row's own synapse
  // range, receptor and presynaptic neuron are in its route (RowMessage, from the presynaptic core's
  // fan-out); Network::for_each_row() recovers them for readers. Only the rows of a projection that
  // learns keep a row table (learned_rows), because the learn phase needs a row's presynaptic neuron and
  // first synapse id at once, for rows that have no message in hand.
  struct ProjectionRows {
    ProjectionId projection = 0;
    std::uint32_t first_row = 0;      // rows [first_row, end_row)
    std::uint32_t end_row = 0;
    std::uint32_t first_synapse = 0;  // synapses [first_synapse, end_synapse) of target, weight, delay
    std::uint32_t end_synapse = 0;
    std::uint32_t first_learned = 0;  // learned_rows index of first_row, when the projection learns
  };
  struct LearnedRow {
    std::uint32_t begin = 0;          // synapses [begin, end) of target, weight, delay
    std::uint32_t end = 0;
    NeuronId pre = 0;                 // global id of the presynaptic neuron
    std::uint32_t first_synapse = 0;  // projection-local id of the synapse at begin
  };
  std::vector<ProjectionRows> projection_rows;
  std::vector<LearnedRow> learned_rows;  // the rows of projections with a learning rule, in row order
  std::vector<std::uint32_t> target;     // core-local
  std::vector<float> weight;
  std::vector<std::uint8_t> delay;

  // Outgoing routes. A spike of local neuron i sends the row messages
  // routes[fan_out[i].begin, fan_out[i + 1].begin), as row_message(core, row) gives them. What the
  // spike costs the mesh (one routed message per other destination core, and their hops) is fixed by
  // the routes, so it is counted once here rather than per spike.
  struct FanOut {
    std::uint32_t begin = 0;
    std::uint32_t routed_messages = 0;
    std::uint32_t hops_east_west = 0;
    std::uint32_t hops_north_south = 0;
  };
  std::vector<FanOut> fan_out;  // per local neuron, and one past the last (its begin ends the routes)
  std::vector<RowMessage> routes;
  std::vector<std::uint32_t> routes_to_core;  // per destination core: routes from this core (outbox bound)

  std::size_t rows() const { return projection_rows.empty() ? 0 : projection_rows.back().end_row; }
  // The entry holding row `row`, or the one of `projection`; null when there is none (a few entries: a
  // binary search).
  const ProjectionRows* rows_holding(std::uint32_t row) const;
  const ProjectionRows* rows_of(ProjectionId projection) const;
  // The table entry of a row of a projection that learns (`rows` holds the row).
  const LearnedRow& learned_row(const ProjectionRows& rows, std::uint32_t row) const {
    return learned_rows[rows.first_learned + (row - rows.first_row)];
  }
  std::size_t synapses() const { return target.size(); }
};

class Network {
 public:
  const NetworkConfig& config() const { return config_; }
  std::size_t neuron_count() const { return neuron_count_; }
  std::size_t group_count() const { return groups_.size(); }
  GroupBase& group(GroupId id) { return *groups_.at(id); }
  const GroupBase& group(GroupId id) const { return *groups_.at(id); }
  std::optional<GroupId> find_group(std::string_view name) const;
  GroupId group_id(std::string_view name) const;  // throws ConfigError if absent
  const std::vector<Projection>& projections() const { return projections_; }
  std::optional<ProjectionId> find_projection(std::string_view name) const;
  std::size_t modulator_count() const { return modulator_names_.size(); }
  const std::vector<std::string>& modulator_names() const { return modulator_names_; }
  std::optional<ModulatorId> find_modulator(std::string_view name) const;

  // Structure and weights, read-only: the Simulator is the one writer of weights (learning, restore).
  const std::vector<Core>& cores() const { return cores_; }
  // True for a Network made by NetworkBuilder::build(); a default-constructed one is empty.
  bool built() const { return built_; }
  CoreId core_of(NeuronId id) const;
  std::uint32_t local_index(NeuronId id) const { return id - cores_[core_of(id)].first_global; }

  // Typed access to a group, checked: throws ConfigError if the group runs another model.
  template <NeuronModel M>
  NeuronGroup<M>& typed_group(GroupId id) {
    auto* typed = dynamic_cast<NeuronGroup<M>*>(groups_.at(id).get());
    if (typed == nullptr) {
      throw ConfigError("group '" + groups_.at(id)->name() + "'", "model",
                        "is '" + std::string(groups_.at(id)->model()) + "', not '" + std::string(M::kName) + "'");
    }
    return *typed;
  }

  // The message that delivers row `row` of core `core`, found among the routes (slow lookup, for tests and
  // tools). Throws ConfigError if there is no such row.
  RowMessage row_message(CoreId core, std::uint32_t row) const;

  // Calls visit(row) for every row of `projection`, in synapse-id order, with what a row table would
  // hold: walks the fan-out of the projection's presynaptic neurons in id order (O(their routes)).
  struct RowView {
    CoreId core;
    std::uint32_t row;
    NeuronId pre;                 // global id
    std::uint32_t first_synapse;  // projection-local id of the synapse at begin
    std::uint32_t begin, end;     // synapses of Core::target, weight, delay
  };
  template <class Visit>
  void for_each_row(ProjectionId projection, Visit&& visit) const;

  // Weight of the synapse with projection-local id `synapse` (slow lookup, for tests and tools).
  float weight(ProjectionId projection, std::uint32_t synapse) const;
  // All weights of a projection by synapse id, and (pre, post) group-local indices by synapse id.
  std::vector<float> weights(ProjectionId projection) const;
  // Refuses (ConfigError naming the projection and synapse) a weight that is not finite, or outside the
  // clip range of the projection's rule (LearningRuleBase::weight_bounds); the network is left unchanged.
  void set_weights(ProjectionId projection, const std::vector<float>& weights);
  // The first weight of core `core` that set_weights() would refuse, described ("projection 'p' synapse 3:
  // weight nan is not finite"); empty when every weight is finite and inside its rule's clip range.
  std::string weight_violation(CoreId core) const;
  struct SynapseEnds {
    std::uint32_t pre;
    std::uint32_t post;
  };
  std::vector<SynapseEnds> synapse_ends(ProjectionId projection) const;
  // Where each synapse of a projection lives, by synapse id: its core and its index in that Core::weight.
  struct SynapseSlot {
    CoreId core;
    std::uint32_t index;
  };
  std::vector<SynapseSlot> synapse_slots(ProjectionId projection) const;

  // Bytes held by synapse storage, for footprint figures: synapses (target, weight, delay), the rows'
  // ProjectionRows entries and learned-row tables, fan-out entries and routes.
  std::size_t synapse_bytes() const;
  std::uint64_t synapse_count() const;

 private:
  friend class NetworkBuilder;
  friend class Simulator;  // writes weights in the learn phase and on checkpoint restore
  std::vector<Core>& mutable_cores() { return cores_; }

  NetworkConfig config_;
  std::vector<std::unique_ptr<GroupBase>> groups_;
  std::vector<Projection> projections_;
  std::vector<std::string> modulator_names_;
  std::vector<Core> cores_;
  std::vector<NeuronId> core_first_;  // first global id per core, for core_of()
  std::size_t neuron_count_ = 0;
  bool built_ = false;
};

template <class Visit>
void Network::for_each_row(ProjectionId projection, Visit&& visit) const {
  const GroupBase& pre = *groups_[projections_.at(projection).spec.pre];
  std::uint32_t first_synapse = 0;
  for (NeuronId n = pre.first_id(); n < pre.first_id() + pre.size(); ++n) {
    const Core& source = cores_[core_of(n)];
    const std::uint32_t local = n - source.first_global;
    // A neuron's routes are in build order: projection order, then post ascending, as synapse ids are.
    for (std::uint32_t k = source.fan_out[local].begin; k < source.fan_out[local + 1].begin; ++k) {
      const RowMessage& route = source.routes[k];
      if (cores_[route.core].rows_holding(route.row)->projection != projection) continue;
      visit(RowView{route.core, route.row, n, first_synapse, route.begin, route.end});
      first_synapse += route.end - route.begin;
    }
  }
}

class NetworkBuilder {
 public:
  explicit NetworkBuilder(NetworkConfig config = {});

  template <NeuronModel M>
  GroupId add_group(std::string name, std::size_t size, typename M::Params params = {}) {
    check_new_group(name, size);
    M::validate(params, "group '" + name + "'");
    auto group = std::make_unique<NeuronGroup<M>>(name, size, std::move(params));
    auto* raw = group.get();
    initialisers_.push_back([raw](std::uint64_t seed) { raw->initialise(seed); });
    return add_group_base(std::move(group));
  }

  ProjectionId connect(ProjectionSpec spec);
  // By group name; a missing group is a ConfigError naming the projection and the end.
  ProjectionId connect(std::string name, std::string_view pre, std::string_view post, Connectivity connectivity,
                       WeightInit weight = {}, std::uint32_t delay = 1, std::uint32_t receptor = 0);

  template <LearningRule R>
  void set_learning_rule(ProjectionId projection, typename R::Params params) {
    check_projection(projection);
    R::validate(params, "projection '" + projections_[projection].name + "' rule '" + std::string(R::kName) + "'");
    rules_[projection] = std::make_shared<LearningRuleHolder<R>>(std::move(params));
  }
  // Makes a projection static again (its rule, if any, is dropped).
  void clear_learning_rule(ProjectionId projection) {
    check_projection(projection);
    rules_.erase(projection);
  }

  ModulatorId add_modulator(std::string name);

  // Places a group's neurons starting on core `first_core` (cores fill in id order). Without
  // placement, groups fill cores in the order they were added, each core up to its capacity.
  void place(GroupId group, CoreId first_core);

  std::optional<GroupId> find_group(std::string_view name) const;
  const NetworkConfig& config() const { return config_; }
  // A group added so far, for wiring that configures it while connecting. Throws ConfigError if absent.
  GroupBase& group(GroupId id);

  // Validates and partitions. The builder is consumed: building twice aborts (runtime/check.h).
  Network build() &&;

 private:
  // The steps of build(), in order.
  struct Slice {  // neurons [begin, end) of a group, placed on a core
    GroupId group;
    std::uint32_t begin, end;
    CoreId core;
  };
  struct SynapseTally {
    std::vector<std::uint64_t> rows_per_core;
    std::vector<std::uint64_t> learned_rows_per_core;  // rows of projections with a learning rule
    std::vector<std::uint32_t> projections_per_core;   // projections with synapses on the core
    std::vector<std::uint64_t> synapses_per_core;
    std::vector<std::uint32_t> routes_per_neuron;  // by global neuron id
    std::vector<std::uint64_t> synapses_per_projection;
  };
  std::vector<Slice> place_groups() const;
  void lay_out_cores(Network& net, const std::vector<Slice>& slices) const;
  SynapseTally count_synapses(const Network& net) const;
  // What build() and a Simulator will allocate for this tally: per synapse 9 B (target, weight, delay) and
  // 8 B per learning-state value when any projection learns, per row 16 B (its route) and 16 B more for a
  // row of a projection that learns (its learned-row table entry), 24 B per projection on each core it
  // reaches (ProjectionRows), per neuron 21 B (core-local map, fan-out entry, spike flag), per compartment
  // (max_delay + 1) × receptors × 4 B of accumulators. Refused when over config_.memory_limit (or what
  // the machine has available).
  void check_memory_plan(const Network& net, const SynapseTally& tally) const;
  void reserve_cores(Network& net, const SynapseTally& tally) const;
  void fill_rows_and_routes(Network& net) const;
  static void complete_routes(Network& net);

  GroupId add_group_base(std::unique_ptr<GroupBase> group);
  void check_new_group(const std::string& name, std::size_t size) const;
  void check_projection(ProjectionId projection) const;

  NetworkConfig config_;
  std::vector<std::unique_ptr<GroupBase>> groups_;
  std::vector<std::function<void(std::uint64_t)>> initialisers_;
  std::vector<ProjectionSpec> projections_;
  std::map<ProjectionId, std::shared_ptr<const LearningRuleBase>> rules_;
  std::vector<std::string> modulators_;
  std::map<GroupId, CoreId> placement_;
  bool built_ = false;
};

}  // namespace ganglion::runtime
