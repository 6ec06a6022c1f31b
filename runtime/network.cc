#include "runtime/network.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>

#include "runtime/check.h"
#include "runtime/random.h"

namespace ganglion::runtime {
namespace {

std::string group_where(const std::string& name) { return "group '" + name + "'"; }
std::string projection_where(const std::string& name) { return "projection '" + name + "'"; }

// Calls emit(pre, post, weight, delay) for every synapse of a projection, pre-major with post
// ascending, the order that defines synapse ids. Deterministic: fixed-probability draws come from a
// counter stream per (projection, pre neuron).
template <class Emit>
void for_each_synapse(const ProjectionSpec& spec, ProjectionId id, std::size_t pre_size, std::size_t post_size,
                      std::uint64_t network_seed, Emit&& emit) {
  const bool same_group = spec.pre == spec.post;
  auto weight_of = [&](std::uint64_t synapse) {
    if (spec.weight.low == spec.weight.high) return spec.weight.low;
    const double u = random_uniform(network_seed, stream_id(RandomStream::kWeightInit, id), synapse);
    return static_cast<float>(spec.weight.low + (spec.weight.high - spec.weight.low) * u);
  };
  std::uint64_t synapse = 0;
  switch (spec.connectivity.kind) {
    case Connectivity::Kind::kAllToAll:
      for (std::uint32_t i = 0; i < pre_size; ++i) {
        for (std::uint32_t j = 0; j < post_size; ++j) {
          if (same_group && i == j && !spec.connectivity.allow_self) continue;
          emit(i, j, weight_of(synapse), spec.delay);
          ++synapse;
        }
      }
      break;
    case Connectivity::Kind::kOneToOne:
      for (std::uint32_t i = 0; i < pre_size; ++i) {
        emit(i, i, weight_of(synapse), spec.delay);
        ++synapse;
      }
      break;
    case Connectivity::Kind::kFixedProbability: {
      const double p = spec.connectivity.probability;
      if (p <= 0.0) break;
      const std::uint64_t seed = mix64(network_seed ^ mix64(spec.connectivity.seed));
      const double log_q = p < 1.0 ? std::log1p(-p) : 0.0;
      for (std::uint32_t i = 0; i < pre_size; ++i) {
        CounterRng rng(seed, stream_id(RandomStream::kConnectivity, (static_cast<std::uint64_t>(id) << 32) | i));
        // Geometric skipping: the gap to the next chosen target is Geometric(p).
        for (std::uint64_t j = 0;; ++j) {
          if (p < 1.0) {
            const double u = 1.0 - rng.uniform();  // (0, 1]
            j += static_cast<std::uint64_t>(std::floor(std::log(u) / log_q));
          }
          if (j >= post_size) break;
          if (same_group && i == j && !spec.connectivity.allow_self) continue;
          emit(i, static_cast<std::uint32_t>(j), weight_of(synapse), spec.delay);
          ++synapse;
        }
      }
      break;
    }
    case Connectivity::Kind::kList:
      for (const auto& s : spec.connectivity.list) {
        emit(s.pre, s.post, s.weight, s.delay);
        ++synapse;
      }
      break;
  }
}

}  // namespace

std::optional<GroupId> Network::find_group(std::string_view name) const {
  for (GroupId g = 0; g < groups_.size(); ++g) {
    if (groups_[g]->name() == name) return g;
  }
  return std::nullopt;
}

GroupId Network::group_id(std::string_view name) const {
  if (auto id = find_group(name)) return *id;
  throw ConfigError("network", "group", "no group named '" + std::string(name) + "'");
}

std::optional<ProjectionId> Network::find_projection(std::string_view name) const {
  for (ProjectionId p = 0; p < projections_.size(); ++p) {
    if (projections_[p].spec.name == name) return p;
  }
  return std::nullopt;
}

std::optional<ModulatorId> Network::find_modulator(std::string_view name) const {
  for (ModulatorId m = 0; m < modulator_names_.size(); ++m) {
    if (modulator_names_[m] == name) return m;
  }
  return std::nullopt;
}

CoreId Network::core_of(NeuronId id) const {
  auto it = std::upper_bound(core_first_.begin(), core_first_.end(), id);
  return static_cast<CoreId>(std::distance(core_first_.begin(), it) - 1);
}

const Core::ProjectionRows* Core::rows_holding(std::uint32_t row) const {
  auto it = std::upper_bound(projection_rows.begin(), projection_rows.end(), row,
                             [](std::uint32_t r, const ProjectionRows& rows) { return r < rows.end_row; });
  return it != projection_rows.end() && row >= it->first_row ? &*it : nullptr;
}

const Core::ProjectionRows* Core::rows_of(ProjectionId projection) const {
  auto it = std::lower_bound(projection_rows.begin(), projection_rows.end(), projection,
                             [](const ProjectionRows& rows, ProjectionId p) { return rows.projection < p; });
  return it != projection_rows.end() && it->projection == projection ? &*it : nullptr;
}

std::vector<Network::SynapseSlot> Network::synapse_slots(ProjectionId projection) const {
  std::vector<SynapseSlot> out(projections_.at(projection).synapse_count);
  for_each_row(projection, [&](const RowView& row) {
    for (std::uint32_t k = row.begin; k < row.end; ++k) out[row.first_synapse + (k - row.begin)] = {row.core, k};
  });
  return out;
}

std::vector<float> Network::weights(ProjectionId projection) const {
  const std::vector<SynapseSlot> slots = synapse_slots(projection);
  std::vector<float> out(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) out[s] = cores_[slots[s].core].weight[slots[s].index];
  return out;
}

namespace {

// The weights a projection may hold: finite, and inside its rule's clip range when the rule has one. The
// range is read once per projection (a virtual call), and a weight that fits costs two compares: a network
// build checks every synapse.
class WeightCheck {
 public:
  explicit WeightCheck(const Projection& p)
      : projection_(p), bounds_(p.rule ? p.rule->weight_bounds() : std::nullopt) {}
  bool fits(float w) const { return std::isfinite(w) && (!bounds_ || (w >= bounds_->low && w <= bounds_->high)); }
  // Why `w` does not fit; empty when it does.
  std::string problem(float w) const {
    if (fits(w)) return {};
    std::ostringstream out;
    out.precision(9);
    if (!std::isfinite(w)) {
      out << "weight " << w << " is not finite";
    } else {
      out << "weight " << w << " is outside rule '" << projection_.rule->name() << "''s clip range [" << bounds_->low
          << ", " << bounds_->high << "]";
    }
    return out.str();
  }

 private:
  const Projection& projection_;
  std::optional<WeightBounds> bounds_;
};

}  // namespace

std::string Network::weight_violation(CoreId core_id) const {
  const Core& core = cores_.at(core_id);
  for (const Core::ProjectionRows& rows : core.projection_rows) {
    const Projection& p = projections_[rows.projection];
    const WeightCheck check(p);
    for (std::uint32_t k = rows.first_synapse; k < rows.end_synapse; ++k) {
      if (check.fits(core.weight[k])) continue;
      // Only a refusal needs the synapse's id: find the row that holds it.
      std::uint32_t id = 0;
      for_each_row(rows.projection, [&](const RowView& row) {
        if (row.core == core_id && k >= row.begin && k < row.end) id = row.first_synapse + (k - row.begin);
      });
      return projection_where(p.spec.name) + " synapse " + std::to_string(id) + ": " + check.problem(core.weight[k]);
    }
  }
  return {};
}

void Network::set_weights(ProjectionId projection, const std::vector<float>& weights) {
  const auto& p = projections_.at(projection);
  if (weights.size() != p.synapse_count) {
    throw ConfigError(projection_where(p.spec.name), "weights",
                      "expected " + std::to_string(p.synapse_count) + " weights, got " +
                          std::to_string(weights.size()));
  }
  const WeightCheck check(p);
  for (std::size_t s = 0; s < weights.size(); ++s) {
    if (!check.fits(weights[s])) {
      throw ConfigError(projection_where(p.spec.name), "weights",
                        "synapse " + std::to_string(s) + ": " + check.problem(weights[s]));
    }
  }
  const std::vector<SynapseSlot> slots = synapse_slots(projection);
  for (std::size_t s = 0; s < slots.size(); ++s) cores_[slots[s].core].weight[slots[s].index] = weights[s];
}

float Network::weight(ProjectionId projection, std::uint32_t synapse) const {
  std::optional<float> found;
  for_each_row(projection, [&](const RowView& row) {
    if (synapse >= row.first_synapse && synapse - row.first_synapse < row.end - row.begin) {
      found = cores_[row.core].weight[row.begin + (synapse - row.first_synapse)];
    }
  });
  if (found) return *found;
  throw ConfigError(projection_where(projections_.at(projection).spec.name), "synapse",
                    "no synapse with id " + std::to_string(synapse));
}

std::vector<Network::SynapseEnds> Network::synapse_ends(ProjectionId projection) const {
  const auto& p = projections_.at(projection);
  std::vector<SynapseEnds> out(p.synapse_count);
  const NeuronId pre_first = groups_[p.spec.pre]->first_id();
  const NeuronId post_first = groups_[p.spec.post]->first_id();
  for_each_row(projection, [&](const RowView& row) {
    const Core& core = cores_[row.core];
    for (std::uint32_t k = row.begin; k < row.end; ++k) {
      out[row.first_synapse + (k - row.begin)] = {row.pre - pre_first, core.local_to_global[core.target[k]] - post_first};
    }
  });
  return out;
}

std::size_t Network::synapse_bytes() const {
  std::size_t bytes = 0;
  for (const Core& c : cores_) {
    bytes += c.target.size() * sizeof(std::uint32_t) + c.weight.size() * sizeof(float) + c.delay.size();
    bytes += c.projection_rows.size() * sizeof(Core::ProjectionRows) + c.learned_rows.size() * sizeof(Core::LearnedRow);
    bytes += c.fan_out.size() * sizeof(Core::FanOut) + c.routes.size() * sizeof(RowMessage);
  }
  return bytes;
}

RowMessage Network::row_message(CoreId core, std::uint32_t row) const {
  if (core >= cores_.size() || row >= cores_[core].rows()) {
    throw ConfigError("core " + std::to_string(core), "row", "no row " + std::to_string(row));
  }
  // Every row has exactly one route, from its presynaptic neuron's core.
  for (const Core& source : cores_) {
    for (const RowMessage& route : source.routes) {
      if (route.core == core && route.row == row) return route;
    }
  }
  invariant_failure("Network::row_message", "a row of a built network has no route");
}

std::uint64_t Network::synapse_count() const {
  std::uint64_t n = 0;
  for (const Core& c : cores_) n += c.synapses();
  return n;
}

NetworkBuilder::NetworkBuilder(NetworkConfig config) : config_(config) {
  if (config_.max_delay < 1 || config_.max_delay > 255) {
    throw ConfigError("network", "max_delay", "must be in [1, 255], got " + std::to_string(config_.max_delay));
  }
  if (config_.mesh_width < 1) throw ConfigError("network", "mesh_width", "must be at least 1");
}

void NetworkBuilder::check_new_group(const std::string& name, std::size_t size) const {
  if (name.empty()) throw ConfigError("group #" + std::to_string(groups_.size()), "name", "must not be empty");
  if (find_group(name)) throw ConfigError(group_where(name), "name", "a group with this name already exists");
  if (size == 0) throw ConfigError(group_where(name), "size", "must be at least 1");
  std::size_t total = size;
  for (const auto& g : groups_) total += g->size();
  if (size > std::numeric_limits<std::uint32_t>::max() || total > std::numeric_limits<std::uint32_t>::max()) {
    throw ConfigError(group_where(name), "size",
                      std::to_string(size) + " neurons would take the network past 2^32 - 1 neurons");
  }
}

GroupId NetworkBuilder::add_group_base(std::unique_ptr<GroupBase> group) {
  std::size_t first = 0;
  for (const auto& g : groups_) first += g->size();
  group->first_id_ = static_cast<NeuronId>(first);
  groups_.push_back(std::move(group));
  return static_cast<GroupId>(groups_.size() - 1);
}

std::optional<GroupId> NetworkBuilder::find_group(std::string_view name) const {
  for (GroupId g = 0; g < groups_.size(); ++g) {
    if (groups_[g]->name() == name) return g;
  }
  return std::nullopt;
}

GroupBase& NetworkBuilder::group(GroupId id) {
  if (id >= groups_.size()) throw ConfigError("network", "group", "no group with id " + std::to_string(id));
  return *groups_[id];
}

void NetworkBuilder::check_projection(ProjectionId projection) const {
  if (projection >= projections_.size()) {
    throw ConfigError("network", "projection", "no projection with id " + std::to_string(projection));
  }
}

ProjectionId NetworkBuilder::connect(ProjectionSpec spec) {
  const std::string where = projection_where(spec.name);
  if (spec.name.empty()) throw ConfigError("projection #" + std::to_string(projections_.size()), "name", "must not be empty");
  for (const auto& p : projections_) {
    if (p.name == spec.name) throw ConfigError(where, "name", "a projection with this name already exists");
  }
  if (spec.pre >= groups_.size()) throw ConfigError(where, "pre", "no group with id " + std::to_string(spec.pre));
  if (spec.post >= groups_.size()) throw ConfigError(where, "post", "no group with id " + std::to_string(spec.post));
  const auto& pre = *groups_[spec.pre];
  const auto& post = *groups_[spec.post];
  if (spec.receptor >= post.receptors()) {
    throw ConfigError(where, "receptor",
                      std::to_string(spec.receptor) + " is out of range: model '" + std::string(post.model()) +
                          "' of group '" + post.name() + "' has " + std::to_string(post.receptors()) + " receptor(s)");
  }
  if (spec.receptor > kMaxReceptor) {
    throw ConfigError(where, "receptor",
                      std::to_string(spec.receptor) + " is out of range [0, " + std::to_string(kMaxReceptor) + "]");
  }
  if (!std::isfinite(spec.weight.low) || !std::isfinite(spec.weight.high) || spec.weight.low > spec.weight.high) {
    throw ConfigError(where, "weight", "needs finite bounds with low <= high");
  }
  auto check_delay = [&](std::uint32_t d, const std::string& field) {
    if (d < 1 || d > config_.max_delay) {
      throw ConfigError(where, field,
                        std::to_string(d) + " is out of range [1, " + std::to_string(config_.max_delay) + "]");
    }
  };
  const double n_pre = static_cast<double>(pre.size());
  const double n_post = static_cast<double>(post.size());
  double expected = 0.0;
  switch (spec.connectivity.kind) {
    case Connectivity::Kind::kAllToAll:
      check_delay(spec.delay, "delay");
      expected = n_pre * n_post;
      break;
    case Connectivity::Kind::kOneToOne:
      check_delay(spec.delay, "delay");
      if (pre.size() != post.size()) {
        throw ConfigError(where, "connectivity",
                          "one-to-one needs equal sizes, got " + std::to_string(pre.size()) + " and " +
                              std::to_string(post.size()));
      }
      expected = n_pre;
      break;
    case Connectivity::Kind::kFixedProbability: {
      check_delay(spec.delay, "delay");
      const double p = spec.connectivity.probability;
      if (!(p >= 0.0 && p <= 1.0)) {
        throw ConfigError(where, "probability", "must be in [0, 1], got " + std::to_string(p));
      }
      expected = p * n_pre * n_post;
      break;
    }
    case Connectivity::Kind::kList: {
      auto& list = spec.connectivity.list;
      for (std::size_t k = 0; k < list.size(); ++k) {
        const auto& s = list[k];
        const std::string at = "synapses[" + std::to_string(k) + "]";
        if (s.pre >= pre.size()) {
          throw ConfigError(where, at + ".pre",
                            std::to_string(s.pre) + " is out of range for group '" + pre.name() + "' of size " +
                                std::to_string(pre.size()));
        }
        if (s.post >= post.size()) {
          throw ConfigError(where, at + ".post",
                            std::to_string(s.post) + " is out of range for group '" + post.name() + "' of size " +
                                std::to_string(post.size()));
        }
        if (!std::isfinite(s.weight)) throw ConfigError(where, at + ".weight", "must be finite");
        check_delay(s.delay, at + ".delay");
      }
      // Synapse ids follow (pre, post) order, whatever order the list came in; equal pairs keep their order.
      // (A sort of indices, not std::stable_sort: GCC 12's stable_sort frees its temporary buffer in a way that
      // AddressSanitizer reports as an operator new / free mismatch.)
      {
        std::vector<std::size_t> order(list.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
          return std::tie(list[a].pre, list[a].post, a) < std::tie(list[b].pre, list[b].post, b);
        });
        std::vector<Connectivity::Synapse> sorted;
        sorted.reserve(list.size());
        for (std::size_t k : order) sorted.push_back(list[k]);
        list = std::move(sorted);
      }
      expected = static_cast<double>(list.size());
      break;
    }
  }
  if (expected > static_cast<double>(config_.max_synapses)) {
    throw ConfigError(where, "connectivity",
                      "would create about " + std::to_string(static_cast<std::uint64_t>(expected)) +
                          " synapses, more than the limit of " + std::to_string(config_.max_synapses));
  }
  projections_.push_back(std::move(spec));
  return static_cast<ProjectionId>(projections_.size() - 1);
}

ProjectionId NetworkBuilder::connect(std::string name, std::string_view pre, std::string_view post,
                                     Connectivity connectivity, WeightInit weight, std::uint32_t delay,
                                     std::uint32_t receptor) {
  const std::string where = projection_where(name);
  const auto pre_id = find_group(pre);
  if (!pre_id) throw ConfigError(where, "pre", "no group named '" + std::string(pre) + "'");
  const auto post_id = find_group(post);
  if (!post_id) throw ConfigError(where, "post", "no group named '" + std::string(post) + "'");
  return connect(ProjectionSpec{std::move(name), *pre_id, *post_id, std::move(connectivity), weight, delay, receptor});
}

ModulatorId NetworkBuilder::add_modulator(std::string name) {
  for (const auto& m : modulators_) {
    if (m == name) throw ConfigError("modulator '" + name + "'", "name", "a modulator with this name already exists");
  }
  modulators_.push_back(std::move(name));
  return static_cast<ModulatorId>(modulators_.size() - 1);
}

void NetworkBuilder::place(GroupId group, CoreId first_core) {
  if (group >= groups_.size()) throw ConfigError("placement", "group", "no group with id " + std::to_string(group));
  placement_[group] = first_core;
}

Network NetworkBuilder::build() && {
  GANGLION_CHECK(!built_, "NetworkBuilder::build() called twice");
  built_ = true;
  Network net;
  net.config_ = config_;
  lay_out_cores(net, place_groups());
  const SynapseTally tally = count_synapses(net);
  check_memory_plan(net, tally);
  reserve_cores(net, tally);
  fill_rows_and_routes(net);
  net.projections_.reserve(projections_.size());
  for (ProjectionId p = 0; p < projections_.size(); ++p) {
    auto it = rules_.find(p);
    net.projections_.push_back(
        Projection{projections_[p], tally.synapses_per_projection[p], it == rules_.end() ? nullptr : it->second});
  }
  complete_routes(net);
  net.groups_ = std::move(groups_);
  // A plastic projection's initial weights must lie in its rule's clip range: a checkpoint is checked
  // against the same range, so every state a run can reach is one it can resume from.
  for (CoreId c = 0; c < net.cores_.size(); ++c) {
    if (std::string problem = net.weight_violation(c); !problem.empty()) throw ConfigError("network build: " + problem);
  }
  net.modulator_names_ = modulators_;
  for (auto& init : initialisers_) init(config_.seed);
  net.built_ = true;
  return net;
}

// Groups in order; a placed group starts its own core and must fit in it, the others fill cores up to
// their capacity, splitting where a core is full.
std::vector<NetworkBuilder::Slice> NetworkBuilder::place_groups() const {
  const std::uint32_t capacity = config_.limits.compartments;
  std::vector<Slice> slices;
  CoreId core = 0;
  std::uint32_t fill = 0;
  bool core_used = false;
  for (GroupId g = 0; g < groups_.size(); ++g) {
    const auto& group = *groups_[g];
    const auto size = static_cast<std::uint32_t>(group.size());
    if (auto it = placement_.find(g); it != placement_.end()) {
      const CoreId target = it->second;
      if (core_used && target < core) {
        throw ConfigError(group_where(group.name()), "core",
                          "placement on core " + std::to_string(target) +
                              " would break id order: earlier groups already occupy core " + std::to_string(core));
      }
      if (target != core || !core_used) {
        core = target;
        fill = 0;
      }
      if (capacity != 0 && fill + size > capacity) {
        throw ConfigError("core " + std::to_string(core), "compartments",
                          "group '" + group.name() + "' needs " + std::to_string(size) + " compartments, but core " +
                              std::to_string(core) + " has " + std::to_string(capacity - fill) + " of " +
                              std::to_string(capacity) + " left");
      }
      slices.push_back({g, 0, size, core});
      fill += size;
      core_used = true;
      continue;
    }
    std::uint32_t begin = 0;
    while (begin < size) {
      if (capacity != 0 && fill == capacity) {
        ++core;
        fill = 0;
      }
      const std::uint32_t room = capacity == 0 ? size - begin : std::min(capacity - fill, size - begin);
      slices.push_back({g, begin, begin + room, core});
      begin += room;
      fill += room;
      core_used = true;
    }
  }
  return slices;
}

// Creates the cores the slices need, with their mesh positions, segments and global id ranges.
void NetworkBuilder::lay_out_cores(Network& net, const std::vector<Slice>& slices) const {
  const CoreId core_count = slices.empty() ? 0 : slices.back().core + 1;
  if (core_count > kMaxCores) {
    throw ConfigError("network", "cores",
                      std::to_string(core_count) + " cores exceed the limit of " + std::to_string(kMaxCores));
  }
  net.cores_.resize(core_count);
  for (CoreId c = 0; c < core_count; ++c) {
    net.cores_[c].id = c;
    net.cores_[c].x = c % config_.mesh_width;
    net.cores_[c].y = c / config_.mesh_width;
  }
  for (const Slice& s : slices) {
    Core& c = net.cores_[s.core];
    GroupBase* group = groups_[s.group].get();
    if (c.segments.empty()) c.first_global = group->first_id() + s.begin;
    c.segments.push_back({group, s.begin, s.end, c.local_count});
    for (std::uint32_t i = s.begin; i < s.end; ++i) c.local_to_global.push_back(group->first_id() + i);
    c.local_count += s.end - s.begin;
    c.receptors = std::max<std::uint32_t>(c.receptors, static_cast<std::uint32_t>(group->receptors()));
  }
  // Empty cores (skipped by placement) still own an empty id range.
  NeuronId next_first = 0;
  for (CoreId c = 0; c < core_count; ++c) {
    Core& k = net.cores_[c];
    if (k.segments.empty()) k.first_global = next_first;
    next_first = k.first_global + k.local_count;
    net.core_first_.push_back(k.first_global);
  }
  for (const auto& g : groups_) net.neuron_count_ += g->size();
}

// First pass over every projection's synapses: rows and synapses per core, routes per source neuron.
NetworkBuilder::SynapseTally NetworkBuilder::count_synapses(const Network& net) const {
  const std::size_t core_count = net.cores_.size();
  SynapseTally tally{std::vector<std::uint64_t>(core_count, 0), std::vector<std::uint64_t>(core_count, 0),
                     std::vector<std::uint32_t>(core_count, 0), std::vector<std::uint64_t>(core_count, 0),
                     std::vector<std::uint32_t>(net.neuron_count_, 0),
                     std::vector<std::uint64_t>(projections_.size(), 0)};
  // Per core: the last projection with synapses there.
  std::vector<std::int64_t> last_projection(core_count, -1);
  for (ProjectionId p = 0; p < projections_.size(); ++p) {
    const auto& spec = projections_[p];
    const bool learns = rules_.contains(p);
    const NeuronId pre_first = groups_[spec.pre]->first_id();
    const NeuronId post_first = groups_[spec.post]->first_id();
    std::int64_t last_pre = -1;
    CoreId last_core = 0;
    for_each_synapse(spec, p, groups_[spec.pre]->size(), groups_[spec.post]->size(), config_.seed,
                     [&](std::uint32_t i, std::uint32_t j, float, std::uint32_t) {
                       const CoreId c = net.core_of(post_first + j);
                       if (static_cast<std::int64_t>(i) != last_pre || c != last_core) {
                         ++tally.rows_per_core[c];
                         if (learns) ++tally.learned_rows_per_core[c];
                         if (last_projection[c] != p) {
                           ++tally.projections_per_core[c];
                           last_projection[c] = p;
                         }
                         ++tally.routes_per_neuron[pre_first + i];
                         last_pre = i;
                         last_core = c;
                       }
                       ++tally.synapses_per_core[c];
                       ++tally.synapses_per_projection[p];
                     });
    if (tally.synapses_per_projection[p] > std::numeric_limits<std::uint32_t>::max()) {
      throw ConfigError(projection_where(spec.name), "connectivity", "more than 2^32 - 1 synapses");
    }
  }
  return tally;
}

void NetworkBuilder::check_memory_plan(const Network& net, const SynapseTally& tally) const {
  std::uint64_t synapses = 0, rows = 0, learned_rows = 0, projection_rows = 0, accumulators = 0;
  for (auto n : tally.synapses_per_core) synapses += n;
  for (auto n : tally.rows_per_core) rows += n;
  for (auto n : tally.learned_rows_per_core) learned_rows += n;
  for (auto n : tally.projections_per_core) projection_rows += n;
  for (const Core& c : net.cores_) accumulators += std::uint64_t{c.local_count} * c.receptors;
  std::uint64_t learning_values = 0;
  for (const auto& [projection, rule] : rules_) {
    learning_values = std::max<std::uint64_t>(learning_values, rule->synapse_state_size());
  }
  const double planned = 9.0 * static_cast<double>(synapses) +
                         8.0 * static_cast<double>(learning_values) * static_cast<double>(synapses) +
                         16.0 * static_cast<double>(rows) + 16.0 * static_cast<double>(learned_rows) +
                         24.0 * static_cast<double>(projection_rows) + 21.0 * static_cast<double>(net.neuron_count_) +
                         4.0 * (config_.max_delay + 1.0) * static_cast<double>(accumulators);
  const std::uint64_t limit = config_.memory_limit != 0 ? config_.memory_limit : available_memory_bytes();
  if (limit != 0 && planned > static_cast<double>(limit)) {
    const auto need = static_cast<std::uint64_t>(planned);
    throw ConfigError("network", "memory",
                      "building and running it needs about " + format_bytes(need) + " (" +
                          std::to_string(net.neuron_count_) + " neurons, " + std::to_string(synapses) + " synapses, " +
                          std::to_string(config_.max_delay + 1) + " delay slots) beyond its groups' state, more than the " +
                          format_bytes(limit) +
                          (config_.memory_limit != 0 ? " allowed" : " this machine has available"));
  }
}

// Checks the synapse, fan-in and fan-out limits, and sizes every core's storage to the tally, so the
// second pass only appends within capacity.
void NetworkBuilder::reserve_cores(Network& net, const SynapseTally& tally) const {
  std::uint64_t total_synapses = 0;
  for (auto n : tally.synapses_per_core) total_synapses += n;
  if (total_synapses > config_.max_synapses) {
    throw ConfigError("network", "synapses",
                      std::to_string(total_synapses) + " synapses exceed the limit of " +
                          std::to_string(config_.max_synapses));
  }
  const std::size_t core_count = net.cores_.size();
  for (CoreId c = 0; c < core_count; ++c) {
    Core& k = net.cores_[c];
    if (config_.limits.fan_in != 0 && tally.rows_per_core[c] > config_.limits.fan_in) {
      throw ConfigError("core " + std::to_string(c), "fan_in",
                        std::to_string(tally.rows_per_core[c]) + " incoming axons exceed the limit of " +
                            std::to_string(config_.limits.fan_in));
    }
    std::uint64_t routes = 0;
    for (NeuronId n = k.first_global; n < k.first_global + k.local_count; ++n) routes += tally.routes_per_neuron[n];
    if (config_.limits.fan_out != 0 && routes > config_.limits.fan_out) {
      throw ConfigError("core " + std::to_string(c), "fan_out",
                        std::to_string(routes) + " outgoing routes exceed the limit of " +
                            std::to_string(config_.limits.fan_out));
    }
    k.projection_rows.reserve(tally.projections_per_core[c]);
    k.learned_rows.reserve(tally.learned_rows_per_core[c]);
    k.target.reserve(tally.synapses_per_core[c]);
    k.weight.reserve(tally.synapses_per_core[c]);
    k.delay.reserve(tally.synapses_per_core[c]);
    k.fan_out.assign(k.local_count + 1, Core::FanOut{});
    for (std::uint32_t i = 0; i < k.local_count; ++i) {
      k.fan_out[i + 1].begin = k.fan_out[i].begin + tally.routes_per_neuron[k.first_global + i];
    }
    k.routes.assign(k.fan_out.back().begin, RowMessage{});
    k.routes_to_core.assign(core_count, 0);
  }
}

// Second pass: appends every synapse to its row on the target's core, and gives each row its route from
// its presynaptic neuron (the whole row message), its core's ProjectionRows entry and, when the
// projection learns, its learned-row table entry.
void NetworkBuilder::fill_rows_and_routes(Network& net) const {
  std::vector<std::uint32_t> route_cursor(net.neuron_count_, 0);
  for (ProjectionId p = 0; p < projections_.size(); ++p) {
    const auto& spec = projections_[p];
    const bool learns = rules_.contains(p);
    const NeuronId pre_first = groups_[spec.pre]->first_id();
    const NeuronId post_first = groups_[spec.post]->first_id();
    std::int64_t last_pre = -1;
    CoreId last_core = 0;
    std::uint32_t synapse = 0;
    RowMessage* open_route = nullptr;  // the row being filled; routes never reallocate after reserve_cores()
    for_each_synapse(spec, p, groups_[spec.pre]->size(), groups_[spec.post]->size(), config_.seed,
                     [&](std::uint32_t i, std::uint32_t j, float w, std::uint32_t d) {
                       const NeuronId post_global = post_first + j;
                       const CoreId c = net.core_of(post_global);
                       Core& k = net.cores_[c];
                       const auto begin = static_cast<std::uint32_t>(k.target.size());
                       if (static_cast<std::int64_t>(i) != last_pre || c != last_core) {
                         const auto row = static_cast<std::uint32_t>(k.rows());
                         if (k.projection_rows.empty() || k.projection_rows.back().projection != p) {
                           k.projection_rows.push_back(
                               {p, row, row, begin, begin, static_cast<std::uint32_t>(k.learned_rows.size())});
                         }
                         k.projection_rows.back().end_row = row + 1;
                         const NeuronId pre_global = pre_first + i;
                         if (learns) k.learned_rows.push_back({begin, begin, pre_global, synapse});
                         Core& source = net.cores_[net.core_of(pre_global)];
                         const std::uint32_t local = pre_global - source.first_global;
                         open_route = &source.routes[source.fan_out[local].begin + route_cursor[pre_global]++];
                         *open_route = {row, begin, begin, static_cast<std::uint16_t>(c),
                                        static_cast<std::uint8_t>(spec.receptor), static_cast<std::uint8_t>(learns)};
                         ++source.routes_to_core[c];
                         last_pre = i;
                         last_core = c;
                       }
                       k.target.push_back(post_global - k.first_global);
                       k.weight.push_back(w);
                       k.delay.push_back(static_cast<std::uint8_t>(d));
                       // The open row is the last of its core.
                       open_route->end = begin + 1;
                       k.projection_rows.back().end_synapse = begin + 1;
                       if (learns) k.learned_rows.back().end = begin + 1;
                       ++synapse;
                     });
  }
}

// Counts what a spike of each neuron costs the mesh: one routed message per other core it reaches, and hops.
void NetworkBuilder::complete_routes(Network& net) {
  // Per destination core: the last neuron routed to it.
  std::vector<std::uint32_t> reached(net.cores_.size(), ~0U);
  for (Core& source : net.cores_) {
    for (std::uint32_t i = 0; i < source.local_count; ++i) {
      Core::FanOut& fan = source.fan_out[i];
      for (std::uint32_t k = fan.begin; k < source.fan_out[i + 1].begin; ++k) {
        const RowMessage& route = source.routes[k];
        const NeuronId neuron = source.first_global + i;
        if (route.core == source.id || reached[route.core] == neuron) continue;
        reached[route.core] = neuron;
        const Core& dest = net.cores_[route.core];
        ++fan.routed_messages;
        fan.hops_east_west += dest.x > source.x ? dest.x - source.x : source.x - dest.x;
        fan.hops_north_south += dest.y > source.y ? dest.y - source.y : source.y - dest.y;
      }
    }
  }
}

std::uint64_t available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {  // "MemAvailable:   12345678 kB" (some lines have no unit)
    unsigned long long kib = 0;
    if (std::sscanf(line.c_str(), "MemAvailable: %llu kB", &kib) == 1) return std::uint64_t{kib} * 1024;
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page_size > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size) : 0;
}

std::string format_bytes(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (value >= 1024.0 && unit + 1 < std::size(kUnits)) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  if (unit == 0) {
    std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(text, sizeof text, "%.1f %s", value, kUnits[unit]);
  }
  return text;
}

}  // namespace ganglion::runtime
