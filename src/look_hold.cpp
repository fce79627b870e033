#include "swarmtrack/look_hold.h"

namespace swarmtrack {

bool holdOnLook(FirstLook& look, const cv::Mat& frame, Tracker& tracker, Estimate& e) {
  if (!tracker.holdsToLook()) return false;
  const auto at = look.bestPlaceNear(frame, e.box, kHoldLeast);
  if (!at) return false;
  const cv::Rect2d moved(at->x - e.box.width / 2, at->y - e.box.height / 2, e.box.width,
                         e.box.height);
  tracker.relocate(moved);
  e.box = moved & cv::Rect2d(0, 0, frame.cols, frame.rows);
  e.centre = *at;
  return true;
}

}  // namespace swarmtrack
