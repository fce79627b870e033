// The optimal one-to-one assignment of rows to columns of a cost matrix (the Hungarian method
// with potentials, O(n^2 m)): which detection goes with which track, which ground-truth
// identity with which track identity. OpenCV has none.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace swarmtrack {

// Rows and columns paired so that the sum of their costs (CV_64F, any shape) is least, every
// row paired if there are no more rows than columns, every column otherwise. Entry i of the
// result is row i's column, or -1. Pairs whose cost is `forbidden` or more are never made
// (their rows and columns stay free), as gates require.
std::vector<int> assignMinCost(const cv::Mat& cost, double forbidden = 1e18);

}  // namespace swarmtrack
