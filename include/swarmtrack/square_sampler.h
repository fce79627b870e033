// Resampling of a square of the frame to a fixed size, as cv::resize does (area averaging
// when shrinking, bilinear when enlarging), with replicated borders, and without a heap
// allocation once its buffers have grown: cv::resize allocates coefficient tables on every
// call with a non-integer scale, once per particle per frame in a ragdoll.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

class SquareSampler {
 public:
  // Fills `out` (size x size, the frame's 8-bit type) from the integer square `square` of the
  // frame; pixels of the square outside the frame repeat the nearest border pixel.
  void sample(const cv::Mat& frame, const cv::Rect& square, int size, cv::Mat& out);
  // The same for any rectangle of the frame, placed and sized to a fraction of a pixel and
  // resampled to `size` (each axis on its own). Where one output pixel
  // covers more than `max_taps` source pixels along an axis, it averages `max_taps` evenly
  // spaced ones instead of all of them, so the cost stays flat in the frame's resolution.
  void sample(const cv::Mat& frame, const cv::Rect2d& region, cv::Size size, cv::Mat& out,
              int max_taps);

 private:
  struct Tap {
    int source;  // frame column or row
    float weight;
  };
  // Taps of output i are taps[first[i]] .. taps[first[i + 1] - 1].
  struct Axis {
    std::vector<Tap> taps;
    std::vector<int> first;
    void build(int start, int side, int size, int limit);
    void build(double start, double side, int size, int limit, int max_taps);
  };
  void resampleAll(const cv::Mat& frame, cv::Size size, cv::Mat& out);
  template <int CN>
  void resample(const cv::Mat& frame, cv::Size size, cv::Mat& out);
  Axis x_, y_;
  std::vector<float> line_;  // the frame columns read, averaged vertically for one output row
  std::vector<float> sums_;  // one output row before rounding
};

}  // namespace swarmtrack
