// ganglion/devices/sim/mujoco/raspclaws_plant.h — the RaspClaws hardware below the I²C bus, in MuJoCo.
//
// Contract
//   Connects the register models on the in-process bus to the physics, and owns simulated time:
//     PCA9685 → servos  the PCA9685 model's channel observer gives each leg channel's pulse width. A servo
//                turns it into an angle: (pulse_us − centre_us) / us_per_degree, clamped to ±max_angle
//                (defaults: 300 counts at 50 Hz = 1464.8 µs centre, 2.33 counts per degree = 11.38 µs per
//                degree: devices/servo_calibration.h, docs/hardware.md). No pulse (full off, asleep, halted
//                for RESTART) means a limp servo: the actuator gives no torque.
//                The servo moves its set point toward that angle at most speed_rad_s (SG90: 0.1 s per 60° =
//                10.47 rad/s); the position actuator (kp, forcerange in the MJCF) follows it with the stall
//                torque as its limit. Camera servos (12, 13) are accepted and ignored.
//     physics → MPU-6050  at the rate the driver configured (Mpu6050Model::sample_rate_hz(), read each
//                sample) the model's state is set from MuJoCo's gyro and accelerometer, plus white noise of
//                the datasheet's density over the DLPF bandwidth (gyro σ 0.00056 rad/s, accel σ 0.026 m/s²,
//                counter-based: keyed by (seed, axis, sample number)) and any constant bias, under the bus's
//                hold(). The noise also keeps the driver's stuck-sensor check meaningful.
//     strength   torque_scale × the MJCF's stall torque; with battery_sag, torque and speed fall linearly over
//                battery_sag_seconds of simulated time (a discharging pack), then hold.
//   step()       one physics step: servo set points, mj_step, time, IMU sample if due.
//   time()       the SimTime the body binds for its asio timers (sim_clock.h).
//   The observer runs inside bus transactions and only stores the pulses; physics reads them at the next step.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

#include "devices/in_process_i2c_bus.h"
#include "devices/mpu6050_model.h"
#include "devices/pca9685_model.h"
#include "devices/sim/mujoco/mujoco_world.h"
#include "devices/sim/mujoco/sim_clock.h"

namespace ganglion::devices::sim::mujoco {

struct ServoModelParameters {
  double centre_us = 300.0 * 20000.0 / 4096.0;         // pulse of the centre position, µs
  double us_per_degree = 2.33 * 20000.0 / 4096.0;      // µs of pulse per degree of rotation
  double max_angle_rad = 1.57;                          // mechanical stop, either side
  double speed_rad_s = (60.0 / 0.1) * 3.14159265358979 / 180.0;  // SG90 no-load speed
  double torque_scale = 1.0;   // × the MJCF's stall torque (forcerange)
  double battery_sag = 0.0;    // fraction of torque and speed lost by battery_sag_seconds, linearly, then held
  double battery_sag_seconds = 600.0;
};

struct ImuNoiseParameters {
  double gyro_sigma_rad_s = 0.00056;
  double accel_sigma_m_s2 = 0.026;
  std::uint64_t seed = 1;
  std::array<double, 3> gyro_bias_rad_s{};  // constant offsets added to every sample
  std::array<double, 3> accel_bias_m_s2{};
};

class RaspClawsPlant {
 public:
  // Attaches the PCA9685 model's observer; the models and bus must outlive the plant.
  RaspClawsPlant(MujocoWorld& world, InProcessI2cBus& bus, Pca9685Model& pwm, Mpu6050Model& imu,
                 ServoModelParameters servo = {}, ImuNoiseParameters noise = {});
  RaspClawsPlant(const RaspClawsPlant&) = delete;
  RaspClawsPlant& operator=(const RaspClawsPlant&) = delete;

  void step();
  // Steps until time() ≥ t.
  void run_until(std::chrono::nanoseconds t);

  const SimTime& time() const { return time_; }
  MujocoWorld& world() { return world_; }
  const MujocoWorld& world() const { return world_; }

  // Servo state by channel: the angle its pulse asks for, its set point now, whether it is limp.
  double commanded_angle(int channel) const { return commanded_[channel]; }
  double set_point(int channel) const { return set_point_[channel]; }
  bool limp(int channel) const { return limp_[channel]; }
  std::uint64_t imu_samples() const { return imu_samples_; }

  double angle_for_pulse_us(double pulse_us) const;
  // Servo strength now: 1 − battery_sag · min(1, t / battery_sag_seconds).
  double strength() const;

  struct State {
    std::array<double, kLegServoCount> commanded{};
    std::array<double, kLegServoCount> set_point{};
    std::array<bool, kLegServoCount> limp{};
    std::int64_t time_ns = 0;
    std::int64_t next_sample_ns = 0;
    std::uint64_t imu_samples = 0;
  };
  State state() const;

 private:
  void on_channel(int channel, double pulse_us);
  void sample_imu();

  // Parameters.
  MujocoWorld& world_;
  InProcessI2cBus& bus_;
  Pca9685Model& pwm_;
  Mpu6050Model& imu_;
  ServoModelParameters servo_;
  ImuNoiseParameters noise_;
  // State.
  SimTime time_;
  std::array<double, kLegServoCount> commanded_{};
  std::array<double, kLegServoCount> set_point_{};
  std::array<bool, kLegServoCount> limp_{};
  std::chrono::nanoseconds next_sample_{0};
  std::uint64_t imu_samples_ = 0;
  double applied_torque_scale_ = 1.0;
};

}  // namespace ganglion::devices::sim::mujoco
