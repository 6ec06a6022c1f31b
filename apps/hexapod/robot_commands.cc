#include "apps/hexapod/robot_commands.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "devices/camera/fake_frame_source.h"
#include "devices/linux_i2c_bus.h"
#include "devices/mpu6050_registers.h"
#include "devices/pca9685.h"
#include "devices/pca9685_registers.h"
#include "runtime/bounded_file.h"
#include "runtime/integer_flag.h"
#include "runtime/stop_signals.h"
#include "runtime/types.h"

#if GANGLION_HAVE_GPIOD
#include "devices/gpio.h"
#endif

namespace ganglion::apps::hexapod {
namespace {

namespace fs = std::filesystem;
namespace camera = devices::camera;

constexpr std::string_view kSimulationBanner =
    "SIMULATION (--fake-bus): in-process I2C bus with PCA9685 and MPU-6050 register models and a fake camera; "
    "no hardware is driven";

std::string hex(unsigned value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", value);
  return text;
}

// The message for a bus node that is not there, or cannot be opened.
std::string bus_open_error(const std::string& path, const std::string& detail) {
  std::string message = path + ": cannot open the I2C bus";
  if (!fs::exists(path)) {
    message += ": " + path + " does not exist, so I2C is not enabled. Enable it with `sudo raspi-config nonint "
               "do_i2c 0` (or add dtparam=i2c_arm=on to /boot/firmware/config.txt) and reboot";
  } else if (!detail.empty()) {
    message += ": " + detail;
  }
  return message;
}

std::unique_ptr<devices::I2cBus> open_linux_bus(const std::string& path) {
  if (!fs::exists(path)) throw ConfigError(bus_open_error(path, ""));
  try {
    return std::make_unique<devices::LinuxI2cBus>(path);
  } catch (const ConfigError& e) {
    throw ConfigError(bus_open_error(path, e.what()));
  }
}

[[noreturn]] void bring_up_failed(const std::string& device, const std::string& message,
                                  devices::FaultCode fault = devices::FaultCode::kNone) {
  throw RobotStopped({RobotStopCause::kBringUpFailed, fault, device, message, 0});
}

}  // namespace

// ---- FakeRobotHardware ----------------------------------------------------------------------------------

FakeRobotHardware::FakeRobotHardware(Parameters parameters)
    : parameters_(parameters), bus_(devices::InProcessI2cBus::Parameters{parameters.record_transfers}) {
  bus_.attach(parameters_.pca9685_address, pwm_);
  bus_.attach(parameters_.mpu6050_address, imu_);
  feeder_ = std::thread([this] { feed(); });
}

FakeRobotHardware::~FakeRobotHardware() { stop_feeding(); }

void FakeRobotHardware::stop_feeding() {
  feeding_ = false;
  if (feeder_.joinable()) feeder_.join();
}

namespace {

// The feet in the torso frame (x forward, y left, metres), by leg number − 1 (raspclaws.h): clockwise from
// the right front, so the down feet, taken in leg order, are a convex polygon.
constexpr std::array<std::array<double, 2>, devices::raspclaws::kLegCount> kFeet{{
    {0.09, -0.08}, {0.0, -0.10}, {-0.09, -0.08}, {-0.09, 0.08}, {0.0, 0.10}, {0.09, 0.08}}};

// How far the origin lies inside the polygon of the feet in `down` (a bit per leg), in metres; negative or
// zero when it is outside or on an edge, or fewer than three feet are down.
double support_margin(unsigned down) {
  std::array<int, devices::raspclaws::kLegCount> feet{};
  int n = 0;
  for (int k = 0; k < devices::raspclaws::kLegCount; ++k) {
    if ((down >> k) & 1U) feet[n++] = k;
  }
  if (n < 3) return 0.0;
  double margin = 1.0;
  for (int i = 0; i < n; ++i) {
    const auto& a = kFeet[feet[i]];
    const auto& b = kFeet[feet[(i + 1) % n]];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    // Clockwise polygon: the inside is on the right of each edge, where the cross product is negative.
    const double cross = dx * (0.0 - a[1]) - dy * (0.0 - a[0]);
    margin = std::min(margin, -cross / std::hypot(dx, dy));
  }
  return margin;
}

}  // namespace

void FakeRobotHardware::feed() {
  std::uint64_t state = parameters_.seed * 0x9E3779B97F4A7C15ULL + 1;
  auto uniform = [&state] {  // splitmix64 → [-1, 1)
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
  };
  const double dt = std::chrono::duration<double>(parameters_.sample_period).count();
  const double max_step = parameters_.tilt_rate_deg_s * dt * M_PI / 180.0;
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();  // rotation vector of the torso about x and y, rad
  std::array<double, devices::raspclaws::kLegCount> last_swing{};
  double forward_m = 0.0;
  bool have_swing = false;
  auto next = std::chrono::steady_clock::now();
  while (feeding_) {
    // The legs, from the pulses the PWM model outputs now (logical offsets: + is up, + is forward).
    std::array<double, devices::raspclaws::kLegCount> lift{}, swing{};
    bool powered = true;
    {
      auto hold = bus_.hold();
      for (int k = 0; k < devices::raspclaws::kLegCount; ++k) {
        const auto& leg = devices::raspclaws::kLegs[static_cast<std::size_t>(k)];
        const auto logical = [&](int channel) {
          const devices::ServoCalibration& c = parameters_.calibration.servos[static_cast<std::size_t>(channel)];
          return static_cast<double>(c.direction * (pwm_.channel(channel).high_counts() - c.centre()));
        };
        powered = powered && pwm_.channel(leg.lift_channel).high_counts() > 0;
        lift[static_cast<std::size_t>(k)] = logical(leg.lift_channel);
        swing[static_cast<std::size_t>(k)] = logical(leg.swing_channel);
      }
    }
    unsigned down = 0;
    for (int k = 0; k < devices::raspclaws::kLegCount; ++k) {
      if (!powered || lift[static_cast<std::size_t>(k)] <= 0.5 * parameters_.lift_counts) down |= 1U << k;
    }
    const unsigned all = (1U << devices::raspclaws::kLegCount) - 1U;
    const bool balanced = support_margin(down) >= parameters_.support_margin_m;
    Eigen::Vector2d target = Eigen::Vector2d::Zero();
    if (down != all && down != 0) {
      Eigen::Vector2d toward = Eigen::Vector2d::Zero();  // the lifted feet's centroid
      for (int k = 0; k < devices::raspclaws::kLegCount; ++k) {
        if (!((down >> k) & 1U)) toward += Eigen::Vector2d(kFeet[k][0], kFeet[k][1]);
      }
      if (toward.norm() < 1e-9) toward = Eigen::Vector2d(1.0, 0.0);  // lifted symmetrically: it pitches forward
      toward.normalize();
      const double angle = (balanced ? parameters_.rocking_deg : parameters_.tip_deg) * M_PI / 180.0;
      // Leaning toward d is a rotation about z × d = (−d_y, d_x): the side at d goes down.
      target = angle * Eigen::Vector2d(-toward.y(), toward.x());
    }
    Eigen::Vector2d step = target - tilt;
    if (step.norm() > max_step) step *= max_step / step.norm();
    tilt += step;
    if (balanced && have_swing) {
      double back = 0.0;
      int legs = 0;
      for (int k = 0; k < devices::raspclaws::kLegCount; ++k) {
        if (!((down >> k) & 1U)) continue;
        back += last_swing[static_cast<std::size_t>(k)] - swing[static_cast<std::size_t>(k)];
        ++legs;
      }
      if (legs > 0) forward_m += std::max(0.0, back / legs) * parameters_.metres_per_swing_count;
    }
    last_swing = swing;
    have_swing = true;
    devices::ImuPhysicalState s;
    const double angle = tilt.norm();
    const Eigen::Matrix3d attitude =
        angle > 0.0 ? Eigen::AngleAxisd(angle, Eigen::Vector3d(tilt.x(), tilt.y(), 0.0) / angle).toRotationMatrix()
                    : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d gravity = attitude.transpose() * Eigen::Vector3d(0.0, 0.0, devices::mpu6050::kStandardGravity);
    for (int k = 0; k < 3; ++k) {
      const double rate = k < 2 ? step[k] / dt : 0.0;
      s.gyro_rad_s[static_cast<std::size_t>(k)] = rate + parameters_.gyro_noise_rad_s * uniform();
      s.accel_m_s2[static_cast<std::size_t>(k)] = gravity[k] + parameters_.accel_noise_m_s2 * uniform();
    }
    {
      auto hold = bus_.hold();
      for (int k = 0; k < 3; ++k) s.accel_m_s2[static_cast<std::size_t>(k)] += accel_offset_[static_cast<std::size_t>(k)];
      imu_.set_state(s);
    }
    tilt_deg_ = angle * 180.0 / M_PI;
    ground_rows_ = forward_m * parameters_.rows_per_metre;
    next += parameters_.sample_period;
    std::this_thread::sleep_until(next);
  }
}

namespace {

// The floor ahead of the fake robot: a seeded texture, periodic along the rows; the lower half of each frame
// shows it moved down by the robot's progress, the upper half (the far scene) stays.
class GroundCamera final : public camera::FrameSource {
 public:
  GroundCamera(const FakeRobotHardware& robot, int width, int height, std::uint64_t seed)
      : robot_(robot), texture_(kPeriod, width, CV_8UC1), frame_(height, width, CV_8UC1) {
    cv::RNG rng(seed);
    rng.fill(texture_, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture_, texture_, cv::Size(0, 0), 2.0);
    cv::normalize(texture_, texture_, 0, 255, cv::NORM_MINMAX);
  }
  bool grab(cv::Mat& out) override {
    const int shift = static_cast<int>(std::lround(robot_.ground_rows()));
    const int half = frame_.rows / 2;
    for (int y = 0; y < frame_.rows; ++y) {
      const int source = y < half ? y : ((y - shift) % kPeriod + kPeriod) % kPeriod;
      texture_.row(source).copyTo(frame_.row(y));
    }
    cv::cvtColor(frame_, out, cv::COLOR_GRAY2BGR);
    return true;
  }
  std::string describe() const override {
    return "fake floor camera " + std::to_string(frame_.cols) + "x" + std::to_string(frame_.rows);
  }

 private:
  static constexpr int kPeriod = 4096;
  const FakeRobotHardware& robot_;
  cv::Mat texture_;
  cv::Mat frame_;
};

}  // namespace

void FakeRobotHardware::set_accel_offset(const std::array<double, 3>& offset) {
  auto hold = bus_.hold();
  accel_offset_ = offset;
}

std::unique_ptr<camera::FrameSource> FakeRobotHardware::ground_camera(int width, int height) const {
  return std::make_unique<GroundCamera>(*this, width, height, parameters_.seed);
}

FakeFault parse_fake_fault(const std::string& spec) {
  auto bad = [&spec](const std::string& what) -> ConfigError {
    return ConfigError("--fake-fault", "spec", "'" + spec + "': " + what +
                                                   " (expected pca9685|mpu6050:nack|timeout|short-read|stuck@TICK)");
  };
  const auto colon = spec.find(':');
  const auto at = spec.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon) throw bad("malformed");
  const std::string device = spec.substr(0, colon);
  const std::string kind = spec.substr(colon + 1, at - colon - 1);
  const std::string tick = spec.substr(at + 1);
  FakeFault f;
  if (device == "pca9685") {
    f.address = 0x40;
    f.fault.transactions = 1;
  } else if (device == "mpu6050") {
    f.address = 0x68;
    f.fault.transactions = devices::I2cFault::kUntilCleared;
  } else {
    throw bad("unknown device '" + device + "'");
  }
  if (kind == "nack") {
    f.fault.kind = devices::I2cFaultKind::kNack;
  } else if (kind == "timeout") {
    f.fault.kind = devices::I2cFaultKind::kTimeout;
  } else if (kind == "short-read") {
    f.fault.kind = devices::I2cFaultKind::kShortRead;
    f.fault.short_read_bytes = 4;
  } else if (kind == "stuck") {
    f.fault.kind = devices::I2cFaultKind::kStuck;
    f.fault.stuck_value = 0x12;
  } else {
    throw bad("unknown fault '" + kind + "'");
  }
  if (device == "pca9685" && (kind == "short-read" || kind == "stuck")) {
    throw bad("the PCA9685 is only written, so a read fault never acts on it; use nack or timeout");
  }
  const auto tick_value = runtime::parse_integer_flag<Tick>(tick, 0, runtime::kMaxTicks);
  if (!tick_value) throw bad("the tick: " + runtime::integer_range_refusal(tick, Tick{0}, runtime::kMaxTicks));
  f.tick = *tick_value;
  return f;
}

// ---- RobotSession ---------------------------------------------------------------------------------------

RobotSession::RobotSession(RobotConfig config, bool fake_bus, std::ostream& out) : config_(std::move(config)), out_(out) {
  std::string camera_spec = config_.camera_source;
  if (fake_bus) {
    out_ << "robot: " << kSimulationBanner << "\n";
    FakeRobotHardware::Parameters p;
    p.pca9685_address = config_.pca9685_addresses.front();
    p.mpu6050_address = config_.mpu6050_address;
    p.sample_period = config_.sample_period;
    p.calibration = config_.calibration;
    p.lift_counts = robot_body_parameters(config_).step.lift_counts;
    fake_ = std::make_unique<FakeRobotHardware>(p);
    bus_ = &fake_->bus();
    // The fake floor camera, unless the config names a "fake:" camera (a scripted stream, for its faults).
    if (camera_spec.rfind("fake", 0) != 0) frames_ = fake_->ground_camera();
  } else {
    try {
      linux_bus_ = open_linux_bus(config_.bus);
    } catch (const ConfigError& e) {
      bring_up_failed(config_.bus, e.what());
    }
    bus_ = linux_bus_.get();
  }
  try {
    if (!frames_) {
      const camera::CameraSource source = camera::CameraSource::parse(camera_spec);
      frames_ = source.kind == camera::CameraSource::Kind::kFake
                    ? camera::make_frame_source(source)
                    : std::make_unique<camera::VideoCaptureFrameSource>(source, config_.camera_open_timeout);
    }
  } catch (const ConfigError& e) {
    bring_up_failed("camera", e.what(), devices::FaultCode::kCameraLost);
  }
  out_ << "robot: config " << config_.source << "; bus " << bus_->name() << "; camera " << frames_->describe()
       << "\n";
  owned_body_ = std::make_unique<SupervisedRobotBody>(*bus_, *frames_, robot_body_parameters(config_),
                                                      devices::thread_sleep_delay(), config_.movement_timeout);
  body_ = owned_body_.get();
  body_->on_command = [this](std::uint8_t, Tick tick) {
    for (const FakeFault& f : faults_) {
      if (f.tick == tick && fake_) fake_->bus().inject(f.address, f.fault);
    }
  };
}

RobotSession::~RobotSession() = default;

void RobotSession::inject_at_tick(const FakeFault& fault) {
  if (!fake_) throw ConfigError("--fake-fault", "bus", "needs --fake-bus");
  faults_.push_back(fault);
}

void RobotSession::bring_up() {
  out_ << "robot: bringing up (PCA9685, safe stance, MPU-6050 gyro bias: keep the robot still)\n" << std::flush;
  const devices::DeviceStatus status = body_->bring_up();
  if (!status.ok()) {
    body_->stop_and_wait({RobotStopCause::kBringUpFailed, status.fault, device_of(status.message), status.message, 0},
                         body_->park_timeout);
    bring_up_failed(device_of(status.message), status.message, status.fault);
  }
  // A signal during bring-up ended it at its next check (RobotBody::bring_up): the same safe stop as later.
  if (const int number = runtime::stop_signal(); number != 0) {
    RobotStop stop = signal_stop(number);
    stop.message += " during bring-up, with the gyro calibration at " +
                    std::to_string(body_->imu().gyro_calibration_samples()) + " of " +
                    std::to_string(body_->parameters().sampler.calibration_samples) + " samples";
    body_->stop_and_wait(stop, body_->park_timeout);
    stop.message += "; " + describe(body_->park_result());
    throw RobotStopped(std::move(stop));
  }
}

devices::BodyCalibration RobotSession::calibrate(const devices::CalibrationParameters& parameters) {
  out_ << "robot: self-calibration (standing still, " << parameters.tripod_steps
       << " tripod steps, a 4-leg lift): keep the robot on the floor, clear of obstacles\n"
       << std::flush;
  body_->watch_signals();
  body_->start();
  devices::BodyCalibration calibration;
  const devices::DeviceStatus status = body_->calibrate(parameters, calibration);
  if (status.ok()) return calibration;
  // A fault (on_fault) or a signal has requested the stop already; a refusal has not. Either way: parked.
  body_->stop_and_wait({RobotStopCause::kBringUpFailed, status.fault, "", status.message, 0},
                       body_->park_timeout);
  throw RobotStopped(*body_->stop());
}

void RobotSession::apply_calibration(const devices::BodyCalibration& calibration) {
  body_->watch_signals();
  body_->start();  // set_calibration() writes on the robot thread
  body_->set_calibration(calibration);
}

void RobotSession::start(boost::asio::io_context& loop_io) {
  body_->attach_loop(loop_io);
  const bool lines = config_.data_ready_line || config_.stop_button_line;
  if (lines && fake_) {
    out_ << "robot: GPIO lines in the config are not used with --fake-bus (timer-paced IMU, no stop button)\n";
  } else if (lines) {
#if GANGLION_HAVE_GPIOD
    if (config_.data_ready_line) {
      devices::GpioInputParameters p;
      p.chip = config_.gpio_chip;
      p.line = *config_.data_ready_line;
      p.edge = devices::GpioEdgeKind::kRising;
      p.consumer = "ganglion-imu";
      auto input = std::make_shared<devices::GpioInput>(body_->robot_io().get_executor(), p);
      SupervisedRobotBody* body = body_;
      // On the robot thread, which already samples when the calibration ran.
      body_->on_robot_thread([&] {
        body->sampler().stop();
        input->start([body](const devices::GpioEdge&) { body->sampler().sample_once(); },
                     [body](const devices::DeviceStatus& s) {
                       body->request_stop({RobotStopCause::kDeviceFault, s.fault, device_of(s.message), s.message, 0});
                     });
      });
      body_->keep(input);
      out_ << "robot: IMU paced by its data-ready line " << config_.gpio_chip << " line " << p.line << "\n";
    }
    if (config_.stop_button_line) {
      devices::StopButtonParameters p;
      p.line.chip = config_.gpio_chip;
      p.line.line = *config_.stop_button_line;
      auto button = std::make_shared<devices::StopButton>(body_->supervisor_io().get_executor(), p,
                                                          body_->stop_button_port());
      button->start();
      body_->keep(button);
      out_ << "robot: stop button on " << config_.gpio_chip << " line " << p.line.line << "\n";
    }
#else
    out_ << "robot: this build has no GPIO (libgpiod 1.6 not found): data-ready and stop-button lines unused\n";
#endif
  }
  body_->watch_signals();
  body_->start();
  out_ << "robot: running" << (fake_ ? " (SIMULATION)" : "") << "; SIGINT/SIGTERM stop it safely\n" << std::flush;
}

std::unique_ptr<devices::Body> RobotSession::take_body() { return std::move(owned_body_); }

std::unique_ptr<RobotSession> open_robot_session(RobotConfig config, bool fake_bus, const std::string& fake_fault,
                                                 std::ostream& out) {
  if (!fake_fault.empty() && !fake_bus) throw ConfigError("--fake-fault", "bus", "needs --fake-bus");
  auto session = std::make_unique<RobotSession>(std::move(config), fake_bus, out);
  if (!fake_fault.empty()) session->inject_at_tick(parse_fake_fault(fake_fault));
  session->bring_up();
  return session;
}

namespace {

nlohmann::json file_json(const std::optional<std::string>& path, const runtime::FileBound& bound) {
  if (!path) return {{"path", nullptr}, {"text", nullptr}};
  const std::string text = runtime::read_bounded_file(*path, bound);
  // Absolute, so that a resume from another folder finds the same file.
  return {{"path", std::filesystem::absolute(*path).lexically_normal().string()}, {"text", text}};
}

std::string line_of(const std::string& text, std::size_t line) {
  std::istringstream in(text);
  std::string s;
  for (std::size_t n = 0; n <= line && std::getline(in, s); ++n) {
    if (n == line) return s;
  }
  return "(end of file)";
}

}  // namespace

nlohmann::json robot_files_json(const RobotConfigChoice& choice, const RobotConfig& config) {
  return {{"config", file_json(choice.path.empty() ? std::nullopt : std::optional<std::string>(choice.path),
                               kRobotConfigFileBound)},
          {"calibration", file_json(config.calibration_file, devices::kServoCalibrationFileBound)}};
}

std::string robot_files_difference(const nlohmann::json& recorded, const nlohmann::json& now) {
  for (const char* what : {"config", "calibration"}) {
    const auto& was = recorded.at(what);
    const auto& is = now.at(what);
    const auto name = [](const nlohmann::json& f) {
      return f.at("path").is_null() ? std::string("built-in") : f.at("path").get<std::string>();
    };
    if (was.at("path") != is.at("path")) {
      return std::string("the robot ") + what + " was " + name(was) + ", is now " + name(is);
    }
    if (was.at("text") == is.at("text")) continue;
    const std::string a = was.at("text").get<std::string>(), b = is.at("text").get<std::string>();
    std::size_t line = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()) && a[i] == b[i]; ++i) line += a[i] == '\n';
    return name(is) + " line " + std::to_string(line + 1) + " is now '" + line_of(b, line) + "', was '" +
           line_of(a, line) + "'";
  }
  return "";
}

// ---- probe and servo --------------------------------------------------------------------------------------

int probe_bus(devices::I2cBus& bus, std::ostream& out) {
  out << "probe: I2C bus " << bus.name() << "\n";
  std::optional<std::uint8_t> pca;
  for (std::uint8_t address : {std::uint8_t{0x40}, std::uint8_t{0x5F}}) {
    std::uint8_t mode1 = 0;
    const std::uint8_t reg = devices::pca9685::kMode1;
    const devices::I2cResult r = bus.write_read(address, {&reg, 1}, {&mode1, 1});
    out << "  PCA9685 (servo PWM) at " << hex(address) << ": ";
    if (!r.ok()) {
      out << "no answer (" << devices::i2c_status_name(r.status) << ")\n";
      continue;
    }
    std::uint8_t prescale = 0;
    const std::uint8_t preg = devices::pca9685::kPrescale;
    const devices::I2cResult p = bus.write_read(address, {&preg, 1}, {&prescale, 1});
    out << "found, MODE1 " << hex(mode1) << ((mode1 & devices::pca9685::kSleep) ? " (asleep)" : " (running)");
    if (p.ok()) {
      out << ", PRESCALE " << hex(prescale) << " ("
          << static_cast<int>(devices::pca9685::kInternalOscillatorHz / (4096.0 * (prescale + 1)) + 0.5) << " Hz)";
    }
    out << "\n";
    if (!pca) pca = address;
  }
  std::optional<std::uint8_t> mpu;
  std::string wrong;
  for (std::uint8_t address : {std::uint8_t{0x68}, std::uint8_t{0x69}}) {
    std::uint8_t who = 0;
    const std::uint8_t reg = devices::mpu6050::kWhoAmI;
    const devices::I2cResult r = bus.write_read(address, {&reg, 1}, {&who, 1});
    out << "  MPU-6050 (gyro)     at " << hex(address) << ": ";
    if (!r.ok()) {
      out << "no answer (" << devices::i2c_status_name(r.status) << ")\n";
      continue;
    }
    if (who != devices::mpu6050::kIdentity) {
      out << "answers, but WHO_AM_I reads " << hex(who) << ", not 0x68: not an MPU-6050\n";
      wrong = hex(address) + " answers with WHO_AM_I " + hex(who);
      continue;
    }
    out << "found, WHO_AM_I 0x68\n";
    if (!mpu) mpu = address;
  }
  if (pca && mpu) {
    out << "probe: all found: PCA9685 at " << hex(*pca) << ", MPU-6050 at " << hex(*mpu)
        << " (put these addresses in robot.yaml if they differ)\n";
    return 0;
  }
  out << "probe: missing:";
  if (!pca) {
    out << " the PCA9685 (no answer at 0x40 or 0x5F: check the servo HAT is seated and powered, SDA on GPIO 2, "
           "SCL on GPIO 3);";
  }
  if (!mpu) {
    out << " the MPU-6050 (" << (wrong.empty() ? "no answer at 0x68 or 0x69" : wrong)
        << ": check its 4 wires VCC 3.3 V, GND, SDA, SCL);";
  }
  out << "\n";
  return 10;
}

namespace {

// Brings up the PCA9685 without touching the channels; prints and returns the failure, if any.
std::optional<int> bring_up_pwm(devices::Pca9685& pwm, std::ostream& out) {
  const devices::DeviceStatus s = pwm.configure();
  if (s.ok()) return std::nullopt;
  out << "servo: " << s.message << " (fault " << devices::fault_name(s.fault) << ", code "
      << static_cast<std::int64_t>(s.fault) << ")\n";
  return 4;
}

devices::Pca9685Parameters pwm_parameters(const RobotConfig& config) {
  devices::Pca9685Parameters p;
  p.addresses = config.pca9685_addresses;
  p.frequency_hz = config.pwm_frequency_hz;
  return p;
}

}  // namespace

int move_servo(devices::I2cBus& bus, const RobotConfig& config, int channel, int counts, std::ostream& out) {
  const devices::ServoCalibration& c = config.calibration.servos.at(static_cast<std::size_t>(channel));
  const int clamped = std::clamp(counts, c.min_counts, c.max_counts);
  devices::Pca9685 pwm(bus, pwm_parameters(config));
  if (auto code = bring_up_pwm(pwm, out)) return *code;
  const devices::DeviceStatus s = pwm.set_pulse(channel, static_cast<std::uint16_t>(clamped));
  if (!s.ok()) {
    out << "servo: " << s.message << " (fault " << devices::fault_name(s.fault) << ")\n";
    return 4;
  }
  out << "servo: channel " << channel << " (" << devices::raspclaws::kServoNames[static_cast<std::size_t>(channel)]
      << ") at " << clamped << " counts";
  if (clamped != counts) {
    out << " (clamped from " << counts << " to its calibrated limits " << c.min_counts << ".." << c.max_counts << ")";
  }
  out << "; centre " << c.centre() << ", PCA9685 at " << hex(pwm.address()) << " on " << bus.name() << "\n";
  return 0;
}

int servos_off(devices::I2cBus& bus, const RobotConfig& config, std::ostream& out) {
  devices::Pca9685 pwm(bus, pwm_parameters(config));
  if (auto code = bring_up_pwm(pwm, out)) return *code;
  const devices::DeviceStatus s = pwm.all_off();
  if (!s.ok()) {
    out << "servo: " << s.message << "\n";
    return 4;
  }
  out << "servo: all PWM outputs off (servos limp)\n";
  return 0;
}

constexpr int kPca9685Counts = 4096;  // a 12-bit PWM period

std::string robot_usage() {
  return R"(the robot (docs/hardware.md):
  learn|walk|calibrate --body robot [--config robot.yaml] ...   the paper's loop on the RaspClaws
  learn --resume DIR [--adopt-config]   a robot run resumes with the config it recorded (robot_files.json);
          it refuses, naming the difference, when that file or its calibration changed, unless --adopt-config
  the config in force: --config FILE, else $GANGLION_CONFIG, else /etc/ganglion/robot.yaml, else the
          built-in defaults; every robot command prints which
  --fake-bus   developer option: SIMULATION on the in-process bus with register models, no hardware
exit codes: 0 ok, 1 bus cannot be opened, 2 usage, 4 device fault, 5 movement timeout, 6 camera lost,
  7 bring-up failed, 8 stop button, 10 probe: something missing, 130 SIGINT, 143 SIGTERM
)";
}

void add_robot_tool_commands(CLI::App& app, RobotToolCommand& c) {
  CLI::App& probe = *app.add_subcommand(
      "probe", "scan the bus for the PCA9685 (0x40, 0x5F) and the MPU-6050 (0x68, 0x69, WHO_AM_I) (docs/hardware.md)");
  CLI::App& servo = *app.add_subcommand(
      "servo", "move one servo, clamped to its calibrated limits, for calibration; --off: all outputs off "
               "(docs/hardware.md)");
  cli::add_integer(servo, "--channel", c.channel, 0, devices::raspclaws::kServoCount - 1, "the servo channel")
      ->type_name("C")->required();
  cli::add_integer(servo, "--counts", c.counts, 0, kPca9685Counts - 1, "the pulse in PCA9685 counts (centre 300)");
  servo.add_flag("--off", c.off, "all PWM outputs off (servos limp)");
  for (CLI::App* command : {&probe, &servo}) {
    command->add_option("--bus", c.bus, "the I2C bus (else the config's, /dev/i2c-1)")
        ->check(cli::not_a_flag())
        ->type_name("PATH");
    command->add_option("--config", c.config,
                        "the robot config (else GANGLION_CONFIG, /etc/ganglion/robot.yaml, built-in defaults)")
        ->check(cli::not_a_flag())
        ->type_name("FILE");
    command->add_flag("--fake-bus", c.fake_bus, "SIMULATION: the in-process bus with register models, no hardware");
  }
}

void check_robot_tool_command(const CLI::App& command, const RobotToolCommand& c) {
  if (command.get_name() != "servo") return;
  const bool counts = command.get_option_no_throw("--counts")->count() > 0;
  if (!counts && !c.off) throw cli::UsageError("servo needs --counts N (PCA9685 counts, centre 300) or --off");
  if (counts && c.off) throw cli::UsageError("--counts and --off exclude each other");
}

int run_robot_tool_command(const std::string& command, const RobotToolCommand& c, std::ostream& out,
                           std::ostream& err) {
  try {
    const RobotConfig config = load_chosen_config(find_robot_config(c.config), out);
    const std::string path = c.bus.empty() ? config.bus : c.bus;
    std::unique_ptr<FakeRobotHardware> fake;
    std::unique_ptr<devices::I2cBus> linux_bus;
    devices::I2cBus* bus = nullptr;
    if (c.fake_bus) {
      out << command << ": " << kSimulationBanner << "\n";
      fake = std::make_unique<FakeRobotHardware>(FakeRobotHardware::Parameters{});
      bus = &fake->bus();
    } else {
      try {
        linux_bus = open_linux_bus(path);
      } catch (const ConfigError& e) {
        err << "ganglion-hexapod " << command << ": " << e.what() << "\n";
        return 1;
      }
      bus = linux_bus.get();
    }
    if (command == "probe") return probe_bus(*bus, out);
    return c.off ? servos_off(*bus, config, out) : move_servo(*bus, config, c.channel, c.counts, out);
  } catch (const ConfigError& e) {
    err << "ganglion-hexapod " << command << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace ganglion::apps::hexapod
