#include "swarmtrack/look_hold.h"

#include "swarmtrack/geometry.h"

#include <algorithm>

namespace swarmtrack {

void LookHold::start(const cv::Rect2d& box) {
  size_ = box.size();
  frames_ = 0;
}

bool LookHold::step(FirstLook& look, const cv::Mat& frame, Tracker& tracker, Estimate& e) {
  if (!look.ready()) return false;
  // Sizes are compared by the looks' answers placed exactly (FirstLook::answer).
  const bool sizing = ++frames_ % kZoomEvery == 0;
  FirstLook::Candidate best = look.answer(frame, rectAround(e.centre, size_), sizing);
  double zoom = 1.0;
  // Other sizes only where this one answers: off the object a smaller look finds a
  // look-alike more easily, and the size would run away.
  if (sizing && best.score >= kLeastToSize) {
    const double now = best.score;
    for (double z : {1.0 / kZoomStep, kZoomStep}) {
      const FirstLook::Candidate c = look.answer(frame, rectAround(e.centre, size_ * z), true);
      if (c.score > std::max(best.score, now + kZoomGain)) best = c, zoom = z;
    }
  }
  if (best.score < kLeast) return false;
  // Along stripes every place answers alike: the first in the search's order would win.
  const Vec2 to = look.aperture().constrain(Vec2(e.centre.x, e.centre.y),
                                      Vec2(best.centre.x, best.centre.y), frame.size());
  best.centre = {to.x(), to.y()};
  size_ *= zoom;
  const cv::Rect2d held = rectAround(best.centre, size_);
  tracker.relocate(held);
  tracker.resize(size_);
  e.box = held & cv::Rect2d(0, 0, frame.cols, frame.rows);
  e.centre = best.centre;
  return true;
}

}  // namespace swarmtrack
