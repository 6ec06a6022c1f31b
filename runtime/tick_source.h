// ganglion/runtime/tick_source.h — what paces the ticks.
//
// The io phase of every tick runs: output hooks (they see the tick's spikes), then the tick source's
// pace(), then the ingress drain, then input hooks (they see the tick's events in canonical order).
// pace() is where a run waits: not at all (free-running), for the tick's period (real-time), or for
// an event (triggered: the hexapod's "movement done"). It returns false to end the run.
//
//   FreeRunningTickSource  as fast as possible; runs ready Asio handlers without blocking.
//   RealTimeTickSource     deadlines on a fixed grid, each the previous one + period, so the schedule
//                          never drifts. A tick whose work ends after its deadline is an overrun; missed
//                          periods are skipped (counted), keeping the original phase. It reads the time
//                          from a PacingClock: by default SteadyPacingClock, an asio::steady_timer that
//                          runs the io_context's handlers while it waits; tests pass a fake one.
//   TriggeredTickSource    the next tick starts when an event of the given kind has entered the
//                          ingress; waits at most `timeout`, then ends the run with timed_out() set.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstdint>
#include <memory>

#include "runtime/ingress.h"

namespace ganglion::runtime {

class TickSource {
 public:
  virtual ~TickSource() = default;
  virtual bool pace(boost::asio::io_context& io) = 0;
};

class FreeRunningTickSource final : public TickSource {
 public:
  bool pace(boost::asio::io_context& io) override;
};

// Where RealTimeTickSource reads the time and waits.
class PacingClock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  virtual ~PacingClock() = default;
  virtual time_point now() = 0;
  // Returns once `deadline` has passed (at once if it has), running ready handlers of `io` meanwhile.
  virtual void wait_until(boost::asio::io_context& io, time_point deadline) = 0;
};

class SteadyPacingClock final : public PacingClock {
 public:
  explicit SteadyPacingClock(boost::asio::io_context& io) : timer_(io) {}
  time_point now() override { return std::chrono::steady_clock::now(); }
  void wait_until(boost::asio::io_context& io, time_point deadline) override;

 private:
  boost::asio::steady_timer timer_;
};

class RealTimeTickSource final : public TickSource {
 public:
  struct Stats {
    std::uint64_t ticks = 0;
    std::uint64_t overruns = 0;        // ticks whose work finished after their deadline
    std::uint64_t missed_periods = 0;  // whole periods skipped to catch up after overruns
  };

  // Paced by the steady clock, waiting on `io`.
  RealTimeTickSource(boost::asio::io_context& io, std::chrono::nanoseconds period);
  // Paced by `clock`, which must outlive the source.
  RealTimeTickSource(PacingClock& clock, std::chrono::nanoseconds period);
  bool pace(boost::asio::io_context& io) override;
  const Stats& stats() const { return stats_; }
  std::chrono::nanoseconds period() const { return period_; }

 private:
  std::unique_ptr<PacingClock> own_clock_;  // the default clock; empty when one was passed in
  PacingClock& clock_;
  std::chrono::nanoseconds period_;
  bool started_ = false;
  PacingClock::time_point deadline_{};  // of the tick being paced
  Stats stats_;
};

class TriggeredTickSource final : public TickSource {
 public:
  // Registers itself as the ingress waker; construct it before devices start posting.
  TriggeredTickSource(Ingress& ingress, boost::asio::io_context& io, EventKind trigger,
                      std::chrono::nanoseconds timeout = std::chrono::seconds(30));
  bool pace(boost::asio::io_context& io) override;
  bool timed_out() const { return timed_out_; }

 private:
  boost::asio::io_context& io_;
  EventKind trigger_;
  std::chrono::nanoseconds timeout_;
  std::atomic<std::uint64_t> triggers_{0};  // trigger events that have entered
  std::uint64_t consumed_ = 0;              // trigger events that started a tick
  std::atomic<bool> waiting_{false};
  bool timed_out_ = false;
};

}  // namespace ganglion::runtime
