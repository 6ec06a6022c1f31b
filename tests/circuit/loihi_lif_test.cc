// Loihi CUBA LIF against reference loops written here from Lava's PyLifModelBitAcc (the neuron) and
// PyDenseModelBitAcc with lava/utils/weightutils.py (the synapses), exact integers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/loihi_lif.h"
#include "runtime/network.h"
#include "runtime/simulator.h"

namespace ganglion {
namespace {

using kernels::LoihiLif;

// One neuron of Lava's AbstractPyLifModelFixed.subthr_dynamics + PyLifModelBitAcc, step by step.
struct Reference {
  std::int64_t du, dv, vth, bias_mant, bias_exp;
  std::int64_t u = 0, v = 0;

  static std::int64_t shift_toward_zero(std::int64_t product) {
    const std::int64_t sign = product > 0 ? 1 : (product < 0 ? -1 : 0);
    const std::int64_t magnitude = product < 0 ? -product : product;
    return sign * (magnitude >> 12);
  }

  bool step(std::int64_t a_in) {
    const std::int64_t max_uv = std::int64_t{1} << 23;
    const std::int64_t decayed_curr = shift_toward_zero(u * (4096 - (du + 1))) + (a_in << 6);
    std::int64_t wrapped = decayed_curr > max_uv ? decayed_curr - 2 * max_uv : decayed_curr;
    if (wrapped <= -max_uv) wrapped = decayed_curr + 2 * max_uv;
    u = wrapped;
    const std::int64_t bias = bias_exp >= 0 ? bias_mant << bias_exp : bias_mant >> -bias_exp;
    std::int64_t updated = shift_toward_zero(v * (4096 - dv)) + u + bias;
    if (updated < -max_uv + 1) updated = -max_uv + 1;
    if (updated > max_uv - 1) updated = max_uv - 1;
    v = updated;
    if (v > (vth << 6)) {
      v = 0;
      return true;
    }
    return false;
  }
};

// A fixed, varied input sequence: runs of zeros, small and large inputs of both signs.
std::int64_t input_at(int neuron, int tick) {
  std::uint64_t x = static_cast<std::uint64_t>(tick) * 2654435761u + static_cast<std::uint64_t>(neuron) * 40503u + 17u;
  x ^= x >> 13;
  x *= 0x5bd1e995u;
  x ^= x >> 15;
  const int phase = (tick / 25) % 4;
  if (phase == 0) return 0;                                                 // decay only
  if (phase == 1) return static_cast<std::int64_t>(x % 401) - 200;          // small, mixed sign
  if (phase == 2) return 90000 + static_cast<std::int64_t>(x % 40000);      // large positive: u wraps
  return -90000 - static_cast<std::int64_t>(x % 40000);                     // large negative: u wraps below
}

TEST(LoihiLif, MatchesReferenceLoopBitForBitOver300Ticks) {
  const std::vector<LoihiLif::Params> params = {
      {0, 0, 1000, 0, 0, 0, 0},            // slowest decays: u keeps 4095/4096
      {4095, 4095, 50, 0, 0, 0, 0},        // u and v empty every tick
      {1234, 567, 2000, -37, 3, 0, 0},     // negative bias, exponent
      {100, 4000, 131071, 4095, 7, 0, 0},  // largest bias and threshold: v saturates at 2^23 − 1
      {2048, 100, 10, 5, -2, 0, 0},        // negative bias exponent
  };
  runtime::NetworkBuilder builder;
  std::vector<GroupId> groups;
  for (std::size_t k = 0; k < params.size(); ++k) {
    groups.push_back(builder.add_group<LoihiLif>("n" + std::to_string(k), 1, params[k]));
  }
  runtime::Network net = std::move(builder).build();
  runtime::Simulator sim(net);
  std::vector<Reference> reference;
  for (const auto& p : params) reference.push_back({p.du, p.dv, p.vth, p.bias_mantissa, p.bias_exponent});
  bool wrapped_up = false, wrapped_down = false, negative_u = false, spiked = false;
  for (int t = 0; t < 300; ++t) {
    for (std::size_t k = 0; k < params.size(); ++k) {
      sim.inject(net.group(groups[k]).first_id(), static_cast<float>(input_at(static_cast<int>(k), t)));
    }
    sim.run(1);
    for (std::size_t k = 0; k < params.size(); ++k) {
      const std::int64_t before = reference[k].u;
      const bool expected_spike = reference[k].step(input_at(static_cast<int>(k), t));
      auto& state = net.typed_group<LoihiLif>(groups[k]).state();
      ASSERT_EQ(state.u[0], reference[k].u) << "neuron " << k << " tick " << t;
      ASSERT_EQ(state.v[0], reference[k].v) << "neuron " << k << " tick " << t;
      const NeuronId id = net.group(groups[k]).first_id();
      const auto spikes = sim.last_spikes();
      const bool got_spike = std::find(spikes.begin(), spikes.end(), id) != spikes.end();
      ASSERT_EQ(got_spike, expected_spike) << "neuron " << k << " tick " << t;
      wrapped_up |= before > 0 && input_at(static_cast<int>(k), t) > 0 && reference[k].u < 0;
      wrapped_down |= before < 0 && input_at(static_cast<int>(k), t) < 0 && reference[k].u > 0;
      negative_u |= reference[k].u < 0;
      spiked |= expected_spike;
    }
  }
  // The constructed inputs exercise what they are meant to.
  EXPECT_TRUE(wrapped_up);
  EXPECT_TRUE(wrapped_down);
  EXPECT_TRUE(negative_u);
  EXPECT_TRUE(spiked);
}

TEST(LoihiLif, SynapticInputArrivesOneTickLaterScaledByTheWeightExponent) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const std::string text = R"(format: ganglion-circuit/1
groups:
  - {name: n, model: loihi_lif, size: 1, params: {du: 4095, dv: 4095, vth: 100000}}
inputs:
  - {name: s, generator: periodic, size: 1, params: {period: 1000, phase: 3}}
connections:
  - {pre: s, post: n, connectivity: all_to_all, weight: -7, weight_exponent: 2}
)";
  circuit::Circuit c = circuit::parse_circuit(text, "delay.yaml", registry);
  runtime::Simulator sim(*c.network);
  auto& state = c.network->typed_group<LoihiLif>(0).state();
  for (int t = 0; t < 6; ++t) {
    sim.run(1);
    // Source spikes at 3; with du = dv = 4095 the state is that tick's input alone: (−7·4) << 6 at tick 4.
    EXPECT_EQ(state.u[0], t == 4 ? -28 * 64 : 0) << "tick " << t;
  }
}

TEST(LoihiLif, RejectsWeightsThatAreNotEightBitMantissas) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const std::string text = R"(format: ganglion-circuit/1
groups:
  - {name: n, model: loihi_lif, size: 2}
connections:
  - {pre: n, post: n, connectivity: all_to_all, weight: 300}
)";
  try {
    circuit::parse_circuit(text, "w.yaml", registry);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "w.yaml:5:57");
    EXPECT_EQ(e.field(), "connections[0].weight");
    EXPECT_NE(std::string(e.what()).find("[-256, 255]"), std::string::npos) << e.what();
  }
}


// One Lava Dense process (PyDenseModelBitAcc) for one tick in which every pre neuron spiked, written
// from its semantics: the sign mode of the whole matrix, the 8-bit clip, the mixed-sign truncation of
// the lowest bit, an integer sum per post neuron, then the shift by the weight exponent.
// `weights` is pre × post, as a circuit file's matrix; the result is that Dense's a_out per post neuron.
std::vector<std::int64_t> lava_dense_output(const std::vector<std::vector<std::int64_t>>& weights, int exponent) {
  std::int64_t low = 0, high = 0;
  for (const auto& row : weights) {
    for (std::int64_t w : row) {
      low = std::min(low, w);
      high = std::max(high, w);
    }
  }
  const bool excitatory = low >= 0;
  const bool inhibitory = !excitatory && high <= 0;
  const bool mixed = !excitatory && !inhibitory;
  std::vector<std::int64_t> out(weights.empty() ? 0 : weights[0].size(), 0);
  for (const auto& row : weights) {
    for (std::size_t post = 0; post < row.size(); ++post) {
      // Inhibitory weights are clipped and truncated as magnitudes, then negated back.
      std::int64_t w = inhibitory ? -row[post] : row[post];
      w = std::clamp<std::int64_t>(w, mixed ? -256 : 0, 255);
      const int dropped_bits = mixed ? 1 : 0;
      w = (w >> dropped_bits) << dropped_bits;
      out[post] += inhibitory ? -w : w;
    }
  }
  for (std::int64_t& a : out) a = exponent >= 0 ? a << exponent : a >> -exponent;
  return out;
}

// Sums Dense outputs into the neuron's a_in, as Lava's InPort adds the ports connected to it.
std::vector<std::int64_t> add(std::vector<std::int64_t> a, const std::vector<std::int64_t>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  return a;
}

constexpr const char* kAinHead = R"(format: ganglion-circuit/1
groups:
  - {name: n, model: loihi_lif, size: 2, params: {du: 4095, dv: 4095, vth: 131071}}
)";

// a_in of each neuron of group `n` in the tick after every input fired (tick 3): with du = 4095 the
// current is exactly that tick's a_in << 6, and vth is out of reach, so u / 64 reads a_in.
std::vector<std::int64_t> a_in_after_one_volley(const circuit::Circuit& c, unsigned threads = 1) {
  runtime::Simulator sim(*c.network, runtime::SimulatorOptions{threads});
  const GroupId n = c.network->group_id("n");
  auto& state = c.network->typed_group<LoihiLif>(n).state();
  sim.run(5);
  std::vector<std::int64_t> a_in;
  for (std::int32_t u : state.u) {
    EXPECT_EQ(u % 64, 0);
    a_in.push_back(u / 64);
  }
  return a_in;
}

circuit::Circuit load(const std::string& body) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  return circuit::parse_circuit(kAinHead + body, "lava.yaml", registry);
}

TEST(LoihiLifSynapses, MixedSignProjectionDropsTheLowestWeightBitAsLava) {
  const std::vector<std::vector<std::int64_t>> weights = {{101, -50}, {-3, 7}};
  const auto expected = lava_dense_output(weights, 0);
  ASSERT_EQ(expected, (std::vector<std::int64_t>{96, -44}));  // 100 − 4 and −50 + 6
  const circuit::Circuit c = load(R"(inputs:
  - {name: s, generator: periodic, size: 2, params: {period: 1000, phase: 3}}
connections:
  - {pre: s, post: n, connectivity: {matrix: [[101, -50], [-3, 7]]}}
)");
  EXPECT_EQ(a_in_after_one_volley(c), expected);
  EXPECT_EQ(c.loihi_weights_truncated, 3u);  // 101, −3 and 7 lose their lowest bit; −50 is even
  EXPECT_EQ(c.loihi_weights_clipped, 0u);
}

TEST(LoihiLifSynapses, InhibitoryOnlyMinus256IsClippedToMinus255AndMixedKeepsIt) {
  ASSERT_EQ(lava_dense_output({{-256, -256}}, 0), (std::vector<std::int64_t>{-255, -255}));
  ASSERT_EQ(lava_dense_output({{-256, 1}}, 0), (std::vector<std::int64_t>{-256, 0}));
  const circuit::Circuit inhibitory = load(R"(inputs:
  - {name: s, generator: periodic, size: 1, params: {period: 1000, phase: 3}}
connections:
  - {pre: s, post: n, connectivity: all_to_all, weight: -256}
)");
  EXPECT_EQ(a_in_after_one_volley(inhibitory), (std::vector<std::int64_t>{-255, -255}));
  EXPECT_EQ(inhibitory.loihi_weights_clipped, 1u);  // one constant weight for the projection
  const circuit::Circuit mixed = load(R"(inputs:
  - {name: s, generator: periodic, size: 1, params: {period: 1000, phase: 3}}
connections:
  - {pre: s, post: n, connectivity: {matrix: [[-256, 1]]}}
)");
  EXPECT_EQ(a_in_after_one_volley(mixed), (std::vector<std::int64_t>{-256, 0}));
  EXPECT_EQ(mixed.loihi_weights_clipped, 0u);
}

// Four projections with exponent −1, two onto each neuron: Lava shifts each one's sum, so
// (1 >> 1) + (1 >> 1) = 0 and (−1 >> 1) + (−1 >> 1) = −2, where flooring the total gave 1 and −1.
constexpr const char* kTwoShiftedProjectionsPerNeuron = R"(inputs:
  - {name: s, generator: periodic, size: 4, params: {period: 1000, phase: 3}}
connections:
  - {name: a, pre: s, post: n, connectivity: {list: [[0, 0, 1]]}, weight_exponent: -1}
  - {name: b, pre: s, post: n, connectivity: {list: [[1, 0, 1]]}, weight_exponent: -1}
  - {name: c, pre: s, post: n, connectivity: {list: [[2, 1, -1]]}, weight_exponent: -1}
  - {name: d, pre: s, post: n, connectivity: {list: [[3, 1, -1]]}, weight_exponent: -1}
)";

TEST(LoihiLifSynapses, EachProjectionIsShiftedByItsExponentSeparately) {
  const auto one = lava_dense_output({{1, 0}}, -1);
  const auto minus_one = lava_dense_output({{0, -1}}, -1);
  const auto expected = add(add(one, one), add(minus_one, minus_one));
  ASSERT_EQ(expected, (std::vector<std::int64_t>{0, -2}));
  const circuit::Circuit c = load(kTwoShiftedProjectionsPerNeuron);
  EXPECT_EQ(a_in_after_one_volley(c), expected);
  const auto& group = c.network->typed_group<LoihiLif>(c.network->group_id("n"));
  EXPECT_EQ(group.params().shifted_receptors, 4u);
  EXPECT_EQ(group.receptors(), 5u);
  for (std::uint32_t r = 0; r < 4; ++r) EXPECT_EQ(group.params().receptor_shift[r], 1u);
}

TEST(LoihiLifSynapses, ShiftedProjectionsGiveTheSameInputAtAnyThreadCount) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  // One compartment per core: the four sources and two neurons sit on six cores.
  const std::string text = std::string(kAinHead) + "network: {limits: {compartments: 1}}\n" + kTwoShiftedProjectionsPerNeuron;
  for (unsigned threads : {1u, 2u, 3u}) {
    const circuit::Circuit c = circuit::parse_circuit(text, "lava.yaml", registry);
    ASSERT_EQ(c.network->cores().size(), 6u);
    EXPECT_EQ(a_in_after_one_volley(c, threads), (std::vector<std::int64_t>{0, -2})) << threads << " threads";
  }
}

// 25 synapses of 125·2^5 give 100000, and one of −1·2^−8 gives −1 >> 8 = −1: Lava's integer a_in is
// 99999. A float sum of the scaled weights rounds 100000 − 2^−8 back to 100000.
TEST(LoihiLifSynapses, IntegerSumStaysExactAbove2To16) {
  const std::vector<std::vector<std::int64_t>> volley(25, std::vector<std::int64_t>{125, 125});
  const auto expected = add(lava_dense_output(volley, 5), lava_dense_output({{-1, -1}}, -8));
  ASSERT_EQ(expected, (std::vector<std::int64_t>{99999, 99999}));
  ASSERT_EQ(static_cast<float>(100000.0f + static_cast<float>(-1.0 / 256.0)), 100000.0f);
  const circuit::Circuit c = load(R"(inputs:
  - {name: volley, generator: periodic, size: 25, params: {period: 1000, phase: 3}}
  - {name: one, generator: periodic, size: 1, params: {period: 1000, phase: 3}}
connections:
  - {pre: volley, post: n, connectivity: all_to_all, weight: 125, weight_exponent: 5}
  - {pre: one, post: n, connectivity: all_to_all, weight: -1, weight_exponent: -8}
)");
  EXPECT_EQ(a_in_after_one_volley(c), expected);
}

// The ConfigError that loading `body` throws.
ConfigError load_error(const std::string& body) {
  try {
    load(body);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", "", "");
}

TEST(LoihiLifSynapses, RejectsAConnectionWhoseInputSumFloatCannotHoldExactly) {
  // 600 · 255 · 2^7 = 19 584 000 > 2^24 onto each neuron in one tick.
  const ConfigError e = load_error(R"(inputs:
  - {name: s, generator: periodic, size: 600}
connections:
  - {pre: s, post: n, connectivity: all_to_all, weight: 255, weight_exponent: 7}
)");
  EXPECT_EQ(e.field(), "connections[0].weight");
  EXPECT_NE(std::string(e.what()).find("2^24"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("19584000"), std::string::npos) << e.what();
}

TEST(LoihiLifSynapses, CountsConstantInputsTowardTheExactSumBound) {
  // 16 000 000 of constant input plus 26 · 255 · 2^7 = 848 640 of synapses: 16 848 640 > 2^24.
  const ConfigError e = load_error(R"(inputs:
  - {name: bias, generator: constant, target: n, value: 16000000}
  - {name: s, generator: periodic, size: 26}
connections:
  - {pre: s, post: n, connectivity: all_to_all, weight: 255, weight_exponent: 7}
)");
  EXPECT_EQ(e.field(), "connections[0].weight");
  EXPECT_NE(std::string(e.what()).find("16848640"), std::string::npos) << e.what();
}

TEST(LoihiLifSynapses, RejectsASixteenthShiftedProjectionOntoOneGroup) {
  std::string body = "inputs:\n  - {name: s, generator: periodic, size: 1}\nconnections:\n";
  for (int k = 0; k < 16; ++k) {
    body += "  - {name: p" + std::to_string(k) + ", pre: s, post: n, connectivity: all_to_all, weight: 1, weight_exponent: -2}\n";
  }
  const ConfigError e = load_error(body);
  EXPECT_EQ(e.field(), "connections[15].weight_exponent");
  EXPECT_NE(std::string(e.what()).find("at most 15"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace ganglion
