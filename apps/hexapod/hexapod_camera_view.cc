#include "apps/hexapod/hexapod_camera_view.h"

#include <algorithm>
#include <mutex>

#if defined(GANGLION_HAVE_MUJOCO) || GANGLION_HAVE_ROBOT
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif
#if defined(GANGLION_HAVE_MUJOCO)
#include "devices/sim/mujoco/mujoco_body.h"
#endif
#if GANGLION_HAVE_ROBOT
#include <boost/asio/steady_timer.hpp>

#include "devices/robot_body.h"
#endif

namespace ganglion::apps::hexapod {

#if defined(GANGLION_HAVE_MUJOCO) || GANGLION_HAVE_ROBOT

struct CameraView::State {
  std::chrono::milliseconds period;
  int width;
  std::chrono::steady_clock::time_point next{};  // the executor's alone
  std::mutex mutex;
  cv::Mat latest;  // under mutex
  bool fresh = false;

  void observe(const cv::Mat& frame) {
    const auto now = std::chrono::steady_clock::now();
    if (now < next || frame.empty() || frame.cols <= 0) return;
    next = now + period;
    const int height = std::max(1, frame.rows * width / frame.cols);
    cv::Mat small;
    cv::resize(frame, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    std::lock_guard lock(mutex);
    latest = std::move(small);
    fresh = true;
  }
};

namespace {

template <typename Timer>
std::shared_ptr<CameraView> tap_robot_body(devices::RobotBody<Timer>& body, std::chrono::milliseconds period, int width) {
  auto state = std::make_shared<CameraView::State>();
  state->period = period;
  state->width = width;
  body.set_frame_observer([state](const cv::Mat& frame) { state->observe(frame); });
  return std::make_shared<CameraView>(state);
}

}  // namespace

std::shared_ptr<CameraView> CameraView::tap(devices::Body& body, std::chrono::milliseconds period, int width) {
#if defined(GANGLION_HAVE_MUJOCO)
  if (auto* m = dynamic_cast<devices::sim::mujoco::MujocoBody*>(&body)) return tap_robot_body(*m, period, width);
#endif
#if GANGLION_HAVE_ROBOT
  if (auto* r = dynamic_cast<devices::RobotBody<boost::asio::steady_timer>*>(&body)) {
    return tap_robot_body(*r, period, width);
  }
#endif
  return nullptr;
}

std::vector<unsigned char> CameraView::take_jpeg() {
  cv::Mat image;
  {
    std::lock_guard lock(state_->mutex);
    if (!state_->fresh) return {};
    state_->fresh = false;
    image = state_->latest;  // shares the pixels; the observer replaces, never writes into, latest
  }
  std::vector<unsigned char> jpeg;
  if (!cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 75})) jpeg.clear();
  return jpeg;
}

#else  // a build without a camera

struct CameraView::State {};

std::shared_ptr<CameraView> CameraView::tap(devices::Body&, std::chrono::milliseconds, int) { return nullptr; }

std::vector<unsigned char> CameraView::take_jpeg() { return {}; }

#endif

}  // namespace ganglion::apps::hexapod
