// The optimal assignment against a brute-force oracle on random matrices of every small shape,
// with gated (forbidden) pairs: as many allowed pairs as can be made, at the least cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "swarmtrack/assignment.h"

using namespace swarmtrack;

namespace {

constexpr double kForbidden = 1e9;

struct Best {
  int pairs = -1;
  double cost = 0.0;
};

// Every injective map of the smaller side into the larger, each pair kept or dropped where
// forbidden: the most allowed pairs, then the least cost.
Best bruteForce(const cv::Mat& c) {
  const bool wide = c.rows <= c.cols;
  const int small = wide ? c.rows : c.cols, large = wide ? c.cols : c.rows;
  std::vector<int> cols(static_cast<size_t>(large));
  std::iota(cols.begin(), cols.end(), 0);
  Best best;
  do {
    Best b{0, 0.0};
    for (int i = 0; i < small; ++i) {
      const double v = wide ? c.at<double>(i, cols[size_t(i)]) : c.at<double>(cols[size_t(i)], i);
      if (v >= kForbidden) continue;
      ++b.pairs;
      b.cost += v;
    }
    if (b.pairs > best.pairs || (b.pairs == best.pairs && b.cost < best.cost - 1e-9)) best = b;
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

}  // namespace

TEST(Assignment, MatchesBruteForceOnEverySmallShape) {
  cv::RNG rng(12345);
  for (int rows = 0; rows <= 5; ++rows)
    for (int cols = 0; cols <= 5; ++cols)
      for (int trial = 0; trial < 40; ++trial) {
        cv::Mat c(rows, cols, CV_64F);
        for (int i = 0; i < rows; ++i)
          for (int j = 0; j < cols; ++j)
            c.at<double>(i, j) = rng.uniform(0.0, 1.0) < 0.3 ? kForbidden : rng.uniform(-2.0, 5.0);
        const std::vector<int> a = assignMinCost(c, kForbidden);
        ASSERT_EQ(a.size(), size_t(rows));
        Best got{0, 0.0};
        std::vector<int> seen;
        for (int i = 0; i < rows; ++i) {
          if (a[size_t(i)] < 0) continue;
          ASSERT_LT(a[size_t(i)], cols);
          ASSERT_LT(c.at<double>(i, a[size_t(i)]), kForbidden) << "a forbidden pair was made";
          seen.push_back(a[size_t(i)]);
          ++got.pairs;
          got.cost += c.at<double>(i, a[size_t(i)]);
        }
        std::sort(seen.begin(), seen.end());
        ASSERT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end()) << "a column twice";
        if (rows == 0 || cols == 0) continue;
        const Best want = bruteForce(c);
        ASSERT_EQ(got.pairs, want.pairs) << rows << "x" << cols << " trial " << trial;
        ASSERT_NEAR(got.cost, want.cost, 1e-9) << rows << "x" << cols << " trial " << trial;
      }
}

TEST(Assignment, TheObviousCase) {
  const cv::Mat c = (cv::Mat_<double>(3, 3) << 9, 1, 9, 1, 9, 9, 9, 9, 1);
  EXPECT_EQ(assignMinCost(c), (std::vector<int>{1, 0, 2}));
}
