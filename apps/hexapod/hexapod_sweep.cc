#include "apps/hexapod/hexapod_sweep.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <string_view>
#include <thread>

#include "apps/hexapod/hexapod_bodies.h"
#include "runtime/checkpoint_format.h"
#include "runtime/energy_report.h"
#include "runtime/stop_signals.h"

namespace ganglion::apps::hexapod {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

namespace {

// One rank's runs as bytes for rank 0, in the checkpoint byte format (runtime/checkpoint_format.h: fixed-width
// little-endian fields, a checksum at the end): the number of runs, then per run its index, whether it finished,
// the signal that stopped it, and (finished runs) every result field in a fixed order. Doubles are their bits,
// JSON its CBOR (exact doubles, NaN included).
void write_number(runtime::CheckpointWriter& w, double v) { w.u64(std::bit_cast<std::uint64_t>(v)); }
double read_number(runtime::CheckpointReader& r) { return std::bit_cast<double>(r.u64()); }
void write_json(runtime::CheckpointWriter& w, const nlohmann::json& j) {
  const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(j);
  w.string(std::string_view(reinterpret_cast<const char*>(cbor.data()), cbor.size()));
}
nlohmann::json read_json(runtime::CheckpointReader& r) { return nlohmann::json::from_cbor(r.string()); }

std::string write_records(const std::vector<std::size_t>& mine, const std::vector<SweepRun>& runs) {
  runtime::CheckpointWriter w;
  w.u64(mine.size());
  for (std::size_t index : mine) {
    const SweepRun& r = runs[index];
    w.u64(index);
    w.u8(r.finished ? 1 : 0);
    w.u64(static_cast<std::uint64_t>(r.stopped_by));
    if (!r.finished) continue;
    const RunOutcome& o = r.outcome;
    w.u8(o.converged ? 1 : 0);
    w.i64(o.convergence_tick);
    w.u64(o.spikes_to_convergence);
    w.counts(o.counts_to_convergence);
    w.counts(o.counts);
    w.u64(o.cpg_spikes);
    write_number(w, o.cumulative_reward);
    w.i64(o.ticks);
    write_json(w, r.physics);
    w.string(r.fault);
    write_number(w, r.speed_after_convergence);
    write_number(w, r.scripted_tripod_speed);
    write_json(w, r.randomization);
  }
  const std::vector<std::byte>& bytes = w.finish();
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// Both ends are this program: a record that does not read back is a broken invariant, reported as the
// reader's ConfigError naming the rank.
void read_records(const std::string& bytes, int rank, int ranks, std::vector<SweepRun>& runs) {
  const auto* first = reinterpret_cast<const std::byte*>(bytes.data());
  runtime::CheckpointReader reader(std::vector<std::byte>(first, first + bytes.size()),
                                   "sweep records of rank " + std::to_string(rank));
  const std::uint64_t count = reader.u64();
  for (std::uint64_t n = 0; n < count; ++n) {
    const std::uint64_t index = reader.u64();
    if (index >= runs.size() || index % static_cast<std::uint64_t>(ranks) != static_cast<std::uint64_t>(rank)) {
      reader.fail("run " + std::to_string(index) + " is not one of this rank's runs");
    }
    SweepRun& r = runs[index];
    r.finished = reader.u8() != 0;
    r.stopped_by = static_cast<int>(reader.u64());
    if (!r.finished) continue;
    RunOutcome& o = r.outcome;
    o.converged = reader.u8() != 0;
    o.convergence_tick = reader.i64();
    o.spikes_to_convergence = reader.u64();
    o.counts_to_convergence = reader.counts();
    o.counts = reader.counts();
    o.cpg_spikes = reader.u64();
    o.cumulative_reward = read_number(reader);
    o.ticks = reader.i64();
    r.physics = read_json(reader);
    r.fault = reader.string();
    r.speed_after_convergence = read_number(reader);
    r.scripted_tripod_speed = read_number(reader);
    r.randomization = read_json(reader);
  }
  reader.finish();
}

}  // namespace

std::vector<SweepRun> run_sweep(const SweepSpec& spec, const std::function<void(std::size_t, std::size_t)>& progress,
                                SweepRanks* ranks) {
  std::vector<SweepRun> runs;
  for (const auto& body : spec.bodies) {
    for (auto rule : spec.rules) {
      for (double lr : spec.learning_rates) {
        for (std::uint64_t s = 0; s < spec.seeds; ++s) runs.push_back({body, rule, lr, spec.first_seed + s, {}, {}, {}, {}, {}, {}});
      }
    }
  }
  // Validate once up front so a bad parameter is one clear error, not one per thread.
  for (const auto& body : spec.bodies) {
    HexapodRunConfig c = spec.base;
    c.body = body;
    for (double lr : spec.learning_rates) {
      c.rule_params.learning_rate = lr;
      validate(c);
      if (c.circuit.file.empty()) continue;
      for (auto rule : spec.rules) {  // the circuit, its overrides and its plug-ins load once, on a cheap body
        c.rule = rule;
        HexapodLoop probe(c, make_body("paper", c.seed));
      }
    }
  }
  // The yardstick for the learned gaits' speed: the scripted tripod, once per physics body.
  for (const auto& body : spec.bodies) {
    if (!is_physics_body_name(body)) continue;
    const double speed = scripted_tripod_speed(body);
    for (auto& r : runs) {
      if (r.body == body) r.scripted_tripod_speed = speed;
    }
  }
  // This rank's share: run k goes to rank k mod P.
  const int rank = ranks != nullptr ? ranks->rank() : 0;
  const int rank_count = ranks != nullptr ? ranks->ranks() : 1;
  std::vector<std::size_t> mine;
  for (std::size_t k = static_cast<std::size_t>(rank); k < runs.size(); k += static_cast<std::size_t>(rank_count)) {
    mine.push_back(k);
  }
  unsigned threads = spec.threads != 0 ? spec.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, mine.size())));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t slot = next.fetch_add(1);
      if (slot >= mine.size() || runtime::stop_signal() != 0) return;
      const std::size_t i = mine[slot];
      try {
        HexapodRunConfig c = spec.base;
        c.body = runs[i].body;
        c.rule = runs[i].rule;
        c.rule_params.learning_rate = runs[i].learning_rate;
        c.seed = runs[i].seed;
        HexapodLoop loop(c);
        runtime::stop_at_tick_boundary(loop.simulator());
        const double start_seconds = body_seconds(loop.body());
        try {
          loop.run(c.ticks);
          if (runtime::stop_signal() != 0 && loop.tick() < c.ticks) {
            next.store(mine.size());
            return;
          }
          runs[i].outcome = loop.finish();
        } catch (const ConfigError& e) {
          // A physics body can fall hard enough to end its run with a device fault (a saturated IMU): that
          // is one run's outcome, counted in the summary. On any other body it is a bug and stops the sweep.
          if (!is_physics_body_name(c.body)) throw;
          runs[i].fault = e.what();
          runs[i].outcome.ticks = loop.tick();
        }
        if (auto physics = physics_summary(loop.body(), start_seconds)) runs[i].physics = std::move(*physics);
        runs[i].randomization = randomization_json(loop.body());
        if (runs[i].outcome.converged) {
          if (auto speed = speed_since_movement(loop.body(), runs[i].outcome.convergence_tick)) {
            runs[i].speed_after_convergence = *speed;
          }
        }
        runs[i].finished = true;
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(mine.size());
        return;
      }
      const std::size_t d = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress(d, mine.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (std::size_t i : mine) {
    if (!runs[i].finished) runs[i].stopped_by = runtime::stop_signal();
  }
  if (rank_count < 2) return runs;
  const std::vector<std::string> records = ranks->gather_to_root(write_records(mine, runs));
  for (int q = 1; q < static_cast<int>(records.size()); ++q) read_records(records[static_cast<std::size_t>(q)], q, rank_count, runs);
  return runs;
}

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json summarise(std::span<const SweepRun> runs, std::span<const runtime::EnergyProfile> profiles) {
  std::vector<double> ticks;
  std::vector<double> spikes;
  std::size_t converged = 0;
  for (const auto& r : runs) {
    if (!r.outcome.converged) continue;
    ++converged;
    ticks.push_back(static_cast<double>(r.outcome.convergence_tick));
    spikes.push_back(static_cast<double>(r.outcome.spikes_to_convergence));
  }
  nlohmann::json j;
  j["runs"] = runs.size();
  j["converged"] = converged;
  j["converged_fraction"] = runs.empty() ? 0.0 : static_cast<double>(converged) / static_cast<double>(runs.size());
  j["median_convergence_tick"] = number_or_null(median(ticks));
  j["median_spikes_to_convergence"] = number_or_null(median(spikes));
  nlohmann::json energy = nlohmann::json::object();
  for (const auto& profile : profiles) {
    std::vector<double> joules;
    for (const auto& r : runs) {
      if (r.outcome.converged) joules.push_back(runtime::price_counts(r.outcome.counts_to_convergence, profile).total_joules);
    }
    energy[profile.name] = number_or_null(median(joules));
  }
  j["energy_joules"] = energy;
  std::vector<double> forward, tilt, speed;
  std::size_t with_falls = 0, faulted = 0;
  for (const auto& r : runs) {
    faulted += r.fault.empty() ? 0 : 1;
    if (r.physics.is_null()) continue;
    if (std::isfinite(r.speed_after_convergence)) speed.push_back(r.speed_after_convergence);
    forward.push_back(r.physics["forward_m"].get<double>());
    tilt.push_back(r.physics["max_tilt_deg"].get<double>());
    with_falls += r.physics["falls"].get<std::int64_t>() > 0 ? 1 : 0;
  }
  if (!forward.empty()) {
    j["physics"] = {{"median_forward_m", median(forward)}, {"median_max_tilt_deg", median(tilt)},
                    {"runs_with_falls", with_falls}, {"runs_with_device_faults", faulted},
                    {"median_speed_after_convergence_mps", number_or_null(median(speed))}};
    // The scripted tripod on the same body, as the yardstick (one body name per summary; mixed: none).
    const std::string& body = runs.front().body;
    const bool one_body = std::all_of(runs.begin(), runs.end(), [&](const SweepRun& r) { return r.body == body; });
    const double scripted = runs.front().scripted_tripod_speed;
    if (one_body && !speed.empty() && std::isfinite(scripted)) {
      j["physics"]["scripted_tripod_speed_mps"] = scripted;
      j["physics"]["speed_ratio_to_scripted_tripod"] = number_or_null(median(speed) / scripted);
    }
  }
  return j;
}

nlohmann::json sweep_summary(const SweepSpec& spec, std::span<const SweepRun> runs,
                             std::span<const runtime::EnergyProfile> profiles) {
  auto per_lr = [&](auto keep) {
    nlohmann::json list = nlohmann::json::array();
    for (double lr : spec.learning_rates) {
      std::vector<SweepRun> subset;
      for (const auto& r : runs) {
        if (r.learning_rate == lr && keep(r)) subset.push_back(r);
      }
      nlohmann::json entry = summarise(subset, profiles);
      entry["learning_rate"] = lr;
      list.push_back(entry);
    }
    return list;
  };
  nlohmann::json j = summarise(runs, profiles);
  j["per_lr"] = per_lr([](const SweepRun&) { return true; });
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& body : spec.bodies) {
    for (auto rule : spec.rules) {
      auto keep = [&](const SweepRun& r) { return r.body == body && r.rule == rule; };
      std::vector<SweepRun> subset;
      for (const auto& r : runs) {
        if (keep(r)) subset.push_back(r);
      }
      nlohmann::json entry = summarise(subset, profiles);
      entry["body"] = body;
      entry["rule"] = rule_label(spec.base.circuit, rule);
      entry["per_lr"] = per_lr(keep);
      configs.push_back(entry);
    }
  }
  j["per_config"] = configs;
  if (spec.base.randomize != 0) {
    j["randomize"] = randomize_text(spec.base.randomize);
    nlohmann::json draws = nlohmann::json::array();
    for (const auto& r : runs) {
      draws.push_back({{"body", r.body}, {"rule", rule_label(spec.base.circuit, r.rule)}, {"learning_rate", r.learning_rate},
                       {"seed", r.seed}, {"draws", r.randomization}});
    }
    j["randomization_draws"] = std::move(draws);
  }
  j["ticks"] = spec.base.ticks;
  j["seeds"] = spec.seeds;
  j["first_seed"] = spec.first_seed;
  j["learning_rates"] = spec.learning_rates;
  return j;
}

}  // namespace ganglion::apps::hexapod
