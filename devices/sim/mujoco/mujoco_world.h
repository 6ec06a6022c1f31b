// ganglion/devices/sim/mujoco/mujoco_world.h — one MuJoCo model and its data: load, step, read the IMU.
//
// Contract
//   MujocoWorld(path)  loads an MJCF file with mj_loadXML. A missing file, a malformed model or a model that
//                 lacks what the RaspClaws body needs throws ConfigError naming the file, with MuJoCo's own
//                 error text included. Needs: a free joint on body "torso"; for every leg servo of
//                 devices/raspclaws.h (kServoNames 0..11) a position actuator of that name on a hinge joint
//                 of that name; gyro "imu_gyro" and accelerometer "imu_accel" sensors; camera "front"
//                 (camera "chase" is optional). Owns mjModel and mjData (freed on destruction).
//   step()        one mj_step of timestep() seconds. NaN or divergence in the state is counted
//                 (numerical_warnings(), MuJoCo's d->warning counters summed) and the state is reset to the
//                 last keyframe-free initial pose, never thrown.
//   Actuators     set_servo_target(channel, rad) sets the position actuator's control; set_servo_limp
//                 zeroes its gain and bias (a servo without a PWM pulse gives no torque); set_servo_strength
//                 scales every leg actuator's torque limit (forcerange) from the model's own.
//   Readings      gyro() rad/s and accel() m/s² in the IMU site's axes (x forward, y left, z up; the
//                 accelerometer reads +9.81 on z standing level), torso position (m) and yaw (rad), tilt_deg()
//                 (angle between the torso's up axis and the world's z, which is the floor's normal),
//                 gravity_up_in_torso() (the direction against gravity, which a tilted floor turns away from z),
//                 joint_angle(channel) rad.
//   Not thread-safe; one world per simulation.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "devices/raspclaws.h"

namespace ganglion::devices::sim::mujoco {

inline constexpr int kLegServoCount = 12;  // channels 0..11; the camera servos are not modelled

class MujocoWorld {
 public:
  explicit MujocoWorld(const std::string& model_path);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  void step();
  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }
  std::chrono::nanoseconds timestep_ns() const;

  void set_servo_target(int channel, double radians);
  void set_servo_limp(int channel, bool limp);
  void set_servo_strength(double scale);
  double joint_angle(int channel) const;
  double control(int channel) const;

  std::array<double, 3> gyro() const;
  std::array<double, 3> accel() const;
  std::array<double, 3> torso_position() const;
  double torso_yaw() const;
  double tilt_deg() const;
  // The world's up axis in torso (and IMU) axes: the third row of the torso's rotation matrix.
  std::array<double, 3> up_in_torso() const;
  // The unit vector against gravity in torso axes (what an ideal attitude estimate gives).
  std::array<double, 3> gravity_up_in_torso() const;

  const mjModel& model() const { return *model_; }
  mjModel& model() { return *model_; }
  const mjData& data() const { return *data_; }
  mjData& data() { return *data_; }
  const std::string& path() const { return path_; }
  int camera_id(const char* name) const;
  std::uint64_t numerical_warnings() const { return numerical_warnings_; }

 private:
  std::string path_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  // Derived at load: ids by servo channel, sensor addresses, and each actuator's gain for un-limping.
  std::array<int, kLegServoCount> actuator_{};
  std::array<int, kLegServoCount> joint_qpos_{};
  std::array<double, kLegServoCount> gain_{};
  std::array<std::array<double, 2>, kLegServoCount> force_range_{};
  int torso_body_ = -1;
  int torso_qpos_ = -1;
  int gyro_adr_ = -1;
  int accel_adr_ = -1;
  std::uint64_t numerical_warnings_ = 0;
};

}  // namespace ganglion::devices::sim::mujoco
