// ganglion/runtime/integer_flag.h — the one reader of integer flags, and the bounds programs share
// (docs/reliability.md, "Flags").
//
// Contract
//   parse_integer_flag<T>(text, min, max) reads `text` straight into T with std::from_chars, so a value
//   that does not fit T is out of range, never wrapped or narrowed after the check ("4294967297" for an
//   int32 flag is refused, not 1), and accepts it when min <= value <= max; otherwise std::nullopt.
//   integer_range_refusal(text, min, max) is the refusal, and integer_flag_message(flag, text, min, max) the line
//   every program prints: "--refractory: expected an integer in [0, 2147483647], got '4294967297'"
//   The bounds are checked before anything is allocated from the value.
#pragma once

#include <charconv>
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/checkpoint_format.h"

namespace ganglion::runtime {

inline constexpr std::uint64_t kMaxSeedsPerSweep = 100'000;  // each seed keeps its results until the end
inline constexpr unsigned kMaxThreads = 256;                 // worker threads of one process
inline constexpr Tick kMaxTicks = kMaxCheckpointTick;        // 2^40: a run's length, in ticks

template <std::integral T>
std::optional<T> parse_integer_flag(std::string_view text, T min, T max) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() || value < min || value > max) {
    return std::nullopt;
  }
  return value;
}

template <std::integral T>
std::string integer_range_refusal(std::string_view text, T min, T max) {
  return "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" +
         std::string(text) + "'";
}

template <std::integral T>
std::string integer_flag_message(std::string_view flag, std::string_view text, T min, T max) {
  return std::string(flag) + ": " + integer_range_refusal(text, min, max);
}

}  // namespace ganglion::runtime
