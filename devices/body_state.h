// ganglion/devices/body_state.h — plain values packed into, and read back from, a body's checkpoint section.
//
// BodyStateBytes::put(v) appends the bytes of a trivially copyable value; BodyStateReader::get<T>() reads
// them back in the same order, with ConfigError naming the body when the section is too short, and finish()
// when bytes are left over.
#pragma once

#include <cstddef>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "runtime/types.h"

namespace ganglion::devices {

struct BodyStateBytes {
  std::vector<std::byte> bytes;
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  std::vector<std::byte> take() && { return std::move(bytes); }
};

struct BodyStateReader {
  std::span<const std::byte> bytes;
  std::string body;
  std::size_t at = 0;
  template <class T>
    requires std::is_trivially_copyable_v<T>
  T get() {
    if (at + sizeof(T) > bytes.size()) {
      throw ConfigError("body '" + body + "'", "state", "checkpoint section is too short");
    }
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  void finish() const {
    if (at != bytes.size()) throw ConfigError("body '" + body + "'", "state", "checkpoint section has extra bytes");
  }
};

}  // namespace ganglion::devices
