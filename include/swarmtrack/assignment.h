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

// The same, with its working memory kept from call to call: once it has seen the largest
// matrix, a call allocates nothing (a tracker's association, every detection round).
class MinCostAssignment {
 public:
  const std::vector<int>& solve(const cv::Mat& cost, double forbidden = 1e18);

 private:
  // Rows <= columns of `c`: every row assigned, into row_to_col_.
  void assignRows(const cv::Mat& c);
  // A rows x cols view of `buffer`, which grows only.
  static cv::Mat view(cv::Mat& buffer, int rows, int cols);

  cv::Mat bounded_, transposed_;
  std::vector<double> u_, v_, least_;
  std::vector<int> p_, way_, row_to_col_, out_;
  std::vector<char> used_;
};

}  // namespace swarmtrack
