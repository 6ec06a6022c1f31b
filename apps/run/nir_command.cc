// ganglion/apps/run/nir_command.cc — see nir_command.h.
#include "apps/run/nir_command.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>

#include "apps/common/cli.h"
#include "kernels/nir/run_nir.h"
#include "kernels/nir_neuron.h"
#include "runtime/plugin_api.h"

namespace ganglion::apps::run {
namespace {

using kernels::NirNeuron;

constexpr std::int64_t kMaxNirSteps = std::int64_t{1} << 32;  // each step's input and output rows are held

CLI::Validator input_spec() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.front() == '=' || text.back() == '=') {
          return "expected FILE.npy or NAME=FILE.npy, got '" + text + "'";
        }
        return {};
      },
      "", "");
}

}  // namespace

int run_nir_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    runtime::RankExchange* ranks) {
  nir::NirRunOptions o;
  o.ranks = ranks;
  std::string reset = "value", current = "previous", integration = "euler";
  std::vector<std::string> inputs;
  CLI::App app("Runs a NIR graph file (HDF5, NIR 0.2 to 1.0.7 and later; see docs/nir.md).", "ganglion-run");
  app.set_version_flag("--version", std::string("ganglion-run ") + GANGLION_VERSION + " (plug-in API " +
                                        std::to_string(runtime::kPluginApiVersion) + ")");
  app.add_option("MODEL.nir", o.model, "the graph")->required()->type_name("");
  cli::add_number(app, "--dt", o.dt, 0.0, 1e6, true,
                  "the time step in seconds, in (0, 1000000]; NIR files carry none (1e-4 for the NIR paper's graphs)")
      ->required()
      ->type_name("SECONDS");
  cli::add_integer<std::int64_t>(app, "--ticks", o.ticks, 1, kMaxNirSteps, "NIR steps to run, in [1, 4294967296]")
      ->required();
  app.add_option("--out", o.out, "run folder; created if missing, refused (exit 2) if it holds anything")
      ->check(cli::not_a_flag())
      ->required()
      ->type_name("DIR");
  app.add_flag("--force", o.force, "empty an existing --out folder first (a fresh start)");
  app.add_option("--input", inputs,
                 "FILE.npy: the array for the graph's only Input node, shape (N, *shape), values 0/1; "
                 "NAME=FILE.npy: the array for the Input node NAME (repeatable)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->check(input_spec())
      ->type_name("[NAME=]FILE");
  cli::add_threads(app, o.threads,
                   "worker threads (default auto: one per 50 000 neurons, at most one per core of the network and of "
                   "the machine; results are identical at any count)");
  cli::add_integer<std::uint64_t>(app, "--seed", o.seed, 0, std::numeric_limits<std::int64_t>::max(),
                                  "network seed (default 1)")
      ->type_name("S");
  app.add_option("--reset", reset, "value (default: v = v_reset, NIR >= 1.0.6) or subtract (v = v - v_threshold)")
      ->check(cli::one_of(NirNeuron::parse_reset, "value or subtract"))
      ->type_name("MODE");
  app.add_option("--current", current, "previous (default: NIR's reference Euler) or updated (snnTorch, Norse, Lava)")
      ->check(cli::one_of(NirNeuron::parse_current, "previous or updated"))
      ->type_name("ORDER");
  app.add_option("--integration", integration,
                 "euler (default, as NIR's reference) or exact (the ODEs solved over each step, input held; LI, LIF, "
                 "CubaLI, CubaLIF; not with --current updated)")
      ->check(cli::one_of(NirNeuron::parse_integration, "euler or exact"))
      ->type_name("METHOD");
  app.add_option("--energy", o.energy, "energy profile name or path (repeatable; default loihi)")
      ->check(cli::not_a_flag())
      ->allow_extra_args(false)
      ->type_name("PROFILE");
  app.add_flag("--quiet", o.quiet, "do not print the energy report");
  app.footer("exit codes: 0 ok, 1 run failed, 2 usage error, 3 model/input/profile rejected");
  if (const auto exit = cli::parse_command_line(app, args, out, err)) return *exit;

  o.reset = *NirNeuron::parse_reset(reset);
  o.current = *NirNeuron::parse_current(current);
  o.integration = *NirNeuron::parse_integration(integration);
  if (o.integration == NirNeuron::Integration::kExact && o.current == NirNeuron::Current::kUpdated) {
    return cli::report_usage_error(
        app, "--current updated is an Euler order; --integration exact moves the current and v together", err);
  }
  for (const std::string& spec : inputs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) {
      o.inputs.emplace_back("", spec);
    } else {
      o.inputs.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
    }
  }
  return nir::run_nir(o, out, err);
}

}  // namespace ganglion::apps::run
