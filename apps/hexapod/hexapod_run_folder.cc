#include "apps/hexapod/hexapod_run_folder.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "kernels/hexapod_cpg.h"
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/config_tree.h"
#include "runtime/energy_report.h"
#include "runtime/run_folder.h"
#include "runtime/stop_signals.h"

namespace ganglion::apps::hexapod {
namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& file) { return runtime::read_bounded_json(file, runtime::kRunConfigFileBound); }

std::string read_run_state(const fs::path& status_file) {
  const runtime::ConfigNode tree = runtime::read_json_file(status_file, runtime::kRunConfigFileBound);
  runtime::ConfigMap status(tree, "", "a run status");
  const runtime::ConfigNode& state = status.scalar_node("state", "running, stopped or finished");
  if (state.scalar != "running" && state.scalar != "stopped" && state.scalar != "finished") {
    runtime::config_fail(state.location, status.field("state"),
                         "expected running, stopped or finished, got '" + state.scalar + "'");
  }
  return state.scalar;
}

void write_json(const fs::path& file, const json& j) { runtime::write_file_atomically(file, j.dump(2) + "\n"); }

json status_json(const std::string& state, Tick tick, Tick ticks, double cumulative_reward) {
  return json{{"format_version", 1}, {"state", state}, {"tick", tick}, {"ticks", ticks},
              {"cumulative_reward", cumulative_reward}};
}

json energy_json(const runtime::Counts& counts, const std::vector<runtime::EnergyProfile>& profiles) {
  std::vector<runtime::EnergyReport> reports;
  for (const auto& p : profiles) reports.push_back(runtime::price_counts(counts, p));
  return runtime::energy_report_json(counts, reports);
}

std::string new_run_id(const json& config_file, const json& calibration) {
  return runtime::new_run_id(config_file.dump() + "\n" + calibration.dump());
}

runtime::RunIdentity run_identity(json config_file, const fs::path& file) {
  return runtime::run_identity(std::move(config_file), file, "ganglion-hexapod");
}

LogOffsets read_offsets(std::span<const std::byte> extra, const fs::path& dir) {
  const std::string where = "checkpoint " + (dir / "checkpoint.bin").string();
  if (extra.size() != sizeof(LogOffsets)) throw ConfigError(where, "offsets", "the file offsets section has the wrong size");
  LogOffsets offsets;
  std::memcpy(&offsets, extra.data(), sizeof offsets);
  for (const auto& [name, offset] : {std::pair{"ticks.csv", offsets.ticks}, std::pair{"spikes.csv", offsets.spikes}}) {
    std::error_code error;
    const std::uintmax_t size = fs::file_size(dir / name, error);
    if (error) throw ConfigError((dir / name).string() + ": cannot resume: " + error.message());
    if (offset > size) {
      throw ConfigError(where, std::string("offsets.") + name,
                        std::to_string(offset) + " bytes, past the end of the file (" + std::to_string(size) + " bytes)");
    }
  }
  return offsets;
}

// ---- CsvFile ------------------------------------------------------------------------------------------

CsvFile::CsvFile(const fs::path& path, std::uint64_t keep_bytes, bool resume, const char* header) : path_(path) {
  if (resume) {
    if (!fs::exists(path)) throw ConfigError(path.string() + ": missing; cannot resume");
    fs::resize_file(path, keep_bytes);
    file_ = std::fopen(path.c_str(), "ab");
  } else {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ != nullptr) std::fputs(header, file_);
  }
  if (file_ == nullptr) throw std::runtime_error(path.string() + ": cannot open for writing: " + std::strerror(errno));
}

CsvFile::~CsvFile() {
  if (file_ != nullptr) std::fclose(file_);
}

std::uint64_t CsvFile::flush() {
  if (std::fflush(file_) != 0) throw std::runtime_error(path_.string() + ": write failed: " + std::strerror(errno));
  return static_cast<std::uint64_t>(std::ftell(file_));
}

// ---- RunFolderLog -------------------------------------------------------------------------------------

RunFolderLog::RunFolderLog(const fs::path& dir, bool resume, LogOffsets offsets, Tick ticks, Tick saved_tick)
    : dir_(dir),
      ticks_(ticks),
      offsets_(offsets),
      ticks_csv_(dir / "ticks.csv", offsets.ticks, resume,
                 "tick,leg1,leg2,leg3,leg4,leg5,leg6,legs_moved,gyro_initial,gyro_final,visual,balance_lost,"
                 "forward,reward_gyro,reward_visual,ramp,reward,cumulative_reward\n"),
      spikes_csv_(dir / "spikes.csv", offsets.spikes, resume, "tick,neuron\n"),
      saved_tick_(saved_tick) {}

void RunFolderLog::record(const TickRecord& r, HexapodLoop& loop) {
  cumulative_reward_ = r.cumulative_reward;
  std::FILE* f = ticks_csv_.get();
  std::fprintf(f, "%lld", static_cast<long long>(r.tick));
  for (int k = 0; k < 6; ++k) std::fprintf(f, ",%d", (r.legs >> k) & 1);
  std::fprintf(f, ",%d,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.reward.legs, r.gyro_initial,
               r.gyro_final, r.visual_motion, r.reward.balance_lost ? 1 : 0, r.reward.forward ? 1 : 0, r.reward.gyro,
               r.reward.visual, r.reward.ramp, r.reward.total, r.cumulative_reward);
  if (!ids_) ids_ = kernels::hexapod_neuron_ids(loop.network(), loop.cpg());
  const kernels::HexapodNeuronIds& ids = *ids_;
  for (NeuronId id : loop.simulator().last_spikes()) {
    const char* name = id == ids.input ? "input" : id == ids.gyro ? "gyro" : nullptr;
    if (name != nullptr) {
      std::fprintf(spikes_csv_.get(), "%lld,%s\n", static_cast<long long>(r.tick), name);
    } else if (id >= ids.cpg_first && id < ids.cpg_first + kernels::kHexapodLegs) {
      std::fprintf(spikes_csv_.get(), "%lld,cpg%u\n", static_cast<long long>(r.tick), id - ids.cpg_first + 1);
    } else {  // a circuit's other groups: GROUP[INDEX]
      const runtime::Network& net = loop.network();
      for (GroupId g = 0; g < net.group_count(); ++g) {
        const auto& group = net.group(g);
        if (id < group.first_id() || id >= group.first_id() + group.size()) continue;
        std::fprintf(spikes_csv_.get(), "%lld,%s[%u]\n", static_cast<long long>(r.tick), group.name().c_str(),
                     id - group.first_id());
      }
    }
  }
}

void RunFolderLog::save_state(HexapodLoop& loop) {
  offsets_.ticks = ticks_csv_.flush();
  offsets_.spikes = spikes_csv_.flush();
  const auto* p = reinterpret_cast<const std::byte*>(&offsets_);
  loop.save_checkpoint(dir_ / "checkpoint.bin", std::span<const std::byte>(p, sizeof offsets_));
  saved_tick_ = loop.tick();
  write_json(dir_ / "status.json", status_json("running", saved_tick_, ticks_, cumulative_reward_));
}

void RunFolderLog::save_checkpoint(HexapodLoop& loop) {
  runtime::write_file_atomically(dir_ / "weights" / ("tick_" + std::to_string(loop.tick()) + ".csv"),
                                 weights_csv(loop.weight_matrix()));
  save_state(loop);
}

bool RunSeam::stopping() const { return runtime::stop_signal() != 0; }

// ---- the simulated bodies' seam -----------------------------------------------------------------------

namespace {

class SimulatedSeam final : public RunSeam {
 public:
  explicit SimulatedSeam(const HexapodRunConfig& config) : config_(config) {}
  PreparedBody prepare() override { return prepare_body(config_.body, config_.seed, config_.calibrate, config_.randomize); }
  void start(HexapodLoop& loop) override { runtime::stop_at_tick_boundary(loop.simulator()); }

 private:
  HexapodRunConfig config_;
};

}  // namespace

std::unique_ptr<RunSeam> simulated_seam(const HexapodRunConfig& config) { return std::make_unique<SimulatedSeam>(config); }

}  // namespace ganglion::apps::hexapod
