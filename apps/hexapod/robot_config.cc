#include "apps/hexapod/robot_config.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <map>
#include <set>
#include <sstream>

#include "devices/camera/frame_source.h"
#include "runtime/types.h"

namespace ganglion::apps::hexapod {
namespace {

namespace fs = std::filesystem;

class Reader {
 public:
  Reader(std::string source, fs::path folder) : source_(std::move(source)), folder_(std::move(folder)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& what) const {
    const YAML::Mark mark = node.Mark();
    fail_at(mark, field, what);
  }
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& field, const std::string& what) const {
    const int line = mark.line >= 0 ? mark.line + 1 : 1;
    const int column = mark.column >= 0 ? mark.column + 1 : 1;
    throw ConfigError(source_ + ":" + std::to_string(line) + ":" + std::to_string(column), field, what);
  }

  std::int64_t integer(const YAML::Node& node, const std::string& field, std::int64_t min, std::int64_t max) const {
    if (!node.IsScalar()) fail(node, field, "must be an integer");
    const std::string& text = node.Scalar();
    std::int64_t value = 0;
    try {
      std::size_t used = 0;
      const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
      value = std::stoll(text, &used, hex ? 16 : 10);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      fail(node, field, "must be an integer (decimal, or hex as 0x40), not '" + text + "'");
    }
    if (value < min || value > max) {
      fail(node, field, "must be within " + std::to_string(min) + ".." + std::to_string(max) + ", not " + text);
    }
    return value;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "must be a number");
    const std::string& text = node.Scalar();
    double value = 0.0;
    try {
      std::size_t used = 0;
      value = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      fail(node, field, "must be a number, not '" + text + "'");
    }
    if (!std::isfinite(value)) fail(node, field, "must be finite, not '" + text + "'");
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || node.Scalar().empty()) fail(node, field, "must be a non-empty string");
    return node.Scalar();
  }

  std::chrono::milliseconds milliseconds(const YAML::Node& node, const std::string& field) const {
    return std::chrono::milliseconds(integer(node, field, 1, 3600 * 1000));
  }

  std::uint8_t address(const YAML::Node& node, const std::string& field) const {
    return static_cast<std::uint8_t>(integer(node, field, 0x03, 0x77));
  }

  std::optional<unsigned> optional_line(const YAML::Node& node, const std::string& field) const {
    if (node.IsNull()) return std::nullopt;
    return static_cast<unsigned>(integer(node, field, 0, 511));
  }

  // Walks a mapping: each key must be one of `handlers`, at most once.
  using Handler = std::function<void(const YAML::Node& value, const std::string& field)>;
  void mapping(const YAML::Node& node, const std::string& prefix, const std::map<std::string, Handler>& handlers) const {
    const std::string name = prefix.empty() ? "(file)" : prefix;
    if (node.IsNull()) return;
    if (!node.IsMap()) fail(node, name, "must be a mapping (keys: " + known(handlers) + ")");
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const std::string field = prefix.empty() ? key : prefix + "." + key;
      const auto it = handlers.find(key);
      if (it == handlers.end()) fail(entry.first, field, "unknown key (known: " + known(handlers) + ")");
      if (!seen.insert(key).second) fail(entry.first, field, "appears twice");
      it->second(entry.second, field);
    }
  }

  RobotConfig read(const YAML::Node& root) const {
    RobotConfig c;
    c.source = source_;
    std::optional<YAML::Node> calibration_node;
    mapping(root, "", {
      {"i2c", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {{"bus", [&](const YAML::Node& v, const std::string& g) { c.bus = text(v, g); }}});
       }},
      {"pca9685", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"addresses", [&](const YAML::Node& v, const std::string& g) {
              if (!v.IsSequence() || v.size() == 0) fail(v, g, "must be a non-empty list of addresses, e.g. [0x40, 0x5F]");
              c.pca9685_addresses.clear();
              for (std::size_t i = 0; i < v.size(); ++i) {
                c.pca9685_addresses.push_back(address(v[i], g + "[" + std::to_string(i) + "]"));
              }
            }},
           {"frequency_hz", [&](const YAML::Node& v, const std::string& g) {
              c.pwm_frequency_hz = number(v, g);
              if (c.pwm_frequency_hz < 24 || c.pwm_frequency_hz > 1526) fail(v, g, "must be within 24..1526 Hz (what the prescale reaches)");
            }},
         });
       }},
      {"mpu6050", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"address", [&](const YAML::Node& v, const std::string& g) { c.mpu6050_address = address(v, g); }},
           {"dlpf", [&](const YAML::Node& v, const std::string& g) { c.dlpf_config = static_cast<std::uint8_t>(integer(v, g, 0, 6)); }},
           {"sample_rate_divider", [&](const YAML::Node& v, const std::string& g) {
              c.sample_rate_divider = static_cast<std::uint8_t>(integer(v, g, 0, 255));
            }},
         });
       }},
      {"gpio", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"chip", [&](const YAML::Node& v, const std::string& g) { c.gpio_chip = text(v, g); }},
           {"data_ready_line", [&](const YAML::Node& v, const std::string& g) { c.data_ready_line = optional_line(v, g); }},
           {"stop_button_line", [&](const YAML::Node& v, const std::string& g) { c.stop_button_line = optional_line(v, g); }},
         });
       }},
      {"camera", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"source", [&](const YAML::Node& v, const std::string& g) {
              c.camera_source = text(v, g);
              try {
                devices::camera::CameraSource::parse(c.camera_source);
              } catch (const ConfigError& e) {
                fail(v, g, e.what());
              }
            }},
           {"open_timeout_ms", [&](const YAML::Node& v, const std::string& g) { c.camera_open_timeout = milliseconds(v, g); }},
         });
       }},
      {"calibration", [&](const YAML::Node& n, const std::string& f) {
         if (n.IsNull()) return;
         const fs::path path(text(n, f));
         c.calibration_file = (path.is_absolute() ? path : folder_ / path).lexically_normal().string();
         calibration_node = n;
       }},
      {"step", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"lift_counts", [&](const YAML::Node& v, const std::string& g) { c.lift_counts = static_cast<int>(integer(v, g, 0, 210)); }},
           {"swing_counts", [&](const YAML::Node& v, const std::string& g) { c.swing_counts = static_cast<int>(integer(v, g, 0, 210)); }},
           {"update_period_ms", [&](const YAML::Node& v, const std::string& g) { c.update_period = milliseconds(v, g); }},
           {"settle_time_ms", [&](const YAML::Node& v, const std::string& g) { c.settle_time = milliseconds(v, g); }},
           {"movement_timeout_ms", [&](const YAML::Node& v, const std::string& g) { c.movement_timeout = milliseconds(v, g); }},
         });
       }},
      {"imu", [&](const YAML::Node& n, const std::string& f) {
         mapping(n, f, {
           {"sample_period_ms", [&](const YAML::Node& v, const std::string& g) { c.sample_period = milliseconds(v, g); }},
           {"calibration_samples", [&](const YAML::Node& v, const std::string& g) {
              c.calibration_samples = static_cast<int>(integer(v, g, 0, 100000));
            }},
         });
       }},
    });
    if (c.calibration_file) {
      std::ifstream probe(*c.calibration_file);
      if (!probe) {
        fail(*calibration_node, "calibration",
             "cannot read the servo calibration file " + *c.calibration_file + ": " + std::strerror(errno));
      }
      c.calibration = devices::load_servo_calibration(*c.calibration_file);
    }
    return c;
  }

 private:
  static std::string known(const std::map<std::string, Handler>& handlers) {
    std::string out;
    for (const auto& [key, handler] : handlers) out += (out.empty() ? "" : ", ") + key;
    return out;
  }

  std::string source_;
  fs::path folder_;
};

}  // namespace

RobotConfig parse_robot_config(std::string_view text, const std::string& source) {
  const Reader reader(source, fs::path(source).parent_path());
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& error) {
    reader.fail_at(error.mark, "(yaml)", error.msg);
  }
  RobotConfig config = reader.read(root);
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
  std::ifstream file(path);
  if (!file) throw ConfigError(path, "config", std::string("cannot read the robot config: ") + std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  return parse_robot_config(text.str(), path);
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
