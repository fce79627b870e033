// Geometry the trackers share: a box from its centre and back, and how far a target's size
// may go.
#pragma once

#include <opencv2/core.hpp>

namespace swarmtrack {

// The box of `size` centred on `centre`.
inline cv::Rect2d rectAround(cv::Point2d centre, cv::Size2d size) {
  return {centre.x - size.width / 2, centre.y - size.height / 2, size.width, size.height};
}

// The centre of `box`.
inline cv::Point2d centreOf(const cv::Rect2d& box) { return (box.tl() + box.br()) * 0.5; }

// A target's size stays within these factors of its first: a look or a body learnt at one
// size says little about the target at a sixteenth or sixteen times its area.
constexpr double kLeastScale = 0.25, kMostScale = 4.0;

// A picture whose every colour channel varies less than this (standard deviation, levels) is
// flat: about the sensor noise on a plain wall, nothing to know a target by.
constexpr double kFlatLevels = 3.0;

}  // namespace swarmtrack
