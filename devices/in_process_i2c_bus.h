// ganglion/devices/in_process_i2c_bus.h — an I2C bus in memory, hosting register models of peripherals.
//
// Contract
//   I2cPeripheral  a device model with register-pointer semantics, as the PCA9685 and MPU-6050 have:
//                  in a write transaction the first byte sets the register pointer and each further
//                  byte is written at the pointer; a read transaction reads from the pointer. After each
//                  byte the pointer moves to next_pointer(reg) — reg+1 (wrapping at 0xFF) unless the model
//                  says otherwise (the PCA9685 only increments while MODE1.AI is set).
//   InProcessI2cBus
//     attach(addr, peripheral)  configure time; the bus does not own it, and it must outlive the bus.
//                               Attaching two peripherals at one address throws ConfigError.
//     write/read/write_read     as I2cBus. An address with nothing attached NACKs, as on a real bus.
//     inject(addr, fault)       the next `transactions` transactions at addr (forever with
//                               kUntilCleared) fail or misbehave:
//                                 kNack       status kNack, the peripheral sees nothing
//                                 kTimeout    status kTimeout, the peripheral sees nothing
//                                 kShortRead  transactions that read deliver their write part, then only
//                                             `short_read_bytes` bytes; the rest of rx is 0xFF (a released
//                                             bus); status kShortRead. Write-only transactions pass.
//                                 kStuck      writes pass; every byte read is `stuck_value`; status kOk.
//                                             Write-only transactions pass and do not use up the count.
//                               One fault per address; inject replaces, clear_fault removes.
//     transfers()               the log of every transaction in order (address, bytes written, bytes
//                               read, status), when Parameters::record_transfers is set (the default).
//                               Long simulations turn it off: logging allocates.
//   Thread safety: every transaction, injection and log access holds the bus mutex, so drivers on other
//   threads see one transaction at a time. A model touched from outside a transaction (a simulation
//   setting the IMU's physical state) must be touched under hold(). A model's observer callback runs
//   inside a transaction, with the mutex held: it must not use the bus.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <ostream>
#include <span>
#include <string_view>
#include <vector>

#include "devices/i2c_bus.h"

namespace ganglion::devices {

class I2cPeripheral {
 public:
  virtual ~I2cPeripheral() = default;

  // One write transaction's bytes after the address byte.
  void receive(std::span<const std::uint8_t> bytes);
  // One read transaction: fills `bytes` from the register pointer.
  void transmit(std::span<std::uint8_t> bytes);

  std::uint8_t register_pointer() const { return pointer_; }

 protected:
  I2cPeripheral() = default;
  I2cPeripheral(const I2cPeripheral&) = default;
  I2cPeripheral& operator=(const I2cPeripheral&) = default;

  virtual std::uint8_t read_register(std::uint8_t reg) = 0;  // may have side effects (clear on read)
  virtual void write_register(std::uint8_t reg, std::uint8_t value) = 0;
  virtual std::uint8_t next_pointer(std::uint8_t reg) const { return static_cast<std::uint8_t>(reg + 1); }

 private:
  std::uint8_t pointer_ = 0;
};

enum class I2cFaultKind : std::uint8_t { kNack, kTimeout, kShortRead, kStuck };

struct I2cFault {
  static constexpr int kUntilCleared = -1;

  I2cFaultKind kind = I2cFaultKind::kNack;
  int transactions = 1;               // how many transactions it affects; kUntilCleared for all
  std::size_t short_read_bytes = 0;   // kShortRead: bytes delivered before the read stops
  std::uint8_t stuck_value = 0xFF;    // kStuck: what every read byte returns
};

struct I2cTransfer {
  std::uint8_t address = 0;
  std::vector<std::uint8_t> written;
  std::vector<std::uint8_t> read;
  I2cStatus status = I2cStatus::kOk;

  bool operator==(const I2cTransfer&) const = default;
};
std::ostream& operator<<(std::ostream& out, const I2cTransfer& transfer);

class InProcessI2cBus final : public I2cBus {
 public:
  struct Parameters {
    bool record_transfers = true;
  };

  InProcessI2cBus();
  explicit InProcessI2cBus(Parameters parameters);

  void attach(std::uint8_t address, I2cPeripheral& peripheral);
  // Removes the peripheral at `address`; a transaction there then NACKs, as on a bus with nothing at that address.
  void detach(std::uint8_t address);

  I2cResult write(std::uint8_t address, std::span<const std::uint8_t> tx) override;
  I2cResult read(std::uint8_t address, std::span<std::uint8_t> rx) override;
  I2cResult write_read(std::uint8_t address, std::span<const std::uint8_t> tx,
                       std::span<std::uint8_t> rx) override;
  std::string_view name() const override { return "in-process"; }

  void inject(std::uint8_t address, I2cFault fault);
  void clear_fault(std::uint8_t address);

  std::vector<I2cTransfer> transfers() const;
  void clear_transfers();
  void set_record_transfers(bool record);

  // Holds the bus: no transaction runs until the lock is released (for touching models from outside).
  [[nodiscard]] std::unique_lock<std::mutex> hold() const { return std::unique_lock(mutex_); }

 private:
  I2cResult transact(std::uint8_t address, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx,
                     bool has_write, bool has_read);
  void record(std::uint8_t address, std::span<const std::uint8_t> tx, std::span<const std::uint8_t> rx,
              I2cStatus status);

  Parameters parameters_;

  mutable std::mutex mutex_;
  std::array<I2cPeripheral*, 128> peripherals_{};  // by 7-bit address; not owned
  std::map<std::uint8_t, I2cFault> faults_;         // active injected faults by address
  std::vector<I2cTransfer> log_;
};

}  // namespace ganglion::devices
