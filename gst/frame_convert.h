// Reads part of a mapped GstVideoFrame of any supported format into an 8-bit BGR image.
#pragma once

#include <gst/video/video.h>
#include <opencv2/core.hpp>

namespace swarmtrack {

// Converts `region` (clipped to the frame) of `frame` into the same region of `bgr`, which must
// have the frame's size and type CV_8UC3. `scratch` is reused between calls for YUV layouts.
// Honours plane strides and odd sizes.
void frameRegionToBgr(const GstVideoFrame* frame, const cv::Rect& region, cv::Mat& bgr,
                      cv::Mat& scratch);

}  // namespace swarmtrack
