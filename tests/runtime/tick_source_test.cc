// RealTimeTickSource's schedule, paced by a fake clock: exact deadlines, overruns and skipped periods,
// with no sleeping and nothing that depends on the machine's speed.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "kernels/sources.h"
#include "runtime/simulator.h"
#include "runtime/tick_source.h"

namespace ganglion {
namespace {

using std::chrono::milliseconds;

// Time moves only when a test advances it (the tick's work) or a wait reaches its deadline.
class FakeClock final : public runtime::PacingClock {
 public:
  time_point now() override { return now_; }
  void wait_until(boost::asio::io_context&, time_point deadline) override {
    deadlines.push_back(deadline - start);
    if (deadline > now_) now_ = deadline;
  }
  void advance(std::chrono::nanoseconds work) { now_ += work; }
  std::chrono::nanoseconds elapsed() const { return now_ - start; }

  const time_point start = time_point{} + std::chrono::hours(1);
  std::vector<std::chrono::nanoseconds> deadlines;  // each wait's deadline, from the start

 private:
  time_point now_ = start;
};

runtime::Network one_neuron_network() {
  runtime::NetworkBuilder b;
  b.add_group<kernels::RelaySource>("sink", 1, {});
  return std::move(b).build();
}

// A one-neuron run paced by a fake clock, whose io work per tick `work(tick)` advances the clock.
class RealTimeTickSourceOnAFakeClock : public ::testing::Test {
 protected:
  template <class Work>
  runtime::RealTimeTickSource::Stats run(std::chrono::nanoseconds period, Tick ticks, Work work) {
    runtime::RealTimeTickSource source(clock, period);
    sim.add_output_hook([this, work](runtime::IoPhase& io) { clock.advance(work(io.tick())); });
    sim.run(ticks, source);
    return source.stats();
  }

  runtime::Network net = one_neuron_network();
  runtime::Simulator sim{net};
  FakeClock clock;
};

TEST_F(RealTimeTickSourceOnAFakeClock, OverrunsSkipWholePeriodsAndKeepThePhase) {
  // Ticks 2 and 4 take 70 ms of io work, the others none.
  const auto stats = run(milliseconds(20), 7, [](Tick t) { return milliseconds(t == 2 || t == 4 ? 70 : 0); });
  EXPECT_EQ(stats.ticks, 7u);
  EXPECT_EQ(stats.overruns, 2u);
  // Tick 2 ends at 110 ms, past its 60 ms deadline: 80 and 100 are skipped. Tick 4 ends at 190 ms: 160, 180.
  EXPECT_EQ(stats.missed_periods, 4u);
  const std::vector<std::chrono::nanoseconds> expected = {milliseconds(20),  milliseconds(40),  milliseconds(100),
                                                          milliseconds(120), milliseconds(180), milliseconds(200),
                                                          milliseconds(220)};
  EXPECT_EQ(clock.deadlines, expected);
  EXPECT_EQ(clock.elapsed(), milliseconds(220));
}

TEST_F(RealTimeTickSourceOnAFakeClock, WorkWithinThePeriodNeitherOverrunsNorDrifts) {
  const auto stats = run(milliseconds(10), 100, [](Tick) { return milliseconds(7); });
  EXPECT_EQ(stats.ticks, 100u);
  EXPECT_EQ(stats.overruns, 0u);
  EXPECT_EQ(stats.missed_periods, 0u);
  // The first deadline is one period after the first pace (which follows tick 0's 7 ms of work).
  EXPECT_EQ(clock.deadlines.front(), milliseconds(17));
  EXPECT_EQ(clock.deadlines.back(), milliseconds(17 + 99 * 10));
  EXPECT_EQ(clock.elapsed(), milliseconds(17 + 99 * 10));
}

TEST_F(RealTimeTickSourceOnAFakeClock, WorkOfExactlyOnePeriodIsNotAnOverrun) {
  const auto stats = run(milliseconds(5), 4, [](Tick t) { return milliseconds(t > 0 ? 5 : 0); });
  EXPECT_EQ(stats.overruns, 0u);
  EXPECT_EQ(stats.missed_periods, 0u);
  EXPECT_EQ(clock.elapsed(), milliseconds(20));
}

TEST(RealTimeTickSource, RejectsAPeriodThatIsNotPositive) {
  FakeClock clock;
  EXPECT_THROW(runtime::RealTimeTickSource(clock, milliseconds(0)), ConfigError);
  boost::asio::io_context io;
  EXPECT_THROW(runtime::RealTimeTickSource(io, milliseconds(-1)), ConfigError);
}

TEST(SteadyPacingClock, NeverReturnsBeforeTheDeadline) {
  boost::asio::io_context io;
  runtime::SteadyPacingClock clock(io);
  const auto deadline = clock.now() + milliseconds(3);
  clock.wait_until(io, deadline);
  EXPECT_GE(clock.now(), deadline);
}

}  // namespace
}  // namespace ganglion
