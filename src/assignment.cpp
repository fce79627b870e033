#include "swarmtrack/assignment.h"

#include <algorithm>
#include <limits>

namespace swarmtrack {

// e-maxx's formulation, 1-based with a virtual row and column 0. p_[j]: the row holding
// column j; u_, v_: the potentials.
void MinCostAssignment::assignRows(const cv::Mat& c) {
  const int n = c.rows, m = c.cols;
  const double inf = std::numeric_limits<double>::infinity();
  u_.assign(size_t(n) + 1, 0.0);
  v_.assign(size_t(m) + 1, 0.0);
  least_.assign(size_t(m) + 1, inf);
  p_.assign(size_t(m) + 1, 0);
  way_.assign(size_t(m) + 1, 0);
  used_.assign(size_t(m) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    std::fill(least_.begin(), least_.end(), inf);
    std::fill(used_.begin(), used_.end(), 0);
    do {  // grow an alternating tree from row i until it reaches a free column
      used_[size_t(j0)] = 1;
      const int i0 = p_[size_t(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[size_t(j)]) continue;
        const double reduced = c.at<double>(i0 - 1, j - 1) - u_[size_t(i0)] - v_[size_t(j)];
        if (reduced < least_[size_t(j)]) {
          least_[size_t(j)] = reduced;
          way_[size_t(j)] = j0;
        }
        if (least_[size_t(j)] < delta) {
          delta = least_[size_t(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[size_t(j)]) {
          u_[size_t(p_[size_t(j)])] += delta;
          v_[size_t(j)] -= delta;
        } else {
          least_[size_t(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p_[size_t(j0)] != 0);
    do {  // flip the path
      const int j1 = way_[size_t(j0)];
      p_[size_t(j0)] = p_[size_t(j1)];
      j0 = j1;
    } while (j0);
  }
  row_to_col_.assign(size_t(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p_[size_t(j)]) row_to_col_[size_t(p_[size_t(j)] - 1)] = j - 1;
}

cv::Mat MinCostAssignment::view(cv::Mat& buffer, int rows, int cols) {
  if (buffer.rows < rows || buffer.cols < cols)
    buffer.create(std::max(rows, buffer.rows), std::max(cols, buffer.cols), CV_64F);
  return buffer(cv::Rect(0, 0, cols, rows));
}

const std::vector<int>& MinCostAssignment::solve(const cv::Mat& cost, double forbidden) {
  CV_Assert(cost.type() == CV_64F);
  out_.assign(size_t(cost.rows), -1);
  if (cost.empty()) return out_;
  // A forbidden pair costs more than any assignment of allowed ones, so the optimum uses it
  // only where nothing else is left; such pairs are then undone.
  double most = 0.0;
  for (int i = 0; i < cost.rows; ++i)
    for (int j = 0; j < cost.cols; ++j)
      if (cost.at<double>(i, j) < forbidden) most = std::max(most, std::abs(cost.at<double>(i, j)));
  const double big = (most + 1.0) * (std::min(cost.rows, cost.cols) + 1);
  // Rows <= columns, transposed if need be.
  const bool wide = cost.rows <= cost.cols;
  cv::Mat c = wide ? view(bounded_, cost.rows, cost.cols) : view(transposed_, cost.cols, cost.rows);
  for (int i = 0; i < cost.rows; ++i)
    for (int j = 0; j < cost.cols; ++j) {
      const double x = cost.at<double>(i, j);
      (wide ? c.at<double>(i, j) : c.at<double>(j, i)) = x >= forbidden ? big : x;
    }
  assignRows(c);
  if (wide) {
    out_ = row_to_col_;
  } else {
    for (size_t j = 0; j < row_to_col_.size(); ++j)
      if (row_to_col_[j] >= 0) out_[size_t(row_to_col_[j])] = int(j);
  }
  for (size_t i = 0; i < out_.size(); ++i)
    if (out_[i] >= 0 && cost.at<double>(int(i), out_[i]) >= forbidden) out_[i] = -1;
  return out_;
}

std::vector<int> assignMinCost(const cv::Mat& cost, double forbidden) {
  MinCostAssignment assignment;
  return assignment.solve(cost, forbidden);
}

}  // namespace swarmtrack
