#include "devices/mpu6050.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices/mpu6050_model.h"
#include "devices_test_support.h"
#include "runtime/types.h"

namespace ganglion::devices {
namespace {

using namespace mpu6050;
using testing::DelayRecorder;
using testing::write_of;
using testing::write_read_of;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kDegree = std::numbers::pi / 180.0;

class Mpu6050Test : public ::testing::Test {
 protected:
  void SetUp() override { bus.attach(0x68, model); }
  void set_state(const ImuPhysicalState& state) {
    auto hold = bus.hold();
    model.set_state(state);
  }
  static ImuPhysicalState at_rest(std::array<double, 3> gyro = {}) {
    ImuPhysicalState state;
    state.gyro_rad_s = gyro;
    return state;
  }

  InProcessI2cBus bus;
  Mpu6050Model model;
  DelayRecorder delays{bus};
};

TEST_F(Mpu6050Test, BringUpTrafficIsExactByteForByte) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  EXPECT_THAT(bus.transfers(),
              ElementsAre(write_read_of(0x68, {kWhoAmI}, {0x68}),                 // identity
                          write_of(0x68, {kPowerManagement1, 0x80}),              // reset
                          write_of(0x68, {kPowerManagement1, 0x01}),              // wake, PLL X gyro
                          write_of(0x68, {kSampleRateDivider, 9, 3, 0x08, 0x08}),  // 100 Hz, DLPF 42 Hz, ±500, ±4 g
                          write_of(0x68, {kIntEnable, 0x00})));
  ASSERT_EQ(delays.waits.size(), 2u);
  EXPECT_EQ(delays.waits[0].after_transfers, 2u);  // after the reset, before the wake
  EXPECT_EQ(delays.waits[0].duration, std::chrono::milliseconds(100));
  EXPECT_EQ(delays.waits[1].after_transfers, 5u);  // after the interrupt write: the gyro starts
  EXPECT_EQ(delays.waits[1].duration, std::chrono::milliseconds(50));
  EXPECT_FALSE(model.asleep());
  EXPECT_EQ(model.gyro_full_scale_dps(), 500);
  EXPECT_EQ(model.accel_full_scale_g(), 4);
  EXPECT_DOUBLE_EQ(model.sample_rate_hz(), 100.0);
  EXPECT_EQ(model.resets(), 1u);
}

TEST_F(Mpu6050Test, DataReadyInterruptIsEnabledWhenConfigured) {
  Mpu6050Parameters parameters;
  parameters.data_ready_interrupt = true;
  Mpu6050 imu(bus, parameters, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  EXPECT_EQ(bus.transfers().back(), write_of(0x68, {kIntEnable, 0x01}));
}

TEST_F(Mpu6050Test, WrongIdentityNamesTheValueRead) {
  bus.inject(0x68, I2cFault{I2cFaultKind::kStuck, 1, 0, 0x70});
  Mpu6050 imu(bus, {}, delays.delay());
  const DeviceStatus status = imu.configure();
  EXPECT_EQ(status.fault, FaultCode::kWrongIdentity);
  EXPECT_THAT(status.message, HasSubstr("WHO_AM_I read 0x70, expected 0x68"));
  EXPECT_EQ(bus.transfers().size(), 1u);  // nothing written to a chip that is not an MPU-6050
}

TEST_F(Mpu6050Test, NoAcknowledgeAtBringUpIsDeviceNotFound) {
  Mpu6050Parameters parameters;
  parameters.address = 0x69;
  Mpu6050 imu(bus, parameters, delays.delay());
  const DeviceStatus status = imu.configure();
  EXPECT_EQ(status.fault, FaultCode::kDeviceNotFound);
  EXPECT_THAT(status.message, HasSubstr("MPU-6050 at 0x69 not found"));
}

TEST_F(Mpu6050Test, ReadSampleIsOneFourteenByteBurst) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  set_state(at_rest());
  bus.clear_transfers();
  ImuSample sample;
  ASSERT_TRUE(imu.read_sample(sample).ok());
  const auto transfers = bus.transfers();
  ASSERT_EQ(transfers.size(), 1u);
  EXPECT_EQ(transfers[0].written, std::vector<std::uint8_t>{kAccelXoutH});
  EXPECT_EQ(transfers[0].read.size(), 14u);
}

class Mpu6050RangeTest : public Mpu6050Test, public ::testing::WithParamInterface<int> {};

TEST_P(Mpu6050RangeTest, ScalesEachRangeToSiUnits) {
  const int range = GetParam();
  Mpu6050Parameters parameters;
  parameters.gyro_range = static_cast<GyroRange>(range);
  parameters.accel_range = static_cast<AccelRange>(range);
  Mpu6050 imu(bus, parameters, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuPhysicalState state;
  state.gyro_rad_s = {1.0, -0.5, 0.25};
  state.accel_m_s2 = {-0.25 * kStandardGravity, 0.5 * kStandardGravity, kStandardGravity};
  state.temperature_c = 25.0;
  set_state(state);
  ImuSample sample;
  ASSERT_TRUE(imu.read_sample(sample).ok());
  const double gyro_lsb = kGyroLsbPerDps[range];
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_DOUBLE_EQ(sample.gyro_rad_s[axis], sample.raw[4 + axis] / gyro_lsb * kDegree);
    EXPECT_NEAR(sample.gyro_rad_s[axis], state.gyro_rad_s[axis], 0.5 / gyro_lsb * kDegree);
    EXPECT_DOUBLE_EQ(sample.accel_m_s2[axis], state.accel_m_s2[axis]);  // these are exact in every range
  }
  EXPECT_DOUBLE_EQ(sample.temperature_c, -3920 / 340.0 + 36.53);
}

INSTANTIATE_TEST_SUITE_P(EachRange, Mpu6050RangeTest, ::testing::Values(0, 1, 2, 3));

TEST_F(Mpu6050Test, GyroBiasCalibrationAtRestRemovesTheMeanRate) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  const std::array<double, 3> bias{0.02, -0.01, 0.005};
  int wait = 0;
  // Each sample period the sensor reads the bias plus or minus a little noise.
  delays.on_wait = [&](std::chrono::nanoseconds) {
    const double noise = (++wait % 2 == 0) ? 0.002 : -0.002;
    set_state(at_rest({bias[0] + noise, bias[1] + noise, bias[2] + noise}));
  };
  set_state(at_rest({bias[0] + 0.002, bias[1] + 0.002, bias[2] + 0.002}));
  delays.waits.clear();
  ASSERT_TRUE(imu.calibrate_gyro_bias(20).ok());
  EXPECT_EQ(delays.waits.size(), 19u);
  EXPECT_EQ(delays.waits[0].duration, std::chrono::milliseconds(10));  // one sample period at 100 Hz
  const double lsb = kDegree / 65.5;
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(imu.gyro_bias()[axis], bias[axis], lsb);

  set_state(at_rest(bias));
  ImuSample sample;
  ASSERT_TRUE(imu.read_sample(sample).ok());
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(sample.gyro_rad_s[axis], 0.0, lsb);
}

TEST_F(Mpu6050Test, CalibrationWhileMovingIsNotAtRestAndKeepsTheOldBias) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  int wait = 0;
  delays.on_wait = [&](std::chrono::nanoseconds) {
    set_state(at_rest({++wait == 5 ? 0.3 : 0.0, 0.001 * wait, 0.0}));
  };
  set_state(at_rest());
  const DeviceStatus status = imu.calibrate_gyro_bias(10);
  EXPECT_EQ(status.fault, FaultCode::kSensorNotAtRest);
  EXPECT_THAT(status.message, HasSubstr("axis x"));
  EXPECT_THAT(imu.gyro_bias(), ElementsAre(0.0, 0.0, 0.0));
}

// A stop asked for during bring-up (a signal) ends the gyro calibration at the next sample: the robot then
// parks without waiting for the rest of it, and a bias from part of the samples is never set.
TEST_F(Mpu6050Test, GyroCalibrationEndsAtTheSampleAfterAStopAndKeepsTheOldBias) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  set_state(at_rest({0.02, -0.01, 0.005}));
  const std::uint64_t bursts_before = imu.stats().bursts;
  delays.waits.clear();
  int asked = 0;
  const DeviceStatus status = imu.calibrate_gyro_bias(100, [&] { return ++asked > 3; });
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(asked, 4);
  EXPECT_EQ(imu.gyro_calibration_samples(), 3u);
  EXPECT_EQ(imu.stats().bursts - bursts_before, 3u);
  EXPECT_EQ(delays.waits.size(), 3u);
  EXPECT_THAT(imu.gyro_bias(), ElementsAre(0.0, 0.0, 0.0));
}

TEST_F(Mpu6050Test, IdenticalBurstsInARowAreAStuckSensor) {
  Mpu6050Parameters parameters;
  parameters.stuck_bursts = 5;
  Mpu6050 imu(bus, parameters, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  set_state(at_rest({0.01, 0.0, 0.0}));
  ImuSample sample;
  for (int i = 1; i <= 4; ++i) EXPECT_TRUE(imu.read_sample(sample).ok()) << "burst " << i;
  const DeviceStatus status = imu.read_sample(sample);
  EXPECT_EQ(status.fault, FaultCode::kSensorStuck);
  EXPECT_THAT(status.message, HasSubstr("5 identical data bursts"));
  set_state(at_rest({0.02, 0.0, 0.0}));
  EXPECT_TRUE(imu.read_sample(sample).ok());
  EXPECT_EQ(imu.stats().stuck_reports, 1u);
}

TEST_F(Mpu6050Test, AReadingAtTheEndOfItsRangeIsSaturated) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  set_state(at_rest({0.0, 10.0, 0.0}));  // 573 deg/s on a ±500 deg/s range
  ImuSample sample;
  const DeviceStatus status = imu.read_sample(sample);
  EXPECT_EQ(status.fault, FaultCode::kSensorSaturated);
  EXPECT_THAT(status.message, HasSubstr("±500 deg/s"));
  EXPECT_EQ(sample.raw[5], 32767);
  EXPECT_EQ(imu.stats().saturated_samples, 1u);
}

TEST_F(Mpu6050Test, TemperatureAtItsLimitIsNotSaturation) {
  Mpu6050 imu(bus, {}, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuPhysicalState hot = at_rest();
  hot.temperature_c = 200.0;
  set_state(hot);
  ImuSample sample;
  EXPECT_TRUE(imu.read_sample(sample).ok());
}

struct InjectedFaultCase {
  const char* name;
  I2cFault fault;
  FaultCode expected;
};

class Mpu6050InjectedFaultTest : public Mpu6050Test, public ::testing::WithParamInterface<InjectedFaultCase> {};

TEST_P(Mpu6050InjectedFaultTest, EachInjectedBusFaultGivesItsStatus) {
  Mpu6050Parameters parameters;
  parameters.stuck_bursts = 3;
  Mpu6050 imu(bus, parameters, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  set_state(at_rest());
  bus.inject(0x68, GetParam().fault);
  ImuSample sample;
  DeviceStatus status;
  for (int i = 0; i < parameters.stuck_bursts && status.ok(); ++i) status = imu.read_sample(sample);
  EXPECT_EQ(status.fault, GetParam().expected);
  EXPECT_THAT(status.message, HasSubstr("MPU-6050 at 0x68"));
}

INSTANTIATE_TEST_SUITE_P(
    EachFault, Mpu6050InjectedFaultTest,
    ::testing::Values(InjectedFaultCase{"nack", {I2cFaultKind::kNack, 1}, FaultCode::kBusNack},
                      InjectedFaultCase{"timeout", {I2cFaultKind::kTimeout, 1}, FaultCode::kBusTimeout},
                      InjectedFaultCase{"short_read", {I2cFaultKind::kShortRead, 1, 6}, FaultCode::kBusShortRead},
                      InjectedFaultCase{"stuck", {I2cFaultKind::kStuck, I2cFault::kUntilCleared, 0, 0x12},
                                        FaultCode::kSensorStuck}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST_F(Mpu6050Test, ParametersOutsideTheirRangesAreConfigErrorsNamingTheField) {
  auto field_of = [&](Mpu6050Parameters parameters) -> std::string {
    try {
      Mpu6050 imu(bus, parameters, delays.delay());
    } catch (const ConfigError& error) {
      return error.field();
    }
    return "";
  };
  Mpu6050Parameters bad_address;
  bad_address.address = 0x50;
  EXPECT_EQ(field_of(bad_address), "address");
  Mpu6050Parameters bad_filter;
  bad_filter.dlpf_config = 7;
  EXPECT_EQ(field_of(bad_filter), "dlpf_config");
  Mpu6050Parameters bad_stuck;
  bad_stuck.stuck_bursts = 1;
  EXPECT_EQ(field_of(bad_stuck), "stuck_bursts");
}

}  // namespace
}  // namespace ganglion::devices
