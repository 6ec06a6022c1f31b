// ganglion/apps/hexapod/robot_config.h — the robot's YAML config: which bus, addresses, lines, camera and
// calibration the `robot` body uses, and its step timing (apps/hexapod/config/robot.yaml is the default).
//
// Contract
//   load_robot_config(path) / parse_robot_config(text, source) read the file documented in
//   apps/hexapod/config/robot.yaml and docs/hardware.md ("Robot config"), a regular file of at most
//   kRobotConfigFileBound bytes (runtime/bounded_file.h). Every key is optional and defaults as RobotConfig
//   below. Any problem throws ConfigError whose message starts with
//   "<source>:<line>:<col>: field '<dotted.field>': " (line and column from 1; runtime/config_tree.h reads
//   the file): unknown keys (the message lists the known ones), repeated keys, values of the wrong type
//   (integers may be written 0x40), and
//   every range rule (addresses 0x03..0x77, timings > 0, the camera source as devices/camera's
//   CameraSource::parse takes it).
//   calibration  a path relative to the config file's folder (or absolute); the servo calibration file
//                (devices/servo_calibration.h) is loaded and validated with the config, so its errors
//                name that file; one that cannot be read is an error at the `calibration` key. Null: the
//                built-in calibration.
//   find_robot_config(flag, system_file)  which robot config a robot command uses, first found wins:
//                `--config FILE` (when given), $GANGLION_CONFIG (when set and not empty), `system_file`
//                (/etc/ganglion/robot.yaml, when it exists), then the built-in defaults. load_chosen_config
//                loads the choice and prints "robot: config FILE (from ORIGIN)" or "robot: config built-in
//                defaults (...)", so every robot command says which file it used.
//   robot_body_parameters(config)  the RobotBodyParameters (devices/robot_body.h) the config selects:
//                PCA9685 addresses and frame rate, MPU-6050 address, DLPF and rate (data-ready interrupt
//                on when a data-ready line is named), IMU sampling period and calibration samples, the
//                step's counts and timing, and the calibration.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "devices/robot_body.h"
#include "devices/servo_calibration.h"
#include "runtime/bounded_file.h"

namespace ganglion::apps::hexapod {

struct RobotConfig {
  std::string source = "built-in robot config";  // the file it came from, for messages

  // i2c
  std::string bus = "/dev/i2c-1";                               // the i2c-dev node of the Pi's GPIO 2/3 bus
  // pca9685
  std::vector<std::uint8_t> pca9685_addresses = {0x40, 0x5F};   // probed in this order
  double pwm_frequency_hz = 50.0;                               // servo frame rate
  // mpu6050
  std::uint8_t mpu6050_address = 0x68;                          // 0x69 when AD0 is high
  std::uint8_t dlpf_config = 3;                                 // DLPF_CFG 0..6 (42 Hz gyro bandwidth at 3)
  std::uint8_t sample_rate_divider = 9;                         // 1 kHz / (1 + 9) = 100 Hz
  // gpio
  std::string gpio_chip = "gpiochip0";
  std::optional<unsigned> data_ready_line;   // BCM line wired to the MPU-6050 INT pin; none: timer pacing
  std::optional<unsigned> stop_button_line;  // BCM line of a button to ground; none: no button
  // camera
  std::string camera_source{devices::camera::kPiCameraPipeline};  // index, /dev/videoN, file, pipeline, fake:
  std::chrono::milliseconds camera_open_timeout{10000};
  // calibration
  std::optional<std::string> calibration_file;  // resolved path; none: built-in calibration
  devices::ServoArrayCalibration calibration = devices::default_raspclaws_calibration();
  // step
  int lift_counts = 90;
  int swing_counts = 35;
  std::chrono::milliseconds update_period{20};
  std::chrono::milliseconds settle_time{40};
  std::chrono::milliseconds movement_timeout{5000};  // a step that has not finished by then is a fault
  // imu
  std::chrono::milliseconds sample_period{10};
  int calibration_samples = 100;  // gyro-bias samples at bring-up, robot at rest
};

inline constexpr runtime::FileBound kRobotConfigFileBound{"robot config", std::uint64_t{256} << 10};
inline constexpr const char* kSystemRobotConfig = "/etc/ganglion/robot.yaml";
inline constexpr const char* kRobotConfigVariable = "GANGLION_CONFIG";

struct RobotConfigChoice {
  std::string path;    // empty: the built-in defaults
  std::string origin;  // "--config", "GANGLION_CONFIG", "the system config" or "no config file found"
};
RobotConfigChoice find_robot_config(const std::string& flag, const std::string& system_file = kSystemRobotConfig);
RobotConfig load_chosen_config(const RobotConfigChoice& choice, std::ostream& out);

RobotConfig load_robot_config(const std::string& path);
RobotConfig parse_robot_config(std::string_view text, const std::string& source);

devices::RobotBodyParameters robot_body_parameters(const RobotConfig& config);

}  // namespace ganglion::apps::hexapod
