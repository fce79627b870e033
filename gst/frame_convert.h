// Reads part of a mapped GstVideoFrame of any supported format into an 8-bit BGR image, and
// says how the frame codes colour (for drawing on it).
#pragma once

#include <gst/video/video.h>
#include <opencv2/core.hpp>

namespace swarmtrack {

// How a YUV frame codes R'G'B' (the caps' colorimetry: matrix and range).
struct YuvCoding {
  double kr = 0.299, kb = 0.114;       // luma weights of R and B (BT.601 unless the caps say)
  double y_offset = 16, y_scale = 219;  // 8-bit code of black, and white minus black
  double c_offset = 128, c_scale = 224; // chroma code of grey, and its full swing
  bool isBt601Limited() const;
};
YuvCoding yuvCoding(const GstVideoInfo* info);

// Buffers kept between calls, so conversion allocates only when the region grows.
struct ConvertScratch {
  cv::Mat i420;  // the region gathered for cvtColor
};

// Converts `region` (clipped to the frame) of `frame` into the same region of `bgr`, which must
// have the frame's size and type CV_8UC3. Honours plane strides, odd sizes and the caps'
// colorimetry (BT.601 or BT.709 or BT.2020 matrix, limited or full range).
void frameRegionToBgr(const GstVideoFrame* frame, const cv::Rect& region, cv::Mat& bgr,
                      ConvertScratch& scratch);

}  // namespace swarmtrack
