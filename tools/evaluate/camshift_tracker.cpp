#include "camshift_tracker.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace swarmtrack {

namespace {
// Pixels too dark or too grey have no reliable hue (as in OpenCV's camshift sample).
const cv::Scalar kLow(0, 30, 10), kHigh(180, 256, 256);
const int kBins = 16;
const float kHueRange[] = {0, 180};
}  // namespace

void CamShiftTracker::huePlane(const cv::Mat& frame) {
  cv::cvtColor(frame, hsv_, cv::COLOR_BGR2HSV);
  cv::inRange(hsv_, kLow, kHigh, mask_);
  hue_.create(hsv_.size(), CV_8UC1);
  const int from_to[] = {0, 0};
  cv::mixChannels(&hsv_, 1, &hue_, 1, from_to, 1);
}

void CamShiftTracker::init(const cv::Mat& frame, const cv::Rect2d& box) {
  huePlane(frame);
  window_ = cv::Rect(box) & cv::Rect(0, 0, frame.cols, frame.rows);
  CV_Assert(!window_.empty());
  const float* ranges[] = {kHueRange};
  cv::Mat roi = hue_(window_), roi_mask = mask_(window_);
  cv::calcHist(&roi, 1, nullptr, roi_mask, hist_, 1, &kBins, ranges);
  cv::normalize(hist_, hist_, 0, 255, cv::NORM_MINMAX);
  last_centre_ = (cv::Point2d(window_.tl()) + cv::Point2d(window_.br())) * 0.5;
  confidence_.reset();
}

Estimate CamShiftTracker::update(const cv::Mat& frame) {
  huePlane(frame);
  const float* ranges[] = {kHueRange};
  cv::calcBackProject(&hue_, 1, nullptr, hist_, backprojection_, ranges);
  backprojection_ &= mask_;
  const cv::Rect frame_rect(0, 0, frame.cols, frame.rows);
  const cv::RotatedRect found = cv::CamShift(
      backprojection_, window_, cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
  Estimate e;
  if (window_.area() <= 1) {  // collapsed: search around the last centre again
    const int r = std::max(frame.cols, frame.rows) / 8;
    window_ = cv::Rect(int(last_centre_.x) - r, int(last_centre_.y) - r, 2 * r, 2 * r) & frame_rect;
  }
  e.box = cv::Rect2d(found.boundingRect()) & cv::Rect2d(frame_rect);
  if (e.box.area() <= 0) e.box = cv::Rect2d(window_);
  e.centre = (e.box.tl() + e.box.br()) * 0.5;
  e.velocity = e.centre - last_centre_;
  last_centre_ = e.centre;
  const cv::Rect inside = cv::Rect(e.box) & frame_rect;
  e.confidence = confidence_(inside.empty() ? 0.0 : cv::mean(backprojection_(inside))[0] / 255.0);
  return e;
}

void CamShiftTracker::relocate(const cv::Rect2d& box) {
  window_ = cv::Rect(box);
  last_centre_ = (box.tl() + box.br()) * 0.5;
}

}  // namespace swarmtrack
