// How much a colour says "object" rather than "its surroundings" (thesis 7.3: features chosen
// against the context): colour histograms of the first box and of the ring around it.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace swarmtrack {

class ColourContrast {
 public:
  // Histograms of `box` and of the ring reaching `ring` box sizes further out (clipped).
  void build(const cv::Mat& frame, const cv::Rect& box, double ring = 0.5);
  // P(object | colour) with equal priors: 1 only on the object, 0 only around it, 0.5 when
  // both have it as often (or neither has it).
  double objectness(const cv::Vec3b& colour) const;
  // The same from histograms whose votes and look-ups are shared between the bins' centres
  // (trilinear): continuous in the colour, so a one-level difference (two converters'
  // rounding) moves it a little, never by a whole bin's jump.
  double smoothObjectness(const cv::Vec3b& colour) const;
  // The mean objectness of every `patch`-sized part of `image` (8-bit BGR): `out` is laid out
  // as a template-matching surface, (image - patch + 1) in size. `pixels` and `sums` are
  // scratch, reused.
  void patchObjectness(const cv::Mat& image, cv::Size patch, cv::Mat& out, cv::Mat& pixels,
                       cv::Mat& sums) const;

 private:
  static constexpr int kBins = 8;  // per channel: coarse, so small boxes fill their bins
  cv::Mat ratio_;                   // P(object | colour), a 3-D table of bins
  // The same densities with every pixel's vote shared among the 8 bins around its colour
  // (flat bins^3 tables), which smoothObjectness() interpolates.
  std::vector<double> soft_object_, soft_context_;
  // Even odds worth about one pixel of a 30 x 30 box, so a colour at the edge of what either
  // side has fades to 0.5 instead of jumping there.
  static constexpr double kPrior = 1e-3;
};

}  // namespace swarmtrack
