// Normalised cross-correlation of a small template at every place of a small image, as
// cv::matchTemplate(TM_CCOEFF_NORMED) gives it, computed directly: at the sizes the first look
// uses (8x8 in 32x32, 20x20 in 30x30) matchTemplate's transforms cost more than the sums and
// allocate on every call; this allocates nothing once its buffers have grown.
#pragma once

#include <opencv2/core.hpp>

#include "swarmtrack/kept_buffer.h"

namespace swarmtrack {

class NccSurface {
 public:
  // Takes `templ` (8-bit, up to 4 channels) for the calls of compute(image) that follow: its
  // statistics and widened rows are kept, as a look is checked against many frames.
  void setTemplate(const cv::Mat& templ);
  // `image` 8-bit with the template's channels (summed over, as OpenCV does), no smaller than
  // the template. Returns (image - templ + 1) answers in -1..1, CV_32F, a view of a kept
  // buffer valid until the next call; 0 where the image or the template is flat.
  cv::Mat compute(const cv::Mat& image);
  cv::Mat compute(const cv::Mat& image, const cv::Mat& templ) {
    setTemplate(templ);
    return compute(image);
  }
  // Bytes held by the buffers (for the memory test).
  size_t bytes() const {
    return surface_.bytes() + columns_.bytes() + templ16_.bytes() + image16_.bytes();
  }

 private:
  // The template, as compute() reads it: its rows widened to 16 bits and padded with zeros
  // to whole vectors, its per-channel means and its centred norm.
  cv::Size templ_size_;
  int templ_type_ = -1, padded_ = 0;
  double mean_[4] = {0, 0, 0, 0}, norm_ = 0.0;
  KeptBuffer surface_, columns_, templ16_, image16_;
};

}  // namespace swarmtrack
