// ganglion/devices/camera/frame_source.h — where camera frames come from.
//
// Contract
//   FrameSource   the frame-provider interface behind the Camera device. The VideoCapture source below is one
//                 implementation, the fake camera (fake_frame_source.h) another, and a simulated body can
//                 feed its rendered frames through a third.
//     grab(out)   blocks until the next frame and writes it into `out`: 8-bit, 1 channel (gray) or 3 channels
//                 (BGR, OpenCV's order), reusing out's buffer when size and type match. `out` must not be
//                 left sharing memory the source will overwrite later. Returns false when no frame could be
//                 had (end of a file, device gone, interrupted). Called from one thread at a time.
//     interrupt() may be called from any thread: the grab in progress, or else the next one, returns false
//                 soon. Sources whose grab always returns by itself (VideoCapture) need not implement it.
//     describe()  names the source for messages, e.g. "camera device 0" or "video file 'run.avi'".
//
//   CameraSource  a camera spec, as written in a config or on a command line, parsed:
//                   "0", "1", ..., "/dev/video0"   a V4L2 device, opened with cv::CAP_V4L2
//                   any text containing '!'        a GStreamer pipeline ending in appsink, cv::CAP_GSTREAMER
//                   "fake" or "fake:KEY=VALUE,..." the fake camera (fake_frame_source.h)
//                   anything else                  a video file path or URL, cv::CAP_ANY
//                 parse() throws ConfigError("camera", "source", ...) for an empty spec or a bad device index.
//
//   VideoCaptureFrameSource  a FrameSource over cv::VideoCapture. The constructor opens the source and throws
//                 ConfigError("camera", "source", ...) naming it, and saying what to check, when it cannot.
//                 A pipeline that does not start within open_timeout is such an error too: OpenCV 4.6 waits
//                 without limit for a pipeline to reach PLAYING, and one with a misspelt element (which
//                 gst_parse_launch drops as a recoverable error) never does. The thread that waits on it is
//                 then left behind, blocked; the program is expected to report the error and exit.
//   make_frame_source(source)  the implementation a parsed spec selects (fake or VideoCapture).
//
// On Raspberry Pi OS bookworm the camera is driven by libcamera, which V4L2 index 0 does not reach: use
// kPiCameraPipeline (docs/camera.md), or run the program under `libcamerify` with "0".
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace ganglion::devices::camera {

// The default camera on Raspberry Pi OS bookworm: libcamera through GStreamer, 640×480, BGR, and the appsink
// keeps only the newest buffer so a slow reader never sees stale frames.
inline constexpr std::string_view kPiCameraPipeline =
    "libcamerasrc ! video/x-raw,width=640,height=480 ! videoconvert ! appsink drop=1 max-buffers=1";

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual bool grab(cv::Mat& out) = 0;
  virtual void interrupt() {}
  virtual std::string describe() const = 0;
};

struct CameraSource {
  enum class Kind { kDevice, kFile, kPipeline, kFake };

  Kind kind = Kind::kDevice;
  int device_index = 0;  // kDevice: N of /dev/videoN
  std::string text;      // kFile: the path or URL; kPipeline: the pipeline; kFake: the options after "fake:"

  static CameraSource parse(std::string_view spec);
  std::string describe() const;
};

class VideoCaptureFrameSource final : public FrameSource {
 public:
  static constexpr std::chrono::milliseconds kDefaultOpenTimeout{10000};

  explicit VideoCaptureFrameSource(const CameraSource& source,
                                   std::chrono::milliseconds open_timeout = kDefaultOpenTimeout);

  bool grab(cv::Mat& out) override;
  std::string describe() const override { return source_.describe(); }

 private:
  CameraSource source_;
  // Shared with the thread that opens a pipeline, which may outlive this object if the open never returns.
  std::shared_ptr<cv::VideoCapture> capture_;
};

std::unique_ptr<FrameSource> make_frame_source(const CameraSource& source);

}  // namespace ganglion::devices::camera
