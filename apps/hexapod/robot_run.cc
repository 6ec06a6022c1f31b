#include "apps/hexapod/robot_run.h"

#include <cstdio>
#include <ostream>
#include <string>
#include <utility>

namespace ganglion::apps::hexapod {
namespace fs = std::filesystem;
using nlohmann::json;

std::unique_ptr<RobotSession> open_recorded_robot_session(const HexapodCommand& cmd, const fs::path& dir, bool resume,
                                                          std::ostream& out) {
  const fs::path record = dir / "robot_files.json";
  json recorded;
  RobotConfigChoice choice = find_robot_config(cmd.robot_config);
  if (resume) {
    recorded = read_json(record);
    const json& path = recorded.at("config").at("path");
    if (cmd.robot_config.empty()) {
      choice = path.is_null() ? RobotConfigChoice{"", "the run folder's " + record.string()}
                              : RobotConfigChoice{path.get<std::string>(), "the run folder's " + record.string()};
    }
  }
  RobotConfig config = load_chosen_config(choice, out);
  const json now = robot_files_json(choice, config);
  if (resume) {
    if (const std::string difference = robot_files_difference(recorded, now); !difference.empty()) {
      if (!cmd.adopt_config) {
        throw cli::UsageError("--resume " + dir.string() + ": " + difference + " since the run began (" + record.string() +
                         "); give --adopt-config to go on with the files as they are now");
      }
      out << "robot: adopting the changed files: " << difference << "\n";
    }
  }
  if (!resume || cmd.adopt_config) write_json(record, now);
  return open_robot_session(std::move(config), cmd.fake_bus, cmd.fake_fault, out);
}

PreparedBody prepare_robot_body(RobotSession& robot, const fs::path& dir, bool resume, bool calibrate, std::ostream& out) {
  PreparedBody prepared;
  const fs::path recorded = dir / "calibration.json";
  if (resume) {
    if (fs::exists(recorded)) {
      const devices::BodyCalibration calibration = body_calibration_from_json(read_json(recorded), recorded.string());
      robot.apply_calibration(calibration);
      out << "robot: the calibration the run began with, from " << recorded.string() << " (balance threshold "
          << calibration.threshold_deg << " deg)\n";
    }
  } else if (calibrate) {
    const devices::CalibrationParameters parameters;
    const devices::BodyCalibration calibration = robot.calibrate(parameters);
    prepared.calibration = calibration_json(calibration, parameters);
    prepared.gyro_threshold = calibration.gyro_threshold_report;
    char line[200];
    std::snprintf(line, sizeof line,
                  "robot: calibrated: balance threshold %.2f deg between tripod steps and a 4-leg lift of %.2f deg; "
                  "stride %.2f px\n",
                  calibration.threshold_deg, calibration.lift_excursion_deg, calibration.stride_px);
    out << line << std::flush;
  }
  prepared.body = robot.take_body();
  return prepared;
}

json calibrate_robot(const HexapodCommand& cmd, const fs::path& dir, std::ostream& out) {
  const std::unique_ptr<RobotSession> robot = open_recorded_robot_session(cmd, dir, false, out);
  PreparedBody prepared = prepare_robot_body(*robot, dir, false, true, out);
  prepared.body->deactivate();  // the safe stance, then PWM all-off; the body goes before its session
  return prepared.calibration;
}

namespace {

class RobotSeam final : public RunSeam {
 public:
  RobotSeam(const HexapodCommand& cmd, const fs::path& dir, bool resume, const HexapodRunConfig& config,
            std::ostream& out, std::ostream& err)
      : cmd_(cmd), dir_(dir), resume_(resume), config_(config), out_(out), err_(err) {}

  PreparedBody prepare() override {
    robot_ = open_recorded_robot_session(cmd_, dir_, resume_, out_);
    return prepare_robot_body(*robot_, dir_, resume_, config_.calibrate, out_);
  }
  void start(HexapodLoop& loop) override { robot_->start(loop.simulator().io_context()); }
  void run(HexapodLoop& loop, Tick ticks, RunFolderLog& log) override {
    try {
      loop.run(ticks);
    } catch (const RobotStopped& e) {
      // The legs are parked (safe stance, then PWM off); learning stops at the last whole tick, saved.
      const Tick saved = log.saved_tick();
      err_ << "robot: " << describe(robot_->body().park_result()) << "; learning stopped; checkpoint "
           << (dir_ / "checkpoint.bin").string() << " at tick " << saved << " (tick " << saved
           << " is redone on --resume)\n";
      json status = status_json("stopped", saved, config_.ticks, log.cumulative_reward());
      status["stop"] = e.what();
      write_json(dir_ / "status.json", status);
      throw;
    }
  }
  void finish() override {
    if (auto stop = robot_->body().stop(); stop && stop->cause != RobotStopCause::kFinished) throw RobotStopped(*stop);
  }
  bool stopping() const override { return robot_->body().stop().has_value(); }
  bool tick_by_tick() const override { return true; }
  bool handles_signals() const override { return true; }

 private:
  const HexapodCommand& cmd_;
  fs::path dir_;
  bool resume_;
  HexapodRunConfig config_;
  std::ostream& out_;
  std::ostream& err_;
  std::unique_ptr<RobotSession> robot_;  // outlives the loop: the seam is made before it and dies after it
};

}  // namespace

std::unique_ptr<RunSeam> robot_seam(const HexapodCommand& cmd, const fs::path& dir, bool resume,
                                    const HexapodRunConfig& config, std::ostream& out, std::ostream& err) {
  return std::make_unique<RobotSeam>(cmd, dir, resume, config, out, err);
}

}  // namespace ganglion::apps::hexapod
