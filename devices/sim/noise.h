// ganglion/devices/sim/noise.h — sensor noise for the simulated bodies (internal).
//
// gaussian_noise(seed, channel, sequence, sigma): N(0, sigma²) by Box–Muller from two counter-based uniforms
// keyed by (seed, stream kUserStreamBase + 0x5B0D00 + channel, 2·sequence and 2·sequence + 1); exactly 0 when
// sigma is 0.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "runtime/random.h"

namespace ganglion::devices::sim {

inline double gaussian_noise(std::uint64_t seed, std::uint64_t channel, std::int64_t sequence, double sigma) {
  if (sigma == 0.0) return 0.0;
  const std::uint64_t stream = runtime::stream_id(runtime::RandomStream::kUserStreamBase, 0x5B0D00 + channel);
  const auto counter = static_cast<std::uint64_t>(sequence) * 2;
  const double u1 = 1.0 - runtime::random_uniform(seed, stream, counter);  // (0, 1]
  const double u2 = runtime::random_uniform(seed, stream, counter + 1);
  return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace ganglion::devices::sim
