// Numerical warnings (runtime/numerical_warnings.h): NaN state is counted and never spikes, clipping
// and saturation are counted, and the energy report carries the counts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "kernels/cuba_lif.h"
#include "kernels/loihi_lif.h"
#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "runtime/energy_report.h"
#include "runtime/simulator.h"

namespace ganglion {
namespace {

using runtime::NetworkBuilder;
using runtime::Simulator;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::vector<NeuronId> spiking_neurons(Simulator& sim, Tick ticks) {
  std::vector<NeuronId> spiked;
  sim.add_output_hook([&spiked](runtime::IoPhase& io) {
    spiked.insert(spiked.end(), io.spikes().begin(), io.spikes().end());
  });
  sim.run(ticks);
  return spiked;
}

TEST(NumericalWarnings, ANaNMembraneIsCountedEveryTickAndNeverSpikes) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("lif", 2, {});
  auto net = std::move(b).build();
  Simulator sim(net);
  sim.inject(0, kNaN);
  sim.inject(1, 5.0f);  // the healthy neighbour spikes at tick 0
  const std::vector<NeuronId> spiked = spiking_neurons(sim, 5);
  EXPECT_EQ(spiked, std::vector<NeuronId>{1});
  // NaN stays NaN (NaN / alpha + 0), so each of the 5 updates of neuron 0 reports it.
  EXPECT_EQ(sim.numerical_warnings().non_finite_state, 5u);
  EXPECT_TRUE(std::isnan(net.typed_group<kernels::PaperLif>(0).state().v[0]));
}

TEST(NumericalWarnings, ABatchModelCountsNaNStateAndItsNeuronNeverSpikes) {
  NetworkBuilder b;
  kernels::CubaLif::Params params;
  params.random_initial_v = false;  // v = Vr; El > Vt, so a healthy neuron spikes on its own
  b.add_group<kernels::CubaLif>("cuba", 4, params);
  auto net = std::move(b).build();
  Simulator sim(net);
  sim.inject(2, kNaN, 0);
  const std::vector<NeuronId> spiked = spiking_neurons(sim, 800);  // v reaches Vt after about 48 ms
  EXPECT_FALSE(spiked.empty());
  for (NeuronId n : spiked) EXPECT_NE(n, 2u);
  EXPECT_EQ(sim.numerical_warnings().non_finite_state, 800u);
}

TEST(NumericalWarnings, AnInfiniteCurrentMakesSpikesButIsCounted) {
  NetworkBuilder b;
  kernels::CubaLif::Params params;
  params.random_initial_v = false;
  params.el_mv = -65.0;  // rests below threshold: without the infinite input nothing spikes
  b.add_group<kernels::CubaLif>("cuba", 2, params);
  auto net = std::move(b).build();
  Simulator sim(net);
  sim.inject(0, std::numeric_limits<float>::infinity(), 0);
  const std::vector<NeuronId> spiked = spiking_neurons(sim, 10);
  EXPECT_EQ(spiked, std::vector<NeuronId>{0});  // at tick 0; then refractory for the rest of the run
  EXPECT_EQ(sim.numerical_warnings().non_finite_state, 10u);  // ge stays infinite
}

TEST(NumericalWarnings, LoihiLifCountsSaturatedInputAndStateAndNonFiniteInput) {
  NetworkBuilder b;
  kernels::LoihiLif::Params params;
  params.du = 0;        // u decays by 4095/4096 a tick
  params.vth = 131071;  // threshold 131071 << 6 = 2^23 − 64
  b.add_group<kernels::LoihiLif>("loihi", 4, params);
  auto net = std::move(b).build();
  Simulator sim(net);
  sim.inject(0, 1e13f);       // beyond ±2^40: the input is clipped
  sim.inject(1, kNaN);        // adds nothing
  sim.inject(3, 131071.0f);   // u = v = 2^23 − 64 at tick 0; at tick 1 v + u passes 2^23 − 1 and is clipped
  const std::vector<NeuronId> spiked = spiking_neurons(sim, 2);
  EXPECT_EQ(spiked, std::vector<NeuronId>{3});  // the clipped v, 2^23 − 1, is above the threshold
  const runtime::NumericalWarnings warnings = sim.numerical_warnings();
  EXPECT_EQ(warnings.saturated_updates, 2u);  // neuron 0 at tick 0, neuron 3 at tick 1
  EXPECT_EQ(warnings.non_finite_state, 1u);   // neuron 1 at tick 0
  const auto& state = net.typed_group<kernels::LoihiLif>(0).state();
  EXPECT_EQ(state.u[1], state.u[2]);  // the NaN input acted as no input
  EXPECT_EQ(state.v[1], state.v[2]);
}

// Sets every weight whose post spiked to its bound and says each was clipped.
struct ClipEverythingRule {
  static constexpr const char* kName = "clip_everything";
  struct Params {};
  static void validate(const Params&, std::string_view) {}
  static runtime::LearnResult learn_row(const Params&, const runtime::LearnRow& row) {
    runtime::LearnResult result;
    for (std::size_t k = 0; k < row.targets.size(); ++k) {
      if (row.post_spiked[row.targets[k]] == 0) continue;
      row.weights[k] = 1.0f;
      ++result.changed;
      ++result.clipped;
    }
    return result;
  }
};

TEST(NumericalWarnings, ClippedWeightsFromEveryCoreReachTheSimulatorsTotal) {
  runtime::NetworkConfig config;
  config.limits = {2, 0, 0};
  NetworkBuilder b(config);
  b.add_group<kernels::PeriodicSource>("input", 2, {1, 0});
  b.add_group<kernels::RelaySource>("relay", 4, {0.5});
  const auto p = b.connect("input->relay", "input", "relay", runtime::Connectivity::all_to_all(),
                           runtime::WeightInit::constant(1.0f));
  b.set_learning_rule<ClipEverythingRule>(p, {});
  auto net = std::move(b).build();
  ASSERT_EQ(net.cores().size(), 3u);
  Simulator sim(net, {2});
  sim.run(6);
  sim.finish();
  EXPECT_GT(sim.counts().learning_updates, 0u);
  EXPECT_EQ(sim.numerical_warnings().clipped_weights, sim.counts().learning_updates);
}

TEST(NumericalWarnings, TheEnergyReportCarriesThemOnlyWhenGiven) {
  runtime::Counts counts;
  counts.ticks = 3;
  runtime::NumericalWarnings warnings;
  warnings.non_finite_state = 4;
  warnings.clipped_weights = 5;
  warnings.saturated_updates = 6;
  const nlohmann::json with = runtime::energy_report_json(counts, {}, warnings);
  EXPECT_EQ(with.at("numerical_warnings"),
            nlohmann::json({{"non_finite_state", 4}, {"clipped_weights", 5}, {"saturated_updates", 6}}));
  nlohmann::json without = with;
  without.erase("numerical_warnings");
  EXPECT_EQ(runtime::energy_report_json(counts, {}), without);
}

}  // namespace
}  // namespace ganglion
