#include "devices/sim/mujoco/reference_gaits.h"

#include <cstdio>

namespace ganglion::devices::sim::mujoco {
namespace {

std::uint8_t legs(std::initializer_list<int> numbers) {
  unsigned mask = 0;
  for (int n : numbers) mask |= 1u << (n - 1);
  return static_cast<std::uint8_t>(mask);
}

}  // namespace

std::vector<std::uint8_t> reference_gait(std::string_view name) {
  if (name == "tripod") return {legs({1, 3, 5}), legs({2, 4, 6})};
  if (name == "wave") return {legs({3}), legs({2}), legs({1}), legs({4}), legs({5}), legs({6})};
  if (name == "ripple") return {legs({3, 5}), legs({2, 6}), legs({1, 4})};
  if (name == "four") return {legs({1, 2, 4, 5}), legs({3, 6})};
  if (name == "drop") return {legs({1, 2, 3, 4, 5, 6}), 0};
  throw ConfigError("gait", "name", "unknown gait '" + std::string(name) + "' (known: tripod, wave, ripple, four, drop)");
}

std::vector<std::string> reference_gait_names() { return {"tripod", "wave", "ripple", "four", "drop"}; }

std::int64_t walk_reference_gait(MujocoBody& body, std::string_view gait, double seconds, runtime::Ingress& ingress) {
  const std::vector<std::uint8_t> cycle = reference_gait(gait);
  const double end = body.world().time() + seconds;
  std::int64_t movements = 0;
  Tick tick = 0;
  while (body.world().time() < end) {
    body.command(cycle[static_cast<std::size_t>(movements) % cycle.size()], tick);
    ingress.drain(tick++);
    ++movements;
  }
  return movements;
}

PhysicsSummary physics_summary(const PhysicsStats& stats, double since_seconds) {
  PhysicsSummary s;
  s.simulated_seconds = stats.seconds - since_seconds;
  s.forward_m = stats.forward_m;
  s.mean_speed_mps = s.simulated_seconds > 0 ? stats.forward_m / s.simulated_seconds : 0.0;
  s.max_tilt_deg = stats.max_tilt_deg;
  s.falls = stats.falls;
  s.movements = stats.movements;
  return s;
}

std::string physics_summary_json(const PhysicsSummary& s) {
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"forward_m\": %.6f, \"mean_speed_mps\": %.6f, \"max_tilt_deg\": %.3f, \"falls\": %lld, "
                "\"simulated_seconds\": %.3f, \"movements\": %lld}",
                s.forward_m, s.mean_speed_mps, s.max_tilt_deg, static_cast<long long>(s.falls), s.simulated_seconds,
                static_cast<long long>(s.movements));
  return text;
}

}  // namespace ganglion::devices::sim::mujoco
