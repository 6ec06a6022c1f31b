// ganglion-cuba — runs the CUBA benchmark network (Brette et al. 2007, benchmark 2; Brian2's
// examples/CUBA.py) and prints what it counted.
//
//   ganglion-cuba [--seconds S] [--threads N] [--seed K] [--spikes FILE] [--energy PROFILE]...
//
// Output, one `key: value` a line: spikes, mean_rate_hz, synaptic_operations, simulation_seconds
// (wall-clock of Simulator::run alone: no network build, no file writing), then
// simulation_cpu_seconds (CPU time of the same span, all threads), model_seconds, ticks, neurons, synapses,
// bytes_per_synapse, ticks, threads, seed, then the energy report for each --energy profile (loihi
// when none is given). --spikes writes CSV, header "tick,neuron", one row a spike, neuron = global
// id (0..3199 excitatory, 3200..3999 inhibitory), after the run.
// Exit status: 0 done; 1 the run or a file failed; 2 bad flags or values (the message names the flag).
#include <charconv>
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
#include <string_view>
#include <utility>
#include <vector>

#include "kernels/cuba_network.h"
#include "runtime/energy_profile.h"
#include "runtime/energy_report.h"
#include "runtime/integer_flag.h"
#include "runtime/mpi/mpi_session.h"
#include "runtime/simulator.h"
#include "runtime/stop_signals.h"

namespace {

namespace kernels = ganglion::kernels;
namespace runtime = ganglion::runtime;

constexpr double kTickSeconds = 1e-4;  // dt = 0.1 ms

constexpr std::string_view kUsage =
    "usage: ganglion-cuba [--seconds S] [--threads N|auto] [--seed K] [--core-size C] [--spikes FILE]\n"
    "                     [--energy PROFILE]...\n"
    "\n"
    "Runs the CUBA benchmark network (Brette et al. 2007, benchmark 2): 4000 current-based LIF neurons,\n"
    "3200 excitatory and 800 inhibitory, connection probability 0.02, dt 0.1 ms.\n"
    "\n"
    "  --seconds S       model time to simulate, in seconds (default 1)\n"
    "  --threads N|auto  worker threads (default auto: one per 50 000 neurons, at most one per core of\n"
    "                    the network and of the machine); spikes are identical at any N\n"
    "  --seed K          network seed: initial membrane potentials and connectivity (default 1)\n"
    "  --core-size C     neurons per core (default 800: 5 cores within Loihi's 1024 compartments);\n"
    "                    0 puts the whole network on one core, without Loihi's limits\n"
    "  --spikes FILE     write spikes as CSV: header tick,neuron; neuron is the global id 0..3999\n"
    "  --energy PROFILE  price the counts with an energy profile (a name such as loihi, truenorth,\n"
    "                    spinnaker, spinnaker2, paper, or a .json file); may repeat; default loihi\n"
    "  --help            print this help and exit\n"
    "  --version         print the version and exit\n"
    "\n"
    "Prints one 'key: value' a line: spikes, mean_rate_hz, synaptic_operations, simulation_seconds\n"
    "(the run alone), then the network's size, then the energy report.\n"
    "Exit status: 0 success, 1 run or file error, 2 bad flags or values.\n";

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  double seconds = 1.0;
  unsigned threads = 0;  // 0: auto (runtime::auto_thread_count)
  std::uint64_t seed = 1;
  std::uint32_t core_size = 800;  // neurons per core; 0 = one core without limits
  std::string spikes_file;
  std::vector<std::string> energy_profiles;
  bool help = false;
  bool version = false;
};

template <class T>
T parse_integer(std::string_view flag, std::string_view text, T min, T max) {
  if (const auto value = runtime::parse_integer_flag<T>(text, min, max)) return *value;
  throw UsageError(runtime::integer_flag_message(flag, text, min, max));
}

double parse_seconds(std::string_view flag, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value) || value <= 0.0) {
    throw UsageError(std::string(flag) + ": expected a positive number of seconds, got '" + std::string(text) + "'");
  }
  if (value / kTickSeconds > 1e12) throw UsageError(std::string(flag) + ": " + std::string(text) + " s is too long");
  return value;
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    std::string_view flag = argv[i];
    std::string_view value;
    bool inline_value = false;
    if (const auto eq = flag.find('='); flag.starts_with("--") && eq != std::string_view::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
      inline_value = true;
    }
    const auto take = [&]() -> std::string_view {
      if (inline_value) return value;
      if (i + 1 >= argc) throw UsageError(std::string(flag) + ": needs a value");
      return argv[++i];
    };
    if (flag == "--help" || flag == "-h") {
      options.help = true;
    } else if (flag == "--version") {
      options.version = true;
    } else if (flag == "--seconds") {
      options.seconds = parse_seconds(flag, take());
    } else if (flag == "--threads") {
      const std::string_view text = take();
      options.threads = text == "auto" ? 0 : parse_integer<unsigned>(flag, text, 1, runtime::kMaxThreads);
    } else if (flag == "--seed") {
      options.seed = parse_integer<std::uint64_t>(flag, take(), 0, std::numeric_limits<std::uint64_t>::max());
    } else if (flag == "--core-size") {
      options.core_size = parse_integer<std::uint32_t>(flag, take(), 0, std::numeric_limits<std::uint32_t>::max());
    } else if (flag == "--spikes") {
      options.spikes_file = std::string(take());
      if (options.spikes_file.empty()) throw UsageError("--spikes: needs a file name");
    } else if (flag == "--energy") {
      options.energy_profiles.emplace_back(take());
      if (options.energy_profiles.back().empty()) throw UsageError("--energy: needs a profile name or file");
    } else {
      throw UsageError("unknown flag '" + std::string(flag) + "' (see --help)");
    }
  }
  if (options.energy_profiles.empty()) options.energy_profiles.emplace_back("loihi");
  return options;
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

int run(const Options& options, const ganglion::mpi::Session& mpi) {
  // Profiles first: a bad name is a usage error and should not cost a run.
  std::vector<runtime::EnergyProfile> profiles;
  for (const auto& name : options.energy_profiles) {
    try {
      profiles.push_back(runtime::find_energy_profile(name));
    } catch (const ganglion::ConfigError& e) {
      throw UsageError(std::string("--energy: ") + e.what());
    }
  }

  kernels::CubaNetworkOptions network_options;
  network_options.seed = options.seed;
  if (options.core_size == 0) {
    network_options.limits = runtime::CoreLimits::unlimited();
  } else {
    network_options.limits.compartments = options.core_size;
  }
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
  try {
    options = parse_options(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "ganglion-cuba: " << e.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << kUsage;
    return 0;
  }
  if (options.version) {
    std::cout << "ganglion-cuba " << GANGLION_VERSION << "\n";
    return 0;
  }
  try {
    return run(options, mpi);
  } catch (const UsageError& e) {
    std::cerr << "ganglion-cuba: " << e.what() << "\n";
    return 2;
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
