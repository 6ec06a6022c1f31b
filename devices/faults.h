// ganglion/devices/faults.h — what a device failure is called, as a number the event queue carries.
//
// Contract
//   Every driver failure is a DeviceStatus: a FaultCode (posted as the `code` of a kFault event, see
//   event_port.h) and a message for people. The codes are stable numbers, documented in
//   docs/hardware.md ("Fault codes"); the source id of the kFault event says which device failed.
//     1..9    bus: the I2C transaction failed (one code per I2cStatus)
//     10..19  identity: nothing answered at any probed address, or the wrong chip answered
//     20..29  sensor data: stuck, saturated, moved during calibration
//     30..39  GPIO
//     40..49  the camera's (devices/camera/camera.h CameraFault: 40 grab failed = kCameraLost, 41 timeout)
//     50..59  the controller: the drivers' executor or the step sequencer did not do what was asked
//   A successful status has fault kNone and an empty message, so returning it allocates nothing.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "devices/i2c_bus.h"

namespace ganglion::devices {

enum class FaultCode : std::int64_t {
  kNone = 0,
  kBusNack = 1,
  kBusTimeout = 2,
  kBusShortRead = 3,
  kBusIoError = 4,
  kDeviceNotFound = 10,   // no acknowledge at any candidate address during probe/bring-up
  kWrongIdentity = 11,    // an identity register (WHO_AM_I) read the wrong value
  kSensorStuck = 20,      // N identical data bursts in a row
  kSensorSaturated = 21,  // a reading at the end of its range (int16 +32767 / -32768)
  kSensorNotAtRest = 22,  // the gyro moved while its bias was being calibrated
  kCalibrationFailed = 23,  // the self-calibration had no usable samples, or could not separate a step from a fall
  kGpioError = 30,        // reading or driving a line failed after it was requested
  kCameraLost = 40,       // the camera gave no frame (devices/camera CameraFault::kGrabFailed)
  kControllerStalled = 50,  // the executor did not run a handler in time, a movement did not finish, or the
                            // sequencer was busy
};

std::string_view fault_name(FaultCode code);
FaultCode fault_from(I2cStatus status);

struct DeviceStatus {
  FaultCode fault = FaultCode::kNone;
  std::string message;  // empty when ok; names the device, the operation and the cause otherwise

  bool ok() const { return fault == FaultCode::kNone; }
  static DeviceStatus success() { return {}; }
  static DeviceStatus failure(FaultCode fault, std::string message) { return {fault, std::move(message)}; }
  // A failed bus transfer, as "<device>: <operation>: <bus status>: <bus message>".
  static DeviceStatus from_bus(const I2cResult& result, std::string_view device, std::string_view operation);
};

// "PCA9685 at 0x40" — the device names used in messages.
std::string device_label(std::string_view chip, std::uint8_t address);

}  // namespace ganglion::devices
