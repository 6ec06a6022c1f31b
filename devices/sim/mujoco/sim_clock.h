// ganglion/devices/sim/mujoco/sim_clock.h — simulated time, and timers on it, so physics drives the drivers.
//
// Contract
//   SimTime      one simulation's clock: a time in nanoseconds since the simulation began, advanced only by
//                the simulation (advance_to; never backwards). It is a value owned by the body, not a global.
//   SimClock     a Clock whose now() reads the SimTime bound to the calling thread by a SimClock::Binding (RAII:
//                binds on construction, restores the previous binding on destruction, so bodies nest and
//                every thread of a sweep has its own). Drivers ask Timer::clock_type::now() statically, hence the
//                binding. Outside any binding now() is the epoch (0). This thread-local pointer is the only state
//                the clock has; it is set only by the code that runs the simulation's io_context on that thread.
//   SimTimer     the part of boost::asio::basic_waitable_timer's interface that StepSequencer<Timer> and
//                ImuSampler<Timer> use (expires_at, expires_after, expiry, async_wait, cancel), on simulated time.
//                Its waits live in the io_context's SimTimerService, not in asio's reactor: asio's timers need
//                the epoll reactor, whose poll costs an epoll_wait and a timerfd_settime system call per physics
//                step, which was 40 % of a physics run's time. At most one wait per timer is pending (a second
//                async_wait before the first completes is a broken invariant, and aborts).
//                  expires_at / expires_after / cancel  cancel a pending wait: its handler is posted to the
//                      executor with boost::asio::error::operation_aborted, as asio does. Each returns the number
//                      of waits cancelled (0 or 1).
//   SimTimerService::run_due(now)  calls, on the calling thread, the handler of every wait whose expiry ≤ now, in
//                expiry order (ties in the order the waits were made), with a success code; a handler that arms a
//                wait already due is run in the same call. Returns the number run. The simulation calls it after
//                every physics step, then polls the io_context for posted handlers: timers fire exactly when
//                simulated time passes their expiry, deterministically and as fast as the CPU allows.
//   Handlers are stored in place (up to SimWaitHandler::kCapacity bytes, checked at compile time): a wait
//   allocates nothing.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/asio/error.hpp>
#include <boost/asio/execution_context.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/system/error_code.hpp>

namespace ganglion::devices::sim::mujoco {

class SimTime {
 public:
  std::chrono::nanoseconds now() const { return now_; }
  // Moves time forward to `t` (no-op when t is not later).
  void advance_to(std::chrono::nanoseconds t) {
    if (t > now_) now_ = t;
  }
  void reset(std::chrono::nanoseconds t) { now_ = t; }  // restore_state only

 private:
  std::chrono::nanoseconds now_{0};
};

struct SimClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<SimClock, duration>;
  static constexpr bool is_steady = true;

  static time_point now() noexcept { return time_point(bound_ != nullptr ? bound_->now() : duration::zero()); }

  class Binding {
   public:
    explicit Binding(const SimTime& time) : previous_(bound_) { bound_ = &time; }
    ~Binding() { bound_ = previous_; }
    Binding(const Binding&) = delete;
    Binding& operator=(const Binding&) = delete;

   private:
    const SimTime* previous_;
  };

 private:
  static inline thread_local const SimTime* bound_ = nullptr;
};

// A move-only void(const error_code&) callable stored in place.
class SimWaitHandler {
 public:
  static constexpr std::size_t kCapacity = 48;

  SimWaitHandler() = default;
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, SimWaitHandler>>>
  explicit SimWaitHandler(F&& f) {
    using T = std::decay_t<F>;
    static_assert(sizeof(T) <= kCapacity && alignof(T) <= alignof(std::max_align_t),
                  "a SimTimer handler must fit SimWaitHandler::kCapacity bytes");
    static_assert(std::is_nothrow_move_constructible_v<T>, "a SimTimer handler must be nothrow movable");
    new (storage_) T(std::forward<F>(f));
    ops_ = &kOps<T>;
  }
  SimWaitHandler(SimWaitHandler&& other) noexcept { take(other); }
  SimWaitHandler& operator=(SimWaitHandler&& other) noexcept {
    if (this != &other) {
      reset();
      take(other);
    }
    return *this;
  }
  SimWaitHandler(const SimWaitHandler&) = delete;
  SimWaitHandler& operator=(const SimWaitHandler&) = delete;
  ~SimWaitHandler() { reset(); }

  explicit operator bool() const { return ops_ != nullptr; }
  // Calls the handler once and empties this.
  void operator()(const boost::system::error_code& error) {
    SimWaitHandler self(std::move(*this));
    self.ops_->invoke(self.storage_, error);
  }

 private:
  struct Ops {
    void (*invoke)(void*, const boost::system::error_code&);
    void (*move)(void* to, void* from) noexcept;
    void (*destroy)(void*) noexcept;
  };
  template <class T>
  static constexpr Ops kOps{
      [](void* p, const boost::system::error_code& e) { (*static_cast<T*>(p))(e); },
      [](void* to, void* from) noexcept { new (to) T(std::move(*static_cast<T*>(from))); },
      [](void* p) noexcept { static_cast<T*>(p)->~T(); }};

  void take(SimWaitHandler& other) noexcept {
    if (other.ops_ == nullptr) return;
    other.ops_->move(storage_, other.storage_);
    ops_ = other.ops_;
    other.reset();
  }
  void reset() noexcept {
    if (ops_ != nullptr) ops_->destroy(storage_);
    ops_ = nullptr;
  }

  alignas(std::max_align_t) std::byte storage_[kCapacity];
  const Ops* ops_ = nullptr;
};

class SimTimer;

class SimTimerService final : public boost::asio::execution_context::service {
 public:
  static inline boost::asio::execution_context::id id;

  explicit SimTimerService(boost::asio::execution_context& context) : service(context) { armed_.reserve(16); }

  std::size_t run_due(SimClock::time_point now);
  std::size_t pending() const { return armed_.size(); }

 private:
  friend class SimTimer;
  void shutdown() override;
  void arm(SimTimer* timer);
  bool disarm(SimTimer* timer);

  std::vector<SimTimer*> armed_;  // timers with a pending wait, in no order
  std::uint64_t next_order_ = 0;
};

class SimTimer {
 public:
  using executor_type = boost::asio::io_context::executor_type;
  using clock_type = SimClock;
  using duration = SimClock::duration;
  using time_point = SimClock::time_point;

  explicit SimTimer(const executor_type& executor)
      : executor_(executor), service_(&boost::asio::use_service<SimTimerService>(executor.context())) {}
  SimTimer(const SimTimer&) = delete;
  SimTimer& operator=(const SimTimer&) = delete;
  ~SimTimer() { service_->disarm(this); }

  time_point expiry() const { return expiry_; }
  std::size_t expires_at(time_point t) {
    const std::size_t cancelled = cancel();
    expiry_ = t;
    return cancelled;
  }
  std::size_t expires_after(duration d) { return expires_at(clock_type::now() + d); }
  std::size_t cancel();

  template <class Handler>
  void async_wait(Handler&& handler) {
    arm(SimWaitHandler(std::forward<Handler>(handler)));
  }

 private:
  friend class SimTimerService;
  void arm(SimWaitHandler handler);

  executor_type executor_;
  SimTimerService* service_;
  time_point expiry_{};
  std::uint64_t order_ = 0;  // when the pending wait was made, for ties
  SimWaitHandler handler_;
};

}  // namespace ganglion::devices::sim::mujoco
