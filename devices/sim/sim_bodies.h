// ganglion/devices/sim/sim_bodies.h — the simulated bodies by name: "paper" (the paper's rule table) and
// "quasistatic" (RaspClaws geometry, no dynamics).
//
// make_sim_body(name, seed) builds one; ConfigError("body", "name", ...) for any other name, listing these.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "devices/body.h"

namespace ganglion::devices::sim {

std::unique_ptr<Body> make_sim_body(std::string_view name, std::uint64_t seed);
std::vector<std::string> sim_body_names();

}  // namespace ganglion::devices::sim
