// ganglion/apps/hexapod/safe_stop.h — the robot body under supervision: every fault, a movement that never
// finishes, a lost camera, a signal or the stop button ends in the same orderly stop (docs/hardware.md, "Faults and the safe stop").
//
// Contract
//   SupervisedRobotBody(bus, frames, parameters, delay, movement_timeout)
//     a devices::RobotBody<steady_timer> (devices/robot_body.h) that owns the two executors it runs on:
//       robot thread       the body's drivers: servo slew and step timers, the IMU sampler, the camera grab;
//       supervisor thread  the stop ingress (source "signals", and "stop_button" when one is wired), the
//                          SIGINT/SIGTERM signal_set and the movement watchdog. It never blocks on a device,
//                          so it still acts when the robot thread is stuck in a camera grab.
//     bring_up() on the calling thread before start(); start() launches both threads (calibrate() needs
//     them); attach_loop(io) names the loop's io_context (the Simulator's, once the HexapodLoop is built),
//     and a stop that came before it is posted to it then. on_robot_thread(f) runs f on the robot thread
//     and waits (on the calling thread when the threads have not started): wiring a device the robot
//     thread already drives. watch_signals() and start() are idempotent.
//   Stop causes and what starts them (the first one wins; later ones are ignored):
//     kDeviceFault      RobotBody::on_fault: a kFault from a driver (bus NACK/timeout/short read, wrong or
//                       missing chip, stuck or saturated sensor, GPIO); fault code and message from it
//     kBringUpFailed    the same before attach_loop(), or while RobotBody::calibrate runs: bring-up, the
//                       self-calibration or the wait between them failed (nothing was learned)
//     kCameraLost       the same, with fault code kCameraLost (the camera gave no frame); or the watchdog,
//                       when the step has not reported within movement_timeout because the robot thread is
//                       still inside a camera grab (a stalled camera: device "camera", "... (it stalled)")
//     kMovementTimeout  the watchdog: a commanded step has not reported within movement_timeout
//     kSignal           SIGINT or SIGTERM: asio::signal_set on the supervisor posts kStop with code
//                       StopReason::kSignal (value[0] = the signal number) through the "signals" port into
//                       the stop ingress; its drain requests the stop. No work runs in a signal handler.
//                       Before watch_signals(), the program's own handler records a signal
//                       (runtime/stop_signals.h) and stop_requested() holds from then: bring_up() ends at
//                       its next check (RobotBody::bring_up), and the session requests this stop.
//     kStopButton       the StopButton's kStop (StopReason::kButton) through the same ingress
//     kFinished         deactivate() when no stop was requested (the run ended, or the app is leaving)
//   The orderly stop: the camera grab is interrupted; on the robot thread the step is cancelled, the servos
//   go to the safe stance (every servo at its calibrated centre, slew-limited) and then PWM all-off
//   (ALL_LED_OFF_H = 0x10), and sampling stops: parked. Then, unless the cause is kFinished, a handler
//   that throws RobotStopped(stop) is posted to loop_io, the loop's io_context, so the run ends at the
//   loop's next pace (HexapodLoop::run rethrows it); the app saves its checkpoint and exits with
//   robot_stop_exit_code(). After a stop, command() starts nothing.
//   stop_and_wait(stop, timeout) requests a stop and waits for the park (running the robot executor on the
//   calling thread when start() was never called). deactivate() is stop_and_wait(kFinished, park_timeout).
//   The destructor stops and joins both threads before the body's devices go.
//   Exit codes (docs/hexapod.md): 4 device fault, 5 movement timeout, 6 camera lost, 7 bring-up failed,
//   8 stop button, 128 + signal for a signal (130 SIGINT, 143 SIGTERM), 0 finished.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "devices/event_port.h"
#include "devices/robot_body.h"

namespace ganglion::apps::hexapod {

enum class RobotStopCause { kDeviceFault, kCameraLost, kMovementTimeout, kBringUpFailed, kSignal, kStopButton, kFinished };

std::string_view robot_stop_cause_name(RobotStopCause cause);

struct RobotStop {
  RobotStopCause cause = RobotStopCause::kFinished;
  devices::FaultCode fault = devices::FaultCode::kNone;  // the driver's fault code (device faults, camera)
  std::string device;   // what stopped it: "PCA9685 at 0x40", "MPU-6050 at 0x68", "camera", "SIGTERM", ...
  std::string message;  // the driver's message, or what the supervisor saw
  int signal = 0;       // kSignal: the signal number
};

int robot_stop_exit_code(const RobotStop& stop);
// The stop of signal `number`: device "SIGTERM", message "received SIGTERM (15)".
RobotStop signal_stop(int number);
// One line for people: "device fault bus_nack (code 1) on PCA9685 at 0x40: <message>".
std::string describe(const RobotStop& stop);
// The device a driver's message names: the text before its first ": " ("PCA9685 at 0x40").
std::string device_of(const std::string& message);

class RobotStopped : public std::runtime_error {
 public:
  explicit RobotStopped(RobotStop stop) : std::runtime_error(describe(stop)), stop_(std::move(stop)) {}
  const RobotStop& stop() const { return stop_; }

 private:
  RobotStop stop_;
};

// What the park did: the safe stance's and the all-off's status.
struct ParkResult {
  devices::DeviceStatus stance;
  devices::DeviceStatus all_off;
  bool ok() const { return stance.ok() && all_off.ok(); }
};

// How the legs were parked, for people: "legs in the safe stance, then PWM all-off", or what failed
// ("parking failed: ..."; "the robot thread did not answer" when there is no result).
std::string describe(const std::optional<ParkResult>& park);

namespace detail {
// The executors, built before the RobotBody base that runs on them (base-from-member).
struct RobotExecutors {
  boost::asio::io_context robot_context{1};
  boost::asio::io_context supervisor_context{1};
};
}  // namespace detail

class SupervisedRobotBody final : private detail::RobotExecutors, public devices::RobotBody<boost::asio::steady_timer> {
 public:
  using Base = devices::RobotBody<boost::asio::steady_timer>;

  SupervisedRobotBody(devices::I2cBus& bus, devices::camera::FrameSource& frames, devices::RobotBodyParameters parameters,
                      devices::Delay delay, std::chrono::milliseconds movement_timeout);
  ~SupervisedRobotBody() override;

  // Threads: start() after bring_up(); watch_signals() any time before start().
  void attach_loop(boost::asio::io_context& loop_io);
  void start();
  void watch_signals();
  boost::asio::io_context& robot_io() { return robot_context; }
  boost::asio::io_context& supervisor_io() { return supervisor_context; }
  runtime::Ingress& stop_ingress() { return stop_ingress_; }
  devices::EventPort& stop_button_port() { return button_port_; }

  void on_robot_thread(const std::function<void()>& work);

  void command(std::uint8_t legs, Tick tick) override;
  void deactivate() override;

  // Any thread. The first request decides the cause.
  void request_stop(RobotStop stop);
  bool stop_and_wait(RobotStop stop, std::chrono::milliseconds timeout);
  std::optional<RobotStop> stop() const;
  // Waits until parked; false on timeout (the robot thread is stuck).
  bool wait_parked(std::chrono::milliseconds timeout) const;
  std::optional<ParkResult> park_result() const;

  std::chrono::milliseconds park_timeout{10000};
  // Keeps an object that runs on the body's executors (a GPIO line) until the threads have stopped.
  void keep(std::shared_ptr<void> object) { kept_.push_back(std::move(object)); }
  // Called by command() (caller's thread) before a movement starts: --fake-fault injection, tests.
  std::function<void(std::uint8_t legs, Tick tick)> on_command;

 protected:
  void on_movement_finished(const devices::MovementReport& report) override;
  void on_fault(const devices::DeviceStatus& status) override;
  bool stop_requested() const override;

 private:
  void drain_stop_ingress();
  void await_signal();
  void arm_watchdog(std::int64_t movement, std::uint8_t legs);  // supervisor thread
  void park();
  void finish_park(const devices::DeviceStatus& stance);

  // Parameters.
  std::chrono::milliseconds movement_timeout_;
  devices::camera::FrameSource& frames_;
  // The stop ingress and its sources (configure time).
  runtime::Ingress stop_ingress_{64};
  devices::EventPort signal_port_;
  devices::EventPort button_port_;
  // Supervisor thread.
  boost::asio::signal_set signals_;
  boost::asio::steady_timer watchdog_;
  Tick stop_tick_ = 0;
  std::atomic<bool> drain_scheduled_{false};
  std::atomic<std::int64_t> commanded_{0};  // movements commanded
  std::atomic<std::int64_t> finished_{0};   // movements reported
  // Guarded by mutex_: the stop, and the order of command posts against the park post.
  mutable std::mutex mutex_;
  mutable std::condition_variable parked_cv_;
  std::optional<RobotStop> stop_;
  std::optional<ParkResult> park_;
  boost::asio::io_context* loop_io_ = nullptr;
  std::atomic<bool> run_began_{false};  // attach_loop(): a fault from here on is no longer bring-up's
  std::atomic<bool> watching_signals_{false};  // set by watch_signals(), read by stop_requested() on any thread
  // Threads.
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> robot_work_;
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> supervisor_work_;
  std::thread robot_thread_;
  std::thread supervisor_thread_;
  std::vector<std::shared_ptr<void>> kept_;
};

}  // namespace ganglion::apps::hexapod
