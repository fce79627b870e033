// A tracker whose centre wanders over its object held on the place near its box where the
// target's first look answers best, at the size it answers best at (issue 20). The swarm's
// particles hunt the object's colours wherever they lie on it, so its centroid drifts within
// the object and, from there, off it, and it has no sense of size; the first look cannot
// drift, and within two coarse pixels of the box it corrects, it never jumps
// (docs/design/swarm.md#look-hold).
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/first_look.h"
#include "swarmtrack/tracker.h"

namespace swarmtrack {

class LookHold {
 public:
  // The least answer of the fine look (normalised cross-correlation) that moves a tracker:
  // below it the look may be seeing something else. Held from 0.4, the swarm's chaotic
  // centroid is held more often: 10 starts, tuning part +0.013 on I420 and RGB, and the two
  // formats' sequences agree more closely (docs/design/swarm-format.md#hold).
  static constexpr double kLeast = 0.4;
  // The least answer at which other sizes are tried: sizes compared where the look is surer
  // (off the object a smaller look finds a look-alike more easily).
  static constexpr double kLeastToSize = 0.6;
  // Every kZoomEvery frames the box kZoomStep larger and smaller is tried too: the pace of
  // a zoom it can follow (5% in 4 frames) and the sizes' spacing.
  static constexpr int kZoomEvery = 4;
  static constexpr double kZoomStep = 1.05;
  // A size answers this much better than the present one before the box takes it: the
  // answers of neighbouring sizes differ by about as much as the noise does.
  static constexpr double kZoomGain = 0.01;

  // A track starts from `box`, the size of its first look.
  void start(const cv::Rect2d& box);
  // For a tracker whose policy holds it to its look (TargetPolicy), after its update on
  // `frame`: moves it, and `e` (its estimate there), to the look's best place and size near
  // its centre when the look answers there at least kLeast (other sizes tried from
  // kLeastToSize). Whether it moved.
  bool step(FirstLook& look, const cv::Mat& frame, Tracker& tracker, Estimate& e);
  // The box's size now (the frame may cut the box reported).
  cv::Size2d size() const { return size_; }

 private:
  cv::Size2d size_;
  int frames_ = 0;
};

}  // namespace swarmtrack
