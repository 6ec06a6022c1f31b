// ganglion/devices/step_sequencer.h — the step primitive: one movement cycle of the legs, on asio timers.
//
// Contract
//   start_step(swing)   swing = the legs whose CPG neurons fired (LegSet bit n−1 is leg n, raspclaws.h).
//                       Three phases, each run to completion before the next:
//                         lift   swing legs: lift +lift_counts            (stance legs hold)
//                         swing  swing legs: swing +swing_counts (forward); stance legs: swing
//                                −swing_counts (push back); lifts hold
//                         lower  swing legs: lift 0 (down)
//                       so after a step the swing legs stand forward and the stance legs back, ready for
//                       the other tripod's step. With RaspClaws' defaults that is +90 lift, ±35 swing.
//                       When the last phase is done it posts kMovementDone through the servos' port:
//                       code = step number (from 0), value[0] = the LegSet as a number, value[1] = how many
//                       legs swung. Returns false, and does nothing, while a sequence is running.
//   start_step(swing, done)  the same, but calls done(status) at the end instead of posting, also when a
//                       fault stopped it: for a body that posts its own movement report (sensor readings).
//   start_safe_stance(done)  one phase: every servo to its safe-stance target; then done(status).
//   Timing    every timing constant is in StepTiming, and one timer runs the whole sequence: a phase
//             calls ServoArray::update() (one slew step), waits update_period and repeats until the
//             servos reach the targets; after the update that reaches them it waits settle_time (for the
//             servos to arrive), then the next phase starts. A phase with nothing to move takes no time.
//             Waits re-arm at the previous expiry + delay, so a sequence does not drift.
//   Faults    a failed servo write is reported by the ServoArray (kFault through its port); the sequence
//             stops there and posts no kMovementDone (a sequence with a completion calls done with the
//             status).
//   cancel()  stops a running sequence where it is (no event, no completion).
//   Threads   every member runs on the executor given at construction, the one the ServoArray is used
//             on. Cancel and let the io_context finish the pending handler before destroying it.
//   Timer is any asio basic_waitable_timer (steady_timer by default), so a simulated clock can drive it.
#pragma once

#include <bitset>
#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>

#include <boost/asio/steady_timer.hpp>

#include "devices/servo_array.h"

namespace ganglion::devices {

using LegSet = std::bitset<raspclaws::kLegCount>;
// A LegSet from leg numbers 1..6 (others abort: a broken invariant).
LegSet leg_set(std::initializer_list<int> legs);

struct StepTiming {
  std::chrono::nanoseconds update_period = std::chrono::milliseconds(20);  // one slew step per 50 Hz frame
  std::chrono::nanoseconds settle_time = std::chrono::milliseconds(40);    // after a phase's last write
};

struct StepParameters {
  int lift_counts = 90;   // logical lift of a swinging leg (Adeept's gait)
  int swing_counts = 35;  // forward for swinging legs, back for stance legs
  StepTiming timing;

  void validate() const;  // throws ConfigError("step", field, ...)
};

template <class Timer = boost::asio::steady_timer>
class StepSequencer {
 public:
  using executor_type = typename Timer::executor_type;
  using Completion = std::function<void(const DeviceStatus&)>;

  StepSequencer(const executor_type& executor, ServoArray& servos, StepParameters parameters = {})
      : servos_(servos), parameters_(parameters), timer_(executor) {
    parameters_.validate();
  }
  StepSequencer(const StepSequencer&) = delete;
  StepSequencer& operator=(const StepSequencer&) = delete;

  bool start_step(LegSet swing_legs, Completion done = nullptr) {
    if (busy()) return false;
    swing_ = swing_legs;
    completion_ = std::move(done);
    begin(Phase::kLift);
    return true;
  }

  bool start_safe_stance(Completion done) {
    if (busy()) return false;
    completion_ = std::move(done);
    begin(Phase::kSafeStance);
    return true;
  }

  void cancel() {
    ++generation_;
    phase_ = Phase::kIdle;
    timer_.cancel();
  }

  bool busy() const { return phase_ != Phase::kIdle; }
  std::uint64_t steps_completed() const { return steps_completed_; }
  const StepParameters& parameters() const { return parameters_; }

 private:
  enum class Phase { kIdle, kLift, kSwing, kLower, kSafeStance };

  void begin(Phase phase) {
    phase_ = phase;
    next_expiry_ = Timer::clock_type::now();
    set_targets(phase);
    run_update();
  }

  void set_targets(Phase phase) {
    if (phase == Phase::kSafeStance) {
      servos_.set_safe_stance_targets();
      return;
    }
    for (const raspclaws::Leg& leg : raspclaws::kLegs) {
      const bool swings = swing_.test(static_cast<std::size_t>(leg.number - 1));
      switch (phase) {
        case Phase::kLift:
          if (swings) servos_.set_target(leg.lift_channel, parameters_.lift_counts);
          break;
        case Phase::kSwing:
          servos_.set_target(leg.swing_channel, swings ? parameters_.swing_counts : -parameters_.swing_counts);
          break;
        case Phase::kLower:
          if (swings) servos_.set_target(leg.lift_channel, 0);
          break;
        default: break;
      }
    }
  }

  void run_update() {
    const ServoUpdate update = servos_.update();
    if (!update.status.ok()) {
      finish(update.status);
      return;
    }
    if (!update.settled) {
      wait(parameters_.timing.update_period);
    } else if (update.writes > 0) {
      wait_then_advance(parameters_.timing.settle_time);
    } else {
      advance();
    }
  }

  void wait(std::chrono::nanoseconds delay) { arm(delay, false); }
  void wait_then_advance(std::chrono::nanoseconds delay) { arm(delay, true); }

  void arm(std::chrono::nanoseconds delay, bool then_advance) {
    next_expiry_ += std::chrono::duration_cast<typename Timer::clock_type::duration>(delay);
    timer_.expires_at(next_expiry_);
    timer_.async_wait([this, generation = generation_, then_advance](const boost::system::error_code& error) {
      if (error || generation != generation_) return;
      if (then_advance) {
        advance();
      } else {
        run_update();
      }
    });
  }

  void advance() {
    switch (phase_) {
      case Phase::kLift:
        phase_ = Phase::kSwing;
        break;
      case Phase::kSwing:
        phase_ = Phase::kLower;
        break;
      default:
        finish(DeviceStatus::success());
        return;
    }
    set_targets(phase_);
    run_update();
  }

  void finish(const DeviceStatus& status) {
    const bool was_step = phase_ != Phase::kSafeStance;
    phase_ = Phase::kIdle;
    Completion done = std::move(completion_);
    completion_ = nullptr;
    if (was_step && status.ok()) {
      if (!done) {
        servos_.port().post(runtime::EventKind::kMovementDone, static_cast<std::int64_t>(steps_completed_),
                            {static_cast<double>(swing_.to_ulong()), static_cast<double>(swing_.count())});
      }
      ++steps_completed_;
    }
    if (done) done(status);
  }

  // Parameters.
  ServoArray& servos_;
  StepParameters parameters_;
  // State (executor only).
  Timer timer_;
  typename Timer::time_point next_expiry_{};
  Phase phase_ = Phase::kIdle;
  LegSet swing_;
  Completion completion_;
  std::uint64_t generation_ = 0;  // bumped by cancel(), so a handler already queued does nothing
  std::uint64_t steps_completed_ = 0;
};

extern template class StepSequencer<boost::asio::steady_timer>;

}  // namespace ganglion::devices
