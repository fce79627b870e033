// Whether a target's texture runs in one direction only (bars, stripes, a fence seen close),
// beyond its box as within it: a match then cannot tell where along the stripes the target
// is (the aperture problem; Lucas and Kanade's structure tensor, Shi and Tomasi's smaller
// eigenvalue), and a tracker that lets motion along them through drifts with whatever pushes
// it: sensor noise, inertia, ties broken in raster order. A frozen frame of videotestsrc's
// colour bars ran both trackers off to the frame's edge. Such a target moves only across its
// stripes. A striped object whose ends show (the box moved along its stripes by half its
// length looks otherwise) can be followed along them by its ends, and is not held.
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/steering.h"  // Vec2

namespace swarmtrack {

class Aperture {
 public:
  // The smaller over the larger eigenvalue of a box's structure tensor below which its
  // texture counts as running in one direction. The development sequences' target boxes
  // have 0.13 or more (docs/design/aperture.md); smpte's bars in a 60-px box 0, 0.0014 under
  // 3 levels of noise, 0.0076 under 8 (a single bars' edge in the box: up to 0.04 under 3).
  static constexpr double kOneDirection = 0.02;
  // ... and the box moved along the stripes by half its length each way (as far as the frame
  // allows), answers its own look at least this well (normalised cross-correlation): the
  // stripes go on past the box, and no end of them is near enough to follow (smpte's bars in
  // a 60-px box: 0.998 under 3 levels of noise, 0.984 under 8).
  static constexpr double kSameAlong = 0.9;
  // Boxes narrower than this (pixels, either side) are never taken for stripes: too few
  // pixels to tell a texture from an outline.
  static constexpr int kLeastSide = 12;
  // The Gaussian (sigma, pixels) the box is smoothed with before its gradients are taken.
  static constexpr double kSmoothing = 1.5;

  // The texture of `box` in `frame` (8-bit, any channels: their tensors add up).
  void learn(const cv::Mat& frame, const cv::Rect2d& box);
  void forget() {
    one_direction_ = false;
    ratio_ = 1.0;
    across_ = Vec2::UnitX();
  }
  bool oneDirection() const { return one_direction_; }
  // Its smaller eigenvalue over its larger (1 for a box with no texture, or under kLeastSide).
  double ratio() const { return ratio_; }
  // `step` without its part along the stripes; unchanged unless oneDirection().
  Vec2 constrain(const Vec2& step) const {
    return one_direction_ ? Vec2(across_ * across_.dot(step)) : step;
  }
  // Whether `p` lies on `box`'s stripes: on the band through `box` along them (false unless
  // oneDirection()). The same stripes go on there, so a look-alike found there is the target.
  bool onStripesOf(const cv::Rect2d& box, const cv::Point2d& p) const {
    if (!one_direction_) return false;
    const cv::Point2d c = (box.tl() + box.br()) * 0.5;
    const double half =
        0.5 * (std::abs(across_.x()) * box.width + std::abs(across_.y()) * box.height);
    return std::abs(across_.x() * (p.x - c.x) + across_.y() * (p.y - c.y)) <= half;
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
  // Whether `frame`'s box `r`, moved along the stripes as kSameAlong says, looks like itself.
  bool sameAlong(const cv::Mat& frame, const cv::Rect& r, const Vec2& along);
  cv::Mat smoothed_, gx_, gy_, product_, moved_, answer_;  // learn()'s scratch, kept
};

}  // namespace swarmtrack
