#include "devices/sim/sim_bodies.h"

#include "devices/body_state.h"
#include "devices/sim/paper_body.h"
#include "devices/sim/quasistatic_body.h"

namespace ganglion::devices::sim {

std::vector<std::byte> KinematicBody::save_state() const {
  BodyStateBytes out;
  out.put(sequence_);
  out.put(pose_);
  return std::move(out).take();
}

void KinematicBody::restore_state(std::span<const std::byte> bytes) {
  BodyStateReader in{bytes, std::string(name())};
  sequence_ = in.get<std::int64_t>();
  pose_ = in.get<BodyPose>();
  in.finish();
}

std::unique_ptr<Body> make_sim_body(std::string_view name, std::uint64_t seed) {
  if (name == "paper") {
    PaperBodyParams p;
    p.seed = seed;
    return std::make_unique<PaperBody>(p);
  }
  if (name == "quasistatic") {
    QuasistaticBodyParams p;
    p.seed = seed;
    return std::make_unique<QuasistaticBody>(p);
  }
  throw ConfigError("body", "name", "unknown simulated body '" + std::string(name) + "' (known: paper, quasistatic)");
}

std::vector<std::string> sim_body_names() { return {"paper", "quasistatic"}; }

}  // namespace ganglion::devices::sim
