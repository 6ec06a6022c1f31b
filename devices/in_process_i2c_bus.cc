#include "devices/in_process_i2c_bus.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "runtime/types.h"

namespace ganglion::devices {
namespace {

std::string hex_address(std::uint8_t address) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", static_cast<unsigned>(address));
  return text;
}

void print_bytes(std::ostream& out, const std::vector<std::uint8_t>& bytes) {
  out << '[';
  char text[4];
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::snprintf(text, sizeof text, "%02X", static_cast<unsigned>(bytes[i]));
    out << (i ? " " : "") << text;
  }
  out << ']';
}

}  // namespace

void I2cPeripheral::receive(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  pointer_ = bytes[0];
  for (std::uint8_t value : bytes.subspan(1)) {
    write_register(pointer_, value);
    pointer_ = next_pointer(pointer_);
  }
}

void I2cPeripheral::transmit(std::span<std::uint8_t> bytes) {
  for (std::uint8_t& value : bytes) {
    value = read_register(pointer_);
    pointer_ = next_pointer(pointer_);
  }
}

std::ostream& operator<<(std::ostream& out, const I2cTransfer& transfer) {
  out << "{addr " << hex_address(transfer.address) << " w";
  print_bytes(out, transfer.written);
  out << " r";
  print_bytes(out, transfer.read);
  out << ' ' << i2c_status_name(transfer.status) << '}';
  return out;
}

InProcessI2cBus::InProcessI2cBus() : InProcessI2cBus(Parameters{}) {}

InProcessI2cBus::InProcessI2cBus(Parameters parameters) : parameters_(parameters) {}

void InProcessI2cBus::attach(std::uint8_t address, I2cPeripheral& peripheral) {
  if (address > 0x7F) {
    throw ConfigError("in-process I2C bus", "address", hex_address(address) + " is not a 7-bit address");
  }
  std::lock_guard lock(mutex_);
  if (peripherals_[address] != nullptr) {
    throw ConfigError("in-process I2C bus", "address", "a peripheral is already attached at " + hex_address(address));
  }
  peripherals_[address] = &peripheral;
}

void InProcessI2cBus::detach(std::uint8_t address) {
  if (address > 0x7F) {
    throw ConfigError("in-process I2C bus", "address", hex_address(address) + " is not a 7-bit address");
  }
  std::lock_guard lock(mutex_);
  peripherals_[address] = nullptr;
}

I2cResult InProcessI2cBus::write(std::uint8_t address, std::span<const std::uint8_t> tx) {
  return transact(address, tx, {}, true, false);
}

I2cResult InProcessI2cBus::read(std::uint8_t address, std::span<std::uint8_t> rx) {
  return transact(address, {}, rx, false, true);
}

I2cResult InProcessI2cBus::write_read(std::uint8_t address, std::span<const std::uint8_t> tx,
                                      std::span<std::uint8_t> rx) {
  return transact(address, tx, rx, true, true);
}

I2cResult InProcessI2cBus::transact(std::uint8_t address, std::span<const std::uint8_t> tx,
                                    std::span<std::uint8_t> rx, bool has_write, bool has_read) {
  std::lock_guard lock(mutex_);
  I2cPeripheral* peripheral = address <= 0x7F ? peripherals_[address] : nullptr;
  if (peripheral == nullptr) {
    std::fill(rx.begin(), rx.end(), std::uint8_t{0xFF});
    record(address, tx, rx, I2cStatus::kNack);
    return I2cResult::failure(I2cStatus::kNack, "no device at " + hex_address(address));
  }

  auto fault_it = faults_.find(address);
  I2cFault* fault = fault_it == faults_.end() ? nullptr : &fault_it->second;
  if (fault != nullptr && !has_read &&
      (fault->kind == I2cFaultKind::kShortRead || fault->kind == I2cFaultKind::kStuck)) {
    fault = nullptr;  // these only touch transactions that read
  }
  auto use_up = [&] {
    if (fault->transactions != I2cFault::kUntilCleared && --fault->transactions <= 0) faults_.erase(fault_it);
  };

  if (fault != nullptr && (fault->kind == I2cFaultKind::kNack || fault->kind == I2cFaultKind::kTimeout)) {
    const bool nack = fault->kind == I2cFaultKind::kNack;
    use_up();
    std::fill(rx.begin(), rx.end(), std::uint8_t{0xFF});
    const I2cStatus status = nack ? I2cStatus::kNack : I2cStatus::kTimeout;
    record(address, tx, rx, status);
    return I2cResult::failure(status, std::string("injected ") + (nack ? "NACK" : "timeout") + " at " +
                                          hex_address(address));
  }

  if (has_write) peripheral->receive(tx);
  if (!has_read) {
    record(address, tx, rx, I2cStatus::kOk);
    return I2cResult::success();
  }
  if (fault != nullptr && fault->kind == I2cFaultKind::kShortRead) {
    const std::size_t delivered = std::min(fault->short_read_bytes, rx.size());
    use_up();
    peripheral->transmit(rx.first(delivered));
    std::fill(rx.begin() + static_cast<std::ptrdiff_t>(delivered), rx.end(), std::uint8_t{0xFF});
    record(address, tx, rx, I2cStatus::kShortRead);
    return I2cResult::failure(I2cStatus::kShortRead, "injected short read at " + hex_address(address) + ": " +
                                                         std::to_string(delivered) + " of " +
                                                         std::to_string(rx.size()) + " bytes");
  }
  peripheral->transmit(rx);
  if (fault != nullptr && fault->kind == I2cFaultKind::kStuck) {
    std::fill(rx.begin(), rx.end(), fault->stuck_value);
    use_up();
  }
  record(address, tx, rx, I2cStatus::kOk);
  return I2cResult::success();
}

void InProcessI2cBus::record(std::uint8_t address, std::span<const std::uint8_t> tx,
                             std::span<const std::uint8_t> rx, I2cStatus status) {
  if (!parameters_.record_transfers) return;
  log_.push_back(I2cTransfer{address, {tx.begin(), tx.end()}, {rx.begin(), rx.end()}, status});
}

void InProcessI2cBus::inject(std::uint8_t address, I2cFault fault) {
  std::lock_guard lock(mutex_);
  if (fault.transactions == 0) {
    faults_.erase(address);
    return;
  }
  faults_[address] = fault;
}

void InProcessI2cBus::clear_fault(std::uint8_t address) {
  std::lock_guard lock(mutex_);
  faults_.erase(address);
}

std::vector<I2cTransfer> InProcessI2cBus::transfers() const {
  std::lock_guard lock(mutex_);
  return log_;
}

void InProcessI2cBus::clear_transfers() {
  std::lock_guard lock(mutex_);
  log_.clear();
}

void InProcessI2cBus::set_record_transfers(bool record) {
  std::lock_guard lock(mutex_);
  parameters_.record_transfers = record;
}

}  // namespace ganglion::devices
