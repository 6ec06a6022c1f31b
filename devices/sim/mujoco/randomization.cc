#include "devices/sim/mujoco/randomization.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "runtime/random.h"
#include "runtime/types.h"

namespace ganglion::devices::sim::mujoco {
namespace {

constexpr std::array<std::string_view, 7> kFactorNames{"mass", "friction", "servo", "imu", "camera", "floor", "battery"};

// One stream for the body's draws; each quantity has its own counter, so factors draw independently.
enum Quantity : std::uint64_t {
  kTorsoMass, kLegMass, kFriction, kServoTorque, kServoSpeed, kGyroBias0, kAccelBias0 = kGyroBias0 + 3,
  kCameraNoise = kAccelBias0 + 3, kCameraBlur, kFloorTilt, kFloorAzimuth, kBatterySag, kCameraSeed,
};

double uniform(std::uint64_t seed, Quantity q, double low, double high) {
  const std::uint64_t stream = runtime::stream_id(runtime::RandomStream::kUserStreamBase, 0x5A0D00);
  return low + (high - low) * runtime::random_uniform(seed, stream, q);
}

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;

}  // namespace

std::vector<std::string> random_factor_names() { return {kFactorNames.begin(), kFactorNames.end()}; }

std::uint32_t parse_randomize_factors(std::string_view text) {
  if (text == "all") return kAllRandomFactors;
  if (text == "none") return 0;
  std::uint32_t factors = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const auto it = std::find(kFactorNames.begin(), kFactorNames.end(), item);
    if (it == kFactorNames.end()) {
      throw ConfigError("--randomize", std::string(item),
                        "unknown factor (known: all, none, mass, friction, servo, imu, camera, floor, battery)");
    }
    factors |= 1u << static_cast<unsigned>(it - kFactorNames.begin());
    if (comma == std::string_view::npos) return factors;
    start = comma + 1;
  }
}

std::string randomize_factors_text(std::uint32_t factors) {
  if (factors == kAllRandomFactors) return "all";
  if (factors == 0) return "none";
  std::string text;
  for (std::size_t i = 0; i < kFactorNames.size(); ++i) {
    if ((factors & (1u << i)) == 0) continue;
    if (!text.empty()) text += ',';
    text += kFactorNames[i];
  }
  return text;
}

BodyDraws draw_randomization(std::uint32_t factors, std::uint64_t seed) {
  BodyDraws d;
  d.factors = factors & kAllRandomFactors;
  if (d.has(RandomFactor::kMass)) {
    d.torso_mass_scale = uniform(seed, kTorsoMass, 0.8, 1.2);
    d.leg_mass_scale = uniform(seed, kLegMass, 0.8, 1.2);
  }
  if (d.has(RandomFactor::kFriction)) d.friction = uniform(seed, kFriction, 0.5, 1.2);
  if (d.has(RandomFactor::kServo)) {
    d.servo_torque_scale = uniform(seed, kServoTorque, 0.75, 1.25);
    d.servo_speed_scale = uniform(seed, kServoSpeed, 0.75, 1.25);
  }
  if (d.has(RandomFactor::kImu)) {
    d.imu_noise_scale = 3.0;
    for (std::uint64_t axis = 0; axis < 3; ++axis) {
      d.gyro_bias_rad_s[axis] = uniform(seed, static_cast<Quantity>(kGyroBias0 + axis), -20.0 * kDeg, 20.0 * kDeg);
      const double accel = (axis == 2 ? 0.080 : 0.050) * kG;
      d.accel_bias_m_s2[axis] = uniform(seed, static_cast<Quantity>(kAccelBias0 + axis), -accel, accel);
    }
  }
  if (d.has(RandomFactor::kCamera)) {
    d.camera_noise_sigma = uniform(seed, kCameraNoise, 0.0, 8.0);
    d.camera_blur_sigma_px = uniform(seed, kCameraBlur, 0.0, 1.5);
  }
  if (d.has(RandomFactor::kFloor)) {
    d.floor_tilt_deg = uniform(seed, kFloorTilt, 0.0, 3.0);
    d.floor_tilt_azimuth_deg = uniform(seed, kFloorAzimuth, 0.0, 360.0);
  }
  if (d.has(RandomFactor::kBattery)) d.battery_sag = uniform(seed, kBatterySag, 0.0, 0.25);
  return d;
}

MujocoWorld& apply_randomization(MujocoWorld& world, const BodyDraws& d) {
  mjModel& m = world.model();
  if (d.has(RandomFactor::kMass)) {
    const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
    for (int b = 1; b < m.nbody; ++b) {  // body 0 is the world
      const double scale = b == torso ? d.torso_mass_scale : d.leg_mass_scale;
      m.body_mass[b] *= scale;
      for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] *= scale;
    }
  }
  if (d.has(RandomFactor::kFriction)) {
    // MuJoCo takes the larger friction of the two geoms in contact, so the floor and every robot geom get it.
    for (int g = 0; g < m.ngeom; ++g) {
      if (m.geom_bodyid[g] != 0 || m.geom_type[g] == mjGEOM_PLANE) m.geom_friction[3 * g] = d.friction;
    }
  }
  if (d.has(RandomFactor::kFloor)) {
    // A floor rising by θ towards azimuth a is the level floor with gravity turned by θ away from that direction.
    const double t = d.floor_tilt_deg * kDeg;
    const double a = d.floor_tilt_azimuth_deg * kDeg;
    const double g = std::sqrt(m.opt.gravity[0] * m.opt.gravity[0] + m.opt.gravity[1] * m.opt.gravity[1] +
                               m.opt.gravity[2] * m.opt.gravity[2]);
    m.opt.gravity[0] = -g * std::sin(t) * std::cos(a);
    m.opt.gravity[1] = -g * std::sin(t) * std::sin(a);
    m.opt.gravity[2] = -g * std::cos(t);
  }
  if (d.factors != 0) {
    mj_setConst(&m, &world.data());
    mj_forward(&m, &world.data());
  }
  return world;
}

ServoModelParameters servo_parameters(ServoModelParameters p, const BodyDraws& d) {
  p.torque_scale *= d.servo_torque_scale;
  p.speed_rad_s *= d.servo_speed_scale;
  p.battery_sag = d.battery_sag;
  return p;
}

ImuNoiseParameters imu_noise_parameters(ImuNoiseParameters p, const BodyDraws& d) {
  p.gyro_sigma_rad_s *= d.imu_noise_scale;
  p.accel_sigma_m_s2 *= d.imu_noise_scale;
  for (int axis = 0; axis < 3; ++axis) {
    p.gyro_bias_rad_s[axis] += d.gyro_bias_rad_s[axis];
    p.accel_bias_m_s2[axis] += d.accel_bias_m_s2[axis];
  }
  return p;
}

// ---- RandomizedFrameSource ------------------------------------------------------------------------------

RandomizedFrameSource::RandomizedFrameSource(std::unique_ptr<camera::FrameSource> inner, double noise_sigma,
                                             double blur_sigma_px, std::uint64_t seed)
    : inner_(std::move(inner)), noise_sigma_(noise_sigma), blur_sigma_px_(blur_sigma_px), seed_(seed) {}

bool RandomizedFrameSource::grab(cv::Mat& out) {
  if (!inner_->grab(out)) return false;
  if (blur_sigma_px_ > 0.0) cv::GaussianBlur(out, out, cv::Size(0, 0), blur_sigma_px_);
  if (noise_sigma_ > 0.0) {
    noise_.create(out.size(), CV_MAKETYPE(CV_32F, out.channels()));
    cv::RNG rng(runtime::random_bits(seed_, runtime::stream_id(runtime::RandomStream::kUserStreamBase, 0x5A0D01), frames_));
    rng.fill(noise_, cv::RNG::NORMAL, 0.0, noise_sigma_);
    cv::add(out, noise_, out, cv::noArray(), out.depth());
  }
  ++frames_;
  return true;
}

std::string RandomizedFrameSource::describe() const { return inner_->describe() + ", randomised (noise, blur)"; }

}  // namespace ganglion::devices::sim::mujoco
