// Counter-based random numbers (runtime/random.h): pure functions of (seed, stream, counter), and per
// stream exactly SplitMix64's output sequence.
#include <gtest/gtest.h>

#include <cstdint>

#include "runtime/random.h"

namespace ganglion {
namespace {

using runtime::CounterRng;
using runtime::mix64;
using runtime::random_bits;
using runtime::random_uniform;

// SplitMix64 as published (Steele, Lea, Flood 2014; Vigna's C version), written out independently.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

TEST(Random, MixIsOneSplitMix64StepFromStateZero) {
  // The first output of SplitMix64 seeded with 0.
  EXPECT_EQ(mix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(mix64(0), SplitMix64(0).next());
}

TEST(Random, DrawsOfOneStreamAreSplitMix64sSequence) {
  const std::uint64_t seed = 42;
  const std::uint64_t stream = runtime::stream_id(runtime::RandomStream::kNeuron, 7);
  SplitMix64 reference(mix64(seed ^ mix64(stream + 0x632BE59BD9B4E019ULL)));
  for (std::uint64_t counter = 0; counter < 1000; ++counter) {
    ASSERT_EQ(random_bits(seed, stream, counter), reference.next()) << "counter " << counter;
  }
}

TEST(Random, ADrawDependsOnlyOnSeedStreamAndCounter) {
  const std::uint64_t first = random_bits(1, 2, 3);
  random_bits(9, 9, 9);
  EXPECT_EQ(random_bits(1, 2, 3), first);
  EXPECT_NE(random_bits(2, 2, 3), first);
  EXPECT_NE(random_bits(1, 3, 3), first);
  EXPECT_NE(random_bits(1, 2, 4), first);
}

TEST(Random, CounterRngReadsTheSameDrawsInCounterOrder) {
  CounterRng rng(5, 6, 10);
  for (std::uint64_t counter = 10; counter < 20; ++counter) EXPECT_EQ(rng.next_bits(), random_bits(5, 6, counter));
  EXPECT_EQ(rng.counter(), 20u);
}

TEST(Random, UniformIsTheTop53BitsScaledIntoTheUnitInterval) {
  for (std::uint64_t counter = 0; counter < 10000; ++counter) {
    const double u = random_uniform(3, 4, counter);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(u, static_cast<double>(random_bits(3, 4, counter) >> 11) * 0x1.0p-53);
  }
}

}  // namespace
}  // namespace ganglion
