#include "swarmtrack/assignment.h"

#include <algorithm>
#include <limits>

namespace swarmtrack {

namespace {

// Rows <= columns: every row is assigned (e-maxx's formulation, 1-based with a virtual row
// and column 0). p[j]: the row holding column j; u, v: the potentials.
std::vector<int> assignRows(const cv::Mat& c) {
  const int n = c.rows, m = c.cols;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(size_t(n) + 1, 0.0), v(size_t(m) + 1, 0.0), least(size_t(m) + 1);
  std::vector<int> p(size_t(m) + 1, 0), way(size_t(m) + 1, 0);
  std::vector<char> used(size_t(m) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(least.begin(), least.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {  // grow an alternating tree from row i until it reaches a free column
      used[size_t(j0)] = 1;
      const int i0 = p[size_t(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[size_t(j)]) continue;
        const double reduced = c.at<double>(i0 - 1, j - 1) - u[size_t(i0)] - v[size_t(j)];
        if (reduced < least[size_t(j)]) {
          least[size_t(j)] = reduced;
          way[size_t(j)] = j0;
        }
        if (least[size_t(j)] < delta) {
          delta = least[size_t(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[size_t(j)]) {
          u[size_t(p[size_t(j)])] += delta;
          v[size_t(j)] -= delta;
        } else {
          least[size_t(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[size_t(j0)] != 0);
    do {  // flip the path
      const int j1 = way[size_t(j0)];
      p[size_t(j0)] = p[size_t(j1)];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> row_to_col(size_t(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p[size_t(j)]) row_to_col[size_t(p[size_t(j)] - 1)] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> assignMinCost(const cv::Mat& cost, double forbidden) {
  CV_Assert(cost.type() == CV_64F);
  std::vector<int> out(size_t(cost.rows), -1);
  if (cost.empty()) return out;
  // A forbidden pair costs more than any assignment of allowed ones, so the optimum uses it
  // only where nothing else is left; such pairs are then undone.
  cv::Mat c = cost.clone();
  double most = 0.0;
  for (int i = 0; i < c.rows; ++i)
    for (int j = 0; j < c.cols; ++j)
      if (c.at<double>(i, j) < forbidden) most = std::max(most, std::abs(c.at<double>(i, j)));
  const double big = (most + 1.0) * (std::min(c.rows, c.cols) + 1);
  for (int i = 0; i < c.rows; ++i)
    for (int j = 0; j < c.cols; ++j)
      if (c.at<double>(i, j) >= forbidden) c.at<double>(i, j) = big;
  if (c.rows <= c.cols) {
    out = assignRows(c);
  } else {
    const std::vector<int> col_to_row = assignRows(c.t());
    for (size_t j = 0; j < col_to_row.size(); ++j)
      if (col_to_row[j] >= 0) out[size_t(col_to_row[j])] = int(j);
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (out[i] >= 0 && cost.at<double>(int(i), out[i]) >= forbidden) out[i] = -1;
  return out;
}

}  // namespace swarmtrack
