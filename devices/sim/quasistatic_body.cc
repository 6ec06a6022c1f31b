#include "devices/sim/quasistatic_body.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "devices/sim/noise.h"

namespace ganglion::devices::sim {

void validate(const QuasistaticBodyParams& p, std::string_view where) {
  const std::string w(where);
  auto non_negative = [&](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0) throw ConfigError(w, field, "must be finite and >= 0, got " + std::to_string(v));
  };
  for (const auto& f : p.feet) {
    if (!std::isfinite(f[0]) || !std::isfinite(f[1])) throw ConfigError(w, "feet", "foot positions must be finite");
  }
  if (!std::isfinite(p.com_x) || !std::isfinite(p.com_y)) throw ConfigError(w, "com_x", "centre of mass must be finite");
  non_negative(p.stability_margin, "stability_margin");
  non_negative(p.stride, "stride");
  if (!std::isfinite(p.yaw_per_leg)) throw ConfigError(w, "yaw_per_leg", "must be finite");
  non_negative(p.tip_rate, "tip_rate");
  non_negative(p.tip_gain, "tip_gain");
  non_negative(p.tip_accel, "tip_accel");
  non_negative(p.gravity, "gravity");
  non_negative(p.gyro_noise, "gyro_noise");
  non_negative(p.visual_noise, "visual_noise");
  non_negative(p.yaw_noise, "yaw_noise");
  non_negative(p.accel_noise, "accel_noise");
}

double support_margin(std::span<const std::array<double, 2>> points, double px, double py) {
  if (points.size() < 3) return -std::numeric_limits<double>::infinity();
  // Convex hull (Andrew's monotone chain), counter-clockwise.
  std::vector<std::array<double, 2>> pts(points.begin(), points.end());
  std::sort(pts.begin(), pts.end());
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return -std::numeric_limits<double>::infinity();
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    margin = std::min(margin, cross(a, b, std::array<double, 2>{px, py}) / length);
  }
  return margin;
}

QuasistaticBody::QuasistaticBody(QuasistaticBodyParams params) : params_(params) {
  validate(params_, "quasistatic body");
  for (unsigned legs = 0; legs < 64; ++legs) {
    std::vector<std::array<double, 2>> stance;
    for (unsigned k = 0; k < 6; ++k) {
      if ((legs & (1u << k)) == 0) stance.push_back(params_.feet[k]);
    }
    margins_[legs] = support_margin(stance, params_.com_x, params_.com_y);
  }
}

double QuasistaticBody::margin(std::uint8_t legs) const { return margins_[legs & 0x3F]; }

MovementReport QuasistaticBody::simulate(std::uint8_t legs, std::int64_t sequence) const {
  legs &= 0x3F;
  const double m = margins_[legs];
  const bool balanced = m >= params_.stability_margin;
  const int swing = std::popcount(static_cast<unsigned>(legs));
  const int right = std::popcount(static_cast<unsigned>(legs & 0b000111));
  const int left = swing - right;
  const std::uint64_t seed = params_.seed;
  double progress = 0.0;  // strides
  double turn = 0.0;
  double tip = 0.0;
  if (balanced) {
    progress = std::min(1.0, swing / 3.0);
    turn = params_.yaw_per_leg * (right - left);
  } else {
    const double shortfall = std::isfinite(m) ? params_.stability_margin - m : params_.stability_margin + 0.1;
    tip = params_.tip_rate + params_.tip_gain * shortfall;
  }
  MovementReport r;
  r.sequence = sequence;
  r.legs = legs;
  r.gyro_initial = std::abs(gaussian_noise(seed, 10, sequence, params_.gyro_noise));
  r.gyro_final = tip + std::abs(gaussian_noise(seed, 11, sequence, params_.gyro_noise));
  r.visual_motion = progress * std::cos(turn) + gaussian_noise(seed, 12, sequence, params_.visual_noise);
  r.yaw = turn + gaussian_noise(seed, 13, sequence, params_.yaw_noise);
  r.accel = params_.gravity + (balanced ? 0.0 : params_.tip_accel) + gaussian_noise(seed, 14, sequence, params_.accel_noise);
  return r;
}

void QuasistaticBody::command(std::uint8_t legs, Tick) {
  const MovementReport r = simulate(legs, sequence_++);
  if (margins_[r.legs] >= params_.stability_margin) {
    const int swing = std::popcount(static_cast<unsigned>(r.legs));
    const int right = std::popcount(static_cast<unsigned>(r.legs & 0b000111));
    const double d = params_.stride * std::min(1.0, swing / 3.0);
    pose_.heading += params_.yaw_per_leg * (right - (swing - right));
    pose_.x += d * std::cos(pose_.heading);
    pose_.y += d * std::sin(pose_.heading);
  }
  post_report(r);
}

}  // namespace ganglion::devices::sim
