// Scratch memory that grows and never shrinks. OpenCV's create() reallocates on any change of
// size, so a per-frame step asking for varying sizes would allocate on every frame; views of a
// kept buffer stop allocating once the largest size has been seen.
#pragma once

#include <algorithm>

#include <opencv2/core.hpp>

namespace swarmtrack {

class KeptBuffer {
 public:
  // A view of `size` and `type`. The storage grows to twice the size asked on each side, up
  // to `limit` (a swarm spreading over the frame reallocates a few times, not every frame).
  // The view is a header of its own, not a ROI: filters and detectors treat its edge as the
  // image's, and never read the storage beyond it.
  cv::Mat view(cv::Size size, int type, cv::Size limit = {1 << 20, 1 << 20}) {
    if (storage_.type() != type || storage_.cols < size.width || storage_.rows < size.height) {
      const bool same = storage_.type() == type;
      storage_.create(std::max(same ? storage_.rows : 0, std::min(size.height * 2, limit.height)),
                      std::max(same ? storage_.cols : 0, std::min(size.width * 2, limit.width)),
                      type);
    }
    return cv::Mat(size, type, storage_.data, storage_.step);
  }
  // A continuous image of `size` and `type` (its rows back to back, as cvtColor's planar YUV
  // layouts need): the storage is then one row of bytes, grown to twice what it held when too
  // small. Use one buffer either way, views or continuous images, not both.
  cv::Mat continuous(cv::Size size, int type) {
    const size_t need = size_t(size.area()) * CV_ELEM_SIZE(type);
    const size_t have = storage_.type() == CV_8UC1 && storage_.rows == 1 ? storage_.total() : 0;
    if (have < need) storage_.create(1, int(std::max(need, 2 * have)), CV_8UC1);
    return cv::Mat(size, type, storage_.data);
  }
  size_t bytes() const { return storage_.total() * storage_.elemSize(); }

 private:
  cv::Mat storage_;
};

}  // namespace swarmtrack
