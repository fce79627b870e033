// Aperture: which boxes have a texture of one direction, and what moves are left to them.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "swarmtrack/aperture.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

namespace {

// Stripes `width` pixels wide, of colours drawn from `seed`, across `direction` (a unit
// vector), with a camera's noise of `noise` levels.
cv::Mat stripes(cv::Point2d direction, unsigned seed, double noise = 0.0, int width = 12) {
  cv::RNG rng(seed);
  std::vector<cv::Vec3b> colours(64);
  for (auto& c : colours)
    c = cv::Vec3b(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
  cv::Mat f(240, 320, CV_8UC3);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const int stripe = int(x * direction.x + y * direction.y + 400) / width;
      f.at<cv::Vec3b>(y, x) = colours[size_t(stripe) % colours.size()];
    }
  addSensorNoise(f, noise, seed);
  return f;
}

const cv::Rect2d kBox(100, 80, 60, 60);

}  // namespace

TEST(Aperture, StripesRunInOneDirection) {
  const double r = std::sqrt(0.5);
  for (const cv::Point2d across : {cv::Point2d(1, 0), cv::Point2d(0, 1), cv::Point2d(r, r)})
    for (const double noise : {0.0, 3.0, 8.0}) {
      Aperture a;
      a.learn(stripes(across, 1, noise), kBox);
      EXPECT_TRUE(a.oneDirection()) << across << " noise " << noise << " ratio " << a.ratio();
      // Only the part of a step across the stripes is left.
      const Vec2 step = a.constrain(Vec2(3, 4)), expected = Vec2(across.x, across.y) *
                                                            (3 * across.x + 4 * across.y);
      EXPECT_NEAR((step - expected).norm(), 0.0, 0.05 * expected.norm()) << across;
    }
}

TEST(Aperture, ObjectsAndFlatBoxesMoveFreely) {
  // A texture of blobs (what objects have), and one flat box: no direction to keep to.
  cv::Mat small(24, 32, CV_8UC3), blobs;
  cv::RNG(2).fill(small, cv::RNG::UNIFORM, 0, 256);
  cv::resize(small, blobs, {320, 240}, 0, 0, cv::INTER_CUBIC);
  const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar(90, 120, 150));
  // A single edge through the box is one direction too; a corner, two.
  cv::Mat corner = flat.clone();
  corner(cv::Rect(130, 110, 190, 130)).setTo(cv::Scalar(10, 200, 40));
  for (const cv::Mat& f : {blobs, flat, corner}) {
    Aperture a;
    a.learn(f, kBox);
    EXPECT_FALSE(a.oneDirection()) << "ratio " << a.ratio();
    const Vec2 from(1.25, 2.5), to(7.125, -3.75);
    EXPECT_EQ(a.constrain(from, to, f.size()), to) << "exactly: tracks elsewhere do not change";
  }
}

TEST(Aperture, BoxesNarrowerThanTheLeastSideAreNeverStripes) {
  // A sliver or a small target is mostly outline: held to one direction wrongly, it could not
  // follow the other.
  const cv::Mat bars = stripes({1, 0}, 3);
  for (const cv::Rect2d box : {cv::Rect2d(100, 80, Aperture::kLeastSide - 1, 60),
                               cv::Rect2d(100, 80, 60, Aperture::kLeastSide - 1)}) {
    Aperture a;
    a.learn(bars, box);
    EXPECT_FALSE(a.oneDirection()) << box;
  }
  Aperture a;
  a.learn(bars, cv::Rect2d(100, 80, Aperture::kLeastSide, Aperture::kLeastSide));
  EXPECT_TRUE(a.oneDirection());
}

TEST(Aperture, AStripedObjectWhoseEndsShowMovesFreely) {
  // Stripes 3 px wide (a period of 6, as the trial's) on a 36 x 120 object over blocks of
  // colour: its ends tell where it is along its stripes (moved down 1.5 px a frame, a box held
  // to one direction fell 88 px behind). The same stripes over the whole frame are held.
  cv::Mat small(12, 16, CV_8UC3), f;
  cv::RNG(5).fill(small, cv::RNG::UNIFORM, 0, 256);
  cv::resize(small, f, {320, 240}, 0, 0, cv::INTER_NEAREST);
  const cv::Mat bars = stripes({1, 0}, 6, 0.0, 3);
  const cv::Rect object(130, 60, 36, 120);
  bars(object).copyTo(f(object));
  Aperture a;
  a.learn(f, object);
  EXPECT_LT(a.ratio(), Aperture::kOneDirection) << "its tensor alone says stripes";
  EXPECT_FALSE(a.oneDirection());
  a.learn(bars, object);
  EXPECT_TRUE(a.oneDirection());
}

TEST(Aperture, ABoxLongerThanHalfTheFrameOnBarsIsHeld) {
  // Half its length does not fit either way: it is compared as far as the frame allows.
  const cv::Mat bars = stripes({1, 0}, 7);
  Aperture a;
  a.learn(bars, cv::Rect2d(100, 45, 60, 150));
  EXPECT_TRUE(a.oneDirection());
}
