// Reads part of a mapped GstVideoFrame of any supported format into an 8-bit BGR image, and
// says how the frame codes colour (for drawing on it).
#pragma once

#include <gst/video/video.h>
#include <opencv2/core.hpp>

#include "swarmtrack/bilinear_sampler.h"
#include "swarmtrack/kept_buffer.h"

namespace swarmtrack {

// How a YUV frame codes R'G'B' (the caps' colorimetry: matrix and range).
struct YuvCoding {
  double kr = 0.299, kb = 0.114;       // luma weights of R and B (BT.601 unless the caps say)
  double y_offset = 16, y_scale = 219;  // 8-bit code of black, and white minus black
  double c_offset = 128, c_scale = 224; // chroma code of grey, and its full swing
  bool isBt601Limited() const;
};
YuvCoding yuvCoding(const GstVideoInfo* info);

// Buffers kept between calls: they only grow, so conversion stops allocating once the largest
// region has been seen (cv::Mat::create would reallocate on every change of size, and regions
// change size from frame to frame).
struct ConvertScratch {
  KeptBuffer i420;       // the region gathered for cvtColor
  KeptBuffer converted;  // ... and converted, where the region ends on an odd edge
  KeptBuffer yuv;        // a 4:2:2 region unpacked to 4:4:4
  KeptBuffer bgr;        // ... and converted, before the part asked for is kept
  KeptBuffer levels;     // gray levels brought to full range
  KeptBuffer planes[3], packed;  // frameRegionToScaledBgr's samples
  BilinearSampler sampler;       // ... and what takes them
};

// Whether the packed 4:2:2 format puts luma first in each pair (YUY2) or second (UYVY), and
// where U and V sit in its 4-byte macropixel.
struct Yuv422Layout {
  int y0, u, y1, v;
};
Yuv422Layout yuv422Layout(GstVideoFormat format);

// The 4:2:2 macropixels covering columns [x0, x1) of `rows` (rows of the packed plane, x0
// even) unpacked to Y, U, V per pixel (chroma repeated over each pair) into `yuv`.
void unpackYuv422(const cv::Mat& rows, int x0, int x1, const Yuv422Layout& layout, cv::Mat& yuv);
// The reverse, into the same columns of `rows`: each pair's chroma from its first pixel, or
// from its second where only that one differs from `before` (what was unpacked: a line one
// pixel wide on an odd column keeps its colour).
void packYuv422(const cv::Mat& yuv, const cv::Mat& before, int x0, const Yuv422Layout& layout,
                cv::Mat rows);

// Converts `region` (clipped to the frame) of `frame` into the same region of `bgr`, which must
// have the frame's size and type CV_8UC3. Honours plane strides, odd sizes and the caps'
// colorimetry (BT.601 or BT.709 or BT.2020 matrix, limited or full range). Formats: packed RGB
// in any order, I420, NV12, YUY2, UYVY and GRAY8 (every channel the gray level).
void frameRegionToBgr(const GstVideoFrame* frame, const cv::Rect& region, cv::Mat& bgr,
                      ConvertScratch& scratch);

// `region` (in pixels of `scaled`, clipped to it) of the frame scaled by `scale` (< 1), into
// `scaled` (CV_8UC3, the frame's size times `scale`, rounded down): each pixel sampled
// bilinearly where it falls in the frame, reading only the frame under the region (its cost
// follows the region's area over `scale`, not the frame's); a region's pixels are exactly the
// whole picture's there. Same formats and colorimetry as frameRegionToBgr.
void frameRegionToScaledBgr(const GstVideoFrame* frame, const cv::Rect& region, double scale,
                            cv::Mat& scaled, ConvertScratch& scratch);

}  // namespace swarmtrack
