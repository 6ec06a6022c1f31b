// ganglion/devices/sim/paper_body.h — the rule-table body: exactly the paper's assumptions (docs/hexapod.md).
//
// Contract
//   An empty leg set or a tripod ({1,3,5}, {2,4,6}) keeps balance; any other non-empty set loses it.
//   Only a tripod moves the body forward, by one stride. Readings:
//     gyro_initial = noise, gyro_final = (balance lost ? tip_rate : 0) + noise       (rad/s)
//     visual_motion = (tripod ? 1 : 0) + noise                                         (strides)
//     accel = gravity (+ tip_accel when balance lost) + noise, yaw = 0 + noise
//   Noise is N(0, σ) per channel, σ = 0 by default so the body is the exact rule table of Fig. 6 and Fig. 7.
#pragma once

#include "devices/body.h"
#include "devices/sim/sim_bodies.h"

namespace ganglion::devices::sim {

struct PaperBodyParams {
  double tip_rate = 1.0;       // gyro magnitude when balance is lost, rad/s (above any sane G_thresh)
  double tip_accel = 3.0;      // extra accelerometer magnitude when balance is lost, m/s²
  double stride = 0.04;        // m per tripod step (RaspClaws: ±35 counts of swing ≈ 4 cm)
  double gravity = 9.81;       // m/s²
  double gyro_noise = 0.0;     // σ, rad/s
  double visual_noise = 0.0;   // σ, strides
  double accel_noise = 0.0;    // σ, m/s²
  std::uint64_t seed = 1;      // noise stream seed
};

void validate(const PaperBodyParams& params, std::string_view where);

class PaperBody final : public KinematicBody {
 public:
  explicit PaperBody(PaperBodyParams params);
  std::string_view name() const override { return "paper"; }
  void command(std::uint8_t legs, Tick tick) override;

  // The report this body gives for `legs` with noise drawn for movement `sequence` (no state change).
  MovementReport simulate(std::uint8_t legs, std::int64_t sequence) const;

 private:
  PaperBodyParams params_;
};

}  // namespace ganglion::devices::sim
