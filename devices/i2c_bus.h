// ganglion/devices/i2c_bus.h — the I2C bus interface every driver talks through.
//
// Contract
//   A bus moves bytes to and from 7-bit addresses. Each call is one I2C transaction:
//     write(addr, tx)            START addr+W tx... STOP
//     read(addr, rx)             START addr+R rx... STOP
//     write_read(addr, tx, rx)   START addr+W tx... repeated-START addr+R rx... STOP — one combined
//                                transaction, so nothing else on the bus can run between the two parts
//                                (a register read is "write the register pointer, then read").
//   Every call returns an I2cResult and never throws: a NACK, a timeout, a short read or an adapter error
//   is a status, because it happens on the hot path. Construction is the boundary and may throw
//   ConfigError (a missing device node, say).
//   `message` is empty on success, so a successful transfer allocates nothing; on failure it says what
//   went wrong in words (errno text, or which fault was injected).
//   A bus is used from one strand at a time; implementations say what more they allow.
//
// Implementations: LinuxI2cBus (linux_i2c_bus.h, /dev/i2c-N through ioctl(I2C_RDWR)) and InProcessI2cBus
// (in_process_i2c_bus.h, register models of the peripherals with fault injection).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace ganglion::devices {

enum class I2cStatus : std::uint8_t {
  kOk = 0,
  kNack,       // no acknowledge: nothing at the address, or the device refused a byte
  kTimeout,    // the transfer did not complete in time (SCL held low, bus stuck)
  kShortRead,  // fewer bytes arrived than were asked for
  kIoError,    // any other adapter failure
};

std::string_view i2c_status_name(I2cStatus status);

struct I2cResult {
  I2cStatus status = I2cStatus::kOk;
  std::string message;  // empty when status is kOk

  bool ok() const { return status == I2cStatus::kOk; }
  static I2cResult success() { return {}; }
  static I2cResult failure(I2cStatus status, std::string message) { return {status, std::move(message)}; }
};

class I2cBus {
 public:
  virtual ~I2cBus() = default;

  virtual I2cResult write(std::uint8_t address, std::span<const std::uint8_t> tx) = 0;
  virtual I2cResult read(std::uint8_t address, std::span<std::uint8_t> rx) = 0;
  virtual I2cResult write_read(std::uint8_t address, std::span<const std::uint8_t> tx,
                               std::span<std::uint8_t> rx) = 0;

  // What the bus is, for messages: "/dev/i2c-1", "in-process".
  virtual std::string_view name() const = 0;
};

}  // namespace ganglion::devices
