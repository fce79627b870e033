// How much a colour says "object" rather than "its surroundings" (thesis 7.3: features chosen
// against the context): colour histograms of the first box and of the ring around it.
#pragma once

#include <opencv2/core.hpp>

namespace swarmtrack {

class ColourContrast {
 public:
  // Histograms of `box` and of the ring reaching `ring` box sizes further out (clipped).
  void build(const cv::Mat& frame, const cv::Rect& box, double ring = 0.5);
  // P(object | colour) with equal priors: 1 only on the object, 0 only around it, 0.5 when
  // both have it as often (or neither has it).
  double objectness(const cv::Vec3b& colour) const;
  // The mean objectness of every `patch`-sized part of `image` (8-bit BGR): `out` is laid out
  // as a template-matching surface, (image - patch + 1) in size. `pixels` and `sums` are
  // scratch, reused.
  void patchObjectness(const cv::Mat& image, cv::Size patch, cv::Mat& out, cv::Mat& pixels,
                       cv::Mat& sums) const;

 private:
  static constexpr int kBins = 8;  // per channel: coarse, so small boxes fill their bins
  cv::Mat ratio_;                   // P(object | colour), a 3-D table of bins
};

}  // namespace swarmtrack
