// Event ingress (runtime/ingress.h): entry stamps, canonical drain order, growth beyond the reserve.
#include <gtest/gtest.h>

#include <tuple>
#include <vector>

#include "runtime/ingress.h"

namespace ganglion {
namespace {

using runtime::Event;
using runtime::EventKind;
using runtime::Ingress;

std::vector<std::tuple<Tick, runtime::SourceId, std::uint64_t, std::int64_t>> keys(std::span<const Event> events) {
  std::vector<std::tuple<Tick, runtime::SourceId, std::uint64_t, std::int64_t>> out;
  for (const Event& e : events) out.emplace_back(e.tick, e.source, e.sequence, e.code);
  return out;
}

TEST(Ingress, SourceIdsAreDenseInRegistrationOrder) {
  Ingress ingress;
  EXPECT_EQ(ingress.add_source("imu"), 0u);
  EXPECT_EQ(ingress.add_source("servos"), 1u);
  EXPECT_EQ(ingress.source_count(), 2u);
  EXPECT_EQ(ingress.source_name(1), "servos");
}

TEST(Ingress, PostStampsTheEntryTickAndThePerSourceSequence) {
  Ingress ingress;
  const auto a = ingress.add_source("a");
  const auto b = ingress.add_source("b");
  const Event first = ingress.post(a, EventKind::kReward, 7, {0.5});
  EXPECT_EQ(first.tick, 0);
  EXPECT_EQ(first.source, a);
  EXPECT_EQ(first.sequence, 0u);
  EXPECT_EQ(first.kind, EventKind::kReward);
  EXPECT_EQ(first.code, 7);
  EXPECT_EQ(first.value[0], 0.5);
  EXPECT_EQ(ingress.post(b, EventKind::kStop).sequence, 0u);
  EXPECT_EQ(ingress.post(a, EventKind::kStop).sequence, 1u);
}

TEST(Ingress, DrainReturnsTickSourceSequenceOrderAndClosesTheTick) {
  Ingress ingress;
  const auto a = ingress.add_source("a");
  const auto b = ingress.add_source("b");
  ingress.post(b, EventKind::kUser, 1);
  ingress.post(a, EventKind::kUser, 2);
  ingress.post(b, EventKind::kUser, 3);
  ingress.post(a, EventKind::kUser, 4);
  const auto drained = keys(ingress.drain(0));
  const decltype(drained) expected = {{0, a, 0, 2}, {0, a, 1, 4}, {0, b, 0, 1}, {0, b, 1, 3}};
  EXPECT_EQ(drained, expected);
  // Tick 0 is closed: later posts enter tick 1, and tick 0's events are not drained twice.
  EXPECT_EQ(ingress.entry_tick(), 1);
  EXPECT_EQ(ingress.post(a, EventKind::kUser, 5).tick, 1);
  const auto next = keys(ingress.drain(1));
  const decltype(next) expected_next = {{1, a, 2, 5}};
  EXPECT_EQ(next, expected_next);
  EXPECT_TRUE(ingress.drain(2).empty());
}

TEST(Ingress, GrowthBeyondTheReserveIsCountedAndLosesNothing) {
  Ingress ingress(2);
  const auto a = ingress.add_source("a");
  for (int i = 0; i < 5; ++i) ingress.post(a, EventKind::kUser, i);
  const auto drained = ingress.drain(0);
  ASSERT_EQ(drained.size(), 5u);
  for (std::size_t i = 0; i < drained.size(); ++i) EXPECT_EQ(drained[i].code, static_cast<std::int64_t>(i));
  const Ingress::Stats stats = ingress.stats();
  EXPECT_EQ(stats.posted, 5u);
  EXPECT_EQ(stats.drained, 5u);
  // Posts 3 and 5 found the buffer full (capacity 2, then 4 after libstdc++ doubles it).
  EXPECT_EQ(stats.growths, 2u);
}

TEST(Ingress, WithinTheReserveNothingGrows) {
  Ingress ingress(8);
  const auto a = ingress.add_source("a");
  for (int tick = 0; tick < 3; ++tick) {
    for (int i = 0; i < 8; ++i) ingress.post(a, EventKind::kUser, i);
    ingress.drain(tick);
  }
  EXPECT_EQ(ingress.stats().growths, 0u);
}

TEST(Ingress, PostFromAnUnregisteredSourceIsAConfigError) {
  Ingress ingress;
  ingress.add_source("a");
  try {
    ingress.post(3, EventKind::kUser);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "ingress: field 'source': post from unregistered source id 3");
  }
  EXPECT_THROW(ingress.source_name(1), ConfigError);
}

TEST(Ingress, RestoredSequenceNumbersContinueWhereTheCheckpointLeft) {
  Ingress ingress;
  const auto a = ingress.add_source("a");
  const auto b = ingress.add_source("b");
  ingress.restore_sequence_numbers({12, 40});
  ingress.set_entry_tick(99);
  const Event from_a = ingress.post(a, EventKind::kUser);
  const Event from_b = ingress.post(b, EventKind::kUser);
  EXPECT_EQ(from_a.sequence, 12u);
  EXPECT_EQ(from_b.sequence, 40u);
  EXPECT_EQ(from_a.tick, 99);
  const std::vector<std::uint64_t> next = {13, 41};
  EXPECT_EQ(ingress.sequence_numbers(), next);
}

TEST(Ingress, TheWakerSeesEachEventAfterItIsQueued) {
  Ingress ingress;
  const auto a = ingress.add_source("a");
  std::vector<std::uint64_t> seen;
  ingress.set_waker([&](const Event& e) {
    seen.push_back(e.sequence);
    EXPECT_EQ(ingress.stats().posted, e.sequence + 1);  // already queued
  });
  ingress.post(a, EventKind::kUser);
  ingress.post(a, EventKind::kUser);
  const std::vector<std::uint64_t> expected = {0, 1};
  EXPECT_EQ(seen, expected);
}

}  // namespace
}  // namespace ganglion
