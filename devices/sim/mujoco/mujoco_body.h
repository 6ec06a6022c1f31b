// ganglion/devices/sim/mujoco/mujoco_body.h — the `mujoco` body: the robot body on simulated hardware.
//
// Contract
//   MujocoBody is devices/robot_body.h's RobotBody — the same ServoArray, StepSequencer, Mpu6050, ImuSampler,
//   BalanceDetector and MovementDecision as on the Pi — with, in place of the hardware:
//     /dev/i2c-1   an InProcessI2cBus with a Pca9685Model at 0x5F and an Mpu6050Model at 0x68;
//     the legs     RaspClawsPlant: pulses → servo angles → MuJoCo position actuators (raspclaws_plant.h);
//     the IMU      MuJoCo's gyro and accelerometer, latched into the MPU-6050 model at its configured rate;
//     the camera   the model's "front" camera rendered through OSMesa (render = true), 160 × 120; or, with
//                  render = false, PoseFrameSource: a procedural ground texture moved by the torso's true
//                  pose (no GL; for fast sweeps; documented in docs/mujoco.md);
//     the clock    SimTime: the asio timers of the drivers run on SimTimer (sim_clock.h). The body's pump
//                  steps physics one timestep at a time and polls the io_context after each step, so a run
//                  is deterministic and runs as fast as the CPU allows.
//   Construction loads the model (ConfigError naming the file, with MuJoCo's text), brings the devices up
//   (probe, prescale, safe stance, 0.5 s settle, gyro calibration) and fills the balance window.
//   command() returns after the movement, its report posted (like the simulated bodies).
//   Physics observers (ground truth, not sensor readings): pose() (x forward from the start, m; heading),
//   stats(): simulated seconds, forward distance, largest torso tilt, falls (movements in which the torso's
//   true tilt passed fall_tilt_deg).
//   Recording: record(options) renders the "chase" camera at `fps` of simulated time into an mp4 (OpenCV
//   VideoWriter, fourcc mp4v) and/or PNG files frame_000000.png, ... in a folder (needs OSMesa).
//   save_state() holds the physics state and counters; restore_state() restores the physics state
//   (positions, velocities, controls, time). Timers and driver state are not checkpointed: a resumed
//   mujoco run is not bit-identical to an unbroken one.
//   Randomised bodies (parameters.randomize, randomization.h): the model, servos, IMU and camera are drawn
//   from the seed before bring-up; draws() says what was drawn. The attitude error is measured against the
//   direction of gravity, which a tilted floor turns away from the floor's normal.
//   make_mujoco_body(name, seed, randomize): "mujoco" (rendered camera) and "mujoco-fast" (pose camera);
//   nullptr for any other name. An empty model_path is the shipped model, mujoco/raspclaws.xml in the
//   shipped-data directories (runtime/data_directory.h; devices/sim/mujoco/raspclaws.xml in the source tree).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "devices/in_process_i2c_bus.h"
#include "devices/mpu6050_model.h"
#include "devices/pca9685_model.h"
#include "devices/robot_body.h"
#include "devices/sim/mujoco/mujoco_world.h"
#include "devices/sim/mujoco/offscreen_renderer.h"
#include "devices/sim/mujoco/randomization.h"
#include "devices/sim/mujoco/raspclaws_plant.h"
#include "devices/sim/mujoco/sim_clock.h"

namespace ganglion::devices::sim::mujoco {

// The shipped model's path; throws ConfigError naming the folders searched when it is not found.
std::string default_model_path();

struct MujocoBodyParameters {
  std::string model_path;           // empty: default_model_path()
  std::uint64_t seed = 1;
  bool render = true;               // front camera through OSMesa; false: PoseFrameSource
  int camera_width = 160;
  int camera_height = 120;
  std::uint8_t pwm_address = 0x5F;  // Adeept's current boards
  RobotBodyParameters robot{};
  ServoModelParameters servo{};
  ImuNoiseParameters imu_noise{};
  double fall_tilt_deg = 30.0;
  std::chrono::seconds movement_timeout{60};  // simulated; a movement that takes longer is an error
  std::uint32_t randomize = 0;                // RandomFactor bits: a body drawn from `seed` (randomization.h)

  void validate() const;
};

struct PhysicsStats {
  double seconds = 0.0;        // simulated time since the body was made
  double forward_m = 0.0;      // torso displacement along the starting heading
  double lateral_m = 0.0;
  double max_tilt_deg = 0.0;   // largest true torso tilt seen at any physics step
  std::int64_t falls = 0;      // movements in which the true tilt passed fall_tilt_deg
  double last_movement_max_tilt_deg = 0.0;  // largest true tilt during the last movement
  std::int64_t movements = 0;
  std::uint64_t physics_steps = 0;
  std::uint64_t frames_rendered = 0;
  std::uint64_t numerical_warnings = 0;
  // The attitude estimate against the truth: the angle between the estimated and the true up axis, over
  // every physics step since the body was made (or calibrated), degrees.
  double attitude_error_rms_deg = 0.0;
  double attitude_error_peak_deg = 0.0;
};

// One movement as the physics saw it and the robot's sensors reported it (MujocoBody::trace()).
struct MovementTrace {
  std::int64_t movement = 0;
  std::uint8_t legs = 0;
  double true_excursion_deg = 0.0;       // largest true tilt during the movement − the true tilt at its start
  double true_peak_deg = 0.0;            // largest true tilt during the movement
  double estimated_excursion_deg = 0.0;  // the balance detector's G − G_initial
  double peak_rate_rad_s = 0.0;          // the detector's largest tipping rate
  double min_accel_m_s2 = 0.0;           // the detector's smallest and largest |accel|
  double max_accel_m_s2 = 0.0;
  int progress_px = 0;                   // the camera's ground shift
  double visual_motion = 0.0;            // what the report said, strides
  double forward_m = 0.0;                // true torso displacement along the starting heading in the movement
  double x_m = 0.0;                      // the torso's position (pose(), start-heading frame) at its end
  double y_m = 0.0;
  double seconds = 0.0;                  // simulated time at its end
};

struct RecordOptions {
  std::string video_path;   // "" = no video
  std::string frames_dir;   // "" = no PNGs
  double fps = 30.0;
  int width = 640;
  int height = 480;
  std::string camera = "chase";
};

// A camera without GL: a patch of procedural ground texture ahead of the torso, seen from above at its true pose.
class PoseFrameSource final : public camera::FrameSource {
 public:
  PoseFrameSource(const MujocoWorld& world, int width, int height, double pixels_per_metre = 400.0);
  bool grab(cv::Mat& out) override;
  std::string describe() const override { return "MuJoCo pose camera"; }

 private:
  const MujocoWorld& world_;
  int width_;
  int height_;
  double pixels_per_metre_;
  double ahead_m_;  // the footprint's centre ahead of the torso
  // Buffers: the texture's per-column and per-row sine tables (sized on the first grab).
  std::vector<double> column_sin_, column_cos_, row_sin_, row_cos_;
};

namespace detail {
// The simulated hardware, built before the RobotBody that drives it.
struct MujocoHardware {
  explicit MujocoHardware(const MujocoBodyParameters& parameters);
  MujocoBodyParameters hw_config;
  BodyDraws hw_draws;
  MujocoWorld hw_world;
  InProcessI2cBus hw_bus;
  Pca9685Model hw_pwm;
  Mpu6050Model hw_imu;
  RaspClawsPlant hw_plant;
  std::unique_ptr<OffscreenRenderer> hw_renderer;
  std::unique_ptr<camera::FrameSource> hw_frames;
  boost::asio::io_context hw_io;
  SimTimerService& hw_timers;  // the io_context's simulated timers (sim_clock.h)
};
}  // namespace detail

class MujocoBody final : private detail::MujocoHardware, public RobotBody<SimTimer> {
 public:
  explicit MujocoBody(MujocoBodyParameters parameters = {});
  ~MujocoBody() override;

  std::string_view name() const override { return hw_config.render ? "mujoco" : "mujoco-fast"; }
  void command(std::uint8_t legs, Tick tick) override;
  void deactivate() override;
  BodyPose pose() const override;
  std::vector<std::byte> save_state() const override;
  void restore_state(std::span<const std::byte> bytes) override;

  PhysicsStats stats() const;
  // With tracing on, every reported movement is appended to trace() (off by default: a long sweep keeps none).
  void set_tracing(bool on) { tracing_ = on; }
  const std::vector<MovementTrace>& trace() const { return trace_; }
  void record(const RecordOptions& options);
  void stop_recording();

  // Runs physics and the drivers for `duration` of simulated time (tests, reference gaits).
  void run_for(std::chrono::nanoseconds duration);
  // Runs until done() or the movement timeout; ConfigError on timeout.
  void pump(const std::function<bool()>& done);

  RaspClawsPlant& plant() { return hw_plant; }
  MujocoWorld& world() { return hw_world; }
  const MujocoWorld& world() const { return hw_world; }
  InProcessI2cBus& bus() { return hw_bus; }
  Pca9685Model& pwm_model() { return hw_pwm; }
  Mpu6050Model& imu_model() { return hw_imu; }
  OffscreenRenderer* renderer() { return hw_renderer.get(); }
  camera::FrameSource& frame_source() { return *hw_frames; }
  const MujocoBodyParameters& body_parameters() const { return hw_config; }
  const BodyDraws& draws() const { return hw_draws; }

 private:
  void after_step();
  void on_movement_finished(const MovementReport& report) override;
  void on_calibrated() override;

  std::array<double, 3> start_{};
  double start_heading_ = 0.0;
  double max_tilt_ = 0.0;
  double movement_max_tilt_ = 0.0;
  double movement_start_tilt_ = 0.0;
  double movement_start_forward_ = 0.0;
  double attitude_error_sum_sq_ = 0.0;
  double attitude_error_peak_ = 0.0;
  std::uint64_t attitude_error_samples_ = 0;
  bool tracing_ = false;
  std::vector<MovementTrace> trace_;
  std::int64_t falls_ = 0;
  std::uint64_t steps_ = 0;
  // Recording.
  std::optional<RecordOptions> recording_;
  cv::VideoWriter video_;
  cv::Mat frame_;
  std::chrono::nanoseconds next_frame_{0};
  std::uint64_t frames_written_ = 0;
};

std::unique_ptr<Body> make_mujoco_body(std::string_view name, std::uint64_t seed, std::uint32_t randomize = 0);
std::vector<std::string> mujoco_body_names();
bool is_mujoco_body_name(std::string_view name);

}  // namespace ganglion::devices::sim::mujoco
