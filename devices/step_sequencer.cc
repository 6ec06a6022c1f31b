#include "devices/step_sequencer.h"

#include "runtime/check.h"
#include "runtime/types.h"

namespace ganglion::devices {

LegSet leg_set(std::initializer_list<int> legs) {
  LegSet set;
  for (int number : legs) {
    if (raspclaws::leg(number) == nullptr) runtime::invariant_failure("leg_set", "leg out of 1..6");
    set.set(static_cast<std::size_t>(number - 1));
  }
  return set;
}

void StepParameters::validate() const {
  if (lift_counts <= 0) throw ConfigError("step", "lift_counts", "must be positive");
  if (swing_counts < 0) throw ConfigError("step", "swing_counts", "must not be negative");
  if (timing.update_period <= std::chrono::nanoseconds::zero()) {
    throw ConfigError("step", "timing.update_period", "must be positive");
  }
  if (timing.settle_time < std::chrono::nanoseconds::zero()) {
    throw ConfigError("step", "timing.settle_time", "must not be negative");
  }
}

template class StepSequencer<boost::asio::steady_timer>;

}  // namespace ganglion::devices
