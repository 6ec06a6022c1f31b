#include "devices/mpu6050.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "runtime/types.h"

namespace ganglion::devices {

using namespace mpu6050;

void Mpu6050Parameters::validate() const {
  if (address != 0x68 && address != 0x69) {
    throw ConfigError("MPU-6050", "address", "must be 0x68 (AD0 low) or 0x69 (AD0 high)");
  }
  if (dlpf_config > 6) throw ConfigError("MPU-6050", "dlpf_config", "must be 0..6");
  if (static_cast<unsigned>(gyro_range) > 3) throw ConfigError("MPU-6050", "gyro_range", "must be 0..3");
  if (static_cast<unsigned>(accel_range) > 3) throw ConfigError("MPU-6050", "accel_range", "must be 0..3");
  if (stuck_bursts < 0 || stuck_bursts == 1) {
    throw ConfigError("MPU-6050", "stuck_bursts", "must be 0 (off) or at least 2");
  }
  if (reset_delay.count() < 0) throw ConfigError("MPU-6050", "reset_delay", "must not be negative");
  if (start_delay.count() < 0) throw ConfigError("MPU-6050", "start_delay", "must not be negative");
  if (!(rest_tolerance_rad_s > 0)) throw ConfigError("MPU-6050", "rest_tolerance_rad_s", "must be positive");
}

double Mpu6050Parameters::sample_rate_hz() const {
  const double gyro_output_hz = dlpf_config == 0 ? 8000.0 : 1000.0;
  return gyro_output_hz / (1.0 + sample_rate_divider);
}

Mpu6050::Mpu6050(I2cBus& bus, Mpu6050Parameters parameters, Delay delay)
    : bus_(bus), parameters_(parameters), delay_(std::move(delay)) {
  parameters_.validate();
  if (!delay_) throw ConfigError("MPU-6050", "delay", "a delay function is needed");
  gyro_rad_s_per_lsb_ =
      std::numbers::pi / 180.0 / kGyroLsbPerDps[static_cast<unsigned>(parameters_.gyro_range)];
  accel_m_s2_per_lsb_ = kStandardGravity / kAccelLsbPerG[static_cast<unsigned>(parameters_.accel_range)];
}

std::string Mpu6050::label() const { return device_label("MPU-6050", parameters_.address); }

DeviceStatus Mpu6050::configure() {
  const std::uint8_t address = parameters_.address;
  const std::array<std::uint8_t, 1> who_am_i{kWhoAmI};
  std::array<std::uint8_t, 1> identity{};
  if (I2cResult result = bus_.write_read(address, who_am_i, identity); !result.ok()) {
    if (result.status == I2cStatus::kNack) {
      return DeviceStatus::failure(FaultCode::kDeviceNotFound,
                                   label() + " not found on " + std::string(bus_.name()) +
                                       ": no acknowledge; check power, SDA (GPIO2), SCL (GPIO3), the AD0 pin "
                                       "(0x69 when high), and `i2cdetect -y 1`");
    }
    return DeviceStatus::from_bus(result, label(), "read WHO_AM_I");
  }
  if (identity[0] != kIdentity) {
    char text[96];
    std::snprintf(text, sizeof text, ": WHO_AM_I read 0x%02X, expected 0x%02X; this is not an MPU-6050",
                  static_cast<unsigned>(identity[0]), static_cast<unsigned>(kIdentity));
    return DeviceStatus::failure(FaultCode::kWrongIdentity, label() + text);
  }

  auto write = [&](std::span<const std::uint8_t> bytes, const char* operation) {
    return DeviceStatus::from_bus(bus_.write(address, bytes), label(), operation);
  };
  const std::array<std::uint8_t, 2> reset{kPowerManagement1, kDeviceReset};
  if (DeviceStatus status = write(reset, "reset"); !status.ok()) return status;
  delay_(parameters_.reset_delay);
  const std::array<std::uint8_t, 2> wake{kPowerManagement1, kClockPllXGyro};
  if (DeviceStatus status = write(wake, "wake"); !status.ok()) return status;
  const std::array<std::uint8_t, 5> configuration{
      kSampleRateDivider, parameters_.sample_rate_divider, parameters_.dlpf_config,
      static_cast<std::uint8_t>(static_cast<unsigned>(parameters_.gyro_range) << 3),
      static_cast<std::uint8_t>(static_cast<unsigned>(parameters_.accel_range) << 3)};
  if (DeviceStatus status = write(configuration, "configure rate, filter and ranges"); !status.ok()) return status;
  const std::array<std::uint8_t, 2> interrupt{kIntEnable,
                                              parameters_.data_ready_interrupt ? kDataReady : std::uint8_t{0}};
  if (DeviceStatus status = write(interrupt, "configure interrupt"); !status.ok()) return status;
  delay_(parameters_.start_delay);

  identical_bursts_ = 0;
  return DeviceStatus::success();
}

DeviceStatus Mpu6050::read_sample(ImuSample& out) {
  const std::array<std::uint8_t, 1> pointer{kAccelXoutH};
  std::array<std::uint8_t, kDataBytes> burst{};
  const I2cResult result = bus_.write_read(parameters_.address, pointer, burst);
  if (!result.ok()) {
    identical_bursts_ = 0;
    return DeviceStatus::from_bus(result, label(), "read data burst");
  }
  ++stats_.bursts;

  bool saturated = false;
  for (int i = 0; i < 7; ++i) {
    const auto word = static_cast<std::int16_t>(static_cast<std::uint16_t>((burst[2 * i] << 8) | burst[2 * i + 1]));
    out.raw[i] = word;
    if (i != 3 && (word == 32767 || word == -32768)) saturated = true;
  }
  for (int axis = 0; axis < 3; ++axis) {
    out.accel_m_s2[axis] = out.raw[axis] * accel_m_s2_per_lsb_;
    out.gyro_rad_s[axis] = out.raw[4 + axis] * gyro_rad_s_per_lsb_ - gyro_bias_[axis];
  }
  out.temperature_c = out.raw[3] / kTemperatureLsbPerC + kTemperatureOffsetC;

  identical_bursts_ = (identical_bursts_ > 0 && burst == previous_burst_) ? identical_bursts_ + 1 : 1;
  previous_burst_ = burst;
  if (parameters_.stuck_bursts > 0 && identical_bursts_ >= parameters_.stuck_bursts) {
    ++stats_.stuck_reports;
    return DeviceStatus::failure(FaultCode::kSensorStuck,
                                 label() + ": " + std::to_string(identical_bursts_) +
                                     " identical data bursts in a row; the sensor or the bus is stuck");
  }
  if (saturated) {
    ++stats_.saturated_samples;
    return DeviceStatus::failure(FaultCode::kSensorSaturated,
                                 label() + ": reading at the end of its range (gyro ±" +
                                     std::to_string(kGyroFullScaleDps[static_cast<unsigned>(parameters_.gyro_range)]) +
                                     " deg/s, accel ±" +
                                     std::to_string(kAccelFullScaleG[static_cast<unsigned>(parameters_.accel_range)]) +
                                     " g)");
  }
  return DeviceStatus::success();
}

DeviceStatus Mpu6050::calibrate_gyro_bias(std::size_t samples, const std::function<bool()>& stop) {
  gyro_calibration_samples_ = 0;
  if (samples == 0) return DeviceStatus::success();
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / parameters_.sample_rate_hz()));
  std::array<double, 3> low{}, high{}, sum{};
  low.fill(INFINITY);
  high.fill(-INFINITY);
  ImuSample sample;
  for (std::size_t i = 0; i < samples; ++i) {
    if (i > 0) delay_(period);
    if (stop && stop()) return DeviceStatus::success();
    if (DeviceStatus status = read_sample(sample); !status.ok()) return status;
    gyro_calibration_samples_ = i + 1;
    for (int axis = 0; axis < 3; ++axis) {
      const double rate = sample.gyro_rad_s[axis] + gyro_bias_[axis];
      sum[axis] += rate;
      low[axis] = std::min(low[axis], rate);
      high[axis] = std::max(high[axis], rate);
    }
  }
  std::array<double, 3> mean{};
  for (int axis = 0; axis < 3; ++axis) {
    mean[axis] = sum[axis] / static_cast<double>(samples);
    const double deviation = std::max(high[axis] - mean[axis], mean[axis] - low[axis]);
    if (deviation > parameters_.rest_tolerance_rad_s) {
      return DeviceStatus::failure(FaultCode::kSensorNotAtRest,
                                   label() + ": moved during gyro calibration (axis " + "xyz"[axis] +
                                       " deviated " + std::to_string(deviation) + " rad/s from its mean; at most " +
                                       std::to_string(parameters_.rest_tolerance_rad_s) +
                                       "); keep the robot still while it starts");
    }
  }
  gyro_bias_ = mean;
  return DeviceStatus::success();
}

}  // namespace ganglion::devices
