// ganglion/apps/hexapod/hexapod_sweep.h — seeds × learning rates × rules × bodies, on all cores, deterministically.
//
// Contract
//   run_sweep(spec, progress) runs every (body, rule, learning rate, seed) combination, in that nesting order,
//   each as one single-threaded HexapodLoop of spec.ticks ticks. Runs are spread over spec.threads std::threads
//   (0 = all cores); each result lands in its run's slot, so results (and everything derived from them) are
//   identical at any thread count. Seeds are first_seed .. first_seed + seeds − 1. `progress(done, total)` is
//   called from the worker threads (serialised by a mutex). On a physics body (MuJoCo) a run that a device
//   fault ends early (the IMU saturating in a hard fall) keeps its fault message and counts as not converged;
//   on the other bodies any error stops the sweep.
//   Across the ranks of an MPI job (`ranks`, null or a job of one: this process alone), run k of that order
//   (counting from 0) goes to rank k mod P, and each rank spreads its own runs over spec.threads threads.
//   Each rank then sends its runs' records to rank 0 (SweepRanks::gather_to_root, one collective per sweep),
//   so rank 0 returns every run, as one process would; the other ranks return theirs only, the rest
//   unfinished. A record is written field by field in a fixed byte order (integers little-endian, doubles by
//   their bits, JSON as its text, which reads back to the same values), never as a struct's raw bytes.
//   summarise(results, profiles) gives the statistics of summary.json: runs, converged_fraction,
//   median_convergence_tick and median_spikes_to_convergence (over converged runs; null when none),
//   energy_joules per profile (the median, over converged runs, of the whole-network ledger up to the start of
//   the convergence window priced with that profile).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "apps/hexapod/hexapod_loop.h"
#include "runtime/energy_profile.h"

namespace ganglion::apps::hexapod {

struct SweepSpec {
  HexapodRunConfig base{};  // everything but body, rule, learning rate and seed
  std::vector<std::string> bodies{"paper"};
  std::vector<kernels::HexapodRuleKind> rules{kernels::HexapodRuleKind::kPaper};
  std::vector<double> learning_rates{0.1};
  std::uint64_t seeds = 100;
  std::uint64_t first_seed = 1;
  unsigned threads = 0;
};

struct SweepRun {
  std::string body;
  kernels::HexapodRuleKind rule{};
  double learning_rate = 0.0;
  std::uint64_t seed = 0;
  RunOutcome outcome{};
  nlohmann::json physics;  // a MuJoCo body's physics summary (hexapod_bodies.h), null for other bodies
  std::string fault;       // physics bodies: the device fault that ended the run early ("" = none)
  double speed_after_convergence = std::nan("");  // m/s, physics bodies, converged runs
  double scripted_tripod_speed = std::nan("");    // m/s, the scripted tripod on this body (physics bodies)
  nlohmann::json randomization;  // the randomised body's draws (--randomize), null otherwise
  bool finished = false;         // false: a SIGINT/SIGTERM stopped the sweep before or during this run
  int stopped_by = 0;            // unfinished runs: the signal that stopped the rank this run was given to
};

// The processes a sweep spreads over: the ranks of an MPI job (apps/hexapod/main.cc adapts its mpi::Session).
class SweepRanks {
 public:
  virtual ~SweepRanks() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  // A collective: every rank passes its bytes once; rank 0 gets every rank's in rank order, the others nothing.
  virtual std::vector<std::string> gather_to_root(const std::string& bytes) = 0;
  // A collective once rank 0 has written the sweep folder, so that no rank's exit ends the job before that.
  virtual void written() = 0;
};

// After SIGINT or SIGTERM (runtime/stop_signals.h) each run in progress stops at its tick boundary and no run
// starts; the runs that did not finish are returned with finished = false.
// Under MPI a rank stops its own runs on its own signal; rank 0 learns of the others' in the gather.
// `progress` counts this rank's runs.
std::vector<SweepRun> run_sweep(const SweepSpec& spec,
                                const std::function<void(std::size_t done, std::size_t total)>& progress = {},
                                SweepRanks* ranks = nullptr);

nlohmann::json summarise(std::span<const SweepRun> runs, std::span<const runtime::EnergyProfile> profiles);
// The sweep's summary.json: the overall statistics, "per_lr" (same keys per learning rate, in spec order), and
// "per_config" (one entry per body × rule, each with its own per_lr); with --randomize, "randomize" (the factors)
// and "randomization_draws" (one entry per run: body, rule, learning rate, seed and its draws).
nlohmann::json sweep_summary(const SweepSpec& spec, std::span<const SweepRun> runs,
                             std::span<const runtime::EnergyProfile> profiles);

double median(std::vector<double> values);  // NaN for an empty vector; mean of the middle two for even sizes

}  // namespace ganglion::apps::hexapod
