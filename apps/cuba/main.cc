// ganglion-cuba — runs the CUBA benchmark network (Brette et al. 2007, benchmark 2; Brian2's
// examples/CUBA.py) and prints what it counted.
//
//   ganglion-cuba [--seconds S] [--scale K] [--threads T|auto] [--seed N] [--core-size C] [--spikes FILE]
//                 [--energy PROFILE]...
//
// --scale K (1..64) builds 4000·K neurons (3200·K excitatory) at p = 0.02/K, so each neuron keeps its 80
// expected inputs and the weights and rates of the benchmark (kernels/cuba_network.h). Layout: at K = 1,
// 800 neurons a core within Loihi's 4096 fan-in and fan-out (5 cores). At K > 1 no Loihi-sized layout is
// worth running: a core of C neurons receives a row from about 4000·K·(1 − e^(−0.02·C/K)) sources, which
// stays under 4096 only for C ≲ 52 at K = 16 (over 1200 cores, every row about one synapse). So at K > 1
// the fan limits are off and a core holds min(2000·K, 16000) neurons: at least 2 cores, for threads to
// split, and no more neurons a core than make it faster (docs/benchmarks.md, "CUBA at scale").
// --core-size C sets the neurons a core at any K (Loihi's fan limits at K = 1 only); 0 is one core.
//
// Output, one `key: value` a line: spikes, mean_rate_hz, synaptic_operations, simulation_seconds
// (wall-clock of Simulator::run alone: no network build, no file writing), then
// simulation_cpu_seconds (CPU time of the same span, all threads), model_seconds, ticks, neurons, synapses,
// bytes_per_synapse, ticks, threads, seed, then the energy report for each --energy profile (loihi
// when none is given). --spikes writes CSV, header "tick,neuron", one row a spike, neuron = global
// id (0..3200·K−1 excitatory, 3200·K..4000·K−1 inhibitory), after the run.
// Exit status: 0 done; 1 the run or a file failed; 2 bad flags or values (the message names the flag, in
// apps/common/cli.h's form).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "apps/common/cli.h"
#include "kernels/cuba_network.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/mpi/mpi_session.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"

namespace {

namespace cli = ganglion::cli;
namespace kernels = ganglion::kernels;
namespace runtime = ganglion::runtime;

constexpr double kTickSeconds = 1e-4;  // dt = 0.1 ms
constexpr double kMaxSeconds = 1e8;    // 10^12 ticks
constexpr std::uint32_t kMaxScale = 64;

struct Options {
  double seconds = 1.0;
  unsigned threads = 0;  // 0: auto (runtime::auto_thread_count)
  std::uint32_t scale = 1;  // 4000·scale neurons, p = 0.02/scale
  std::uint64_t seed = 1;
  std::uint32_t core_size = 0;  // neurons per core, 0 = one core without limits; kernels::default_cuba_core_size unless given
  std::string spikes_file;
  std::vector<std::string> energy_profiles;
};

void add_options(CLI::App& app, Options& options) {
  app.set_version_flag("--version", std::string("ganglion-cuba ") + GANGLION_VERSION);
  cli::add_number(app, "--seconds", options.seconds, 0.0, kMaxSeconds, true,
                  "model time to simulate, in seconds, in (0, 100000000] (default 1)")
      ->type_name("S");
  cli::add_integer<std::uint32_t>(app, "--scale", options.scale, 1, kMaxScale,
                                  "network size: 4000·K neurons at p = 0.02/K, the same 80 inputs a neuron, K in "
                                  "[1, 64] (default 1)")
      ->type_name("K");
  cli::add_threads(app, options.threads,
                   "worker threads (default auto: one per 50 000 neurons, at most one per core of the network and of "
                   "the machine); spikes are identical at any count");
  cli::add_integer<std::uint64_t>(app, "--seed", options.seed, 0, std::numeric_limits<std::uint64_t>::max(),
                                  "network seed: initial membrane potentials and connectivity (default 1)")
      ->type_name("N");
  cli::add_integer<std::uint32_t>(app, "--core-size", options.core_size, 0, std::numeric_limits<std::uint32_t>::max(),
                                  "neurons per core: at scale 1 within Loihi's 4096 fan-in and fan-out (default 800: 5 "
                                  "cores within Loihi's 1024 compartments), above scale 1 without fan limits (default "
                                  "min(2000·K, 16000)); 0 puts the whole network on one core")
      ->type_name("C");
  app.add_option("--spikes", options.spikes_file,
                 "write spikes as CSV: header tick,neuron; neuron is the global id 0..4000·K-1")
      ->check(cli::not_a_flag())
      ->check(cli::not_empty("a file name"))
      ->type_name("FILE");
  app.add_option("--energy", options.energy_profiles,
                 "price the counts with an energy profile (a name such as loihi, truenorth, spinnaker, spinnaker2, "
                 "paper, or a .json file); may repeat; default loihi")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::not_empty("a profile name or file"))
      ->type_name("PROFILE");
  app.footer(
      "Prints one 'key: value' a line: spikes, mean_rate_hz, synaptic_operations, simulation_seconds (the run "
      "alone), then the network's size, then the energy report.\n"
      "Exit status: 0 success, 1 run or file error, 2 bad flags or values.");
}

void write_spikes(const std::string& file, const std::vector<std::pair<ganglion::Tick, ganglion::NeuronId>>& spikes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(file + ": cannot open for writing");
  std::string text = "tick,neuron\n";
  text.reserve(spikes.size() * 14 + text.size());
  for (const auto& [tick, neuron] : spikes) {
    text += std::to_string(tick);
    text += ',';
    text += std::to_string(neuron);
    text += '\n';
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error(file + ": write failed");
}

// CPU time of all threads; on a loaded machine it shows the work apart from waiting for a core.
double process_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

int run(const Options& options, const std::vector<runtime::EnergyProfile>& profiles, const ganglion::mpi::Session& mpi) {

  kernels::CubaNetworkOptions network_options;
  network_options.seed = options.seed;
  network_options.scale = static_cast<double>(options.scale);
  network_options.limits = kernels::cuba_core_limits(network_options.scale, options.core_size);
  runtime::Network network = kernels::build_cuba_network(network_options);
  const unsigned threads = options.threads != 0 ? options.threads : runtime::auto_thread_count(network);
  runtime::Simulator simulator(network, {.threads = threads, .ranks = mpi.exchange()});

  const auto ticks = static_cast<ganglion::Tick>(std::llround(options.seconds / kTickSeconds));
  std::vector<std::pair<ganglion::Tick, ganglion::NeuronId>> spikes;
  if (!options.spikes_file.empty()) {
    simulator.add_output_hook([&spikes](runtime::IoPhase& io) {
      for (const ganglion::NeuronId neuron : io.spikes()) spikes.emplace_back(io.tick(), neuron);
    });
  }

  // SIGINT/SIGTERM: the report below covers the ticks run, and the exit code says it stopped.
  runtime::stop_at_tick_boundary(simulator);
  const double cpu_start = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  const ganglion::Tick ticks_run = simulator.run(ticks).ticks_run;
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  const double cpu = process_cpu_seconds() - cpu_start;

  const runtime::Counts counts = simulator.counts();
  const double model_seconds = static_cast<double>(ticks_run) * kTickSeconds;
  std::printf("spikes: %llu\n", static_cast<unsigned long long>(counts.spikes));
  std::printf("mean_rate_hz: %.6f\n",
              static_cast<double>(counts.spikes) / (static_cast<double>(network.neuron_count()) * model_seconds));
  std::printf("synaptic_operations: %llu\n", static_cast<unsigned long long>(counts.synaptic_operations));
  std::printf("simulation_seconds: %.6f\n", elapsed.count());
  std::printf("simulation_cpu_seconds: %.6f\n", cpu);
  std::printf("model_seconds: %.6f\n", model_seconds);
  std::printf("ticks: %lld\n", static_cast<long long>(ticks_run));
  std::printf("neurons: %zu\n", network.neuron_count());
  std::printf("synapses: %llu\n", static_cast<unsigned long long>(network.synapse_count()));
  std::printf("bytes_per_synapse: %.3f\n",
              static_cast<double>(network.synapse_bytes()) / static_cast<double>(network.synapse_count()));
  std::printf("cores: %zu\n", network.cores().size());
  std::printf("threads: %u\n", threads);
  std::printf("seed: %llu\n\n", static_cast<unsigned long long>(options.seed));

  std::vector<runtime::EnergyReport> reports;
  for (const auto& profile : profiles) reports.push_back(runtime::price_counts(counts, profile));
  std::fputs(runtime::format_energy_report(counts, reports).c_str(), stdout);
  std::fflush(stdout);

  if (!options.spikes_file.empty() && mpi.is_root()) write_spikes(options.spikes_file, spikes);
  if (const int stop = runtime::stop_signal(); stop != 0) {
    std::cerr << "ganglion-cuba: " << runtime::signal_name(stop) << ": stopped after " << ticks_run << " of " << ticks
              << " ticks; the report above covers them\n";
    return runtime::signal_exit_code(stop);
  }
  return 0;
}

}  // namespace

int cuba_main(int argc, char** argv, const ganglion::mpi::Session& mpi) {
  runtime::install_stop_signals();
  Options options;
  CLI::App app(
      "Runs the CUBA benchmark network (Brette et al. 2007, benchmark 2): 4000 current-based LIF neurons, 3200 "
      "excitatory and 800 inhibitory, connection probability 0.02, dt 0.1 ms; --scale K makes it 4000·K neurons "
      "at probability 0.02/K.",
      "ganglion-cuba");
  add_options(app, options);
  if (const auto exit = cli::parse_command_line(app, cli::arguments(argc, argv), std::cout, std::cerr)) return *exit;
  if (app.count("--core-size") == 0) options.core_size = kernels::default_cuba_core_size(options.scale);
  if (options.energy_profiles.empty()) options.energy_profiles.emplace_back("loihi");
  // Profiles first: a bad name is a usage error and should not cost a run.
  std::vector<runtime::EnergyProfile> profiles;
  for (const auto& name : options.energy_profiles) {
    try {
      profiles.push_back(runtime::find_energy_profile(name));
    } catch (const ganglion::ConfigError& e) {
      return cli::report_usage_error(app, std::string("--energy: ") + e.what(), std::cerr);
    }
  }
  try {
    return run(options, profiles, mpi);
  } catch (const std::bad_alloc&) {
    std::cerr << "ganglion-cuba: out of memory (the network does not fit)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ganglion-cuba: " << e.what() << "\n";
    return 1;
  }
}

int main(int argc, char** argv) {
  ganglion::mpi::Session mpi(argc, argv, "ganglion-cuba");
  return mpi.finish(cuba_main(argc, argv, mpi));
}
