// ganglion/apps/hexapod/robot_commands.h — the robot side of ganglion-hexapod: the `robot` body's session
// (hardware, bring-up, safe stop), and the `probe` and `servo` commands (docs/hexapod.md, docs/hardware.md).
//
// Contract
//   FakeRobotHardware   the developer option --fake-bus: an InProcessI2cBus with a Pca9685Model at 0x40 and an
//                       Mpu6050Model at 0x68, and a feeder thread that, every sample period, reads the legs'
//                       pulses from the PWM model and latches the IMU state of a small kinematic robot, with
//                       small deterministic noise (so the driver's stuck-sensor check stays on):
//                         support  a leg is down unless its lift servo is more than half of lift_counts up
//                                  (decoded with the servo calibration). The robot is balanced when its centre
//                                  lies inside the polygon of the down feet (RaspClaws' foot layout, 18 × 20
//                                  cm) by at least support_margin_m.
//                         tilt     balanced with a leg up: it sags rocking_deg toward the lifted legs; not
//                                  balanced: it tips tip_deg toward them; all six up (on its belly) or none:
//                                  level. The torso turns toward that tilt at most tilt_rate_deg_s, and the
//                                  IMU reads the rotation rate and gravity in the tilted frame.
//                         progress while balanced, the down legs' swing back moves it forward by
//                                  metres_per_swing_count per count (a tripod stride of ±35 counts is 2.8
//                                  cm); ground_rows() is that distance in camera rows (rows_per_metre).
//                       ground_camera() is a camera looking at the floor ahead: a seeded texture whose
//                       lower half slides down the image by ground_rows(), so the self-calibration sees a
//                       stride and the reward sees progress. Nothing here touches hardware; output says
//                       SIMULATION.
//   RobotSession(config, fake_bus, out)  opens the bus (LinuxI2cBus(config.bus), or FakeRobotHardware) and the
//                       camera (config.camera.source; with --fake-bus a fake camera unless the config names a
//                       "fake:" source), and builds the SupervisedRobotBody (safe_stop.h). Opening failures
//                       throw RobotStopped with cause kBringUpFailed (exit 7), naming the bus or camera.
//     bring_up()        RobotBody::bring_up (probe, prescale, safe stance, IMU bring-up, gyro bias, first
//                       frame); on failure parks and throws RobotStopped(kBringUpFailed). A SIGINT/SIGTERM
//                       recorded by the program's handler (runtime/stop_signals.h), already pending at start
//                       or sent during bring-up, ends it early, at the next sample of the gyro calibration at
//                       the latest; then it parks and throws the signal's stop (128 + N), whose message says
//                       how far the gyro calibration got and how the legs were parked.
//     calibrate(p)      the self-calibration (RobotBody::calibrate: rest, tripod steps, a 4-leg lift), with
//                       the body's threads started and SIGINT/SIGTERM watched. On success the body's balance
//                       threshold and stride are set and the result returned; on any failure (no or saturated
//                       IMU, a body that cannot tell a balanced step from a lost one, no ground shift, a
//                       fault, a signal) the legs are parked and RobotStopped is thrown: kBringUpFailed
//                       (exit 7) naming the reason, or the signal's stop (128 + N).
//     apply_calibration(c)  a recorded calibration, without moving (a resume).
//     start(loop_io)    attaches the loop, wires the data-ready line (sampling then follows INT instead of the
//                       timer) and the stop button when configured and this build has GPIO, watches
//                       SIGINT/SIGTERM, starts the body's threads, and prints "robot: running ...".
//     take_body()       hands the body to the HexapodLoop; body() stays valid while the loop lives. The
//                       session must outlive the loop (declare it first).
//     inject_at_tick(t, address, fault)  --fake-fault: injects `fault` on the fake bus when tick t is commanded.
//   parse_fake_fault(spec)  "pca9685|mpu6050:nack|timeout|short-read|stuck@TICK": PCA9685 faults hit one
//                       transaction (a glitch), MPU-6050 faults last; UsageError-style ConfigError otherwise.
//   probe_bus(bus, out) scans 0x40, 0x5F (PCA9685: MODE1 and PRESCALE read) and 0x68, 0x69 (MPU-6050:
//                       WHO_AM_I must read 0x68); prints what answered and exactly what is missing. Returns 0
//                       when a PCA9685 and an MPU-6050 were found, 10 otherwise.
//   move_servo(bus, config, channel, counts, out)  brings up the PCA9685 (probe, prescale; channels untouched)
//                       and writes one channel's pulse, clamped to its calibrated min..max (says so when it
//                       clamps). Returns 0, or 4 on a device fault. The servo holds the pulse after exit.
//   add_robot_tool_commands(app, c)  the `probe` and `servo` subcommands of ganglion-hexapod's command line
//                       (hexapod_cli.h), writing into `c`: --bus PATH, --config FILE, --fake-bus; servo also
//                       --channel C (0..13, required), --counts N (0..4095) or --off.
//   check_robot_tool_command(command, c)  after parsing: servo takes exactly one of --counts and --off
//                       (cli::UsageError otherwise).
//   run_robot_tool_command(command, c, out, err)  runs probe or servo. Exit codes: 0 ok, 1 the bus could not
//                       be opened (the message says how to enable I²C), 2 a config that cannot be read, 4 device
//                       fault, 10 probe found something missing.
//   robot_usage()       the robot's part of the program's --help: the robot body's flags and exit codes.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/common/cli.h"
#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/robot_config.h"
#include "apps/hexapod/safe_stop.h"
#include "devices/camera/frame_source.h"
#include "devices/in_process_i2c_bus.h"
#include "devices/mpu6050_model.h"
#include "devices/pca9685_model.h"
#include "devices/servo_calibration.h"

namespace ganglion::apps::hexapod {

class FakeRobotHardware {
 public:
  struct Parameters {
    std::uint8_t pca9685_address = 0x40;
    std::uint8_t mpu6050_address = 0x68;
    std::chrono::milliseconds sample_period{10};  // how often the IMU model latches a new sample
    double gyro_noise_rad_s = 0.002;              // uniform ± on each axis
    double accel_noise_m_s2 = 0.02;
    std::uint64_t seed = 1;
    bool record_transfers = false;  // the bus's transfer log (tests turn it on; it allocates)
    // The kinematic robot (see the contract).
    devices::ServoArrayCalibration calibration = devices::default_raspclaws_calibration();
    int lift_counts = 90;                   // the step's lift (StepParameters::lift_counts)
    double support_margin_m = 0.01;
    double rocking_deg = 2.5;
    double tip_deg = 20.0;
    double tilt_rate_deg_s = 200.0;      // within the MPU-6050's ±250 °/s gyro range
    double metres_per_swing_count = 0.0004;
    double rows_per_metre = 400.0;
  };

  explicit FakeRobotHardware(Parameters parameters);
  ~FakeRobotHardware();
  FakeRobotHardware(const FakeRobotHardware&) = delete;
  FakeRobotHardware& operator=(const FakeRobotHardware&) = delete;

  devices::InProcessI2cBus& bus() { return bus_; }
  devices::Pca9685Model& pwm() { return pwm_; }
  devices::Mpu6050Model& imu() { return imu_; }
  // Stops the feeder: the IMU model keeps its last sample (tests use it to see the stuck-sensor check).
  void stop_feeding();
  // Added to the accelerometer's reading from now on (m/s², sensor axes): an IMU that is saturated, or not
  // fixed to the robot.
  void set_accel_offset(const std::array<double, 3>& offset);
  // The kinematic robot, from any thread: its tilt from level (degrees) and its progress in camera rows.
  double tilt_deg() const { return tilt_deg_.load(); }
  double ground_rows() const { return ground_rows_.load(); }
  // A camera on this robot, looking at the floor (see the contract); it must not outlive the hardware.
  std::unique_ptr<devices::camera::FrameSource> ground_camera(int width = 160, int height = 120) const;

 private:
  void feed();

  Parameters parameters_;
  devices::InProcessI2cBus bus_;
  devices::Pca9685Model pwm_;
  devices::Mpu6050Model imu_;
  std::atomic<bool> feeding_{true};
  std::array<double, 3> accel_offset_{};  // under bus_.hold()
  std::atomic<double> tilt_deg_{0.0};
  std::atomic<double> ground_rows_{0.0};
  std::thread feeder_;
};

struct FakeFault {
  std::uint8_t address = 0x40;
  devices::I2cFault fault{};
  Tick tick = 0;
};
FakeFault parse_fake_fault(const std::string& spec);

class RobotSession {
 public:
  RobotSession(RobotConfig config, bool fake_bus, std::ostream& out);
  ~RobotSession();
  RobotSession(const RobotSession&) = delete;
  RobotSession& operator=(const RobotSession&) = delete;

  void bring_up();
  devices::BodyCalibration calibrate(const devices::CalibrationParameters& parameters);
  void apply_calibration(const devices::BodyCalibration& calibration);
  void start(boost::asio::io_context& loop_io);
  std::unique_ptr<devices::Body> take_body();
  SupervisedRobotBody& body() { return *body_; }
  const RobotConfig& config() const { return config_; }
  FakeRobotHardware* fake() { return fake_.get(); }
  devices::I2cBus& bus() { return *bus_; }
  void inject_at_tick(const FakeFault& fault);

 private:
  RobotConfig config_;
  std::ostream& out_;
  std::unique_ptr<FakeRobotHardware> fake_;
  std::unique_ptr<devices::I2cBus> linux_bus_;
  devices::I2cBus* bus_ = nullptr;
  std::unique_ptr<devices::camera::FrameSource> frames_;
  std::unique_ptr<SupervisedRobotBody> owned_body_;
  SupervisedRobotBody* body_ = nullptr;
  std::vector<FakeFault> faults_;
};

int probe_bus(devices::I2cBus& bus, std::ostream& out);
int move_servo(devices::I2cBus& bus, const RobotConfig& config, int channel, int counts, std::ostream& out);
// All outputs off (servo --off).
int servos_off(devices::I2cBus& bus, const RobotConfig& config, std::ostream& out);

// learn/walk --body robot: opens the session with `config` (find_robot_config and load_chosen_config choose
// it: --config, $GANGLION_CONFIG, /etc/ganglion/robot.yaml, built-in defaults, and say which), arms
// --fake-fault, and brings the robot up (throws RobotStopped(kBringUpFailed) when it cannot).
std::unique_ptr<RobotSession> open_robot_session(RobotConfig config, bool fake_bus, const std::string& fake_fault,
                                                 std::ostream& out);

// The robot files a run used, as the run folder records them (robot_files.json): the config's and the
// calibration's path (null: built-in) and text. robot_files_difference(recorded, now) names the first
// difference, "" when none: "the robot config was A, is now B" or "FILE line N is now 'X', was 'Y'".
nlohmann::json robot_files_json(const RobotConfigChoice& choice, const RobotConfig& config);
std::string robot_files_difference(const nlohmann::json& recorded, const nlohmann::json& now);

void add_robot_tool_commands(CLI::App& app, RobotToolCommand& command);
void check_robot_tool_command(const CLI::App& command, const RobotToolCommand& c);
int run_robot_tool_command(const std::string& command, const RobotToolCommand& c, std::ostream& out,
                           std::ostream& err);
std::string robot_usage();

}  // namespace ganglion::apps::hexapod
