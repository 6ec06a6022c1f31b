// ganglion/runtime/types.h — vocabulary types shared by every layer.
//
// Tick       integer model time; one tick is one Loihi-style time step.
// NeuronId   global neuron index: groups are numbered in the order they are added, and a group's
//            neurons are contiguous from the group's first id.
// ConfigError is thrown at a boundary where input can be wrong (a network description, a file, a flag).
// Its message always names where the problem is (group, projection, file:line) and which field.
// DeviceFault is thrown when a device fails at run time (a servo board stops answering): the input
// was fine, the hardware was not. It is not a ConfigError, so an app can catch the two apart. Broken
// invariants are neither: they abort (runtime/check.h).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace ganglion {

using Tick = std::int64_t;
using NeuronId = std::uint32_t;
using GroupId = std::uint32_t;
using ProjectionId = std::uint32_t;

class ConfigError : public std::runtime_error {
 public:
  // `where` names the object (e.g. "group 'exc'"), `field` the offending field, `what` the problem.
  ConfigError(const std::string& where, const std::string& field, const std::string& what)
      : std::runtime_error(where + ": field '" + field + "': " + what), where_(where), field_(field) {}
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}

  const std::string& where() const { return where_; }
  const std::string& field() const { return field_; }

 private:
  std::string where_;
  std::string field_;
};

class DeviceFault : public std::runtime_error {
 public:
  // `device` names the device (e.g. "PCA9685 at 0x40"), `what` the failure.
  DeviceFault(const std::string& device, const std::string& what)
      : std::runtime_error(device + ": " + what), device_(device) {}

  const std::string& device() const { return device_; }

 private:
  std::string device_;
};

}  // namespace ganglion
