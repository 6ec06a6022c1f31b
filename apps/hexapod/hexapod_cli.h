// ganglion/apps/hexapod/hexapod_cli.h — the ganglion-hexapod command line (docs/hexapod.md).
//
// Contract
//   hexapod_main(argc, argv, out, err) runs one command (learn, walk, replay, status, sweep, serve, calibrate;
//   probe and servo with the robot body) and returns the exit code: 0 success, or --help / --version printed;
//   1 a run failed (I/O, body, checkpoint); 2 usage error (unknown command or flag, a flag of another command,
//   a bad or missing value, flags that exclude each other: the message names the flag and the command's
//   --help), or an --out folder that exists and is not empty without --force (runtime/run_folder.h); 3 replay
//   printed the run but the plots could not be made.
//   The command line is a CLI::App (apps/common/cli.h) with one subcommand per command, each taking exactly
//   its flags and printing its own --help; integers are read by the strict reader ("010" is 10, "1e3" and
//   anything out of range are refused before anything runs). A flag given twice is refused, except the
//   repeatable --plugin and --set, and so is a flag where a text value belongs ("--out --quiet").
//   --help-all prints every command's help (the man page is made from it).
//   In an MPI job of more than one rank (`ranks`), sweep shares its runs among the ranks
//   (apps/hexapod/hexapod_sweep.h) and rank 0 writes the sweep folder; every other command is refused on
//   every rank with exit 2, "ganglion-hexapod: learn runs in one process; only sweep spreads over MPI
//   ranks ...", before it writes anything.
//   read_hexapod_command_line(args, command, out, err) reads the arguments after the program name into
//   `command`: std::nullopt to run it, else the exit code after printing help or the version to `out` (0) or
//   the refusal to `err` (2), as "ganglion-hexapod: MESSAGE (see ganglion-hexapod COMMAND --help)".
//   parse_hexapod_args(args) is the same for callers that run in memory (tests, the Python module): the
//   HexapodCommand, or cli::UsageError whose message is the refusal without the program's name; --help and
//   --version are refused too (they run nothing).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/cli.h"
#include "apps/hexapod/hexapod_sweep.h"
#include "runtime/checkpoint_format.h"

namespace ganglion::apps::hexapod {

// probe and servo (apps/hexapod/robot_commands.h; builds with the robot body).
struct RobotToolCommand {
  std::string bus;        // --bus PATH ("" = the config's bus)
  std::string config;     // --config FILE ("" = GANGLION_CONFIG, /etc, defaults)
  bool fake_bus = false;  // --fake-bus
  int channel = 0;        // servo --channel C
  int counts = 0;         // servo --counts N
  bool off = false;       // servo --off
};

struct HexapodCommand {
  std::string subcommand;        // learn | walk | replay | status | sweep | serve | calibrate | probe | servo
  HexapodRunConfig run{};        // learn, walk, and the sweep's base
  SweepSpec sweep{};             // sweep
  std::string out;               // run or sweep folder ("" = default)
  std::string resume;            // learn --resume DIR
  std::string runs;              // learn --runs DIR: resume the newest unfinished run in DIR, else start one there
  std::string serve;             // --serve [ADDR:]PORT: the live dashboard (serve DIR: the address of the replay)
  Tick progress_every = 0;       // --progress-every N: a progress line every N ticks (0: none)
  std::string weights;           // walk --weights FILE
  std::string gait;              // walk --gait tripod|wave|ripple: a reference gait instead of the CPG (MuJoCo)
  double seconds = 10.0;         // walk --gait: simulated seconds
  std::string record;            // --record FILE.mp4: the chase camera as a video (body mujoco)
  std::string frames;            // --frames DIR: the chase camera as PNGs (body mujoco)
  std::string replay;            // the DIR of replay, status and serve
  Tick checkpoint_every = 100;   // learn: ticks between checkpoints
  bool raster = false;           // --raster: force the live raster
  bool quiet = false;            // --quiet: only the final summary
  bool no_plots = false;         // replay --no-plots
  bool force = false;            // --force: an existing --out folder is emptied (a fresh start), not refused
  std::string data_directory;    // --data-dir DIR: shipped data searched first (runtime/data_directory.h)
  // robot body (apps/hexapod/robot_commands.h)
  std::string robot_config;      // --config FILE: robot.yaml for --body robot ("" = GANGLION_CONFIG, /etc, defaults)
  bool adopt_config = false;     // --adopt-config: a resume takes a changed robot config or calibration as it is
  bool fake_bus = false;         // --fake-bus: developer option, SIMULATION on the in-process bus
  std::string fake_fault;        // --fake-fault SPEC: with --fake-bus, inject a bus fault at a tick
  RobotToolCommand robot_tool{};  // probe, servo
};

std::optional<int> read_hexapod_command_line(const std::vector<std::string>& args, HexapodCommand& command,
                                             std::ostream& out, std::ostream& err);
HexapodCommand parse_hexapod_args(const std::vector<std::string>& args);

// The identity the checkpoints of run folder `dir` carry (docs/reliability.md): the seed, the digest of
// its config.json without the run_id, and the run_id. ConfigError when config.json is unreadable or has
// no run_id.
runtime::RunIdentity run_folder_identity(const std::filesystem::path& dir);

// `ranks`: the MPI job the program was started in (apps/hexapod/main.cc), null for a process of its own.
int hexapod_main(int argc, char** argv, SweepRanks* ranks = nullptr);
int hexapod_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                 SweepRanks* ranks = nullptr);

}  // namespace ganglion::apps::hexapod
