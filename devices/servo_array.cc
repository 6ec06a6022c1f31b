#include "devices/servo_array.h"

#include <algorithm>
#include <cstdlib>

#include "runtime/check.h"

namespace ganglion::devices {

ServoArray::ServoArray(Pca9685& pwm, ServoArrayCalibration calibration, EventPort& port)
    : pwm_(pwm), calibration_(std::move(calibration)), port_(port) {
  calibration_.validate();
  pulse_.fill(kUnknownPulse);
  set_safe_stance_targets();
}

int ServoArray::checked(int channel) {
  if (channel < 0 || channel >= raspclaws::kServoCount) {
    runtime::invariant_failure("ServoArray", "channel out of range");
  }
  return channel;
}

int ServoArray::counts_for(int channel, int offset) const {
  const ServoCalibration& servo = calibration_.servos[checked(channel)];
  return std::clamp(servo.centre() + servo.direction * offset, servo.min_counts, servo.max_counts);
}

int ServoArray::clamp_counts(int channel, int counts) {
  const ServoCalibration& servo = calibration_.servos[checked(channel)];
  const int clamped = std::clamp(counts, servo.min_counts, servo.max_counts);
  if (clamped != counts) ++clamped_commands_;
  return clamped;
}

int ServoArray::set_target(int channel, int offset) {
  const ServoCalibration& servo = calibration_.servos[checked(channel)];
  return target_[channel] = clamp_counts(channel, servo.centre() + servo.direction * offset);
}

int ServoArray::set_target_counts(int channel, int counts) { return target_[checked(channel)] = clamp_counts(channel, counts); }

void ServoArray::set_leg_target(int leg_number, int swing_offset, int lift_offset) {
  const raspclaws::Leg* leg = raspclaws::leg(leg_number);
  if (leg == nullptr) runtime::invariant_failure("ServoArray::set_leg_target", "leg out of 1..6");
  set_target(leg->swing_channel, swing_offset);
  set_target(leg->lift_channel, lift_offset);
}

void ServoArray::set_safe_stance_targets() {
  for (int channel = 0; channel < raspclaws::kServoCount; ++channel) set_target(channel, 0);
}

DeviceStatus ServoArray::write(int channel, int counts) {
  DeviceStatus status = pwm_.set_pulse(channel, static_cast<std::uint16_t>(counts));
  if (!status.ok()) {
    port_.fault(status);
    return status;
  }
  pulse_[channel] = counts;
  return status;
}

ServoUpdate ServoArray::update() {
  ServoUpdate result;
  const int slew = calibration_.slew_counts_per_update;
  for (int channel = 0; channel < raspclaws::kServoCount; ++channel) {
    const int target = target_[channel];
    const int current = pulse_[channel];
    if (current == target) continue;
    int next = target;
    if (current != kUnknownPulse && slew > 0) next = current + std::clamp(target - current, -slew, slew);
    result.status = write(channel, next);
    if (!result.status.ok()) return result;
    ++result.writes;
  }
  result.settled = settled();
  return result;
}

DeviceStatus ServoArray::jump_to_targets() {
  for (int channel = 0; channel < raspclaws::kServoCount; ++channel) {
    if (DeviceStatus status = write(channel, target_[channel]); !status.ok()) return status;
  }
  return DeviceStatus::success();
}

DeviceStatus ServoArray::activate() {
  if (DeviceStatus status = pwm_.configure(); !status.ok()) {
    port_.fault(status);
    return status;
  }
  set_safe_stance_targets();
  return jump_to_targets();
}

DeviceStatus ServoArray::all_off() {
  DeviceStatus status = pwm_.all_off();
  if (!status.ok()) {
    port_.fault(status);
    return status;
  }
  pulse_.fill(kUnknownPulse);
  return status;
}

}  // namespace ganglion::devices
