#include "devices/event_port.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices_test_support.h"

namespace ganglion::devices {
namespace {

using runtime::EventKind;
using testing::drain_all;

TEST(EventPortTest, AFaultPostsItsCodeAndLogsItsMessageUnderTheEventsSequence) {
  runtime::Ingress ingress;
  EventPort other(ingress, "other");
  EventPort port(ingress, "imu");
  ingress.set_entry_tick(4);
  port.post(EventKind::kSensorSample, 0);
  port.fault(DeviceStatus::failure(FaultCode::kSensorStuck, "MPU-6050 at 0x68: stuck"));
  const auto events = drain_all(ingress);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, EventKind::kFault);
  EXPECT_EQ(events[1].code, 20);
  EXPECT_EQ(events[1].source, port.source());
  EXPECT_EQ(ingress.source_name(port.source()), "imu");
  const auto log = port.fault_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].tick, 4);
  EXPECT_EQ(log[0].sequence, 1u);
  EXPECT_EQ(log[0].fault, FaultCode::kSensorStuck);
  EXPECT_EQ(log[0].message, "MPU-6050 at 0x68: stuck");
}

TEST(EventPortTest, AnOkStatusPostsNothing) {
  runtime::Ingress ingress;
  EventPort port(ingress, "servos");
  port.fault(DeviceStatus::success());
  EXPECT_TRUE(drain_all(ingress).empty());
  EXPECT_EQ(port.faults_reported(), 0u);
}

TEST(EventPortTest, TheLogKeepsTheLastFaultsAndCountsTheDropped) {
  runtime::Ingress ingress;
  EventPort port(ingress, "servos", 2);
  for (int i = 0; i < 5; ++i) port.fault(DeviceStatus::failure(FaultCode::kBusNack, std::to_string(i)));
  const auto log = port.fault_log();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].message, "3");
  EXPECT_EQ(log[1].message, "4");
  EXPECT_EQ(port.faults_reported(), 5u);
  EXPECT_EQ(port.faults_dropped_from_log(), 3u);
}

TEST(FaultCodeTest, CodesAreTheDocumentedNumbers) {
  EXPECT_EQ(static_cast<int>(FaultCode::kBusNack), 1);
  EXPECT_EQ(static_cast<int>(FaultCode::kBusTimeout), 2);
  EXPECT_EQ(static_cast<int>(FaultCode::kBusShortRead), 3);
  EXPECT_EQ(static_cast<int>(FaultCode::kBusIoError), 4);
  EXPECT_EQ(static_cast<int>(FaultCode::kDeviceNotFound), 10);
  EXPECT_EQ(static_cast<int>(FaultCode::kWrongIdentity), 11);
  EXPECT_EQ(static_cast<int>(FaultCode::kSensorStuck), 20);
  EXPECT_EQ(static_cast<int>(FaultCode::kSensorSaturated), 21);
  EXPECT_EQ(static_cast<int>(FaultCode::kSensorNotAtRest), 22);
  EXPECT_EQ(static_cast<int>(FaultCode::kCalibrationFailed), 23);
  EXPECT_EQ(static_cast<int>(FaultCode::kGpioError), 30);
  EXPECT_EQ(static_cast<int>(FaultCode::kCameraLost), 40);
  EXPECT_EQ(static_cast<int>(FaultCode::kControllerStalled), 50);
  EXPECT_EQ(fault_name(FaultCode::kSensorSaturated), "sensor_saturated");
  EXPECT_EQ(fault_name(FaultCode::kCalibrationFailed), "calibration_failed");
  EXPECT_EQ(fault_name(FaultCode::kControllerStalled), "controller_stalled");
  // A failure is never ok(), whatever its message: every failure has a code of its own.
  EXPECT_FALSE(DeviceStatus::failure(FaultCode::kControllerStalled, "step sequencer busy").ok());
}

TEST(FaultCodeTest, EachBusStatusHasItsFaultCode) {
  EXPECT_EQ(fault_from(I2cStatus::kOk), FaultCode::kNone);
  EXPECT_EQ(fault_from(I2cStatus::kNack), FaultCode::kBusNack);
  EXPECT_EQ(fault_from(I2cStatus::kTimeout), FaultCode::kBusTimeout);
  EXPECT_EQ(fault_from(I2cStatus::kShortRead), FaultCode::kBusShortRead);
  EXPECT_EQ(fault_from(I2cStatus::kIoError), FaultCode::kBusIoError);
}

}  // namespace
}  // namespace ganglion::devices
