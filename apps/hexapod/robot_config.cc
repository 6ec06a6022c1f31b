#include "apps/hexapod/robot_config.h"

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "devices/camera/frame_source.h"
#include "runtime/config_tree.h"
#include "runtime/types.h"

namespace ganglion::apps::hexapod {
namespace {

namespace fs = std::filesystem;

using runtime::ConfigMap;
using runtime::ConfigNode;

[[noreturn]] void fail(const ConfigNode& node, const std::string& field, const std::string& what) {
  runtime::config_fail(node.location, field, what);
}

std::int64_t integer(const ConfigNode& node, const std::string& field, std::int64_t min, std::int64_t max) {
  if (node.kind != ConfigNode::Kind::kScalar) fail(node, field, "must be an integer");
  const std::string& text = node.scalar;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  std::int64_t value = 0;
  const char* first = text.data() + (hex ? 2 : 0);
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(first, last, value, hex ? 16 : 10);
  if (first == last || error != std::errc() || end != last) {
    fail(node, field, "must be an integer (decimal, or hex as 0x40), not '" + text + "'");
  }
  if (value < min || value > max) {
    fail(node, field, "must be within " + std::to_string(min) + ".." + std::to_string(max) + ", not " + text);
  }
  return value;
}

std::string text(const ConfigNode& node, const std::string& field) {
  if (node.kind != ConfigNode::Kind::kScalar || node.scalar.empty()) fail(node, field, "must be a non-empty string");
  return node.scalar;
}

std::chrono::milliseconds milliseconds(const ConfigNode& node, const std::string& field) {
  return std::chrono::milliseconds(integer(node, field, 1, 3600 * 1000));
}

std::uint8_t address(const ConfigNode& node, const std::string& field) {
  return static_cast<std::uint8_t>(integer(node, field, 0x03, 0x77));
}

std::optional<unsigned> optional_line(const ConfigNode& node, const std::string& field) {
  if (node.kind == ConfigNode::Kind::kNull) return std::nullopt;
  return static_cast<unsigned>(integer(node, field, 0, 511));
}

// Calls read(value, field) when `key` is in the map.
template <class Read>
void read_key(ConfigMap& map, std::string_view key, Read read) {
  if (const ConfigNode* value = map.get(key)) read(*value, map.field(key));
}

// The map at `key` of `parent`, each of its keys read by read(section); absent or null keeps the defaults.
template <class Read>
void read_section(ConfigMap& parent, std::string_view key, Read read) {
  const ConfigNode* node = parent.get(key);
  if (node == nullptr || node->kind == ConfigNode::Kind::kNull) return;
  ConfigMap section(*node, parent.field(key), "the " + std::string(key) + " section");
  read(section);
  section.reject_unknown();
}

RobotConfig read_config(const ConfigNode& root, const std::string& source) {
  RobotConfig c;
  c.source = source;
  if (root.kind == ConfigNode::Kind::kNull) return c;
  ConfigMap top(root, "", "a robot config");
  read_section(top, "i2c", [&](ConfigMap& m) { read_key(m, "bus", [&](const ConfigNode& v, const std::string& f) { c.bus = text(v, f); }); });
  read_section(top, "pca9685", [&](ConfigMap& m) {
    read_key(m, "addresses", [&](const ConfigNode& v, const std::string& f) {
      if (v.kind != ConfigNode::Kind::kSequence || v.items.empty()) {
        fail(v, f, "must be a non-empty list of addresses, e.g. [0x40, 0x5F]");
      }
      c.pca9685_addresses.clear();
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        c.pca9685_addresses.push_back(address(v.items[i], f + "[" + std::to_string(i) + "]"));
      }
    });
    read_key(m, "frequency_hz", [&](const ConfigNode& v, const std::string& f) {
      c.pwm_frequency_hz = runtime::scalar_number(v, f);
      if (c.pwm_frequency_hz < 24 || c.pwm_frequency_hz > 1526) fail(v, f, "must be within 24..1526 Hz (what the prescale reaches)");
    });
  });
  read_section(top, "mpu6050", [&](ConfigMap& m) {
    read_key(m, "address", [&](const ConfigNode& v, const std::string& f) { c.mpu6050_address = address(v, f); });
    read_key(m, "dlpf", [&](const ConfigNode& v, const std::string& f) { c.dlpf_config = static_cast<std::uint8_t>(integer(v, f, 0, 6)); });
    read_key(m, "sample_rate_divider", [&](const ConfigNode& v, const std::string& f) {
      c.sample_rate_divider = static_cast<std::uint8_t>(integer(v, f, 0, 255));
    });
  });
  read_section(top, "gpio", [&](ConfigMap& m) {
    read_key(m, "chip", [&](const ConfigNode& v, const std::string& f) { c.gpio_chip = text(v, f); });
    read_key(m, "data_ready_line", [&](const ConfigNode& v, const std::string& f) { c.data_ready_line = optional_line(v, f); });
    read_key(m, "stop_button_line", [&](const ConfigNode& v, const std::string& f) { c.stop_button_line = optional_line(v, f); });
  });
  read_section(top, "camera", [&](ConfigMap& m) {
    read_key(m, "source", [&](const ConfigNode& v, const std::string& f) {
      c.camera_source = text(v, f);
      try {
        devices::camera::CameraSource::parse(c.camera_source);
      } catch (const ConfigError& e) {
        fail(v, f, e.what());
      }
    });
    read_key(m, "open_timeout_ms", [&](const ConfigNode& v, const std::string& f) { c.camera_open_timeout = milliseconds(v, f); });
  });
  read_key(top, "calibration", [&](const ConfigNode& v, const std::string& f) {
    if (v.kind == ConfigNode::Kind::kNull) return;
    const fs::path path(text(v, f));
    c.calibration_file = (path.is_absolute() ? path : fs::path(source).parent_path() / path).lexically_normal().string();
    std::string calibration_text;
    try {
      calibration_text = runtime::read_bounded_file(*c.calibration_file, devices::kServoCalibrationFileBound);
    } catch (const ConfigError& e) {
      fail(v, f, e.what());
    }
    c.calibration = devices::parse_servo_calibration(calibration_text, *c.calibration_file);
  });
  read_section(top, "step", [&](ConfigMap& m) {
    read_key(m, "lift_counts", [&](const ConfigNode& v, const std::string& f) { c.lift_counts = static_cast<int>(integer(v, f, 0, 210)); });
    read_key(m, "swing_counts", [&](const ConfigNode& v, const std::string& f) { c.swing_counts = static_cast<int>(integer(v, f, 0, 210)); });
    read_key(m, "update_period_ms", [&](const ConfigNode& v, const std::string& f) { c.update_period = milliseconds(v, f); });
    read_key(m, "settle_time_ms", [&](const ConfigNode& v, const std::string& f) { c.settle_time = milliseconds(v, f); });
    read_key(m, "movement_timeout_ms", [&](const ConfigNode& v, const std::string& f) { c.movement_timeout = milliseconds(v, f); });
  });
  read_section(top, "imu", [&](ConfigMap& m) {
    read_key(m, "sample_period_ms", [&](const ConfigNode& v, const std::string& f) { c.sample_period = milliseconds(v, f); });
    read_key(m, "calibration_samples", [&](const ConfigNode& v, const std::string& f) {
      c.calibration_samples = static_cast<int>(integer(v, f, 0, 100000));
    });
  });
  top.reject_unknown();
  return c;
}

}  // namespace

RobotConfig parse_robot_config(std::string_view text, const std::string& source) {
  RobotConfig config = read_config(runtime::parse_yaml(text, source), source);
  robot_body_parameters(config).validate();
  return config;
}

RobotConfigChoice find_robot_config(const std::string& flag, const std::string& system_file) {
  if (!flag.empty()) return {flag, "--config"};
  if (const char* variable = std::getenv(kRobotConfigVariable); variable != nullptr && *variable != '\0') {
    return {variable, kRobotConfigVariable};
  }
  std::error_code error;
  if (std::filesystem::exists(system_file, error)) return {system_file, "the system config"};
  return {"", "no --config, " + std::string(kRobotConfigVariable) + " or " + system_file};
}

RobotConfig load_chosen_config(const RobotConfigChoice& choice, std::ostream& out) {
  if (choice.path.empty()) {
    out << "robot: config built-in defaults (" << choice.origin << ")\n";
    return RobotConfig{};
  }
  RobotConfig config = load_robot_config(choice.path);
  out << "robot: config " << choice.path << " (from " << choice.origin << ")";
  if (config.calibration_file) out << ", calibration " << *config.calibration_file;
  out << "\n";
  return config;
}

RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(runtime::read_bounded_file(path, kRobotConfigFileBound), path);
}

devices::RobotBodyParameters robot_body_parameters(const RobotConfig& c) {
  devices::RobotBodyParameters p;
  p.pwm.addresses = c.pca9685_addresses;
  p.pwm.frequency_hz = c.pwm_frequency_hz;
  p.calibration = c.calibration;
  p.step.lift_counts = c.lift_counts;
  p.step.swing_counts = c.swing_counts;
  p.step.timing.update_period = c.update_period;
  p.step.timing.settle_time = c.settle_time;
  p.imu.address = c.mpu6050_address;
  p.imu.dlpf_config = c.dlpf_config;
  p.imu.sample_rate_divider = c.sample_rate_divider;
  p.imu.data_ready_interrupt = c.data_ready_line.has_value();
  p.sampler.period = c.sample_period;
  p.sampler.calibration_samples = static_cast<std::size_t>(c.calibration_samples);
  return p;
}

}  // namespace ganglion::apps::hexapod
