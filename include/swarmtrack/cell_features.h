// Features that survive light changes, blur and missing colour, on a grid of cells: gradient
// orientation histograms (HOG-style, Dalal & Triggs 2005), the mean intensity, and two opponent
// colours where the video has colour. OpenCV's HOGDescriptor gives whole-window descriptors,
// not cell maps, so the cells are computed here.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

class CellFeatures {
 public:
  static constexpr int kOrientations = 9;  // unsigned, 20 degrees each
  static constexpr double kClip = 0.2;     // L2-Hys clipping of the normalised bins

  // Channels per cell: the orientations, the intensity, and the two opponent colours.
  static int channels(bool colour) { return kOrientations + 1 + (colour ? 2 : 0); }

  // Fills `out` with channels(colour) maps of (rows / cell) x (cols / cell) CV_32F values from
  // an 8-bit BGR patch whose sides are multiples of `cell`. Reuses its buffers.
  void compute(const cv::Mat& patch, int cell, bool colour, std::vector<cv::Mat>& out);

 private:
  // compute()'s stages, in order; each reads what the one before left in the members.
  void spreadOverCells(cv::Size size, int cell);
  void gradients();
  void orientationBins();
  void vote(int cw, int ch);
  void normalise(int cw, int ch, std::vector<cv::Mat>& out);
  void meansAndColours(const cv::Mat& patch, int cell, bool colour, std::vector<cv::Mat>& out);

  struct Spread {  // the two cells a pixel column (or row) votes into, and their weights
    int c0, c1;
    float w0, w1;
  };
  std::vector<Spread> xs_, ys_;
  cv::Mat gray_;    // CV_32F, 0..1
  cv::Mat dx_, dy_, magnitude_, angle_;  // CV_32F, each pixel's gradient (angle in degrees)
  cv::Mat bin_, bin_weight_;  // each pixel's first orientation bin (CV_32S), the next's weight
  cv::Mat hist_;    // cells x (cells * orientations), unnormalised
  cv::Mat energy_;  // cells, the sum of squared bins
  std::vector<float> gray_sums_;   // one row of cells: their gray sums
  std::vector<int> colour_sums_;   // ... and their colour sums (red - green, 2 yellow - blue)
};

// Whether a frame region has colour: gray video converted to BGR has B = G = R everywhere.
bool hasColour(const cv::Mat& frame, const cv::Rect& region);

}  // namespace swarmtrack
