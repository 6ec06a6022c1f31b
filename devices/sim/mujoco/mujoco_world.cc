#include "devices/sim/mujoco/mujoco_world.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "runtime/types.h"

namespace ganglion::devices::sim::mujoco {
namespace {

int require_id(const mjModel* m, int type, const std::string& name, const std::string& path, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw ConfigError("MuJoCo model '" + path + "'", what, "the model has no " + std::string(what) + " named '" + name + "'");
  return id;
}

int require_sensor(const mjModel* m, const char* name, int type, const std::string& path) {
  const int id = require_id(m, mjOBJ_SENSOR, name, path, "sensor");
  if (m->sensor_type[id] != type || m->sensor_dim[id] != 3) {
    throw ConfigError("MuJoCo model '" + path + "'", "sensor", std::string("sensor '") + name + "' has the wrong type");
  }
  return m->sensor_adr[id];
}

}  // namespace

MujocoWorld::MujocoWorld(const std::string& model_path) : path_(model_path) {
  const std::string where = "MuJoCo model '" + path_ + "'";
  if (!std::filesystem::is_regular_file(path_)) throw ConfigError(where, "path", "no such file");
  char error[1024] = "";
  model_ = mj_loadXML(path_.c_str(), nullptr, error, sizeof error);
  if (model_ == nullptr) throw ConfigError(where, "mjcf", std::string("MuJoCo could not load it: ") + error);
  data_ = mj_makeData(model_);
  try {
    torso_body_ = require_id(model_, mjOBJ_BODY, "torso", path_, "body");
    const int root = model_->body_jntadr[torso_body_];
    if (root < 0 || model_->jnt_type[root] != mjJNT_FREE) {
      throw ConfigError(where, "torso", "body 'torso' must have a free joint first");
    }
    torso_qpos_ = model_->jnt_qposadr[root];
    for (int c = 0; c < kLegServoCount; ++c) {
      const std::string name(raspclaws::kServoNames[c]);
      actuator_[c] = require_id(model_, mjOBJ_ACTUATOR, name, path_, "actuator");
      const int joint = require_id(model_, mjOBJ_JOINT, name, path_, "joint");
      if (model_->jnt_type[joint] != mjJNT_HINGE) throw ConfigError(where, "joint", "joint '" + name + "' must be a hinge");
      if (model_->actuator_trntype[actuator_[c]] != mjTRN_JOINT || model_->actuator_trnid[2 * actuator_[c]] != joint) {
        throw ConfigError(where, "actuator", "actuator '" + name + "' must drive joint '" + name + "'");
      }
      if (model_->actuator_biastype[actuator_[c]] != mjBIAS_AFFINE) {
        throw ConfigError(where, "actuator", "actuator '" + name + "' must be a position actuator");
      }
      joint_qpos_[c] = model_->jnt_qposadr[joint];
      gain_[c] = model_->actuator_gainprm[actuator_[c] * mjNGAIN];
      force_range_[c] = {model_->actuator_forcerange[2 * actuator_[c]], model_->actuator_forcerange[2 * actuator_[c] + 1]};
    }
    gyro_adr_ = require_sensor(model_, "imu_gyro", mjSENS_GYRO, path_);
    accel_adr_ = require_sensor(model_, "imu_accel", mjSENS_ACCELEROMETER, path_);
    require_id(model_, mjOBJ_CAMERA, "front", path_, "camera");
  } catch (...) {
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
  mj_forward(model_, data_);
}

MujocoWorld::~MujocoWorld() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

std::chrono::nanoseconds MujocoWorld::timestep_ns() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(model_->opt.timestep * 1e9)));
}

void MujocoWorld::step() {
  mj_step(model_, data_);
  std::uint64_t warnings = 0;
  for (int i = 0; i < mjNWARNING; ++i) warnings += static_cast<std::uint64_t>(data_->warning[i].number);
  numerical_warnings_ = warnings;
}

void MujocoWorld::set_servo_target(int channel, double radians) { data_->ctrl[actuator_.at(channel)] = radians; }

void MujocoWorld::set_servo_limp(int channel, bool limp) {
  const int a = actuator_.at(channel);
  const double kp = limp ? 0.0 : gain_[channel];
  model_->actuator_gainprm[a * mjNGAIN] = kp;
  model_->actuator_biasprm[a * mjNBIAS + 1] = -kp;
}

void MujocoWorld::set_servo_strength(double scale) {
  for (int c = 0; c < kLegServoCount; ++c) {
    model_->actuator_forcerange[2 * actuator_[c]] = scale * force_range_[c][0];
    model_->actuator_forcerange[2 * actuator_[c] + 1] = scale * force_range_[c][1];
  }
}

double MujocoWorld::joint_angle(int channel) const { return data_->qpos[joint_qpos_.at(channel)]; }
double MujocoWorld::control(int channel) const { return data_->ctrl[actuator_.at(channel)]; }

std::array<double, 3> MujocoWorld::gyro() const {
  return {data_->sensordata[gyro_adr_], data_->sensordata[gyro_adr_ + 1], data_->sensordata[gyro_adr_ + 2]};
}

std::array<double, 3> MujocoWorld::accel() const {
  return {data_->sensordata[accel_adr_], data_->sensordata[accel_adr_ + 1], data_->sensordata[accel_adr_ + 2]};
}

std::array<double, 3> MujocoWorld::torso_position() const {
  const double* p = data_->qpos + torso_qpos_;
  return {p[0], p[1], p[2]};
}

double MujocoWorld::torso_yaw() const {
  const double* q = data_->qpos + torso_qpos_ + 3;  // w x y z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

double MujocoWorld::tilt_deg() const {
  // z component of the torso's up axis in world frame: element (2,2) of its rotation matrix.
  const double up_z = data_->xmat[9 * torso_body_ + 8];
  return std::acos(std::clamp(up_z, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

std::array<double, 3> MujocoWorld::up_in_torso() const {
  const double* r = data_->xmat + 9 * torso_body_;
  return {r[6], r[7], r[8]};
}

std::array<double, 3> MujocoWorld::gravity_up_in_torso() const {
  const double* g = model_->opt.gravity;
  const double norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(norm > 0.0)) return up_in_torso();
  const double* r = data_->xmat + 9 * torso_body_;  // torso → world, row-major: torso axes = Rᵀ · v
  std::array<double, 3> up{};
  for (int i = 0; i < 3; ++i) up[i] = -(r[i] * g[0] + r[3 + i] * g[1] + r[6 + i] * g[2]) / norm;
  return up;
}

int MujocoWorld::camera_id(const char* name) const { return mj_name2id(model_, mjOBJ_CAMERA, name); }

}  // namespace ganglion::devices::sim::mujoco
