// A tracker whose centre wanders over its object held on the place near its box where the
// target's first look answers best (issue 20). The swarm's particles hunt the object's
// colours wherever they lie on it, so its centroid drifts within the object and, from
// there, off it; the first look cannot drift, and within two coarse pixels of the box it
// only corrects the centre, it never jumps (tools/experiments/changes.md, "the swarm held on
// its first look").
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/first_look.h"
#include "swarmtrack/tracker.h"

namespace swarmtrack {

// The least answer of the fine look (normalised cross-correlation) that moves a tracker:
// below it the look may be seeing something else. 0.4 to 0.6 measured alike.
constexpr double kHoldLeast = 0.6;

// For a tracker that holdsToLook(): moves it, and `e` (its estimate on `frame`), onto the
// look's best place near the box when the look answers there at least kHoldLeast. Whether
// it moved.
bool holdOnLook(FirstLook& look, const cv::Mat& frame, Tracker& tracker, Estimate& e);

}  // namespace swarmtrack
