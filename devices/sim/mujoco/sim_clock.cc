#include "devices/sim/mujoco/sim_clock.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace ganglion::devices::sim::mujoco {

std::size_t SimTimerService::run_due(SimClock::time_point now) {
  std::size_t run = 0;
  for (;;) {
    SimTimer* next = nullptr;
    for (SimTimer* timer : armed_) {
      if (timer->expiry_ > now) continue;
      if (next == nullptr || timer->expiry_ < next->expiry_ ||
          (timer->expiry_ == next->expiry_ && timer->order_ < next->order_)) {
        next = timer;
      }
    }
    if (next == nullptr) return run;
    disarm(next);
    SimWaitHandler handler = std::move(next->handler_);
    handler(boost::system::error_code());
    ++run;
  }
}

void SimTimerService::shutdown() {
  for (SimTimer* timer : armed_) timer->handler_ = SimWaitHandler();
  armed_.clear();
}

void SimTimerService::arm(SimTimer* timer) {
  timer->order_ = next_order_++;
  armed_.push_back(timer);
}

bool SimTimerService::disarm(SimTimer* timer) {
  const auto it = std::find(armed_.begin(), armed_.end(), timer);
  if (it == armed_.end()) return false;
  *it = armed_.back();
  armed_.pop_back();
  return true;
}

std::size_t SimTimer::cancel() {
  if (!service_->disarm(this)) return 0;
  boost::asio::post(executor_, [handler = std::move(handler_)]() mutable {
    handler(boost::asio::error::operation_aborted);
  });
  return 1;
}

void SimTimer::arm(SimWaitHandler handler) {
  if (handler_) {
    std::fputs("ganglion: SimTimer::async_wait while a wait is pending (one wait per timer)\n", stderr);
    std::abort();
  }
  handler_ = std::move(handler);
  service_->arm(this);
}

}  // namespace ganglion::devices::sim::mujoco
