// ganglion/devices/sim/sim_bodies.h — the simulated bodies by name: "paper" (the paper's rule table) and
// "quasistatic" (RaspClaws geometry, no dynamics).
//
// make_sim_body(name, seed) builds one; ConfigError("body", "name", ...) for any other name, listing these.
// KinematicBody is what both share: a pose and a movement counter, which are all their checkpoint state.
#pragma once

#include <cstdint>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "devices/body.h"

namespace ganglion::devices::sim {

class KinematicBody : public Body {
 public:
  BodyPose pose() const override { return pose_; }
  std::vector<std::byte> save_state() const override;
  void restore_state(std::span<const std::byte> bytes) override;

 protected:
  BodyPose pose_;
  std::int64_t sequence_ = 0;
};

std::unique_ptr<Body> make_sim_body(std::string_view name, std::uint64_t seed);
std::vector<std::string> sim_body_names();

}  // namespace ganglion::devices::sim
