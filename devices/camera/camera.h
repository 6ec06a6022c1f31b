// ganglion/devices/camera/camera.h — the camera device: a grab thread that keeps only the newest frame.
//
// Contract
//   Lifecycle
//     Camera(parameters, source)  validates the parameters (ConfigError("camera", field, ...)); owns the source.
//     configure(ingress)  registers the ingress source `parameters.name` (configure time, before any post).
//     activate()          starts the grab thread and its watchdog.
//     deactivate()        stops and joins both (interrupting a grab that hangs). The destructor deactivates.
//                         activate() may follow again; frame sequence numbers keep counting.
//   Sends (Ingress events from the source `name`)
//     kFrame  code = frame sequence number: 0, 1, 2, ... one per frame grabbed, per camera.
//             value[0] = frame columns, value[1] = frame rows.
//             Posted once the frame is the one latest() returns.
//     kFault  code = CameraFault (below). value[0] = consecutive failed grabs, value[1] = milliseconds since
//             the last frame (or since activate() when none came). fault_message() has the text.
//             At most one per activation: the camera is then lost and grabs no more until deactivate()
//             and activate().
//   latest(out)  any thread: copies the newest frame into `out` (reusing out's buffer when size and type
//             match) and returns its sequence number; std::nullopt before the first frame. Does not
//             throw (short of running out of memory).
//   Memory    the grab thread fills one of two buffers and swaps it with the published one under a mutex.
//             The first two frames allocate them; after that no frame allocates (Stats::buffer_reallocations
//             counts exceptions, such as a source that changes resolution).
//   Threads   the grab thread calls the source's grab(); the watchdog waits on a condition variable (no
//             polling) and wakes only at its deadline, at the first frame and on deactivate().
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "devices/camera/frame_source.h"
#include "runtime/ingress.h"

namespace ganglion::devices::camera {

// kFault codes from a camera source: both mean the camera is lost. They lie in the range 40..49 that
// devices/faults.h reserves for the camera; kGrabFailed is FaultCode::kCameraLost.
enum class CameraFault : std::int64_t {
  kGrabFailed = 40,  // max_consecutive_failures grabs in a row gave no frame: end of a video file, device unplugged
  kTimeout = 41,     // no frame within frame_timeout (first_frame_timeout before the first): the source hangs
};

class Camera {
 public:
  struct Parameters {
    std::string name = "camera";                         // ingress source name
    int max_consecutive_failures = 5;                    // failed grabs in a row that make the camera lost, ≥ 1
    std::chrono::milliseconds frame_timeout{2000};       // longest gap between frames, > 0
    std::chrono::milliseconds first_frame_timeout{10000};  // longest wait for the first frame after activate(), > 0

    void validate() const;
  };

  enum class State { kUnconfigured, kInactive, kActive, kLost };

  struct Stats {
    std::uint64_t frames = 0;                // frames grabbed and posted
    std::uint64_t failed_grabs = 0;          // grabs that gave no frame
    std::uint64_t buffer_reallocations = 0;  // grabs that replaced a buffer instead of reusing it
  };

  Camera(Parameters parameters, std::unique_ptr<FrameSource> source);
  ~Camera();
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  void configure(runtime::Ingress& ingress);
  void activate();
  void deactivate();

  std::optional<std::int64_t> latest(cv::Mat& out) const;

  State state() const { return state_.load(std::memory_order_acquire); }
  runtime::SourceId source_id() const { return source_id_; }
  std::string fault_message() const;
  Stats stats() const;
  const Parameters& parameters() const { return parameters_; }
  const FrameSource& source() const { return *source_; }

 private:
  void grab_loop();
  void watchdog_loop();
  // With `lock` held on mutex_: marks this activation lost and posts its one kFault. Unlocks.
  void raise_fault(std::unique_lock<std::mutex>& lock, CameraFault fault, const std::string& what);

  Parameters parameters_;
  std::unique_ptr<FrameSource> source_;
  runtime::Ingress* ingress_ = nullptr;  // set by configure()
  runtime::SourceId source_id_ = 0;
  std::atomic<State> state_{State::kUnconfigured};

  mutable std::mutex mutex_;
  std::condition_variable wake_watchdog_;
  cv::Mat latest_;                                    // guarded: the published frame
  std::int64_t latest_sequence_ = -1;                 // guarded: its sequence number, −1 before the first
  std::chrono::steady_clock::time_point last_progress_;  // guarded: the last frame, or activate()
  bool frame_since_activation_ = false;               // guarded
  int consecutive_failures_ = 0;                      // guarded
  bool stopping_ = false;                             // guarded; set by deactivate()
  std::string fault_message_;                         // guarded
  Stats stats_;                                       // guarded
  bool fault_raised_ = false;                         // guarded: this activation has posted its fault

  cv::Mat grab_buffer_;               // grab thread only: the buffer being filled
  std::int64_t next_sequence_ = 0;    // grab thread only
  std::thread grab_thread_;
  std::thread watchdog_thread_;
};

}  // namespace ganglion::devices::camera
