#include "devices/sim/mujoco/mujoco_body.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <opencv2/imgcodecs.hpp>

#include "devices/body_state.h"
#include "devices/sim/noise.h"
#include "runtime/data_directory.h"


namespace ganglion::devices::sim::mujoco {

std::string default_model_path() { return runtime::find_data_file("mujoco/raspclaws.xml").string(); }

void MujocoBodyParameters::validate() const {
  if (camera_width < 16 || camera_height < 16) throw ConfigError("mujoco body", "camera_width", "camera is at least 16x16");
  if (!(fall_tilt_deg > 0.0 && fall_tilt_deg < 180.0)) throw ConfigError("mujoco body", "fall_tilt_deg", "must be in (0, 180)");
  if (movement_timeout <= std::chrono::seconds::zero()) throw ConfigError("mujoco body", "movement_timeout", "must be > 0");
  robot.validate();
}

// ---- PoseFrameSource ----------------------------------------------------------------------------------

PoseFrameSource::PoseFrameSource(const MujocoWorld& world, int width, int height, double pixels_per_metre)
    : world_(world),
      width_(width),
      height_(height),
      pixels_per_metre_(pixels_per_metre),
      // The footprint's centre lies ahead_m in front of the torso, so that turning by an angle shifts the image
      // sideways by ahead_m · angle · pixels_per_metre: as many pixels per radian as the OV5647's 53.5° field of
      // view across `width` gives a forward-looking camera.
      ahead_m_(width / (53.5 * std::numbers::pi / 180.0) / pixels_per_metre) {}

bool PoseFrameSource::grab(cv::Mat& out) {
  // A patch of textured ground, fixed in the world, seen from straight above: pixel (row, col) shows the ground
  // point ahead_m + (centre row − row)/ppm in front of the torso and (centre col − col)/ppm to its left, so walking
  // forward slides the image down its rows and turning slides it along its columns, whatever the heading.
  // The texture is a sum of plane waves in world coordinates, of several directions and wavelengths (4 cm to
  // 1 m), so that a shift of a pixel changes the image everywhere and the row and column means (what the scan-line
  // odometries compare) carry a pattern that does not repeat within their search range. A plane wave is
  // separable in image coordinates for any heading: sin(a_row + b_col) = sin a cos b + cos a sin b, over
  // per-row and per-column tables, so there is no trigonometry per pixel.
  struct Wave {
    double kx, ky, phase, amplitude;  // rad/m in world axes, rad, grey levels
  };
  static constexpr std::array<Wave, 9> kWaves{{{164.0, 52.0, 0.0, 30.0},
                                               {-28.0, 92.0, 1.0, 22.0},
                                               {122.0, 148.0, 2.0, 16.0},
                                               {116.0, 0.0, 0.5, 12.0},
                                               {33.2, 0.0, 2.1, 16.0},
                                               {0.0, 68.0, 1.3, 10.0},
                                               {0.0, 24.4, 0.4, 12.0},
                                               {9.1, 5.3, 2.7, 14.0},
                                               {-4.4, 8.9, 0.9, 14.0}}};
  const auto p = world_.torso_position();
  const double yaw = world_.torso_yaw();
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const auto w = static_cast<std::size_t>(width_);
  const auto h = static_cast<std::size_t>(height_);
  const double centre_row = 0.5 * (height_ - 1);
  const double centre_col = 0.5 * (width_ - 1);
  column_sin_.resize(kWaves.size() * w);
  column_cos_.resize(kWaves.size() * w);
  row_sin_.resize(kWaves.size() * h);
  row_cos_.resize(kWaves.size() * h);
  for (std::size_t k = 0; k < kWaves.size(); ++k) {
    const Wave& wave = kWaves[k];
    const double k_ahead = wave.kx * c + wave.ky * s;  // the wave's frequency along the heading
    const double k_left = -wave.kx * s + wave.ky * c;  // and to its left
    const double base = wave.kx * p[0] + wave.ky * p[1] + wave.phase;
    for (std::size_t col = 0; col < w; ++col) {
      const double b = k_left * (centre_col - static_cast<double>(col)) / pixels_per_metre_;
      column_sin_[k * w + col] = wave.amplitude * std::sin(b);
      column_cos_[k * w + col] = wave.amplitude * std::cos(b);
    }
    for (std::size_t row = 0; row < h; ++row) {
      const double a = k_ahead * (ahead_m_ + (centre_row - static_cast<double>(row)) / pixels_per_metre_) + base;
      row_sin_[k * h + row] = std::sin(a);
      row_cos_[k * h + row] = std::cos(a);
    }
  }
  out.create(height_, width_, CV_8UC1);
  for (std::size_t row = 0; row < h; ++row) {
    auto* dst = out.ptr<unsigned char>(static_cast<int>(row));
    for (std::size_t col = 0; col < w; ++col) {
      double value = 128.0;
      for (std::size_t k = 0; k < kWaves.size(); ++k) {
        value += row_sin_[k * h + row] * column_cos_[k * w + col] + row_cos_[k * h + row] * column_sin_[k * w + col];
      }
      dst[col] = static_cast<unsigned char>(std::clamp(value, 0.0, 255.0));
    }
  }
  return true;
}

// ---- hardware -----------------------------------------------------------------------------------------

namespace detail {

namespace {
MujocoBodyParameters checked(const MujocoBodyParameters& p) {
  p.validate();
  return p;
}
}  // namespace

MujocoHardware::MujocoHardware(const MujocoBodyParameters& parameters)
    : hw_config(checked(parameters)),
      hw_draws(draw_randomization(hw_config.randomize, hw_config.seed)),
      hw_world(hw_config.model_path.empty() ? default_model_path() : hw_config.model_path),
      hw_bus(InProcessI2cBus::Parameters{false}),
      hw_plant((hw_bus.attach(hw_config.pwm_address, hw_pwm), hw_bus.attach(hw_config.robot.imu.address, hw_imu),
                apply_randomization(hw_world, hw_draws)),
               hw_bus, hw_pwm, hw_imu, servo_parameters(hw_config.servo, hw_draws),
               imu_noise_parameters(ImuNoiseParameters{hw_config.imu_noise.gyro_sigma_rad_s,
                                                       hw_config.imu_noise.accel_sigma_m_s2, hw_config.seed,
                                                       hw_config.imu_noise.gyro_bias_rad_s,
                                                       hw_config.imu_noise.accel_bias_m_s2},
                                    hw_draws)),
      hw_timers(boost::asio::use_service<SimTimerService>(hw_io)) {
  if (hw_config.render) {
    hw_renderer = std::make_unique<OffscreenRenderer>(hw_world);
    hw_frames = std::make_unique<RenderedFrameSource>(*hw_renderer, "front", hw_config.camera_width,
                                                      hw_config.camera_height);
  } else {
    hw_frames = std::make_unique<PoseFrameSource>(hw_world, hw_config.camera_width, hw_config.camera_height);
    // The pose camera sees none of the scenery, and a long run must not end against a wall 2 m away: walls and
    // crates (geoms named wall_* and crate_*) stop colliding.
    mjModel& m = hw_world.model();
    for (int g = 0; g < m.ngeom; ++g) {
      const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
      if (name == nullptr) continue;
      const std::string_view n(name);
      if (n.starts_with("wall_") || n.starts_with("crate_")) m.geom_contype[g] = m.geom_conaffinity[g] = 0;
    }
  }
  if (hw_draws.has(RandomFactor::kCamera)) {
    hw_frames = std::make_unique<RandomizedFrameSource>(std::move(hw_frames), hw_draws.camera_noise_sigma,
                                                        hw_draws.camera_blur_sigma_px, hw_config.seed);
  }
}

}  // namespace detail

// ---- the body -----------------------------------------------------------------------------------------

MujocoBody::MujocoBody(MujocoBodyParameters parameters)
    : detail::MujocoHardware(parameters),
      RobotBody<SimTimer>(
          hw_io.get_executor(), hw_bus, *hw_frames, hw_config.robot,
          [this](std::chrono::nanoseconds d) { run_for(d); },
          [this](const std::function<bool()>& done) { pump(done); }) {
  SimClock::Binding binding(hw_plant.time());
  const DeviceStatus status = bring_up();
  if (!status.ok()) throw ConfigError("mujoco body", "bring-up", status.message);
  // Fill the balance detector's window at rest before the first movement.
  run_for(std::chrono::milliseconds(200));
  start_ = hw_world.torso_position();
  start_heading_ = hw_world.torso_yaw();
  max_tilt_ = hw_world.tilt_deg();
}

MujocoBody::~MujocoBody() {
  SimClock::Binding binding(hw_plant.time());
  sequencer().cancel();
  sampler().stop();
  hw_io.restart();
  hw_io.poll();
}

void MujocoBody::after_step() {
  ++steps_;
  const double tilt = hw_world.tilt_deg();
  max_tilt_ = std::max(max_tilt_, tilt);
  movement_max_tilt_ = std::max(movement_max_tilt_, tilt);
  if (balance().estimator().initialised()) {
    const double error = BalanceDetector::angle_deg(balance().estimator().up(), hw_world.gravity_up_in_torso());
    if (std::isfinite(error)) {
      attitude_error_sum_sq_ += error * error;
      attitude_error_peak_ = std::max(attitude_error_peak_, error);
      ++attitude_error_samples_;
    }
  }
  if (recording_ && hw_renderer && hw_plant.time().now() >= next_frame_) {
    next_frame_ += std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / recording_->fps));
    hw_renderer->render(recording_->camera, recording_->width, recording_->height, frame_);
    if (video_.isOpened()) video_.write(frame_);
    if (!recording_->frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(frames_written_));
      cv::imwrite((std::filesystem::path(recording_->frames_dir) / name).string(), frame_);
    }
    ++frames_written_;
  }
}

void MujocoBody::pump(const std::function<bool()>& done) {
  SimClock::Binding binding(hw_plant.time());
  const auto deadline = hw_plant.time().now() + hw_config.movement_timeout;
  // Due timers first, then the handlers they posted, until neither has anything left for this instant.
  auto poll = [this] {
    for (;;) {
      std::size_t ran = hw_timers.run_due(SimClock::now());
      if (hw_io.stopped()) hw_io.restart();
      ran += hw_io.poll();
      if (ran == 0) return;
    }
  };
  poll();
  while (!done()) {
    if (hw_plant.time().now() >= deadline) {
      throw ConfigError("mujoco body", "movement", "no movement-done within " +
                                                       std::to_string(hw_config.movement_timeout.count()) +
                                                       " simulated seconds");
    }
    hw_plant.step();
    after_step();
    poll();
  }
}

void MujocoBody::run_for(std::chrono::nanoseconds duration) {
  const auto end = hw_plant.time().now() + duration;
  pump([this, end] { return hw_plant.time().now() >= end; });
}

void MujocoBody::command(std::uint8_t legs, Tick tick) {
  SimClock::Binding binding(hw_plant.time());
  movement_max_tilt_ = movement_start_tilt_ = hw_world.tilt_deg();
  movement_start_forward_ = pose().x;
  RobotBody<SimTimer>::command(legs, tick);
}

void MujocoBody::on_movement_finished(const MovementReport& report) {
  if (movement_max_tilt_ > hw_config.fall_tilt_deg) ++falls_;
  if (!tracing_) return;
  const BalanceVerdict& verdict = last_verdict();
  MovementTrace t;
  t.movement = report.sequence;
  t.legs = report.legs;
  t.true_excursion_deg = movement_max_tilt_ - movement_start_tilt_;
  t.true_peak_deg = movement_max_tilt_;
  t.estimated_excursion_deg = verdict.peak_deg - verdict.initial_deg;
  t.peak_rate_rad_s = verdict.peak_rate_rad_s;
  t.min_accel_m_s2 = verdict.min_accel_m_s2;
  t.max_accel_m_s2 = verdict.max_accel_m_s2;
  t.progress_px = last_decision().progress_px;
  t.visual_motion = report.visual_motion;
  const BodyPose end = pose();
  t.forward_m = end.x - movement_start_forward_;
  t.x_m = end.x;
  t.y_m = end.y;
  t.seconds = hw_world.time();
  trace_.push_back(t);
}

// The calibration's scripted moves are not part of the run: distance, tilt and falls count from here.
void MujocoBody::on_calibrated() {
  start_ = hw_world.torso_position();
  start_heading_ = hw_world.torso_yaw();
  max_tilt_ = hw_world.tilt_deg();
  falls_ = 0;
  attitude_error_sum_sq_ = attitude_error_peak_ = 0.0;
  attitude_error_samples_ = 0;
}

void MujocoBody::deactivate() {
  SimClock::Binding binding(hw_plant.time());
  RobotBody<SimTimer>::deactivate();
  stop_recording();
}

BodyPose MujocoBody::pose() const {
  const auto p = hw_world.torso_position();
  const double dx = p[0] - start_[0];
  const double dy = p[1] - start_[1];
  const double c = std::cos(start_heading_);
  const double s = std::sin(start_heading_);
  return {dx * c + dy * s, -dx * s + dy * c, hw_world.torso_yaw() - start_heading_};
}

PhysicsStats MujocoBody::stats() const {
  const BodyPose p = pose();
  PhysicsStats s;
  s.seconds = hw_world.time();
  s.forward_m = p.x;
  s.lateral_m = p.y;
  s.max_tilt_deg = max_tilt_;
  s.falls = falls_;
  s.last_movement_max_tilt_deg = movement_max_tilt_;
  s.movements = movements();
  s.physics_steps = steps_;
  s.frames_rendered = hw_renderer ? hw_renderer->frames_rendered() : 0;
  s.numerical_warnings = hw_world.numerical_warnings();
  s.attitude_error_rms_deg =
      attitude_error_samples_ > 0 ? std::sqrt(attitude_error_sum_sq_ / static_cast<double>(attitude_error_samples_)) : 0.0;
  s.attitude_error_peak_deg = attitude_error_peak_;
  return s;
}

void MujocoBody::record(const RecordOptions& options) {
  if (!hw_renderer) {
    throw ConfigError("mujoco body", "record", "recording needs the rendered body ('mujoco', built with OSMesa)");
  }
  if (!(options.fps > 0.0)) throw ConfigError("mujoco body", "record.fps", "must be > 0");
  if (!options.frames_dir.empty()) std::filesystem::create_directories(options.frames_dir);
  if (!options.video_path.empty()) {
    video_.open(options.video_path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), options.fps,
                cv::Size(options.width, options.height));
    if (!video_.isOpened()) {
      throw ConfigError("mujoco body", "record", "OpenCV cannot write video '" + options.video_path + "' (fourcc mp4v)");
    }
  }
  recording_ = options;
  next_frame_ = hw_plant.time().now();
}

void MujocoBody::stop_recording() {
  if (video_.isOpened()) video_.release();
  recording_.reset();
}

std::vector<std::byte> MujocoBody::save_state() const {
  BodyStateBytes out;
  const mjModel& m = hw_world.model();
  const mjData& d = hw_world.data();
  out.put(d.time);
  for (int i = 0; i < m.nq; ++i) out.put(d.qpos[i]);
  for (int i = 0; i < m.nv; ++i) out.put(d.qvel[i]);
  for (int i = 0; i < m.nu; ++i) out.put(d.ctrl[i]);
  out.put(max_tilt_);
  out.put(falls_);
  out.put(start_);
  out.put(start_heading_);
  return std::move(out).take();
}

void MujocoBody::restore_state(std::span<const std::byte> bytes) {
  BodyStateReader in{bytes, std::string(name())};
  mjModel& m = hw_world.model();
  mjData& d = hw_world.data();
  d.time = in.get<double>();
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = in.get<double>();
  for (int i = 0; i < m.nv; ++i) d.qvel[i] = in.get<double>();
  for (int i = 0; i < m.nu; ++i) d.ctrl[i] = in.get<double>();
  max_tilt_ = in.get<double>();
  falls_ = in.get<std::int64_t>();
  start_ = in.get<std::array<double, 3>>();
  start_heading_ = in.get<double>();
  in.finish();
  mj_forward(&m, &d);
}

// ---- factory ------------------------------------------------------------------------------------------

bool is_mujoco_body_name(std::string_view name) { return name == "mujoco" || name == "mujoco-fast"; }

std::vector<std::string> mujoco_body_names() { return {"mujoco", "mujoco-fast"}; }

std::unique_ptr<Body> make_mujoco_body(std::string_view name, std::uint64_t seed, std::uint32_t randomize) {
  if (!is_mujoco_body_name(name)) return nullptr;
  MujocoBodyParameters p;
  p.seed = seed;
  p.randomize = randomize;
  p.render = name == "mujoco";
  return std::make_unique<MujocoBody>(std::move(p));
}

}  // namespace ganglion::devices::sim::mujoco
