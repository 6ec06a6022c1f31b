// ganglion/devices/camera/movement_decision.h — the paper's binary forward/no-forward signal.
//
// Lele et al. (seed paper, §III.A) reward forward movement and penalise its absence, decided by "taking the
// difference between the images before and after the movement". This unit is that decision.
//
// Contract
//   Receives  the frame taken just before a movement and the first frame taken after it: 8-bit gray, BGR or
//             BGRA, of the image size given at construction (else ConfigError("movement decision", "frame")).
//   Score     both frames in grayscale, each area-averaged down by `downsample` (sensor noise averages out,
//             and the cost falls by downsample²), then the mean over pixels of |after − before| / 255, in
//             [0, 1]. With compensate_rotation, `after` is first moved back by the scan-line odometry's best
//             shift and the difference is taken where the two overlap, so turning on the spot is not counted
//             as progress (the paper does not do this; it is off by default).
//   Decides   forward = score > threshold.
//   Progress  a second scan-line odometry on the rows of the image's lower half (the ground ahead, which
//             slides along the rows as the body moves forward) gives progress_px: how far the ground moved, in
//             rows, signed. It is a magnitude the binary decision throws away; RobotBody turns it into strides
//             with the stride the self-calibration measured (robot_body.h).
//   Returns   MovementVerdict {forward, score, odometry, progress_px}; odometry is the ScanlineOdometry step
//             from the frame before to the frame after (shift, rotation, translation, residual).
//   Default   threshold 0.02 of full scale (5 grey levels). Sensor noise of σ = 3 grey levels scores about
//             0.003 after 4× downsampling; a step of a few centimetres in front of an office scene scores
//             several times 0.02. docs/camera.md says how to calibrate it on the robot.
#pragma once

#include <opencv2/core.hpp>

#include "devices/camera/scanline_odometry.h"

namespace ganglion::devices::camera {

struct MovementVerdict {
  bool forward = false;
  double score = 0.0;  // mean absolute grey difference, fraction of full scale
  OdometryStep odometry;
  int progress_px = 0;  // the ground's shift along the rows (progress odometry), pixels
};

class MovementDecision {
 public:
  struct Parameters {
    double threshold = 0.02;           // forward when score > threshold; in [0, 1)
    int downsample = 4;                // area-averaging factor before differencing, ≥ 1
    bool compensate_rotation = false;  // undo the odometry's shift before differencing
    ScanlineOdometry::Parameters odometry;
    // Rows of the ground; an empty window means the lower half of the image, max_shift_px is capped to fit.
    ScanlineOdometry::Parameters progress{ProfileAxis::kRows, cv::Rect{}, 24, 41.4 * CV_PI / 180.0, 1.0, 1.0};
  };

  // Validates the parameters against the image size: ConfigError("movement decision", field, ...), or
  // ConfigError("scanline odometry", field, ...) for the odometry's own.
  MovementDecision(const Parameters& parameters, cv::Size image_size);

  MovementVerdict decide(const cv::Mat& before, const cv::Mat& after);

  const Parameters& parameters() const { return parameters_; }

 private:
  double score(int shift_px);

  // Parameters
  Parameters parameters_;
  cv::Size image_size_;
  // Derived: the odometry, with its own parameters, state and buffers
  ScanlineOdometry odometry_;
  ScanlineOdometry progress_;
  // Buffers
  cv::Mat before_gray_, after_gray_;    // CV_8UC1, image size
  cv::Mat before_small_, after_small_;  // CV_8UC1, downsampled overlap
  cv::Mat difference_;                  // CV_8UC1, downsampled overlap
};

}  // namespace ganglion::devices::camera
