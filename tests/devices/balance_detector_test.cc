#include "devices/balance_detector.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "runtime/types.h"

namespace ganglion::devices {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kPeriod = 0.01;  // the detector's default sample period
constexpr std::array<double, 3> kStill{0.0, 0.0, 0.0};

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// What the accelerometer reads at rest with the body pitched by `degrees` about its y axis.
std::array<double, 3> tilted(double degrees) {
  return {kGravity * std::sin(radians(degrees)), 0.0, kGravity * std::cos(radians(degrees))};
}

void feed(BalanceDetector& detector, const std::array<double, 3>& accel, int samples = 10,
          const std::array<double, 3>& gyro = kStill) {
  for (int i = 0; i < samples; ++i) detector.add_sample(gyro, accel);
}

// A body pitching at `rate` rad/s for `seconds`, sampled as the IMU would: the accelerometer reads the gravity of
// each instant, tilted(deg), and the gyro the rate that turns it so (−rate about y: turning the body about +y
// moves the world's up towards −x in body axes), so both sensors agree.
void pitch_at_rate(BalanceDetector& detector, double start_deg, double rate, double seconds) {
  const int samples = static_cast<int>(std::lround(seconds / kPeriod));
  for (int i = 1; i <= samples; ++i) {
    const double deg = start_deg + rate * i * kPeriod * 180.0 / std::numbers::pi;
    detector.add_sample({0.0, -rate, 0.0}, tilted(deg));
  }
}

TEST(AttitudeEstimatorTest, ResetAlignsUpWithTheMeasuredGravity) {
  AttitudeEstimator estimator;
  ASSERT_TRUE(estimator.reset(tilted(20)));
  EXPECT_NEAR(estimator.tilt_deg({0.0, 0.0, 1.0}), 20.0, 1e-9);
  EXPECT_NEAR(estimator.tilt_deg(tilted(20)), 0.0, 1e-6);
}

TEST(AttitudeEstimatorTest, IntegratesTheGyroExactly) {
  AttitudeParameters gyro_only;
  gyro_only.accel_gain = 0.0;
  AttitudeEstimator estimator(gyro_only);
  ASSERT_TRUE(estimator.reset(tilted(0)));
  // 0.5 rad/s about y for 0.4 s: 11.46 degrees.
  for (int i = 1; i <= 40; ++i) estimator.update({0.0, -0.5, 0.0}, tilted(0.5 * i * kPeriod * 180.0 / std::numbers::pi), kPeriod);
  EXPECT_NEAR(estimator.tilt_deg({0.0, 0.0, 1.0}), 0.2 * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(estimator.rate_rad_s(), 0.5, 1e-12);
}

TEST(AttitudeEstimatorTest, LinearAccelerationDoesNotTiltTheEstimate) {
  AttitudeEstimator estimator;
  ASSERT_TRUE(estimator.reset(tilted(0)));
  // A brisk forward jerk of 0.8 g with no rotation: the raw accelerometer direction swings by 38.7 degrees,
  // but |a| is 1.28 g, outside the ±0.25 g gate, so the estimate does not move.
  for (int i = 0; i < 20; ++i) estimator.update(kStill, {0.8 * kGravity, 0.0, kGravity}, kPeriod);
  EXPECT_NEAR(estimator.tilt_deg({0.0, 0.0, 1.0}), 0.0, 1e-6);
}

TEST(AttitudeEstimatorTest, ConvergesToAStaticTiltAtTheAccelerometerGain) {
  AttitudeParameters parameters;
  parameters.accel_gain = 2.0;
  AttitudeEstimator estimator(parameters);
  ASSERT_TRUE(estimator.reset(tilted(0)));
  // The sensor is 10 degrees off and still: the estimate closes the gap as exp(-gain·t).
  for (int i = 0; i < 50; ++i) estimator.update(kStill, tilted(10), kPeriod);
  const double expected = 10.0 * std::pow(1.0 - 2.0 * kPeriod, 50);  // the discrete step's exact decay, small angle
  EXPECT_NEAR(estimator.tilt_deg(tilted(10)), expected, 0.02);
  for (int i = 0; i < 1000; ++i) estimator.update(kStill, tilted(10), kPeriod);
  EXPECT_NEAR(estimator.tilt_deg(tilted(10)), 0.0, 1e-6);
}

TEST(AttitudeEstimatorTest, YawRateIsNotATippingRate) {
  AttitudeEstimator estimator;
  ASSERT_TRUE(estimator.reset(tilted(0)));
  estimator.update({0.0, 0.0, 1.5}, tilted(0), kPeriod);
  EXPECT_NEAR(estimator.rate_rad_s(), 0.0, 1e-12);
  EXPECT_NEAR(estimator.tilt_deg({0.0, 0.0, 1.0}), 0.0, 1e-6);  // acos near 1 turns rounding into 1e-7 degrees
}

TEST(AttitudeEstimatorTest, IgnoresAndCountsNonFiniteSamples) {
  AttitudeEstimator estimator;
  ASSERT_TRUE(estimator.reset(tilted(5)));
  estimator.update({std::nan(""), 0.0, 0.0}, tilted(5), kPeriod);
  estimator.update(kStill, {0.0, std::numeric_limits<double>::infinity(), 0.0}, kPeriod);
  EXPECT_EQ(estimator.rejected_samples(), 2u);
  EXPECT_NEAR(estimator.tilt_deg(tilted(5)), 0.0, 1e-6);
}

TEST(AttitudeEstimatorTest, FreeFallGivesNoStartingAttitude) {
  AttitudeEstimator estimator;
  EXPECT_FALSE(estimator.reset({0.0, 0.0, 0.1}));
  EXPECT_FALSE(estimator.initialised());
}

TEST(BalanceDetectorTest, StayingLevelKeepsBalance) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  feed(detector, tilted(0));
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_TRUE(verdict.valid);
  EXPECT_FALSE(verdict.balance_lost);
  EXPECT_NEAR(verdict.initial_deg, 0.0, 1e-6);
  EXPECT_NEAR(verdict.peak_deg, 0.0, 1e-6);
  EXPECT_NEAR(verdict.min_accel_m_s2, kGravity, 1e-9);
  EXPECT_NEAR(verdict.max_accel_m_s2, kGravity, 1e-9);
}

TEST(BalanceDetectorTest, TippingBeyondTheThresholdLosesBalance) {
  BalanceDetector detector;  // threshold 10 degrees
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  pitch_at_rate(detector, 0.0, 1.0, 0.25);  // 14.3 degrees
  const BalanceVerdict verdict = detector.end_movement();
  // Each accelerometer sample is the end of its interval, one sample ahead of the estimate it corrects: the
  // estimate leads by at most gain · rate · period per sample, 0.23 degrees over this tip.
  EXPECT_NEAR(verdict.final_deg, 0.25 * 180.0 / std::numbers::pi, 0.25);
  EXPECT_NEAR(verdict.peak_rate_rad_s, 1.0, 1e-12);
  EXPECT_TRUE(verdict.balance_lost);
}

TEST(BalanceDetectorTest, TippingByLessThanTheThresholdKeepsBalance) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  pitch_at_rate(detector, 0.0, 1.0, 0.15);  // 8.6 degrees
  EXPECT_FALSE(detector.end_movement().balance_lost);
}

TEST(BalanceDetectorTest, ATipSetBackOnItsFeetStillLostBalance) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  pitch_at_rate(detector, 0.0, 2.0, 0.15);                                 // up to 17.2 degrees
  pitch_at_rate(detector, 0.15 * 2.0 * 180.0 / std::numbers::pi, -2.0, 0.15);  // and back to level
  const BalanceVerdict verdict = detector.end_movement();
  // The one-sample lead of the accelerometer, as above, twice the rate: 0.3 degrees.
  EXPECT_NEAR(verdict.final_deg, 0.0, 0.4);
  EXPECT_NEAR(verdict.peak_deg, 0.3 * 180.0 / std::numbers::pi, 0.4);
  EXPECT_TRUE(verdict.balance_lost);
  BalanceParameters final_only;
  final_only.use_peak = false;
  BalanceDetector final_detector(final_only);
  feed(final_detector, tilted(0));
  ASSERT_TRUE(final_detector.set_reference_from_window());
  final_detector.begin_movement();
  pitch_at_rate(final_detector, 0.0, 2.0, 0.15);
  pitch_at_rate(final_detector, 0.15 * 2.0 * 180.0 / std::numbers::pi, -2.0, 0.15);
  EXPECT_FALSE(final_detector.end_movement().balance_lost);
}

TEST(BalanceDetectorTest, AJerkOfTheBodyIsNotALossOfBalance) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  // 0.8 g forward for 0.2 s, no rotation: an accelerometer-only tilt would read 38.7 degrees.
  feed(detector, {0.8 * kGravity, 0.0, kGravity}, 20);
  feed(detector, tilted(0), 10);
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_NEAR(verdict.peak_deg, 0.0, 1e-6);
  EXPECT_FALSE(verdict.balance_lost);
  EXPECT_NEAR(verdict.max_accel_m_s2, kGravity * std::sqrt(1.64), 1e-9);
}

TEST(BalanceDetectorTest, AFreeFallShowsAsTheSmallestAcceleration) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  feed(detector, {0.0, 0.0, 0.4}, 10);
  feed(detector, {0.0, 0.0, 26.0}, 1);
  feed(detector, tilted(0), 10);
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_NEAR(verdict.min_accel_m_s2, 0.4, 1e-12);
  EXPECT_NEAR(verdict.max_accel_m_s2, 26.0, 1e-12);
}

TEST(BalanceDetectorTest, TheThresholdIsAParameterAndCanBeCalibrated) {
  BalanceParameters parameters;
  parameters.threshold_deg = 3.0;
  BalanceDetector detector(parameters);
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  pitch_at_rate(detector, 0.0, 1.0, 0.07);  // 4.0 degrees
  EXPECT_TRUE(detector.end_movement().balance_lost);
  detector.set_threshold_deg(5.0);
  detector.begin_movement();
  pitch_at_rate(detector, 4.0, 0.0, 0.1);
  EXPECT_FALSE(detector.end_movement().balance_lost);
  EXPECT_THROW(detector.set_threshold_deg(0.0), ConfigError);
  EXPECT_EQ(detector.parameters().threshold_deg, 5.0);
}

TEST(BalanceDetectorTest, YawingDoesNotChangeTilt) {
  BalanceDetector detector;
  feed(detector, tilted(0));
  ASSERT_TRUE(detector.set_reference_from_window());
  detector.begin_movement();
  for (int i = 0; i < 100; ++i) detector.add_sample({0.0, 0.0, 1.57}, tilted(0));  // a quarter turn in 1 s
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_NEAR(verdict.peak_deg, 0.0, 1e-6);
  EXPECT_NEAR(verdict.peak_rate_rad_s, 0.0, 1e-12);
  EXPECT_FALSE(verdict.balance_lost);
}

TEST(BalanceDetectorTest, ReferenceFromTheWindowCancelsAMountingTilt) {
  BalanceDetector detector;
  feed(detector, tilted(7));  // the IMU board sits 7 degrees off level on a level robot
  ASSERT_TRUE(detector.set_reference_from_window());
  EXPECT_NEAR(detector.tilt_deg(), 0.0, 1e-6);
}

TEST(BalanceDetectorTest, WithoutSamplesTheVerdictIsInvalidAndKeepsBalance) {
  BalanceDetector detector;
  detector.begin_movement();
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_FALSE(verdict.valid);
  EXPECT_FALSE(verdict.balance_lost);
  EXPECT_TRUE(std::isnan(detector.tilt_deg()));
}

TEST(BalanceDetectorTest, FreeFallAtStartGivesNoTilt) {
  BalanceDetector detector;
  feed(detector, {0.0, 0.0, 0.1});
  EXPECT_TRUE(std::isnan(detector.tilt_deg()));
  EXPECT_FALSE(detector.set_reference_from_window());
}

TEST(BalanceDetectorTest, TakesTheGyroAndAccelOfSensorSampleEventsOnly) {
  BalanceDetector detector;
  runtime::Event event;
  event.kind = runtime::EventKind::kSensorSample;
  const std::array<double, 3> accel = tilted(30);
  event.value = {0.0, 0.0, 0.0, accel[0], accel[1], accel[2]};
  detector.add_event(event);
  event.kind = runtime::EventKind::kFault;
  event.value = {9.0, 9.0, 9.0, 0.0, 0.0, 9.8};
  detector.add_event(event);
  EXPECT_EQ(detector.samples_in_window(), 1u);
  EXPECT_NEAR(detector.tilt_deg(), 30.0, 1e-9);  // from the first sample's gravity, against the default up
}

TEST(BalanceDetectorTest, RejectsParametersThatCannotWork) {
  BalanceParameters no_threshold;
  no_threshold.threshold_deg = 0.0;
  EXPECT_THROW(BalanceDetector{no_threshold}, ConfigError);
  BalanceParameters no_window;
  no_window.window_samples = 0;
  EXPECT_THROW(BalanceDetector{no_window}, ConfigError);
  BalanceParameters no_up;
  no_up.reference_up = {0.0, 0.0, 0.0};
  EXPECT_THROW(BalanceDetector{no_up}, ConfigError);
  BalanceParameters no_period;
  no_period.sample_period_s = 0.0;
  EXPECT_THROW(BalanceDetector{no_period}, ConfigError);
  BalanceParameters bad_gate;
  bad_gate.attitude.accel_gate = 0.0;
  EXPECT_THROW(BalanceDetector{bad_gate}, ConfigError);
}

}  // namespace
}  // namespace ganglion::devices
