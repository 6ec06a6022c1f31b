#include "apps/hexapod/hexapod_cli.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <set>
#include <thread>
#include <sstream>

#include "apps/hexapod/hexapod_bodies.h"
#include "apps/hexapod/hexapod_dashboard.h"
#include "apps/hexapod/hexapod_run_folder.h"
#include "apps/hexapod/hexapod_service_notify.h"
#include "apps/hexapod/hexapod_summary.h"
#if GANGLION_HAVE_ROBOT
#include "apps/hexapod/robot_commands.h"  // probe, servo
#include "apps/hexapod/robot_run.h"       // --body robot
#endif
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/config_tree.h"
#include "runtime/data_directory.h"
#include "runtime/integer_flag.h"
#include "runtime/energy_report.h"
#include "runtime/run_folder.h"
#include "runtime/stop_signals.h"

#ifndef GANGLION_VERSION
#define GANGLION_VERSION "0.0.0"
#endif

namespace ganglion::apps::hexapod {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- the command line (CLI11 through apps/common/cli.h) ---------------------------------------------------

constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
// A simulated day at most: the MuJoCo body runs about 100 times faster than real time, so that is about 15
// minutes of a core, and the recorded trajectory stays within memory.
constexpr double kMaxWalkSeconds = 86400.0;

// The help's groups of flags.
constexpr const char* kRunGroup = "Run";
constexpr const char* kFolderGroup = "Run folder";
constexpr const char* kModelGroup = "Model (not with --circuit)";
constexpr const char* kRewardGroup = "Reward";
constexpr const char* kPhysicsGroup = "Physics and robot-like bodies (docs/hexapod.md)";
constexpr const char* kCircuitGroup = "Circuit";
constexpr const char* kOutputGroup = "Output";
constexpr const char* kRobotGroup = "Robot (--body robot)";

std::string joined(const std::vector<std::string>& names, const std::string& separator = ", ") {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : separator) + name;
  return text;
}

// A number from the canonical text cli::finite_number() leaves behind.
double canonical_number(const std::string& text) {
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// A check that throws ConfigError, as a validator of flag `flag`: its message when it throws, without a
// leading "FLAG: " (CLI11 puts the flag's name first).
template <class Check>
CLI::Validator accepted_by(const std::string& flag, Check check) {
  return CLI::Validator(
      [flag, check](std::string& text) -> std::string {
        try {
          check(text);
          return {};
        } catch (const ConfigError& e) {
          const std::string message = e.what();
          return message.rfind(flag + ": ", 0) == 0 ? message.substr(flag.size() + 2) : message;
        }
      },
      "", "");
}

// A finite number > 0 (--lr, --clip), rewritten as cli::finite_number() does.
CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string value = text;
        if (!cli::finite_number()(value).empty() || !(canonical_number(value) > 0)) {
          return "expected a number > 0, got '" + text + "'";
        }
        text = value;
        return {};
      },
      "", "");
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  for (std::size_t start = 0;;) {
    const auto comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

// A comma list (the sweep's --body, --rule, --lr) with no empty item, each item accepted by `item`.
CLI::Validator comma_list(CLI::Validator item) {
  return CLI::Validator(
      [item](std::string& text) -> std::string {
        std::string rewritten;
        for (std::string entry : split_list(text)) {
          if (entry.empty()) return "empty item in list '" + text + "'";
          if (const std::string why = item(entry); !why.empty()) return why;
          rewritten += (rewritten.empty() ? "" : ",") + entry;
        }
        text = rewritten;
        return {};
      },
      "", "");
}

CLI::Validator body_name() {
  return accepted_by("--body", [](const std::string& text) { check_body_name(text); });
}

CLI::Validator rule_name() {
  return accepted_by("--rule", [](const std::string& text) { (void)kernels::parse_hexapod_rule(text); });
}

CLI::Validator gait_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::vector<std::string> names = gait_names();
        if (std::find(names.begin(), names.end(), text) != names.end()) return {};
        return "unknown gait '" + text + "' (known: " + joined(names) + ")";
      },
      "", "");
}

// The flags, each on the commands that take it (the help lists a command's flags in these groups).
void add_flags(CLI::App& learn, CLI::App& walk, CLI::App& replay, CLI::App& sweep, CLI::App& serve,
               CLI::App& calibrate, HexapodCommand& c) {
  HexapodRunConfig& r = c.run;
  const auto on = [](std::initializer_list<CLI::App*> commands, const auto& add) {
    for (CLI::App* command : commands) add(*command);
  };
  const auto text = [](CLI::App& command, const std::string& name, std::string& target, const std::string& value,
                       const std::string& help, const char* group) {
    return command.add_option(name, target, help)->check(cli::not_a_flag())->type_name(value)->group(group);
  };
  const auto number = [](CLI::App& command, const std::string& name, auto set, const std::string& value,
                         const std::string& help, const char* group) {
    return command.add_option_function<double>(name, set, help)
        ->transform(cli::finite_number())
        ->type_name(value)
        ->group(group);
  };
  const auto flag = [](CLI::App& command, const std::string& name, bool& target, const std::string& help,
                       const char* group) { return command.add_flag(name, target, help)->group(group); };

  // run
  on({&learn, &walk, &calibrate}, [&](CLI::App& a) {
    text(a, "--body", r.body, "B", "the body: paper, quasistatic, mujoco, mujoco-fast or robot (paper)", kRunGroup)
        ->check(body_name());
  });
  sweep.add_option_function<std::string>(
           "--body", [&c](const std::string& list) { c.sweep.bodies = split_list(list); },
           "the bodies, a comma list of paper, quasistatic, mujoco, mujoco-fast (paper)")
      ->transform(comma_list(body_name()))->type_name("B[,B]")->group(kRunGroup);
  learn.add_option_function<std::string>(
           "--rule", [&r](const std::string& name) { r.rule = kernels::parse_hexapod_rule(name); },
           "the learning rule: literal, paper or improved (paper)")
      ->check(rule_name())->type_name("R")->group(kRunGroup);
  sweep.add_option_function<std::string>(
           "--rule",
           [&c](const std::string& list) {
             c.sweep.rules.clear();
             for (const std::string& name : split_list(list)) c.sweep.rules.push_back(kernels::parse_hexapod_rule(name));
           },
           "the learning rules, a comma list of literal, paper, improved (paper)")
      ->transform(comma_list(rule_name()))->type_name("R[,R]")->group(kRunGroup);
  on({&learn, &walk, &calibrate}, [&](CLI::App& a) {
    cli::add_integer<std::uint64_t>(a, "--seed", r.seed, 0, kMaxSeed, "the run's seed (1)")->group(kRunGroup);
  });
  cli::add_integer<std::uint64_t>(sweep, "--seeds", c.sweep.seeds, 1, runtime::kMaxSeedsPerSweep,
                                  "how many seeds, from --first-seed (100)")->group(kRunGroup);
  cli::add_integer<std::uint64_t>(sweep, "--first-seed", c.sweep.first_seed, 0, kMaxSeed, "the first seed (1)")
      ->group(kRunGroup);
  cli::add_integer<unsigned>(sweep, "--threads", c.sweep.threads, 0, runtime::kMaxThreads, "runs at once (0: every core)")
      ->group(kRunGroup);
  on({&learn, &walk, &sweep}, [&](CLI::App& a) {
    cli::add_integer<Tick>(a, "--ticks", r.ticks, 1, runtime::kMaxTicks, "ticks to run (1000)")->type_name("T")
        ->group(kRunGroup);
  });
  learn.add_option("--lr", r.rule_params.learning_rate, "the learning rate θ (0.1)")
      ->transform(positive_number())->type_name("X")->group(kRunGroup);
  sweep.add_option_function<std::string>(
           "--lr",
           [&c](const std::string& list) {
             c.sweep.learning_rates.clear();
             for (const std::string& item : split_list(list)) c.sweep.learning_rates.push_back(canonical_number(item));
           },
           "the learning rates θ, a comma list of numbers > 0 (0.1)")
      ->transform(comma_list(positive_number()))->type_name("X[,X]")->group(kRunGroup);
  text(walk, "--weights", c.weights, "FILE", "walk with these weights (a weights CSV)", kRunGroup);
  text(walk, "--gait", c.gait, "G", "walk a reference gait instead: " + joined(gait_names()) + " (MuJoCo bodies)",
       kRunGroup)->check(gait_name());
  cli::add_number(walk, "--seconds", c.seconds, 0, kMaxWalkSeconds, true, "simulated seconds of a reference gait (10)")
      ->type_name("S")->group(kRunGroup);

  // run folder
  on({&learn, &walk, &sweep, &calibrate}, [&](CLI::App& a) {
    text(a, "--out", c.out, "DIR", "the run folder; must be missing or empty (see --force)", kFolderGroup);
    flag(a, "--force", c.force, "empty an existing --out folder first (a fresh start)", kFolderGroup);
  });
  text(learn, "--resume", c.resume, "DIR", "go on with the run in DIR from its checkpoint", kFolderGroup);
  text(learn, "--runs", c.runs, "DIR",
       "the service's folders: resume the newest unfinished run in DIR, else start a new one there", kFolderGroup);
  cli::add_integer<Tick>(learn, "--checkpoint-every", c.checkpoint_every, 1, runtime::kMaxTicks,
                         "ticks between checkpoints (100)")->group(kFolderGroup);

  // model
  on({&learn, &walk, &sweep}, [&](CLI::App& a) {
    cli::add_number(a, "--alpha", r.cpg.neuron.alpha, "the neurons' α (1.1)")->group(kModelGroup);
    cli::add_number(a, "--threshold", r.cpg.neuron.threshold, "the neurons' threshold (1)")->group(kModelGroup);
    cli::add_integer<std::int32_t>(a, "--refractory", r.cpg.neuron.refractory, 0,
                                   std::numeric_limits<std::int32_t>::max(), "the refractory period in ticks (1)")
        ->group(kModelGroup);
    number(a, "--weight-low", [&r](double low) { r.cpg.weight_low = static_cast<float>(low); }, "X",
           "initial weights drawn from U(low, high): low (0)", kModelGroup);
    number(a, "--weight-high", [&r](double high) { r.cpg.weight_high = static_cast<float>(high); }, "X",
           "initial weights drawn from U(low, high): high (1)", kModelGroup);
    cli::add_integer<std::int64_t>(a, "--window", r.window_ticks, 1, runtime::kMaxTicks,
                                   "ticks of alternating tripods that count as converged (10)")
        ->type_name("K")->group(kModelGroup);
  });
  on({&learn, &sweep}, [&](CLI::App& a) {
    a.add_option_function<double>("--clip",
                                  [&r](double clip) {
                                    r.rule_params.weight_min = static_cast<float>(-clip);
                                    r.rule_params.weight_max = static_cast<float>(clip);
                                  },
                                  "weights clipped to [-C, C] (2)")
        ->transform(positive_number())->type_name("C")->group(kModelGroup);
  });

  // reward
  on({&learn, &walk, &sweep}, [&](CLI::App& a) {
    cli::add_number(a, "--ramp-ticks", r.reward.ramp_ticks, "ticks over which the visual reward ramps in (200)")
        ->type_name("T1")->group(kRewardGroup);
    number(a, "--gyro-threshold",
           [&r](double threshold) {
             r.reward.gyro_threshold = threshold;
             r.gyro_threshold_given = true;
           },
           "G", "the balance threshold in report units (0.5 = 10°; a calibration sets it)", kRewardGroup);
  });
  on({&learn, &sweep}, [&](CLI::App& a) {
    cli::add_number(a, "--lost-three-legs", r.reward.lost_three_legs,
                    "reward term R_gyro, balance lost with exactly 3 legs (0)")->group(kRewardGroup);
    cli::add_number(a, "--unfired-three-legs", r.reward.unfired_three_legs,
                    "reward term R_unfired, balance lost with 3 legs (0)")->group(kRewardGroup);
    cli::add_number(a, "--unfired-tripod", r.reward.unfired_tripod,
                    "reward term R_unfired, the idle tripod when a tripod moved (-2)")->group(kRewardGroup);
    cli::add_number(a, "--unfired-empty", r.reward.unfired_empty, "reward term R_unfired, no leg moved (0)")
        ->group(kRewardGroup);
    cli::add_number(a, "--visual-none", r.reward.visual_none,
                    "reward term R_visual when no forward motion was seen (-1)")->group(kRewardGroup);
  });

  // physics and robot-like bodies
  on({&learn, &walk, &sweep}, [&](CLI::App& a) {
    number(a, "--progress-target",
           [&r](double strides) {
             r.reward.progress_target = strides;
             r.progress_target_given = true;
           },
           "X", "strides a balanced step must advance (0.8 off the paper body; 0: off)", kPhysicsGroup);
    number(a, "--free-fall",
           [&r](double accel) {
             r.reward.free_fall_accel = accel;
             r.free_fall_given = true;
           },
           "A", "m/s²: a movement whose smallest |accel| is below A dropped (2.94 on MuJoCo and the robot; 0: off)",
           kPhysicsGroup);
    number(a, "--unsteady",
           [&r](double fraction) {
             r.reward.unsteady_fraction = fraction;
             r.unsteady_given = true;
           },
           "F",
           "a movement whose tilt passes F x the balance threshold lost balance (0.5 on MuJoCo and the robot; 0: off)",
           kPhysicsGroup);
    a.add_flag_callback("--no-calibrate", [&r] { r.calibrate = false; },
                        "skip the self-calibration of a MuJoCo body or the robot")->group(kPhysicsGroup);
  });
  on({&learn, &walk, &sweep, &calibrate}, [&](CLI::App& a) {
    a.add_option_function<std::string>("--randomize",
                                       [&r](const std::string& factors) { r.randomize = parse_randomize(factors); },
                                       "a MuJoCo body drawn from the seed: all, none, or "
                                       "mass,friction,servo,imu,camera,floor,battery (none)")
        ->check(accepted_by("--randomize", [](const std::string& factors) { (void)parse_randomize(factors); }))
        ->type_name("F")->group(kPhysicsGroup);
  });

  // circuit
  on({&learn, &walk, &sweep}, [&](CLI::App& a) {
    a.add_option_function<std::string>("--circuit", [&r](const std::string& file) { r.circuit.file = file; },
                                       "run this circuit file in the loop instead of the built-in CPG")
        ->check(cli::not_a_flag())
        ->type_name("FILE")->group(kCircuitGroup);
    a.add_option_function<std::vector<std::string>>(
         "--plugin", [&r](const std::vector<std::string>& paths) { r.circuit.plugins.assign(paths.begin(), paths.end()); },
         "load a plug-in before the circuit (repeatable)")
        ->check(cli::not_a_flag())->allow_extra_args(false)->type_name("PATH")->group(kCircuitGroup);
    a.add_option_function<std::vector<std::string>>(
         "--set",
         [&r](const std::vector<std::string>& settings) {
           for (const std::string& setting : settings) r.circuit.overrides.push_back(cli::split_name_value(setting));
         },
         "set a circuit parameter (repeatable)")
        ->check(cli::not_a_flag())
        ->check(cli::name_value())
        ->allow_extra_args(false)
        ->type_name("NAME=VALUE")
        ->group(kCircuitGroup);
  });

  // output
  on({&learn, &walk, &replay}, [&](CLI::App& a) {
    flag(a, "--raster", c.raster, "print the gait raster even when not on a terminal", kOutputGroup);
  });
  on({&learn, &walk, &replay, &sweep},
     [&](CLI::App& a) { flag(a, "--quiet", c.quiet, "only the final summary", kOutputGroup); });
  flag(replay, "--no-plots", c.no_plots, "print the run without making its plots", kOutputGroup);
  on({&learn, &walk}, [&](CLI::App& a) {
    cli::add_integer<Tick>(a, "--progress-every", c.progress_every, 0, runtime::kMaxTicks,
                           "a progress line every N ticks, for logs and the journal (0: none)")->group(kOutputGroup);
  });
  on({&learn, &walk, &serve}, [&](CLI::App& a) {
    text(a, "--serve", c.serve, "[ADDR:]PORT",
         "the live dashboard on ADDR:PORT (127.0.0.1 unless an address is given; serve: 127.0.0.1:8080)", kOutputGroup)
        ->check(accepted_by("--serve", [](const std::string& address) { (void)dashboard::parse_listen_address(address); }));
  });
  on({&learn, &walk}, [&](CLI::App& a) {
    text(a, "--record", c.record, "FILE", "the chase camera as an MP4 video (body mujoco)", kOutputGroup);
    text(a, "--frames", c.frames, "DIR", "the chase camera as PNG frames (body mujoco)", kOutputGroup);
  });
  on({&learn, &walk, &replay, &sweep, &serve}, [&](CLI::App& a) {
    text(a, "--data-dir", c.data_directory, "DIR", "search energy profiles and plots.py here first", kOutputGroup);
  });

  // robot
  on({&learn, &walk, &calibrate}, [&](CLI::App& a) {
    text(a, "--config", c.robot_config, "FILE",
         "the robot config (else GANGLION_CONFIG, /etc/ganglion/robot.yaml, built-in defaults)", kRobotGroup);
    flag(a, "--fake-bus", c.fake_bus, "SIMULATION: the in-process bus, register models and a fake robot, no hardware",
         kRobotGroup);
  });
  on({&learn, &walk}, [&](CLI::App& a) {
    text(a, "--fake-fault", c.fake_fault, "SPEC", "with --fake-bus: pca9685|mpu6050:nack|timeout|short-read|stuck@TICK",
         kRobotGroup);
  });
  flag(learn, "--adopt-config", c.adopt_config,
       "with --resume: go on with a robot config or calibration that changed since", kRobotGroup);
}

constexpr const char* kProgramFooter =
    "COMMAND --help lists the flags of that command (help COMMAND too).\n"
    "exit codes: 0 ok, 1 run failed, 2 usage error or an --out folder in use, 3 replay could not make plots";

// The program and its commands, writing into `c`: `c` must outlive `app`'s parse.
void add_commands(CLI::App& app, HexapodCommand& c) {
  app.set_version_flag("--version", std::string("ganglion-hexapod ") + GANGLION_VERSION, "print the version and exit");
  app.require_subcommand(1);
  CLI::App& learn = *app.add_subcommand("learn", "learn a tripod gait: a run folder with ticks, spikes, weights, "
                                                 "energy and summary (docs/hexapod.md)");
  CLI::App& walk = *app.add_subcommand("walk", "walk with fixed weights (--weights FILE, no learning), or a reference "
                                               "gait on a MuJoCo body (--gait G --body mujoco|mujoco-fast)");
  walk.footer("walk takes --weights FILE or --gait G; --gait takes --seconds, the weights take --ticks.");
  CLI::App& replay = *app.add_subcommand("replay", "print a run folder's summary and raster, and make its plots");
  CLI::App& status = *app.add_subcommand("status", "where a learn run stands (its status.json): running, stopped "
                                                   "(and why) or finished");
  CLI::App& sweep = *app.add_subcommand("sweep", "seeds x learning rates x rules x bodies, on every core: Fig. 7's "
                                                 "statistics and plots");
  CLI::App& serve = *app.add_subcommand("serve", "the dashboard over a finished or running run folder, read-only, "
                                                 "with a slider through its ticks (docs/dashboard.md)");
  CLI::App& calibrate = *app.add_subcommand("calibrate", "the self-calibration of a MuJoCo body or the robot alone: "
                                                         "calibration.json in --out, the values on stdout");
  replay.add_option("DIR", c.replay, "the run or sweep folder")->required()->type_name("");
  status.add_option("DIR", c.replay, "the run folder")->required()->type_name("");
  serve.add_option("DIR", c.replay, "the run folder")->required()->type_name("");
  add_flags(learn, walk, replay, sweep, serve, calibrate, c);
  std::string footer = kProgramFooter;
#if GANGLION_HAVE_ROBOT
  add_robot_tool_commands(app, c.robot_tool);  // probe, servo
  footer += "\n\n" + robot_usage();
#endif
  // After the commands, which would take them as theirs.
  app.set_help_all_flag("--help-all", "print the help of every command and exit (the man page is made from it)");
  app.footer(footer);
}

// The checks that take more than one flag, made once CLI11 has read the command line into `c`; `command` is
// the chosen command. cli::UsageError for a combination that cannot run.
void check_command(const CLI::App& command, HexapodCommand& c) {
#if GANGLION_HAVE_ROBOT
  if (c.subcommand == "probe" || c.subcommand == "servo") return check_robot_tool_command(command, c.robot_tool);
#endif
  const auto given = [&command](const std::string& flag) {
    const CLI::Option* option = command.get_option_no_throw(flag);
    return option != nullptr && option->count() > 0;
  };
  if (!c.serve.empty() && !c.gait.empty()) throw cli::UsageError("--serve does not apply to walk --gait (no network runs)");
  if (c.force && !c.resume.empty()) throw cli::UsageError("--force: give --force (a fresh start) or --resume, not both");
  if (!c.runs.empty() && (!c.resume.empty() || !c.out.empty() || c.force)) {
    throw cli::UsageError("--runs chooses the run folder itself (the newest unfinished run, else a new one); give "
                          "--runs, or --out/--resume/--force, not both");
  }
  if (!c.resume.empty()) {
    // The run folder's config.json is the run's configuration; a flag that would change it is not ignored.
    // --circuit, --record and --frames are refused below, each with its own reason.
    static const std::set<std::string> resume_flags = {
        "--resume",     "--quiet",    "--raster",     "--data-dir", "--checkpoint-every", "--progress-every", "--serve",
        "--config",     "--fake-bus", "--fake-fault", "--adopt-config", "--circuit",      "--record", "--frames"};
    for (const CLI::Option* option : command.get_options()) {
      if (option->count() > 0 && !resume_flags.count(option->get_name())) {
        throw cli::UsageError(option->get_name() + " does not apply to --resume: the run folder's config.json holds "
                              "the run's configuration");
      }
    }
  } else if (c.run.body != "robot") {
    for (const char* flag : {"--fake-bus", "--fake-fault", "--config", "--adopt-config"}) {
      if (given(flag)) throw cli::UsageError(std::string(flag) + " applies to --body robot only");
    }
  }
  if (!c.fake_fault.empty()) {
    if (!c.fake_bus) throw cli::UsageError("--fake-fault needs --fake-bus (it injects faults into the in-process bus)");
#if GANGLION_HAVE_ROBOT
    try {
      (void)parse_fake_fault(c.fake_fault);
    } catch (const ConfigError& e) {
      throw cli::UsageError(e.what());
    }
#endif
  }
  if (c.run.circuit.file.empty()) {
    if (!c.run.circuit.plugins.empty() || !c.run.circuit.overrides.empty()) {
      throw cli::UsageError(std::string(c.run.circuit.plugins.empty() ? "--set" : "--plugin") + " needs --circuit FILE");
    }
  } else {
    // A circuit carries its own model; --rule and --lr set its `rule` and `learning_rate` parameters.
    for (const char* flag : {"--alpha", "--threshold", "--refractory", "--weight-low", "--weight-high", "--clip"}) {
      if (given(flag)) {
        throw cli::UsageError(std::string(flag) +
                              " does not apply with --circuit; set the circuit's parameters with --set NAME=VALUE");
      }
    }
    if (!c.gait.empty()) throw cli::UsageError("--circuit: walk --gait plays a reference gait without a network");
    if (!c.resume.empty()) {
      throw cli::UsageError("--circuit does not apply to --resume: the run folder's config.json names the circuit");
    }
    c.run.circuit.set_rule = given("--rule");
    c.run.circuit.set_learning_rate = given("--lr");
  }
  if (c.subcommand == "walk" && c.weights.empty() && c.gait.empty()) {
    throw cli::UsageError("walk needs --weights FILE or --gait " + joined(gait_names(), "|"));
  }
  if (!c.gait.empty() && !c.weights.empty()) throw cli::UsageError("--gait: give --gait or --weights, not both");
  if (given("--seconds") && c.gait.empty()) throw cli::UsageError("--seconds applies to walk --gait only (use --ticks)");
  if (given("--ticks") && !c.gait.empty()) throw cli::UsageError("--ticks does not apply to walk --gait (use --seconds)");
  if (!c.gait.empty() && !is_physics_body_name(c.run.body)) {
    throw cli::UsageError("--gait: reference gaits need a physics body (--body mujoco or mujoco-fast)");
  }
  if ((!c.record.empty() || !c.frames.empty()) && c.run.body != "mujoco") {
    throw cli::UsageError(std::string(c.record.empty() ? "--frames" : "--record") +
                          ": recording renders the chase camera and needs --body mujoco (mujoco-fast has no GL)");
  }
  if ((!c.record.empty() || !c.frames.empty()) && !c.resume.empty()) {
    throw cli::UsageError("--record and --frames do not apply to --resume");
  }
  if (c.subcommand == "calibrate" && !is_physics_body_name(c.run.body) && c.run.body != "robot") {
    throw cli::UsageError("--body: '" + c.run.body +
                          "' has no calibration (the robot and the MuJoCo bodies have: robot, mujoco, mujoco-fast)");
  }
  if (c.subcommand == "walk") c.run.learn = false;
  if (c.subcommand == "sweep") {
    c.sweep.base = c.run;
    // Every seed of the sweep must be one learn --seed accepts.
    if (c.sweep.first_seed > static_cast<std::uint64_t>(kMaxSeed) - (c.sweep.seeds - 1)) {
      throw cli::UsageError("--first-seed: " + std::to_string(c.sweep.first_seed) + " + " +
                            std::to_string(c.sweep.seeds) + " seeds passes the largest seed " + std::to_string(kMaxSeed));
    }
  }
  if (c.subcommand != "replay" && c.subcommand != "status" && c.subcommand != "serve") {
    try {
      HexapodRunConfig checked = c.run;
      if (c.subcommand == "sweep") checked.body = c.sweep.bodies.front();  // run_sweep validates every body
      validate(checked);
    } catch (const ConfigError& e) {
      throw cli::UsageError(std::string("bad parameter: ") + e.what());
    }
  }
}

}  // namespace

std::optional<int> read_hexapod_command_line(const std::vector<std::string>& args, HexapodCommand& command,
                                             std::ostream& out, std::ostream& err) {
  CLI::App app("Learn a tripod gait with the spiking CPG of Lele et al. (docs/hexapod.md).", "ganglion-hexapod");
  add_commands(app, command);
  std::vector<std::string> line = args;
  if (!line.empty() && line.front() == "help") {  // "help" and "help COMMAND"
    line.erase(line.begin());
    line.push_back("--help");
  }
  const std::string first = line.empty() ? std::string() : line.front();
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
  const bool is_command = std::find(names.begin(), names.end(), first) != names.end();
  if (!is_command && first != "--help" && first != "-h" && first != "--help-all" && first != "--version") {
    const std::string commands = " (" + joined(names) + ")";
    return cli::report_usage_error(
        app, line.empty() ? "no command given" + commands : "unknown command '" + first + "'" + commands, err);
  }
  if (const std::optional<int> exit = cli::parse_command_line(app, line, out, err)) return exit;
  const CLI::App& chosen = *app.get_subcommands().front();
  command.subcommand = chosen.get_name();
  try {
    check_command(chosen, command);
  } catch (const cli::UsageError& e) {
    return cli::report_usage_error(app, e.what(), err);
  }
  return std::nullopt;
}

HexapodCommand parse_hexapod_args(const std::vector<std::string>& args) {
  HexapodCommand command;
  std::ostringstream out, err;
  const std::optional<int> exit = read_hexapod_command_line(args, command, out, err);
  if (!exit) return command;
  if (*exit == 0) throw cli::UsageError("--help and --version print text; they run no command");
  std::string refusal = err.str();
  const std::string program = "ganglion-hexapod: ";
  if (refusal.rfind(program, 0) == 0) refusal.erase(0, program.size());
  if (!refusal.empty() && refusal.back() == '\n') refusal.pop_back();
  throw cli::UsageError(refusal);
}

namespace {

// ---- config.json --------------------------------------------------------------------------------------

// --circuit: what a resume needs to load the same circuit again (paths absolute); null for the built-in CPG.
json circuit_json(const HexapodCircuitSpec& c) {
  if (c.file.empty()) return nullptr;
  json overrides = json::array();
  for (const auto& [name, value] : c.overrides) overrides.push_back({name, value});
  json plugins = json::array();
  for (const auto& p : c.plugins) plugins.push_back(fs::absolute(p).string());
  return json{{"file", fs::absolute(c.file).string()}, {"overrides", overrides}, {"plugins", plugins},
              {"set_rule", c.set_rule}, {"set_learning_rate", c.set_learning_rate}};
}

HexapodCircuitSpec circuit_from_config(const runtime::ConfigNode& node, const std::string& path) {
  HexapodCircuitSpec c;
  if (node.kind == runtime::ConfigNode::Kind::kNull) return c;
  runtime::ConfigMap m(node, path, "the circuit (a map, or null)");
  c.file = m.text("file");
  const runtime::ConfigNode& overrides = m.require("overrides", "a list of [NAME, VALUE] pairs");
  const auto list_of = [](const runtime::ConfigNode& list, const std::string& field, const std::string& what) {
    if (list.kind != runtime::ConfigNode::Kind::kSequence) {
      runtime::config_fail(list.location, field, "expected " + what + ", found " + runtime::ConfigNode::kind_name(list.kind));
    }
    return &list.items;
  };
  const auto text_of = [](const runtime::ConfigNode& item, const std::string& field) {
    if (item.kind != runtime::ConfigNode::Kind::kScalar || !item.quoted) {
      runtime::config_fail(item.location, field, std::string("expected a string, found ") +
                                                     (item.kind == runtime::ConfigNode::Kind::kScalar
                                                          ? "'" + item.scalar + "'"
                                                          : std::string(runtime::ConfigNode::kind_name(item.kind))));
    }
    return item.scalar;
  };
  const std::string overrides_field = m.field("overrides");
  const auto* pairs = list_of(overrides, overrides_field, "a list of [NAME, VALUE] pairs");
  for (std::size_t i = 0; i < pairs->size(); ++i) {
    const std::string field = overrides_field + "[" + std::to_string(i) + "]";
    const auto* pair = list_of((*pairs)[i], field, "a [NAME, VALUE] pair");
    if (pair->size() != 2) runtime::config_fail((*pairs)[i].location, field, "expected a [NAME, VALUE] pair");
    c.overrides.emplace_back(text_of((*pair)[0], field + "[0]"), text_of((*pair)[1], field + "[1]"));
  }
  const std::string plugins_field = m.field("plugins");
  const auto* plugins = list_of(m.require("plugins", "a list of paths"), plugins_field, "a list of paths");
  for (std::size_t i = 0; i < plugins->size(); ++i) {
    c.plugins.emplace_back(text_of((*plugins)[i], plugins_field + "[" + std::to_string(i) + "]"));
  }
  c.set_rule = m.boolean("set_rule", false);
  c.set_learning_rate = m.boolean("set_learning_rate", false);
  (void)m.get("resolved");  // the circuit as it was loaded, for the reader of the folder; a resume loads the file again
  m.reject_unknown();
  return c;
}

json config_json(const HexapodRunConfig& r) {
  const auto& n = r.cpg.neuron;
  const auto& w = r.reward;
  return json{
      {"format_version", 1},
      {"body", r.body},
      {"rule", std::string(kernels::hexapod_rule_name(r.rule))},
      {"seed", r.seed},
      {"ticks", r.ticks},
      {"learn", r.learn},
      {"neuron", {{"alpha", n.alpha}, {"threshold", n.threshold}, {"reset", n.reset}, {"refractory", n.refractory}}},
      {"initial_weights", {{"low", r.cpg.weight_low}, {"high", r.cpg.weight_high}}},
      {"gyro_injection", r.cpg.gyro_injection},
      {"learning", {{"learning_rate", r.rule_params.learning_rate}, {"weight_min", r.rule_params.weight_min},
                    {"weight_max", r.rule_params.weight_max},
                    {"lost_three_legs_fired", r.rule_params.lost_three_legs_fired},
                    {"empty_unfired", r.rule_params.empty_unfired}}},
      {"reward", {{"balance_kept", w.balance_kept}, {"lost_few_legs", w.lost_few_legs},
                  {"lost_many_legs", w.lost_many_legs}, {"lost_three_legs", w.lost_three_legs},
                  {"visual_forward", w.visual_forward}, {"visual_none", w.visual_none},
                  {"ramp_ticks", w.ramp_ticks}, {"gyro_threshold", w.gyro_threshold},
                  {"visual_threshold", w.visual_threshold}, {"unfired_few_legs", w.unfired_few_legs},
                  {"unfired_many_legs", w.unfired_many_legs}, {"unfired_tripod", w.unfired_tripod},
                  {"unfired_empty", w.unfired_empty}, {"unfired_three_legs", w.unfired_three_legs},
                  {"progress_target", w.progress_target}, {"free_fall_accel", w.free_fall_accel},
                  {"unsteady_fraction", w.unsteady_fraction}}},
      {"window_ticks", r.window_ticks},
      {"circuit", circuit_json(r.circuit)},
      {"calibrate", r.calibrate},
      {"gyro_threshold_given", r.gyro_threshold_given},
      {"progress_target_given", r.progress_target_given},
      {"free_fall_given", r.free_fall_given},
      {"unsteady_given", r.unsteady_given},
      {"randomize", randomize_text(r.randomize)},
  };
}

// config.json back into the run's configuration: every field located (FILE:LINE:COL and its path), counts and
// ticks within their flags' bounds, and no key the writer above does not write.
HexapodRunConfig config_from_file(const fs::path& file) {
  const runtime::ConfigNode tree = runtime::read_json_file(file, runtime::kRunConfigFileBound);
  runtime::ConfigMap j(tree, "", "a run configuration");
  HexapodRunConfig r;
  (void)j.integer("format_version", 1, 1, 1);
  (void)j.get("run_id");  // the run's identity (run_folder_identity), checked against the checkpoint
  r.body = j.text("body");
  {
    const runtime::ConfigNode& rule = j.scalar_node("rule", "literal, paper or improved");
    try {
      r.rule = kernels::parse_hexapod_rule(rule.scalar);
    } catch (const ConfigError& e) {
      runtime::config_fail(rule.location, j.field("rule"), e.what());
    }
  }
  r.seed = static_cast<std::uint64_t>(j.integer("seed", 0, kMaxSeed));
  r.ticks = j.integer("ticks", 1, runtime::kMaxTicks);
  r.learn = j.boolean("learn", true);
  {
    runtime::ConfigMap n(j.require("neuron", "a map"), j.field("neuron"), "the neuron (a map)");
    r.cpg.neuron.alpha = n.number("alpha");
    r.cpg.neuron.threshold = n.number("threshold");
    r.cpg.neuron.reset = n.number("reset");
    r.cpg.neuron.refractory =
        static_cast<std::int32_t>(n.integer("refractory", 0, std::numeric_limits<std::int32_t>::max()));
    n.reject_unknown();
  }
  {
    runtime::ConfigMap w(j.require("initial_weights", "a map"), j.field("initial_weights"), "the initial weights (a map)");
    r.cpg.weight_low = static_cast<float>(w.number("low"));
    r.cpg.weight_high = static_cast<float>(w.number("high"));
    w.reject_unknown();
  }
  r.cpg.gyro_injection = j.number("gyro_injection");
  {
    runtime::ConfigMap l(j.require("learning", "a map"), j.field("learning"), "the learning rule's parameters (a map)");
    r.rule_params.learning_rate = l.number("learning_rate");
    r.rule_params.weight_min = static_cast<float>(l.number("weight_min"));
    r.rule_params.weight_max = static_cast<float>(l.number("weight_max"));
    r.rule_params.lost_three_legs_fired = l.number("lost_three_legs_fired");
    r.rule_params.empty_unfired = l.number("empty_unfired");
    l.reject_unknown();
  }
  {
    runtime::ConfigMap w(j.require("reward", "a map"), j.field("reward"), "the reward (a map)");
    auto& p = r.reward;
    p.balance_kept = w.number("balance_kept");
    p.lost_few_legs = w.number("lost_few_legs");
    p.lost_many_legs = w.number("lost_many_legs");
    p.lost_three_legs = w.number("lost_three_legs");
    p.visual_forward = w.number("visual_forward");
    p.visual_none = w.number("visual_none");
    p.ramp_ticks = w.number("ramp_ticks");
    p.gyro_threshold = w.number("gyro_threshold");
    p.visual_threshold = w.number("visual_threshold");
    p.unfired_few_legs = w.number("unfired_few_legs");
    p.unfired_many_legs = w.number("unfired_many_legs");
    p.unfired_tripod = w.number("unfired_tripod");
    p.unfired_empty = w.number("unfired_empty");
    p.unfired_three_legs = w.number("unfired_three_legs");
    // Folders from before these terms keep the reward they ran with.
    const bool has_progress_target = w.has_value("progress_target");
    const bool has_free_fall = w.has_value("free_fall_accel");
    const bool has_unsteady = w.has_value("unsteady_fraction");
    p.progress_target = w.number("progress_target", 0.0);
    p.free_fall_accel = w.number("free_fall_accel", 0.0);
    p.unsteady_fraction = w.number("unsteady_fraction", 0.0);
    r.progress_target_given = j.boolean("progress_target_given", !has_progress_target);
    r.free_fall_given = j.boolean("free_fall_given", !has_free_fall);
    r.unsteady_given = j.boolean("unsteady_given", !has_unsteady);
    w.reject_unknown();
  }
  r.window_ticks = j.integer("window_ticks", 1, runtime::kMaxTicks);
  r.calibrate = j.boolean("calibrate", true);
  r.gyro_threshold_given = j.boolean("gyro_threshold_given", false);
  {
    const std::string randomize = j.text("randomize", "none");
    try {
      r.randomize = parse_randomize(randomize);
    } catch (const ConfigError& e) {
      runtime::config_fail(j.get("randomize")->location, j.field("randomize"), e.what());
    }
  }
  if (const runtime::ConfigNode* circuit = j.get("circuit")) r.circuit = circuit_from_config(*circuit, j.field("circuit"));
  j.reject_unknown();
  try {
    validate(r);
  } catch (const ConfigError& e) {
    throw ConfigError(file.string() + ": " + e.what());
  }
  return r;
}

// --out: a fresh folder, or an emptied one with --force (runtime/run_folder.h); RunFolderInUse exits 2.
void open_run_folder(const fs::path& dir, const HexapodCommand& cmd, bool resumable) {
  try {
    runtime::open_run_folder(dir, cmd.force ? runtime::ExistingFolder::kReplace : runtime::ExistingFolder::kRefuse,
                             resumable, {"ganglion-hexapod", cmd.subcommand});
  } catch (const runtime::RunFolderInUse& e) {
    throw cli::UsageError(e.what());
  }
}



// ---- terminal -----------------------------------------------------------------------------------------

std::string raster_row(const TickRecord& r) {
  std::string row;
  char head[16];
  std::snprintf(head, sizeof head, "%6lld ", static_cast<long long>(r.tick));
  row += head;
  for (int k = 0; k < 6; ++k) row += (r.legs >> k) & 1 ? "\u2588\u2588" : "\u00b7\u00b7";
  char tail[96];
  std::snprintf(tail, sizeof tail, "  %s%s R %+6.2f  \u03a3 %9.1f", r.reward.short_step ? "shrt" : r.reward.balance_lost ? "fall" : "    ",
                r.reward.forward ? " fwd" : "    ", r.reward.total, r.cumulative_reward);
  row += tail;
  return row;
}

// ---- run folder ---------------------------------------------------------------------------------------


void print_summary(std::ostream& out, const std::string& what, const HexapodRunConfig& c, const RunOutcome& o,
                   const std::vector<runtime::EnergyProfile>& profiles, const fs::path& dir) {
  out << what << ": body " << c.body << ", rule "
      << (c.learn ? rule_label(c) : std::string("none (walk)")) << ", seed "
      << c.seed << ", " << o.ticks << " ticks\n";
  if (o.converged) {
    out << "  converged at tick " << o.convergence_tick << " (tripod window of " << c.window_ticks
        << " ticks held to the end)\n";
    out << "  CPG spikes to convergence: " << o.spikes_to_convergence << " (whole run: " << o.cpg_spikes << ")\n";
    out << "  energy to convergence:";
    for (const auto& p : profiles) {
      out << "  " << p.name << " " << runtime::format_si(runtime::price_counts(o.counts_to_convergence, p).total_joules, "J");
    }
    out << "  (estimates; docs/energy.md)\n";
  } else {
    out << "  did not converge to the tripod gait; CPG spikes: " << o.cpg_spikes << "\n";
  }
  out << "  energy, whole run:";
  for (const auto& p : profiles) {
    out << "  " << p.name << " " << runtime::format_si(runtime::price_counts(o.counts, p).total_joules, "J");
  }
  out << "\n  cumulative reward " << o.cumulative_reward << "; run folder " << dir.string() << "\n";
}

void print_physics(std::ostream& out, const json& p) {
  char line[200];
  std::snprintf(line, sizeof line,
                "  physics: forward %.3f m in %.1f simulated s (%.3f m/s), max tilt %.1f deg, falls %lld, "
                "%lld movements\n",
                p["forward_m"].get<double>(), p["simulated_seconds"].get<double>(), p["mean_speed_mps"].get<double>(),
                p["max_tilt_deg"].get<double>(), static_cast<long long>(p["falls"].get<std::int64_t>()),
                static_cast<long long>(p["movements"].get<std::int64_t>()));
  out << line;
}

// Commands the leg sets of ticks [0, ticks) of a run folder's ticks.csv to a fresh body, on an ingress of
// its own: the body then is where the unbroken run's body was at that tick.
void replay_movements(devices::Body& body, const fs::path& ticks_csv, Tick ticks) {
  std::ifstream in(ticks_csv);
  if (!in) throw ConfigError(ticks_csv.string() + ": cannot open; cannot replay the body to resume");
  runtime::Ingress ingress(64);
  body.activate(ingress);
  std::string line;
  std::getline(in, line);
  for (Tick t = 0; t < ticks; ++t) {
    const std::string where = ticks_csv.string() + ":" + std::to_string(t + 2);
    if (!std::getline(in, line)) throw ConfigError(where + ": missing; the checkpoint is at tick " + std::to_string(ticks));
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    if (cell != std::to_string(t)) throw ConfigError(where + ": expected tick " + std::to_string(t));
    unsigned legs = 0;
    for (int k = 0; k < 6; ++k) {
      if (!std::getline(ss, cell, ',') || (cell != "0" && cell != "1")) throw ConfigError(where + ": bad leg column");
      legs |= cell == "1" ? 1u << k : 0u;
    }
    body.command(static_cast<std::uint8_t>(legs), t);
    ingress.drain(t);
  }
}


// ---- learn and walk: the run folder, with the body behind a seam (hexapod_run_folder.h) -------------------

// Where a learn or walk run starts from: its folder, its configuration and, on a resume, its identity and the
// ticks a MuJoCo body replays.
struct RunStart {
  fs::path dir;
  bool resume = false;
  HexapodRunConfig config;
  runtime::RunIdentity identity;
  Tick replay_ticks = 0;
};

// --runs DIR (the service): the newest folder learn-* in DIR whose status.json says the run did not finish
// (running: killed or powered off; stopped: a fault or a signal), else none.
std::optional<fs::path> newest_unfinished_run(const fs::path& runs) {
  std::vector<fs::path> folders;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(runs, error)) {
    if (entry.is_directory() && entry.path().filename().string().rfind("learn-", 0) == 0) folders.push_back(entry.path());
  }
  std::sort(folders.rbegin(), folders.rend());  // learn-YYYYmmdd-HHMMSS: newest first
  for (const fs::path& folder : folders) {
    if (!fs::exists(folder / "status.json") || !fs::exists(folder / "checkpoint.bin")) continue;
    const std::string state = read_json(folder / "status.json").value("state", "");
    if (state == "running" || state == "stopped") return folder;
  }
  return std::nullopt;
}

// --runs DIR: a new run's folder, DIR/learn-<UTC date and time>.
fs::path new_service_run(const fs::path& runs) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char name[32];
  std::strftime(name, sizeof name, "learn-%Y%m%d-%H%M%S", &utc);
  fs::path dir = runs / name;
  for (int n = 2; fs::exists(dir); ++n) dir = runs / (std::string(name) + "-" + std::to_string(n));
  return dir;
}

RunStart open_run(const HexapodCommand& cmd, std::ostream& out) {
  RunStart r;
  std::optional<fs::path> unfinished;
  if (!cmd.runs.empty()) {
    fs::create_directories(cmd.runs);
    unfinished = newest_unfinished_run(cmd.runs);
  }
  r.resume = !cmd.resume.empty() || unfinished.has_value();
  r.dir = unfinished            ? *unfinished
          : r.resume            ? fs::path(cmd.resume)
          : !cmd.runs.empty()   ? new_service_run(cmd.runs)
          : !cmd.out.empty()    ? fs::path(cmd.out)
                                : fs::path("runs") / (cmd.subcommand + "-" + cmd.run.body + "-" + rule_label(cmd.run) +
                                                      "-seed" + std::to_string(cmd.run.seed));
  if (unfinished) {
    out << "ganglion-hexapod learn: resuming the unfinished run " << r.dir.string()
        << " (its config.json holds the run's configuration)\n";
  } else if (!cmd.runs.empty()) {
    out << "ganglion-hexapod learn: no unfinished run in " << cmd.runs << "; a new run in " << r.dir.string() << "\n";
  }
  const fs::path config_file = r.dir / "config.json";
  if (r.resume) {
    try {
      runtime::check_run_folder_owner(r.dir, "ganglion-hexapod");
    } catch (const runtime::RunFolderInUse& e) {
      throw cli::UsageError(std::string("--resume ") + e.what());
    }
  }
  const json resumed_config = r.resume ? read_json(config_file) : json();
  r.config = r.resume ? config_from_file(config_file) : cmd.run;
  if (r.resume && r.config.body != "robot" && (cmd.fake_bus || !cmd.robot_config.empty() || cmd.adopt_config)) {
    throw cli::UsageError("flags --fake-bus, --fake-fault, --config and --adopt-config apply to --body robot only; " +
                     config_file.string() + " is a run on body '" + r.config.body + "'");
  }
  if (r.resume) r.identity = run_identity(resumed_config, config_file);
  if (!r.resume) open_run_folder(r.dir, cmd, true);
  fs::create_directories(r.dir / "weights");
  if (r.resume) {
    // What a killed run left half-written (runtime/atomic_file.h) goes before anything is written again.
    for (const fs::path& folder : {r.dir, r.dir / "weights", r.dir / "circuit"}) runtime::remove_stale_temporaries(folder);
  }
  // A MuJoCo body cannot restore its drivers' timers and state from a checkpoint. Its run is deterministic,
  // so a resume rebuilds it and replays the leg sets of the ticks before the checkpoint (ticks.csv).
  if (r.resume && resume_replays_body(r.config.body)) {
    HexapodLoop probe(r.config);  // only to learn the checkpoint's tick
    probe.set_run_identity(r.identity);
    probe.load_checkpoint(r.dir / "checkpoint.bin");
    r.replay_ticks = probe.tick();
  }
  return r;
}

std::unique_ptr<RunSeam> make_run_seam(const HexapodCommand& cmd, const RunStart& r, std::ostream& out,
                                       std::ostream& err) {
#if GANGLION_HAVE_ROBOT
  if (r.config.body == "robot") return robot_seam(cmd, r.dir, r.resume, r.config, out, err);
#endif
  (void)cmd, (void)out, (void)err;
  return simulated_seam(r.config);
}

// A new run's files before its first tick: config.json with its run_id, calibration.json, the initial weights.
runtime::RunIdentity write_new_run(HexapodLoop& loop, const fs::path& dir, const HexapodCommand& cmd,
                                   const json& calibration) {
  if (!cmd.weights.empty()) loop.set_weight_matrix(read_weights_csv(cmd.weights));
  json config_file = config_json(loop.config());
  if (const circuit::Circuit* c = loop.circuit()) config_file["circuit"]["resolved"] = c->resolved_json();
  config_file["run_id"] = new_run_id(config_file, calibration);
  const runtime::RunIdentity identity = run_identity(config_file, dir / "config.json");
  loop.set_run_identity(identity);
  write_json(dir / "config.json", config_file);
  if (!calibration.is_null()) write_json(dir / "calibration.json", calibration);
  runtime::write_file_atomically(dir / "weights" / "initial.csv", weights_csv(loop.weight_matrix()));
  return identity;
}

// A finished run's files: the final weights, a circuit's outputs, energy.json, summary.json, status.json.
RunOutcome write_outcome(HexapodLoop& loop, const fs::path& dir, const HexapodRunConfig& config,
                         const std::vector<runtime::EnergyProfile>& profiles, double body_start_seconds,
                         std::optional<json>& physics) {
  const RunOutcome outcome = loop.finish();
  runtime::write_file_atomically(dir / "weights" / "final.csv", weights_csv(loop.weight_matrix()));
  if (const circuit::CircuitSession* session = loop.session()) session->write_outputs(dir / "circuit");
  json energy{{"run", energy_json(outcome.counts, profiles)},
              {"to_convergence", outcome.converged ? energy_json(outcome.counts_to_convergence, profiles) : json(nullptr)}};
  write_json(dir / "energy.json", energy);
  const json summary = run_summary_json(config, outcome, profiles, loop.body(), body_start_seconds);
  physics = physics_summary(loop.body(), body_start_seconds);
  write_json(dir / "summary.json", summary);
  json status = status_json("finished", outcome.ticks, config.ticks, outcome.cumulative_reward);
  status["converged"] = outcome.converged;
  status["convergence_tick"] = outcome.converged ? json(outcome.convergence_tick) : json(nullptr);
  write_json(dir / "status.json", status);
  return outcome;
}

// One line for a log or the journal (--progress-every): where the run stands, its last step and the energy so far.
std::string progress_line(const TickRecord& r, HexapodLoop& loop, Tick ticks,
                          const std::vector<runtime::EnergyProfile>& profiles) {
  std::string legs;
  for (int k = 0; k < 6; ++k) {
    if ((r.legs >> k) & 1) legs += static_cast<char>('1' + k);
  }
  char line[160];
  std::snprintf(line, sizeof line, "progress: tick %lld/%lld legs %s reward %+.2f cumulative %.1f", static_cast<long long>(r.tick + 1),
                static_cast<long long>(ticks), legs.empty() ? "-" : legs.c_str(), r.reward.total, r.cumulative_reward);
  std::string text = line;
  const std::optional<Tick> since = loop.tripod_since();
  text += since ? "; tripod since tick " + std::to_string(*since) : std::string("; no tripod yet");
  const runtime::Counts counts = loop.simulator().counts();
  text += "; energy so far";
  for (const auto& p : profiles) {
    text += " " + p.name + " " + runtime::format_si(runtime::price_counts(counts, p).total_joules, "J");
  }
  return text;
}

int run_loop_command(const HexapodCommand& cmd, std::ostream& out, std::ostream& err) {
  RunStart start = open_run(cmd, out);
  const fs::path& dir = start.dir;
  HexapodRunConfig& config = start.config;
  const auto profiles = default_profiles(cmd.data_directory);
  // The seam (and on the robot, its session) outlives the loop that drives the body.
  const std::unique_ptr<RunSeam> seam = make_run_seam(cmd, start, out, err);
  PreparedBody prepared = seam->prepare();
  apply_calibration(config, prepared);
  const double body_start_seconds = body_seconds(*prepared.body);
  if (start.replay_ticks > 0) replay_movements(*prepared.body, dir / "ticks.csv", start.replay_ticks);
  if (!cmd.record.empty() || !cmd.frames.empty()) start_recording(*prepared.body, cmd.record, cmd.frames);
  HexapodLoop loop(config, std::move(prepared.body));
  seam->start(loop);
  LogOffsets offsets;
  if (start.resume) {
    loop.set_run_identity(start.identity);
    const std::vector<std::byte> extra = loop.load_checkpoint(
        dir / "checkpoint.bin",
        start.replay_ticks > 0 ? HexapodLoop::BodyRestore::kVerify : HexapodLoop::BodyRestore::kRestore);
    offsets = read_offsets(extra, dir);
  } else {
    start.identity = write_new_run(loop, dir, cmd, prepared.calibration);
  }
  RunFolderLog log(dir, start.resume, offsets, config.ticks, loop.tick());
  std::unique_ptr<HexapodDashboard> dash;
  if (!cmd.serve.empty()) {
    dash = std::make_unique<HexapodDashboard>(cmd.serve, "ganglion-hexapod " + cmd.subcommand, config, profiles, dir,
                                              cmd.data_directory, config.reward.gyro_threshold / devices::kReportUnitsPerDegree,
                                              loop.body(), out);
    dash->attach(loop.simulator());
  }
  const bool tty = ::isatty(STDOUT_FILENO) == 1;
  const bool show_raster = !cmd.quiet && (cmd.raster || tty);
  const bool show_progress = !cmd.quiet && tty;
  std::string progress;  // the last progress line, reused
  loop.set_observer([&](const TickRecord& r) {
    log.record(r, loop);
    if (dash) dash->record(r, loop);
    if (cmd.progress_every > 0 && (r.tick + 1) % cmd.progress_every == 0) {
      progress = progress_line(r, loop, config.ticks, profiles);
      out << progress << "\n" << std::flush;
      notify_service("STATUS=" + progress);
    }
    if (show_raster) {
      if (show_progress) out << "\r\033[K";
      out << raster_row(r) << "\n";
    }
    if (show_progress) {
      out << "tick " << r.tick + 1 << "/" << config.ticks << "  cumulative reward " << r.cumulative_reward
          << std::flush;
    }
  });
  // A robot run goes one tick at a time and saves its state after every tick. A stop (device fault, signal,
  // button) interrupts the tick being commanded after its network step but before its movement report, so
  // the run folder is left at the last whole tick, and a resume redoes the interrupted one: every file then
  // agrees, and the resumed run is the unbroken one.
  const bool tick_by_tick = seam->tick_by_tick();
  if (tick_by_tick && !start.resume) log.save_state(loop);
  notify_service("READY=1\nSTATUS=" + cmd.subcommand + " " + dir.string() + " from tick " + std::to_string(loop.tick()));
  const Tick every = cmd.checkpoint_every;
  while (loop.tick() < config.ticks) {
    // The dashboard's pause and checkpoint end a run early, at the next tick boundary (HexapodDashboard::attach).
    const Tick end = tick_by_tick ? loop.tick() + 1 : std::min<Tick>(config.ticks, (loop.tick() / every + 1) * every);
    seam->run(loop, end - loop.tick(), log);
    if (dash && dash->take_checkpoint_request()) log.save_checkpoint(loop);
    if (dash && dash->paused()) {
      dash->flush(loop, "paused");
      while (dash->paused() && !seam->stopping()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // A simulated body stops at the tick boundary after SIGINT or SIGTERM, saved as after any tick; the robot's
    // supervisor turns the signal into a safe stop instead (apps/hexapod/safe_stop.h).
    if (const int stop = runtime::stop_signal(); stop != 0 && !seam->handles_signals() && loop.tick() < config.ticks) {
      log.save_checkpoint(loop);
      if (dash) dash->flush(loop, "stopped");
      json status = status_json("stopped", log.saved_tick(), config.ticks, log.cumulative_reward());
      status["stop"] = "received " + runtime::signal_name(stop);
      write_json(dir / "status.json", status);
      if (show_progress) out << "\n";
      err << "ganglion-hexapod " << cmd.subcommand << ": " << runtime::signal_name(stop) << ": stopped at tick "
          << log.saved_tick() << " of " << config.ticks << "; checkpoint " << (dir / "checkpoint.bin").string()
          << "; go on with: ganglion-hexapod learn --resume " << dir.string() << "\n";
      return runtime::signal_exit_code(stop);
    }
    if (loop.tick() % every == 0 || loop.tick() == config.ticks) {
      log.save_checkpoint(loop);
    } else if (tick_by_tick) {
      log.save_state(loop);
    }
  }
  seam->finish();
  if (show_progress) out << "\n";
  if (dash) dash->flush(loop, "finished");
  std::optional<json> physics;
  const RunOutcome outcome = write_outcome(loop, dir, config, profiles, body_start_seconds, physics);
  print_summary(out, "ganglion-hexapod " + cmd.subcommand, config, outcome, profiles, dir);
  if (physics) print_physics(out, *physics);
  return 0;
}

// calibrate: the self-calibration of a physics body or the robot, alone (learn runs the same at its start).
int calibrate_command(const HexapodCommand& cmd, std::ostream& out) {
  const HexapodRunConfig& r = cmd.run;  // a physics body or the robot (parse_hexapod_args)
  const fs::path dir = !cmd.out.empty() ? fs::path(cmd.out)
                       : r.body == "robot" ? fs::path("runs") / "calibrate-robot"
                                           : fs::path("runs") / ("calibrate-" + r.body + "-seed" + std::to_string(r.seed));
  open_run_folder(dir, cmd, false);
  json calibration;
  if (r.body == "robot") {
#if GANGLION_HAVE_ROBOT
    calibration = calibrate_robot(cmd, dir, out);
#endif
  } else {
    const PreparedBody prepared = prepare_body(r.body, r.seed, true, r.randomize);
    calibration = prepared.calibration;
    calibration["seed"] = r.seed;
    if (json draws = randomization_json(*prepared.body); !draws.is_null()) calibration["randomization"] = std::move(draws);
  }
  calibration["body"] = r.body;
  write_json(dir / "calibration.json", calibration);
  double tripod_max = 0.0;  // the steps the threshold is set from: all but the first, from the centred stance
  const json& steps = calibration["tripod_excursion_deg"];
  for (std::size_t i = 1; i < steps.size(); ++i) tripod_max = std::max(tripod_max, steps[i].get<double>());
  char line[240];
  const std::string seed = r.body == "robot" ? std::string() : ", seed " + std::to_string(r.seed);
  std::snprintf(line, sizeof line,
                "ganglion-hexapod calibrate: body %s%s: threshold %.2f deg (--gyro-threshold %.4f) between "
                "tripod steps of up to %.2f deg and a 4-leg lift of %.2f deg; stride %.2f px\n",
                r.body.c_str(), seed.c_str(), calibration["threshold_deg"].get<double>(),
                calibration["gyro_threshold"].get<double>(),
                tripod_max, calibration["lift_excursion_deg"].get<double>(), calibration["stride_px"].get<double>());
  out << line << "  written to " << (dir / "calibration.json").string() << "\n";
  return 0;
}

// status.json as one line a person reads.
int print_status(const fs::path& dir, const json& status, std::ostream& out) {
  const std::string state = status.at("state").get<std::string>();
  out << dir.string() << ": " << state << " at tick " << status.at("tick").get<Tick>() << " of "
      << status.at("ticks").get<Tick>() << ", cumulative reward " << status.at("cumulative_reward").get<double>();
  if (state == "finished") {
    out << (status.at("converged").get<bool>()
                ? ", converged at tick " + std::to_string(status.at("convergence_tick").get<Tick>())
                : std::string(", not converged"));
  } else if (state == "stopped") {
    out << "; " << status.at("stop").get<std::string>() << "; go on with: ganglion-hexapod learn --resume "
        << dir.string();
  } else {
    out << " (its last checkpoint; a run that was killed resumes from here with --resume)";
  }
  out << "\n";
  return 0;
}

// status DIR: exit 1 when DIR has no status.json or it lacks a field, naming the file and the field.
int status_command(const HexapodCommand& cmd, std::ostream& out) {
  const fs::path dir(cmd.replay);
  runtime::check_run_folder_owner(dir, "ganglion-hexapod");
  const json status = read_json(dir / "status.json");
  try {
    return print_status(dir, status, out);
  } catch (const json::exception& e) {
    throw ConfigError((dir / "status.json").string() + ": " + runtime::json_error_text(e));
  }
}

// walk --gait: a reference gait on a physics body, for S simulated seconds; no network.
int gait_command(const HexapodCommand& cmd, std::ostream& out) {
  const HexapodRunConfig& r = cmd.run;
  const fs::path dir = !cmd.out.empty() ? fs::path(cmd.out)
                                        : fs::path("runs") / ("walk-" + r.body + "-" + cmd.gait + "-seed" +
                                                              std::to_string(r.seed));
  open_run_folder(dir, cmd, false);
  write_json(dir / "config.json", json{{"format_version", 1}, {"body", r.body}, {"gait", cmd.gait},
                                       {"seconds", cmd.seconds}, {"seed", r.seed},
                                       {"randomize", randomize_text(r.randomize)}});
  std::unique_ptr<devices::Body> body = make_body(r.body, r.seed, r.randomize);
  const double start = body_seconds(*body);
  if (!cmd.record.empty() || !cmd.frames.empty()) start_recording(*body, cmd.record, cmd.frames);
  runtime::Ingress ingress(64);
  body->activate(ingress);
  set_tracing(*body);
  walk_gait(*body, cmd.gait, cmd.seconds, ingress);
  write_trace_csv(*body, dir / "movements.csv");
  json summary{{"body", r.body}, {"gait", cmd.gait}, {"seed", r.seed}};
  summary.update(physics_summary(*body, start).value());
  if (json draws = randomization_json(*body); !draws.is_null()) summary["randomization"] = std::move(draws);
  body->deactivate();
  write_json(dir / "summary.json", summary);
  out << "ganglion-hexapod walk: body " << r.body << ", gait " << cmd.gait << ", seed " << r.seed << ", "
      << cmd.seconds << " simulated s; run folder " << dir.string() << "\n";
  print_physics(out, summary);
  return 0;
}

int replay_command(const HexapodCommand& cmd, std::ostream& out, std::ostream& err) {
  const fs::path dir(cmd.replay);
  runtime::check_run_folder_owner(dir, "ganglion-hexapod");
  const bool sweep_folder = fs::exists(dir / "runs.csv");
  std::ifstream ticks(dir / "ticks.csv");
  if (!ticks && !sweep_folder) {
    throw ConfigError(dir.string() + ": neither a run folder (ticks.csv) nor a sweep folder (runs.csv)");
  }
  std::string line;
  std::getline(ticks, line);
  int line_number = 1;
  while (!cmd.quiet && !sweep_folder && std::getline(ticks, line)) {
    ++line_number;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() != 18) {
      throw ConfigError((dir / "ticks.csv").string() + ":" + std::to_string(line_number) + ": expected 18 columns");
    }
    TickRecord r;
    r.tick = static_cast<Tick>(v[0]);
    for (int k = 0; k < 6; ++k) r.legs = static_cast<std::uint8_t>(r.legs | (v[1 + k] != 0 ? 1u << k : 0u));
    r.reward.balance_lost = v[11] != 0;
    r.reward.forward = v[12] != 0;
    r.reward.total = v[16];
    r.cumulative_reward = v[17];
    out << raster_row(r) << "\n";
  }
  if (fs::exists(dir / "summary.json")) out << read_json(dir / "summary.json").dump(2) << "\n";
  if (cmd.no_plots) return 0;
  const fs::path plots = runtime::find_data_file("plots.py", cmd.data_directory);
  const std::string command = "/usr/bin/python3 '" + plots.string() + "' '" + dir.string() + "'";
  if (std::system(command.c_str()) != 0) {
    err << "ganglion-hexapod replay: the plots could not be made (" << command << " failed)\n";
    return 3;
  }
  out << "plots written to " << (dir / "plots").string() << "\n";
  return 0;
}

// The sweep folder from every run of the sweep: runs.csv, config.json, summary.json.
int write_sweep_folder(const HexapodCommand& cmd, const fs::path& dir, std::vector<SweepRun>& runs,
                       const std::vector<runtime::EnergyProfile>& profiles, bool tty, std::ostream& out,
                       std::ostream& err) {
  // After SIGINT/SIGTERM the files hold the runs that finished, and the summary says it is partial. Under
  // MPI a signal may have reached another rank only: its unfinished runs name it.
  const std::size_t runs_requested = runs.size();
  int stopped_by = runtime::stop_signal();
  for (const auto& r : runs) {
    if (stopped_by == 0 && !r.finished) stopped_by = r.stopped_by;
  }
  if (stopped_by != 0) std::erase_if(runs, [](const SweepRun& r) { return !r.finished; });
  std::ostringstream csv;
  csv.precision(17);
  csv << "body,rule,learning_rate,seed,converged,convergence_tick,spikes_to_convergence,cpg_spikes,cumulative_reward";
  for (const auto& p : profiles) csv << ",energy_joules_" << p.name;
  csv << ",forward_m,mean_speed_mps,max_tilt_deg,falls,device_fault\n";  // physics: empty unless a MuJoCo body
  for (const auto& r : runs) {
    csv << r.body << ',' << rule_label(cmd.sweep.base.circuit, r.rule) << ',' << r.learning_rate << ',' << r.seed << ','
        << (r.outcome.converged ? 1 : 0) << ',' << r.outcome.convergence_tick << ','
        << (r.outcome.converged ? static_cast<long long>(r.outcome.spikes_to_convergence) : -1) << ','
        << r.outcome.cpg_spikes << ',' << r.outcome.cumulative_reward;
    for (const auto& p : profiles) {
      csv << ',';
      if (r.outcome.converged) csv << runtime::price_counts(r.outcome.counts_to_convergence, p).total_joules;
    }
    for (const char* key : {"forward_m", "mean_speed_mps", "max_tilt_deg", "falls"}) {
      csv << ',';
      if (r.physics.contains(key)) csv << r.physics[key].dump();
    }
    csv << ',' << (r.physics.is_null() ? "" : r.fault.empty() ? "0" : "1") << "\n";
  }
  runtime::write_file_atomically(dir / "runs.csv", csv.str());
  json config = config_json(cmd.sweep.base);
  config["sweep"] = {{"bodies", cmd.sweep.bodies}, {"seeds", cmd.sweep.seeds}, {"first_seed", cmd.sweep.first_seed},
                     {"learning_rates", cmd.sweep.learning_rates}};
  json rules = json::array();
  for (auto r : cmd.sweep.rules) rules.push_back(rule_label(cmd.sweep.base.circuit, r));
  config["sweep"]["rules"] = rules;
  write_json(dir / "config.json", config);
  json summary = sweep_summary(cmd.sweep, runs, profiles);
  json faults = json::array();
  for (const auto& r : runs) {
    if (r.fault.empty()) continue;
    faults.push_back({{"body", r.body}, {"rule", rule_label(cmd.sweep.base.circuit, r.rule)},
                      {"learning_rate", r.learning_rate}, {"seed", r.seed}, {"tick", r.outcome.ticks},
                      {"fault", r.fault}});
  }
  if (!faults.empty()) {
    summary["device_faults"] = faults;
    err << "sweep: " << faults.size() << " run(s) ended early with a device fault; see device_faults in "
        << (dir / "summary.json").string() << "\n";
  }
  if (stopped_by != 0) {
    summary["stopped"] = {{"signal", runtime::signal_name(stopped_by)}, {"runs_requested", runs_requested}};
  }
  write_json(dir / "summary.json", summary);
  if (stopped_by != 0) {
    if (tty) err << "\n";
    err << "ganglion-hexapod sweep: " << runtime::signal_name(stopped_by) << ": stopped after " << runs.size() << " of "
        << runs_requested << " runs; the finished ones are in " << (dir / "runs.csv").string() << " and "
        << (dir / "summary.json").string() << "\n";
    return runtime::signal_exit_code(stopped_by);
  }
  if (!cmd.quiet) {
    for (const auto& c : summary["per_config"]) {
      out << c["body"].get<std::string>() << " / " << c["rule"].get<std::string>() << ":\n";
      for (const auto& l : c["per_lr"]) {
        out << "  lr " << l["learning_rate"] << ": converged " << l["converged_fraction"].get<double>() * 100
            << "%, median tick " << l["median_convergence_tick"] << ", median spikes "
            << l["median_spikes_to_convergence"] << "\n";
      }
    }
  }
  out << "sweep: " << runs.size() << " runs, " << summary["converged_fraction"].get<double>() * 100
      << "% converged; summary in " << (dir / "summary.json").string() << "\n";
  return 0;
}

// Under MPI (`ranks` of more than one) every rank runs its share and rank 0 writes the folder.
int sweep_command(const HexapodCommand& cmd, std::ostream& out, std::ostream& err, SweepRanks* ranks) {
  const fs::path dir = cmd.out.empty() ? fs::path("runs/sweep") : fs::path(cmd.out);
  const bool across_ranks = ranks != nullptr && ranks->ranks() > 1;
  const bool root = !across_ranks || ranks->rank() == 0;
  if (root) open_run_folder(dir, cmd, false);
  const auto profiles = default_profiles(cmd.data_directory);
  // The bar redraws one line with \r, which a rank's line-prefixed standard error cannot carry.
  const bool tty = ::isatty(STDERR_FILENO) == 1 && !cmd.quiet && !across_ranks;
  auto runs = run_sweep(cmd.sweep, [&](std::size_t done, std::size_t total) {
    if (!tty) return;
    const int width = 40;
    const int filled = static_cast<int>(width * done / total);
    err << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << "/" << total
        << std::flush;
    if (done == total) err << "\n";
  }, ranks);
  if (!root) {
    ranks->written();
    return runtime::stop_signal() != 0 ? runtime::signal_exit_code(runtime::stop_signal()) : 0;
  }
  const int code = write_sweep_folder(cmd, dir, runs, profiles, tty, out, err);
  if (across_ranks) ranks->written();
  return code;
}

}  // namespace

runtime::RunIdentity run_folder_identity(const fs::path& dir) {
  return run_identity(read_json(dir / "config.json"), dir / "config.json");
}

int hexapod_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, SweepRanks* ranks) {
  HexapodCommand cmd;
  if (const std::optional<int> exit = read_hexapod_command_line(args, cmd, out, err)) return *exit;
  if (ranks != nullptr && ranks->ranks() > 1 && cmd.subcommand != "sweep") {
    err << "ganglion-hexapod: " << cmd.subcommand << " runs in one process; only sweep spreads over MPI ranks (its "
        << "runs are shared among them): start " << cmd.subcommand << " without mpirun or srun (see ganglion-hexapod "
        << cmd.subcommand << " --help)\n";
    return 2;
  }
#if GANGLION_HAVE_ROBOT
  if (cmd.subcommand == "probe" || cmd.subcommand == "servo") {
    return run_robot_tool_command(cmd.subcommand, cmd.robot_tool, out, err);
  }
#endif
  // A failure is said on stderr and, under systemd (Type=notify), as the service's status.
  const auto fail = [&](int code, const std::string& message) {
    const std::string line = "ganglion-hexapod " + cmd.subcommand + ": " + message;
    err << line << "\n";
    notify_service("STATUS=" + line + " (exit " + std::to_string(code) + ")");
    return code;
  };
  try {
    if (cmd.subcommand == "replay") return replay_command(cmd, out, err);
    if (cmd.subcommand == "status") return status_command(cmd, out);
    if (cmd.subcommand == "serve") {
      return serve_run_folder(cmd.replay, cmd.serve.empty() ? "127.0.0.1:8080" : cmd.serve, cmd.data_directory, out);
    }
    if (cmd.subcommand == "sweep") return sweep_command(cmd, out, err, ranks);
    if (cmd.subcommand == "walk" && !cmd.gait.empty()) return gait_command(cmd, out);
    if (cmd.subcommand == "calibrate") return calibrate_command(cmd, out);
    return run_loop_command(cmd, out, err);
#if GANGLION_HAVE_ROBOT
  } catch (const RobotStopped& e) {
    return fail(robot_stop_exit_code(e.stop()), std::string("robot stopped: ") + e.what());
#endif
  } catch (const cli::UsageError& e) {  // found only once the command runs: an --out folder in use, a changed config
    return fail(2, e.what());
  } catch (const json::exception& e) {  // a run folder's JSON file without a field it needs
    return fail(1, "a run folder file is malformed: " + runtime::json_error_text(e));
  } catch (const std::bad_alloc&) {
    return fail(1, "out of memory");
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}

int hexapod_main(int argc, char** argv, SweepRanks* ranks) {
  runtime::install_stop_signals();
  return hexapod_main(cli::arguments(argc, argv), std::cout, std::cerr, ranks);
}

}  // namespace ganglion::apps::hexapod
