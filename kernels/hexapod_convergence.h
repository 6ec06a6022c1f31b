// ganglion/kernels/hexapod_convergence.h — the tripod-window convergence detector (docs/hexapod.md).
//
// Contract
//   observe(tick, legs) is called once per tick, in tick order, with the fired set (bit k = leg k+1).
//   A tick is "in the window" when its set is a tripod ({1,3,5} = 0b010101 or {2,4,6} = 0b101010) and, unless it
//   starts the window, differs from the previous tick's set (the tripods alternate). The window is the current
//   run of such ticks. The run is converged when the window has lasted window_ticks (K = 10) ticks and is still
//   open; the convergence tick is the first tick of that window, i.e. of the window that lasts to the end of
//   the run. A tick that breaks the alternation closes the window (it may open a new one if it is a tripod).
// State is plain data (Snapshot) so the app can checkpoint it.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "runtime/types.h"

namespace ganglion::kernels {

inline constexpr std::uint8_t kTripodOdd = 0b010101;   // legs 1, 3, 5
inline constexpr std::uint8_t kTripodEven = 0b101010;  // legs 2, 4, 6

class TripodConvergence {
 public:
  struct Snapshot {
    Tick window_start = -1;      // first tick of the open window, −1 when none
    std::int64_t window_length = 0;
    std::uint8_t last_legs = 0;
    Tick last_tick = -1;
  };

  explicit TripodConvergence(std::int64_t window_ticks = 10);

  void observe(Tick tick, std::uint8_t legs);
  bool converged() const { return snapshot_.window_length >= window_ticks_; }
  // First tick of the window that lasts to now, if it is at least K ticks long.
  std::optional<Tick> convergence_tick() const {
    return converged() ? std::optional<Tick>(snapshot_.window_start) : std::nullopt;
  }
  std::int64_t window_ticks() const { return window_ticks_; }
  const Snapshot& snapshot() const { return snapshot_; }
  void restore(const Snapshot& s) { snapshot_ = s; }

 private:
  std::int64_t window_ticks_;
  Snapshot snapshot_;
};

}  // namespace ganglion::kernels
