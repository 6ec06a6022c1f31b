#include "devices/robot_body.h"

#include <cmath>
#include <string>

namespace ganglion::devices {

void RobotBodyParameters::validate() const {
  pwm.validate();
  calibration.validate();
  step.validate();
  imu.validate();
  sampler.validate();
  balance.validate();
  if (settle_before_calibration < std::chrono::nanoseconds::zero()) {
    throw ConfigError("robot body", "settle_before_calibration", "must be >= 0");
  }
  if (!std::isfinite(stride_px)) throw ConfigError("robot body", "stride_px", "must be finite");
  if (!std::isfinite(report_per_degree) || report_per_degree <= 0.0) {
    throw ConfigError("robot body", "report_per_degree", "must be finite and > 0, got " + std::to_string(report_per_degree));
  }
}

void CalibrationParameters::validate() const {
  if (!(rest_seconds >= 0.1 && rest_seconds <= 60.0)) throw ConfigError("calibration", "rest_seconds", "must be in [0.1, 60] s");
  if (tripod_steps < 2 || tripod_steps > 100) throw ConfigError("calibration", "tripod_steps", "must be in 2..100");
  if (!(split > 0.0 && split < 1.0)) throw ConfigError("calibration", "split", "must be in (0, 1)");
  if (!(rest_gravity_tolerance > 0.0 && rest_gravity_tolerance < 1.0)) {
    throw ConfigError("calibration", "rest_gravity_tolerance", "must be in (0, 1)");
  }
  if (!(noise_margin >= 0.0 && noise_margin <= 100.0)) throw ConfigError("calibration", "noise_margin", "must be in [0, 100]");
  if (timeout <= std::chrono::seconds::zero()) throw ConfigError("calibration", "timeout", "must be > 0");
}

template class RobotBody<boost::asio::steady_timer>;

}  // namespace ganglion::devices
