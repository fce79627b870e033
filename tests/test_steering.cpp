#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "swarmtrack/steering.h"

using namespace swarmtrack;

static const cv::Rect kAll(-1000, -1000, 2000, 2000);  // every pixel readable

TEST(Hunt, PointsToTheSingleInterestingPrey) {
  // One prey 3 pixels right and 2 down: V1 is exactly that offset, comfort its interest.
  const HuntResult r = hunt(Vec2(10, 10), 11, 1, kAll, perPixel([](int x, int y) {
    return (x == 13 && y == 12) ? 0.8 : 0.0;
  }));
  EXPECT_NEAR(r.vector.x(), 3.0, 1e-12);
  EXPECT_NEAR(r.vector.y(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.comfort, 0.8);
}

TEST(Hunt, WeightedMeanOfTwoPreys) {
  // beta 1 at +4 and beta 3 at -4 (x): mean offset (4 - 12) / 4 = -2. Sub-pixel position.
  const HuntResult r = hunt(Vec2(10.25, 10), 11, 1, kAll, perPixel([](int x, int y) {
    if (y != 10) return 0.0;
    return x == 14 ? 1.0 : x == 6 ? 3.0 : 0.0;
  }));
  EXPECT_NEAR(r.vector.x(), (1.0 * (14 - 10.25) + 3.0 * (6 - 10.25)) / 4.0, 1e-12);
  EXPECT_NEAR(r.vector.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.comfort, 3.0);
}

TEST(Hunt, WindowBoundsAndStride) {
  // A prey at +6 lies outside an 11-window (half 5) but inside it at stride 2.
  auto at6 = [](int x, int y) { return (x == 16 && y == 10) ? 1.0 : 0.0; };
  EXPECT_DOUBLE_EQ(hunt(Vec2(10, 10), 11, 1, kAll, perPixel(at6)).comfort, 0.0);
  EXPECT_TRUE(hunt(Vec2(10, 10), 11, 1, kAll, perPixel(at6)).vector.isZero());
  const HuntResult wide = hunt(Vec2(10, 10), 11, 2, kAll, perPixel(at6));
  EXPECT_DOUBLE_EQ(wide.comfort, 1.0);
  EXPECT_NEAR(wide.vector.x(), 6.0, 1e-12);
}

TEST(Hunt, ReadsOnlyThePixelsInsideTheReadableRegion) {
  // Every window position and stride against a brute-force sum over the readable pixels:
  // windows across each edge, entirely outside it, and at the region's corners.
  const cv::Rect readable(3, 4, 9, 7);
  auto beta = [](int x, int y) { return 1.0 + 0.1 * x + 0.01 * y; };
  for (int stride : {1, 2, 3})
    for (int cy = -12; cy <= 24; ++cy)
      for (int cx = -12; cx <= 24; ++cx) {
        int reads_outside = 0;
        const auto read = [&](int x, int y) {
          if (!readable.contains(cv::Point(x, y))) ++reads_outside;
          return beta(x, y);
        };
        const HuntResult r = hunt(Vec2(cx, cy), 5, stride, readable, perPixel(read));
        double sum = 0, sx = 0, sy = 0;
        for (int j = -2; j <= 2; ++j)
          for (int i = -2; i <= 2; ++i) {
            const int x = cx + i * stride, y = cy + j * stride;
            if (!readable.contains(cv::Point(x, y))) continue;
            sum += beta(x, y), sx += i * stride * beta(x, y), sy += j * stride * beta(x, y);
          }
        ASSERT_EQ(reads_outside, 0) << cx << "," << cy << " stride " << stride;
        if (sum == 0) {
          ASSERT_EQ(r.comfort, 0.0);
          ASSERT_TRUE(r.vector.isZero());
        } else {
          ASSERT_GT(r.comfort, 0.0);
          ASSERT_NEAR(r.vector.x(), sx / sum, 1e-12) << cx << "," << cy << " stride " << stride;
          ASSERT_NEAR(r.vector.y(), sy / sum, 1e-12) << cx << "," << cy << " stride " << stride;
        }
      }
}

static SwarmSums sumsOf(const std::vector<Vec2>& x, const std::vector<Vec2>& v,
                        const std::vector<double>& c) {
  SwarmSums s;
  for (size_t i = 0; i < x.size(); ++i) {
    s.weighted_position += c[i] * x[i];
    s.weighted_velocity += c[i] * v[i];
    s.weight += c[i];
  }
  return s;
}

TEST(Cohesion, TowardsWeightedCentreOfOthers) {
  const std::vector<Vec2> x = {{0, 0}, {10, 0}, {0, 10}};
  const std::vector<Vec2> v = {{0, 0}, {0, 0}, {0, 0}};
  const std::vector<double> c = {0.5, 1.0, 3.0};
  const SwarmSums s = sumsOf(x, v, c);
  // For particle 0 the others' centre is (10*1 + 0*3, 0*1 + 10*3) / 4 = (2.5, 7.5).
  const Vec2 v2 = cohesion(x[0], v[0], c[0], s);
  EXPECT_NEAR(v2.x(), 2.5, 1e-12);
  EXPECT_NEAR(v2.y(), 7.5, 1e-12);
}

TEST(Alignment, WeightedMeanVelocityOfOthers) {
  const std::vector<Vec2> x = {{0, 0}, {1, 0}, {2, 0}};
  const std::vector<Vec2> v = {{100, 100}, {2, 0}, {0, 4}};
  const std::vector<double> c = {1.0, 1.0, 3.0};
  const Vec2 v3 = alignment(x[0], v[0], c[0], sumsOf(x, v, c));
  EXPECT_NEAR(v3.x(), 0.5, 1e-12);  // (2*1 + 0*3) / 4, its own velocity excluded
  EXPECT_NEAR(v3.y(), 3.0, 1e-12);  // (0*1 + 4*3) / 4
}

TEST(Flocking, AloneOrWithoutComfortIsZero) {
  const std::vector<Vec2> x = {{3, 4}}, v = {{1, 1}};
  const SwarmSums s = sumsOf(x, v, {1.0});
  EXPECT_TRUE(cohesion(x[0], v[0], 1.0, s).isZero());
  EXPECT_TRUE(alignment(x[0], v[0], 1.0, s).isZero());
}

TEST(Separation, OnlyManhattanNeighboursCloserThanHalfWindow) {
  // n = 11: limit 5.5 in Manhattan distance.
  const Vec2 p(0, 0);
  const std::vector<Vec2> others = {{2, 3}, {3, 3}, {-1, 0}};  // 5 (in), 6 (out), 1 (in)
  const Vec2 v4 = separation(p, others, 11);
  EXPECT_NEAR(v4.x(), -2.0 + 1.0, 1e-12);
  EXPECT_NEAR(v4.y(), -3.0, 1e-12);
}

// The sweep gives rule 4 of the brute force for every particle, also on ties (integer
// positions exactly n/2 apart) and in a dense clump.
TEST(SeparationSweep, EqualsBruteForce) {
  SeparationSweep sweep;
  std::vector<Vec2> away;
  cv::RNG rng(4);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<Vec2> pts;
    for (int i = 0; i < 300; ++i) {
      if (trial == 0) pts.emplace_back((i * 37) % 61 + 0.3 * i / 7.0, (i * 17) % 43);
      if (trial == 1) pts.emplace_back(rng.uniform(0, 20), rng.uniform(0, 20));  // integers
      if (trial == 2) pts.emplace_back(300 + rng.gaussian(3), 200 + rng.gaussian(3));
    }
    const int n = trial == 1 ? 10 : 11;  // integer positions: many exactly n/2 apart
    sweep.compute(pts, n, away);
    ASSERT_EQ(away.size(), pts.size());
    int pushed = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      std::vector<Vec2> all = pts;
      all.erase(all.begin() + i);
      const Vec2 b = separation(pts[i], all, n);
      pushed += b.norm() > 0.0;
      ASSERT_NEAR((away[i] - b).norm(), 0.0, 1e-7) << trial << " " << i;
    }
    EXPECT_GT(pushed, 50) << trial;
  }
  sweep.compute({{1, 1}}, 11, away);
  EXPECT_EQ(away[0], Vec2::Zero());
}

TEST(WeightedCentre, Equations41And42) {
  const std::vector<Vec2> x = {{0, 0}, {10, 0}}, v = {{1, 0}, {0, 1}};
  const SwarmCentre c = weightedCentre(x, v, {1.0, 3.0});
  EXPECT_NEAR(c.position.x(), 7.5, 1e-12);
  EXPECT_NEAR(c.velocity.x(), 0.25, 1e-12);
  EXPECT_NEAR(c.velocity.y(), 0.75, 1e-12);
  // sqrt((1 * 7.5^2 + 3 * 2.5^2) / 4)
  EXPECT_NEAR(c.dispersion, std::sqrt((56.25 + 18.75) / 4.0), 1e-12);
  const SwarmCentre plain = weightedCentre(x, v, {0.0, 0.0});
  EXPECT_NEAR(plain.position.x(), 5.0, 1e-12);
}
