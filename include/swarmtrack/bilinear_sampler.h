// The bilinear resize of an 8-bit image (one to four channels) to a scale, sampled only where a
// region of the scaled picture asks, and without a heap allocation once its buffers have
// grown: cv::resize allocates its coefficient tables on every call at almost every scale.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "swarmtrack/kept_buffer.h"

namespace swarmtrack {

class BilinearSampler {
 public:
  // Fills `out` (region.size(), `plane`'s type: 8 bits, 1 to 4 channels) with `region` of the
  // picture `plane` makes at `sx` x `sy` of its size: pixel (X, Y) of that picture is
  // `plane`'s bilinear value at ((X + 0.5) / sx - 0.5, (Y + 0.5) / sy - 0.5), borders
  // repeated (also for a region reaching past the picture), with weights in 1/128
  // (cv::resize's INTER_LINEAR mapping, on the whole picture rather than on the part read).
  void sample(const cv::Mat& plane, const cv::Rect& region, double sx, double sy, cv::Mat& out);

 private:
  struct Rows;  // the parallel loop body
  std::vector<int> x_at_;        // per output byte: its left tap's place in a blended row
  std::vector<short> x_weight_;  // ... and the right tap's weight
  std::vector<short> x_pairs_;   // ... both weights, left then right (one channel)
  std::vector<int> x_packed_;    // per output pixel: both weights in one 32-bit value
  KeptBuffer blended_;           // per stripe of rows: a row's two source rows blended (16 bits)
};

}  // namespace swarmtrack
