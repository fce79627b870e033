// The L1 colour distance of a row of pixels to one colour (rule 1's default scent, 4.10),
// 16 pixels at a time: the hunt reads it for every prey of every window.
#pragma once

#include <cstdint>
#include <cstdlib>

#include <opencv2/core/matx.hpp>

namespace swarmtrack {

// L1 distance of two colours in RGB units (4.10).
inline int colourDistance(const cv::Vec3b& a, const cv::Vec3b& b) {
  return std::abs(int(a[0]) - b[0]) + std::abs(int(a[1]) - b[1]) + std::abs(int(a[2]) - b[2]);
}

// out[k] = colourDistance(row[k], colour) for k < n.
void colourDistances(const cv::Vec3b* row, int n, const cv::Vec3b& colour, uint16_t* out);

}  // namespace swarmtrack
