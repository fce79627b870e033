// The SSD of templates at every place of one search window, for many templates in the same
// window (a particle's views, its distractors): SSD = sum(w^2) - 2 sum(w t) + sum(t^2). What
// depends on the window alone (its squares summed over each place, its pixels laid out in
// pairs of neighbours) is prepared once; each template then costs one pass of 16-bit
// multiply-adds over pairs (OpenCV's universal intrinsics), in exact integers.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

class SsdSearch {
 public:
  // Prepares `window` (8-bit, 1 to 4 channels, continuous) for templates of size `templ`.
  void prepare(const cv::Mat& window, cv::Size templ);
  bool preparedFor(cv::Size templ) const { return ready_ && templ == templ_; }
  void forget() { ready_ = false; }  // the window changed; buffers are kept
  // The SSD of `templ` (the prepared size and the window's type) at every place, divided by
  // its number of values: what cv::matchTemplate(TM_SQDIFF) gives over that number.
  void surface(const cv::Mat& templ, cv::Mat& out);

 private:
  bool ready_ = false;
  cv::Size window_, templ_;
  int cn_ = 0, places_ = 0;  // channels; places per row, rounded up to whole vectors
  std::vector<int16_t> pairs_;  // per channel and window row: (w[x], w[x + 1]) for each x
  size_t row_pairs_ = 0;        // pairs per row of pairs_
  std::vector<int16_t> line_;   // one window row's channels apart, while preparing
  std::vector<int32_t> pixel_squares_;  // ... and its pixels' squares summed over channels
  std::vector<int32_t> row_squares_;  // sum of squares of each template-wide run of a row
  cv::Mat squares_;             // CV_32S: sum of squares of each template-sized place
  std::vector<int32_t> taps_;   // the template's values as packed pairs, per channel and row
};

}  // namespace swarmtrack
