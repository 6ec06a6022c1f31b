#include "devices/camera/movement_decision.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "devices/camera/grayscale.h"
#include "runtime/types.h"

namespace ganglion::devices::camera {
namespace {

constexpr const char* kWhere = "movement decision";

// The progress odometry's parameters with its default window (the lower half) filled in.
ScanlineOdometry::Parameters progress_parameters(ScanlineOdometry::Parameters p, cv::Size image_size) {
  if (p.window.area() == 0) p.window = cv::Rect(0, image_size.height / 2, image_size.width, image_size.height - image_size.height / 2);
  p.max_shift_px = std::max(1, std::min(p.max_shift_px, (p.window.height - 1) / 2));
  return p;
}

}  // namespace

MovementDecision::MovementDecision(const Parameters& parameters, cv::Size image_size)
    : parameters_(parameters),
      image_size_(image_size),
      odometry_(parameters.odometry, image_size),
      progress_(progress_parameters(parameters.progress, image_size), image_size) {
  if (!std::isfinite(parameters_.threshold) || parameters_.threshold < 0 || parameters_.threshold >= 1) {
    throw ConfigError(kWhere, "threshold", "must be in [0, 1): a fraction of full-scale grey");
  }
  if (parameters_.downsample < 1 || parameters_.downsample > std::min(image_size.width, image_size.height)) {
    throw ConfigError(kWhere, "downsample",
                      "must be from 1 to the image's smaller side (" +
                          std::to_string(std::min(image_size.width, image_size.height)) + " px)");
  }
}

MovementVerdict MovementDecision::decide(const cv::Mat& before, const cv::Mat& after) {
  MovementVerdict verdict;
  verdict.odometry = odometry_.compare(before, after);  // also checks both frames' size and format
  verdict.progress_px = progress_.compare(before, after).shift_px;
  to_grayscale(before, before_gray_, kWhere);
  to_grayscale(after, after_gray_, kWhere);
  verdict.score = score(parameters_.compensate_rotation ? verdict.odometry.shift_px : 0);
  verdict.forward = verdict.score > parameters_.threshold;
  return verdict;
}

double MovementDecision::score(int shift_px) {
  // after[k + shift] shows what before[k] showed: compare those pixels only.
  const bool columns = parameters_.odometry.axis == ProfileAxis::kColumns;
  const int extent = columns ? image_size_.width : image_size_.height;
  const int begin = std::max(0, -shift_px);
  const int end = std::min(extent, extent - shift_px);
  const cv::Range before_range(begin, end);
  const cv::Range after_range(begin + shift_px, end + shift_px);
  const cv::Mat before_overlap = columns ? before_gray_.colRange(before_range) : before_gray_.rowRange(before_range);
  const cv::Mat after_overlap = columns ? after_gray_.colRange(after_range) : after_gray_.rowRange(after_range);

  const int factor = parameters_.downsample;
  if (factor == 1) {
    cv::absdiff(before_overlap, after_overlap, difference_);
  } else {
    const cv::Size small(std::max(1, before_overlap.cols / factor), std::max(1, before_overlap.rows / factor));
    cv::resize(before_overlap, before_small_, small, 0, 0, cv::INTER_AREA);
    cv::resize(after_overlap, after_small_, small, 0, 0, cv::INTER_AREA);
    cv::absdiff(before_small_, after_small_, difference_);
  }
  return cv::mean(difference_)[0] / 255.0;
}

}  // namespace ganglion::devices::camera
