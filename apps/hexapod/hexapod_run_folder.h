// ganglion/apps/hexapod/hexapod_run_folder.h — the files of a learn or walk run folder (docs/hexapod.md, "The
// run folder"), and the seam between a run and where its body lives.
//
// Contract
//   read_json(file) / write_json(file, j)  a run folder's JSON files: read bounded (runtime/bounded_file.h),
//                       written atomically, pretty-printed.
//   status_json(state, tick, ticks, reward)  status.json: "state" running | stopped | finished, `tick` the
//                       last whole tick saved, `ticks` the run's length.
//   read_run_state(file)  status.json's "state", read as a located tree (runtime/config_tree.h): a damaged file,
//                       or a state that is not one of the three, is a ConfigError at FILE:LINE:COL naming it.
//   energy_json(counts, profiles)  the energy report of `counts` priced with each profile.
//   new_run_id(config, calibration)  runtime::new_run_id (runtime/run_folder.h) of the configuration and of
//                       what the body measured when it was calibrated.
//   run_identity(config, file)  runtime::run_identity of config.json: seed, digest of config.json without its
//                       run_id, and the run_id (ConfigError naming `file` when it has none).
//   RunFolderLog(dir, resume, offsets, ...)  ticks.csv and spikes.csv. A new run writes their headers; a
//                       resume cuts them at the checkpoint's byte offsets (read_offsets checks that each
//                       lies within its file, so a forged offset cannot pad a file with NUL bytes) and
//                       appends. record(r, loop) writes one tick's row and its spikes (the CPG's as cpgN, the
//                       input and gyro neurons by name, a circuit's other groups as GROUP[INDEX]).
//                       save_state(loop) flushes both, writes checkpoint.bin (atomic) with their offsets and
//                       status.json "running"; save_checkpoint(loop) also writes weights/tick_<T>.csv.
//                       saved_tick() is the last tick saved.
//   RunSeam             what run_loop_command needs from the place the body lives, so that the loop and the
//                       run folder know nothing of it: prepare() gives the body (and its calibration);
//                       start(loop) runs once the loop is built; run(loop, ticks) runs ticks; finish() after
//                       the last tick. tick_by_tick(): the folder is saved after every tick (the robot, whose
//                       stop interrupts a tick). handles_signals(): SIGINT/SIGTERM are the seam's to handle;
//                       otherwise the run stops at the next tick boundary and saves (runtime/stop_signals.h).
//                       stopping(): a stop is on its way (a signal by default), so a paused run goes on to it.
//   simulated_seam(config)  the simulated bodies (prepare_body in hexapod_bodies.h); the robot's is in
//                       robot_run.h.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hexapod/hexapod_bodies.h"
#include "apps/hexapod/hexapod_loop.h"
#include "runtime/checkpoint_format.h"
#include "runtime/energy_profile.h"

namespace ganglion::apps::hexapod {

nlohmann::json read_json(const std::filesystem::path& file);
void write_json(const std::filesystem::path& file, const nlohmann::json& j);
std::string read_run_state(const std::filesystem::path& status_file);
nlohmann::json status_json(const std::string& state, Tick tick, Tick ticks, double cumulative_reward);
nlohmann::json energy_json(const runtime::Counts& counts, const std::vector<runtime::EnergyProfile>& profiles);
std::string new_run_id(const nlohmann::json& config_file, const nlohmann::json& calibration);
runtime::RunIdentity run_identity(nlohmann::json config_file, const std::filesystem::path& file);

// The checkpoint's byte offsets into ticks.csv and spikes.csv (its extra section).
struct LogOffsets {
  std::uint64_t ticks = 0;
  std::uint64_t spikes = 0;
};
LogOffsets read_offsets(std::span<const std::byte> extra, const std::filesystem::path& dir);

class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, std::uint64_t keep_bytes, bool resume, const char* header);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  std::FILE* get() { return file_; }
  std::uint64_t flush();  // the file's length after the flush

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

class RunFolderLog {
 public:
  RunFolderLog(const std::filesystem::path& dir, bool resume, LogOffsets offsets, Tick ticks, Tick saved_tick);

  void record(const TickRecord& r, HexapodLoop& loop);
  void save_state(HexapodLoop& loop);
  void save_checkpoint(HexapodLoop& loop);
  Tick saved_tick() const { return saved_tick_; }
  double cumulative_reward() const { return cumulative_reward_; }

 private:
  std::filesystem::path dir_;
  Tick ticks_;
  LogOffsets offsets_;
  CsvFile ticks_csv_;
  CsvFile spikes_csv_;
  Tick saved_tick_;
  double cumulative_reward_ = 0.0;
  std::optional<kernels::HexapodNeuronIds> ids_;  // found at the first record
};

class RunSeam {
 public:
  virtual ~RunSeam() = default;
  virtual PreparedBody prepare() = 0;
  virtual void start(HexapodLoop&) {}
  virtual void run(HexapodLoop& loop, Tick ticks, RunFolderLog&) { loop.run(ticks); }
  virtual void finish() {}
  virtual bool tick_by_tick() const { return false; }
  virtual bool handles_signals() const { return false; }
  virtual bool stopping() const;
};

std::unique_ptr<RunSeam> simulated_seam(const HexapodRunConfig& config);

}  // namespace ganglion::apps::hexapod
