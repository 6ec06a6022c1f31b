// ganglion/runtime/random.h — counter-based random numbers.
//
// A draw is a pure function of (seed, stream, counter): no generator state is carried between
// draws, so a run gives the same numbers at any thread count and after a checkpoint resume, as
// long as each consumer derives its stream and counter from stable identities (a neuron id, a
// synapse id, a tick). mix64 is one step of SplitMix64 (add the golden gamma, then its finaliser):
// Steele, Lea, Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014. For a fixed
// (seed, stream), the draws at counters 0, 1, 2, ... are exactly SplitMix64's output sequence from
// the state mix64(seed ^ mix64(stream + constant)), and that sequence passes TestU01's BigCrush
// (same paper). Nothing is claimed for the correlation between different streams; they start from
// hashed states.
#pragma once

#include <cstdint>

namespace ganglion::runtime {

__extension__ using uint128 = unsigned __int128;

constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return mix64(mix64(seed ^ mix64(stream + 0x632BE59BD9B4E019ULL)) + counter * 0x9E3779B97F4A7C15ULL);
}

// Uniform in [0, 1), 53 random bits.
constexpr double random_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return static_cast<double>(random_bits(seed, stream, counter) >> 11) * 0x1.0p-53;
}

// Streams used by the runtime itself. Kernels and apps pick streams from kUserStreamBase on, so
// that their draws never coincide with the runtime's.
enum class RandomStream : std::uint64_t {
  kConnectivity = 1ULL << 56,
  kWeightInit = 2ULL << 56,
  kDelayInit = 3ULL << 56,
  kNeuron = 4ULL << 56,
  kLearning = 5ULL << 56,
  kUserStreamBase = 16ULL << 56,
};

constexpr std::uint64_t stream_id(RandomStream base, std::uint64_t index) {
  return static_cast<std::uint64_t>(base) + index;
}

// A sequential view over one stream, for loops that draw many numbers in a fixed order.
class CounterRng {
 public:
  constexpr CounterRng(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter = 0)
      : seed_(seed), stream_(stream), counter_(counter) {}
  constexpr std::uint64_t next_bits() { return random_bits(seed_, stream_, counter_++); }
  constexpr double uniform() { return static_cast<double>(next_bits() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for n < 2^32).
  constexpr std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<uint128>(next_bits()) * n) >> 64);
  }
  constexpr std::uint64_t counter() const { return counter_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
  std::uint64_t counter_;
};

}  // namespace ganglion::runtime
