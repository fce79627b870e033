// CamShift (Bradski 1998) on a hue histogram back-projection: the colour baseline the thesis
// compares against (6.5). OpenCV does the work.
#pragma once

#include "swarmtrack/tracker.h"

namespace swarmtrack {

class CamShiftTracker : public Tracker {
 public:
  void init(const cv::Mat& frame, const cv::Rect2d& box) override;
  Estimate update(const cv::Mat& frame) override;
  cv::Rect readRegion(const cv::Size& frame_size) const override {
    return {0, 0, frame_size.width, frame_size.height};  // the back-projection is global
  }
  void relocate(const cv::Rect2d& box) override;
  void particles(std::vector<ParticleSample>& out) const override { out.clear(); }

 private:
  void huePlane(const cv::Mat& frame);
  cv::Mat hsv_, hue_, mask_, hist_, backprojection_;
  cv::Rect window_;
  cv::Point2d last_centre_;
  ConfidenceScale confidence_;
};

}  // namespace swarmtrack
