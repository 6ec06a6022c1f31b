// ganglion/apps/hexapod/hexapod_dashboard.h — a learn or walk run, and a run folder, on the live dashboard
// (apps/dashboard/dashboard_server.h; docs/dashboard.md).
//
// Contract
//   HexapodDashboard(listen, run, config, profiles, dir, data_dir, threshold, body, out)  starts the server on
//       `listen` ([ADDR:]PORT, loopback unless an address is given) with the page from the shipped data
//       (dashboard/), makes a control token and writes it to dir/dashboard_token (mode 0600), and says on
//       `out` where the page is. A body with a camera (MuJoCo, the robot) is tapped for a thumbnail
//       (hexapod_camera_view.h: 160 px wide, at most 4 a second, GET /api/camera.jpg).
//   record(r, loop)  on the loop's thread, from the tick observer: the tick's row (tick, legs, input and gyro
//       spikes, reward, cumulative reward, G, visual motion, forward, balance lost) is kept; at most every
//       100 ms the rows (the newest 500 of them) go to the server with the weights, the energy so far under
//       each profile and the tripod window, as one batch whose JSON is made on the server's thread, and the
//       newest thumbnail, if one came, is encoded there too. The loop never waits for a client, and nothing
//       it computes depends on the dashboard: a run is bit-identical with or without it.
//   attach(simulator)  adds an input hook that ends the loop's run at the tick boundary while a pause or a
//       checkpoint is asked for, so the program acts on it there and the run goes in its usual chunks.
//   flush(state)  sends what is kept now, with the run's state ("running", "paused", "stopped", "finished").
//   Control (the page, with the token): "pause" and "resume" (paused() is read at each tick boundary),
//       "checkpoint" (take_checkpoint_request() is true once, at the next boundary), "stop" (the program
//       sends itself SIGTERM: exactly the stop that `kill` or systemctl gives, a safe stance on the robot).
//   serve_run_folder(dir, listen, data_dir, out)  `ganglion-hexapod serve DIR`: the page, read-only, over a
//       run folder: its ticks.csv and spikes.csv as the history (a slider walks it), the weights of its last
//       checkpoint, its energy.json when it has finished; a folder that is still being written is re-read
//       every second. Runs until SIGINT or SIGTERM; returns the exit code.
//   The folder's JSON files are read as located trees (runtime/config_tree.h) within kRunConfigFileBound, so a
//   damaged or mistyped one is a ConfigError at FILE:LINE:COL naming the field; keys not shown are not read.
//   read_replay_header(dir)  config.json's body, seed, ticks and rule ("?", 0, 0, "?" when absent), and the
//       gyro threshold in degrees: calibration.json's threshold_deg when the folder has one, else config.json's
//       reward.gyro_threshold (report units, 0.5 when absent) over devices::kReportUnitsPerDegree.
//   read_energy_totals(file)  energy.json's run.profiles[]: each profile's name and total_joules (nullopt when
//       absent or null, as the report writes a total that is not finite).
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/dashboard/dashboard_server.h"
#include "apps/hexapod/hexapod_camera_view.h"
#include "apps/hexapod/hexapod_loop.h"
#include "runtime/energy_profile.h"

namespace ganglion::apps::hexapod {

class HexapodDashboard {
 public:
  HexapodDashboard(const std::string& listen, const std::string& program, const HexapodRunConfig& config,
                   const std::vector<runtime::EnergyProfile>& profiles, const std::filesystem::path& dir,
                   const std::filesystem::path& data_dir, double threshold_deg, devices::Body& body,
                   std::ostream& out);

  void record(const TickRecord& r, HexapodLoop& loop);
  void attach(runtime::Simulator& simulator);
  void flush(HexapodLoop& loop, const std::string& state);

  bool paused() const { return paused_.load(); }
  bool take_checkpoint_request() { return checkpoint_requested_.exchange(false); }

  // One tick as the page draws it.
  struct Row {
    Tick tick;
    std::uint8_t legs;
    bool input, gyro, forward, balance_lost;
    double reward, cumulative, gyro_final, visual;
  };

 private:
  std::string control(const std::string& action);

  std::vector<runtime::EnergyProfile> profiles_;
  std::vector<Row> rows_;
  std::optional<kernels::HexapodNeuronIds> ids_;
  std::chrono::steady_clock::time_point next_flush_{};
  std::atomic<bool> paused_{false};
  std::atomic<bool> checkpoint_requested_{false};
  std::shared_ptr<CameraView> camera_;  // null: a body without a camera
  std::unique_ptr<dashboard::DashboardServer> server_;
};

struct ReplayHeader {
  HexapodRunConfig shown;  // body, seed and ticks as recorded; the rest default
  std::string rule;
  double threshold_deg = 0.0;
};
ReplayHeader read_replay_header(const std::filesystem::path& dir);
std::map<std::string, std::optional<double>> read_energy_totals(const std::filesystem::path& energy_file);

int serve_run_folder(const std::filesystem::path& dir, const std::string& listen, const std::filesystem::path& data_dir,
                     std::ostream& out);

}  // namespace ganglion::apps::hexapod
