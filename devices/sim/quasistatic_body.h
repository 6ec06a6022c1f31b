// ganglion/devices/sim/quasistatic_body.h — a geometric, quasi-static body with RaspClaws dimensions.
//
// Contract
//   Feet rest at fixed positions around the body (x forward, y left, m; defaults sized from the RaspClaws:
//   front/rear feet at x = ±0.09, y = ±0.08, middle feet at y = ±0.10). Legs in `legs` swing; the others
//   stand. Balance holds while the centre of mass (com_x, com_y) lies inside the stance feet's support
//   polygon with at least `stability_margin` to every edge (a polygon of fewer than 3 feet never holds).
//   When it holds, the swing legs carry the body forward by stride · min(1, swing legs / 3) and turn it by
//   yaw_per_leg · (right swing legs − left swing legs) (a leg swung on one side pushes the body towards the
//   other). When it does not, the legs are taken back: no progress, and the body tips at
//   tip_rate + tip_gain · (margin shortfall) rad/s.
//   Readings: gyro_initial = noise; gyro_final = tip + noise; visual_motion = progress·cos(yaw)/stride + noise;
//   yaw = turn + noise; accel = gravity (+ tip_accel when tipping) + noise. Noise σ per channel defaults to
//   small but non-zero values, drawn from the counter RNG keyed by (seed, channel, sequence).
#pragma once

#include <array>

#include "devices/body.h"
#include "devices/sim/sim_bodies.h"

namespace ganglion::devices::sim {

struct QuasistaticBodyParams {
  // Foot (x, y) per leg 1..6 (right_I, right_II, right_III, left_III, left_II, left_I), m.
  std::array<std::array<double, 2>, 6> feet{{{0.09, -0.08}, {0.0, -0.10}, {-0.09, -0.08},
                                              {-0.09, 0.08}, {0.0, 0.10}, {0.09, 0.08}}};
  double com_x = 0.0;              // centre of mass, m
  double com_y = 0.0;
  double stability_margin = 0.01;  // m
  double stride = 0.04;            // m per full (3-leg) step
  double yaw_per_leg = 0.08;       // rad per unbalanced swing leg
  double tip_rate = 0.8;           // rad/s when balance is lost
  double tip_gain = 10.0;          // extra rad/s per m of margin shortfall
  double tip_accel = 3.0;          // m/s²
  double gravity = 9.81;           // m/s²
  double gyro_noise = 0.05;        // σ, rad/s
  double visual_noise = 0.05;      // σ, strides
  double yaw_noise = 0.01;         // σ, rad
  double accel_noise = 0.1;        // σ, m/s²
  std::uint64_t seed = 1;
};

void validate(const QuasistaticBodyParams& params, std::string_view where);

// Signed distance from (px, py) to the boundary of the convex hull of `points` (positive inside), m;
// −infinity when fewer than 3 points are given.
double support_margin(std::span<const std::array<double, 2>> points, double px, double py);

class QuasistaticBody final : public KinematicBody {
 public:
  explicit QuasistaticBody(QuasistaticBodyParams params);
  std::string_view name() const override { return "quasistatic"; }
  void command(std::uint8_t legs, Tick tick) override;

  MovementReport simulate(std::uint8_t legs, std::int64_t sequence) const;
  // The stance margin for this swing set (m), without noise.
  double margin(std::uint8_t legs) const;

 private:
  QuasistaticBodyParams params_;
  std::array<double, 64> margins_{};  // per swing set, computed once at configure time
};

}  // namespace ganglion::devices::sim
