// ganglion/devices/robot_body.h — the RaspClaws behind the body interface: servos, step primitive, IMU,
// balance detector and camera movement decision, over any I²C bus, clock and frame source.
//
// Contract
//   RobotBody<Timer>(executor, bus, frames, parameters, delay, pump)
//     bus      LinuxI2cBus on the Pi; InProcessI2cBus with register models in MuJoCo. The drivers see no
//              difference: a Pca9685 + ServoArray + StepSequencer<Timer> and an Mpu6050 + ImuSampler<Timer>.
//     frames   the camera (VideoCaptureFrameSource on the Pi; the offscreen renderer in MuJoCo).
//     Timer    steady_timer on the Pi; a basic_waitable_timer over simulated time in MuJoCo.
//     delay    how bring-up waits (thread sleep on the Pi; advancing physics in MuJoCo).
//     pump     empty on the Pi, where an io_context thread runs the executor and the report is posted from
//              it later. A simulation passes pump(done): run the executor (and physics) until done() holds;
//              command() and deactivate() then complete before they return.
//   bring_up()  on the executor's thread: ServoArray::activate (probe, prescale, safe stance), delay(settle),
//              ImuSampler::activate (configure, gyro bias at rest), start sampling, grab one frame (its size
//              sizes the movement decision). Returns the first failure. A stop requested from outside
//              (stop_requested(), asked after the safe stance, after the settle wait and before each gyro
//              sample) ends it there with success and nothing sampling: the caller's safe stop follows, and
//              imu().gyro_calibration_samples() says how far the gyro calibration got.
//   Devices post into the body's own ingress (sources "imu", then "servos"); the body drains it on the
//   executor. Each IMU sample feeds the BalanceDetector (attitude estimate, peak tilt while a movement runs).
//   command(legs, tick)  grabs the frame before, begin_movement(), StepSequencer::start_step(legs). When the
//              sequencer's kMovementDone arrives (after its settle time): the balance verdict is taken (G =
//              the largest estimated tilt during the movement, balance_detector.h), the frame after is
//              grabbed and MovementDecision decides. The report (body.h) is posted to the loop's ingress:
//                gyro_initial, gyro_final  G_initial and G in degrees × report_per_degree (default 0.05, so
//                              the reward's G_thresh 0.5 is 10°; calibrate() measures the threshold that
//                              fits this body and says what G_thresh it means in report units)
//                visual_motion progress in strides: the ground's shift (MovementDecision's progress_px)
//                              divided by stride_px, the shift of one scripted tripod step that calibrate()
//                              measured. Before a calibration (stride_px 0) it is the paper's binary signal:
//                              1 when the decision says forward, else 0.
//                accel         the smallest accelerometer magnitude during the movement, m/s² (a drop reads
//                              near 0: the reward's free-fall cue); the last sample's when none came
//                yaw           the scan-line odometry's rotation between the two frames, rad
//   calibrate(parameters, out)  self-calibration, the same code on the Pi and in MuJoCo, after bring_up() and
//              before the loop activates the body. It fails (a failed status; on the Pi the app's safe stop
//              follows) when the IMU posts no samples, or reads outside 1 g ± rest_gravity_tolerance at rest
//              (kSensorSaturated), or a driver faults. It measures, posting no report and counting no movement:
//                rest      the tilt and tipping rate over rest_seconds standing still (the gyro bias was
//                          measured by bring_up(), and is reported);
//                tripod    tripod_steps scripted steps of alternating tripods: each one's tilt excursion (G −
//                          G_initial), tipping rate and ground shift. The first starts from the centred stance
//                          and is not a gait step: it is recorded, not used;
//                lift      a 4-leg lift (legs 1, 2, 4, 5: a front and a rear leg on opposite sides stay down,
//                          so the support is a line through the body): its excursion; then a tripod step
//                          {1, 3, 5} to stand again.
//              The threshold goes between the tripod's largest excursion and the lift's:
//                threshold_deg = tripod_max + split · (lift − tripod_max)   (split 0.5 by default)
//              It must clear the rest noise (noise_margin × the rest excursion), and the tripod steps must shift
//              the ground: otherwise the calibration fails, naming the numbers, because this body cannot tell a
//              balanced step from a lost one, or sees no progress. On success the detector's threshold and
//              stride_px are set, and the result is returned for the run folder. A stop requested from
//              outside (stop_requested(): the robot's signal or stop button) ends it at once with the failure
//              "calibration: stopped". set_calibration() applies a recorded result without moving (a resume
//              on the robot).
//   Faults    a kFault from a driver stops the movement; fault() gives its message, and the first fault is
//             passed to on_fault() (the app's safe stop, apps/hexapod/safe_stop.h). With a pump, command()
//             then throws ConfigError with it (the loop stops); without one no report is posted.
//   deactivate()  cancel, safe stance, PWM off, stop sampling.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/post.hpp>
#include <opencv2/core.hpp>

#include "devices/balance_detector.h"
#include "devices/body.h"
#include "devices/camera/frame_source.h"
#include "devices/camera/movement_decision.h"
#include "devices/delay.h"
#include "devices/event_port.h"
#include "devices/imu_sampler.h"
#include "devices/mpu6050.h"
#include "devices/pca9685.h"
#include "devices/servo_array.h"
#include "devices/servo_calibration.h"
#include "devices/step_sequencer.h"

namespace ganglion::devices {

struct RobotBodyParameters {
  Pca9685Parameters pwm{};
  ServoArrayCalibration calibration = default_raspclaws_calibration();
  StepParameters step{};
  Mpu6050Parameters imu{};
  ImuSamplerParameters sampler{};
  BalanceParameters balance{};
  camera::MovementDecision::Parameters decision{};
  std::chrono::nanoseconds settle_before_calibration = std::chrono::milliseconds(500);
  double report_per_degree = kReportUnitsPerDegree;  // report units per degree of tilt (see the contract)
  double stride_px = 0.0;           // ground shift of one full stride; 0: binary visual_motion (see the contract)

  void validate() const;  // throws ConfigError("robot body", field, ...)
};

// Runs the executor until done() holds (a simulation's physics loop); empty on the robot.
using BodyPump = std::function<void(const std::function<bool()>& done)>;

struct CalibrationParameters {
  double rest_seconds = 1.0;            // standing still
  int tripod_steps = 4;                 // scripted tripod steps, alternating {1,3,5} and {2,4,6}; ≥ 2
  double split = 0.5;                   // where the threshold goes between the tripod's and the lift's excursion
  double rest_gravity_tolerance = 0.3;  // at rest |accel| must be within 1 g ± this fraction
  double noise_margin = 3.0;            // the threshold must exceed this many times the rest excursion
  std::chrono::seconds timeout{30};     // per scripted movement, on the robot's clock

  void validate() const;  // throws ConfigError("calibration", field, ...)
};

// What calibrate() measured and chose (the run folder's calibration.json).
struct BodyCalibration {
  std::array<double, 3> gyro_bias_rad_s{};
  double rest_accel_m_s2 = 0.0;        // |accel| at rest
  double rest_excursion_deg = 0.0;     // largest tilt change standing still for rest_seconds
  double rest_rate_rad_s = 0.0;        // largest tipping rate standing still
  std::vector<double> tripod_excursion_deg;
  std::vector<double> tripod_rate_rad_s;
  std::vector<int> tripod_progress_px;
  double lift_excursion_deg = 0.0;
  double lift_rate_rad_s = 0.0;
  double threshold_deg = 0.0;          // the balance detector's G_thresh
  double gyro_threshold_report = 0.0;  // the same in report units (threshold_deg × report_per_degree)
  double stride_px = 0.0;              // mean ground shift of the tripod steps after the first
};

template <class Timer>
class RobotBody : public Body {
 public:
  using executor_type = typename Timer::executor_type;

  RobotBody(const executor_type& executor, I2cBus& bus, camera::FrameSource& frames, RobotBodyParameters parameters,
            Delay delay, BodyPump pump)
      : parameters_(validated(std::move(parameters))),
        executor_(executor),
        frames_(frames),
        delay_(delay),
        pump_(std::move(pump)),
        imu_port_(device_ingress_, "imu"),
        servo_port_(device_ingress_, "servos"),
        pwm_(bus, parameters_.pwm, delay),
        servos_(pwm_, parameters_.calibration, servo_port_),
        sequencer_(executor, servos_, parameters_.step),
        imu_(bus, parameters_.imu, delay),
        sampler_(executor, imu_, imu_port_, parameters_.sampler),
        balance_(parameters_.balance) {
    device_ingress_.set_waker([this](const runtime::Event&) {
      if (!drain_scheduled_.exchange(true)) boost::asio::post(executor_, [this] { drain_devices(); });
    });
  }
  RobotBody(const RobotBody&) = delete;
  RobotBody& operator=(const RobotBody&) = delete;

  std::string_view name() const override { return "robot"; }

  DeviceStatus bring_up() {
    DeviceStatus status = servos_.activate();
    if (!status.ok()) return fail(status);
    if (stop_requested()) return DeviceStatus::success();
    delay_(parameters_.settle_before_calibration);
    if (stop_requested()) return DeviceStatus::success();
    status = sampler_.activate([this] { return stop_requested(); });
    if (!status.ok()) return fail(status);
    if (stop_requested()) return DeviceStatus::success();
    sampler_.start();
    if (!grab(before_)) return fail(DeviceStatus::failure(FaultCode::kCameraLost, "camera: " + frames_.describe() + " gave no frame"));
    decision_.emplace(parameters_.decision, before_.size());
    return DeviceStatus::success();
  }

  void command(std::uint8_t legs, Tick) override {
    movement_done_ = false;
    boost::asio::post(executor_, [this, legs] { start_movement(legs); });
    if (!pump_) return;
    pump_([this] { return movement_done_ || faulted(); });
    if (faulted()) throw ConfigError("robot body", "devices", fault());
  }

  // Self-calibration (see the contract). Call from the thread that owns the body, after bring_up(), before
  // activate(); on the robot the executor runs on its own thread meanwhile.
  DeviceStatus calibrate(const CalibrationParameters& p, BodyCalibration& out) {
    p.validate();
    calibrating_ = true;
    const DeviceStatus status = run_calibration(p, out);
    calibrating_ = false;
    if (status.ok()) set_calibration(out);
    return status;
  }

  // Applies a recorded calibration: the detector's threshold and the stride (ConfigError when out of range).
  // Both are read on the executor, so they are written there (the robot's executor runs on its own thread).
  void set_calibration(const BodyCalibration& calibration) {
    BalanceParameters checked = balance_.parameters();
    checked.threshold_deg = calibration.threshold_deg;
    checked.validate();
    if (!std::isfinite(calibration.stride_px)) throw ConfigError("calibration", "stride_px", "must be finite");
    // Shared, not on this stack: a handler that runs after a timeout must not write into a finished frame.
    auto applied = std::make_shared<std::atomic<bool>>(false);
    boost::asio::post(executor_, [this, threshold = calibration.threshold_deg, stride = calibration.stride_px, applied] {
      balance_.set_threshold_deg(threshold);
      parameters_.stride_px = stride;
      *applied = true;
    });
    if (!wait_for([&] { return applied->load(); }, std::chrono::seconds(5)) || !applied->load()) {
      throw ConfigError("calibration", "apply", "the device executor does not run");
    }
    on_calibrated();
  }

  void deactivate() override {
    boost::asio::post(executor_, [this] {
      sequencer_.cancel();
      sequencer_.start_safe_stance([this](const DeviceStatus&) {
        servos_.deactivate();
        sampler_.stop();
        stopped_ = true;
      });
    });
    if (pump_) pump_([this] { return stopped_.load(); });
  }

  BodyPose pose() const override { return {0.0, 0.0, heading_}; }
  std::vector<std::byte> save_state() const override { return {}; }
  void restore_state(std::span<const std::byte>) override {}

  // Observers (executor thread).
  // The first fault's message ("" when none), from any thread.
  std::string fault() const {
    std::lock_guard lock(fault_mutex_);
    return fault_;
  }
  bool faulted() const { return faulted_.load(std::memory_order_acquire); }
  const BalanceDetector& balance() const { return balance_; }
  BalanceDetector& balance() { return balance_; }
  const BalanceVerdict& last_verdict() const { return verdict_; }
  const camera::MovementVerdict& last_decision() const { return decision_verdict_; }
  ServoArray& servos() { return servos_; }
  Mpu6050& imu() { return imu_; }
  ImuSampler<Timer>& sampler() { return sampler_; }
  StepSequencer<Timer>& sequencer() { return sequencer_; }
  const RobotBodyParameters& parameters() const { return parameters_; }
  std::int64_t movements() const { return sequence_; }
  // Whether the executor is inside a camera grab now, from any thread: a movement that does not finish
  // while this holds is a stalled camera, not a stalled step (apps/hexapod/safe_stop.h).
  bool grabbing_frame() const { return grabbing_.load(std::memory_order_acquire); }
  // Whether calibrate() is running, from any thread.
  bool calibrating() const { return calibrating_.load(); }
  // Called on the executor with every frame the camera gives (before and after each movement, and the
  // calibration's): a viewer's tap (the dashboard's thumbnail). It must not keep the frame, which the body
  // reuses, and should be quick, since the body waits for it. Any thread, at any time.
  void set_frame_observer(std::function<void(const cv::Mat&)> observer) {
    std::lock_guard lock(frame_observer_mutex_);
    frame_observer_ = std::move(observer);
  }

 protected:
  // Called on the executor after each movement's report is built, before it is posted (recording hooks).
  virtual void on_movement_finished(const MovementReport&) {}
  // Called once, with the first fault (on the executor, or in bring_up()'s thread): the app's safe stop.
  virtual void on_fault(const DeviceStatus&) {}
  // Called when a calibration is applied (a simulation re-anchors its ground-truth statistics there).
  virtual void on_calibrated() {}
  // Any thread: a stop was requested from outside (the app's supervisor: a signal, the stop button). A
  // bring-up or a calibration then ends at once, and no movement starts on the executor after
  // the request (the stop's park is posted after it is recorded, so a movement posted earlier but run later
  // sees it too).
  virtual bool stop_requested() const { return false; }

 private:
  static RobotBodyParameters validated(RobotBodyParameters p) {
    p.validate();
    p.balance.sample_period_s = std::chrono::duration<double>(p.sampler.period).count();
    return p;
  }

  bool grab(cv::Mat& frame) {
    grabbing_.store(true, std::memory_order_release);
    const bool ok = frames_.grab(frame);
    grabbing_.store(false, std::memory_order_release);
    if (ok) {
      std::lock_guard lock(frame_observer_mutex_);
      if (frame_observer_) frame_observer_(frame);
    }
    return ok;
  }

  // Records the first fault (from the executor, or from the calibrating thread on a timeout) and reports it.
  DeviceStatus fail(const DeviceStatus& status) {
    {
      std::lock_guard lock(fault_mutex_);
      if (faulted_.load(std::memory_order_relaxed)) return status;
      fault_ = status.message;
      faulted_.store(true, std::memory_order_release);
    }
    on_fault(status);
    return status;
  }

  void start_movement(std::uint8_t legs) {
    if (stop_requested()) return;
    if (!grab(before_)) {
      fail(DeviceStatus::failure(FaultCode::kCameraLost, "camera: " + frames_.describe() + " gave no frame"));
      return;
    }
    if (!reference_set_) reference_set_ = balance_.set_reference_from_window();
    balance_.begin_movement();
    legs_ = legs;
    moving_ = true;
    if (!sequencer_.start_step(LegSet(legs))) fail(DeviceStatus::failure(FaultCode::kControllerStalled, "step sequencer busy"));
  }

  void drain_devices() {
    drain_scheduled_ = false;
    for (const runtime::Event& e : device_ingress_.drain(device_tick_++)) {
      if (e.kind == runtime::EventKind::kSensorSample) {
        balance_.add_event(e);
        last_accel_ = std::sqrt(e.value[3] * e.value[3] + e.value[4] * e.value[4] + e.value[5] * e.value[5]);
        samples_seen_.fetch_add(1);
      } else if (e.kind == runtime::EventKind::kFault) {
        const auto& port = e.source == imu_port_.source() ? imu_port_ : servo_port_;
        const auto log = port.fault_log();
        fail(DeviceStatus::failure(static_cast<FaultCode>(e.code), log.empty() ? "device fault" : log.back().message));
        moving_ = false;
      } else if (e.kind == runtime::EventKind::kMovementDone && e.source == servo_port_.source() && moving_) {
        finish_movement();
      }
    }
  }

  void finish_movement() {
    moving_ = false;
    verdict_ = balance_.end_movement();
    cv::Mat after;
    if (!grab(after)) {
      fail(DeviceStatus::failure(FaultCode::kCameraLost, "camera: " + frames_.describe() + " gave no frame"));
      return;
    }
    decision_verdict_ = decision_->decide(before_, after);
    heading_ += decision_verdict_.odometry.rotation_rad;
    const double g = balance_.parameters().use_peak ? verdict_.peak_deg : verdict_.final_deg;
    MovementReport report;
    report.legs = legs_;
    report.gyro_initial = finite_or_zero(verdict_.initial_deg) * parameters_.report_per_degree;
    report.gyro_final = finite_or_zero(g) * parameters_.report_per_degree;
    report.visual_motion = parameters_.stride_px != 0.0 ? decision_verdict_.progress_px / parameters_.stride_px
                                                        : (decision_verdict_.forward ? 1.0 : 0.0);
    report.accel = verdict_.max_accel_m_s2 > 0.0 ? verdict_.min_accel_m_s2 : last_accel_;
    report.yaw = decision_verdict_.odometry.rotation_rad;
    if (!calibrating_) {
      report.sequence = sequence_++;
      on_movement_finished(report);
      post_report(report);
    }
    movement_done_ = true;
  }

  // Waits for done() or a fault: through the pump in a simulation; on the robot, where the executor runs on
  // its own thread, by polling every millisecond. False on timeout.
  bool wait_for(const std::function<bool()>& done, std::chrono::nanoseconds timeout) {
    if (pump_) {
      pump_([&] { return done() || faulted(); });
      return true;
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done() && !faulted() && !stop_requested()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }

  DeviceStatus status_now() const {
    if (faulted()) return DeviceStatus::failure(FaultCode::kNone, fault());
    // A failure (kNone would read as success), so the calibration ends here and sets nothing; the stop's own
    // cause is the one the caller reports.
    return stop_requested() ? DeviceStatus::failure(FaultCode::kCalibrationFailed, "calibration: stopped")
                            : DeviceStatus::success();
  }

  // One scripted movement of the calibration; it reports nothing, its verdict and decision are kept.
  DeviceStatus scripted_movement(std::uint8_t legs, std::chrono::nanoseconds timeout) {
    movement_done_ = false;
    if (stop_requested()) return status_now();
    boost::asio::post(executor_, [this, legs] { start_movement(legs); });
    if (!wait_for([this] { return movement_done_.load(); }, timeout)) {
      return fail(DeviceStatus::failure(FaultCode::kControllerStalled, "calibration: a scripted movement did not finish in time"));
    }
    return status_now();
  }

  // Standing still for `duration`, watched as a movement of no legs: its tilt and rate are the noise.
  DeviceStatus observe_rest(std::chrono::nanoseconds duration, BalanceVerdict& verdict, double& accel) {
    // Shared with the handlers, not on this stack: a handler that runs after a timeout or a fault must not write
    // into a finished frame.
    struct Observation {
      std::atomic<bool> begun{false};
      std::atomic<bool> ended{false};
      BalanceVerdict verdict;
      double accel = 0.0;
    };
    auto observation = std::make_shared<Observation>();
    boost::asio::post(executor_, [this, observation] {
      if (!reference_set_) reference_set_ = balance_.set_reference_from_window();
      balance_.begin_movement();
      observation->begun = true;
    });
    if (!wait_for([&] { return observation->begun.load(); }, std::chrono::seconds(5)) || !observation->begun) {
      return fail(DeviceStatus::failure(FaultCode::kControllerStalled, "calibration: the device executor does not run"));
    }
    delay_(duration);
    boost::asio::post(executor_, [this, observation] {
      observation->verdict = balance_.end_movement();
      observation->accel = last_accel_;  // read on the executor, which writes it
      observation->ended = true;
    });
    if (!wait_for([&] { return observation->ended.load(); }, std::chrono::seconds(5)) || !observation->ended) {
      return fail(DeviceStatus::failure(FaultCode::kControllerStalled, "calibration: the device executor does not run"));
    }
    verdict = observation->verdict;
    accel = observation->accel;
    return status_now();
  }

  static double excursion(const BalanceVerdict& v) {
    return std::isfinite(v.peak_deg - v.initial_deg) ? std::max(0.0, v.peak_deg - v.initial_deg) : 0.0;
  }

  DeviceStatus run_calibration(const CalibrationParameters& p, BodyCalibration& out) {
    out = BodyCalibration{};
    out.gyro_bias_rad_s = imu_.gyro_bias();
    // The balance reference is the mean of a window of samples: on the robot, whose threads start just before,
    // the window fills first (a simulation's bring-up has filled it already).
    const std::uint64_t window = parameters_.balance.window_samples;
    wait_for([&] { return samples_seen_.load() >= window; }, p.timeout);
    if (!status_now().ok()) return status_now();
    const std::uint64_t samples_before = samples_seen_.load();
    BalanceVerdict rest;
    DeviceStatus status = observe_rest(std::chrono::nanoseconds(static_cast<std::int64_t>(p.rest_seconds * 1e9)), rest,
                                       out.rest_accel_m_s2);
    if (!status.ok()) return status;
    if (samples_seen_.load() == samples_before || !rest.valid) {
      return fail(DeviceStatus::failure(FaultCode::kCalibrationFailed,
                                        "calibration: the IMU (" + imu_.label() + ") gave no usable sample in " +
                                            std::to_string(p.rest_seconds) + " s at rest"));
    }
    const double gravity = balance_.parameters().attitude.gravity;
    if (!(std::abs(out.rest_accel_m_s2 - gravity) <= p.rest_gravity_tolerance * gravity)) {
      return fail(DeviceStatus::failure(
          FaultCode::kSensorSaturated, "calibration: the accelerometer reads " + std::to_string(out.rest_accel_m_s2) +
                                           " m/s² at rest, not 1 g ± " + std::to_string(p.rest_gravity_tolerance * 100.0) +
                                           " % (saturated, or not fixed to the robot)"));
    }
    out.rest_excursion_deg = excursion(rest);
    out.rest_rate_rad_s = rest.peak_rate_rad_s;
    double tripod_max = 0.0;
    double progress_sum = 0.0;
    for (int i = 0; i < p.tripod_steps; ++i) {
      status = scripted_movement(i % 2 == 0 ? 0b010101 : 0b101010, p.timeout);
      if (!status.ok()) return status;
      out.tripod_excursion_deg.push_back(excursion(verdict_));
      out.tripod_rate_rad_s.push_back(verdict_.peak_rate_rad_s);
      out.tripod_progress_px.push_back(decision_verdict_.progress_px);
      if (i == 0) continue;  // from the centred stance: not a gait step
      tripod_max = std::max(tripod_max, excursion(verdict_));
      progress_sum += decision_verdict_.progress_px;
    }
    status = scripted_movement(0b011011, p.timeout);
    if (!status.ok()) return status;
    out.lift_excursion_deg = excursion(verdict_);
    out.lift_rate_rad_s = verdict_.peak_rate_rad_s;
    status = scripted_movement(0b010101, p.timeout);
    if (!status.ok()) return status;
    out.threshold_deg = tripod_max + p.split * (out.lift_excursion_deg - tripod_max);
    out.gyro_threshold_report = out.threshold_deg * parameters_.report_per_degree;
    out.stride_px = progress_sum / (p.tripod_steps - 1);
    if (!(out.lift_excursion_deg > tripod_max) || !(out.threshold_deg > p.noise_margin * out.rest_excursion_deg) ||
        !(out.threshold_deg < 180.0)) {
      return DeviceStatus::failure(FaultCode::kCalibrationFailed,
                                   "calibration: this body cannot tell a balanced step from a lost one: tripod steps tilt "
                                   "by up to " + std::to_string(tripod_max) + " deg, a 4-leg lift by " +
                                       std::to_string(out.lift_excursion_deg) + " deg, standing still by " +
                                       std::to_string(out.rest_excursion_deg) + " deg");
    }
    if (out.stride_px == 0.0) {
      return DeviceStatus::failure(FaultCode::kCameraLost, "calibration: the camera saw no ground shift in " +
                                                               std::to_string(p.tripod_steps - 1) +
                                                               " tripod steps (covered, or not looking at the floor?)");
    }
    return DeviceStatus::success();
  }

  static double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

  // Parameters.
  RobotBodyParameters parameters_;
  executor_type executor_;
  camera::FrameSource& frames_;
  std::mutex frame_observer_mutex_;  // a grab (executor) against set_frame_observer (any thread)
  std::function<void(const cv::Mat&)> frame_observer_;
  std::atomic<bool> grabbing_{false};
  Delay delay_;
  BodyPump pump_;
  // Devices, on the body's own ingress.
  runtime::Ingress device_ingress_{1024};
  EventPort imu_port_;
  EventPort servo_port_;
  Pca9685 pwm_;
  ServoArray servos_;
  StepSequencer<Timer> sequencer_;
  Mpu6050 imu_;
  ImuSampler<Timer> sampler_;
  BalanceDetector balance_;
  std::optional<camera::MovementDecision> decision_;
  // State (executor thread, except the flags).
  Tick device_tick_ = 0;
  std::atomic<bool> drain_scheduled_{false};
  std::atomic<bool> movement_done_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<bool> calibrating_{false};
  std::atomic<std::uint64_t> samples_seen_{0};
  bool reference_set_ = false;
  bool moving_ = false;
  std::uint8_t legs_ = 0;
  std::int64_t sequence_ = 0;
  double last_accel_ = 0.0;
  double heading_ = 0.0;
  BalanceVerdict verdict_{};
  camera::MovementVerdict decision_verdict_{};
  mutable std::mutex fault_mutex_;
  std::string fault_;              // guarded by fault_mutex_, written once
  std::atomic<bool> faulted_{false};
  cv::Mat before_;
};

}  // namespace ganglion::devices
