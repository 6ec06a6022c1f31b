// ganglion/devices/imu_sampler.h — reads the MPU-6050 at a steady rate and posts each sample to the runtime.
//
// Contract
//   Receives  one Mpu6050 (configured by activate()), an EventPort (the IMU's ingress source).
//   Sends     kSensorSample per good sample: code = sample number (from 0, counting posted samples),
//             value[0..2] gyro rad/s (bias removed), value[3..5] accel m/s², sensor axes. The ingress
//             stamps the tick. A failed read posts kFault with its FaultCode through the port instead; a
//             run of failures with the same code posts once, until a good sample ends the run. A failed
//             read posts no sample. A saturated reading (a word at the end of its range) is a sample, not a
//             fault, while the run of saturated samples is shorter than saturation_limit: an impact or a
//             fall drives the accelerometer past ±4 g for a few milliseconds, and the balance detector
//             should see it as what it is, a movement that lost balance. A longer run (a sensor pinned at
//             its rail) is kSensorSaturated, posted once like any fault.
//   Pacing    start(): an asio timer re-armed at expiry() + period, so it does not drift; when a handler
//             runs so late that the next slot has passed, the missed slots are skipped and counted as
//             overruns. Where the MPU-6050's INT pin is wired to a GPIO, call sample_once() from the
//             line's edge handler instead (GpioInput, gpio.h) and do not start() the timer.
//   activate(stop): bring-up (Mpu6050::configure) and gyro-bias calibration, which ends early once `stop`
//             (optional) holds (Mpu6050::calibrate_gyro_bias); a failure is reported through the port and
//             returned.
//   Threads   every member runs on the executor given at construction (a strand, or a one-thread
//             io_context); stats() may be read from any thread. Stop, and let the pending handler finish
//             (or the io_context stop), before destroying the sampler.
//   The hot path (timer handler → burst read → post) allocates nothing once running: asio recycles the
//   handler's memory, the burst is on the stack and Ingress::post appends into its reserve.
//   Timer is any asio basic_waitable_timer (steady_timer by default), so a simulated clock can drive it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>

#include <boost/asio/steady_timer.hpp>

#include "devices/event_port.h"
#include "devices/mpu6050.h"

namespace ganglion::devices {

struct ImuSamplerParameters {
  std::chrono::nanoseconds period = std::chrono::milliseconds(10);  // match the MPU-6050 rate: 100 Hz
  std::size_t calibration_samples = 100;                            // at activate(); 0 skips calibration
  std::size_t saturation_limit = 25;  // saturated samples in a row that are still samples (0.25 s at 100 Hz)

  void validate() const;  // throws ConfigError("IMU sampler", field, ...)
};

template <class Timer = boost::asio::steady_timer>
class ImuSampler {
 public:
  using executor_type = typename Timer::executor_type;
  struct Stats {
    std::uint64_t samples_posted = 0;
    std::uint64_t failed_reads = 0;
    std::uint64_t faults_posted = 0;
    std::uint64_t overruns = 0;
    std::uint64_t saturated_posted = 0;  // saturated samples posted as samples
  };

  ImuSampler(const executor_type& executor, Mpu6050& imu, EventPort& port, ImuSamplerParameters parameters = {})
      : imu_(imu), port_(port), parameters_(parameters), timer_(executor) {
    parameters_.validate();
  }
  ImuSampler(const ImuSampler&) = delete;
  ImuSampler& operator=(const ImuSampler&) = delete;

  DeviceStatus activate(const std::function<bool()>& stop = nullptr) {
    DeviceStatus status = imu_.configure();
    if (status.ok()) status = imu_.calibrate_gyro_bias(parameters_.calibration_samples, stop);
    port_.fault(status);
    return status;
  }

  void start() {
    if (running_) return;
    running_ = true;
    timer_.expires_after(parameters_.period);
    arm();
  }

  void stop() {
    running_ = false;
    timer_.cancel();
  }

  bool running() const { return running_; }

  void sample_once() {
    ImuSample sample;
    const DeviceStatus status = imu_.read_sample(sample);
    const bool saturated = status.fault == FaultCode::kSensorSaturated;
    saturated_run_ = saturated ? saturated_run_ + 1 : 0;
    if (saturated && saturated_run_ < parameters_.saturation_limit) {
      saturated_posted_.fetch_add(1, std::memory_order_relaxed);
      post(sample);
      return;
    }
    if (!status.ok()) {
      failed_reads_.fetch_add(1, std::memory_order_relaxed);
      if (status.fault != last_fault_) {
        last_fault_ = status.fault;
        port_.fault(status);
        faults_posted_.fetch_add(1, std::memory_order_relaxed);
      }
      return;
    }
    last_fault_ = FaultCode::kNone;
    post(sample);
  }

  Stats stats() const {
    return {samples_posted_.load(std::memory_order_relaxed), failed_reads_.load(std::memory_order_relaxed),
            faults_posted_.load(std::memory_order_relaxed), overruns_.load(std::memory_order_relaxed),
            saturated_posted_.load(std::memory_order_relaxed)};
  }

 private:
  void post(const ImuSample& sample) {
    const std::uint64_t number = samples_posted_.load(std::memory_order_relaxed);
    port_.post(runtime::EventKind::kSensorSample, static_cast<std::int64_t>(number),
               {sample.gyro_rad_s[0], sample.gyro_rad_s[1], sample.gyro_rad_s[2], sample.accel_m_s2[0],
                sample.accel_m_s2[1], sample.accel_m_s2[2]});
    samples_posted_.store(number + 1, std::memory_order_relaxed);
  }

  void arm() {
    timer_.async_wait([this](const boost::system::error_code& error) {
      if (error || !running_) return;
      sample_once();
      if (!running_) return;  // stopped from inside the sample's post
      auto next = timer_.expiry() + parameters_.period;
      const auto now = Timer::clock_type::now();
      while (next < now) {
        next += parameters_.period;
        overruns_.fetch_add(1, std::memory_order_relaxed);
      }
      timer_.expires_at(next);
      arm();
    });
  }

  // Parameters.
  Mpu6050& imu_;
  EventPort& port_;
  ImuSamplerParameters parameters_;
  // State (executor only, except the counters).
  Timer timer_;
  bool running_ = false;
  FaultCode last_fault_ = FaultCode::kNone;
  std::size_t saturated_run_ = 0;
  std::atomic<std::uint64_t> samples_posted_{0};
  std::atomic<std::uint64_t> failed_reads_{0};
  std::atomic<std::uint64_t> faults_posted_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> saturated_posted_{0};
};

extern template class ImuSampler<boost::asio::steady_timer>;

}  // namespace ganglion::devices
