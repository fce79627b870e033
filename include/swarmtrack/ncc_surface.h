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
  // `image` and `templ` 8-bit with the same channels (summed over, as OpenCV does), `templ`
  // no larger than `image`. Returns (image - templ + 1) answers in -1..1, CV_32F, a view of a
  // kept buffer valid until the next call; 0 where the image or the template is flat.
  cv::Mat compute(const cv::Mat& image, const cv::Mat& templ);

 private:
  KeptBuffer surface_, sums_, squares_, templ16_, image16_;
};

}  // namespace swarmtrack
