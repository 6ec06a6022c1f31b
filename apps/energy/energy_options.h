// ganglion/apps/energy/energy_options.h — the command line of ganglion-energy.
//
// Contract
//   parse_energy_options(args) reads the arguments after the program name:
//     --workload hexapod|cuba|random|circuit:FILE   required (unless --help or --version)
//     --size N        neurons, integer >= 1 (cuba, random; random without --size sweeps 10^3..10^6)
//     --seeds K       runs with seeds 1..K, integer >= 1 (default 1)
//     --profile P     a profile name or a .json file; may repeat; default every shipped profile
//     --json OUT      also write the JSON report to OUT
//     --ticks T       ticks a run, integer >= 1 (default: hexapod 1000, cuba 10000, random 100, circuit 1000)
//     --activity A    random: spike probability of a source a tick, in [0, 1] (default 0.01)
//     --watts W       host power for the CPU-time estimate when RAPL is unreadable, > 0 (default 15)
//     --data-dir DIR  shipped data folder searched first (runtime/data_directory.h)
//     --plugin PATH   circuit only: a plug-in loaded before the circuit file; may repeat
//     --help, --version
//   `--flag=value` is accepted as well as `--flag value`. Anything wrong throws UsageError whose message
//   names the flag ("--size: expected an integer >= 1, got 'ten'", "unknown flag '--sise'"); main exits 2.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "apps/energy/host_meter.h"
#include "apps/energy/workloads.h"

namespace ganglion::apps::energy {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EnergyOptions {
  WorkloadSpec workload{};
  std::vector<std::string> profiles;  // empty: every shipped profile
  std::string json_file;
  std::string data_directory;         // --data-dir; empty: $GANGLION_DATA_DIR, then <exe>/../share/ganglion
  double watts = kDefaultHostWatts;
  bool help = false;
  bool version = false;
};

EnergyOptions parse_energy_options(std::span<const std::string_view> args);
std::string_view energy_usage();

}  // namespace ganglion::apps::energy
