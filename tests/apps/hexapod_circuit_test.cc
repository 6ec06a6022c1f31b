// Properties of circuit files run in the hexapod loop (ganglion-hexapod --circuit FILE, docs/hexapod.md).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_loop.h"
#include "app_test_support.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using test_support::run_binary;
using test_support::run_binary_killed_past;
using test_support::slurp;
fs::path scratch(const std::string& name) { return test_support::fresh_dir("hexapod-circuit-test", name); }

const fs::path kShippedCpg = fs::path(GANGLION_SOURCE_DIR) / "examples/circuits/hexapod_cpg.yaml";

// The shipped circuit with `from` replaced by `to` (each must occur), written to a scratch file.
fs::path edited_cpg(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = slurp(kShippedCpg);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("hexapod_cpg.yaml has no '" + from + "'");
    text.replace(at, from.size(), to);
  }
  const fs::path file = scratch(name + ".yaml");
  std::ofstream(file) << text;
  return file;
}

HexapodRunConfig run_config(kernels::HexapodRuleKind rule, std::uint64_t seed, const fs::path& circuit = {}) {
  HexapodRunConfig c;
  c.rule = rule;
  c.seed = seed;
  c.ticks = 300;
  if (!circuit.empty()) {
    c.circuit.file = circuit;
    c.circuit.set_rule = true;  // as --rule does
  }
  return c;
}

struct LoopRun {
  std::vector<std::uint8_t> legs;
  std::vector<double> reward;
  std::vector<std::vector<float>> weights;
  RunOutcome outcome;
};

LoopRun run(HexapodLoop& loop) {
  LoopRun r;
  loop.set_observer([&](const TickRecord& t) {
    r.legs.push_back(t.legs);
    r.reward.push_back(t.reward.total);
  });
  loop.run(loop.config().ticks);
  r.outcome = loop.finish();
  r.weights = loop.weight_matrix();
  return r;
}

// NaN-aware equality of weight matrices (NaN marks the CPG's missing self-synapses).
void expect_same_weights(const std::vector<std::vector<float>>& a, const std::vector<std::vector<float>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t j = 0; j < a[i].size(); ++j) {
      if (std::isnan(a[i][j])) {
        EXPECT_TRUE(std::isnan(b[i][j])) << i << "," << j;
      } else {
        EXPECT_EQ(a[i][j], b[i][j]) << i << "," << j;
      }
    }
  }
}

TEST(HexapodCircuit, ShippedCpgFileLearnsBitForBitWhatTheBuiltInCpgLearns) {
  for (auto rule : {kernels::HexapodRuleKind::kLiteral, kernels::HexapodRuleKind::kPaper,
                    kernels::HexapodRuleKind::kImproved}) {
    for (std::uint64_t seed : {1u, 7u}) {
      SCOPED_TRACE(std::string(kernels::hexapod_rule_name(rule)) + " seed " + std::to_string(seed));
      HexapodLoop builtin(run_config(rule, seed));
      HexapodLoop file(run_config(rule, seed, kShippedCpg));
      const LoopRun a = run(builtin);
      const LoopRun b = run(file);
      EXPECT_EQ(a.legs, b.legs);
      EXPECT_EQ(a.reward, b.reward);
      expect_same_weights(a.weights, b.weights);
      EXPECT_EQ(a.outcome.converged, b.outcome.converged);
      EXPECT_EQ(a.outcome.convergence_tick, b.outcome.convergence_tick);
      EXPECT_EQ(a.outcome.counts.spikes, b.outcome.counts.spikes);
      EXPECT_EQ(a.outcome.counts.synaptic_operations, b.outcome.counts.synaptic_operations);
      EXPECT_EQ(a.outcome.counts.learning_updates, b.outcome.counts.learning_updates);
      EXPECT_GT(a.outcome.counts.learning_updates, 0u);
    }
  }
}

#if GANGLION_HAVE_NIR
// A NIR graph in the circuit (here the NIR paper's single LIF) runs in the loop beside the CPG: its Input
// node, fed by every CPG neuron, spikes exactly one tick after each tick the CPG fired, and its LIF fires.
TEST(HexapodCircuit, ANirGraphInTheCircuitGetsTheCpgsSpikesOneTickLater) {
  const fs::path file = edited_cpg(
      "nir-graph",
      {{"    params: {alpha: 1.1, threshold: 1.0, reset: 0.0, refractory: 1}\n",
        "    params: {alpha: 1.1, threshold: 1.0, reset: 0.0, refractory: 1}\n"
        "  - {name: ctl, graph: t1_lif.nir, params: {dt: 1.0e-4}}\n"},
       {"bindings:\n",
        "  - {name: cpg_to_ctl, pre: hexapod.cpg, post: ctl/input, connectivity: all_to_all, weight: 1.0}\n"
        "bindings:\n"},
       {"  - {kind: spikes, group: hexapod.cpg, file: cpg_spikes.csv}\n",
        "  - {kind: spikes, group: hexapod.cpg, file: cpg_spikes.csv}\n"
        "  - {kind: spikes, group: ctl/input, file: ctl_input.csv}\n"
        "  - {kind: spikes, group: ctl/1, file: ctl_lif.csv}\n"}});
  fs::copy_file(fs::path(GANGLION_SOURCE_DIR) / "tests/fuzz/nir_corpus/t1_lif.nir", file.parent_path() / "t1_lif.nir",
                fs::copy_options::overwrite_existing);
  HexapodLoop loop(run_config(kernels::HexapodRuleKind::kImproved, 2, file));
  const LoopRun r = run(loop);
  const auto& monitors = loop.session()->spike_monitors();
  ASSERT_EQ(monitors.size(), 3u);
  std::set<Tick> cpg_ticks_plus_one, input_ticks;
  for (const auto& s : monitors[0]->spikes()) {
    if (s.tick + 1 < loop.config().ticks) cpg_ticks_plus_one.insert(s.tick + 1);
  }
  for (const auto& s : monitors[1]->spikes()) input_ticks.insert(s.tick);
  EXPECT_GT(cpg_ticks_plus_one.size(), 100u);
  EXPECT_EQ(input_ticks, cpg_ticks_plus_one);
  EXPECT_FALSE(monitors[2]->spikes().empty());
  EXPECT_GT(r.outcome.counts.learning_updates, 0u);
}
#endif

TEST(HexapodCircuit, LearningRateOverrideReachesTheCircuitsRule) {
  auto fast = run_config(kernels::HexapodRuleKind::kPaper, 3, kShippedCpg);
  fast.rule_params.learning_rate = 1.0;
  fast.circuit.set_learning_rate = true;  // as --lr does
  auto builtin = run_config(kernels::HexapodRuleKind::kPaper, 3);
  builtin.rule_params.learning_rate = 1.0;
  HexapodLoop a(builtin);
  HexapodLoop b(fast);
  expect_same_weights(run(a).weights, run(b).weights);
}

TEST(HexapodCircuit, WalkingACircuitLeavesItsWeightsAlone) {
  auto walk = run_config(kernels::HexapodRuleKind::kPaper, 4, kShippedCpg);
  walk.learn = false;
  walk.ticks = 60;
  HexapodLoop loop(walk);
  const auto before = loop.weight_matrix();
  const LoopRun r = run(loop);
  EXPECT_EQ(r.outcome.counts.learning_updates, 0u);
  expect_same_weights(before, r.weights);
}

TEST(HexapodCircuit, LegsBindingDrivesTheLegsItNames) {
  // Neuron k drives leg swap(k): 1<->2, 3<->4, 5<->6.
  const fs::path file = edited_cpg("swapped", {{"channels: [1, 2, 3, 4, 5, 6]", "channels: [2, 1, 4, 3, 6, 5]"}});
  auto c = run_config(kernels::HexapodRuleKind::kPaper, 5, file);
  c.ticks = 120;
  HexapodLoop loop(c);
  const NeuronId first = loop.network().group(loop.cpg().cpg).first_id();
  std::size_t ticks_with_legs = 0;
  loop.set_observer([&](const TickRecord& t) {
    unsigned expected = 0;
    for (NeuronId id : loop.simulator().last_spikes()) {
      if (id < first || id >= first + 6) continue;
      expected |= 1u << ((id - first) ^ 1u);  // k -> the other leg of its pair
    }
    EXPECT_EQ(t.legs, expected) << "tick " << t.tick;
    ticks_with_legs += t.legs != 0 ? 1 : 0;
  });
  loop.run(c.ticks);
  EXPECT_GT(ticks_with_legs, 10u);
}

void expect_config_error(const HexapodRunConfig& c, const std::string& file, const std::string& what) {
  try {
    HexapodLoop loop(c);
    FAIL() << "accepted " << file;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(HexapodCircuit, IncompatibleCircuitsAreErrorsNamingFileAndField) {
  const auto with = [](const fs::path& file) { return run_config(kernels::HexapodRuleKind::kPaper, 1, file); };
  const fs::path cuba = fs::path(GANGLION_SOURCE_DIR) / "examples/circuits/cuba_small.yaml";
  auto cuba_config = with(cuba);
  expect_config_error(cuba_config, cuba.string(), "declares no parameter named 'rule'");  // --rule needs `rule`
  cuba_config.circuit.set_rule = false;
  expect_config_error(cuba_config, cuba.string(), "needs a group 'hexapod.input'");
  const fs::path seven = edited_cpg("seven", {{"size: 6", "size: 7"}, {"channels: [1, 2, 3, 4, 5, 6]", "channels: [1, 2, 3, 4, 5, 6, 6]"}});
  expect_config_error(with(seven), seven.string(), "groups.hexapod.cpg");
  const fs::path leg7 = edited_cpg("leg7", {{"channels: [1, 2, 3, 4, 5, 6]", "channels: [1, 2, 3, 4, 5, 7]"}});
  expect_config_error(with(leg7), leg7.string(), "bindings.actuators.legs.channels[5]");
  const fs::path sourced = edited_cpg("sourced", {{"  - name: hexapod.reward           # R_total[t], eq. 2\n",
                                                   "  - {name: hexapod.reward, source: {event: reward, channel: 0}}\n"}});
  expect_config_error(with(sourced), sourced.string(), "modulators.hexapod.reward");
  auto no_param = with(kShippedCpg);
  no_param.circuit.overrides = {{"no_such_parameter", "1"}};
  expect_config_error(no_param, kShippedCpg.string() + ": --set no_such_parameter=1", "declares no parameter");
}

TEST(HexapodCircuit, ModelFlagsWithACircuitAreUsageErrorsAndSetNeedsACircuit) {
  const std::string file = kShippedCpg.string();
  for (const char* flag : {"--alpha", "--threshold", "--refractory", "--weight-low", "--weight-high", "--clip"}) {
    try {
      parse_hexapod_args({"learn", "--circuit", file, flag, "1"});
      FAIL() << "accepted " << flag;
    } catch (const cli::UsageError& e) {
      EXPECT_EQ(std::string(e.what()), std::string(flag) + " does not apply with --circuit; set the circuit's "
                                       "parameters with --set NAME=VALUE (see ganglion-hexapod learn --help)");
    }
  }
  const auto refusal = [](const std::vector<std::string>& args) {
    try {
      parse_hexapod_args(args);
    } catch (const cli::UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({"learn", "--set", "rule=paper"}), "--set needs --circuit FILE (see ganglion-hexapod learn --help)");
  EXPECT_EQ(refusal({"learn", "--plugin", "x.so"}), "--plugin needs --circuit FILE (see ganglion-hexapod learn --help)");
  EXPECT_EQ(refusal({"learn", "--circuit", file, "--set", "novalue"}),
            "--set: expected NAME=VALUE, got 'novalue' (see ganglion-hexapod learn --help)");
  const HexapodCommand c = parse_hexapod_args({"sweep", "--circuit", file, "--lr", "0.5", "--set", "weight_high=0.5"});
  EXPECT_TRUE(c.sweep.base.circuit.set_learning_rate);
  EXPECT_FALSE(c.sweep.base.circuit.set_rule);
  ASSERT_EQ(c.sweep.base.circuit.overrides.size(), 1u);
  EXPECT_EQ(c.sweep.base.circuit.overrides[0], (std::pair<std::string, std::string>{"weight_high", "0.5"}));
}

TEST(HexapodCircuitCli, CircuitRunResumedAfterAKillWritesTheSameRunFolder) {
  const fs::path unbroken = scratch("unbroken");
  const fs::path killed = scratch("killed");
  const std::string common = " --circuit " + kShippedCpg.string() +
                             " --rule improved --set weight_high=0.9 --seed 2 --ticks 10000 --checkpoint-every 500 --quiet --out ";
  ASSERT_EQ(run_binary("learn" + common + unbroken.string()), 0);
  ASSERT_TRUE(run_binary_killed_past("learn" + common + killed.string(), killed, 500));
  ASSERT_EQ(run_binary("learn --quiet --resume " + killed.string()), 0);
  for (const char* file : {"ticks.csv", "spikes.csv", "summary.json", "energy.json", "config.json",
                           "weights/final.csv", "weights/tick_200.csv"}) {
    EXPECT_EQ(slurp(unbroken / file), slurp(killed / file)) << file;
  }
  EXPECT_NE(slurp(unbroken / "config.json").find("\"weight_high\""), std::string::npos);
  EXPECT_NE(slurp(unbroken / "summary.json").find("\"rule\": \"improved\""), std::string::npos);
  // The circuit's own recorder holds exactly the CPG spikes of the run folder's spikes.csv.
  std::istringstream all(slurp(unbroken / "spikes.csv"));
  std::string line;
  std::size_t cpg_spikes = 0;
  while (std::getline(all, line)) cpg_spikes += line.find(",cpg") != std::string::npos ? 1 : 0;
  std::istringstream recorded(slurp(unbroken / "circuit" / "cpg_spikes.csv"));
  std::size_t recorded_rows = 0;
  std::getline(recorded, line);  // header
  while (std::getline(recorded, line)) recorded_rows += line.empty() ? 0 : 1;
  EXPECT_GT(cpg_spikes, 100u);
  EXPECT_EQ(recorded_rows, cpg_spikes);
}

}  // namespace
}  // namespace ganglion::apps::hexapod
