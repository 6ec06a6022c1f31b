#include "apps/hexapod/hexapod_dashboard.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/hexapod/hexapod_run_folder.h"
#include "kernels/hexapod_cpg.h"
#include "runtime/bounded_file.h"
#include "runtime/config_tree.h"
#include "runtime/energy_report.h"
#include "runtime/stop_signals.h"

namespace ganglion::apps::hexapod {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::chrono::milliseconds kBatchPeriod{100};
// The newest ticks a batch carries. The page draws 240; a run faster than 5 000 ticks a second (the paper
// body runs at about 70 000) sends each batch's newest 500 and skips the rest, which the run folder has.
constexpr std::size_t kMaxBatchRows = 500;

json rows_json(const std::vector<HexapodDashboard::Row>& rows) {
  json out = json::array();
  for (const auto& r : rows) {
    out.push_back({r.tick, r.legs, r.input ? 1 : 0, r.gyro ? 1 : 0, r.reward, r.cumulative, r.gyro_final, r.visual,
                   r.forward ? 1 : 0, r.balance_lost ? 1 : 0});
  }
  return out;
}

json weights_json(const std::vector<std::vector<float>>& matrix) {
  json pre = json::array(), values = json::array();
  for (std::size_t row = 0; row < matrix.size(); ++row) {
    pre.push_back(std::string(weight_row_name(row)));
    json line = json::array();
    for (float w : matrix[row]) line.push_back(std::isnan(w) ? json(nullptr) : json(w));
    values.push_back(std::move(line));
  }
  return {{"pre", pre}, {"values", values}};
}

json hello_json(const std::string& program, const HexapodRunConfig& c, const fs::path& dir, double threshold_deg,
                const std::vector<runtime::EnergyProfile>& profiles, bool control, bool replay, bool camera) {
  json names = json::array();
  for (const auto& p : profiles) names.push_back(p.name);
  return {{"type", "run"},       {"program", program},  {"dir", dir.string()},
          {"body", c.body},      {"rule", rule_label(c)}, {"seed", c.seed},
          {"ticks", c.ticks},    {"threshold_deg", threshold_deg}, {"report_per_degree", devices::kReportUnitsPerDegree},
          {"profiles", names},   {"control", control},  {"replay", replay}, {"camera", camera}};
}

}  // namespace

HexapodDashboard::HexapodDashboard(const std::string& listen, const std::string& program,
                                   const HexapodRunConfig& config, const std::vector<runtime::EnergyProfile>& profiles,
                                   const fs::path& dir, const fs::path& data_dir, double threshold_deg,
                                   devices::Body& body, std::ostream& out)
    : profiles_(profiles), camera_(CameraView::tap(body)) {
  const std::string token = dashboard::make_token();
  dashboard::write_token_file(dir / "dashboard_token", token);
  dashboard::DashboardOptions options = dashboard::dashboard_options(listen, data_dir, token);
  const std::string address = options.address;
  server_ = std::make_unique<dashboard::DashboardServer>(std::move(options),
                                                         [this](const std::string& action) { return control(action); });
  server_->set_hello(hello_json(program, config, dir, threshold_deg, profiles, true, false, camera_ != nullptr).dump());
  out << "dashboard: " << dashboard::page_url(address, server_->port()) << " (read-only; the control token is in "
      << (dir / "dashboard_token").string() << ")\n"
      << std::flush;
  rows_.reserve(1024);
}

void HexapodDashboard::record(const TickRecord& r, HexapodLoop& loop) {
  if (!ids_) ids_ = kernels::hexapod_neuron_ids(loop.network(), loop.cpg());
  const kernels::HexapodNeuronIds& ids = *ids_;
  Row row{r.tick, r.legs, false, false, r.reward.forward, r.reward.balance_lost, r.reward.total, r.cumulative_reward,
          r.gyro_final, r.visual_motion};
  for (NeuronId id : loop.simulator().last_spikes()) {
    row.input = row.input || id == ids.input;
    row.gyro = row.gyro || id == ids.gyro;
  }
  rows_.push_back(row);
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_flush_) {
    flush(loop, paused() ? "paused" : "running");
    next_flush_ = now + kBatchPeriod;
  }
}

void HexapodDashboard::attach(runtime::Simulator& simulator) {
  simulator.add_input_hook([this](runtime::IoPhase& io) {
    if (paused_.load() || checkpoint_requested_.load()) io.request_stop();
  });
}

void HexapodDashboard::flush(HexapodLoop& loop, const std::string& state) {
  std::vector<Row> rows;
  rows.swap(rows_);
  rows_.reserve(1024);
  if (rows.size() > kMaxBatchRows) rows.erase(rows.begin(), rows.end() - static_cast<std::ptrdiff_t>(kMaxBatchRows));
  json energy = json::object();
  const runtime::Counts counts = loop.simulator().counts();
  for (const auto& p : profiles_) energy[p.name] = runtime::price_counts(counts, p).total_joules;
  const std::optional<Tick> since = loop.tripod_since();
  if (camera_) {
    server_->publish_image([camera = camera_] {
      const std::vector<unsigned char> jpeg = camera->take_jpeg();
      return std::string(jpeg.begin(), jpeg.end());
    });
  }
  server_->publish([rows = std::move(rows), weights = loop.weight_matrix(), energy = std::move(energy), since, state] {
    return json{{"type", "ticks"},
                {"ticks", rows_json(rows)},
                {"weights", weights_json(weights)},
                {"energy", energy},
                {"tripod_since", since ? json(*since) : json(nullptr)},
                {"state", state}}
        .dump();
  });
}

std::string HexapodDashboard::control(const std::string& action) {
  if (auto answer = dashboard::run_control(action, paused_,
                                           "stopping: the program got SIGTERM (the robot goes to its safe stance)")) {
    return *answer;
  }
  if (action == "checkpoint") {
    checkpoint_requested_ = true;
    return json{{"result", "a checkpoint at the next tick boundary"}}.dump();
  }
  throw ConfigError("dashboard", "action", "'" + action + "' is not one of pause, resume, checkpoint, stop");
}

// ---- serve DIR ------------------------------------------------------------------------------------------

namespace {

// The ticks.csv rows from byte `offset` on (whole lines only), with spikes.csv's input and gyro spikes.
struct FolderReader {
  fs::path dir;
  std::uint64_t ticks_offset = 0;
  std::uint64_t spikes_offset = 0;
  std::map<Tick, std::pair<bool, bool>> spikes;  // tick → (input, gyro), for ticks not read yet

  static std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  }

  // New whole lines of `file` from `offset`; the header is skipped at offset 0.
  static std::vector<std::string> new_lines(const fs::path& file, std::uint64_t& offset) {
    std::ifstream in(file, std::ios::binary);
    std::vector<std::string> lines;
    if (!in) return lines;
    in.seekg(static_cast<std::streamoff>(offset));
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a line still being written
      offset += line.size() + 1;
      if (offset == line.size() + 1) continue;  // the header
      lines.push_back(line);
    }
    return lines;
  }

  std::vector<HexapodDashboard::Row> read() {
    for (const std::string& line : new_lines(dir / "spikes.csv", spikes_offset)) {
      const auto c = cells(line);
      if (c.size() != 2) continue;
      auto& flags = spikes[std::strtoll(c[0].c_str(), nullptr, 10)];
      flags.first = flags.first || c[1] == "input";
      flags.second = flags.second || c[1] == "gyro";
    }
    std::vector<HexapodDashboard::Row> rows;
    for (const std::string& line : new_lines(dir / "ticks.csv", ticks_offset)) {
      const auto c = cells(line);
      if (c.size() != 18) continue;
      HexapodDashboard::Row r{};
      r.tick = std::strtoll(c[0].c_str(), nullptr, 10);
      for (int k = 0; k < 6; ++k) r.legs |= static_cast<std::uint8_t>((c[1 + k] == "1" ? 1 : 0) << k);
      r.gyro_final = std::strtod(c[9].c_str(), nullptr);
      r.visual = std::strtod(c[10].c_str(), nullptr);
      r.balance_lost = c[11] == "1";
      r.forward = c[12] == "1";
      r.reward = std::strtod(c[16].c_str(), nullptr);
      r.cumulative = std::strtod(c[17].c_str(), nullptr);
      if (const auto it = spikes.find(r.tick); it != spikes.end()) {
        r.input = it->second.first;
        r.gyro = it->second.second;
        spikes.erase(it);
      }
      rows.push_back(r);
    }
    return rows;
  }
};

// The newest weights the folder holds: final.csv, else the latest checkpoint's, else the initial ones.
json folder_weights(const fs::path& dir) {
  fs::path best;
  Tick best_tick = -1;
  std::error_code error;
  for (const auto& e : fs::directory_iterator(dir / "weights", error)) {
    const std::string name = e.path().filename().string();
    if (name == "final.csv") return weights_json(read_weights_csv(e.path()));
    if (name.rfind("tick_", 0) == 0 && name.size() > 9 && name.substr(name.size() - 4) == ".csv") {
      const Tick t = std::strtoll(name.c_str() + 5, nullptr, 10);
      if (t > best_tick) best_tick = t, best = e.path();
    }
  }
  if (best.empty() && fs::exists(dir / "weights" / "initial.csv")) best = dir / "weights" / "initial.csv";
  return best.empty() ? json(nullptr) : weights_json(read_weights_csv(best));
}

}  // namespace

ReplayHeader read_replay_header(const fs::path& dir) {
  const runtime::ConfigNode config_tree = runtime::read_json_file(dir / "config.json", runtime::kRunConfigFileBound);
  runtime::ConfigMap config(config_tree, "", "a run configuration");
  ReplayHeader header;
  header.shown.body = config.text("body", "?");
  header.shown.seed = static_cast<std::uint64_t>(config.integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  header.shown.ticks = config.integer("ticks", 0, 0, std::numeric_limits<Tick>::max());
  header.rule = config.text("rule", "?");
  double gyro_threshold = 0.5;  // report units
  if (config.has_value("reward")) {
    runtime::ConfigMap reward(*config.get("reward"), config.field("reward"), "the reward parameters");
    gyro_threshold = reward.number("gyro_threshold", gyro_threshold);
  }
  header.threshold_deg = gyro_threshold / devices::kReportUnitsPerDegree;
  if (fs::exists(dir / "calibration.json")) {
    const runtime::ConfigNode calibration_tree =
        runtime::read_json_file(dir / "calibration.json", runtime::kRunConfigFileBound);
    runtime::ConfigMap calibration(calibration_tree, "", "a body calibration");
    header.threshold_deg = calibration.number("threshold_deg", header.threshold_deg);
  }
  return header;
}

std::map<std::string, std::optional<double>> read_energy_totals(const fs::path& energy_file) {
  const runtime::ConfigNode tree = runtime::read_json_file(energy_file, runtime::kRunConfigFileBound);
  runtime::ConfigMap report(tree, "", "an energy report");
  runtime::ConfigMap run(report.require("run", "the run's energy"), report.field("run"), "the run's energy");
  const std::string profiles_field = run.field("profiles");
  const runtime::ConfigNode& profiles = run.require("profiles", "a list of profiles");
  if (profiles.kind != runtime::ConfigNode::Kind::kSequence) {
    runtime::config_fail(profiles.location, profiles_field,
                         std::string("expected a list of profiles, found ") + runtime::ConfigNode::kind_name(profiles.kind));
  }
  std::map<std::string, std::optional<double>> totals;
  for (std::size_t i = 0; i < profiles.items.size(); ++i) {
    runtime::ConfigMap profile(profiles.items[i], profiles_field + "[" + std::to_string(i) + "]", "a profile's energy");
    const std::string name = profile.text("profile", "?");
    totals[name] = profile.has_value("total_joules") ? std::optional(profile.number("total_joules")) : std::nullopt;
  }
  return totals;
}

int serve_run_folder(const fs::path& dir, const std::string& listen, const fs::path& data_dir, std::ostream& out) {
  const ReplayHeader header = read_replay_header(dir);
  dashboard::DashboardOptions options = dashboard::dashboard_options(listen, data_dir, "");
  options.history_bytes = 64 << 20;  // a whole run folder
  const std::string address = options.address;
  dashboard::DashboardServer server(options);
  json hello = hello_json("ganglion-hexapod serve", header.shown, dir, header.threshold_deg, {}, false, true, false);
  hello["rule"] = header.rule;
  server.set_hello(hello.dump());
  out << "dashboard: " << dashboard::page_url(address, server.port()) << " (replay of " << dir.string()
      << ", read-only); SIGINT or SIGTERM ends it\n"
      << std::flush;
  FolderReader reader;
  reader.dir = dir;
  runtime::install_stop_signals();
  for (;;) {
    std::vector<HexapodDashboard::Row> rows = reader.read();
    if (!rows.empty()) {
      const std::string state_name = fs::exists(dir / "status.json") ? read_run_state(dir / "status.json") : "unknown";
      json energy = json::object();
      if (state_name == "finished" && fs::exists(dir / "energy.json")) {
        for (const auto& [profile, joules] : read_energy_totals(dir / "energy.json")) {
          energy[profile] = joules ? json(*joules) : json(nullptr);
        }
      }
      const json weights = folder_weights(dir);
      for (std::size_t first = 0; first < rows.size(); first += 2000) {  // batches of a bounded size
        std::vector<HexapodDashboard::Row> batch(rows.begin() + static_cast<std::ptrdiff_t>(first),
                                                 rows.begin() + static_cast<std::ptrdiff_t>(std::min(rows.size(), first + 2000)));
        server.publish([batch = std::move(batch), weights, energy, state_name] {
          return json{{"type", "ticks"}, {"ticks", rows_json(batch)}, {"weights", weights}, {"energy", energy},
                      {"tripod_since", nullptr}, {"state", state_name}}
              .dump();
        });
      }
    }
    for (int i = 0; i < 10; ++i) {
      if (const int stop = runtime::stop_signal(); stop != 0) return runtime::signal_exit_code(stop);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
}

}  // namespace ganglion::apps::hexapod
