// The object's colours against its context's, as a second answer beside the correlation
// filter's (Staple, Bertinetto et al. 2016): histograms of the object's box and of the rest
// of the root's window, learnt with a rate as the filter is, give every pixel P(object |
// colour); the mean of that over a box centred on each cell answers where the object's colours
// are. The filter knows the object's shape and is thrown by deformation; the colours know
// nothing of shape and are not.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace swarmtrack {

class ColourResponse {
 public:
  // Learns the object in `box` of `patch` (8-bit BGR, the root's window at model pixels) and
  // its context, the rest of the patch: rate 1 starts over, a smaller rate blends in.
  void learn(const cv::Mat& patch, const cv::Rect2d& box, double rate);
  bool trained() const { return !object_.empty(); }

  // For each cell of `grid` (`cell` patch pixels a side), the mean P(object | colour) over a
  // box of `box` size centred on the cell (patch pixels outside the patch count as context).
  void respond(const cv::Mat& patch, cv::Size2d box, int cell, cv::Size grid, cv::Mat& response);

 private:
  static constexpr int kShift = 4;               // 16 bins per channel
  static constexpr int kBins = 256 >> kShift;
  static constexpr int kTable = kBins * kBins * kBins;
  static int binOf(const uint8_t* bgr) {
    return ((bgr[0] >> kShift) * kBins + (bgr[1] >> kShift)) * kBins + (bgr[2] >> kShift);
  }
  void objectness(const cv::Mat& patch);         // P(object | colour) of every pixel

  cv::Mat object_, context_;  // densities, kBins^3 (CV_32F, one row)
  cv::Mat ratio_;             // P(object | colour) per bin
  cv::Mat likely_, sums_;     // scratch: per pixel, and its integral
  cv::Mat counts_[2];         // scratch: this window's counts
};

}  // namespace swarmtrack
