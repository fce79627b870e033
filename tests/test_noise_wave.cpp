#include <gtest/gtest.h>

#include <cmath>

#include "swarmtrack/noise_wave.h"

using namespace swarmtrack;

TEST(CosineInterpolate, EndsMidpointAndMonotone) {
  EXPECT_DOUBLE_EQ(cosineInterpolate(0.2, 0.8, 0.0), 0.2);
  EXPECT_NEAR(cosineInterpolate(0.2, 0.8, 1.0), 0.8, 1e-12);
  EXPECT_NEAR(cosineInterpolate(0.2, 0.8, 0.5), 0.5, 1e-12);
  double prev = 0.2;
  for (double p = 0.05; p <= 1.0; p += 0.05) {
    const double v = cosineInterpolate(0.2, 0.8, p);
    EXPECT_GE(v, prev);
    prev = v;
  }
}

TEST(NoiseWave, StaysInUnitRangeAndIsContinuous) {
  std::mt19937 rng(42);
  NoiseWave wave(rng, 0.02, 0.2);
  double prev = wave.value();
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double v = wave.next(rng);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
    // One step moves at most |b - a| * max slope of the cosine ramp: (pi / 2) * max_step.
    ASSERT_LE(std::fabs(v - prev), M_PI / 2 * 0.2 + 1e-9) << "at call " << i;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    prev = v;
  }
  EXPECT_LT(lo, 0.1);  // it really wanders over the range
  EXPECT_GT(hi, 0.9);
}

TEST(NoiseWave, SameSeedSameSignal) {
  std::mt19937 a(7), b(7);
  NoiseWave wa(a), wb(b);
  for (int i = 0; i < 500; ++i) ASSERT_DOUBLE_EQ(wa.next(a), wb.next(b));
}
