// Tests of the MuJoCo body: the model, the register round trips, walking, falling, the camera, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "devices/camera/movement_decision.h"
#include "devices/mpu6050.h"
#include "devices/pca9685.h"
#include "devices/sim/mujoco/mujoco_body.h"
#include "devices/sim/mujoco/reference_gaits.h"
#include "devices/sim/mujoco/sim_clock.h"
#include "runtime/ingress.h"

namespace ganglion::devices::sim::mujoco {
namespace {

namespace fs = std::filesystem;

MujocoBodyParameters fast_body() {
  MujocoBodyParameters p;
  p.render = false;
  return p;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(MujocoWorld, ModelLoadsWithTwelveLegServosAndTheImu) {
  MujocoWorld world(default_model_path());
  EXPECT_EQ(world.model().nu, 12);
  EXPECT_EQ(world.model().nq, 7 + 12);
  EXPECT_DOUBLE_EQ(world.timestep(), 0.002);
  EXPECT_GE(world.camera_id("front"), 0);
  EXPECT_GE(world.camera_id("chase"), 0);
  for (int i = 0; i < 500; ++i) world.step();  // 1 s: the limp robot settles on the floor
  const auto accel = world.accel();
  EXPECT_NEAR(std::hypot(accel[0], accel[1], accel[2]), 9.81, 0.05);
}

TEST(MujocoWorld, MissingModelFileIsAConfigErrorNamingTheFile) {
  try {
    MujocoWorld world("/nonexistent/raspclaws.xml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/raspclaws.xml"), std::string::npos) << e.what();
  }
}

TEST(MujocoWorld, MalformedModelIsAConfigErrorWithMujocosText) {
  const std::string path = write_temp("ganglion_malformed.xml", "<mujoco><worldbody><body name='x'></worldbody>");
  try {
    MujocoWorld world(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("MuJoCo could not load it: "), std::string::npos) << what;
    EXPECT_GT(what.size(), what.find("MuJoCo could not load it: ") + 30) << "MuJoCo's own text is missing: " << what;
  }
}

TEST(MujocoWorld, ModelWithoutTheServosIsAConfigErrorNamingTheActuator) {
  const std::string path = write_temp("ganglion_empty.xml", "<mujoco><worldbody><body name='torso'><freejoint/>"
                                                            "<geom size='0.1'/></body></worldbody></mujoco>");
  try {
    MujocoWorld world(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("left_I_swing"), std::string::npos) << e.what();
  }
}

TEST(MujocoBody, ServoWriteArrivesAtTheActuatorTarget) {
  MujocoBody body(fast_body());
  // right_I_swing is channel 6, direction −1: +35 logical = 265 counts.
  body.servos().set_target(6, 35);
  ASSERT_TRUE(body.servos().jump_to_targets().ok());
  EXPECT_EQ(body.pwm_model().channel(6).high_counts(), 265);
  const double expected = body.plant().angle_for_pulse_us(body.pwm_model().pulse_width_us(6));
  EXPECT_NEAR(expected, -35.0 / 2.33 * std::numbers::pi / 180.0, 0.005);
  EXPECT_DOUBLE_EQ(body.plant().commanded_angle(6), expected);
  body.run_for(std::chrono::milliseconds(300));
  EXPECT_DOUBLE_EQ(body.plant().set_point(6), expected);
  EXPECT_DOUBLE_EQ(body.world().control(6), expected);
  EXPECT_NEAR(body.world().joint_angle(6), expected, 0.02);
}

TEST(MujocoBody, ServoSetPointMovesAtTheServosSpeed) {
  MujocoBody body(fast_body());
  const double start = body.plant().set_point(0);
  body.servos().set_target(0, 200);  // far: clamped at 500 counts
  ASSERT_TRUE(body.servos().jump_to_targets().ok());
  body.run_for(std::chrono::milliseconds(50));
  EXPECT_NEAR(body.plant().set_point(0) - start, 10.472 * 0.050, 0.025);  // 0.1 s per 60°
}

TEST(MujocoBody, GyroRotationArrivesAtTheDriver) {
  MujocoBody body(fast_body());
  ImuPhysicalState state;
  state.gyro_rad_s = {0.0, 0.0, 1.0};
  {
    const auto lock = body.bus().hold();
    body.imu_model().set_state(state);
  }
  ImuSample sample;
  ASSERT_TRUE(body.imu().read_sample(sample).ok());
  EXPECT_NEAR(sample.gyro_rad_s[2] + body.imu().gyro_bias()[2], 1.0, 0.5 / 65.5 * std::numbers::pi / 180.0 + 1e-9);
  // And from the physics: a yaw spin of the whole robot reads on z.
  body.world().data().qvel[5] = 2.0;
  body.run_for(std::chrono::milliseconds(12));
  ASSERT_TRUE(body.imu().read_sample(sample).ok());
  EXPECT_GT(sample.gyro_rad_s[2], 0.5);
}

TEST(MujocoBody, ScriptedTripodWalksTenCentimetresInTenSecondsWithoutFalling) {
  MujocoBody body(fast_body());
  runtime::Ingress ingress;
  body.activate(ingress);
  walk_reference_gait(body, "tripod", 10.0, ingress);
  const PhysicsStats stats = body.stats();
  EXPECT_GE(stats.forward_m, 0.10);
  EXPECT_EQ(stats.falls, 0);
  EXPECT_LT(stats.max_tilt_deg, body.body_parameters().fall_tilt_deg);
}

TEST(MujocoBody, LiftingFourLegsLosesBalanceAndTheDetectorSeesIt) {
  MujocoBody body(fast_body());
  BalanceDetector& detector = body.balance();
  detector.begin_movement();
  for (int leg : {1, 2, 5, 6}) body.servos().set_leg_target(leg, 0, 90);  // only the rear pair stands
  ASSERT_TRUE(body.servos().jump_to_targets().ok());
  body.run_for(std::chrono::seconds(1));
  EXPECT_GT(body.world().tilt_deg(), 10.0);
  const BalanceVerdict verdict = detector.end_movement();
  EXPECT_TRUE(verdict.valid);
  EXPECT_TRUE(verdict.balance_lost) << verdict.initial_deg << " -> " << verdict.final_deg;
}

TEST(MujocoBody, FourLegStepReportsBalanceLostToTheReward) {
  MujocoBody body(fast_body());
  runtime::Ingress ingress;
  body.activate(ingress);
  body.command(0b110011, 1);  // legs 1, 2, 5, 6: only the rear pair stands
  auto events = ingress.drain(1);
  ASSERT_EQ(events.size(), 1u);
  MovementReport four = decode_report(events[0]);
  EXPECT_EQ(four.legs, 0b110011);
  EXPECT_GT(four.gyro_final - four.gyro_initial, 0.5);  // the reward's G_thresh: balance lost
  EXPECT_GT(body.stats().last_movement_max_tilt_deg, 10.0);
}

// Largest true and estimated tilt excursions of a reference gait after its first movement (the first starts from
// the centred stance), and the estimator's error against the truth.
struct GaitTilt {
  double true_excursion = 0.0;
  double estimated_excursion = 0.0;
  PhysicsStats stats;
};
GaitTilt walk_and_measure(const char* gait, double seconds) {
  MujocoBody body(fast_body());
  body.set_tracing(true);
  runtime::Ingress ingress;
  body.activate(ingress);
  walk_reference_gait(body, gait, seconds, ingress);
  GaitTilt out;
  for (std::size_t i = 1; i < body.trace().size(); ++i) {
    out.true_excursion = std::max(out.true_excursion, body.trace()[i].true_excursion_deg);
    out.estimated_excursion = std::max(out.estimated_excursion, body.trace()[i].estimated_excursion_deg);
  }
  out.stats = body.stats();
  return out;
}

TEST(MujocoBody, ScriptedTripodKeepsTheTorsoLevelAndAFourLegLiftTipsIt) {
  const GaitTilt tripod = walk_and_measure("tripod", 6.0);
  const GaitTilt four = walk_and_measure("four", 6.0);
  EXPECT_LT(tripod.true_excursion, 4.0);
  EXPECT_LT(tripod.stats.max_tilt_deg, 4.0);
  EXPECT_GT(four.true_excursion, 15.0);
  // The estimate tells them apart as the truth does.
  EXPECT_LT(tripod.estimated_excursion, 4.0);
  EXPECT_GT(four.estimated_excursion, 15.0);
}

TEST(MujocoBody, AttitudeEstimateFollowsTheTrueAttitudeDuringATripodGait) {
  const GaitTilt tripod = walk_and_measure("tripod", 6.0);
  EXPECT_GT(tripod.stats.attitude_error_rms_deg, 0.0);
  EXPECT_LT(tripod.stats.attitude_error_rms_deg, 1.0);
  EXPECT_LT(tripod.stats.attitude_error_peak_deg, 3.0);
}

TEST(MujocoBody, DroppingOnAllSixLegsIsAFreeFallNotATilt) {
  MujocoBody body(fast_body());
  runtime::Ingress ingress;
  body.activate(ingress);
  body.command(0b111111, 0);
  auto events = ingress.drain(0);
  ASSERT_EQ(events.size(), 1u);
  const MovementReport drop = decode_report(events[0]);
  EXPECT_LT(drop.gyro_final - drop.gyro_initial, 0.5);  // level: the tilt says nothing
  EXPECT_LT(drop.accel, 0.3 * 9.80665);                 // the smallest |a| does
}

TEST(MujocoBody, CalibrationPutsTheThresholdBetweenTheTripodAndTheLiftAndIsDeterministic) {
  CalibrationParameters parameters;
  BodyCalibration first, second;
  {
    MujocoBody body(fast_body());
    ASSERT_TRUE(body.calibrate(parameters, first).ok());
    EXPECT_EQ(body.balance().parameters().threshold_deg, first.threshold_deg);
    EXPECT_EQ(body.parameters().stride_px, first.stride_px);
    EXPECT_EQ(body.movements(), 0);  // scripted moves are not movements of the run
  }
  {
    MujocoBody body(fast_body());
    ASSERT_TRUE(body.calibrate(parameters, second).ok());
  }
  ASSERT_EQ(first.tripod_excursion_deg.size(), 4u);
  double tripod_max = 0.0;
  for (std::size_t i = 1; i < first.tripod_excursion_deg.size(); ++i) {
    tripod_max = std::max(tripod_max, first.tripod_excursion_deg[i]);
  }
  EXPECT_EQ(first.threshold_deg, tripod_max + 0.5 * (first.lift_excursion_deg - tripod_max));
  EXPECT_GT(first.lift_excursion_deg, 15.0);
  EXPECT_LT(tripod_max, 4.0);
  EXPECT_GT(first.stride_px, 5.0);
  EXPECT_EQ(first.gyro_threshold_report, first.threshold_deg * 0.05);
  EXPECT_EQ(first.threshold_deg, second.threshold_deg);
  EXPECT_EQ(first.stride_px, second.stride_px);
  EXPECT_EQ(first.tripod_progress_px, second.tripod_progress_px);
}

TEST(MujocoBody, CalibrationRefusesAnAccelerometerThatDoesNotReadOneGAndKeepsTheThreshold) {
  MujocoBodyParameters p = fast_body();
  p.imu_noise.accel_bias_m_s2 = {0.0, 0.0, 6.0};  // 1.6 g at rest: a broken or mis-scaled sensor
  MujocoBody body(p);
  const double threshold = body.balance().parameters().threshold_deg;
  BodyCalibration calibration;
  const DeviceStatus status = body.calibrate(CalibrationParameters{}, calibration);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.fault, FaultCode::kSensorSaturated);
  EXPECT_NE(status.message.find("calibration: the accelerometer reads"), std::string::npos) << status.message;
  EXPECT_EQ(body.balance().parameters().threshold_deg, threshold);
}

TEST(MujocoBody, CalibrationRefusesAnImuThatStopsAnsweringAndNamesIt) {
  MujocoBody body(fast_body());
  body.bus().inject(body.body_parameters().robot.imu.address, I2cFault{I2cFaultKind::kNack, I2cFault::kUntilCleared});
  BodyCalibration calibration;
  const DeviceStatus status = body.calibrate(CalibrationParameters{}, calibration);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.fault, FaultCode::kCalibrationFailed);
  EXPECT_EQ(status.message, "calibration: the IMU (MPU-6050 at 0x68) gave no usable sample in 1.000000 s at rest");
  EXPECT_EQ(calibration.stride_px, 0.0);
}

TEST(MujocoBody, AfterCalibrationATripodStepReportsAbout1Stride) {
  MujocoBody body(fast_body());
  BodyCalibration calibration;
  ASSERT_TRUE(body.calibrate(CalibrationParameters{}, calibration).ok());
  runtime::Ingress ingress;
  body.activate(ingress);
  body.command(0b101010, 0);  // the calibration ended on {1,3,5}: this is the next step of the alternation
  const auto events = ingress.drain(0);
  ASSERT_EQ(events.size(), 1u);
  const MovementReport step = decode_report(events[0]);
  EXPECT_NEAR(step.visual_motion, 1.0, 0.1);
  EXPECT_LT(step.gyro_final - step.gyro_initial, calibration.gyro_threshold_report);
}

TEST(SimTimer, WaitsRunInExpiryOrderThenArmOrderAndCancelPostsAborted) {
  boost::asio::io_context io;
  SimTime time;
  SimClock::Binding binding(time);
  SimTimerService& service = boost::asio::use_service<SimTimerService>(io);
  SimTimer a(io.get_executor()), b(io.get_executor()), c(io.get_executor());
  std::vector<std::string> order;
  a.expires_at(SimClock::time_point(std::chrono::milliseconds(20)));
  b.expires_at(SimClock::time_point(std::chrono::milliseconds(10)));
  c.expires_at(SimClock::time_point(std::chrono::milliseconds(20)));
  a.async_wait([&](const boost::system::error_code& e) { order.push_back(e ? "a aborted" : "a"); });
  b.async_wait([&](const boost::system::error_code& e) { order.push_back(e ? "b aborted" : "b"); });
  c.async_wait([&](const boost::system::error_code& e) { order.push_back(e ? "c aborted" : "c"); });
  EXPECT_EQ(service.run_due(SimClock::time_point(std::chrono::milliseconds(9))), 0u);
  EXPECT_EQ(service.run_due(SimClock::time_point(std::chrono::milliseconds(10))), 1u);
  EXPECT_EQ(c.cancel(), 1u);
  EXPECT_EQ(c.cancel(), 0u);
  EXPECT_EQ(service.run_due(SimClock::time_point(std::chrono::milliseconds(30))), 1u);
  io.poll();
  EXPECT_EQ(order, (std::vector<std::string>{"b", "a", "c aborted"}));
  EXPECT_EQ(service.pending(), 0u);
}

TEST(MujocoBody, StandingStillKeepsBalanceAndSeesNoForwardMotion) {
  MujocoBody body(fast_body());
  runtime::Ingress ingress;
  body.activate(ingress);
  for (Tick t = 0; t < 2; ++t) {
    body.command(0, t);
    const auto events = ingress.drain(t);
    ASSERT_EQ(events.size(), 1u);
    const MovementReport r = decode_report(events[0]);
    if (t == 0) continue;  // the first movement pushes every leg back from the centred stance
    EXPECT_LE(r.gyro_final - r.gyro_initial, 0.5);
    EXPECT_EQ(r.visual_motion, 0.0);
  }
}

TEST(MujocoBody, SameSeedSameReports) {
  std::vector<MovementReport> reports[2];
  for (auto& out : reports) {
    MujocoBody body(fast_body());
    runtime::Ingress ingress;
    body.activate(ingress);
    for (Tick t = 0; t < 4; ++t) {
      body.command(t % 2 ? 0b101010 : 0b010101, t);
      for (const auto& e : ingress.drain(t)) out.push_back(decode_report(e));
    }
  }
  ASSERT_EQ(reports[0].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(reports[0][i].gyro_final, reports[1][i].gyro_final);
    EXPECT_EQ(reports[0][i].accel, reports[1][i].accel);
  }
}

TEST(MujocoRender, FramesAreNotBlankAndOdometrySeesForwardMotionWhileWalking) {
  if (!OffscreenRenderer::available()) GTEST_SKIP() << "this build has no OSMesa: nothing can be rendered";
  MujocoBodyParameters p;
  p.render = true;
  std::unique_ptr<MujocoBody> body;
  try {
    body = std::make_unique<MujocoBody>(p);
  } catch (const ConfigError& e) {
    GTEST_SKIP() << "no GL context here: " << e.what();
  }
  cv::Mat before, after, still;
  ASSERT_TRUE(body->frame_source().grab(before));
  ASSERT_EQ(before.cols, 160);
  ASSERT_EQ(before.rows, 120);
  cv::Scalar mean, stddev;
  cv::meanStdDev(before, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 15.0) << "the frame is blank";
  camera::MovementDecision decision({}, before.size());
  body->run_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(body->frame_source().grab(still));
  EXPECT_FALSE(decision.decide(before, still).forward) << "standing still must not look like progress";
  runtime::Ingress ingress;
  body->activate(ingress);
  walk_reference_gait(*body, "tripod", 3.0, ingress);
  ASSERT_TRUE(body->frame_source().grab(after));
  EXPECT_GT(body->stats().forward_m, 0.02);
  const camera::MovementVerdict verdict = decision.decide(still, after);
  EXPECT_TRUE(verdict.forward) << "score " << verdict.score;
  EXPECT_TRUE(body->last_decision().forward);
}

}  // namespace
}  // namespace ganglion::devices::sim::mujoco
