// Tests of the robot side of ganglion-hexapod: the robot config, every fault path of the safe stop end to end
// on the in-process bus with the register models, SIGTERM, probe and servo.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_loop.h"
#include "app_test_support.h"
#include "runtime/stop_signals.h"
#include "tests/pending_signal_support.h"

#if GANGLION_HAVE_ROBOT
#include "apps/hexapod/robot_commands.h"
#include "apps/hexapod/robot_config.h"
#include "apps/hexapod/safe_stop.h"
#include "devices/mpu6050_registers.h"
#include "devices/pca9685_registers.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using devices::FaultCode;
using devices::I2cFault;
using devices::I2cFaultKind;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = test_support::fresh_dir("robot-test", name);
  fs::create_directories(dir);
  return dir;
}

using test_support::slurp;

// A fast robot: short servo waits, few calibration samples.
// With --fake-bus and no "fake:" camera, the camera is the fake robot's floor camera (robot_commands.h).
constexpr const char* kFastConfig = R"(
step: {update_period_ms: 2, settle_time_ms: 5, movement_timeout_ms: 3000}
imu: {sample_period_ms: 5, calibration_samples: 5}
)";

fs::path write_config(const fs::path& dir, const std::string& text) {
  const fs::path path = dir / "robot.yaml";
  std::ofstream(path) << text;
  return path;
}

// The body the tests load checkpoints into: robot checkpoints carry no body state.
class NullBody final : public devices::Body {
 public:
  std::string_view name() const override { return "robot"; }
  void command(std::uint8_t, Tick) override {}
  devices::BodyPose pose() const override { return {}; }
  std::vector<std::byte> save_state() const override { return {}; }
  void restore_state(std::span<const std::byte> bytes) override { ASSERT_TRUE(bytes.empty()); }
};

HexapodRunConfig robot_run(Tick ticks) {
  HexapodRunConfig run;
  run.body = "robot";
  run.ticks = ticks;
  return run;
}

Tick checkpoint_tick(const fs::path& file, Tick ticks) {
  HexapodLoop loop(robot_run(ticks), std::make_unique<NullBody>());
  // A checkpoint the program wrote carries its run folder's identity.
  if (fs::exists(file.parent_path() / "config.json")) loop.set_run_identity(run_folder_identity(file.parent_path()));
  loop.load_checkpoint(file);
  return loop.tick();
}

// ---- config ------------------------------------------------------------------------------------------------

TEST(RobotConfig, ShippedConfigIsValidAndHoldsTheDocumentedDefaults) {
  const fs::path source_dir = GANGLION_SOURCE_DIR;
  const RobotConfig shipped = load_robot_config((source_dir / "apps/hexapod/config/robot.yaml").string());
  const RobotConfig defaults;
  EXPECT_EQ(shipped.bus, "/dev/i2c-1");
  EXPECT_EQ(shipped.pca9685_addresses, (std::vector<std::uint8_t>{0x40, 0x5F}));
  EXPECT_EQ(shipped.pwm_frequency_hz, defaults.pwm_frequency_hz);
  EXPECT_EQ(shipped.mpu6050_address, 0x68);
  EXPECT_EQ(shipped.dlpf_config, defaults.dlpf_config);
  EXPECT_EQ(shipped.sample_rate_divider, defaults.sample_rate_divider);
  EXPECT_EQ(shipped.gpio_chip, "gpiochip0");
  EXPECT_FALSE(shipped.data_ready_line);
  EXPECT_FALSE(shipped.stop_button_line);
  EXPECT_EQ(shipped.camera_source, std::string(devices::camera::kPiCameraPipeline));
  EXPECT_EQ(shipped.camera_open_timeout, defaults.camera_open_timeout);
  ASSERT_TRUE(shipped.calibration_file);
  EXPECT_EQ(shipped.calibration.servos, devices::default_raspclaws_calibration().servos);
  EXPECT_EQ(shipped.lift_counts, 90);
  EXPECT_EQ(shipped.swing_counts, 35);
  EXPECT_EQ(shipped.update_period, defaults.update_period);
  EXPECT_EQ(shipped.settle_time, defaults.settle_time);
  EXPECT_EQ(shipped.movement_timeout, defaults.movement_timeout);
  EXPECT_EQ(shipped.sample_period, defaults.sample_period);
  EXPECT_EQ(shipped.calibration_samples, defaults.calibration_samples);
}

std::string config_error(const std::string& text) {
  try {
    parse_robot_config(text, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotConfig, RejectsUnknownKeyNamingFileLineColumnAndField) {
  EXPECT_EQ(config_error("pca9685:\n  adresses: [0x40]\n"),
            "robot.yaml:2:3: field 'pca9685.adresses': unknown key 'adresses'; expected one of: addresses, frequency_hz");
  EXPECT_EQ(config_error("camra: {}\n"),
            "robot.yaml:1:1: field 'camra': unknown key 'camra'; expected one of: i2c, pca9685, mpu6050, gpio, camera, "
            "calibration, step, imu");
}

TEST(RobotConfig, RejectsBadValuesNamingTheField) {
  EXPECT_EQ(config_error("mpu6050:\n  address: 0x80\n"),
            "robot.yaml:2:12: field 'mpu6050.address': must be within 3..119, not 0x80");
  EXPECT_EQ(config_error("pca9685: {addresses: [0x40, zz]}\n"),
            "robot.yaml:1:29: field 'pca9685.addresses[1]': must be an integer (decimal, or hex as 0x40), not 'zz'");
  EXPECT_EQ(config_error("step:\n  settle_time_ms: 0\n"),
            "robot.yaml:2:19: field 'step.settle_time_ms': must be within 1..3600000, not 0");
  EXPECT_EQ(config_error("gpio: {chip: gpiochip0, chip: gpiochip1}\n"),
            "robot.yaml:1:25: field 'gpio.chip': duplicate key 'chip' (first given at 1:8)");
  EXPECT_EQ(config_error("calibration: /nonexistent/cal.yaml\n"),
            "robot.yaml:1:14: field 'calibration': /nonexistent/cal.yaml: cannot read servo calibration: No such file or "
            "directory");
}

TEST(RobotConfig, RefusesAFifoOrAnOversizedFileWithoutBlocking) {
  const fs::path dir = temp_dir("config-bounds");
  const fs::path fifo = dir / "robot.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_robot_config(fifo.string());
    ADD_FAILURE() << "a FIFO was read";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), fifo.string() + ": cannot read robot config: is a FIFO, not a regular file");
  }
  const fs::path big = dir / "big.yaml";
  std::ofstream(big) << std::string(kRobotConfigFileBound.max_bytes + 1, '#');
  try {
    load_robot_config(big.string());
    ADD_FAILURE() << "an oversized file was read";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), big.string() + ": cannot read robot config: 262145 bytes, over the limit of 262144 bytes");
  }
}

TEST(RobotConfig, ReadsHexAddressesLinesAndRelativeCalibration) {
  const fs::path dir = temp_dir("config");
  std::ofstream(dir / "cal.yaml") << "servos:\n  left_I_swing: {trim: 5, direction: 1, min: 150, max: 450}\n";
  const RobotConfig c = parse_robot_config(
      "pca9685: {addresses: [0x5F]}\nmpu6050: {address: 0x69}\ngpio: {data_ready_line: 17, stop_button_line: 27}\n"
      "calibration: cal.yaml\n",
      (dir / "robot.yaml").string());
  EXPECT_EQ(c.pca9685_addresses, (std::vector<std::uint8_t>{0x5F}));
  EXPECT_EQ(c.mpu6050_address, 0x69);
  EXPECT_EQ(c.data_ready_line, 17u);
  EXPECT_EQ(c.stop_button_line, 27u);
  EXPECT_EQ(*c.calibration_file, (dir / "cal.yaml").string());
  EXPECT_EQ(c.calibration.servos[0].trim, 5);
  EXPECT_TRUE(robot_body_parameters(c).imu.data_ready_interrupt);
}

// ---- every fault path, end to end on the in-process bus ---------------------------------------------------

// The PCA9685 traffic must end in the safe stance (every servo's last pulse its centre, 300) followed by one
// ALL_LED_OFF_H = 0x10 write; the registers then hold LEDn = {ON 0, 0; OFF 0x2C, 0x10} (300 with full off).
void expect_safe_stance_then_all_off(FakeRobotHardware& hw) {
  std::vector<devices::I2cTransfer> log;
  for (const auto& t : hw.bus().transfers()) {
    if (t.address == 0x40 && t.status == devices::I2cStatus::kOk && !t.written.empty()) log.push_back(t);
  }
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().written, (std::vector<std::uint8_t>{devices::pca9685::kAllLedOffH, 0x10}));
  std::array<int, 14> last_pulse{};
  last_pulse.fill(-1);
  for (std::size_t i = 0; i + 1 < log.size(); ++i) {
    const auto& w = log[i].written;
    if (w.size() != 5 || w[0] < devices::pca9685::kLed0OnL || w[0] >= devices::pca9685::channel_base(14)) continue;
    last_pulse[(w[0] - devices::pca9685::kLed0OnL) / 4] = w[3] | (w[4] << 8);
  }
  for (int c = 0; c < 14; ++c) EXPECT_EQ(last_pulse[c], 300) << "channel " << c;
  for (int c = 0; c < 16; ++c) {
    const std::uint8_t base = devices::pca9685::channel_base(c);
    const std::vector<std::uint8_t> regs = {hw.pwm().register_value(base), hw.pwm().register_value(base + 1),
                                            hw.pwm().register_value(base + 2), hw.pwm().register_value(base + 3)};
    const std::vector<std::uint8_t> expected =
        c < 14 ? std::vector<std::uint8_t>{0x00, 0x00, 0x2C, 0x10} : std::vector<std::uint8_t>{0x00, 0x00, 0x00, 0x10};
    EXPECT_EQ(regs, expected) << "channel " << c;
    EXPECT_EQ(hw.pwm().channel(c).high_counts(), 0) << "channel " << c;
  }
}

struct FaultRun {
  std::optional<RobotStop> stop;
  Tick tick = 0;
  Tick checkpoint_tick = -1;
};

// Builds the robot exactly as `learn --body robot --fake-bus` does, runs it until the stop, then saves and
// reloads the checkpoint as the CLI does.
FaultRun run_until_stop(const std::string& name, const std::string& config_text, std::optional<FakeFault> fault,
                        const std::function<void(RobotSession&)>& mid_run = nullptr) {
  const fs::path dir = temp_dir(name);
  std::ostringstream log;
  RobotSession session(parse_robot_config(config_text, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().set_record_transfers(true);
  if (fault) session.inject_at_tick(*fault);
  session.bring_up();
  const Tick ticks = 400;
  HexapodLoop loop(robot_run(ticks), session.take_body());
  session.start(loop.simulator().io_context());
  std::thread helper;
  if (mid_run) helper = std::thread([&] { mid_run(session); });
  FaultRun out;
  try {
    loop.run(ticks);
  } catch (const RobotStopped& e) {
    out.stop = e.stop();
  }
  if (helper.joinable()) helper.join();
  out.tick = loop.tick();
  loop.save_checkpoint(dir / "checkpoint.bin");
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
  out.checkpoint_tick = checkpoint_tick(dir / "checkpoint.bin", ticks);
  EXPECT_TRUE(session.body().park_result() && session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
  return out;
}

TEST(RobotSafeStop, PcaNackMidRunParksWithCheckpointAndExitCode4) {
  const FaultRun r = run_until_stop("pca-nack", kFastConfig, FakeFault{0x40, {I2cFaultKind::kNack, 1}, 3});
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->cause, RobotStopCause::kDeviceFault);
  EXPECT_EQ(r.stop->fault, FaultCode::kBusNack);
  EXPECT_EQ(r.stop->device, "PCA9685 at 0x40");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 4);
  EXPECT_GE(r.tick, 4);
  EXPECT_LT(r.tick, 400);
  EXPECT_EQ(r.checkpoint_tick, r.tick);
}

TEST(RobotSafeStop, PcaTimeoutMidRunParks) {
  const FaultRun r = run_until_stop("pca-timeout", kFastConfig, FakeFault{0x40, {I2cFaultKind::kTimeout, 1}, 5});
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->fault, FaultCode::kBusTimeout);
  EXPECT_EQ(r.stop->device, "PCA9685 at 0x40");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 4);
}

TEST(RobotSafeStop, ImuNackMidRunParks) {
  const FaultRun r =
      run_until_stop("imu-nack", kFastConfig, FakeFault{0x68, {I2cFaultKind::kNack, I2cFault::kUntilCleared}, 2});
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->fault, FaultCode::kBusNack);
  EXPECT_EQ(r.stop->device, "MPU-6050 at 0x68");
}

TEST(RobotSafeStop, StuckImuMidRunParks) {
  I2cFault stuck{I2cFaultKind::kStuck, I2cFault::kUntilCleared};
  stuck.stuck_value = 0x12;
  const FaultRun r = run_until_stop("imu-stuck", kFastConfig, FakeFault{0x68, stuck, 2});
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->fault, FaultCode::kSensorStuck);
  EXPECT_EQ(r.stop->device, "MPU-6050 at 0x68");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 4);
}

TEST(RobotSafeStop, LostCameraParksWithExitCode6) {
  const FaultRun r = run_until_stop(
      "camera", "step: {update_period_ms: 2, settle_time_ms: 5}\nimu: {sample_period_ms: 5, calibration_samples: 5}\n"
                "camera: {source: \"fake:fps=0,frames=7\"}\n",
      std::nullopt);
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->cause, RobotStopCause::kCameraLost);
  EXPECT_EQ(r.stop->fault, FaultCode::kCameraLost);
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 6);
  // Frames: 1 at bring-up, 2 per movement, so tick 3's movement finds none; its io phase had begun (tick 4).
  EXPECT_EQ(r.tick, 4);
}

// A camera whose grab hangs is a camera fault, not a movement timeout, and the grab is interrupted so that
// the robot thread reaches the park.
TEST(RobotSafeStop, StalledCameraIsACameraFaultAndParksWithExitCode6) {
  const FaultRun r = run_until_stop(
      "camera-stall", "step: {update_period_ms: 2, settle_time_ms: 5, movement_timeout_ms: 200}\n"
                      "imu: {sample_period_ms: 5, calibration_samples: 5}\n"
                      "camera: {source: \"fake:fps=0,stall_at=5\"}\n",
      std::nullopt);
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->cause, RobotStopCause::kCameraLost);
  EXPECT_EQ(r.stop->fault, FaultCode::kCameraLost);
  EXPECT_EQ(r.stop->device, "camera");
  EXPECT_EQ(r.stop->message, "camera: fake camera 160x120, pan 0 px/frame gave no frame within 200 ms (it stalled)");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 6);
  // Frame 0 at bring-up, then 2 per movement: frame 5 is the one before tick 2's movement.
  EXPECT_EQ(r.tick, 3);
}

TEST(RobotSafeStop, MovementThatNeverFinishesTimesOutWithExitCode5) {
  const FaultRun r = run_until_stop(
      "timeout", "step: {update_period_ms: 20, settle_time_ms: 200, movement_timeout_ms: 30}\n"
                 "imu: {sample_period_ms: 5, calibration_samples: 5}\ncamera: {source: \"fake:fps=0\"}\n",
      std::nullopt);
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->cause, RobotStopCause::kMovementTimeout);
  EXPECT_EQ(r.stop->device, "step sequencer");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 5);
}

TEST(RobotSafeStop, SignalStopThroughTheStopIngressParksWithExitCode143) {
  const FaultRun r = run_until_stop("signal", kFastConfig, std::nullopt, [](RobotSession& session) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    (void)session;
    ::kill(::getpid(), SIGTERM);  // the signal_set turns it into kStop(kSignal) through the stop ingress
  });
  ASSERT_TRUE(r.stop);
  EXPECT_EQ(r.stop->cause, RobotStopCause::kSignal);
  EXPECT_EQ(r.stop->device, "SIGTERM");
  EXPECT_EQ(robot_stop_exit_code(*r.stop), 143);
}

TEST(RobotSafeStop, BringUpWithoutAPca9685FailsWithExitCode7) {
  const fs::path dir = temp_dir("bring-up");
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().inject(0x40, {I2cFaultKind::kNack, I2cFault::kUntilCleared});
  try {
    session.bring_up();
    FAIL() << "bring-up succeeded";
  } catch (const RobotStopped& e) {
    EXPECT_EQ(e.stop().cause, RobotStopCause::kBringUpFailed);
    EXPECT_EQ(e.stop().fault, FaultCode::kDeviceNotFound);
    EXPECT_EQ(robot_stop_exit_code(e.stop()), 7);
  }
}

// Brings the session up with the program's stop-signal handler installed, after `before` (which may raise a
// signal); the stop that ended bring-up, if one did.
std::optional<RobotStop> bring_up_with_stop_signals(RobotSession& session, const std::function<void()>& before) {
  runtime::install_stop_signals();
  before();
  std::optional<RobotStop> stop;
  try {
    session.bring_up();
  } catch (const RobotStopped& e) {
    stop = e.stop();
  }
  runtime::reset_stop_signal_for_testing();
  return stop;
}

// A SIGTERM that the program's handler recorded before bring-up (runtime/stop_signals.h) ends bring-up at its
// first check, right after the safe stance: no gyro sample is read, and the legs park as in any safe stop.
TEST(RobotSafeStop, ASignalBeforeBringUpParksWithoutTheGyroCalibrationAndExitCode143) {
  const fs::path dir = temp_dir("bring-up-signal");
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().set_record_transfers(true);
  const std::optional<RobotStop> stop = bring_up_with_stop_signals(session, [] { ::raise(SIGTERM); });
  ASSERT_TRUE(stop) << "bring-up went on after the signal";
  EXPECT_EQ(stop->cause, RobotStopCause::kSignal);
  EXPECT_EQ(stop->device, "SIGTERM");
  EXPECT_EQ(stop->message,
            "received SIGTERM (15) during bring-up, with the gyro calibration at 0 of 5 samples; legs in the safe "
            "stance, then PWM all-off");
  EXPECT_EQ(robot_stop_exit_code(*stop), 143);
  EXPECT_EQ(session.body().imu().gyro_calibration_samples(), 0u);
  EXPECT_EQ(session.body().imu().stats().bursts, 0u);
  EXPECT_FALSE(session.body().sampler().running());
  ASSERT_TRUE(session.body().park_result());
  EXPECT_TRUE(session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
}

// The IMU at the robot's address, seen through a tap that raises SIGTERM once the gyro calibration has read
// `samples` bursts, as a signal arriving between two calibration samples would.
class SignalAfterBursts final : public devices::I2cPeripheral {
 public:
  SignalAfterBursts(devices::Mpu6050Model& imu, int samples) : imu_(imu), samples_(samples) {}
  int bursts() const { return bursts_; }

 protected:
  std::uint8_t read_register(std::uint8_t reg) override {
    if (reg == devices::mpu6050::kAccelXoutH && ++bursts_ == samples_) ::raise(SIGTERM);
    const std::uint8_t address[] = {reg};
    std::uint8_t value = 0;
    imu_.receive(address);
    imu_.transmit(std::span(&value, 1));
    return value;
  }
  void write_register(std::uint8_t reg, std::uint8_t value) override {
    const std::uint8_t bytes[] = {reg, value};
    imu_.receive(bytes);
  }

 private:
  devices::Mpu6050Model& imu_;
  int samples_;
  int bursts_ = 0;
};

// A signal in the middle of the gyro calibration ends bring-up before the next sample: the calibration stops at
// the samples it has read, nothing is calibrated from them, and the legs park as in any safe stop.
TEST(RobotSafeStop, ASignalInTheMiddleOfTheGyroCalibrationStopsItBeforeTheNextSampleAndParks) {
  const fs::path dir = temp_dir("bring-up-signal-mid-calibration");
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  SignalAfterBursts tap(session.fake()->imu(), 3);
  session.fake()->bus().detach(0x68);
  session.fake()->bus().attach(0x68, tap);
  session.fake()->bus().set_record_transfers(true);
  const std::optional<RobotStop> stop = bring_up_with_stop_signals(session, [] {});
  ASSERT_TRUE(stop) << "bring-up went on after the signal";
  EXPECT_EQ(stop->cause, RobotStopCause::kSignal);
  EXPECT_EQ(stop->message,
            "received SIGTERM (15) during bring-up, with the gyro calibration at 3 of 5 samples; legs in the safe "
            "stance, then PWM all-off");
  EXPECT_EQ(robot_stop_exit_code(*stop), 143);
  EXPECT_EQ(tap.bursts(), 3);
  EXPECT_EQ(session.body().imu().gyro_calibration_samples(), 3u);
  EXPECT_FALSE(session.body().sampler().running());
  ASSERT_TRUE(session.body().park_result());
  EXPECT_TRUE(session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
}

// ---- the program ------------------------------------------------------------------------------------------

struct Program {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs ganglion-hexapod; `while_running(pid, stdout_file)` may signal it.
Program run_program(const std::vector<std::string>& args, const fs::path& dir,
                    const std::function<void(pid_t, const fs::path&)>& while_running = nullptr) {
  const fs::path out_file = dir / "stdout.txt", err_file = dir / "stderr.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(out_file.c_str(), "w", stdout);
    std::freopen(err_file.c_str(), "w", stderr);
    std::vector<char*> argv;
    std::string binary = GANGLION_HEXAPOD_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    std::_Exit(127);
  }
  if (while_running) while_running(pid, out_file);
  int status = 0;
  ::waitpid(pid, &status, 0);
  Program p;
  p.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  p.out = slurp(out_file);
  p.err = slurp(err_file);
  return p;
}

TEST(RobotProgram, FaultOnTheFakeBusExitsWith4NamingDeviceAndFaultAndSavesACheckpoint) {
  const fs::path dir = temp_dir("program-fault");
  const fs::path config = write_config(dir, kFastConfig);
  const Program p = run_program({"learn", "--body", "robot", "--fake-bus", "--config", config.string(), "--fake-fault",
                                 "pca9685:nack@4", "--ticks", "300", "--quiet", "--out", (dir / "run").string()},
                                dir);
  EXPECT_EQ(p.exit_code, 4) << p.err;
  EXPECT_NE(p.out.find("SIMULATION"), std::string::npos);
  EXPECT_NE(p.err.find("ganglion-hexapod learn: robot stopped: device fault bus_nack (fault code 1) on PCA9685 at 0x40"),
            std::string::npos)
      << p.err;
  EXPECT_NE(p.err.find("legs in the safe stance, then PWM all-off; learning stopped; checkpoint"), std::string::npos)
      << p.err;
  // The fault hit while tick 4 was commanded: the folder stops at the last whole tick, 4, which a resume redoes.
  EXPECT_EQ(checkpoint_tick(dir / "run" / "checkpoint.bin", 300), 4);
  EXPECT_NE(p.err.find("at tick 4 (tick 4 is redone on --resume)"), std::string::npos) << p.err;
}

// The first column of each data row of a CSV file.
std::vector<std::string> first_column(const fs::path& csv) {
  std::vector<std::string> cells;
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) cells.push_back(line.substr(0, line.find(',')));
  return cells;
}

TEST(RobotProgram, AfterAFaultStopAndAResumeEveryFileCountsEveryTickOnce) {
  const fs::path dir = temp_dir("program-fault-resume");
  const fs::path config = write_config(dir, kFastConfig);
  const fs::path run = dir / "run";
  const Program stopped = run_program({"learn", "--body", "robot", "--fake-bus", "--config", config.string(),
                                       "--fake-fault", "pca9685:nack@4", "--ticks", "20", "--quiet", "--out",
                                       run.string()},
                                      dir);
  ASSERT_EQ(stopped.exit_code, 4) << stopped.err;
  EXPECT_EQ(first_column(run / "ticks.csv"), (std::vector<std::string>{"0", "1", "2", "3"}));
  const auto status = nlohmann::json::parse(slurp(run / "status.json"));
  EXPECT_EQ(status.at("state"), "stopped");
  EXPECT_EQ(status.at("tick"), 4);
  EXPECT_EQ(status.at("stop").get<std::string>().rfind("device fault bus_nack (fault code 1) on PCA9685 at 0x40", 0), 0u);
  const Program resumed =
      run_program({"learn", "--resume", run.string(), "--fake-bus", "--config", config.string(), "--quiet"}, dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  std::vector<std::string> every_tick;
  for (int t = 0; t < 20; ++t) every_tick.push_back(std::to_string(t));
  EXPECT_EQ(first_column(run / "ticks.csv"), every_tick);
  const auto summary = nlohmann::json::parse(slurp(run / "summary.json"));
  const auto energy = nlohmann::json::parse(slurp(run / "energy.json"));
  EXPECT_EQ(summary.at("ticks"), 20);
  const std::size_t recorded_spikes = first_column(run / "spikes.csv").size();
  EXPECT_EQ(summary.at("network_spikes").get<std::size_t>(), recorded_spikes);
  EXPECT_EQ(energy.at("run").at("counts").at("spikes").get<std::size_t>(), recorded_spikes);
  EXPECT_EQ(checkpoint_tick(run / "checkpoint.bin", 20), 20);
  EXPECT_EQ(nlohmann::json::parse(slurp(run / "status.json")).at("state"), "finished");
}

TEST(RobotProgram, SigtermStopsALearningRobotInOrderWithExitCode143) {
  const fs::path dir = temp_dir("program-sigterm");
  const fs::path config = write_config(dir, kFastConfig);
  const Program p = run_program(
      {"learn", "--body", "robot", "--fake-bus", "--config", config.string(), "--ticks", "100000", "--quiet", "--out",
       (dir / "run").string()},
      dir, [](pid_t pid, const fs::path& out_file) {
        for (int i = 0; i < 600 && slurp(out_file).find("robot: running") == std::string::npos; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a few ticks in
        ::kill(pid, SIGTERM);
      });
  EXPECT_EQ(p.exit_code, 143) << p.out << p.err;
  EXPECT_NE(p.err.find("robot stopped: signal on SIGTERM: received SIGTERM (15)"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("legs in the safe stance, then PWM all-off"), std::string::npos) << p.err;
  EXPECT_GT(checkpoint_tick(dir / "run" / "checkpoint.bin", 100000), 0);
}

// ---- the self-calibration on the robot path (RobotBody::calibrate, the code MuJoCo runs too) -----------------

double largest_gait_step(const devices::BodyCalibration& c) {  // the steps after the first, from the centred stance
  double largest = 0.0;
  for (std::size_t i = 1; i < c.tripod_excursion_deg.size(); ++i) largest = std::max(largest, c.tripod_excursion_deg[i]);
  return largest;
}

// The fake robot sags 2.5° on a tripod and tips 20° on a 4-leg lift, and a stride moves the floor camera by
// 70 counts × 0.4 mm × 400 rows/m = 11.2 rows: the calibration must find those, and put the threshold halfway.
TEST(RobotCalibration, PutsTheThresholdHalfwayBetweenTheFakeRobotsTripodAndItsLift) {
  const fs::path dir = temp_dir("calibration");
  std::ostringstream log;
  // The legs hold each step for 150 ms, so the fake tips all the way (20° at 200°/s takes 0.1 s).
  RobotSession session(parse_robot_config("step: {update_period_ms: 2, settle_time_ms: 150}\n"
                                          "imu: {sample_period_ms: 5, calibration_samples: 5}\n",
                                          (dir / "robot.yaml").string()),
                       true, log);
  session.fake()->bus().set_record_transfers(true);
  session.bring_up();
  const devices::BodyCalibration c = session.calibrate(devices::CalibrationParameters{});
  // The fake runs on wall-clock threads, so a loaded machine can cut a tip short or stretch a sag. The
  // fake turns the torso and sets the gyro's rate on one thread, the sampler reads it on another, and the
  // estimator integrates each sample over the nominal 5 ms: when the turning thread runs late, the sampler
  // reads its 200 °/s more often than 20 times, 1° each, so the 20° tip can read more (21.1° under ASan).
  // The bounds allow half and twice the tip; the threshold's rule is exact.
  const double tripod = largest_gait_step(c);
  EXPECT_GT(tripod, 1.0);
  EXPECT_LT(tripod, 5.0);
  EXPECT_GT(c.lift_excursion_deg, 10.0);
  EXPECT_LT(c.lift_excursion_deg, 40.0);
  EXPECT_LT(c.rest_excursion_deg, 0.5);
  EXPECT_DOUBLE_EQ(c.threshold_deg, tripod + 0.5 * (c.lift_excursion_deg - tripod));
  EXPECT_DOUBLE_EQ(c.gyro_threshold_report, c.threshold_deg * 0.05);
  ASSERT_EQ(c.tripod_progress_px.size(), 4u);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_NEAR(c.tripod_progress_px[i], 11, 2) << "step " << i;
  // Calibrated: the body's detector and stride are the ones it measured.
  EXPECT_DOUBLE_EQ(session.body().balance().parameters().threshold_deg, c.threshold_deg);
  session.body().deactivate();
  expect_safe_stance_then_all_off(*session.fake());
}

// Calibration refuses to start with an IMU that stops answering: the legs are parked, nothing is learned,
// and the exit code is bring-up's.
TEST(RobotCalibration, AnImuThatStopsAnsweringIsRefusedWithTheLegsParkedAndExitCode7) {
  const fs::path dir = temp_dir("calibration-imu-gone");
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().set_record_transfers(true);
  session.bring_up();
  session.fake()->bus().inject(0x68, {I2cFaultKind::kNack, I2cFault::kUntilCleared});
  try {
    session.calibrate(devices::CalibrationParameters{});
    ADD_FAILURE() << "calibrated";
  } catch (const RobotStopped& e) {
    EXPECT_EQ(e.stop().cause, RobotStopCause::kBringUpFailed);
    EXPECT_EQ(e.stop().fault, FaultCode::kBusNack);
    EXPECT_EQ(e.stop().device, "MPU-6050 at 0x68");
    EXPECT_EQ(robot_stop_exit_code(e.stop()), 7);
  }
  ASSERT_TRUE(session.body().park_result());
  EXPECT_TRUE(session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
}

// Between the threads starting and the run beginning (attach_loop), the robot is still being brought up: a
// fault there is bring-up's (exit 7), whatever the calibration was doing at the time.
TEST(RobotCalibration, AFaultAfterTheThreadsStartButBeforeTheRunIsABringUpFailure) {
  const fs::path dir = temp_dir("fault-before-run");
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().set_record_transfers(true);
  session.bring_up();
  session.body().start();
  session.fake()->bus().inject(0x68, {I2cFaultKind::kNack, I2cFault::kUntilCleared});
  ASSERT_TRUE(session.body().wait_parked(std::chrono::seconds(30)));
  const std::optional<RobotStop> stop = session.body().stop();
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->cause, RobotStopCause::kBringUpFailed);
  EXPECT_EQ(stop->device, "MPU-6050 at 0x68");
  EXPECT_EQ(robot_stop_exit_code(*stop), 7);
  EXPECT_TRUE(session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
}

// An accelerometer offset by `offset` m/s² must be refused by the calibration, parked, with `fault` and a
// message that begins with `message`.
// Returns the refusal's message.
std::string expect_accelerometer_refused(const std::string& name, double offset, FaultCode fault,
                                         const std::string& message) {
  const fs::path dir = temp_dir(name);
  std::ostringstream log;
  RobotSession session(parse_robot_config(kFastConfig, (dir / "robot.yaml").string()), true, log);
  session.fake()->bus().set_record_transfers(true);
  session.bring_up();
  session.fake()->set_accel_offset({0.0, 0.0, offset});
  std::string refusal;
  try {
    session.calibrate(devices::CalibrationParameters{});
    ADD_FAILURE() << "calibrated";
  } catch (const RobotStopped& e) {
    EXPECT_EQ(e.stop().cause, RobotStopCause::kBringUpFailed);
    EXPECT_EQ(e.stop().fault, fault);
    EXPECT_EQ(e.stop().message.substr(0, message.size()), message);
    EXPECT_EQ(robot_stop_exit_code(e.stop()), 7);
    refusal = e.stop().message;
  }
  EXPECT_TRUE(session.body().park_result() && session.body().park_result()->ok());
  expect_safe_stance_then_all_off(*session.fake());
  return refusal;
}

TEST(RobotCalibration, ASaturatedAccelerometerIsRefusedWithTheLegsParked) {
  expect_accelerometer_refused("calibration-saturated", 40.0, FaultCode::kSensorSaturated,
                               "MPU-6050 at 0x68: reading at the end of its range (gyro ±500 deg/s, accel ±4 g)");
}

TEST(RobotCalibration, AnAccelerometerThatDoesNotRead1gAtRestIsRefusedNamingItsReading) {
  const std::string prefix = "calibration: the accelerometer reads ";
  const std::string refusal = expect_accelerometer_refused("calibration-2g", 9.80665, FaultCode::kSensorSaturated, prefix);
  // The reading is the mean over the rest window of a fake that still settles on wall-clock threads, so it is
  // 2 g give or take its sag, not to the last digit.
  ASSERT_GT(refusal.size(), prefix.size());
  EXPECT_NEAR(std::stod(refusal.substr(prefix.size())), 2.0 * 9.80665, 0.3) << refusal;
  EXPECT_NE(refusal.find(" m/s² at rest, not 1 g ± 30.0"), std::string::npos) << refusal;
}

// learn calibrates before the first tick and records it; the reward's threshold is the calibrated one; a
// resume applies the recorded calibration without moving again.
TEST(RobotProgram, LearnCalibratesFirstAndAResumeAppliesTheRecordedCalibration) {
  const fs::path dir = temp_dir("program-calibration");
  const fs::path config = write_config(dir, kFastConfig);
  const fs::path run = dir / "run";
  const Program stopped = run_program({"learn", "--body", "robot", "--fake-bus", "--config", config.string(),
                                       "--fake-fault", "pca9685:nack@6", "--ticks", "12", "--quiet", "--out",
                                       run.string()},
                                      dir);
  ASSERT_EQ(stopped.exit_code, 4) << stopped.err;
  EXPECT_NE(stopped.out.find("robot: calibrated: balance threshold "), std::string::npos) << stopped.out;
  const auto calibration = nlohmann::json::parse(slurp(run / "calibration.json"));
  const auto run_config = nlohmann::json::parse(slurp(run / "config.json"));
  EXPECT_EQ(run_config.at("reward").at("gyro_threshold"), calibration.at("gyro_threshold"));
  EXPECT_GT(calibration.at("lift_excursion_deg").get<double>(), calibration.at("threshold_deg").get<double>());
  const Program resumed =
      run_program({"learn", "--resume", run.string(), "--fake-bus", "--config", config.string(), "--quiet"}, dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(resumed.out.find("self-calibration"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("robot: the calibration the run began with, from " + (run / "calibration.json").string()),
            std::string::npos)
      << resumed.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(run / "calibration.json")), calibration);
}

TEST(RobotProgram, LearnWithNoCalibrateSkipsTheCalibration) {
  const fs::path dir = temp_dir("program-no-calibration");
  const fs::path config = write_config(dir, kFastConfig);
  const Program p = run_program({"learn", "--body", "robot", "--fake-bus", "--config", config.string(), "--no-calibrate",
                                 "--ticks", "3", "--quiet", "--out", (dir / "run").string()},
                                dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(p.out.find("self-calibration"), std::string::npos) << p.out;
  EXPECT_FALSE(fs::exists(dir / "run" / "calibration.json"));
}

// A signal while the legs move for the calibration stops it at once, in order: parked, nothing learned.
TEST(RobotProgram, SigtermDuringTheCalibrationStopsItInOrderWithExitCode143) {
  const fs::path dir = temp_dir("program-calibration-sigterm");
  const fs::path config = write_config(dir, kFastConfig);
  const Program p = run_program(
      {"learn", "--body", "robot", "--fake-bus", "--config", config.string(), "--ticks", "100", "--quiet", "--out",
       (dir / "run").string()},
      dir, [](pid_t pid, const fs::path& out_file) {
        for (int i = 0; i < 600 && slurp(out_file).find("robot: self-calibration") == std::string::npos; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        ::kill(pid, SIGTERM);
      });
  EXPECT_EQ(p.exit_code, 143) << p.out << p.err;
  EXPECT_NE(p.err.find("robot stopped: signal on SIGTERM: received SIGTERM (15)"), std::string::npos) << p.err;
  EXPECT_EQ(p.out.find("robot: calibrated"), std::string::npos) << p.out;
  EXPECT_FALSE(fs::exists(dir / "run" / "calibration.json"));
  EXPECT_FALSE(fs::exists(dir / "run" / "checkpoint.bin"));
}

// SIGINT or SIGTERM already pending when the program starts (so the stop point is exact) arrives during
// bring-up: the gyro calibration reads no sample, the legs park, one line says so, and the exit code is 128 + N.
TEST(RobotProgram, ASignalDuringBringUpStopsItBeforeTheGyroCalibrationWithOneLineAndExitCode128PlusN) {
  for (const int signal : {SIGINT, SIGTERM}) {
    const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
    const fs::path dir = temp_dir("program-bring-up-" + name);
    const fs::path config = write_config(dir, kFastConfig);
    const std::string command = std::string(GANGLION_HEXAPOD_BINARY) + " learn --body robot --fake-bus --config " +
                                config.string() + " --ticks 100 --quiet --out " + (dir / "run").string() + " > " +
                                (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
    EXPECT_EQ(ganglion::test_support::run_with_pending_signal(command, signal), 128 + signal)
        << slurp(dir / "stderr.txt");
    EXPECT_EQ(slurp(dir / "stderr.txt"), "ganglion-hexapod learn: robot stopped: signal on " + name + ": received " +
                                             name + " (" + std::to_string(signal) +
                                             ") during bring-up, with the gyro calibration at 0 of 5 samples; legs in "
                                             "the safe stance, then PWM all-off\n");
    const std::string out = slurp(dir / "stdout.txt");
    EXPECT_NE(out.find("robot: bringing up"), std::string::npos) << out;
    EXPECT_EQ(out.find("robot: self-calibration"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "run" / "calibration.json"));
    EXPECT_FALSE(fs::exists(dir / "run" / "checkpoint.bin"));
  }
}

TEST(RobotProgram, CalibrateOnTheFakeBusWritesTheCalibrationAndParks) {
  const fs::path dir = temp_dir("program-calibrate");
  const fs::path config = write_config(dir, kFastConfig);
  const Program p = run_program(
      {"calibrate", "--body", "robot", "--fake-bus", "--config", config.string(), "--out", (dir / "cal").string()}, dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("ganglion-hexapod calibrate: body robot: threshold "), std::string::npos) << p.out;
  const auto calibration = nlohmann::json::parse(slurp(dir / "cal" / "calibration.json"));
  EXPECT_EQ(calibration.at("body"), "robot");
  EXPECT_FALSE(calibration.contains("seed"));
  EXPECT_TRUE(fs::exists(dir / "cal" / "robot_files.json"));
}

TEST(RobotProgram, ProbeOfAMissingBusSaysToEnableI2c) {
  const fs::path dir = temp_dir("probe-missing");
  const Program p = run_program({"probe", "--bus", "/dev/i2c-9"}, dir);
  EXPECT_EQ(p.exit_code, 1);
  EXPECT_NE(p.err.find("/dev/i2c-9: cannot open the I2C bus: /dev/i2c-9 does not exist, so I2C is not enabled"),
            std::string::npos)
      << p.err;
  EXPECT_NE(p.err.find("raspi-config nonint do_i2c 0"), std::string::npos);
  EXPECT_NE(p.err.find("dtparam=i2c_arm=on"), std::string::npos);
}

TEST(RobotProgram, ProbeOnTheFakeBusFindsBothChips) {
  const fs::path dir = temp_dir("probe-fake");
  const Program p = run_program({"probe", "--fake-bus"}, dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("SIMULATION"), std::string::npos);
  EXPECT_NE(p.out.find("PCA9685 (servo PWM) at 0x40: found, MODE1 0x11 (asleep), PRESCALE 0x1E (197 Hz)"),
            std::string::npos)
      << p.out;
  EXPECT_NE(p.out.find("PCA9685 (servo PWM) at 0x5F: no answer (NACK)"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("MPU-6050 (gyro)     at 0x68: found, WHO_AM_I 0x68"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("probe: all found: PCA9685 at 0x40, MPU-6050 at 0x68"), std::string::npos) << p.out;
}

TEST(RobotProbe, SaysExactlyWhatIsMissing) {
  devices::InProcessI2cBus bus;
  devices::Pca9685Model pwm;
  bus.attach(0x5F, pwm);
  std::ostringstream out;
  EXPECT_EQ(probe_bus(bus, out), 10);
  EXPECT_NE(out.str().find("PCA9685 (servo PWM) at 0x5F: found"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("probe: missing: the MPU-6050 (no answer at 0x68 or 0x69"), std::string::npos) << out.str();
}

TEST(RobotServo, WritesExactlyTheBringUpAndOneClampedChannel) {
  devices::InProcessI2cBus bus;
  devices::Pca9685Model pwm;
  bus.attach(0x40, pwm);
  RobotConfig config;
  config.calibration.servos[7].min_counts = 150;
  config.calibration.servos[7].max_counts = 450;
  std::ostringstream out;
  ASSERT_EQ(move_servo(bus, config, 7, 500, out), 0);
  const std::vector<devices::I2cTransfer> expected = {
      {0x40, {0x00}, {0x11}, devices::I2cStatus::kOk},               // probe: MODE1
      {0x40, {0x01, 0x04}, {}, devices::I2cStatus::kOk},             // MODE2 = OUTDRV
      {0x40, {0x00, 0x21}, {}, devices::I2cStatus::kOk},             // MODE1 = AI | ALLCALL
      {0x40, {0x00, 0x31}, {}, devices::I2cStatus::kOk},             // sleep
      {0x40, {0xFE, 121}, {}, devices::I2cStatus::kOk},              // prescale 121: 50 Hz
      {0x40, {0x00, 0x21}, {}, devices::I2cStatus::kOk},             // wake
      {0x40, {0x00, 0xA1}, {}, devices::I2cStatus::kOk},             // restart
      {0x40, {0x22, 0x00, 0x00, 0xC2, 0x01}, {}, devices::I2cStatus::kOk},  // LED7: on 0, off 450 (0x1C2)
  };
  EXPECT_EQ(bus.transfers(), expected);
  EXPECT_EQ(pwm.channel(7).high_counts(), 450);
  EXPECT_NE(out.str().find("servo: channel 7 (right_I_lift) at 450 counts (clamped from 500 to its calibrated limits "
                           "150..450)"),
            std::string::npos)
      << out.str();
}

TEST(RobotProgram, ServoOnTheFakeBusRejectsANonServoChannel) {
  const fs::path dir = temp_dir("servo-bad");
  const Program p = run_program({"servo", "--fake-bus", "--channel", "14", "--counts", "300"}, dir);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_EQ(p.err, "ganglion-hexapod: --channel: expected an integer in [0, 13], got '14' (see ganglion-hexapod "
                   "servo --help)\n");
  EXPECT_EQ(run_program({"servo", "--fake-bus", "--channel", "0"}, dir).err,
            "ganglion-hexapod: servo needs --counts N (PCA9685 counts, centre 300) or --off (see ganglion-hexapod "
            "servo --help)\n");
  EXPECT_EQ(run_program({"servo", "--fake-bus", "--channel", "0", "--counts", "4096"}, dir).err,
            "ganglion-hexapod: --counts: expected an integer in [0, 4095], got '4096' (see ganglion-hexapod servo "
            "--help)\n");
  const Program ok = run_program({"servo", "--fake-bus", "--channel", "0", "--counts", "320"}, dir);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("servo: channel 0 (left_I_swing) at 320 counts; centre 300"), std::string::npos) << ok.out;
}


TEST(RobotProgram, ResumeUsesTheRecordedConfigAndRefusesAChangedOneUnlessAdopted) {
  const fs::path dir = temp_dir("program-resume-config");
  const fs::path config = write_config(dir, kFastConfig);
  const fs::path run = dir / "run";
  ASSERT_EQ(run_program({"learn", "--body", "robot", "--fake-bus", "--config", config.string(), "--fake-fault",
                         "pca9685:nack@4", "--ticks", "10", "--quiet", "--out", run.string()},
                        dir)
                .exit_code,
            4);
  const auto recorded = nlohmann::json::parse(slurp(run / "robot_files.json"));
  EXPECT_EQ(recorded.at("config").at("path"), config.string());
  EXPECT_EQ(recorded.at("config").at("text"), kFastConfig);
  EXPECT_TRUE(recorded.at("calibration").at("path").is_null());
  std::string edited = kFastConfig;
  edited.replace(edited.find("settle_time_ms: 5"), 17, "settle_time_ms: 6");
  write_config(dir, edited);
  const Program refused = run_program({"learn", "--resume", run.string(), "--fake-bus", "--quiet"}, dir);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(refused.err, "ganglion-hexapod learn: --resume " + run.string() + ": " + config.string() +
                             " line 2 is now 'step: {update_period_ms: 2, settle_time_ms: 6, movement_timeout_ms: 3000}', "
                             "was 'step: {update_period_ms: 2, settle_time_ms: 5, movement_timeout_ms: 3000}' since the run "
                             "began (" + (run / "robot_files.json").string() +
                             "); give --adopt-config to go on with the files as they are now\n");
  const Program adopted =
      run_program({"learn", "--resume", run.string(), "--fake-bus", "--adopt-config", "--quiet"}, dir);
  EXPECT_EQ(adopted.exit_code, 0) << adopted.err;
  EXPECT_NE(adopted.out.find("robot: config " + config.string() + " (from the run folder's " +
                             (run / "robot_files.json").string() + ")\n"),
            std::string::npos)
      << adopted.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(run / "robot_files.json")).at("config").at("text"), edited);
}

// ---- which config is in force -------------------------------------------------------------------------

// Sets GANGLION_CONFIG for one test and removes it again.
class ConfigVariable {
 public:
  explicit ConfigVariable(const std::string& value) { setenv(kRobotConfigVariable, value.c_str(), 1); }
  ~ConfigVariable() { unsetenv(kRobotConfigVariable); }
  ConfigVariable(const ConfigVariable&) = delete;
  ConfigVariable& operator=(const ConfigVariable&) = delete;
};

TEST(RobotConfigSearch, FlagThenVariableThenSystemFileThenBuiltInDefaults) {
  const fs::path dir = temp_dir("config-search");
  const fs::path system_file = write_config(dir, kFastConfig);
  const fs::path missing = dir / "no-such-robot.yaml";
  unsetenv(kRobotConfigVariable);
  EXPECT_EQ(find_robot_config("", missing.string()).path, "");
  EXPECT_EQ(find_robot_config("", missing.string()).origin,
            "no --config, GANGLION_CONFIG or " + missing.string());
  EXPECT_EQ(find_robot_config("", system_file.string()).path, system_file.string());
  EXPECT_EQ(find_robot_config("", system_file.string()).origin, "the system config");
  {
    ConfigVariable variable("/from/variable.yaml");
    EXPECT_EQ(find_robot_config("", system_file.string()).path, "/from/variable.yaml");
    EXPECT_EQ(find_robot_config("", system_file.string()).origin, "GANGLION_CONFIG");
    EXPECT_EQ(find_robot_config("/from/flag.yaml", system_file.string()).path, "/from/flag.yaml");
    EXPECT_EQ(find_robot_config("/from/flag.yaml", system_file.string()).origin, "--config");
  }
  {
    ConfigVariable empty("");
    EXPECT_EQ(find_robot_config("", system_file.string()).origin, "the system config");
  }
}

TEST(RobotProgram, ServoIsClampedToTheLimitsOfTheConfigInForceAndSaysWhichFile) {
  const fs::path dir = temp_dir("servo-limits");
  std::ofstream(dir / "narrow_calibration.yaml") << "servos:\n  left_I_swing: {trim: 0, direction: 1, min: 250, max: 350}\n";
  const fs::path config = write_config(dir, std::string(kFastConfig) + "calibration: narrow_calibration.yaml\n");
  ConfigVariable variable(config.string());  // no --config: the variable names the file in force
  const Program p = run_program({"servo", "--fake-bus", "--channel", "0", "--counts", "450"}, dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("robot: config " + config.string() + " (from GANGLION_CONFIG), calibration " +
                       (dir / "narrow_calibration.yaml").string() + "\n"),
            std::string::npos)
      << p.out;
  EXPECT_NE(p.out.find(" at 350 counts (clamped from 450 to its calibrated limits 250..350)"), std::string::npos)
      << p.out;
}

TEST(RobotProgram, ProbeWithoutAnyConfigFileSaysItUsesTheBuiltInDefaults) {
  const fs::path dir = temp_dir("probe-defaults");
  unsetenv(kRobotConfigVariable);
  const Program p = run_program({"probe", "--fake-bus"}, dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  if (!fs::exists(kSystemRobotConfig)) {
    EXPECT_NE(p.out.find("robot: config built-in defaults (no --config, GANGLION_CONFIG or /etc/ganglion/robot.yaml)\n"),
              std::string::npos)
        << p.out;
  }
}

}  // namespace
}  // namespace ganglion::apps::hexapod
#endif  // GANGLION_HAVE_ROBOT
