#include "devices/balance_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "runtime/types.h"

namespace ganglion::devices {
namespace {

constexpr double kMinimumGravity = 1.0;  // m/s²: below this the mean gives no gravity direction

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

void BalanceParameters::validate() const {
  if (!(threshold_deg > 0) || threshold_deg >= 180) {
    throw ConfigError("balance detector", "threshold_deg", "must be in (0, 180) degrees, got " + std::to_string(threshold_deg));
  }
  if (window_samples == 0 || window_samples > 100000) {
    throw ConfigError("balance detector", "window_samples", "must be in 1..100000");
  }
  if (!(norm(reference_up) > 1e-9) || !std::isfinite(norm(reference_up))) {
    throw ConfigError("balance detector", "reference_up", "must be a nonzero finite vector");
  }
  if (!(sample_period_s > 0.0 && sample_period_s < 1.0)) {
    throw ConfigError("balance detector", "sample_period_s", "must be in (0, 1) s");
  }
  attitude.validate();
}

BalanceDetector::BalanceDetector(BalanceParameters parameters)
    : parameters_(parameters), estimator_((parameters.validate(), parameters.attitude)) {
  ring_.resize(parameters_.window_samples);
}

void BalanceDetector::add_sample(const std::array<double, 3>& gyro_rad_s, const std::array<double, 3>& accel_m_s2) {
  estimator_.update(gyro_rad_s, accel_m_s2, parameters_.sample_period_s);
  ring_[next_] = accel_m_s2;
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
  if (moving_) {
    const double tilt = tilt_deg();
    if (std::isfinite(tilt)) peak_deg_ = std::isfinite(peak_deg_) ? std::max(peak_deg_, tilt) : tilt;
    peak_rate_ = std::max(peak_rate_, estimator_.rate_rad_s());
    const double magnitude = norm(accel_m_s2);
    if (std::isfinite(magnitude)) {
      min_accel_ = std::min(min_accel_, magnitude);
      max_accel_ = std::max(max_accel_, magnitude);
    }
  }
}

void BalanceDetector::add_event(const runtime::Event& event) {
  if (event.kind != runtime::EventKind::kSensorSample) return;
  add_sample({event.value[0], event.value[1], event.value[2]}, {event.value[3], event.value[4], event.value[5]});
}

std::array<double, 3> BalanceDetector::window_mean() const {
  std::array<double, 3> mean{};
  for (std::size_t i = 0; i < count_; ++i) {
    for (int axis = 0; axis < 3; ++axis) mean[axis] += ring_[i][axis];
  }
  for (double& component : mean) component /= static_cast<double>(count_);
  return mean;
}

bool BalanceDetector::set_reference_from_window() {
  if (count_ == 0) return false;
  const std::array<double, 3> mean = window_mean();
  if (!(norm(mean) >= kMinimumGravity) || !estimator_.reset(mean)) return false;
  parameters_.reference_up = mean;
  return true;
}

void BalanceDetector::set_threshold_deg(double threshold_deg) {
  BalanceParameters p = parameters_;
  p.threshold_deg = threshold_deg;
  p.validate();
  parameters_ = p;
}

double BalanceDetector::angle_deg(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                  double minimum_norm) {
  const double na = norm(a);
  const double nb = norm(b);
  if (!(na >= minimum_norm) || !(nb >= minimum_norm)) return std::nan("");
  const double cosine = std::clamp((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (na * nb), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

double BalanceDetector::tilt_deg() const {
  if (!estimator_.initialised()) return std::nan("");
  return estimator_.tilt_deg(parameters_.reference_up);
}

void BalanceDetector::begin_movement() {
  initial_deg_ = tilt_deg();
  peak_deg_ = initial_deg_;
  peak_rate_ = estimator_.rate_rad_s();
  min_accel_ = std::numeric_limits<double>::infinity();
  max_accel_ = 0.0;
  moving_ = true;
}

BalanceVerdict BalanceDetector::end_movement() {
  moving_ = false;
  BalanceVerdict verdict;
  verdict.initial_deg = initial_deg_;
  verdict.final_deg = tilt_deg();
  verdict.peak_deg = std::isfinite(peak_deg_) && std::isfinite(verdict.final_deg) ? std::max(peak_deg_, verdict.final_deg)
                                                                                  : verdict.final_deg;
  verdict.peak_rate_rad_s = peak_rate_;
  verdict.min_accel_m_s2 = std::isfinite(min_accel_) ? min_accel_ : 0.0;
  verdict.max_accel_m_s2 = max_accel_;
  verdict.valid = std::isfinite(verdict.initial_deg) && std::isfinite(verdict.final_deg);
  const double g = parameters_.use_peak ? verdict.peak_deg : verdict.final_deg;
  verdict.balance_lost = verdict.valid && g - verdict.initial_deg > parameters_.threshold_deg;
  return verdict;
}

}  // namespace ganglion::devices
