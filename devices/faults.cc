#include "devices/faults.h"

#include <cstdio>

namespace ganglion::devices {

std::string_view fault_name(FaultCode code) {
  switch (code) {
    case FaultCode::kNone: return "none";
    case FaultCode::kBusNack: return "bus_nack";
    case FaultCode::kBusTimeout: return "bus_timeout";
    case FaultCode::kBusShortRead: return "bus_short_read";
    case FaultCode::kBusIoError: return "bus_io_error";
    case FaultCode::kDeviceNotFound: return "device_not_found";
    case FaultCode::kWrongIdentity: return "wrong_identity";
    case FaultCode::kSensorStuck: return "sensor_stuck";
    case FaultCode::kSensorSaturated: return "sensor_saturated";
    case FaultCode::kSensorNotAtRest: return "sensor_not_at_rest";
    case FaultCode::kCalibrationFailed: return "calibration_failed";
    case FaultCode::kGpioError: return "gpio_error";
    case FaultCode::kCameraLost: return "camera_lost";
    case FaultCode::kControllerStalled: return "controller_stalled";
  }
  return "unknown";
}

FaultCode fault_from(I2cStatus status) {
  switch (status) {
    case I2cStatus::kOk: return FaultCode::kNone;
    case I2cStatus::kNack: return FaultCode::kBusNack;
    case I2cStatus::kTimeout: return FaultCode::kBusTimeout;
    case I2cStatus::kShortRead: return FaultCode::kBusShortRead;
    case I2cStatus::kIoError: return FaultCode::kBusIoError;
  }
  return FaultCode::kBusIoError;
}

DeviceStatus DeviceStatus::from_bus(const I2cResult& result, std::string_view device, std::string_view operation) {
  if (result.ok()) return success();
  std::string message;
  message.append(device).append(": ").append(operation).append(": ").append(i2c_status_name(result.status));
  if (!result.message.empty()) message.append(" (").append(result.message).append(")");
  return failure(fault_from(result.status), std::move(message));
}

std::string device_label(std::string_view chip, std::uint8_t address) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(address));
  return std::string(chip) + " at " + hex;
}

}  // namespace ganglion::devices
