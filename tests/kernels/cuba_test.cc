// Tests of the CUBA benchmark neuron (kernels/cuba_lif.h) and network (kernels/cuba_network.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "kernels/cuba_lif.h"
#include "kernels/cuba_network.h"
#include "runtime/network.h"
#include "runtime/random.h"
#include "runtime/simulator.h"

namespace ganglion::kernels {
namespace {

using runtime::IoPhase;
using runtime::Network;
using runtime::NetworkBuilder;
using runtime::Simulator;

using SpikeTrain = std::vector<std::pair<Tick, NeuronId>>;

SpikeTrain run_and_record(Network& network, Tick ticks, unsigned threads) {
  Simulator simulator(network, {.threads = threads});
  SpikeTrain spikes;
  simulator.add_output_hook([&spikes](IoPhase& io) {
    for (NeuronId n : io.spikes()) spikes.emplace_back(io.tick(), n);
  });
  simulator.run(ticks);
  return spikes;
}

TEST(CubaNetwork, HasTheBenchmarkLayout) {
  const Network network = build_cuba_network();
  EXPECT_EQ(network.neuron_count(), 4000u);
  EXPECT_EQ(network.group(network.group_id("exc")).size(), 3200u);
  EXPECT_EQ(network.group(network.group_id("inh")).size(), 800u);
  EXPECT_EQ(network.group(network.group_id("inh")).first_id(), 3200u);
  EXPECT_EQ(network.cores().size(), 5u);
  // p = 0.02 of 4000 × 4000 possible synapses: 320000 ± a few standard deviations (sd ≈ 560).
  EXPECT_NEAR(static_cast<double>(network.synapse_count()), 320000.0, 3000.0);
  for (const auto& projection : network.projections()) {
    const bool excitatory = projection.spec.pre == network.group_id("exc");
    EXPECT_EQ(projection.spec.receptor, excitatory ? 0u : 1u) << projection.spec.name;
    EXPECT_EQ(projection.spec.delay, 1u) << projection.spec.name;
    EXPECT_EQ(projection.spec.weight.low, excitatory ? 1.62f : -9.0f) << projection.spec.name;
  }
}

TEST(CubaNetwork, FitsInTwelveBytesPerSynapse) {
  const Network network = build_cuba_network();
  const double bytes_per_synapse =
      static_cast<double>(network.synapse_bytes()) / static_cast<double>(network.synapse_count());
  EXPECT_LE(bytes_per_synapse, 12.0);
}

TEST(CubaNetwork, RejectsAScaleThatIsNotPositive) {
  CubaNetworkOptions options;
  options.scale = 0.0;
  try {
    build_cuba_network(options);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "scale");
  }
}

TEST(CubaNetwork, ScalingKeepsTheExpectedInDegree) {
  CubaNetworkOptions options;
  options.scale = 0.5;
  const Network network = build_cuba_network(options);
  EXPECT_EQ(network.neuron_count(), 2000u);
  // 80 expected inputs a neuron at any scale: 2000 × 80 = 160000 synapses (sd ≈ 400).
  EXPECT_NEAR(static_cast<double>(network.synapse_count()), 160000.0, 2000.0);
}

TEST(CubaNetwork, SynapticOperationsEqualTheOutDegreesOfTheDeliveredSpikes) {
  Network network = build_cuba_network();
  std::vector<std::uint64_t> out_degree(network.neuron_count(), 0);
  for (ProjectionId p = 0; p < network.projections().size(); ++p) {
    const NeuronId pre_first = network.group(network.projections()[p].spec.pre).first_id();
    for (const auto& ends : network.synapse_ends(p)) ++out_degree[pre_first + ends.pre];
  }
  constexpr Tick kTicks = 3000;
  Simulator simulator(network);
  SpikeTrain spikes;
  simulator.add_output_hook([&spikes](IoPhase& io) {
    for (NeuronId n : io.spikes()) spikes.emplace_back(io.tick(), n);
  });
  simulator.run(kTicks);
  // A spike of tick t is delivered at t+1: the last tick's spikes are still in flight.
  std::uint64_t expected = 0;
  for (const auto& [tick, neuron] : spikes) {
    if (tick < kTicks - 1) expected += out_degree[neuron];
  }
  ASSERT_GT(spikes.size(), 1000u);
  EXPECT_EQ(simulator.counts().synaptic_operations, expected);
  EXPECT_EQ(simulator.counts().spikes, spikes.size());
}

TEST(CubaNetwork, SameSpikesAtOneAndTwoThreads) {
  Network one = build_cuba_network();
  Network two = build_cuba_network();
  const SpikeTrain spikes_one = run_and_record(one, 3000, 1);
  const SpikeTrain spikes_two = run_and_record(two, 3000, 2);
  ASSERT_GT(spikes_one.size(), 1000u);
  EXPECT_EQ(spikes_one, spikes_two);
  // And the membrane potentials, bit for bit.
  for (const char* group : {"exc", "inh"}) {
    const auto& v_one = one.typed_group<CubaLif>(one.group_id(group)).state().v;
    const auto& v_two = two.typed_group<CubaLif>(two.group_id(group)).state().v;
    ASSERT_EQ(v_one.size(), v_two.size());
    EXPECT_EQ(std::memcmp(v_one.data(), v_two.data(), v_one.size() * sizeof(v_one[0])), 0) << group;
  }
}

TEST(CubaNetwork, SameSeedSameSpikesDifferentSeedDifferentSpikes) {
  Network a = build_cuba_network();
  Network b = build_cuba_network();
  CubaNetworkOptions other;
  other.seed = 2;
  Network c = build_cuba_network(other);
  const SpikeTrain spikes_a = run_and_record(a, 1000, 1);
  EXPECT_EQ(spikes_a, run_and_record(b, 1000, 1));
  EXPECT_NE(spikes_a, run_and_record(c, 1000, 1));
}

// One neuron, no recurrent synapses: the kicks are injected into its accumulator.
struct SingleNeuron {
  explicit SingleNeuron(CubaLif::Params params) {
    runtime::NetworkConfig config;
    config.max_delay = 1;
    NetworkBuilder builder(config);
    group = builder.add_group<CubaLif>("n", 1, params);
    network = std::move(builder).build();
  }
  CubaLif::State& state() { return network.typed_group<CubaLif>(group).state(); }
  GroupId group = 0;
  Network network;
};

TEST(CubaLif, ExactIntegrationMatchesTheClosedFormSolution) {
  CubaLif::Params params;
  params.random_initial_v = false;  // v(0) = Vr
  params.el_mv = -55.0;             // rests below Vt, so it never spikes
  SingleNeuron neuron(params);
  Simulator simulator(neuron.network);
  constexpr float kGe = 4.5f;   // mV, onto receptor 0 at tick 0
  constexpr float kGi = -2.25f; // mV, onto receptor 1 at tick 0
  simulator.inject(0, kGe, 0);
  simulator.inject(0, kGi, 1);
  std::vector<double> v, ge, gi;
  simulator.add_output_hook([&](IoPhase&) {
    v.push_back(neuron.state().v[0]);
    ge.push_back(neuron.state().ge[0]);
    gi.push_back(neuron.state().gi[0]);
  });
  constexpr int kTicks = 1000;
  simulator.run(kTicks);
  ASSERT_EQ(v.size(), static_cast<std::size_t>(kTicks));
  EXPECT_EQ(simulator.counts().spikes, 0u);

  // The update is the exact propagator in float: per step, ge' = ge·Pe, gi' = gi·Pi,
  // v' = El + (v − El)·Pm + ge·Ae + gi·Ai with float constants (CubaLif::Derived). Its closed form,
  // with the stored (rounded) constants evaluated in double, is
  //   v_N = El + (v0 − El)·Pm^N + ge0·Ae·(Pe^N − Pm^N)/(Pe − Pm) + gi0·Ai·(Pi^N − Pm^N)/(Pi − Pm),
  //   ge_N = ge0·Pe^N, gi_N = gi0·Pi^N, where the state after tick n is N = n + 1 steps in.
  // The simulation differs from it only by float rounding: ge and gi are n+1 float products, each
  // within half an ulp, so their relative error is below (n+1)·2^-24 (plus second order). A step of
  // v rounds six times (a subtraction, three products, two sums), each by at most half an ulp of a
  // value below 64 mV in magnitude (2^-19 mV), and the step contracts earlier errors by Pm, so after
  // N steps v is within 6·2^-19·min(N, 1/(1 − Pm)) mV. And that closed form is the continuous solution
  //   v(t) = El + (v0 − El − A − B)·e^(−t/τm) + A·e^(−t/τe) + B·e^(−t/τi), A = ge0·τe/(τe − τm), ...
  // up to the constants' float rounding, checked to 1e-4 mV.
  const CubaLif::Derived& d = neuron.state().d;
  const double pm = d.pm, pe = d.pe, pi = d.pi, ae = d.ae, ai = d.ai, el_f = d.el, v0_f = d.vr;
  const double el = params.el_mv, v0 = params.vr_mv, tm = params.tau_m_ms, te = params.tau_e_ms,
               ti = params.tau_i_ms;
  const double a = kGe * te / (te - tm), b = kGi * ti / (ti - tm);
  constexpr double kUlp = 1.0 / (1 << 24);         // unit roundoff of float
  constexpr double kHalfUlp64 = 1.0 / (1 << 19);   // half an ulp of a float in [32, 64)
  double worst = 0.0;
  for (int n = 0; n < kTicks; ++n) {
    const int steps = n + 1;
    const double pmn = std::pow(pm, steps), pen = std::pow(pe, steps), pin = std::pow(pi, steps);
    const double discrete_v =
        el_f + (v0_f - el_f) * pmn + kGe * ae * (pen - pmn) / (pe - pm) + kGi * ai * (pin - pmn) / (pi - pm);
    worst = std::max(worst, std::abs(v[n] - discrete_v));
    ASSERT_NEAR(v[n], discrete_v, 6 * kHalfUlp64 * std::min<double>(steps, 1.0 / (1.0 - pm))) << "tick " << n;
    ASSERT_NEAR(ge[n], kGe * pen, std::abs(kGe * pen) * (steps + 1) * kUlp) << "tick " << n;
    ASSERT_NEAR(gi[n], kGi * pin, std::abs(kGi * pin) * (steps + 1) * kUlp) << "tick " << n;
    const double t = steps * params.dt_ms;
    const double continuous_v =
        el + (v0 - el - a - b) * std::exp(-t / tm) + a * std::exp(-t / te) + b * std::exp(-t / ti);
    ASSERT_NEAR(discrete_v, continuous_v, 1e-4) << "tick " << n;
  }
  RecordProperty("worst_abs_error_mv", std::to_string(worst));
}

// Drive so strong that every integration crosses threshold: the inter-spike interval is then the
// refractory period exactly, and v sits at Vr for all of it.
struct RefractoryCase {
  double refractory_ms;
  CubaLif::RefractoryRounding rounding;
  Tick steps;  // expected R
};

class CubaLifRefractory : public ::testing::TestWithParam<RefractoryCase> {};

TEST_P(CubaLifRefractory, HoldsExactlyTheCountedTicksBetweenSpikes) {
  CubaLif::Params params;
  params.random_initial_v = false;
  params.el_mv = 1e5;
  params.refractory_ms = GetParam().refractory_ms;
  params.refractory_rounding = GetParam().rounding;
  const Tick steps = GetParam().steps;
  EXPECT_EQ(CubaLif::refractory_steps(params), steps);
  SingleNeuron neuron(params);
  Simulator simulator(neuron.network);
  std::vector<Tick> spike_ticks;
  std::vector<double> v;
  simulator.add_output_hook([&](IoPhase& io) {
    if (!io.spikes().empty()) spike_ticks.push_back(io.tick());
    v.push_back(neuron.state().v[0]);
  });
  constexpr Tick kTicks = 400;
  simulator.run(kTicks);
  ASSERT_GE(spike_ticks.size(), 3u);
  EXPECT_EQ(spike_ticks[0], 0);  // the first integration already crosses
  const Tick interval = std::max<Tick>(steps, 1);
  for (std::size_t k = 1; k < spike_ticks.size(); ++k) {
    EXPECT_EQ(spike_ticks[k] - spike_ticks[k - 1], interval) << "spike " << k;
  }
  EXPECT_EQ(static_cast<Tick>(spike_ticks.size()), (kTicks + interval - 1) / interval);
  // Held at Vr from the spike's tick through the last refractory tick.
  for (Tick t = 0; t < kTicks; ++t) {
    EXPECT_EQ(v[t], params.vr_mv) << "tick " << t;
  }
}

// Brian2's counts at dt = 0.1 ms: timestep(t_ref, dt) = int((t_ref + 1e-3·dt)/dt) in seconds
// (brian2/core/functions.py), e.g. 4.96 ms → int(49.601) = 49 where rounding gives 50.
constexpr auto kBrian2 = CubaLif::RefractoryRounding::kBrian2;
constexpr auto kNearest = CubaLif::RefractoryRounding::kNearest;
INSTANTIATE_TEST_SUITE_P(Brian2Counts, CubaLifRefractory,
                         ::testing::Values(RefractoryCase{4.94, kBrian2, 49}, RefractoryCase{4.96, kBrian2, 49},
                                           RefractoryCase{5.04, kBrian2, 50}, RefractoryCase{5.06, kBrian2, 50},
                                           RefractoryCase{5.0, kBrian2, 50}, RefractoryCase{2.0, kBrian2, 20},
                                           RefractoryCase{0.1, kBrian2, 1}, RefractoryCase{0.0, kBrian2, 0},
                                           RefractoryCase{4.96, kNearest, 50}, RefractoryCase{5.06, kNearest, 51},
                                           RefractoryCase{4.94, kNearest, 49}),
                         [](const ::testing::TestParamInfo<RefractoryCase>& c) {
                           return std::string(c.param.rounding == kBrian2 ? "brian2_" : "nearest_") + "hundredths_of_ms_" +
                                  std::to_string(std::lround(c.param.refractory_ms * 100));
                         });

// A constant input c on receptor 0 adds to ge every tick before the decay, so ge settles at
// c·Pe/(1 − Pe) after each tick (≈ 49.5·c; c/(1 − Pe) ≈ 50.5·c while integrating), and v at
// El + c·Ae/((1 − Pe)(1 − Pm)) ≈ El + 49.9996·c. A Brian2 bias I in dv/dt is that shift of El:
// c = I·(1 − Pe)(1 − Pm)/Ae gives the same resting v (docs/kernels.md).
TEST(CubaLif, ConstantInputSettlesGeAtCTimesPeOverOneMinusPe) {
  CubaLif::Params params;
  params.random_initial_v = false;
  params.el_mv = -55.0;  // below Vt: no spikes
  const double pe = std::exp(-params.dt_ms / params.tau_e_ms);
  const double pm = std::exp(-params.dt_ms / params.tau_m_ms);
  const double ae = params.tau_e_ms / (params.tau_e_ms - params.tau_m_ms) * (pe - pm);
  constexpr double kBiasMv = 2.5;
  const double c = kBiasMv * (1.0 - pe) * (1.0 - pm) / ae;
  EXPECT_NEAR(c, 0.0500004, 1e-7);
  SingleNeuron driven(params);
  CubaLif::Params biased_params = params;
  biased_params.el_mv += kBiasMv;
  SingleNeuron biased(biased_params);
  Simulator driven_sim(driven.network);
  driven_sim.add_output_hook([&](IoPhase& io) { io.inject(0, static_cast<float>(c), 0); });
  Simulator biased_sim(biased.network);
  driven_sim.run(4000);  // 20 membrane time constants
  biased_sim.run(4000);
  EXPECT_NEAR(driven.state().ge[0], c * pe / (1.0 - pe), 1e-5);
  EXPECT_NEAR(c / (1.0 - pe), 50.5017 * c, 1e-4 * c);
  // v is a float, and Pm rounded to float moves the fixed point by up to ~1e-4 of (v − El): 1e-3 mV.
  EXPECT_NEAR(driven.state().v[0], params.el_mv + c * ae / ((1.0 - pe) * (1.0 - pm)), 1e-3);
  EXPECT_NEAR(driven.state().v[0], params.el_mv + kBiasMv, 1e-3);
  EXPECT_NEAR(biased.state().v[0], params.el_mv + kBiasMv, 1e-3);
}

TEST(CubaLif, RefractoryMatchesBrian2TimingWithModerateDrive) {
  // El just above Vt: after a spike the neuron holds Vr for R − 1 updates, integrates from the R-th
  // tick on, and v changes first in the tick R after the spike (Brian2: timestep(t − lastspike) >= R).
  CubaLif::Params params;
  params.random_initial_v = false;
  params.vr_mv = -50.5;
  params.el_mv = -40.0;
  SingleNeuron neuron(params);
  Simulator simulator(neuron.network);
  std::vector<double> v;
  Tick first_spike = -1;
  simulator.add_output_hook([&](IoPhase& io) {
    if (!io.spikes().empty() && first_spike < 0) first_spike = io.tick();
    v.push_back(neuron.state().v[0]);
  });
  simulator.run(200);
  ASSERT_GE(first_spike, 0);
  constexpr Tick kSteps = 50;
  for (Tick t = first_spike; t < first_spike + kSteps; ++t) EXPECT_EQ(v[t], params.vr_mv) << "tick " << t;
  EXPECT_GT(v[first_spike + kSteps], params.vr_mv);
}

TEST(CubaLif, BatchUpdateIsBitIdenticalToPerNeuronUpdateAndConsumesItsInput) {
  constexpr std::uint32_t kNeurons = 2 * runtime::kUpdateBatch + 452;  // several chunks and a ragged end
  const CubaLif::Params params;
  CubaLif::State batch, single;
  batch.resize(kNeurons, params, {7, 0});
  single.resize(kNeurons, params, {7, 0});
  std::vector<float> input(2 * kNeurons);
  std::vector<std::uint8_t> flags(kNeurons);
  const runtime::UpdateContext context{};
  std::uint64_t spikes = 0;
  for (Tick tick = 0; tick < 500; ++tick) {
    for (std::size_t k = 0; k < input.size(); ++k) {
      const double u = runtime::random_uniform(3, static_cast<std::uint64_t>(tick), k);
      // Mostly zero, sometimes a few excitatory or inhibitory kicks.
      input[k] = u < 0.9 ? 0.0f : static_cast<float>((k % 2 == 0 ? 1.62 : -9.0) * std::floor((u - 0.9) * 40.0));
    }
    std::vector<float> consumed = input;
    for (std::uint32_t first = 0; first < kNeurons; first += runtime::kUpdateBatch) {
      const std::uint32_t last = std::min(kNeurons, first + runtime::kUpdateBatch);
      const runtime::BatchUpdateResult result = CubaLif::update_batch(params, batch, first, last,
                                                                      consumed.data() + 2 * first, 2, context,
                                                                      flags.data() + first);
      EXPECT_EQ(result.active, last - first);
      // A batch without spikes need not write its flags (BatchUpdateResult): they must then read as none.
      if (result.spikes == 0) std::fill(flags.begin() + first, flags.begin() + last, std::uint8_t{0});
      std::uint32_t flagged = 0;
      for (std::uint32_t i = first; i < last; ++i) flagged += flags[i];
      EXPECT_EQ(result.spikes, flagged);
    }
    ASSERT_EQ(consumed, std::vector<float>(input.size(), 0.0f)) << "tick " << tick;
    for (std::uint32_t i = 0; i < kNeurons; ++i) {
      const bool spiked = CubaLif::update(params, single, i, input.data() + 2 * i, context).spiked;
      ASSERT_EQ(flags[i] != 0, spiked) << "tick " << tick << " neuron " << i;
      spikes += spiked ? 1 : 0;
    }
  }
  EXPECT_GT(spikes, 0u);
  EXPECT_EQ(std::memcmp(batch.v.data(), single.v.data(), kNeurons * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(batch.ge.data(), single.ge.data(), kNeurons * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(batch.gi.data(), single.gi.data(), kNeurons * sizeof(float)), 0);
  EXPECT_EQ(batch.refractory, single.refractory);
}

}  // namespace
}  // namespace ganglion::kernels
