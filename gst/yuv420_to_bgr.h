// YUV 4:2:0 to 8-bit BGR in one pass over the region, for any matrix and range: each pixel's
// Y with its 2 x 2 block's U and V (nearest, as cvtColor upsamples) through an affine map.
// cvtColor covers only BT.601 limited range; OpenCV's generic route (merge, resize,
// mixChannels, transform) makes five passes over the region (docs/design/conversion.md#one-pass).
#pragma once

#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

namespace swarmtrack {

struct Yuv420Planes {
  const uint8_t* y;
  const uint8_t* u;      // I420: the U plane; NV12: the interleaved UV plane
  const uint8_t* v;      // I420: the V plane; NV12: u + 1
  size_t y_stride, c_stride;
  int c_step;            // bytes from one chroma sample to the next: 1 (I420) or 2 (NV12)
};

// `map` takes (Y, U, V, 1) to (B, G, R); results are rounded and saturated to 0..255.
// Writes `region` of `bgr` (CV_8UC3, the frame's size) and nothing else.
void yuv420ToBgr(const Yuv420Planes& planes, const cv::Rect& region, const cv::Matx34f& map,
                 cv::Mat& bgr);

// Asks for every row of `region` in the planes (to read) and in `bgr` (to write) before a
// conversion uses them. Otherwise the rows arrive one after another: at 4K each lies on pages
// of its own and comes from memory, the frame having just been written by its producer.
// Asked for at once, their misses overlap (docs/design/conversion.md#prefetch: 57 -> 37 us a
// frame for the swarm's region of a 3840x2160 frame).
void prefetchRegion(const Yuv420Planes& planes, const cv::Rect& region, const cv::Mat& bgr);

}  // namespace swarmtrack
