// What is reported of a track (issue 17): the tracker's own confidence blended with its first
// look's evidence at the box, which the background cannot fake, and `lost` decided on that
// blend. How much the look weighs is the tracker's policy (TargetPolicy::look_weight); the
// formula as a whole is in target_tracker.h.
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/first_look.h"
#include "swarmtrack/tracker.h"

namespace swarmtrack {

class TrackVerdict {
 public:
  void reset();
  void setThresholds(double lost, double found);
  // The track is lost until its confidence reaches the found threshold again.
  void markLost() { loss_.markLost(); }
  double foundThreshold() const { return loss_.found_threshold; }
  // Replaces `e`'s confidence and lost. The look is checked on `frame` when the tracker
  // doubts itself (its confidence below kDoubt), while lost, and every kRefresh frames; in
  // between its last evidence is held, so a confident track pays for it rarely.
  void judge(FirstLook& look, const cv::Mat& frame, double weight, Estimate& e);

  static constexpr double kDoubt = 0.5;
  static constexpr int kRefresh = 8;

 private:
  LossDetector loss_;
  int since_check_ = kRefresh;
  double evidence_ = 1.0;
};

}  // namespace swarmtrack
