// ganglion/apps/energy/energy_options.h — the command line of ganglion-energy.
//
// Contract
//   EnergyCommandLine declares ganglion-energy's flags on its CLI::App (apps/common/cli.h) and parse(args)
//   reads the arguments after the program name into options():
//     --workload hexapod|cuba|random|circuit:FILE   required (unless --help or --version)
//     --size N        neurons, in [1, 4194304] (cuba, random; random without --size sweeps 10^3..10^6)
//     --seeds K       runs with seeds 1..K, in [1, runtime::kMaxSeedsPerSweep] (default 1)
//     --profile P     a profile name or a .json file; may repeat; default every shipped profile
//     --json OUT      also write the JSON report to OUT
//     --ticks T       ticks a run, in [1, runtime::kMaxTicks] (default: hexapod 1000, cuba 10000, random 100,
//                     circuit 1000)
//     --activity A    random: spike probability of a source a tick, in [0, 1] (default 0.01)
//     --watts W       host power for the CPU-time estimate when RAPL is unreadable, > 0 (default 15)
//     --data-dir DIR  shipped data folder searched first (runtime/data_directory.h)
//     --plugin PATH   circuit only: a plug-in loaded before the circuit file; may repeat
//     --help, --version
//   `--flag=value` is accepted as well as `--flag value`. parse() returns std::nullopt to go on and run, or
//   the exit code: 0 after --help or --version (printed to `out`), 2 after a refusal printed to `err` as
//   "ganglion-energy: --size: expected an integer in [1, 4194304], got 'ten' (see ganglion-energy --help)".
//   Flags the workload would ignore (--activity but for random, --plugin but for circuit, --size for
//   hexapod) are refused the same way. usage_error() prints a later usage error (a profile that cannot be
//   read) in that form and returns 2.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/cli.h"
#include "apps/energy/host_meter.h"
#include "apps/energy/workloads.h"

namespace ganglion::apps::energy {

struct EnergyOptions {
  WorkloadSpec workload{};
  std::vector<std::string> profiles;  // empty: every shipped profile
  std::string json_file;
  std::string data_directory;         // --data-dir; empty: $GANGLION_DATA_DIR, then <exe>/../share/ganglion
  double watts = kDefaultHostWatts;
};

class EnergyCommandLine {
 public:
  EnergyCommandLine();
  EnergyCommandLine(const EnergyCommandLine&) = delete;
  EnergyCommandLine& operator=(const EnergyCommandLine&) = delete;

  std::optional<int> parse(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
  int usage_error(const std::string& message, std::ostream& err) const;
  const EnergyOptions& options() const { return options_; }

 private:
  void check() const;  // the flags that do not apply to the workload: cli::UsageError

  CLI::App app_;
  EnergyOptions options_;
  std::string workload_;  // as given: hexapod, cuba, random or circuit:FILE
  std::uint64_t size_ = 0;
  Tick ticks_ = 0;
  std::vector<std::string> plugins_;
};

}  // namespace ganglion::apps::energy
