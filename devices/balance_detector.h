// ganglion/devices/balance_detector.h — "was balance lost during the movement?", Algorithm 2 of the paper.
//
// Contract
//   The paper (Lele et al., Algorithm 2) reads the gyro before and after a movement and says balance was
//   lost when G_final − G_initial > G_thresh. ganglion defines G as the body's tilt: the angle in degrees
//   between the world's up axis, as the attitude estimator (attitude_estimator.h) fuses it from the gyro and
//   the accelerometer, and the body's up axis at rest (reference_up, sensor axes). Tilt ignores yaw, so turning
//   is not falling, and the estimator keeps a step's linear acceleration out of it: the raw accelerometer's
//   direction during a brisk step swings by as much as a real tip does. docs/hardware.md ("Balance detection")
//   gives the reasons and the defaults.
//     add_sample(gyro, accel)  feed every sample (kSensorSample: value[0..2] gyro rad/s with its bias removed,
//                         value[3..5] accel m/s²), one per sample_period_s. The estimator integrates it; the
//                         last window_samples accel vectors are kept in a fixed ring for the reference (no
//                         allocation after construction). While a movement runs, the largest tilt and the
//                         largest tipping rate (the gyro about the horizontal axes) are kept.
//     tilt_deg()          G now; NaN before the first sample with a usable accelerometer (|a| ≥ 1 m/s²).
//     rate_rad_s()        the last sample's tipping rate.
//     set_reference_from_window()  at rest, standing level: reference_up := the window's mean accel, and the
//                         estimator restarts from it, so tilt_deg() is 0 there. False (nothing changed) without a
//                         usable window.
//     begin_movement()    G_initial := tilt_deg(); the peak starts there.
//     end_movement()      G_final := tilt_deg(); G_peak := the largest tilt since begin_movement(). Balance is
//                         lost when G − G_initial > threshold_deg, with G = G_peak (use_peak, the default: a body
//                         that tips and is set back on its feet by the lowering legs still lost its balance) or
//                         G_final. The verdict is valid only when the tilts are numbers; an invalid verdict says
//                         balance kept.
//   Parameters are validated at construction (ConfigError names the field). Not thread-safe: feed it from the
//   thread that handles the sensor events.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "devices/attitude_estimator.h"
#include "runtime/ingress.h"

namespace ganglion::devices {

struct BalanceParameters {
  double threshold_deg = 10.0;                        // G_thresh
  bool use_peak = true;                               // G = the largest tilt during the movement
  std::size_t window_samples = 10;                    // accel samples averaged for the reference (0.1 s at 100 Hz)
  std::array<double, 3> reference_up{0.0, 0.0, 1.0};  // body up axis in sensor axes (need not be unit)
  double sample_period_s = 0.01;                      // time between samples: the IMU sampler's period
  AttitudeParameters attitude{};

  void validate() const;  // throws ConfigError("balance detector", field, ...)
};

struct BalanceVerdict {
  double initial_deg = 0.0;      // G_initial
  double final_deg = 0.0;        // G_final
  double peak_deg = 0.0;         // largest tilt during the movement
  double peak_rate_rad_s = 0.0;  // largest tipping rate during the movement
  double min_accel_m_s2 = 0.0;   // smallest |accel| during the movement (a drop reads near 0)
  double max_accel_m_s2 = 0.0;   // largest |accel| during the movement (an impact reads several g)
  bool valid = false;            // the tilts were measured
  bool balance_lost = false;
};

class BalanceDetector {
 public:
  explicit BalanceDetector(BalanceParameters parameters = {});

  void add_sample(const std::array<double, 3>& gyro_rad_s, const std::array<double, 3>& accel_m_s2);
  // A kSensorSample event; other kinds are ignored.
  void add_event(const runtime::Event& event);
  bool set_reference_from_window();
  // Sets G_thresh (self-calibration); ConfigError as validate() when out of range.
  void set_threshold_deg(double threshold_deg);

  double tilt_deg() const;
  double rate_rad_s() const { return estimator_.rate_rad_s(); }
  void begin_movement();
  BalanceVerdict end_movement();
  bool moving() const { return moving_; }

  // The angle between two vectors in degrees; NaN if either is shorter than `minimum_norm`.
  static double angle_deg(const std::array<double, 3>& a, const std::array<double, 3>& b, double minimum_norm = 1e-9);

  const BalanceParameters& parameters() const { return parameters_; }
  const AttitudeEstimator& estimator() const { return estimator_; }
  std::size_t samples_in_window() const { return count_; }

 private:
  std::array<double, 3> window_mean() const;

  // Parameters.
  BalanceParameters parameters_;
  // State: the estimator; a ring of the last window_samples accel vectors (sized at construction); the
  // movement's G_initial and peaks.
  AttitudeEstimator estimator_;
  std::vector<std::array<double, 3>> ring_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  bool moving_ = false;
  double initial_deg_ = 0.0;
  double peak_deg_ = 0.0;
  double peak_rate_ = 0.0;
  double min_accel_ = 0.0;
  double max_accel_ = 0.0;
};

}  // namespace ganglion::devices
