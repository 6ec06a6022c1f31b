// The checkpoint byte format (runtime/checkpoint_format.h), in particular the ledger section that
// GANGLION_ENERGY_COUNTS expands: nine little-endian u64 in the canonical count order.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "runtime/checkpoint_format.h"
#include "runtime/energy_profile.h"

namespace ganglion {
namespace {

using runtime::CheckpointReader;
using runtime::CheckpointWriter;
using runtime::Counts;

Counts distinct_counts() {
  Counts c;
  c.spikes = 1;
  c.synaptic_operations = 2;
  c.neuron_updates_active = 3;
  c.neuron_updates_inactive = 4;
  c.learning_updates = 5;
  c.routed_messages = 6;
  c.hops_east_west = 7;
  c.hops_north_south = 8;
  c.ticks = 9;
  return c;
}

TEST(CheckpointFormat, TheLedgerIsNineU64InCanonicalCountOrder) {
  static_assert(sizeof(Counts) == runtime::kCountKindCount * sizeof(std::uint64_t));
  CheckpointWriter out;
  out.counts(distinct_counts());
  const std::vector<std::byte> image = out.finish();
  constexpr std::size_t header = sizeof runtime::kCheckpointMagic + sizeof(std::uint32_t);
  ASSERT_EQ(image.size(), header + 9 * sizeof(std::uint64_t) + sizeof(std::uint64_t));
  for (std::uint64_t k = 0; k < 9; ++k) {
    std::uint64_t value = 0;
    std::memcpy(&value, image.data() + header + k * sizeof value, sizeof value);
    EXPECT_EQ(value, k + 1) << runtime::count_name(static_cast<runtime::CountKind>(k));
  }
}

TEST(CheckpointFormat, LedgerReadsBackAsWritten) {
  CheckpointWriter out;
  out.counts(distinct_counts());
  out.u64(77);
  CheckpointReader in(out.finish(), "test");
  EXPECT_EQ(in.counts(), distinct_counts());
  EXPECT_EQ(in.u64(), 77u);
  in.finish();
}

TEST(CheckpointFormat, ACorruptedByteFailsTheChecksum) {
  CheckpointWriter out;
  out.counts(distinct_counts());
  std::vector<std::byte> image = out.finish();
  image[20] ^= std::byte{1};
  try {
    CheckpointReader in(image, "state.ckpt");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "checkpoint state.ckpt: field 'contents': checksum mismatch (file is corrupt or truncated)");
  }
}

TEST(Counts, ArithmeticCoversEveryCount) {
  const Counts a = distinct_counts();
  const Counts twice = a + a;
  for (const auto kind : runtime::count_kinds()) {
    EXPECT_EQ(runtime::count_value(twice, kind), 2 * runtime::count_value(a, kind)) << runtime::count_name(kind);
  }
  EXPECT_EQ(twice - a, a);
  EXPECT_EQ(a.hops(), 15u);
}

}  // namespace
}  // namespace ganglion
