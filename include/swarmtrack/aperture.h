// Whether a target's texture runs in one direction only (bars, stripes, a fence seen close):
// a match then cannot tell where along the stripes the target is (the aperture problem;
// Lucas and Kanade's structure tensor, Shi and Tomasi's smaller eigenvalue), and a tracker
// that lets motion along them through drifts with whatever pushes it: sensor noise, inertia,
// ties broken in raster order. A frozen frame of videotestsrc's colour bars ran both trackers
// off to the frame's edge. Such a target moves only across its stripes.
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/steering.h"  // Vec2

namespace swarmtrack {

class Aperture {
 public:
  // The smaller over the larger eigenvalue of a box's structure tensor below which its
  // texture counts as running in one direction. The development sequences' target boxes
  // have 0.13 or more (docs/design/aperture.md); colour bars 0, and under 0.02 with a
  // camera's noise.
  static constexpr double kOneDirection = 0.02;
  // Boxes narrower than this (pixels, either side) are never taken for stripes: a sliver of
  // an object, or a small one whose outline is most of its gradients, can measure as one
  // direction (slivers of the tests' blob texture did, 6 to 38 pixels across), and a target
  // held to one direction wrongly cannot follow the other.
  static constexpr int kLeastSide = 24;
  // The Gaussian (sigma, pixels) the box is smoothed with before its gradients are taken.
  static constexpr double kSmoothing = 1.5;

  // The texture of `box` in `frame` (8-bit, any channels: their tensors add up).
  void learn(const cv::Mat& frame, const cv::Rect2d& box);
  void forget() { one_direction_ = false; }
  bool oneDirection() const { return one_direction_; }
  // Its smaller eigenvalue over its larger (1 for a box with no texture at all).
  double ratio() const { return ratio_; }
  // `step` without its part along the stripes; unchanged unless oneDirection().
  Vec2 constrain(const Vec2& step) const {
    return one_direction_ ? Vec2(across_ * across_.dot(step)) : step;
  }
  // Where a move from `from` to `to` goes, kept inside a frame of `size`: `to` itself unless
  // oneDirection().
  Vec2 constrain(const Vec2& from, const Vec2& to, cv::Size size) const {
    if (!one_direction_) return to;
    Vec2 x = from + constrain(Vec2(to - from));
    clampToFrame(x, size.width, size.height);
    return x;
  }

 private:
  bool one_direction_ = false;
  double ratio_ = 1.0;
  Vec2 across_ = Vec2::UnitX();  // the larger eigenvalue's direction: across the stripes
  cv::Mat smoothed_, gx_, gy_, product_;  // learn()'s scratch, kept
};

}  // namespace swarmtrack
