// A large target tracked on its picture scaled down to a bounded working area, as CSRT and
// KCF resample their patches: what a tracker reads, learns and keeps then grows with the
// working area, not with the box, so a whole-frame box on a 4000x3000 picture costs about
// what a 200x200 one does. Boxes up to the working area are tracked at full resolution. The
// scales are steps of 1/sqrt(2), so that targets of like sizes share one working picture.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "swarmtrack/tracker.h"

namespace swarmtrack {

class WorkingScale {
 public:
  // The most pixels a target covers where it is tracked: CSRT's 200-pixel template side.
  static constexpr double kArea = 200.0 * 200.0;
  // Steps down to 2^-(kSteps / 2): a 2^16-times larger area than kArea at the most.
  static constexpr int kSteps = 32;

  WorkingScale() = default;
  // The scale a track that starts from `box` works at (1: full resolution).
  static WorkingScale forBox(const cv::Rect2d& box);

  double scale() const { return scale_; }
  bool active() const { return step_ > 0; }
  int step() const { return step_; }  // scale = 2^(-step / 2)
  // The working picture's size for a frame of `full` pixels (the frame's last fraction of a
  // working pixel is left out).
  cv::Size picture(cv::Size full) const;
  // Frame pixels to working pixels, and back.
  cv::Rect2d in(const cv::Rect2d& box) const;
  cv::Rect2d out(const cv::Rect2d& box) const;
  // An estimate, particles and links made on the working picture, in frame pixels.
  void out(Estimate& e) const;
  void out(std::vector<ParticleSample>& particles) const;
  void out(std::vector<LinkSample>& links) const;

 private:
  explicit WorkingScale(int step);
  int step_ = 0;
  double scale_ = 1.0;
};

}  // namespace swarmtrack
