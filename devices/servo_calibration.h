// ganglion/devices/servo_calibration.h — per-servo calibration of the RaspClaws, and the file it lives in.
//
// Contract
//   A servo's command is a logical offset from its centre: for a swing servo + is forward, for a lift
//   servo + is up. Its pulse is  clamp(centre + direction · offset, min, max)  in PCA9685 counts
//   (4096 per 20 ms frame at 50 Hz: 300 ≈ 1.46 ms, about 2.33 counts per degree), with
//     centre = 300 + trim, direction +1 or −1, 100 ≤ min < max ≤ 520, min ≤ centre ≤ max.
//   slew_counts_per_update bounds how far one servo's pulse moves in one update (0: no limit).
//   default_raspclaws_calibration(): trim 0, limits 100..520, slew 6; direction +1 on the left side and
//   the camera, −1 on the right (the right servos are mounted mirrored). Check it on your robot
//   (docs/hardware.md, "Calibration").
//   load_servo_calibration(path) reads the YAML file documented in docs/hardware.md, a regular file of at
//   most kServoCalibrationFileBound bytes (runtime/bounded_file.h); every field is optional and defaults
//   as above. Any problem throws ConfigError whose message starts with "<path>:<line>:<col>" and names
//   the field ("servos.right_I_swing.direction"): unknown keys or servo names, repeated keys, values that
//   are not integers, and every range rule above (runtime/config_tree.h reads the file). A file that
//   cannot be read throws "<path>: cannot read servo calibration: <reason>".
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "devices/raspclaws.h"
#include "runtime/bounded_file.h"

namespace ganglion::devices {

inline constexpr runtime::FileBound kServoCalibrationFileBound{"servo calibration", std::uint64_t{256} << 10};

inline constexpr int kServoNominalCentre = 300;
inline constexpr int kServoMinCounts = 100;
inline constexpr int kServoMaxCounts = 520;

struct ServoCalibration {
  int trim = 0;                        // counts added to the nominal centre
  int direction = 1;                   // +1 or −1: the sign of a positive command in counts
  int min_counts = kServoMinCounts;    // hard limits of the pulse, counts
  int max_counts = kServoMaxCounts;

  int centre() const { return kServoNominalCentre + trim; }
  bool operator==(const ServoCalibration&) const = default;
};

struct ServoArrayCalibration {
  std::array<ServoCalibration, raspclaws::kServoCount> servos{};  // by channel
  int slew_counts_per_update = 6;  // 6 counts (2.6°) per 20 ms: a swing slow enough to carry the body level (docs/mujoco.md)
  std::string source = "built-in calibration";  // the file it came from, for messages

  // Throws ConfigError(source, field, ...) for the first rule broken.
  void validate() const;
};

ServoArrayCalibration default_raspclaws_calibration();
ServoArrayCalibration load_servo_calibration(const std::string& path);
// The same from text; `source` names it in messages ("<source>:<line>:<col>").
ServoArrayCalibration parse_servo_calibration(std::string_view text, const std::string& source);

}  // namespace ganglion::devices
