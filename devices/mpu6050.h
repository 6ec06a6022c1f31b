// ganglion/devices/mpu6050.h — driver for the InvenSense MPU-6050 gyro and accelerometer (RaspClaws IMU).
//
// Contract
//   Mpu6050(bus, parameters, delay)  validates the parameters (ConfigError names the field).
//   configure()   bring-up, in this exact bus traffic (tests/devices/mpu6050_test.cc checks it):
//                   write_read(a, [WHO_AM_I], 1)   must read 0x68: a NACK is kDeviceNotFound, another value
//                                                  kWrongIdentity with the value read in the message
//                   write [PWR_MGMT_1, 0x80]        reset; then delay(reset_delay)
//                   write [PWR_MGMT_1, 0x01]        wake, clock = PLL with the X gyro
//                   write [SMPLRT_DIV, divider, CONFIG dlpf, GYRO_CONFIG fs<<3, ACCEL_CONFIG afs<<3]
//                                                  (one auto-increment write of 0x19..0x1C)
//                   write [INT_ENABLE, 0x01 or 0x00] data-ready interrupt on INT when it is wired
//                 then delay(start_delay): until the gyro has started (datasheet: 30 ms from sleep), the data
//                 registers still hold the reset's zeros, which a calibration would average in.
//   read_sample(out)  one combined transaction write_read(a, [0x3B], 14 bytes), so every value is from
//                 one sample; big-endian int16 scaled to SI: gyro rad/s (gyro bias removed), accel m/s²
//                 (1 g = 9.80665 m/s²), temperature °C = raw/340 + 36.53. The raw words are kept.
//                 Status: a bus failure is its bus code; `stuck_bursts` identical bursts in a row is
//                 kSensorStuck; an accel or gyro word at +32767 or −32768 is kSensorSaturated (counted).
//                 `out` is filled whenever the bus delivered data, fault or not. Success allocates nothing.
//   calibrate_gyro_bias(n, stop)  reads n samples one sample period apart (delay), at rest, and sets the
//                 gyro bias to their mean. If any sample is more than rest_tolerance_rad_s from the mean on an
//                 axis, the robot moved: kSensorNotAtRest and the bias is unchanged. Read faults end it.
//                 `stop` (optional) is asked before each sample: once it holds, the calibration ends there
//                 with success and the bias unchanged, since the caller asked for the stop (a signal during
//                 bring-up) and stops anyway. gyro_calibration_samples() is how many samples the last
//                 calibration read.
//   Not thread-safe: one strand (the IMU sampler's).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "devices/delay.h"
#include "devices/faults.h"
#include "devices/i2c_bus.h"
#include "devices/mpu6050_registers.h"

namespace ganglion::devices {

enum class GyroRange : std::uint8_t { k250Dps = 0, k500Dps = 1, k1000Dps = 2, k2000Dps = 3 };
enum class AccelRange : std::uint8_t { k2G = 0, k4G = 1, k8G = 2, k16G = 3 };

struct Mpu6050Parameters {
  std::uint8_t address = 0x68;             // 0x69 when AD0 is high
  std::uint8_t dlpf_config = 3;            // DLPF_CFG 0..6: gyro bandwidth 256/188/98/42/20/10/5 Hz
  std::uint8_t sample_rate_divider = 9;    // sample rate = 1 kHz / (1 + divider) with the DLPF on: 100 Hz
  GyroRange gyro_range = GyroRange::k500Dps;
  AccelRange accel_range = AccelRange::k4G;
  bool data_ready_interrupt = false;       // enable DATA_RDY on the INT pin (wired to a GPIO)
  int stuck_bursts = 50;                   // identical bursts in a row that mean a stuck sensor; 0 turns it off
  std::chrono::milliseconds reset_delay{100};  // after DEVICE_RESET, before the next write
  std::chrono::milliseconds start_delay{50};   // after configuration, before the first sample
  double rest_tolerance_rad_s = 0.05;      // calibration: largest deviation from the mean that is "at rest"

  void validate() const;  // throws ConfigError("MPU-6050", field, ...)
  double sample_rate_hz() const;
};

struct ImuSample {
  std::array<double, 3> gyro_rad_s{};   // x, y, z, bias removed
  std::array<double, 3> accel_m_s2{};   // x, y, z
  double temperature_c = 0.0;
  std::array<std::int16_t, 7> raw{};    // accel x y z, temperature, gyro x y z, as read
};

class Mpu6050 {
 public:
  struct Stats {
    std::uint64_t bursts = 0;             // successful 14-byte reads
    std::uint64_t saturated_samples = 0;
    std::uint64_t stuck_reports = 0;
  };

  explicit Mpu6050(I2cBus& bus, Mpu6050Parameters parameters = {}, Delay delay = thread_sleep_delay());

  DeviceStatus configure();
  DeviceStatus read_sample(ImuSample& out);
  DeviceStatus calibrate_gyro_bias(std::size_t samples, const std::function<bool()>& stop = nullptr);

  const std::array<double, 3>& gyro_bias() const { return gyro_bias_; }
  void set_gyro_bias(const std::array<double, 3>& bias) { gyro_bias_ = bias; }
  std::size_t gyro_calibration_samples() const { return gyro_calibration_samples_; }
  const Mpu6050Parameters& parameters() const { return parameters_; }
  Stats stats() const { return stats_; }
  std::string label() const;  // "MPU-6050 at 0x68", as messages name it

 private:

  // Parameters and the constants derived from them.
  I2cBus& bus_;
  Mpu6050Parameters parameters_;
  Delay delay_;
  double gyro_rad_s_per_lsb_;
  double accel_m_s2_per_lsb_;
  // State.
  std::array<double, 3> gyro_bias_{};
  std::size_t gyro_calibration_samples_ = 0;  // samples the last calibrate_gyro_bias() read
  std::array<std::uint8_t, mpu6050::kDataBytes> previous_burst_{};
  int identical_bursts_ = 0;  // length of the current run of identical bursts
  Stats stats_;
};

}  // namespace ganglion::devices
