#include "swarmtrack/tracker.h"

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

}  // namespace swarmtrack
