// ganglion/devices/camera/fake_frame_source.h — the camera's fake, chosen by the spec "fake:...".
//
// Contract
//   Sends     BGR frames (CV_8UC3) of width × height showing a seeded random texture (uniform noise blurred
//             with σ = 2 px, so neighbouring columns correlate as in a real scene). The texture is periodic,
//             `period` columns wide, and frame k shows it moved right by k × pan_px_per_frame columns: a
//             camera turning left at a steady rate, which scan-line odometry reads as shift_px =
//             pan_px_per_frame. The same parameters give the same frames, bit for bit.
//   Pacing    one frame each 1/fps seconds, on a drift-free schedule that restarts after a pause (no burst
//             to catch up); fps 0 = as fast as grabbed.
//   Faults    frames   the stream ends after this many frames: every later grab returns false at once, as at
//                      the end of a video file or with a camera unplugged (−1: never ends).
//             stall_at the grab of frame stall_at blocks until interrupt(), as a hung camera does (−1: never).
//   Spec      parse("width=160,height=120,pan=2,fps=30,frames=-1,stall_at=-1,seed=1"): any subset of the keys,
//             comma-separated; a bad key or value throws ConfigError("fake camera", KEY, ...).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

#include "devices/camera/frame_source.h"

namespace ganglion::devices::camera {

class FakeFrameSource final : public FrameSource {
 public:
  struct Parameters {
    int width = 160;                  // pixels, 8..4096
    int height = 120;                 // pixels, 8..4096
    int pan_px_per_frame = 0;         // columns the texture moves right per frame (negative: left)
    double fps = 30.0;                // frames per second; 0 = as fast as grabbed
    std::int64_t frames = -1;         // frames before the stream ends; −1 = endless
    std::int64_t stall_at = -1;       // index of the frame whose grab hangs until interrupt(); −1 = none
    std::uint64_t seed = 1;           // texture seed

    static Parameters parse(std::string_view options);
    void validate() const;  // throws ConfigError("fake camera", field, ...)
  };

  explicit FakeFrameSource(const Parameters& parameters);

  bool grab(cv::Mat& out) override;
  void interrupt() override;
  std::string describe() const override;

  // The texture's width in columns: frames repeat every period / |pan_px_per_frame| frames.
  int period() const { return texture_.cols; }

 private:
  Parameters parameters_;
  cv::Mat texture_;  // CV_8UC1, height × period, built once
  cv::Mat gray_;     // CV_8UC1, height × width, the frame before colour conversion

  std::int64_t next_frame_ = 0;                      // index of the next frame; grab thread only
  std::chrono::steady_clock::time_point next_due_;  // when the next paced frame may be handed out
  bool paced_ = false;                              // next_due_ has been set

  std::mutex mutex_;
  std::condition_variable wake_;
  bool interrupted_ = false;  // guarded by mutex_
};

}  // namespace ganglion::devices::camera
