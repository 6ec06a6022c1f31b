// ganglion/apps/energy/energy_options.cc — see energy_options.h.
#include "apps/energy/energy_options.h"

#include <ostream>

#include "runtime/integer_flag.h"

namespace ganglion::apps::energy {
namespace {

// Neurons of a cuba or random workload: 2^24 needed over 4 GB, so the bound is a quarter of that.
constexpr std::uint64_t kMaxWorkloadSize = std::uint64_t{1} << 22;

CLI::Validator workload_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text == "hexapod" || text == "cuba" || text == "random") return {};
        if (text == "circuit:") return "circuit: needs a file, as in circuit:FILE";
        if (text.starts_with("circuit:")) return {};
        return "expected hexapod, cuba, random or circuit:FILE, got '" + text + "'";
      },
      "", "");
}

}  // namespace

// A host's power draw: a rack of servers at most, so a typing slip ("15e9") is refused.
constexpr double kMaxHostWatts = 100'000.0;

EnergyCommandLine::EnergyCommandLine()
    : app_("Counts every operation of a spiking workload and prices the counts with hardware energy profiles.",
           "ganglion-energy") {
  app_.set_version_flag("--version", std::string("ganglion-energy ") + GANGLION_VERSION);
  app_.add_option("--workload", workload_,
                  "hexapod: the CPG learning to walk on the paper body (median over seeds); cuba: the CUBA benchmark "
                  "(Brette et al. 2007); random: random sparse networks at a fixed activity, 10^3..10^6 neurons "
                  "unless --size is given; circuit:FILE: a circuit")
      ->required()
      ->check(workload_name())
      ->type_name("W");
  cli::add_integer<std::uint64_t>(app_, "--size", size_, 1, kMaxWorkloadSize,
                                  "neurons (cuba, random), in [1, 4194304]");
  cli::add_integer<std::uint64_t>(app_, "--seeds", options_.workload.seeds, 1, runtime::kMaxSeedsPerSweep,
                                  "runs with seeds 1..K, K in [1, 100000]; the report is the median run's (default 1)")
      ->type_name("K");
  app_.add_option("--profile", options_.profiles,
                  "energy profile name (loihi, truenorth, spinnaker, spinnaker2, paper) or .json file; may repeat; "
                  "default every shipped profile")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::not_empty("a profile name or file"))
      ->type_name("P");
  app_.add_option("--data-dir", options_.data_directory,
                  "shipped data (DIR/profiles) before $GANGLION_DATA_DIR and <exe>/../share/ganglion")
      ->check(cli::not_a_flag())
      ->check(cli::not_empty("a folder"))
      ->type_name("DIR");
  app_.add_option("--json", options_.json_file,
                  "write the report as JSON to OUT (plot it with apps/energy/plot_energy.py)")
      ->check(cli::not_a_flag())
      ->check(cli::not_empty("a file name"))
      ->type_name("OUT");
  cli::add_integer<Tick>(app_, "--ticks", ticks_, 1, runtime::kMaxTicks,
                         "ticks a run, in [1, 2^40] (default hexapod 1000, cuba 10000, random 100, circuit 1000)")
      ->type_name("T");
  cli::add_number(app_, "--activity", options_.workload.activity, 0.0, 1.0, false,
                  "random: spike probability of a source a tick, in [0, 1] (default 0.01)")
      ->type_name("A");
  cli::add_number(app_, "--watts", options_.watts, 0.0, kMaxHostWatts, true,
                  "host watts for the CPU-time estimate when RAPL cannot be read, in (0, 100000] (default 15)")
      ->type_name("W");
  app_.add_option("--plugin", plugins_,
                  "circuit: load a plug-in library before the file (repeatable); the file's own plugins: are loaded "
                  "too, relative to it")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(cli::not_empty("a plug-in library path"))
      ->type_name("PATH");
  app_.footer(
      "Profile energies are estimates from published figures; host energy is measured with Linux powercap/RAPL when "
      "readable, otherwise CPU seconds x watts, labelled an estimate.\n"
      "Exit status: 0 success; 1 the run failed, the JSON file could not be written or the workload is not in this "
      "build; 2 bad flags or values, or a profile, circuit file or plug-in that is unreadable or invalid.");
}

std::optional<int> EnergyCommandLine::parse(const std::vector<std::string>& args, std::ostream& out,
                                            std::ostream& err) {
  if (const auto exit = cli::parse_command_line(app_, args, out, err)) return exit;
  if (workload_.starts_with("circuit:")) {
    options_.workload.kind = "circuit";
    options_.workload.circuit_file = workload_.substr(8);
  } else {
    options_.workload.kind = workload_;
  }
  if (app_.count("--size") > 0) options_.workload.size = size_;
  if (app_.count("--ticks") > 0) options_.workload.ticks = ticks_;
  options_.workload.plugins.assign(plugins_.begin(), plugins_.end());
  try {
    check();
  } catch (const cli::UsageError& e) {
    return usage_error(e.what(), err);
  }
  return std::nullopt;
}

void EnergyCommandLine::check() const {
  const std::string& kind = options_.workload.kind;
  if (!plugins_.empty() && kind != "circuit") throw cli::UsageError("--plugin: only the circuit:FILE workload loads plug-ins");
  if (app_.count("--activity") > 0 && kind != "random") {
    throw cli::UsageError("--activity: only the random workload has a set activity (the " + kind +
                          " workload's comes from its own network)");
  }
  if (options_.workload.size && kind == "hexapod") {
    throw cli::UsageError("--size: the hexapod workload has a fixed size (8 neurons)");
  }
}

int EnergyCommandLine::usage_error(const std::string& message, std::ostream& err) const {
  return cli::report_usage_error(app_, message, err);
}

}  // namespace ganglion::apps::energy
