#include "apps/hexapod/safe_stop.h"

#include <csignal>
#include <cstring>
#include <future>

#include <boost/asio/post.hpp>

#include "runtime/stop_signals.h"

namespace ganglion::apps::hexapod {

std::string_view robot_stop_cause_name(RobotStopCause cause) {
  switch (cause) {
    case RobotStopCause::kDeviceFault: return "device fault";
    case RobotStopCause::kCameraLost: return "camera lost";
    case RobotStopCause::kMovementTimeout: return "movement timeout";
    case RobotStopCause::kBringUpFailed: return "bring-up failed";
    case RobotStopCause::kSignal: return "signal";
    case RobotStopCause::kStopButton: return "stop button";
    case RobotStopCause::kFinished: return "finished";
  }
  return "unknown";
}

int robot_stop_exit_code(const RobotStop& stop) {
  switch (stop.cause) {
    case RobotStopCause::kDeviceFault: return 4;
    case RobotStopCause::kMovementTimeout: return 5;
    case RobotStopCause::kCameraLost: return 6;
    case RobotStopCause::kBringUpFailed: return 7;
    case RobotStopCause::kStopButton: return 8;
    case RobotStopCause::kSignal: return 128 + stop.signal;
    case RobotStopCause::kFinished: return 0;
  }
  return 1;
}

RobotStop signal_stop(int number) {
  const std::string name = runtime::signal_name(number);
  return {RobotStopCause::kSignal, devices::FaultCode::kNone, name,
          "received " + name + " (" + std::to_string(number) + ")", number};
}

std::string describe(const std::optional<ParkResult>& park) {
  if (!park) return "parking failed: the robot thread did not answer";
  if (park->ok()) return "legs in the safe stance, then PWM all-off";
  return "parking failed: " + (park->stance.ok() ? park->all_off.message : park->stance.message);
}

std::string device_of(const std::string& message) {
  const auto colon = message.find(": ");
  return colon == std::string::npos ? message : message.substr(0, colon);
}

std::string describe(const RobotStop& stop) {
  std::string text(robot_stop_cause_name(stop.cause));
  if (stop.fault != devices::FaultCode::kNone) {
    text += " " + std::string(devices::fault_name(stop.fault)) + " (fault code " +
            std::to_string(static_cast<std::int64_t>(stop.fault)) + ")";
  }
  if (!stop.device.empty()) text += " on " + stop.device;
  if (!stop.message.empty()) text += ": " + stop.message;
  return text;
}

SupervisedRobotBody::SupervisedRobotBody(devices::I2cBus& bus, devices::camera::FrameSource& frames,
                                         devices::RobotBodyParameters parameters, devices::Delay delay,
                                         std::chrono::milliseconds movement_timeout)
    : Base(robot_context.get_executor(), bus, frames, std::move(parameters), std::move(delay), nullptr),
      movement_timeout_(movement_timeout),
      frames_(frames),
      signal_port_(stop_ingress_, "signals"),
      button_port_(stop_ingress_, "stop_button"),
      signals_(supervisor_context),
      watchdog_(supervisor_context) {
  if (movement_timeout_ <= std::chrono::milliseconds::zero()) {
    throw ConfigError("robot", "step.movement_timeout_ms", "must be > 0");
  }
  stop_ingress_.set_waker([this](const runtime::Event&) {
    if (!drain_scheduled_.exchange(true)) boost::asio::post(supervisor_context, [this] { drain_stop_ingress(); });
  });
}

SupervisedRobotBody::~SupervisedRobotBody() {
  boost::asio::post(supervisor_context, [this] {
    boost::system::error_code ignored;
    signals_.cancel(ignored);
    watchdog_.cancel();
  });
  robot_work_.reset();
  supervisor_work_.reset();
  robot_context.stop();
  supervisor_context.stop();
  if (robot_thread_.joinable()) robot_thread_.join();
  if (supervisor_thread_.joinable()) supervisor_thread_.join();
  while (!kept_.empty()) kept_.pop_back();
}

void SupervisedRobotBody::attach_loop(boost::asio::io_context& loop_io) {
  std::lock_guard lock(mutex_);
  loop_io_ = &loop_io;
  run_began_ = true;
  // A stop whose park finished before the loop existed (during the calibration) ends the loop's first pace.
  if (park_ && stop_ && stop_->cause != RobotStopCause::kFinished) {
    boost::asio::post(loop_io, [stop = *stop_] { throw RobotStopped(stop); });
  }
}

void SupervisedRobotBody::on_robot_thread(const std::function<void()>& work) {
  if (!robot_thread_.joinable()) {
    work();
    return;
  }
  std::promise<void> done;
  boost::asio::post(robot_context, [&] {
    try {
      work();
      done.set_value();
    } catch (...) {
      done.set_exception(std::current_exception());
    }
  });
  done.get_future().get();
}

void SupervisedRobotBody::start() {
  if (robot_thread_.joinable()) return;
  robot_work_.emplace(robot_context.get_executor());
  supervisor_work_.emplace(supervisor_context.get_executor());
  robot_thread_ = std::thread([this] { robot_context.run(); });
  supervisor_thread_ = std::thread([this] { supervisor_context.run(); });
}

void SupervisedRobotBody::watch_signals() {
  if (watching_signals_) return;
  watching_signals_ = true;
  signals_.add(SIGINT);
  signals_.add(SIGTERM);
  // A signal that came during bring-up, before this set took the handlers over, was recorded by the
  // program's own handler (runtime/stop_signals.h): it stops the run safely as soon as the robot starts.
  if (const int number = runtime::stop_signal(); number != 0) {
    signal_port_.post(runtime::EventKind::kStop, static_cast<std::int64_t>(devices::StopReason::kSignal),
                      {static_cast<double>(number)});
  }
  await_signal();
}

// Runs on the supervisor thread, after asio's own signal handler has noted the signal: post, nothing more.
void SupervisedRobotBody::await_signal() {
  signals_.async_wait([this](const boost::system::error_code& error, int number) {
    if (error) return;
    signal_port_.post(runtime::EventKind::kStop, static_cast<std::int64_t>(devices::StopReason::kSignal),
                      {static_cast<double>(number)});
    await_signal();
  });
}

void SupervisedRobotBody::drain_stop_ingress() {
  drain_scheduled_ = false;
  for (const runtime::Event& e : stop_ingress_.drain(stop_tick_++)) {
    if (e.kind == runtime::EventKind::kStop && e.code == static_cast<std::int64_t>(devices::StopReason::kSignal)) {
      request_stop(signal_stop(static_cast<int>(e.value[0])));
    } else if (e.kind == runtime::EventKind::kStop) {
      request_stop({RobotStopCause::kStopButton, devices::FaultCode::kNone, "stop button", "pressed", 0});
    } else if (e.kind == runtime::EventKind::kFault) {
      const auto log = button_port_.fault_log();
      const std::string message = log.empty() ? "stop button line failed" : log.back().message;
      request_stop({RobotStopCause::kDeviceFault, static_cast<devices::FaultCode>(e.code), device_of(message), message, 0});
    }
  }
}

void SupervisedRobotBody::command(std::uint8_t legs, Tick tick) {
  std::lock_guard lock(mutex_);
  if (stop_) return;  // stopping: the run ends at the loop's next pace
  const std::int64_t movement = commanded_.fetch_add(1);
  if (on_command) on_command(legs, tick);
  Base::command(legs, tick);
  boost::asio::post(supervisor_context, [this, movement, legs] { arm_watchdog(movement, legs); });
}

void SupervisedRobotBody::arm_watchdog(std::int64_t movement, std::uint8_t legs) {
  if (finished_.load() > movement) return;
  watchdog_.expires_after(movement_timeout_);
  watchdog_.async_wait([this, movement, legs](const boost::system::error_code& error) {
    if (error || finished_.load() > movement) return;
    if (grabbing_frame()) {  // the robot thread waits on the camera, not on the legs
      request_stop({RobotStopCause::kCameraLost, devices::FaultCode::kCameraLost, "camera",
                    "camera: " + frames_.describe() + " gave no frame within " +
                        std::to_string(movement_timeout_.count()) + " ms (it stalled)",
                    0});
      return;
    }
    request_stop({RobotStopCause::kMovementTimeout, devices::FaultCode::kNone, "step sequencer",
                  "movement " + std::to_string(movement) + " (legs " + std::to_string(legs) +
                      ") did not finish within " + std::to_string(movement_timeout_.count()) + " ms",
                  0});
  });
}

void SupervisedRobotBody::on_movement_finished(const devices::MovementReport&) {
  finished_.fetch_add(1);
  boost::asio::post(supervisor_context, [this] { watchdog_.cancel(); });
}

void SupervisedRobotBody::on_fault(const devices::DeviceStatus& status) {
  const bool camera = status.fault == devices::FaultCode::kCameraLost;
  const RobotStopCause cause = !run_began_ || calibrating() ? RobotStopCause::kBringUpFailed
                               : camera          ? RobotStopCause::kCameraLost
                                                 : RobotStopCause::kDeviceFault;
  request_stop({cause, status.fault, device_of(status.message), status.message, 0});
}

void SupervisedRobotBody::request_stop(RobotStop stop) {
  {
    std::lock_guard lock(mutex_);
    if (stop_) return;
    stop_ = std::move(stop);
    // Under the lock, so no command() can post a movement after the park.
    boost::asio::post(robot_context, [this] { park(); });
  }
  frames_.interrupt();  // a grab blocked on a hung camera returns, so the robot thread reaches the park
  boost::asio::post(supervisor_context, [this] { watchdog_.cancel(); });
}

bool SupervisedRobotBody::stop_requested() const {
  return stop().has_value() || (!watching_signals_.load() && runtime::stop_signal() != 0);
}

std::optional<RobotStop> SupervisedRobotBody::stop() const {
  std::lock_guard lock(mutex_);
  return stop_;
}

std::optional<ParkResult> SupervisedRobotBody::park_result() const {
  std::lock_guard lock(mutex_);
  return park_;
}

bool SupervisedRobotBody::wait_parked(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return parked_cv_.wait_for(lock, timeout, [this] { return park_.has_value(); });
}

void SupervisedRobotBody::park() {
  sequencer().cancel();
  if (!sequencer().start_safe_stance([this](const devices::DeviceStatus& status) { finish_park(status); })) {
    finish_park(devices::DeviceStatus::failure(devices::FaultCode::kControllerStalled, "step sequencer busy"));
  }
}

void SupervisedRobotBody::finish_park(const devices::DeviceStatus& stance) {
  ParkResult result{stance, servos().all_off()};
  sampler().stop();
  RobotStop stop;
  boost::asio::io_context* loop_io = nullptr;
  {
    std::lock_guard lock(mutex_);
    park_ = result;
    stop = *stop_;
    loop_io = loop_io_;
  }
  parked_cv_.notify_all();
  if (stop.cause != RobotStopCause::kFinished && loop_io != nullptr) {
    boost::asio::post(*loop_io, [stop] { throw RobotStopped(stop); });
  }
}

bool SupervisedRobotBody::stop_and_wait(RobotStop stop, std::chrono::milliseconds timeout) {
  request_stop(std::move(stop));
  if (robot_thread_.joinable()) return wait_parked(timeout);
  // Not started (bring-up failed): run the robot executor here until the park is done.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  robot_context.restart();
  while (!park_result()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    robot_context.run_one_for(deadline - now);
  }
  return true;
}

void SupervisedRobotBody::deactivate() {
  stop_and_wait({RobotStopCause::kFinished, devices::FaultCode::kNone, "", "", 0}, park_timeout);
}

}  // namespace ganglion::apps::hexapod
