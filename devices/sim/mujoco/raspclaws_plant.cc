#include "devices/sim/mujoco/raspclaws_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "devices/sim/noise.h"

namespace ganglion::devices::sim::mujoco {

RaspClawsPlant::RaspClawsPlant(MujocoWorld& world, InProcessI2cBus& bus, Pca9685Model& pwm, Mpu6050Model& imu,
                               ServoModelParameters servo, ImuNoiseParameters noise)
    : world_(world), bus_(bus), pwm_(pwm), imu_(imu), servo_(servo), noise_(noise) {
  limp_.fill(true);
  for (int c = 0; c < kLegServoCount; ++c) {
    commanded_[c] = set_point_[c] = world_.joint_angle(c);
    world_.set_servo_limp(c, true);
  }
  applied_torque_scale_ = servo_.torque_scale;
  world_.set_servo_strength(applied_torque_scale_);
  time_.reset(std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(world_.time() * 1e9))));
  pwm_.set_observer([this](int channel, const Pca9685ChannelOutput& output) {
    if (channel >= kLegServoCount) return;
    on_channel(channel, output.high_counts() > 0 && !output.full_on ? pwm_.pulse_width_us(channel) : 0.0);
  });
}

double RaspClawsPlant::angle_for_pulse_us(double pulse_us) const {
  const double degrees = (pulse_us - servo_.centre_us) / servo_.us_per_degree;
  return std::clamp(degrees * std::numbers::pi / 180.0, -servo_.max_angle_rad, servo_.max_angle_rad);
}

void RaspClawsPlant::on_channel(int channel, double pulse_us) {
  if (pulse_us <= 0.0) {
    limp_[channel] = true;
    return;
  }
  if (limp_[channel]) set_point_[channel] = world_.joint_angle(channel);  // a servo starts from where it is
  limp_[channel] = false;
  commanded_[channel] = angle_for_pulse_us(pulse_us);
}

double RaspClawsPlant::strength() const {
  if (servo_.battery_sag == 0.0) return 1.0;
  const double t = std::chrono::duration<double>(time_.now()).count();
  return 1.0 - servo_.battery_sag * std::clamp(t / servo_.battery_sag_seconds, 0.0, 1.0);
}

void RaspClawsPlant::step() {
  const double strength = this->strength();
  if (servo_.torque_scale * strength != applied_torque_scale_) {
    applied_torque_scale_ = servo_.torque_scale * strength;
    world_.set_servo_strength(applied_torque_scale_);
  }
  const double max_move = servo_.speed_rad_s * strength * world_.timestep();
  for (int c = 0; c < kLegServoCount; ++c) {
    world_.set_servo_limp(c, limp_[c]);
    if (limp_[c]) continue;
    set_point_[c] += std::clamp(commanded_[c] - set_point_[c], -max_move, max_move);
    world_.set_servo_target(c, set_point_[c]);
  }
  world_.step();
  time_.advance_to(std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(world_.time() * 1e9))));
  if (time_.now() >= next_sample_) sample_imu();
}

void RaspClawsPlant::run_until(std::chrono::nanoseconds t) {
  while (time_.now() < t) step();
}

void RaspClawsPlant::sample_imu() {
  const auto lock = bus_.hold();
  const double rate = imu_.sample_rate_hz();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(1e9 / (rate > 0 ? rate : 1000.0))));
  while (next_sample_ <= time_.now()) next_sample_ += period;
  ImuPhysicalState state;
  const auto gyro = world_.gyro();
  const auto accel = world_.accel();
  const auto n = static_cast<std::int64_t>(imu_samples_);
  for (int axis = 0; axis < 3; ++axis) {
    state.gyro_rad_s[axis] =
        gyro[axis] + noise_.gyro_bias_rad_s[axis] + gaussian_noise(noise_.seed, 10 + axis, n, noise_.gyro_sigma_rad_s);
    state.accel_m_s2[axis] =
        accel[axis] + noise_.accel_bias_m_s2[axis] + gaussian_noise(noise_.seed, 20 + axis, n, noise_.accel_sigma_m_s2);
  }
  imu_.set_state(state);
  ++imu_samples_;
}

RaspClawsPlant::State RaspClawsPlant::state() const {
  return {commanded_, set_point_, limp_, time_.now().count(), next_sample_.count(), imu_samples_};
}

}  // namespace ganglion::devices::sim::mujoco
