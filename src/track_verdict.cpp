#include "swarmtrack/track_verdict.h"

namespace swarmtrack {

void TrackVerdict::reset() {
  loss_.reset();
  since_check_ = kRefresh;
  evidence_ = 1.0;
}

void TrackVerdict::setThresholds(double lost, double found) {
  loss_.lost_threshold = lost;
  loss_.found_threshold = found;
}

void TrackVerdict::judge(FirstLook& look, const cv::Mat& frame, double weight, Estimate& e) {
  if (weight > 0.0 && look.ready()) {
    if (++since_check_ >= kRefresh || e.confidence < kDoubt || loss_.lost()) {
      evidence_ = look.evidence(frame, e.box);
      since_check_ = 0;
    }
    e.confidence = (1.0 - weight) * e.confidence + weight * evidence_;
  }
  e.lost = loss_.update(e.confidence);
}

}  // namespace swarmtrack
