#include "devices/servo_calibration.h"

#include <limits>
#include <map>
#include <optional>

#include "runtime/config_tree.h"
#include "runtime/types.h"

namespace ganglion::devices {
namespace {

struct Problem {
  std::string field;  // relative to the servo: "trim", "direction", "min", "max"
  std::string what;
};

std::optional<Problem> check_servo(const ServoCalibration& servo) {
  if (servo.direction != 1 && servo.direction != -1) {
    return Problem{"direction", "must be 1 or -1, not " + std::to_string(servo.direction)};
  }
  if (servo.min_counts < kServoMinCounts || servo.min_counts > kServoMaxCounts) {
    return Problem{"min", "must be within 100..520 counts, not " + std::to_string(servo.min_counts)};
  }
  if (servo.max_counts < kServoMinCounts || servo.max_counts > kServoMaxCounts) {
    return Problem{"max", "must be within 100..520 counts, not " + std::to_string(servo.max_counts)};
  }
  if (servo.min_counts >= servo.max_counts) {
    return Problem{"max", "must be greater than min (" + std::to_string(servo.min_counts) + "), not " +
                              std::to_string(servo.max_counts)};
  }
  if (servo.centre() < servo.min_counts || servo.centre() > servo.max_counts) {
    return Problem{"trim", "puts the centre at " + std::to_string(servo.centre()) + ", outside min..max (" +
                               std::to_string(servo.min_counts) + ".." + std::to_string(servo.max_counts) + ")"};
  }
  return std::nullopt;
}

std::optional<std::string> check_slew(int slew) {
  if (slew < 0 || slew > kServoMaxCounts - kServoMinCounts) {
    return "must be within 0..420 counts (0: no limit), not " + std::to_string(slew);
  }
  return std::nullopt;
}

std::string servo_field(int channel, const std::string& field) {
  return "servos." + std::string(raspclaws::kServoNames[channel]) + "." + field;
}

using runtime::ConfigMap;
using runtime::ConfigNode;

int integer(ConfigMap& map, std::string_view key, int fallback) {
  return static_cast<int>(map.integer(key, fallback, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

void read_servo(const ConfigNode& node, int channel, ServoCalibration& servo) {
  if (node.kind == ConfigNode::Kind::kNull) return;
  ConfigMap map(node, "servos." + std::string(raspclaws::kServoNames[channel]), "a servo's trim, direction, min and max");
  std::map<std::string, const ConfigNode*, std::less<>> given;
  for (const char* key : {"trim", "direction", "min", "max"}) {
    if (const ConfigNode* value = map.get(key)) given[key] = value;
  }
  map.reject_unknown();
  servo.trim = integer(map, "trim", servo.trim);
  servo.direction = integer(map, "direction", servo.direction);
  servo.min_counts = integer(map, "min", servo.min_counts);
  servo.max_counts = integer(map, "max", servo.max_counts);
  if (auto problem = check_servo(servo)) {
    auto it = given.find(problem->field);
    if (it == given.end() && problem->field == "max") it = given.find("min");
    const ConfigNode& at = it != given.end() ? *it->second : node;
    runtime::config_fail(at.location, servo_field(channel, problem->field), problem->what);
  }
}

void read_servos(const ConfigNode& servos, ServoArrayCalibration& calibration) {
  if (servos.kind == ConfigNode::Kind::kNull) return;
  if (servos.kind != ConfigNode::Kind::kMap) {
    runtime::config_fail(servos.location, "servos", "expected a map from servo name to its calibration, found " +
                                                        std::string(ConfigNode::kind_name(servos.kind)));
  }
  for (std::size_t i = 0; i < servos.entries.size(); ++i) {
    const auto& [name, servo] = servos.entries[i];
    const std::optional<int> channel = raspclaws::channel_of(name);
    if (!channel) {
      runtime::config_fail(servos.key_locations[i], "servos." + name,
                           "unknown servo (known: left_I_swing, left_I_lift, ... right_III_lift, camera_pan, camera_tilt)");
    }
    read_servo(servo, *channel, calibration.servos[*channel]);
  }
}

ServoArrayCalibration read_calibration(const ConfigNode& root, const std::string& source) {
  ServoArrayCalibration calibration = default_raspclaws_calibration();
  calibration.source = source;
  if (root.kind == ConfigNode::Kind::kNull) return calibration;
  ConfigMap top(root, "", "a calibration with servos and slew_counts_per_update");
  const ConfigNode* slew = top.get("slew_counts_per_update");
  const ConfigNode* servos = top.get("servos");
  top.reject_unknown();
  calibration.slew_counts_per_update = integer(top, "slew_counts_per_update", calibration.slew_counts_per_update);
  if (auto problem = check_slew(calibration.slew_counts_per_update)) {
    runtime::config_fail(slew->location, "slew_counts_per_update", *problem);
  }
  if (servos != nullptr) read_servos(*servos, calibration);
  return calibration;
}

}  // namespace

void ServoArrayCalibration::validate() const {
  for (int channel = 0; channel < raspclaws::kServoCount; ++channel) {
    if (auto problem = check_servo(servos[channel])) {
      throw ConfigError(source, servo_field(channel, problem->field), problem->what);
    }
  }
  if (auto problem = check_slew(slew_counts_per_update)) {
    throw ConfigError(source, "slew_counts_per_update", *problem);
  }
}

ServoArrayCalibration default_raspclaws_calibration() {
  ServoArrayCalibration calibration;
  for (const raspclaws::Leg& leg : raspclaws::kLegs) {
    const int direction = leg.side == raspclaws::Side::kLeft ? 1 : -1;
    calibration.servos[leg.swing_channel].direction = direction;
    calibration.servos[leg.lift_channel].direction = direction;
  }
  return calibration;
}

ServoArrayCalibration parse_servo_calibration(std::string_view text, const std::string& source) {
  ServoArrayCalibration calibration = read_calibration(runtime::parse_yaml(text, source), source);
  calibration.validate();
  return calibration;
}

ServoArrayCalibration load_servo_calibration(const std::string& path) {
  return parse_servo_calibration(runtime::read_bounded_file(path, kServoCalibrationFileBound), path);
}

}  // namespace ganglion::devices
