#include "apps/energy/energy_options.h"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "runtime/integer_flag.h"

namespace ganglion::apps::energy {
namespace {

// Neurons of a cuba or random workload: 2^24 needed over 4 GB, so the bound is a quarter of that.
constexpr std::uint64_t kMaxWorkloadSize = std::uint64_t{1} << 22;

constexpr std::string_view kUsage =
    "usage: ganglion-energy --workload hexapod|cuba|random|circuit:FILE [--size N] [--seeds K]\n"
    "                       [--profile NAME|FILE]... [--json OUT] [--ticks T] [--activity A] [--watts W]\n"
    "                       [--plugin PATH]...\n"
    "\n"
    "Counts every operation of a spiking workload and prices the counts with hardware energy profiles.\n"
    "\n"
    "  --workload W     hexapod: the CPG learning to walk on the paper body (median over seeds);\n"
    "                   cuba: the CUBA benchmark (Brette et al. 2007); random: random sparse networks at\n"
    "                   a fixed activity, 10^3..10^6 neurons unless --size is given; circuit:FILE: a circuit\n"
    "  --size N         neurons (cuba, random), at most 4194304\n"
    "  --seeds K        runs with seeds 1..K (K <= 100000); the report is the median run's (default 1)\n"
    "  --profile P      energy profile name (loihi, truenorth, spinnaker, spinnaker2, paper) or .json file;\n"
    "                   may repeat; default every shipped profile\n"
    "  --data-dir DIR   shipped data (DIR/profiles) before $GANGLION_DATA_DIR and <exe>/../share/ganglion\n"
    "  --json OUT       write the report as JSON to OUT (plot it with apps/energy/plot_energy.py)\n"
    "  --ticks T        ticks a run (default hexapod 1000, cuba 10000, random 100, circuit 1000)\n"
    "  --activity A     random: spike probability of a source a tick, in [0, 1] (default 0.01)\n"
    "  --watts W        host watts for the CPU-time estimate when RAPL cannot be read (default 15)\n"
    "  --plugin PATH    circuit: load a plug-in library before the file (repeatable); the file's own\n"
    "                   plugins: are loaded too, relative to it\n"
    "  --help           print this help and exit\n"
    "  --version        print the version and exit\n"
    "\n"
    "Profile energies are estimates from published figures; host energy is measured with Linux\n"
    "powercap/RAPL when readable, otherwise CPU seconds x watts, labelled an estimate.\n"
    "Exit status: 0 success; 1 the run failed, the JSON file could not be written or the workload is\n"
    "not in this build; 2 bad flags or values, or a profile, circuit file or plug-in that is unreadable or invalid.\n";

template <class T>
T parse_integer(std::string_view flag, std::string_view text, T min, T max) {
  if (const auto value = runtime::parse_integer_flag<T>(text, min, max)) return *value;
  throw UsageError(runtime::integer_flag_message(flag, text, min, max));
}

double parse_number(std::string_view flag, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) {
    throw UsageError(std::string(flag) + ": expected a number, got '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

std::string_view energy_usage() { return kUsage; }

EnergyOptions parse_energy_options(std::span<const std::string_view> args) {
  EnergyOptions o;
  bool have_workload = false;
  bool have_activity = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view flag = args[i];
    std::optional<std::string_view> inline_value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string_view::npos) {
      inline_value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    const auto value = [&]() -> std::string_view {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw UsageError(std::string(flag) + ": missing value");
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      o.help = true;
    } else if (flag == "--version") {
      o.version = true;
    } else if (flag == "--workload") {
      const std::string_view w = value();
      if (w == "hexapod" || w == "cuba" || w == "random") {
        o.workload.kind = std::string(w);
      } else if (w.rfind("circuit:", 0) == 0) {
        if (w.size() == 8) throw UsageError("--workload: circuit: needs a file, as in circuit:FILE");
        o.workload.kind = "circuit";
        o.workload.circuit_file = std::string(w.substr(8));
      } else {
        throw UsageError("--workload: expected hexapod, cuba, random or circuit:FILE, got '" + std::string(w) + "'");
      }
      have_workload = true;
    } else if (flag == "--size") {
      o.workload.size = parse_integer<std::uint64_t>(flag, value(), 1, kMaxWorkloadSize);
    } else if (flag == "--seeds") {
      o.workload.seeds = parse_integer<std::uint64_t>(flag, value(), 1, runtime::kMaxSeedsPerSweep);
    } else if (flag == "--ticks") {
      o.workload.ticks = parse_integer<Tick>(flag, value(), 1, runtime::kMaxTicks);
    } else if (flag == "--profile") {
      const std::string_view p = value();
      if (p.empty()) throw UsageError("--profile: expected a profile name or file, got ''");
      o.profiles.emplace_back(p);
    } else if (flag == "--data-dir") {
      const std::string_view d = value();
      if (d.empty()) throw UsageError("--data-dir: expected a folder, got ''");
      o.data_directory = std::string(d);
    } else if (flag == "--plugin") {
      const std::string_view path = value();
      if (path.empty()) throw UsageError("--plugin: expected a plug-in library path, got ''");
      o.workload.plugins.emplace_back(std::string(path));
    } else if (flag == "--json") {
      const std::string_view f = value();
      if (f.empty()) throw UsageError("--json: expected a file name, got ''");
      o.json_file = std::string(f);
    } else if (flag == "--activity") {
      have_activity = true;
      const std::string_view text = value();
      o.workload.activity = parse_number(flag, text);
      if (o.workload.activity < 0.0 || o.workload.activity > 1.0) {
        throw UsageError("--activity: expected a number in [0, 1], got '" + std::string(text) + "'");
      }
    } else if (flag == "--watts") {
      const std::string_view text = value();
      o.watts = parse_number(flag, text);
      if (!(o.watts > 0.0)) throw UsageError("--watts: expected a number > 0, got '" + std::string(text) + "'");
    } else {
      throw UsageError("unknown flag '" + std::string(flag) + "'");
    }
    if (inline_value && (flag == "--help" || flag == "-h" || flag == "--version")) {
      throw UsageError(std::string(flag) + ": takes no value");
    }
  }
  if (!have_workload && !o.help && !o.version) throw UsageError("--workload: required (hexapod, cuba, random or circuit:FILE)");
  if (!o.workload.plugins.empty() && o.workload.kind != "circuit") {
    throw UsageError("--plugin: only the circuit:FILE workload loads plug-ins");
  }
  if (have_activity && have_workload && o.workload.kind != "random") {
    throw UsageError("--activity: only the random workload has a set activity (the " + o.workload.kind +
                     " workload's comes from its own network)");
  }
  if (o.workload.size && o.workload.kind == "hexapod") {
    throw UsageError("--size: the hexapod workload has a fixed size (8 neurons)");
  }
  return o;
}

}  // namespace ganglion::apps::energy
