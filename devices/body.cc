#include "devices/body.h"

#include <cmath>
#include <string>


namespace ganglion::devices {

std::array<double, 6> encode_report(const MovementReport& r) {
  return {r.gyro_initial, r.gyro_final, r.visual_motion, r.accel, r.yaw, static_cast<double>(r.legs)};
}

MovementReport decode_report(const runtime::Event& event) {
  if (event.kind != runtime::EventKind::kMovementDone) {
    throw ConfigError("movement report", "kind", "event kind " + std::to_string(static_cast<int>(event.kind)) +
                                                     " is not kMovementDone");
  }
  const double legs = event.value[5];
  if (!(legs >= 0.0 && legs <= 63.0) || legs != std::floor(legs)) {
    throw ConfigError("movement report", "value[5] (legs)", "must be an integer leg set 0..63, got " +
                                                                std::to_string(legs));
  }
  MovementReport r;
  r.sequence = event.code;
  r.gyro_initial = event.value[0];
  r.gyro_final = event.value[1];
  r.visual_motion = event.value[2];
  r.accel = event.value[3];
  r.yaw = event.value[4];
  r.legs = static_cast<std::uint8_t>(legs);
  return r;
}

void Body::activate(runtime::Ingress& ingress) {
  ingress_ = &ingress;
  source_ = ingress.add_source("body." + std::string(name()));
}

void Body::post_report(const MovementReport& report) {
  if (ingress_ == nullptr) {
    throw ConfigError("body '" + std::string(name()) + "'", "ingress", "command() before activate()");
  }
  ingress_->post(source_, runtime::EventKind::kMovementDone, report.sequence, encode_report(report));
}

}  // namespace ganglion::devices
