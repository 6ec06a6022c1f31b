#include "devices/sim/paper_body.h"

#include <cmath>
#include <string>

#include "devices/sim/noise.h"

namespace ganglion::devices::sim {

void validate(const PaperBodyParams& p, std::string_view where) {
  const std::string w(where);
  auto non_negative = [&](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0) throw ConfigError(w, field, "must be finite and >= 0, got " + std::to_string(v));
  };
  non_negative(p.tip_rate, "tip_rate");
  non_negative(p.tip_accel, "tip_accel");
  non_negative(p.stride, "stride");
  non_negative(p.gravity, "gravity");
  non_negative(p.gyro_noise, "gyro_noise");
  non_negative(p.visual_noise, "visual_noise");
  non_negative(p.accel_noise, "accel_noise");
}

PaperBody::PaperBody(PaperBodyParams params) : params_(params) { validate(params_, "paper body"); }

MovementReport PaperBody::simulate(std::uint8_t legs, std::int64_t sequence) const {
  legs &= 0x3F;
  const bool tripod = legs == 0b010101 || legs == 0b101010;
  const bool lost = legs != 0 && !tripod;
  const std::uint64_t seed = params_.seed;
  MovementReport r;
  r.sequence = sequence;
  r.legs = legs;
  r.gyro_initial = gaussian_noise(seed, 0, sequence, params_.gyro_noise);
  r.gyro_final = (lost ? params_.tip_rate : 0.0) + gaussian_noise(seed, 1, sequence, params_.gyro_noise);
  r.visual_motion = (tripod ? 1.0 : 0.0) + gaussian_noise(seed, 2, sequence, params_.visual_noise);
  r.accel = params_.gravity + (lost ? params_.tip_accel : 0.0) + gaussian_noise(seed, 3, sequence, params_.accel_noise);
  r.yaw = 0.0;
  return r;
}

void PaperBody::command(std::uint8_t legs, Tick) {
  const MovementReport r = simulate(legs, sequence_++);
  if (r.legs == 0b010101 || r.legs == 0b101010) pose_.x += params_.stride;
  post_report(r);
}

}  // namespace ganglion::devices::sim
