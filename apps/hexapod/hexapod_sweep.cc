#include "apps/hexapod/hexapod_sweep.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "apps/hexapod/hexapod_bodies.h"
#include "runtime/energy_ledger.h"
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

// One rank's runs as bytes for rank 0: per run its index, whether it finished, the signal that stopped it,
// then (finished runs) every result field in a fixed order. Integers are 8 bytes little-endian, doubles their
// bits, strings a length and their bytes, JSON its CBOR (exact doubles, NaN included).
class RecordWriter {
 public:
  void integer(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) bytes_.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
  }
  void number(double v) { integer(std::bit_cast<std::uint64_t>(v)); }
  void text(std::string_view t) {
    integer(t.size());
    bytes_.append(t);
  }
  void json(const nlohmann::json& j) {
    const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(j);
    text(std::string_view(reinterpret_cast<const char*>(cbor.data()), cbor.size()));
  }
  void counts(const runtime::Counts& c) {
#define GANGLION_WRITE_COUNT(field, kind) integer(c.field);
    GANGLION_ENERGY_COUNTS(GANGLION_WRITE_COUNT)
#undef GANGLION_WRITE_COUNT
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class RecordReader {
 public:
  RecordReader(std::string_view bytes, int rank) : bytes_(bytes), rank_(rank) {}
  bool done() const { return at_ == bytes_.size(); }
  std::uint64_t integer() {
    need(8);
    std::uint64_t v = 0;
    for (int b = 0; b < 8; ++b) v |= std::uint64_t{static_cast<unsigned char>(bytes_[at_ + b])} << (8 * b);
    at_ += 8;
    return v;
  }
  double number() { return std::bit_cast<double>(integer()); }
  std::string text() {
    const std::uint64_t size = integer();
    need(size);
    std::string t(bytes_.substr(at_, size));
    at_ += size;
    return t;
  }
  nlohmann::json json() { return nlohmann::json::from_cbor(text()); }
  runtime::Counts counts() {
    runtime::Counts c;
#define GANGLION_READ_COUNT(field, kind) c.field = integer();
    GANGLION_ENERGY_COUNTS(GANGLION_READ_COUNT)
#undef GANGLION_READ_COUNT
    return c;
  }

 private:
  void need(std::uint64_t size) const {
    // Both ends are this program: a short record is a broken invariant, not bad input.
    if (size > bytes_.size() - at_) {
      throw std::logic_error("sweep: the run records from rank " + std::to_string(rank_) + " end early");
    }
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
  int rank_;
};

void write_record(RecordWriter& w, std::size_t index, const SweepRun& r) {
  w.integer(index);
  w.integer(r.finished ? 1 : 0);
  w.integer(static_cast<std::uint64_t>(r.stopped_by));
  if (!r.finished) return;
  const RunOutcome& o = r.outcome;
  w.integer(o.converged ? 1 : 0);
  w.integer(static_cast<std::uint64_t>(o.convergence_tick));
  w.integer(o.spikes_to_convergence);
  w.counts(o.counts_to_convergence);
  w.counts(o.counts);
  w.integer(o.cpg_spikes);
  w.number(o.cumulative_reward);
  w.integer(static_cast<std::uint64_t>(o.ticks));
  w.json(r.physics);
  w.text(r.fault);
  w.number(r.speed_after_convergence);
  w.number(r.scripted_tripod_speed);
  w.json(r.randomization);
}

void read_records(RecordReader& reader, int rank, int ranks, std::vector<SweepRun>& runs) {
  while (!reader.done()) {
    const std::uint64_t index = reader.integer();
    if (index >= runs.size() || index % static_cast<std::uint64_t>(ranks) != static_cast<std::uint64_t>(rank)) {
      throw std::logic_error("sweep: rank " + std::to_string(rank) + " sent run " + std::to_string(index) +
                             ", which is not one of its runs");
    }
    SweepRun& r = runs[index];
    r.finished = reader.integer() != 0;
    r.stopped_by = static_cast<int>(reader.integer());
    if (!r.finished) continue;
    RunOutcome& o = r.outcome;
    o.converged = reader.integer() != 0;
    o.convergence_tick = static_cast<Tick>(reader.integer());
    o.spikes_to_convergence = reader.integer();
    o.counts_to_convergence = reader.counts();
    o.counts = reader.counts();
    o.cpg_spikes = reader.integer();
    o.cumulative_reward = reader.number();
    o.ticks = static_cast<Tick>(reader.integer());
    r.physics = reader.json();
    r.fault = reader.text();
    r.speed_after_convergence = reader.number();
    r.scripted_tripod_speed = reader.number();
    r.randomization = reader.json();
  }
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
  RecordWriter writer;
  for (std::size_t i : mine) write_record(writer, i, runs[i]);
  const std::vector<std::string> records = ranks->gather_to_root(writer.bytes());
  for (int q = 1; q < static_cast<int>(records.size()); ++q) {
    RecordReader reader(records[static_cast<std::size_t>(q)], q);
    read_records(reader, q, rank_count, runs);
  }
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
