#include "devices/attitude_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "runtime/types.h"

namespace ganglion::devices {
namespace {

constexpr double kMinimumSpecificForce = 1.0;  // m/s²: below this the accelerometer gives no up direction

Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

bool finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

void AttitudeParameters::validate() const {
  if (!(accel_gain >= 0.0 && accel_gain <= 100.0)) {
    throw ConfigError("attitude estimator", "accel_gain", "must be in [0, 100] 1/s");
  }
  if (!(accel_gate > 0.0 && accel_gate <= 1.0)) {
    throw ConfigError("attitude estimator", "accel_gate", "must be in (0, 1] (a fraction of g)");
  }
  if (!(gravity > 1.0 && gravity < 100.0)) throw ConfigError("attitude estimator", "gravity", "must be in (1, 100) m/s²");
}

AttitudeEstimator::AttitudeEstimator(AttitudeParameters parameters) : parameters_(parameters) {
  parameters_.validate();
}

bool AttitudeEstimator::reset(const std::array<double, 3>& accel_m_s2) {
  const Eigen::Vector3d a = vec(accel_m_s2);
  if (!finite(accel_m_s2) || !(a.norm() >= kMinimumSpecificForce)) return false;
  attitude_ = Eigen::Quaterniond::FromTwoVectors(a, Eigen::Vector3d::UnitZ());
  initialised_ = true;
  rate_rad_s_ = 0.0;
  return true;
}

void AttitudeEstimator::update(const std::array<double, 3>& gyro_rad_s, const std::array<double, 3>& accel_m_s2,
                               double dt_s) {
  if (!finite(gyro_rad_s) || !finite(accel_m_s2) || !(dt_s >= 0.0 && dt_s < 1.0)) {
    ++rejected_samples_;
    return;
  }
  if (!initialised_ && !reset(accel_m_s2)) return;
  const Eigen::Vector3d gyro = vec(gyro_rad_s);
  const Eigen::Vector3d accel = vec(accel_m_s2);
  const Eigen::Vector3d up_estimate = attitude_.conjugate() * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d omega = gyro;
  const double magnitude = accel.norm();
  const double weight =
      std::clamp(1.0 - std::abs(magnitude - parameters_.gravity) / (parameters_.accel_gate * parameters_.gravity), 0.0, 1.0);
  if (weight > 0.0 && magnitude >= kMinimumSpecificForce) {
    // Mahony's correction: the measured up crossed with the estimated one turns the estimate towards it.
    omega += parameters_.accel_gain * weight * (accel / magnitude).cross(up_estimate);
  }
  const double angle = omega.norm() * dt_s;
  if (angle > 0.0) {
    attitude_ = (attitude_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega.normalized()))).normalized();
  }
  rate_rad_s_ = (gyro - gyro.dot(up_estimate) * up_estimate).norm();
}

std::array<double, 3> AttitudeEstimator::up() const {
  const Eigen::Vector3d u = attitude_.conjugate() * Eigen::Vector3d::UnitZ();
  return {u.x(), u.y(), u.z()};
}

double AttitudeEstimator::tilt_deg(const std::array<double, 3>& reference) const {
  const Eigen::Vector3d r = vec(reference);
  if (!(r.norm() > 1e-9)) return std::nan("");
  const Eigen::Vector3d u = attitude_.conjugate() * Eigen::Vector3d::UnitZ();
  const double cosine = std::clamp(u.dot(r.normalized()), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

}  // namespace ganglion::devices
