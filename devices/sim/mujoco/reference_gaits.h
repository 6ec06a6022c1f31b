// ganglion/devices/sim/mujoco/reference_gaits.h — fixed gaits to compare a learned gait with, and the
// physics summary a run folder gets.
//
// Contract
//   reference_gait(name)  the leg sets of one cycle, commanded one per movement (legs as devices/raspclaws.h):
//     tripod  {1,3,5}, {2,4,6}                        (Adeept's gait: two alternating tripods)
//     wave    {3}, {2}, {1}, {4}, {5}, {6}            (one leg at a time, rear to front, right then left)
//     ripple  {3,5}, {2,6}, {1,4}                      (two legs at a time, one per side)
//     four    {1,2,4,5}, {3,6}                         (a 4-leg lift on a line of support, then the other two:
//                                                       what losing balance looks like, for the docs)
//     drop    {1,2,3,4,5,6}, {}                        (every leg lifts: the body drops flat on its belly)
//   Any other name throws ConfigError("gait", "name", ...) listing these.
//   walk_reference_gait(body, gait, seconds, ingress)  commands the cycle repeatedly until the body's
//     simulated time has advanced by `seconds`; the body must be activated on `ingress`, whose movement
//     reports are drained after each command. Returns the movements made.
//   physics_summary_json(stats)  the JSON object text with forward_m, mean_speed_mps, max_tilt_deg, falls,
//     simulated_seconds, movements (for summary.json).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "devices/sim/mujoco/mujoco_body.h"

namespace ganglion::devices::sim::mujoco {

std::vector<std::uint8_t> reference_gait(std::string_view name);
std::vector<std::string> reference_gait_names();

std::int64_t walk_reference_gait(MujocoBody& body, std::string_view gait, double seconds, runtime::Ingress& ingress);

struct PhysicsSummary {
  double forward_m = 0.0;
  double mean_speed_mps = 0.0;
  double max_tilt_deg = 0.0;
  std::int64_t falls = 0;
  double simulated_seconds = 0.0;
  std::int64_t movements = 0;
};
// Over the time since `since_seconds` (the body's time when the run began).
PhysicsSummary physics_summary(const PhysicsStats& stats, double since_seconds = 0.0);
std::string physics_summary_json(const PhysicsSummary& summary);

}  // namespace ganglion::devices::sim::mujoco
