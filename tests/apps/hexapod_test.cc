// Properties of the hexapod closed loop, the simulated bodies and the ganglion-hexapod program.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hexapod/hexapod_bodies.h"
#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_loop.h"
#include "apps/hexapod/hexapod_sweep.h"
#include "app_test_support.h"
#include "devices/sim/paper_body.h"
#include "devices/sim/quasistatic_body.h"
#include "devices/sim/sim_bodies.h"
#include "runtime/run_folder.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using test_support::run_binary;
using test_support::run_binary_killed_past;
using test_support::slurp;
fs::path fresh_dir(const std::string& name) { return test_support::fresh_dir("hexapod-test", name); }

struct Trace {
  std::vector<std::uint8_t> legs;
  std::vector<double> reward;
};

Trace run_trace(HexapodLoop& loop, Tick ticks) {
  Trace trace;
  loop.set_observer([&](const TickRecord& r) {
    trace.legs.push_back(r.legs);
    trace.reward.push_back(r.reward.total);
  });
  loop.run(ticks);
  return trace;
}

HexapodRunConfig config(kernels::HexapodRuleKind rule, std::string body, std::uint64_t seed) {
  HexapodRunConfig c;
  c.rule = rule;
  c.body = std::move(body);
  c.seed = seed;
  c.ticks = 400;
  return c;
}

TEST(HexapodLoop, SameSeedSameRunBitForBit) {
  for (auto rule : {kernels::HexapodRuleKind::kLiteral, kernels::HexapodRuleKind::kPaper,
                    kernels::HexapodRuleKind::kImproved}) {
    for (const char* body : {"paper", "quasistatic"}) {
      HexapodLoop a(config(rule, body, 11));
      HexapodLoop b(config(rule, body, 11));
      const Trace ta = run_trace(a, 400);
      const Trace tb = run_trace(b, 400);
      EXPECT_EQ(ta.legs, tb.legs);
      EXPECT_EQ(ta.reward, tb.reward);
      const RunOutcome oa = a.finish();
      const RunOutcome ob = b.finish();
      EXPECT_EQ(oa.counts, ob.counts);
      EXPECT_EQ(oa.convergence_tick, ob.convergence_tick);
      const auto wa = a.weight_matrix();
      const auto wb = b.weight_matrix();
      for (std::size_t r = 0; r < wa.size(); ++r) {
        for (std::size_t c = 0; c < wa[r].size(); ++c) {
          if (std::isnan(wa[r][c])) continue;
          EXPECT_EQ(std::bit_cast<std::uint32_t>(wa[r][c]), std::bit_cast<std::uint32_t>(wb[r][c]));
        }
      }
    }
  }
}

TEST(HexapodLoop, ResumeFromCheckpointEqualsUnbrokenRun) {
  const fs::path dir = fresh_dir("resume-lib");
  fs::create_directories(dir);
  for (const char* body : {"paper", "quasistatic"}) {
    const auto c = config(kernels::HexapodRuleKind::kImproved, body, 5);
    HexapodLoop unbroken(c);
    const Trace whole = run_trace(unbroken, 400);
    const RunOutcome whole_outcome = unbroken.finish();

    HexapodLoop first(c);
    run_trace(first, 137);
    const std::vector<std::byte> extra{std::byte{1}, std::byte{2}};
    first.save_checkpoint(dir / "checkpoint.bin", extra);
    run_trace(first, 20);  // work after the checkpoint that the kill loses

    HexapodLoop resumed(c);
    EXPECT_EQ(resumed.load_checkpoint(dir / "checkpoint.bin"), extra);
    const Trace rest = run_trace(resumed, 400);
    const RunOutcome rest_outcome = resumed.finish();
    ASSERT_EQ(rest.legs.size(), 400u - 137u);
    EXPECT_EQ(std::vector<std::uint8_t>(whole.legs.begin() + 137, whole.legs.end()), rest.legs);
    EXPECT_EQ(std::vector<double>(whole.reward.begin() + 137, whole.reward.end()), rest.reward);
    EXPECT_EQ(whole_outcome.counts, rest_outcome.counts);
    EXPECT_EQ(whole_outcome.convergence_tick, rest_outcome.convergence_tick);
    EXPECT_EQ(whole_outcome.spikes_to_convergence, rest_outcome.spikes_to_convergence);
    EXPECT_EQ(whole_outcome.cumulative_reward, rest_outcome.cumulative_reward);
  }
}

TEST(HexapodLoop, WalkWithLearnedWeightsKeepsTheTripod) {
  auto c = config(kernels::HexapodRuleKind::kImproved, "paper", 2);
  c.ticks = 600;
  HexapodLoop learner(c);
  learner.run(600);
  ASSERT_TRUE(learner.finish().converged);
  auto w = c;
  w.learn = false;
  w.ticks = 200;
  HexapodLoop walker(w);
  walker.set_weight_matrix(learner.weight_matrix());
  const Trace trace = run_trace(walker, 200);
  const RunOutcome o = walker.finish();
  EXPECT_TRUE(o.converged);
  EXPECT_EQ(o.counts.learning_updates, 0u);
  EXPECT_EQ(trace.legs.back() | trace.legs[trace.legs.size() - 2], 0b111111);
}

TEST(HexapodSweep, ResultsAreIdenticalAtAnyThreadCount) {
  SweepSpec spec;
  spec.base.ticks = 300;
  spec.bodies = {"paper", "quasistatic"};
  spec.rules = {kernels::HexapodRuleKind::kLiteral, kernels::HexapodRuleKind::kPaper};
  spec.learning_rates = {0.05, 0.2};
  spec.seeds = 6;
  spec.threads = 1;
  const auto one = run_sweep(spec);
  spec.threads = 3;
  const auto three = run_sweep(spec);
  ASSERT_EQ(one.size(), 48u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].seed, three[i].seed);
    EXPECT_EQ(one[i].outcome.counts, three[i].outcome.counts);
    EXPECT_EQ(one[i].outcome.convergence_tick, three[i].outcome.convergence_tick);
  }
}

// The ranks of a job played in turn in one process: ranks 1..P-1 hand their records over, then rank 0
// gets them back, in rank order, with its own.
class TurnRanks final : public SweepRanks {
 public:
  TurnRanks(int rank, int ranks, std::vector<std::string>& records) : rank_(rank), ranks_(ranks), records_(records) {}
  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  std::vector<std::string> gather_to_root(const std::string& bytes) override {
    if (rank_ != 0) {
      records_.push_back(bytes);
      return {};
    }
    std::vector<std::string> all{bytes};
    all.insert(all.end(), records_.begin(), records_.end());
    return all;
  }
  void written() override {}

 private:
  int rank_;
  int ranks_;
  std::vector<std::string>& records_;
};

TEST(HexapodSweep, RunsSharedAmongRanksGatherOnRankZeroToTheOneProcessRuns) {
  SweepSpec spec;
  spec.base.ticks = 160;
  spec.bodies = {"paper", "quasistatic"};
  spec.learning_rates = {0.1, 0.2};
  spec.seeds = 2;
  spec.threads = 1;
  const auto one = run_sweep(spec);
  for (int ranks : {2, 3}) {
    std::vector<std::string> records;
    for (int rank = 1; rank < ranks; ++rank) {
      TurnRanks turn(rank, ranks, records);
      const auto share = run_sweep(spec, {}, &turn);
      for (std::size_t k = 0; k < share.size(); ++k) {
        EXPECT_EQ(share[k].finished, k % static_cast<std::size_t>(ranks) == static_cast<std::size_t>(rank)) << k;
      }
    }
    TurnRanks root(0, ranks, records);
    const auto all = run_sweep(spec, {}, &root);
    ASSERT_EQ(all.size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      SCOPED_TRACE("run " + std::to_string(k) + " at " + std::to_string(ranks) + " ranks");
      EXPECT_TRUE(all[k].finished);
      EXPECT_EQ(all[k].body, one[k].body);
      EXPECT_EQ(all[k].seed, one[k].seed);
      EXPECT_EQ(all[k].outcome.converged, one[k].outcome.converged);
      EXPECT_EQ(all[k].outcome.convergence_tick, one[k].outcome.convergence_tick);
      EXPECT_EQ(all[k].outcome.spikes_to_convergence, one[k].outcome.spikes_to_convergence);
      EXPECT_EQ(all[k].outcome.counts_to_convergence, one[k].outcome.counts_to_convergence);
      EXPECT_EQ(all[k].outcome.counts, one[k].outcome.counts);
      EXPECT_EQ(all[k].outcome.cpg_spikes, one[k].outcome.cpg_spikes);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].outcome.cumulative_reward),
                std::bit_cast<std::uint64_t>(one[k].outcome.cumulative_reward));
      EXPECT_EQ(all[k].outcome.ticks, one[k].outcome.ticks);
      EXPECT_EQ(all[k].physics, one[k].physics);
      EXPECT_EQ(all[k].fault, one[k].fault);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].speed_after_convergence),
                std::bit_cast<std::uint64_t>(one[k].speed_after_convergence));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(all[k].scripted_tripod_speed),
                std::bit_cast<std::uint64_t>(one[k].scripted_tripod_speed));
      EXPECT_EQ(all[k].randomization, one[k].randomization);
    }
    EXPECT_EQ(sweep_summary(spec, all, {}).dump(), sweep_summary(spec, one, {}).dump());
  }
}

TEST(HexapodSweep, EveryCommandButSweepIsRefusedAcrossRanksBeforeItWrites) {
  const fs::path dir = fresh_dir("refused-across-ranks");
  std::vector<std::string> records;
  TurnRanks rank1(1, 2, records);
  for (const std::string command : {"learn", "replay", "status"}) {
    const fs::path out_dir = dir / command;
    std::vector<std::string> args{command, "--ticks", "10", "--out", out_dir.string()};
    if (command != "learn") args = {command, out_dir.string()};
    std::ostringstream out, err;
    EXPECT_EQ(hexapod_main(args, out, err, &rank1), 2) << command;
    EXPECT_EQ(err.str(), "ganglion-hexapod: " + command + " runs in one process; only sweep spreads over MPI ranks (its "
                         "runs are shared among them): start " + command + " without mpirun or srun (see "
                         "ganglion-hexapod " + command + " --help)\n");
    EXPECT_FALSE(fs::exists(out_dir)) << command;
  }
}

TEST(HexapodSweep, MedianOfEvenAndOddAndEmpty) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(PaperBody, RuleTableAndRewardAreExactForEveryLegSet) {
  devices::sim::PaperBody body({});
  const kernels::HexapodRewardParams p;
  for (unsigned legs = 0; legs < 64; ++legs) {
    const auto r = body.simulate(static_cast<std::uint8_t>(legs), legs);
    const bool tripod = legs == 0b010101 || legs == 0b101010;
    const int n = std::popcount(legs);
    const auto reward = kernels::hexapod_reward(p, r.legs, r.gyro_initial, r.gyro_final, r.visual_motion, 400);
    EXPECT_EQ(reward.balance_lost, legs != 0 && !tripod) << legs;
    EXPECT_EQ(reward.forward, tripod) << legs;
    const double expected = tripod ? 7.0 : legs == 0 ? 4.0 : n > 3 ? -3.0 : n < 3 ? 1.0 : -1.0;
    EXPECT_EQ(reward.total, expected) << legs;
  }
}

TEST(QuasistaticBody, TripodsAndStandingKeepBalanceAndLiftingEverythingDoesNot) {
  devices::sim::QuasistaticBody body({});
  EXPECT_GE(body.margin(0), 0.01);
  EXPECT_GE(body.margin(0b010101), 0.01);
  EXPECT_GE(body.margin(0b101010), 0.01);
  EXPECT_LT(body.margin(0b111111), 0.0);
  EXPECT_LT(body.margin(0b000111), 0.01);  // all right legs up
  const auto kept = body.simulate(0b010101, 0);
  const auto lost = body.simulate(0b000111, 0);
  EXPECT_LT(kept.gyro_final - kept.gyro_initial, 0.5);
  EXPECT_GT(lost.gyro_final - lost.gyro_initial, 0.5);
  EXPECT_GT(kept.visual_motion, 0.5);
}

TEST(QuasistaticBody, SupportMarginOfASquare) {
  const std::vector<std::array<double, 2>> square{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_DOUBLE_EQ(devices::sim::support_margin(square, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(devices::sim::support_margin(square, 0.5, 0), 0.5);
  EXPECT_DOUBLE_EQ(devices::sim::support_margin(square, 2, 0), -1.0);
  EXPECT_TRUE(std::isinf(devices::sim::support_margin(std::span(square).first(2), 0, 0)));
}

TEST(QuasistaticBody, NoiseIsTheSameForTheSameSeedAndSequence) {
  devices::sim::QuasistaticBodyParams p;
  p.seed = 4;
  devices::sim::QuasistaticBody a(p), b(p);
  EXPECT_EQ(a.simulate(0b001100, 17).gyro_final, b.simulate(0b001100, 17).gyro_final);
  EXPECT_NE(a.simulate(0b001100, 17).visual_motion, a.simulate(0b001100, 18).visual_motion);
}

TEST(Body, ReportRoundTripsThroughTheEvent) {
  devices::MovementReport r{12, 0b101010, 0.1, 0.9, 1.0, 9.8, -0.05};
  runtime::Event e;
  e.kind = runtime::EventKind::kMovementDone;
  e.code = 12;
  e.value = devices::encode_report(r);
  const auto back = devices::decode_report(e);
  EXPECT_EQ(back.legs, r.legs);
  EXPECT_EQ(back.gyro_final, r.gyro_final);
  EXPECT_EQ(back.sequence, 12);
  e.value[5] = 64;
  EXPECT_THROW(devices::decode_report(e), ConfigError);
}

TEST(Body, RejectsUnknownBodyNamingTheKnownOnes) {
  try {
    devices::sim::make_sim_body("mujocoo", 1);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("paper, quasistatic"), std::string::npos);
  }
}

// The refusal parse_hexapod_args throws for `args`: the line ganglion-hexapod prints, without its name.
std::string usage_error(const std::vector<std::string>& args) {
  try {
    parse_hexapod_args(args);
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted " << (args.empty() ? std::string("no arguments") : args.back());
  return {};
}

TEST(HexapodCli, BadFlagsAndParametersAreUsageErrorsNamingTheFlag) {
  EXPECT_EQ(usage_error({"learn", "--bogus"}), "unexpected argument '--bogus' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--lr", "abc"}),
            "--lr: expected a number > 0, got 'abc' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--lr", "-0.1"}),
            "--lr: expected a number > 0, got '-0.1' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--body", "moon"}),
            "--body: body: field 'name': unknown body 'moon' (known: " + [] {
              std::string known;
              for (const std::string& name : body_names()) known += (known.empty() ? "" : ", ") + name;
              return known;
            }() + ") (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--rule", "magic"}),
            "--rule: hexapod: field 'rule': unknown rule 'magic' (known: literal, paper, improved) (see "
            "ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--alpha", "0.5"}),
            "bad parameter: hexapod cpg: field 'alpha': leak divisor must be finite and > 1, got 0.500000 (see "
            "ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--weights", "w.csv"}),
            "unexpected arguments '--weights' 'w.csv' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"sweep", "--lr", "0.1,,1"}),
            "--lr: empty item in list '0.1,,1' (see ganglion-hexapod sweep --help)");
  EXPECT_EQ(usage_error({"sweep", "--lr", "0.1,-1"}),
            "--lr: expected a number > 0, got '-1' (see ganglion-hexapod sweep --help)");
  std::string gaits;  // the reference gaits this build has
  for (const std::string& gait : gait_names()) gaits += (gaits.empty() ? "" : "|") + gait;
  EXPECT_EQ(usage_error({"walk"}), "walk needs --weights FILE or --gait " + gaits + " (see ganglion-hexapod walk --help)");
  EXPECT_EQ(usage_error({"replay"}), "DIR is required (see ganglion-hexapod replay --help)");
  EXPECT_EQ(usage_error({"learn", "--set", "x"}),
            "--set: expected NAME=VALUE, got 'x' (see ganglion-hexapod learn --help)");
  const std::string commands = GANGLION_HAVE_ROBOT ? "learn, walk, replay, status, sweep, serve, calibrate, probe, servo"
                                                    : "learn, walk, replay, status, sweep, serve, calibrate";
  EXPECT_EQ(usage_error({"fly"}), "unknown command 'fly' (" + commands + ") (see ganglion-hexapod --help)");
  EXPECT_EQ(usage_error({}), "no command given (" + commands + ") (see ganglion-hexapod --help)");
  EXPECT_EQ(usage_error({"learn", "--help"}), "--help and --version print text; they run no command");
}

TEST(HexapodCli, AFlagOfAnotherCommandIsRefusedNamingIt) {
  EXPECT_EQ(usage_error({"learn", "--seeds", "3"}), "unexpected arguments '--seeds' '3' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"sweep", "--resume", "runs/r"}),
            "unexpected arguments '--resume' 'runs/r' (see ganglion-hexapod sweep --help)");
  EXPECT_EQ(usage_error({"replay", "runs/r", "--ticks", "5"}),
            "unexpected arguments '--ticks' '5' (see ganglion-hexapod replay --help)");
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"calibrate", "--body", "paper", "--ticks", "5"}, out, err), 2);
  EXPECT_EQ(err.str(), "ganglion-hexapod: unexpected arguments '--ticks' '5' (see ganglion-hexapod calibrate --help)\n");
  EXPECT_EQ(out.str(), "");
}

TEST(HexapodCli, AnIntegerThatDoesNotFitIsRefusedBeforeAnythingRuns) {
  const fs::path dir = fresh_dir("refractory-too-big");
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"learn", "--refractory", "4294967297", "--quiet", "--out", dir.string()}, out, err), 2);
  EXPECT_EQ(err.str(), "ganglion-hexapod: --refractory: expected an integer in [0, 2147483647], got '4294967297' (see "
                       "ganglion-hexapod learn --help)\n");
  EXPECT_EQ(out.str(), "");
  EXPECT_FALSE(fs::exists(dir));  // no run folder was made
}

TEST(HexapodCli, LeadingZerosAreDecimalNotOctal) {
  const HexapodCommand c = parse_hexapod_args({"learn", "--ticks", "010", "--seed", "010", "--refractory", "010"});
  EXPECT_EQ(c.run.ticks, 10);
  EXPECT_EQ(c.run.seed, 10u);
  EXPECT_EQ(c.run.cpg.neuron.refractory, 10);
  const HexapodCommand sweep = parse_hexapod_args({"sweep", "--seeds", "010", "--first-seed", "07", "--threads", "08"});
  EXPECT_EQ(sweep.sweep.seeds, 10u);
  EXPECT_EQ(sweep.sweep.first_seed, 7u);
  EXPECT_EQ(sweep.sweep.threads, 8u);
}

TEST(HexapodCli, AMissingValueIsRefusedNotTakenFromTheNextFlag) {
  EXPECT_EQ(usage_error({"learn", "--ticks"}), "--ticks: 1 required T missing (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--out", "--quiet"}),
            "--out: expected a value, got the flag '--quiet' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--circuit", "--set", "x=1"}),
            "--circuit: expected a value, got the flag '--set' (see ganglion-hexapod learn --help)");
  EXPECT_EQ(usage_error({"learn", "--ticks", "--quiet"}),
            "--ticks: expected an integer in [1, 1099511627776], got '--quiet' (see ganglion-hexapod learn --help)");
}

TEST(HexapodCli, ASingleValueFlagGivenTwiceIsRefusedAndPluginAndSetRepeat) {
  EXPECT_EQ(usage_error({"learn", "--seed", "1", "--seed", "2"}),
            "--seed: At Most 1 required but received 2 (see ganglion-hexapod learn --help)");
  const HexapodCommand c = parse_hexapod_args({"learn", "--circuit", "c.yaml", "--plugin", "a.so", "--plugin", "b.so",
                                               "--set", "x=1", "--set", "y=2"});
  EXPECT_EQ(c.run.circuit.plugins, (std::vector<fs::path>{"a.so", "b.so"}));
  EXPECT_EQ(c.run.circuit.overrides, (std::vector<std::pair<std::string, std::string>>{{"x", "1"}, {"y", "2"}}));
  EXPECT_EQ(usage_error({"learn", "--circuit", "c.yaml", "--plugin", "a.so", "b.so"}),
            "unexpected argument 'b.so' (see ganglion-hexapod learn --help)");
}

TEST(HexapodCli, SweepListsAreReadItemByItem) {
  const HexapodCommand c = parse_hexapod_args({"sweep", "--body", "paper,quasistatic", "--rule", "paper,improved",
                                               "--lr", "0.1,0.25", "--seeds", "2"});
  EXPECT_EQ(c.sweep.bodies, (std::vector<std::string>{"paper", "quasistatic"}));
  EXPECT_EQ(c.sweep.rules, (std::vector<kernels::HexapodRuleKind>{kernels::HexapodRuleKind::kPaper,
                                                                  kernels::HexapodRuleKind::kImproved}));
  EXPECT_EQ(c.sweep.learning_rates, (std::vector<double>{0.1, 0.25}));
  EXPECT_EQ(usage_error({"sweep", "--body", "paper,"}), "--body: empty item in list 'paper,' (see ganglion-hexapod sweep --help)");
}

// Each command's --help lists the flags that command takes, and no other command's.
TEST(HexapodCli, EachCommandsHelpListsExactlyTheFlagsItTakes) {
  const auto help = [](const std::vector<std::string>& args) {
    std::ostringstream out, err;
    EXPECT_EQ(hexapod_main(args, out, err), 0);
    EXPECT_EQ(err.str(), "");
    return out.str();
  };
  const auto lists = [](const std::string& text, const std::string& flag) {
    return text.find("\n  " + flag + " ") != std::string::npos;
  };
  const std::string learn = help({"learn", "--help"}), sweep = help({"sweep", "-h"}), walk = help({"help", "walk"});
  const std::string status = help({"status", "--help"}), calibrate = help({"calibrate", "--help"});
  const std::string replay = help({"replay", "--help"}), serve = help({"serve", "--help"});
  EXPECT_NE(learn.find("\nUsage: ganglion-hexapod learn [OPTIONS]\n"), std::string::npos) << learn;
  for (const char* flag : {"--resume DIR", "--runs DIR", "--lr X", "--checkpoint-every N", "--adopt-config"}) {
    EXPECT_TRUE(lists(learn, flag)) << flag << "\n" << learn;
  }
  for (const char* flag : {"--seeds", "--first-seed", "--threads", "--weights", "--gait", "--seconds", "--no-plots"}) {
    EXPECT_FALSE(lists(learn, flag)) << flag;
  }
  for (const char* flag : {"--seeds N", "--first-seed N", "--threads N", "--body B[,B]", "--lr X[,X]"}) {
    EXPECT_TRUE(lists(sweep, flag)) << flag << "\n" << sweep;
  }
  for (const char* flag : {"--resume", "--runs", "--seed", "--serve", "--record", "--fake-bus"}) {
    EXPECT_FALSE(lists(sweep, flag)) << flag;
  }
  for (const char* flag : {"--weights FILE", "--gait G", "--seconds S", "--ticks T"}) EXPECT_TRUE(lists(walk, flag)) << flag;
  for (const char* flag : {"--lr", "--clip", "--resume", "--checkpoint-every"}) EXPECT_FALSE(lists(walk, flag)) << flag;
  EXPECT_TRUE(lists(calibrate, "--fake-bus"));
  EXPECT_FALSE(lists(calibrate, "--ticks"));
  EXPECT_TRUE(lists(replay, "--no-plots"));
  EXPECT_FALSE(lists(replay, "--out"));
  EXPECT_TRUE(lists(serve, "--serve [ADDR:]PORT"));
  EXPECT_FALSE(lists(serve, "--quiet"));
  EXPECT_EQ(status, "where a learn run stands (its status.json): running, stopped (and why) or finished\n"
                    "Usage: ganglion-hexapod status [OPTIONS] DIR\n\n"
                    "Positionals:\n  DIR REQUIRED                the run folder\n\n"
                    "Options:\n  -h,--help                   Print this help message and exit\n\n");
#if GANGLION_HAVE_ROBOT
  const std::string probe = help({"probe", "--help"}), servo = help({"servo", "--help"});
  for (const char* flag : {"--channel C", "--counts N", "--off", "--bus PATH", "--fake-bus"}) {
    EXPECT_TRUE(lists(servo, flag)) << flag << "\n" << servo;
  }
  EXPECT_TRUE(lists(probe, "--bus PATH"));
  EXPECT_FALSE(lists(probe, "--channel"));
  EXPECT_FALSE(lists(servo, "--ticks"));
#endif
  const std::string program = help({"--help"});
  EXPECT_EQ(help({"help"}), program);
  for (const char* command : {"learn", "walk", "replay", "status", "sweep", "serve", "calibrate"}) {
    EXPECT_TRUE(lists(program, command)) << command << "\n" << program;
  }
  EXPECT_FALSE(lists(program, "--ticks"));
  EXPECT_NE(program.find("COMMAND --help"), std::string::npos);
}

TEST(HexapodCli, ExitCodesAreDocumented) {
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"learn", "--bogus"}, out, err), 2);
  EXPECT_NE(err.str().find("--bogus"), std::string::npos);
  EXPECT_EQ(hexapod_main({"--help"}, out, err), 0);
  EXPECT_EQ(hexapod_main({"--version"}, out, err), 0);
  EXPECT_EQ(hexapod_main({"replay", "/nonexistent/run"}, out, err), 1);
  EXPECT_EQ(run_binary("learn --lr nope"), 2);
  EXPECT_EQ(run_binary("sweep --seeds 0"), 2);
  EXPECT_EQ(run_binary("--version"), 0);
}

TEST(HexapodCli, LearnResumedAfterAKillWritesTheSameRunFolder) {
  const fs::path unbroken = fresh_dir("unbroken");
  const fs::path killed = fresh_dir("killed");
  // Long enough that the kill, once the first checkpoint is written, lands before the end.
  const std::string common = " --body paper --rule paper --seed 3 --ticks 20000 --checkpoint-every 1000 --quiet --out ";
  ASSERT_EQ(run_binary("learn" + common + unbroken.string()), 0);
  ASSERT_TRUE(run_binary_killed_past("learn" + common + killed.string(), killed, 1000));
  ASSERT_EQ(run_binary("learn --quiet --resume " + killed.string()), 0);
  for (const char* file : {"ticks.csv", "spikes.csv", "summary.json", "energy.json", "config.json",
                           "weights/final.csv", "weights/tick_3000.csv"}) {
    EXPECT_EQ(slurp(unbroken / file), slurp(killed / file)) << file;
  }
  EXPECT_FALSE(slurp(unbroken / "ticks.csv").empty());
}


TEST(HexapodCli, OutIntoANonEmptyFolderIsRefusedWithExit2AndLeavesItAlone) {
  const fs::path dir = fresh_dir("busy");
  fs::create_directories(dir / "plots");
  { std::ofstream(dir / "plots" / "old.png") << "old"; }
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"learn", "--body", "paper", "--ticks", "5", "--quiet", "--out", dir.string()}, out, err), 2);
  EXPECT_EQ(err.str(), "ganglion-hexapod learn: --out " + dir.string() +
                           ": the folder exists and is not empty; give --force to start afresh (removes what is in "
                           "it) or --resume " + dir.string() + " to go on\n");
  EXPECT_EQ(slurp(dir / "plots" / "old.png"), "old");
  EXPECT_FALSE(fs::exists(dir / "ticks.csv"));
  EXPECT_EQ(run_binary("sweep --body paper --seeds 1 --lr 0.5 --rule paper --ticks 5 --quiet --out " + dir.string()), 2);
  EXPECT_EQ(run_binary("learn --body paper --ticks 5 --quiet --force --resume " + dir.string()), 2);
}

TEST(HexapodCli, AnotherProgramsRunFolderIsNeitherReplacedNorResumed) {
  const fs::path dir = fresh_dir("foreign");
  runtime::open_run_folder(dir, runtime::ExistingFolder::kRefuse, false, {"ganglion-run", "circuit"});
  { std::ofstream(dir / "config.json") << "{}\n"; }
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"learn", "--body", "paper", "--ticks", "5", "--quiet", "--force", "--out", dir.string()},
                         out, err), 2);
  EXPECT_EQ(err.str(), "ganglion-hexapod learn: --out " + dir.string() +
                           ": the folder is ganglion-run's (circuit); ganglion-hexapod does not write into another "
                           "program's run folder: choose another --out, or remove it yourself\n");
  std::ostringstream resume_out, resume_err;
  EXPECT_EQ(hexapod_main({"learn", "--quiet", "--resume", dir.string()}, resume_out, resume_err), 2);
  EXPECT_EQ(resume_err.str(), "ganglion-hexapod learn: --resume " + dir.string() +
                                  ": the folder is ganglion-run's (circuit), not a ganglion-hexapod run folder\n");
  EXPECT_EQ(slurp(dir / "config.json"), "{}\n");
  EXPECT_FALSE(fs::exists(dir / "ticks.csv"));
}

TEST(HexapodCli, ForceStartsAfreshWithoutTheOldRunsPlots) {
  const fs::path dir = fresh_dir("force");
  ASSERT_EQ(run_binary("learn --body paper --seed 2 --ticks 40 --quiet --out " + dir.string()), 0);
  fs::create_directories(dir / "plots");
  { std::ofstream(dir / "plots" / "old.png") << "old"; }
  ASSERT_EQ(run_binary("learn --body paper --seed 2 --ticks 7 --quiet --force --out " + dir.string()), 0);
  EXPECT_FALSE(fs::exists(dir / "plots"));
  EXPECT_FALSE(fs::exists(dir / "weights" / "tick_40.csv"));
  const std::string ticks = slurp(dir / "ticks.csv");
  EXPECT_EQ(std::count(ticks.begin(), ticks.end(), '\n'), 8);  // the header and ticks 0..6
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "summary.json")).at("ticks"), 7);
}

// The service's folder choice (--runs): the newest unfinished run is resumed, and a finished one is left
// alone for a new run.
TEST(HexapodCli, RunsResumesTheNewestUnfinishedRunElseStartsANewOne) {
  const fs::path runs = fresh_dir("service-runs");
  const std::string learn = "learn --body paper --seed 3 --checkpoint-every 1000 --quiet --runs " + runs.string();
  ASSERT_EQ(run_binary(learn + " --ticks 20"), 0);
  const auto folders = [&] {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(runs)) found.push_back(e.path());
    std::sort(found.begin(), found.end());
    return found;
  };
  ASSERT_EQ(folders().size(), 1u);
  const fs::path finished = folders()[0];
  EXPECT_EQ(finished.filename().string().rfind("learn-", 0), 0u) << finished;
  // The second run is killed: it is the one a restart goes on with.
  const std::string long_learn = learn + " --ticks 20000";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + std::string(GANGLION_HEXAPOD_BINARY) + " " + long_learn + " > /dev/null 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  fs::path killed;
  for (int i = 0; i < 20000 && killed.empty(); ++i) {
    for (const fs::path& f : folders()) {
      if (f != finished && fs::exists(f / "status.json") &&
          nlohmann::json::parse(slurp(f / "status.json")).at("tick").get<long long>() >= 1000) {
        killed = f;
      }
    }
    if (killed.empty()) ::usleep(1000);
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  ASSERT_EQ(nlohmann::json::parse(slurp(killed / "status.json")).at("state"), "running");
  const std::string resumed = runs.string() + "/resumed.log";
  ASSERT_EQ(std::system((std::string(GANGLION_HEXAPOD_BINARY) + " " + long_learn + " > " + resumed + " 2>&1").c_str()), 0);
  EXPECT_NE(slurp(resumed).find("resuming the unfinished run " + killed.string()), std::string::npos) << slurp(resumed);
  EXPECT_EQ(nlohmann::json::parse(slurp(killed / "status.json")).at("state"), "finished");
  EXPECT_EQ(nlohmann::json::parse(slurp(killed / "status.json")).at("tick"), 20000);
  fs::remove(resumed);
  ASSERT_EQ(folders().size(), 2u);
  ASSERT_EQ(run_binary(learn + " --ticks 20"), 0);  // nothing unfinished: a new run
  EXPECT_EQ(folders().size(), 3u);
  EXPECT_EQ(run_binary(learn + " --out " + (runs / "x").string()), 2);
}

// Under systemd (Type=notify) the program says when it is ready and how it stands, on $NOTIFY_SOCKET.
TEST(HexapodCli, TellsSystemdItIsReadyAndHowItStandsOnTheNotifySocket) {
  const fs::path dir = fresh_dir("notify");
  fs::create_directories(dir);
  const fs::path socket_path = dir / "notify.sock";
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", socket_path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  const fs::path run = dir / "run";
  ASSERT_EQ(std::system(("NOTIFY_SOCKET=" + socket_path.string() + " " + GANGLION_HEXAPOD_BINARY +
                         " learn --body paper --seed 3 --ticks 30 --progress-every 10 --quiet --out " + run.string() +
                         " > /dev/null 2>&1").c_str()),
            0);
  std::vector<std::string> messages;
  char buffer[512];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT)) > 0;) messages.emplace_back(buffer, n);
  ::close(fd);
  ASSERT_EQ(messages.size(), 4u);
  EXPECT_EQ(messages[0], "READY=1\nSTATUS=learn " + run.string() + " from tick 0");
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(messages[k].rfind("STATUS=progress: tick " + std::to_string(10 * k) + "/30 legs ", 0), 0u) << messages[k];
    EXPECT_NE(messages[k].find("; energy so far paper "), std::string::npos) << messages[k];
  }
}

TEST(HexapodCli, StatusSaysWhereAFinishedAndAKilledRunStand) {
  const fs::path finished = fresh_dir("status-finished");
  ASSERT_EQ(run_binary("learn --body paper --seed 3 --ticks 30 --quiet --out " + finished.string()), 0);
  const auto status = nlohmann::json::parse(slurp(finished / "status.json"));
  const auto summary = nlohmann::json::parse(slurp(finished / "summary.json"));
  EXPECT_EQ(status.at("state"), "finished");
  EXPECT_EQ(status.at("tick"), 30);
  EXPECT_EQ(status.at("ticks"), 30);
  EXPECT_EQ(status.at("cumulative_reward"), summary.at("cumulative_reward"));
  EXPECT_EQ(status.at("converged"), summary.at("converged"));
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"status", finished.string()}, out, err), 0);
  EXPECT_EQ(out.str().rfind(finished.string() + ": finished at tick 30 of 30, cumulative reward ", 0), 0u) << out.str();

  const fs::path killed = fresh_dir("status-killed");
  ASSERT_TRUE(run_binary_killed_past(
      "learn --body paper --seed 3 --ticks 20000 --checkpoint-every 1000 --quiet --out " + killed.string(), killed, 1000));
  const auto killed_status = nlohmann::json::parse(slurp(killed / "status.json"));
  EXPECT_EQ(killed_status.at("state"), "running");
  EXPECT_GE(killed_status.at("tick").get<long long>(), 1000);
  EXPECT_EQ(killed_status.at("tick").get<long long>() % 1000, 0);  // the last checkpoint's tick
  std::ostringstream none_out, none_err;
  EXPECT_EQ(hexapod_main({"status", (killed / "nothing").string()}, none_out, none_err), 1);
}

// A run folder's JSON without a field it needs is named, file and field, in words (not nlohmann's
// "[json.exception.out_of_range.403]"); config.json with the line and column of the map that lacks it.
TEST(HexapodCli, MalformedRunFolderFilesAreNamedWithTheFieldInWords) {
  const fs::path dir = fresh_dir("malformed-status");
  fs::create_directories(dir);
  std::ofstream(dir / "status.json") << "{\"state\": 3}";
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"status", dir.string()}, out, err), 1);
  EXPECT_EQ(err.str(), "ganglion-hexapod status: " + (dir / "status.json").string() +
                           ": type must be string, but is number\n");
  std::ofstream(dir / "config.json") << "{\"body\": \"paper\"}";
  std::ostringstream resume_out, resume_err;
  EXPECT_EQ(hexapod_main({"learn", "--quiet", "--resume", dir.string()}, resume_out, resume_err), 1);
  EXPECT_EQ(resume_err.str(), "ganglion-hexapod learn: " + (dir / "config.json").string() +
                                ":1:1: field 'rule': is required (literal, paper or improved)\n");
}

}  // namespace
}  // namespace ganglion::apps::hexapod
