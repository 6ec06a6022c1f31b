// Tests of --randomize (devices/sim/mujoco/randomization.h): the draws, their ranges and determinism, and that
// a randomised body carries them into the physics, the servos, the IMU and the camera.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <opencv2/core.hpp>

#include "devices/sim/mujoco/mujoco_body.h"
#include "devices/sim/mujoco/randomization.h"
#include "devices/sim/mujoco/reference_gaits.h"
#include "runtime/ingress.h"
#include "runtime/types.h"

namespace ganglion::devices::sim::mujoco {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool same_draws(const BodyDraws& a, const BodyDraws& b) {
  return a.factors == b.factors && a.torso_mass_scale == b.torso_mass_scale && a.leg_mass_scale == b.leg_mass_scale &&
         a.friction == b.friction && a.servo_torque_scale == b.servo_torque_scale &&
         a.servo_speed_scale == b.servo_speed_scale && a.imu_noise_scale == b.imu_noise_scale &&
         a.gyro_bias_rad_s == b.gyro_bias_rad_s && a.accel_bias_m_s2 == b.accel_bias_m_s2 &&
         a.camera_noise_sigma == b.camera_noise_sigma && a.camera_blur_sigma_px == b.camera_blur_sigma_px &&
         a.floor_tilt_deg == b.floor_tilt_deg && a.floor_tilt_azimuth_deg == b.floor_tilt_azimuth_deg &&
         a.battery_sag == b.battery_sag;
}

TEST(Randomization, FactorNamesParseAndPrintBack) {
  EXPECT_EQ(parse_randomize_factors("all"), kAllRandomFactors);
  EXPECT_EQ(parse_randomize_factors("none"), 0u);
  EXPECT_EQ(parse_randomize_factors("mass"), static_cast<std::uint32_t>(RandomFactor::kMass));
  const std::uint32_t two = parse_randomize_factors("battery,friction");
  EXPECT_EQ(two, static_cast<std::uint32_t>(RandomFactor::kBattery) | static_cast<std::uint32_t>(RandomFactor::kFriction));
  EXPECT_EQ(randomize_factors_text(two), "friction,battery");
  EXPECT_EQ(randomize_factors_text(kAllRandomFactors), "all");
  EXPECT_EQ(randomize_factors_text(0), "none");
  EXPECT_EQ(parse_randomize_factors("mass,friction,servo,imu,camera,floor,battery"), kAllRandomFactors);
}

TEST(Randomization, AnUnknownFactorIsAConfigErrorNamingItAndTheKnownOnes) {
  try {
    parse_randomize_factors("mass,gravity");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gravity"), std::string::npos) << what;
    EXPECT_NE(what.find("known: all, none, mass, friction, servo, imu, camera, floor, battery"), std::string::npos) << what;
  }
  EXPECT_THROW(parse_randomize_factors(""), ConfigError);
  EXPECT_THROW(parse_randomize_factors("mass,"), ConfigError);
}

TEST(Randomization, EveryDrawLiesInItsRangeForAThousandSeeds) {
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    const BodyDraws d = draw_randomization(kAllRandomFactors, seed);
    ASSERT_EQ(d.factors, kAllRandomFactors);
    EXPECT_GE(d.torso_mass_scale, 0.8);
    EXPECT_LT(d.torso_mass_scale, 1.2);
    EXPECT_GE(d.leg_mass_scale, 0.8);
    EXPECT_LT(d.leg_mass_scale, 1.2);
    EXPECT_GE(d.friction, 0.5);
    EXPECT_LT(d.friction, 1.2);
    EXPECT_GE(d.servo_torque_scale, 0.75);
    EXPECT_LT(d.servo_torque_scale, 1.25);
    EXPECT_GE(d.servo_speed_scale, 0.75);
    EXPECT_LT(d.servo_speed_scale, 1.25);
    EXPECT_EQ(d.imu_noise_scale, 3.0);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LE(std::abs(d.gyro_bias_rad_s[axis]), 20.0 * kDeg);
      EXPECT_LE(std::abs(d.accel_bias_m_s2[axis]), (axis == 2 ? 0.080 : 0.050) * 9.80665);
    }
    EXPECT_GE(d.camera_noise_sigma, 0.0);
    EXPECT_LT(d.camera_noise_sigma, 8.0);
    EXPECT_GE(d.camera_blur_sigma_px, 0.0);
    EXPECT_LT(d.camera_blur_sigma_px, 1.5);
    EXPECT_GE(d.floor_tilt_deg, 0.0);
    EXPECT_LT(d.floor_tilt_deg, 3.0);
    EXPECT_GE(d.floor_tilt_azimuth_deg, 0.0);
    EXPECT_LT(d.floor_tilt_azimuth_deg, 360.0);
    EXPECT_GE(d.battery_sag, 0.0);
    EXPECT_LT(d.battery_sag, 0.25);
  }
}

TEST(Randomization, DrawsDependOnlyOnTheSeedAndEachFactorIsIndependentOfTheOthers) {
  const BodyDraws all = draw_randomization(kAllRandomFactors, 42);
  EXPECT_TRUE(same_draws(all, draw_randomization(kAllRandomFactors, 42)));
  EXPECT_FALSE(same_draws(all, draw_randomization(kAllRandomFactors, 43)));
  const BodyDraws mass = draw_randomization(static_cast<std::uint32_t>(RandomFactor::kMass), 42);
  EXPECT_EQ(mass.torso_mass_scale, all.torso_mass_scale);
  EXPECT_EQ(mass.leg_mass_scale, all.leg_mass_scale);
  EXPECT_EQ(mass.friction, 0.0);           // off: the model's own
  EXPECT_EQ(mass.servo_torque_scale, 1.0);
  EXPECT_EQ(mass.imu_noise_scale, 1.0);
  EXPECT_EQ(mass.floor_tilt_deg, 0.0);
  EXPECT_EQ(mass.battery_sag, 0.0);
  const BodyDraws floor = draw_randomization(static_cast<std::uint32_t>(RandomFactor::kFloor), 42);
  EXPECT_EQ(floor.floor_tilt_deg, all.floor_tilt_deg);
  EXPECT_EQ(floor.floor_tilt_azimuth_deg, all.floor_tilt_azimuth_deg);
  EXPECT_EQ(floor.torso_mass_scale, 1.0);
}

TEST(Randomization, ARandomisedBodyCarriesItsDrawsIntoTheModel) {
  MujocoBodyParameters nominal_p;
  nominal_p.render = false;
  MujocoBody nominal(nominal_p);
  MujocoBodyParameters p = nominal_p;
  p.seed = 7;
  p.randomize = kAllRandomFactors;
  MujocoBody body(p);
  const BodyDraws& d = body.draws();
  EXPECT_TRUE(same_draws(d, draw_randomization(kAllRandomFactors, 7)));
  const mjModel& m0 = nominal.world().model();
  const mjModel& m = body.world().model();
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  EXPECT_DOUBLE_EQ(m.body_mass[torso], m0.body_mass[torso] * d.torso_mass_scale);
  const int coxa = mj_name2id(&m, mjOBJ_BODY, "right_I_coxa");
  EXPECT_DOUBLE_EQ(m.body_mass[coxa], m0.body_mass[coxa] * d.leg_mass_scale);
  EXPECT_DOUBLE_EQ(m.body_inertia[3 * coxa], m0.body_inertia[3 * coxa] * d.leg_mass_scale);
  const int foot = mj_name2id(&m, mjOBJ_GEOM, "right_I_foot");
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  EXPECT_EQ(m.geom_friction[3 * foot], d.friction);
  EXPECT_EQ(m.geom_friction[3 * floor], d.friction);
  // Gravity keeps its magnitude and turns by the floor's tilt.
  const double g = std::hypot(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]);
  EXPECT_NEAR(g, 9.81, 1e-12);
  EXPECT_NEAR(std::acos(-m.opt.gravity[2] / g) / kDeg, d.floor_tilt_deg, 1e-9);
  // The stall torque is scaled, and a battery that sags has already lost a little after bring-up.
  const int a = mj_name2id(&m, mjOBJ_ACTUATOR, "right_I_swing");
  const double strength = body.plant().strength();
  EXPECT_LT(strength, 1.0);
  EXPECT_GT(strength, 1.0 - d.battery_sag);
  // (The limit was set at the last physics step, one 2 ms step of sag, < 1e-6 of it, before strength() now.)
  EXPECT_NEAR(m.actuator_forcerange[2 * a + 1] / (m0.actuator_forcerange[2 * a + 1] * d.servo_torque_scale), strength, 1e-6);
  EXPECT_EQ(body.frame_source().describe(), "MuJoCo pose camera, randomised (noise, blur)");
}

TEST(Randomization, BatteryStrengthFallsLinearlyForTenMinutesThenHolds) {
  MujocoBodyParameters p;
  p.render = false;
  p.seed = 3;
  p.randomize = static_cast<std::uint32_t>(RandomFactor::kBattery);
  MujocoBody body(p);
  const double sag = body.draws().battery_sag;
  ASSERT_GT(sag, 0.0);
  const double t0 = body.world().time();
  EXPECT_NEAR(body.plant().strength(), 1.0 - sag * t0 / 600.0, 1e-6);
  body.run_for(std::chrono::seconds(2));
  EXPECT_NEAR(body.plant().strength(), 1.0 - sag * body.world().time() / 600.0, 1e-6);
}

TEST(Randomization, TheSameSeedWalksTheSameRandomisedBodyBitForBit) {
  auto walk = [](std::uint64_t seed) {
    MujocoBodyParameters p;
    p.render = false;
    p.seed = seed;
    p.randomize = kAllRandomFactors;
    MujocoBody body(p);
    runtime::Ingress ingress(64);
    body.activate(ingress);
    walk_reference_gait(body, "tripod", 2.0, ingress);
    const BodyPose pose = body.pose();
    body.deactivate();
    return pose;
  };
  const BodyPose a = walk(11);
  const BodyPose b = walk(11);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.heading, b.heading);
  EXPECT_GT(a.x, 0.03);  // it walks
  const BodyPose c = walk(12);
  EXPECT_NE(a.x, c.x);
}

TEST(Randomization, ABiasedGyroIsCalibratedAwayAtBringUp) {
  // The largest zero-rate offset the draws give (20 °/s on every axis) must not read as motion during the gyro
  // calibration, and must not be left in the rates the balance detector sees.
  MujocoBodyParameters p;
  p.render = false;
  p.imu_noise.gyro_bias_rad_s = {20.0 * kDeg, -20.0 * kDeg, 20.0 * kDeg};
  MujocoBody body(p);
  const auto bias = body.imu().gyro_bias();
  EXPECT_NEAR(bias[0], 20.0 * kDeg, 0.01);
  EXPECT_NEAR(bias[1], -20.0 * kDeg, 0.01);
  EXPECT_NEAR(bias[2], 20.0 * kDeg, 0.01);
}

TEST(RandomizedFrameSource, NoiseAndBlurAreTheSameForTheSameSeedAndFrame) {
  class Flat final : public camera::FrameSource {
   public:
    bool grab(cv::Mat& out) override {
      out.create(24, 32, CV_8UC1);
      for (int r = 0; r < out.rows; ++r) {
        for (int c = 0; c < out.cols; ++c) out.at<unsigned char>(r, c) = static_cast<unsigned char>((c % 2) * 100 + 50);
      }
      return true;
    }
    std::string describe() const override { return "flat"; }
  };
  RandomizedFrameSource a(std::make_unique<Flat>(), 5.0, 1.0, 9);
  RandomizedFrameSource b(std::make_unique<Flat>(), 5.0, 1.0, 9);
  RandomizedFrameSource c(std::make_unique<Flat>(), 5.0, 1.0, 10);
  cv::Mat fa, fb, fc, fa2;
  ASSERT_TRUE(a.grab(fa));
  ASSERT_TRUE(b.grab(fb));
  ASSERT_TRUE(c.grab(fc));
  EXPECT_EQ(cv::norm(fa, fb, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(fa, fc, cv::NORM_L1), 0.0);
  ASSERT_TRUE(a.grab(fa2));  // the next frame has noise of its own
  EXPECT_GT(cv::norm(fa, fa2, cv::NORM_L1), 0.0);
  // A blur of σ 1 px leaves 0.7 % of the 50/150 column pattern: every pixel is within the noise's 6σ of 100.
  double low = 0, high = 0;
  cv::minMaxLoc(fa, &low, &high);
  EXPECT_GT(low, 100.0 - 30.0);
  EXPECT_LT(high, 100.0 + 30.0);
  EXPECT_EQ(a.describe(), "flat, randomised (noise, blur)");
}

}  // namespace
}  // namespace ganglion::devices::sim::mujoco
