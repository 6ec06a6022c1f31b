#include "runtime/workload_metrics.h"

#include <cstdio>
#include <vector>

#include "runtime/energy_report.h"

namespace ganglion::runtime {
namespace {

class StateBytes final : public FieldVisitor {
 public:
  std::uint64_t bytes = 0;
  void field(std::string_view, std::vector<float>& v) override { bytes += v.size() * sizeof(float); }
  void field(std::string_view, std::vector<double>& v) override { bytes += v.size() * sizeof(double); }
  void field(std::string_view, std::vector<std::int32_t>& v) override { bytes += v.size() * sizeof(std::int32_t); }
  void field(std::string_view, std::vector<std::uint8_t>& v) override { bytes += v.size(); }
};

std::uint64_t group_state_bytes(GroupBase& group) {
  StateBytes visitor;
  group.visit_state(visitor);
  return visitor.bytes;
}

// 1 − part / whole, or `empty` when there is no whole.
double sparsity(std::uint64_t part, std::uint64_t whole, double empty) {
  return whole > 0 ? 1.0 - static_cast<double>(part) / static_cast<double>(whole) : empty;
}

// Bytes of a synapse (Network::synapse_bytes counts the same arrays).
constexpr std::uint64_t kSynapseBytes = sizeof(std::uint32_t) + sizeof(float) + sizeof(std::uint8_t);

std::string bytes_text(std::uint64_t bytes) {
  if (bytes < 1000) return std::to_string(bytes) + " B";
  return std::to_string(bytes) + " B (" + format_si(static_cast<double>(bytes), "B") + ")";
}

std::string six_decimals(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", value);
  return buffer;
}

nlohmann::json synaptic_operations_json(const SynapticOperations& ops) {
  return {{"Dense", ops.dense},
          {"Effective_MACs", ops.effective_macs},
          {"Effective_ACs", ops.effective_acs},
          {"delivered", ops.delivered}};
}

}  // namespace

SynapticOperationObserver::SynapticOperationObserver(Simulator& simulator)
    : simulator_(simulator),
      network_(simulator.network()),
      delivered_(network_.neuron_count(), 0),
      plastic_effective_(network_.projections().size(), 0) {
  plastic_begin_.assign(network_.neuron_count() + 1, 0);
  for (const Core& core : network_.cores()) {
    for (std::uint32_t local = 0; local < core.local_count; ++local) {
      const NeuronId neuron = core.first_global + local;
      for (std::uint32_t r = core.fan_out[local].begin; r < core.fan_out[local + 1].begin; ++r) {
        const RowMessage& m = core.routes[r];
        // Another rank's core learns weights this rank does not see: its owner counts the row.
        if (m.plastic == 0 || !simulator.simulates(m.core)) continue;
        plastic_rows_.push_back({m.core, m.begin, m.end, network_.cores()[m.core].rows_holding(m.row)->projection});
        ++plastic_begin_[neuron + 1];
      }
    }
  }
  // Cores hold ascending id ranges, so the rows above are in neuron order: the counts become offsets.
  for (std::size_t n = 0; n < network_.neuron_count(); ++n) plastic_begin_[n + 1] += plastic_begin_[n];
  previous_.reserve(network_.neuron_count());
  simulator.add_output_hook([this](IoPhase& io) { on_io(io); });
}

void SynapticOperationObserver::on_io(IoPhase& io) {
  const std::vector<Core>& cores = network_.cores();
  for (const NeuronId n : previous_) {
    ++delivered_[n];
    for (std::uint32_t r = plastic_begin_[n]; r < plastic_begin_[n + 1]; ++r) {
      const PlasticRow& row = plastic_rows_[r];
      const std::vector<float>& weights = cores[row.core].weight;
      std::uint64_t nonzero = 0;
      for (std::uint32_t k = row.begin; k < row.end; ++k) nonzero += weights[k] != 0.0f ? 1 : 0;
      plastic_effective_[row.projection] += nonzero;
    }
  }
  previous_.assign(io.spikes().begin(), io.spikes().end());
}

void SynapticOperationObserver::combine_ranks() { simulator_.sum_over_ranks(plastic_effective_); }

void SynapticOperationObserver::save(CheckpointWriter& out) const {
  std::vector<std::uint64_t> plastic = plastic_effective_;
  simulator_.sum_over_ranks(plastic);
  out.vector(delivered_);
  out.vector(plastic);
  out.vector(previous_);
  out.u64(network_.group_count());
  for (GroupId g = 0; g < network_.group_count(); ++g) {
    const GroupActivity now = simulator_.group_activity(g);
    const GroupActivity before = carried_activity(g);
    out.u64(now.spikes + before.spikes);
    out.u64(now.updates_active + before.updates_active);
    out.u64(now.updates_inactive + before.updates_inactive);
  }
}

void SynapticOperationObserver::restore(CheckpointReader& in) {
  std::vector<std::uint64_t> delivered(delivered_.size()), plastic(plastic_effective_.size());
  in.vector_exact(delivered, "metrics.delivered");
  in.vector_exact(plastic, "metrics.plastic_effective");
  std::vector<NeuronId> previous;
  in.vector_bounded(previous, network_.neuron_count(), "metrics.last_spikes");
  for (std::size_t k = 0; k < previous.size(); ++k) {
    if (previous[k] >= network_.neuron_count() || (k > 0 && previous[k] <= previous[k - 1])) {
      in.fail("metrics.last_spikes", "spike " + std::to_string(k) + " names neuron " + std::to_string(previous[k]) +
                                         ", out of order or outside the " + std::to_string(network_.neuron_count()) +
                                         " neurons");
    }
  }
  const std::uint64_t groups = in.u64();
  if (groups != network_.group_count()) {
    in.fail("metrics.groups", std::to_string(groups) + " stored, the network has " +
                                  std::to_string(network_.group_count()));
  }
  std::vector<GroupActivity> carried(groups);
  for (GroupActivity& a : carried) {
    a.spikes = in.u64();
    a.updates_active = in.u64();
    a.updates_inactive = in.u64();
  }
  delivered_ = std::move(delivered);
  plastic_effective_ = simulator_.simulates(0) ? std::move(plastic)
                                                          : std::vector<std::uint64_t>(plastic_effective_.size(), 0);
  previous_ = std::move(previous);
  carried_activity_ = std::move(carried);
}

SynapticOperations& SynapticOperations::operator+=(const SynapticOperations& o) {
  dense += o.dense;
  effective_macs += o.effective_macs;
  effective_acs += o.effective_acs;
  delivered += o.delivered;
  return *this;
}

std::uint64_t neuron_state_bytes(Network& network) {
  std::uint64_t bytes = 0;
  for (GroupId g = 0; g < network.group_count(); ++g) bytes += group_state_bytes(network.group(g));
  return bytes;
}

WorkloadMetrics workload_metrics(Network& network, const Simulator& simulator,
                                 const SynapticOperationObserver& observer, const Registry& registry) {
  WorkloadMetrics m;
  const Counts counts = simulator.counts();
  m.neurons = network.neuron_count();
  m.synapses = network.synapse_count();
  m.ticks = counts.ticks;

  std::uint64_t activations = 0, active_spikes = 0;
  for (GroupId g = 0; g < network.group_count(); ++g) {
    GroupBase& group = network.group(g);
    GroupActivity activity = simulator.group_activity(g);
    const GroupActivity carried = observer.carried_activity(g);
    activity.spikes += carried.spikes;
    activity.updates_active += carried.updates_active;
    activity.updates_inactive += carried.updates_inactive;
    GroupMetrics gm;
    gm.name = group.name();
    gm.model = std::string(group.model());
    gm.input = registry.find_generator(gm.model) != nullptr;
    gm.neurons = group.size();
    gm.spikes = activity.spikes;
    gm.activation_sparsity = sparsity(gm.spikes, gm.neurons * m.ticks, 0.0);
    gm.membrane_updates = gm.input ? 0 : activity.updates_active;
    gm.footprint_bytes = group_state_bytes(group);
    if (!gm.input) {
      activations += gm.neurons * m.ticks;
      active_spikes += gm.spikes;
      m.membrane_updates += gm.membrane_updates;
    }
    m.neuron_state_bytes += gm.footprint_bytes;
    m.groups.push_back(std::move(gm));
  }
  m.activation_sparsity = sparsity(active_spikes, activations, 0.0);

  const std::vector<std::uint64_t>& delivered = observer.delivered_spikes();
  std::uint64_t nonzero_weights = 0;
  for (ProjectionId p = 0; p < network.projections().size(); ++p) {
    const Projection& projection = network.projections()[p];
    const GroupBase& pre = network.group(projection.spec.pre);
    const GroupBase& post = network.group(projection.spec.post);
    ProjectionMetrics pm;
    pm.name = projection.spec.name;
    pm.pre = pre.name();
    pm.post = post.name();
    pm.plastic = projection.rule != nullptr;
    pm.synapses = projection.synapse_count;
    pm.dense_weights = static_cast<std::uint64_t>(pre.size()) * post.size();
    const std::vector<float> weights = network.weights(p);
    const std::vector<Network::SynapseEnds> ends = network.synapse_ends(p);
    std::uint64_t static_effective = 0;
    for (std::size_t s = 0; s < weights.size(); ++s) {
      const std::uint64_t spikes = delivered[pre.first_id() + ends[s].pre];
      pm.synaptic_operations.delivered += spikes;
      if (weights[s] != 0.0f) {
        ++pm.nonzero_weights;
        static_effective += spikes;
      }
    }
    pm.synaptic_operations.dense = m.ticks * pm.dense_weights;
    pm.synaptic_operations.effective_acs = pm.plastic ? observer.plastic_effective_operations()[p] : static_effective;
    pm.connection_sparsity = sparsity(pm.nonzero_weights, pm.dense_weights, 0.0);
    pm.footprint_bytes = pm.synapses * kSynapseBytes;
    m.possible_synapses += pm.dense_weights;
    nonzero_weights += pm.nonzero_weights;
    m.synaptic_operations += pm.synaptic_operations;
    m.projections.push_back(std::move(pm));
  }
  m.connection_sparsity = sparsity(nonzero_weights, m.possible_synapses, 0.0);
  // Rows (their ProjectionRows entries and learned-row tables) and routes, by the projection of the row
  // they feed.
  for (const Core& core : network.cores()) {
    for (const Core::ProjectionRows& rows : core.projection_rows) {
      const bool learns = network.projections()[rows.projection].rule != nullptr;
      m.projections[rows.projection].footprint_bytes +=
          sizeof(Core::ProjectionRows) + (learns ? (rows.end_row - rows.first_row) * sizeof(Core::LearnedRow) : 0);
    }
    for (const RowMessage& route : core.routes) {
      m.projections[network.cores()[route.core].rows_holding(route.row)->projection].footprint_bytes += sizeof(RowMessage);
    }
    m.routing_bytes += core.fan_out.size() * sizeof(Core::FanOut);
  }
  m.synapse_bytes = network.synapse_bytes();
  m.footprint_bytes = m.synapse_bytes + m.neuron_state_bytes;
  return m;
}

nlohmann::json workload_metrics_json(const WorkloadMetrics& m) {
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupMetrics& g : m.groups) {
    groups.push_back({{"name", g.name},
                      {"model", g.model},
                      {"input", g.input},
                      {"neurons", g.neurons},
                      {"spikes", g.spikes},
                      {"activation_sparsity", g.activation_sparsity},
                      {"membrane_updates", g.membrane_updates},
                      {"footprint_bytes", g.footprint_bytes}});
  }
  nlohmann::json projections = nlohmann::json::array();
  for (const ProjectionMetrics& p : m.projections) {
    projections.push_back({{"name", p.name},
                           {"pre", p.pre},
                           {"post", p.post},
                           {"plastic", p.plastic},
                           {"synapses", p.synapses},
                           {"dense_weights", p.dense_weights},
                           {"nonzero_weights", p.nonzero_weights},
                           {"connection_sparsity", p.connection_sparsity},
                           {"synaptic_operations", synaptic_operations_json(p.synaptic_operations)},
                           {"footprint_bytes", p.footprint_bytes}});
  }
  return {{"neurons", m.neurons},
          {"synapses", m.synapses},
          {"possible_synapses", m.possible_synapses},
          {"ticks", m.ticks},
          {"synaptic_operations", synaptic_operations_json(m.synaptic_operations)},
          {"activation_sparsity", m.activation_sparsity},
          {"membrane_updates", m.membrane_updates},
          {"connection_sparsity", m.connection_sparsity},
          {"footprint_bytes", m.footprint_bytes},
          {"synapse_bytes", m.synapse_bytes},
          {"neuron_state_bytes", m.neuron_state_bytes},
          {"routing_bytes", m.routing_bytes},
          {"groups", std::move(groups)},
          {"projections", std::move(projections)}};
}

std::string format_workload_metrics(const WorkloadMetrics& m) {
  const SynapticOperations& ops = m.synaptic_operations;
  std::string out = "workload metrics (NeuroBench's, docs/energy.md)\n";
  out += "  neurons                " + std::to_string(m.neurons) + "\n";
  out += "  synapses               " + std::to_string(m.synapses) + " of " + std::to_string(m.possible_synapses) +
         " possible\n";
  out += "  synaptic operations    Dense " + std::to_string(ops.dense) + ", Effective_MACs " +
         std::to_string(ops.effective_macs) + ", Effective_ACs " + std::to_string(ops.effective_acs) + " (delivered " +
         std::to_string(ops.delivered) + ")\n";
  out += "  activation sparsity    " + six_decimals(m.activation_sparsity) + "\n";
  out += "  membrane updates       " + std::to_string(m.membrane_updates) + "\n";
  out += "  connection sparsity    " + six_decimals(m.connection_sparsity) + "\n";
  out += "  footprint              " + bytes_text(m.footprint_bytes) + ": synapses " + bytes_text(m.synapse_bytes) +
         ", neuron state " + bytes_text(m.neuron_state_bytes) + "\n";
  char line[256];
  out += "  per group                          neurons      spikes  act. sparsity  membrane upd.  footprint B\n";
  for (const GroupMetrics& g : m.groups) {
    std::snprintf(line, sizeof line, "    %-30s %9llu %11llu %14.6f %14s %12llu\n",
                  (g.name + (g.input ? " (input)" : "")).c_str(), static_cast<unsigned long long>(g.neurons),
                  static_cast<unsigned long long>(g.spikes), g.activation_sparsity,
                  g.input ? "-" : std::to_string(g.membrane_updates).c_str(),
                  static_cast<unsigned long long>(g.footprint_bytes));
    out += line;
  }
  out += "  per projection                     synapses  conn. sparsity         Dense   Eff. ACs  delivered  footprint B\n";
  for (const ProjectionMetrics& p : m.projections) {
    std::snprintf(line, sizeof line, "    %-30s %9llu %15.6f %13llu %10llu %10llu %12llu\n",
                  (p.name + (p.plastic ? " (plastic)" : "")).c_str(), static_cast<unsigned long long>(p.synapses),
                  p.connection_sparsity, static_cast<unsigned long long>(p.synaptic_operations.dense),
                  static_cast<unsigned long long>(p.synaptic_operations.effective_acs),
                  static_cast<unsigned long long>(p.synaptic_operations.delivered),
                  static_cast<unsigned long long>(p.footprint_bytes));
    out += line;
  }
  return out;
}

}  // namespace ganglion::runtime
