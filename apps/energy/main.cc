// ganglion-energy — spikes-per-joule benchmark: runs a standard workload, counts every operation, prices the
// counts with energy profiles, and reports NeuroBench-style metrics and the host's own cost.
//
//   ganglion-energy --workload hexapod|cuba|random|circuit:FILE [--size N] [--seeds K]
//                   [--profile NAME|FILE]... [--json OUT] [--ticks T] [--activity A] [--watts W]
//                   [--plugin PATH]...
//
// Output: per workload a table on stdout (apps/energy/energy_bench_report.h); with --json the same as
// JSON. Exit status: 0 done; 1 the run failed, the JSON file could not be written, or the workload is
// not in this build; 2 bad flags or values (the message names the flag, apps/energy/energy_options.h), or a
// profile, circuit file or plug-in that cannot be read or is invalid.
#include <exception>
#include <fstream>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "apps/energy/energy_bench_report.h"
#include "apps/energy/energy_options.h"
#include "apps/energy/workloads.h"
#include "runtime/energy_profile.h"
#include "runtime/stop_signals.h"

namespace energy = ganglion::apps::energy;
namespace runtime = ganglion::runtime;

int main(int argc, char** argv) {
  runtime::install_stop_signals();
  energy::EnergyCommandLine command_line;
  if (const auto exit = command_line.parse(ganglion::cli::arguments(argc, argv), std::cout, std::cerr)) return *exit;
  const energy::EnergyOptions& options = command_line.options();
  std::vector<std::string> names = options.profiles;
  if (names.empty()) names = runtime::shipped_energy_profile_names(options.data_directory);
  if (names.empty()) return command_line.usage_error("--profile: no shipped profile found; give one with --profile FILE", std::cerr);
  std::vector<runtime::EnergyProfile> profiles;
  for (const auto& name : names) {
    try {
      profiles.push_back(runtime::find_energy_profile(name, runtime::energy_profile_search_path(options.data_directory)));
    } catch (const ganglion::ConfigError& e) {
      return command_line.usage_error(std::string("--profile: ") + e.what(), std::cerr);
    }
  }

  std::vector<energy::WorkloadResult> results;
  try {
    results = energy::run_workload(options.workload, options.watts);
  } catch (const energy::WorkloadUnavailable& e) {
    std::cerr << "ganglion-energy: " << e.what() << "\n";
    return 1;
  } catch (const ganglion::ConfigError& e) {
    std::cerr << "ganglion-energy: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "ganglion-energy: run failed: out of memory (the workload's network does not fit)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ganglion-energy: run failed: " << e.what() << "\n";
    return 1;
  }

  if (const int stop = runtime::stop_signal(); stop != 0) {
    std::cerr << "ganglion-energy: " << runtime::signal_name(stop) << ": stopped at a tick boundary; no report, "
              << "since a workload cut short would be priced as if it had done less work than it names\n";
    return runtime::signal_exit_code(stop);
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (i > 0) std::cout << "\n";
    std::cout << energy::format_workload(results[i], profiles);
  }
  if (!options.json_file.empty()) {
    std::ofstream out(options.json_file);
    out << energy::energy_bench_json(results, profiles, GANGLION_VERSION).dump(2) << "\n";
    out.close();
    if (!out) {
      std::cerr << "ganglion-energy: " << options.json_file << ": cannot write the JSON report\n";
      return 1;
    }
  }
  return 0;
}
