// ganglion/devices/sim/mujoco/randomization.h — a different RaspClaws every run: `--randomize`.
//
// Contract
//   A run's body is drawn from its seed, factor by factor (docs/mujoco.md, "Randomised bodies"):
//     mass      torso and legs each × U(0.8, 1.2) (masses and inertias)
//     friction  sliding friction of the floor and the robot's geoms: U(0.5, 1.2) (the model's own is 0.8)
//     servo     stall torque × U(0.75, 1.25), no-load speed × U(0.75, 1.25)
//     imu       sensor noise × 3, and a constant bias per axis: gyro U(±0.35) rad/s (the MPU-6050's ±20 °/s
//               zero-rate tolerance), accelerometer U(±0.49) m/s² on x and y, U(±0.78) on z (±50 mg / ±80 mg)
//     camera    additive grey-level noise σ U(0, 8) and a Gaussian blur σ U(0, 1.5) px on every frame
//     floor     the floor tilted by U(0, 3)° towards an azimuth U(0, 360)° (gravity turned by that angle)
//     battery   servo strength (torque and speed) falls linearly by U(0, 25) % over the first 600 simulated
//               seconds, then stays there
//   draw_randomization(factors, seed) draws every factor from counter-based uniforms keyed by (seed, a stream of
//   its own, the quantity's index); a factor's draws do not depend on which other factors are on, so a
//   sensitivity sweep of one factor sees the same bodies as the full randomisation. Factors off keep the
//   nominal values. Deterministic: the same seed gives the same body on every machine.
//   parse_randomize_factors("all" | "none" | "mass,servo,...") → the factor bits; ConfigError("--randomize",
//   item, the known names) for any other name.
//   apply_randomization(world, draws) edits the loaded model (masses, friction, gravity) and returns the world;
//   the servo, IMU and battery draws act through RaspClawsPlant's parameters (servo_parameters(),
//   imu_noise_parameters()), the camera draws through RandomizedFrameSource.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "devices/camera/frame_source.h"
#include "devices/sim/mujoco/raspclaws_plant.h"

namespace ganglion::devices::sim::mujoco {

enum class RandomFactor : std::uint32_t {
  kMass = 1u << 0,
  kFriction = 1u << 1,
  kServo = 1u << 2,
  kImu = 1u << 3,
  kCamera = 1u << 4,
  kFloor = 1u << 5,
  kBattery = 1u << 6,
};
inline constexpr std::uint32_t kAllRandomFactors = 0x7Fu;

// The factors' names, in bit order: mass, friction, servo, imu, camera, floor, battery.
std::vector<std::string> random_factor_names();
std::uint32_t parse_randomize_factors(std::string_view text);
// "all", "none", or the names joined by commas, in bit order.
std::string randomize_factors_text(std::uint32_t factors);

struct BodyDraws {
  std::uint32_t factors = 0;
  double torso_mass_scale = 1.0;
  double leg_mass_scale = 1.0;
  double friction = 0.0;  // sliding friction; 0: the model's own
  double servo_torque_scale = 1.0;
  double servo_speed_scale = 1.0;
  double imu_noise_scale = 1.0;
  std::array<double, 3> gyro_bias_rad_s{};
  std::array<double, 3> accel_bias_m_s2{};
  double camera_noise_sigma = 0.0;  // grey levels
  double camera_blur_sigma_px = 0.0;
  double floor_tilt_deg = 0.0;
  double floor_tilt_azimuth_deg = 0.0;  // 0: the floor rises ahead (+x), 90: to the left
  double battery_sag = 0.0;             // fraction of servo strength lost by ServoModelParameters::battery_sag_seconds

  bool has(RandomFactor f) const { return (factors & static_cast<std::uint32_t>(f)) != 0; }
};

BodyDraws draw_randomization(std::uint32_t factors, std::uint64_t seed);
MujocoWorld& apply_randomization(MujocoWorld& world, const BodyDraws& draws);
// The nominal parameters with the draws applied.
ServoModelParameters servo_parameters(ServoModelParameters nominal, const BodyDraws& draws);
ImuNoiseParameters imu_noise_parameters(ImuNoiseParameters nominal, const BodyDraws& draws);

// A camera degraded by the camera draws: blur, then additive Gaussian noise (cv::RNG keyed by the seed and the
// frame number, so frames are the same in every run of this seed). Buffers are kept between frames.
class RandomizedFrameSource final : public camera::FrameSource {
 public:
  RandomizedFrameSource(std::unique_ptr<camera::FrameSource> inner, double noise_sigma, double blur_sigma_px,
                        std::uint64_t seed);
  bool grab(cv::Mat& out) override;
  void interrupt() override { inner_->interrupt(); }
  std::string describe() const override;

 private:
  std::unique_ptr<camera::FrameSource> inner_;
  double noise_sigma_;
  double blur_sigma_px_;
  std::uint64_t seed_;
  std::uint64_t frames_ = 0;
  cv::Mat noise_;
};

}  // namespace ganglion::devices::sim::mujoco
