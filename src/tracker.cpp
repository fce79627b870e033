#include "swarmtrack/tracker.h"

#include <algorithm>

namespace swarmtrack {

bool LossDetector::update(double confidence) {
  if (lost_) {
    if (confidence >= found_threshold) {
      lost_ = false;
      below_ = 0;
    }
  } else if (confidence < lost_threshold) {
    if (++below_ >= lost_frames) lost_ = true;
  } else {
    below_ = 0;
  }
  return lost_;
}

double ConfidenceScale::operator()(double raw) {
  if (frames_ < kFrames) reference_ += (raw - reference_) / ++frames_;
  return std::clamp(raw / std::max(1e-9, reference_), 0.0, 1.0);
}

}  // namespace swarmtrack
