// ganglion/devices/attitude_estimator.h — the robot's attitude from the MPU-6050's gyro and accelerometer.
//
// Contract
//   A nonlinear complementary filter on the unit quaternion (Mahony, Hamel and Pflimlin, "Nonlinear
//   complementary filters on the special orthogonal group", IEEE Trans. Automatic Control 53(5), 2008, the
//   "passive" filter with a proportional term only; gyro bias is removed upstream by ImuSampler's calibration).
//     reset(accel)         the attitude whose up axis is the measured specific force (at rest it points up),
//                          with zero yaw. Returns false, and leaves the filter unset, when |accel| < 1 m/s².
//     update(gyro, accel, dt)  integrates the gyro (rad/s, sensor axes) over dt seconds, and pulls the
//                          estimated up axis towards the accelerometer's with rate accel_gain (1/s). The pull is
//                          weighted by how close |accel| is to gravity: 1 at |accel| = g, falling linearly to 0
//                          at |accel| = g·(1 ± accel_gate). A body that is being shaken or that falls thus runs on
//                          its gyro alone, which is what keeps a step's linear acceleration out of the tilt.
//                          Before the first reset() the first update() resets from its accel.
//     up()                 the world's up axis in sensor axes (unit): what the accelerometer reads, normalised,
//                          for a sensor at rest.
//     tilt_deg(reference)  the angle between up() and `reference` (sensor axes, need not be unit), degrees.
//     rate_rad_s()         the last update's angular rate about the horizontal axes (rad/s): the gyro with its
//                          component about up() removed, so turning on the spot is not tipping.
//   Units: SI. Non-finite inputs are ignored and counted (rejected_samples()); the state then stays finite.
//   Parameters are validated at construction (ConfigError naming the field). No allocation, not thread-safe.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

namespace ganglion::devices {

struct AttitudeParameters {
  double accel_gain = 2.0;     // 1/s; the accelerometer's correction rate (a 0.5 s time constant)
  double accel_gate = 0.25;    // fraction of g; beyond ±gate·g from gravity the accelerometer gets no weight
  double gravity = 9.80665;    // m/s²

  void validate() const;  // throws ConfigError("attitude estimator", field, ...)
};

class AttitudeEstimator {
 public:
  explicit AttitudeEstimator(AttitudeParameters parameters = {});

  bool reset(const std::array<double, 3>& accel_m_s2);
  void update(const std::array<double, 3>& gyro_rad_s, const std::array<double, 3>& accel_m_s2, double dt_s);

  bool initialised() const { return initialised_; }
  // Sensor-to-world rotation (world z up).
  const Eigen::Quaterniond& attitude() const { return attitude_; }
  std::array<double, 3> up() const;
  double tilt_deg(const std::array<double, 3>& reference) const;
  double rate_rad_s() const { return rate_rad_s_; }
  std::uint64_t rejected_samples() const { return rejected_samples_; }
  const AttitudeParameters& parameters() const { return parameters_; }

 private:
  // Parameters.
  AttitudeParameters parameters_;
  // State.
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();
  bool initialised_ = false;
  double rate_rad_s_ = 0.0;
  std::uint64_t rejected_samples_ = 0;
};

}  // namespace ganglion::devices
