#include "devices/pca9685.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "runtime/check.h"
#include "runtime/types.h"

namespace ganglion::devices {

using namespace pca9685;

namespace {

std::string hex(std::uint8_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", static_cast<unsigned>(value));
  return text;
}

}  // namespace

void Pca9685Parameters::validate() const {
  if (addresses.empty()) throw ConfigError("PCA9685", "addresses", "at least one address to probe is needed");
  for (std::uint8_t address : addresses) {
    if (address < 0x08 || address > 0x77) {
      throw ConfigError("PCA9685", "addresses", hex(address) + " is not a usable 7-bit address");
    }
  }
  if (!(oscillator_hz > 0)) throw ConfigError("PCA9685", "oscillator_hz", "must be positive");
  if (!(frequency_hz > 0)) throw ConfigError("PCA9685", "frequency_hz", "must be positive");
  const int prescale = Pca9685::prescale_for(frequency_hz, oscillator_hz);
  if (prescale < kMinimumPrescale || prescale > 255) {
    throw ConfigError("PCA9685", "frequency_hz",
                      std::to_string(frequency_hz) + " Hz needs prescale " + std::to_string(prescale) +
                          ", outside 3..255 (about 24..1526 Hz with the internal oscillator)");
  }
  if (restart_delay < std::chrono::microseconds(500)) {
    throw ConfigError("PCA9685", "restart_delay", "must be at least 500 us (datasheet oscillator start-up)");
  }
}

Pca9685::Pca9685(I2cBus& bus, Pca9685Parameters parameters, Delay delay)
    : bus_(bus), parameters_(std::move(parameters)), delay_(std::move(delay)) {
  parameters_.validate();
  if (!delay_) throw ConfigError("PCA9685", "delay", "a delay function is needed");
}

int Pca9685::prescale_for(double frequency_hz, double oscillator_hz) {
  return static_cast<int>(std::lround(oscillator_hz / (kCountsPerPeriod * frequency_hz))) - 1;
}

double Pca9685::frequency_hz() const {
  if (prescale_ == 0) return 0.0;
  return parameters_.oscillator_hz / (kCountsPerPeriod * (prescale_ + 1.0));
}

DeviceStatus Pca9685::probe() {
  std::string tried;
  std::string last_problem;
  for (std::uint8_t candidate : parameters_.addresses) {
    const std::array<std::uint8_t, 1> pointer{kMode1};
    std::array<std::uint8_t, 1> mode1{};
    const I2cResult result = bus_.write_read(candidate, pointer, mode1);
    if (result.ok()) {
      address_ = candidate;
      return DeviceStatus::success();
    }
    tried.append(tried.empty() ? "" : ", ").append(hex(candidate));
    last_problem = std::string(i2c_status_name(result.status));
    if (!result.message.empty()) last_problem += " (" + result.message + ")";
  }
  return DeviceStatus::failure(FaultCode::kDeviceNotFound,
                               "PCA9685 not found on " + std::string(bus_.name()) + ": tried " + tried +
                                   ", last: " + last_problem +
                                   "; check power, SDA (GPIO2) and SCL (GPIO3), and `i2cdetect -y 1`");
}

DeviceStatus Pca9685::not_probed() const {
  return DeviceStatus::failure(FaultCode::kDeviceNotFound, "PCA9685: used before configure() found it");
}

DeviceStatus Pca9685::write(std::initializer_list<std::uint8_t> bytes, const char* operation) {
  std::array<std::uint8_t, 5> buffer{};
  std::size_t size = 0;
  for (std::uint8_t b : bytes) buffer[size++] = b;
  const I2cResult result = bus_.write(address_, std::span<const std::uint8_t>(buffer.data(), size));
  if (result.ok()) return DeviceStatus::success();
  return DeviceStatus::from_bus(result, device_label("PCA9685", address_), operation);
}

DeviceStatus Pca9685::configure() {
  if (DeviceStatus status = probe(); !status.ok()) return status;
  if (DeviceStatus status = write({kMode2, kOutputTotemPole}, "write MODE2"); !status.ok()) return status;
  if (DeviceStatus status = write({kMode1, mode1_}, "write MODE1"); !status.ok()) return status;
  return set_frequency(parameters_.frequency_hz);
}

DeviceStatus Pca9685::set_frequency(double frequency_hz) {
  if (!found()) return not_probed();
  Pca9685Parameters wanted = parameters_;
  wanted.frequency_hz = frequency_hz;
  wanted.validate();
  const int prescale = prescale_for(frequency_hz, parameters_.oscillator_hz);
  const auto sleep = static_cast<std::uint8_t>(mode1_ | kSleep);
  const auto restart = static_cast<std::uint8_t>(mode1_ | kRestart);
  if (DeviceStatus status = write({kMode1, sleep}, "sleep for prescale"); !status.ok()) return status;
  if (DeviceStatus status = write({kPrescale, static_cast<std::uint8_t>(prescale)}, "write PRESCALE"); !status.ok()) {
    return status;
  }
  if (DeviceStatus status = write({kMode1, mode1_}, "wake"); !status.ok()) return status;
  delay_(parameters_.restart_delay);
  if (DeviceStatus status = write({kMode1, restart}, "restart"); !status.ok()) return status;
  prescale_ = prescale;
  return DeviceStatus::success();
}

DeviceStatus Pca9685::set_channel(int channel, std::uint16_t on_count, std::uint16_t off_count) {
  if (!found()) return not_probed();
  if (channel < 0 || channel >= kChannels || on_count >= kCountsPerPeriod || off_count >= kCountsPerPeriod) {
    runtime::invariant_failure("Pca9685::set_channel", "channel or count out of range");
  }
  return write({channel_base(channel), static_cast<std::uint8_t>(on_count & 0xFF),
                static_cast<std::uint8_t>(on_count >> 8), static_cast<std::uint8_t>(off_count & 0xFF),
                static_cast<std::uint8_t>(off_count >> 8)},
               "write channel");
}

DeviceStatus Pca9685::set_full_off(int channel) {
  if (!found()) return not_probed();
  if (channel < 0 || channel >= kChannels) runtime::invariant_failure("Pca9685::set_full_off", "channel out of range");
  return write({static_cast<std::uint8_t>(channel_base(channel) + 3), kFullOnOff}, "channel full off");
}

DeviceStatus Pca9685::all_off() {
  if (!found()) return not_probed();
  return write({kAllLedOffH, kFullOnOff}, "all off");
}

}  // namespace ganglion::devices
