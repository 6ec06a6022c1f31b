#include "runtime/tick_source.h"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>

namespace ganglion::runtime {
namespace {

// An io_context that ran out of work is stopped until restarted; pacing must not inherit that.
void poll_ready(boost::asio::io_context& io) {
  if (io.stopped()) io.restart();
  io.poll();
  if (io.stopped()) io.restart();
}

std::chrono::nanoseconds checked_period(std::chrono::nanoseconds period) {
  if (period <= std::chrono::nanoseconds::zero()) {
    throw ConfigError("real-time tick source", "period", "must be positive");
  }
  return period;
}

}  // namespace

bool FreeRunningTickSource::pace(boost::asio::io_context& io) {
  poll_ready(io);
  return true;
}

void SteadyPacingClock::wait_until(boost::asio::io_context& io, time_point deadline) {
  timer_.expires_at(deadline);
  bool fired = false;
  poll_ready(io);
  timer_.async_wait([&fired](const boost::system::error_code&) { fired = true; });
  while (!fired) io.run_one();
}

RealTimeTickSource::RealTimeTickSource(boost::asio::io_context& io, std::chrono::nanoseconds period)
    : own_clock_(std::make_unique<SteadyPacingClock>(io)), clock_(*own_clock_), period_(checked_period(period)) {}

RealTimeTickSource::RealTimeTickSource(PacingClock& clock, std::chrono::nanoseconds period)
    : clock_(clock), period_(checked_period(period)) {}

bool RealTimeTickSource::pace(boost::asio::io_context& io) {
  const auto now = clock_.now();
  if (!started_) {
    // The first tick's deadline is one period after the first pace; later ones follow on the grid.
    deadline_ = now + period_;
    started_ = true;
  } else {
    deadline_ += period_;
    if (deadline_ < now) {
      ++stats_.overruns;
      while (deadline_ + period_ <= now) {
        deadline_ += period_;
        ++stats_.missed_periods;
      }
    }
  }
  ++stats_.ticks;
  clock_.wait_until(io, deadline_);
  return true;
}

TriggeredTickSource::TriggeredTickSource(Ingress& ingress, boost::asio::io_context& io, EventKind trigger,
                                         std::chrono::nanoseconds timeout)
    : io_(io), trigger_(trigger), timeout_(timeout) {
  ingress.set_waker([this](const Event& event) {
    if (event.kind != trigger_) return;
    // Sequentially consistent on both sides: either pace() sees the new count, or we see it waiting.
    triggers_.fetch_add(1);
    // Wake a pace() blocked in run_one; when nobody waits (a synchronous body), post nothing.
    if (waiting_.load()) boost::asio::post(io_, [] {});
  });
}

bool TriggeredTickSource::pace(boost::asio::io_context& io) {
  poll_ready(io);
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  // Keeps run_one_for blocking (not returning at once) while no other work is queued.
  auto guard = boost::asio::make_work_guard(io);
  waiting_.store(true);
  while (triggers_.load() == consumed_) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      waiting_.store(false);
      timed_out_ = true;
      return false;
    }
    io.run_one_for(deadline - now);
  }
  waiting_.store(false);
  ++consumed_;
  return true;
}

}  // namespace ganglion::runtime
