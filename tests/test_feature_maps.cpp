#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "swarmtrack/feature_maps.h"

using namespace swarmtrack;

TEST(Lbp, HandComputedCode) {
  // Neighbours clockwise from top-left: 10 50 10 / 50 [30] 10 / 50 10 50
  cv::Mat g = (cv::Mat_<uint8_t>(3, 3) << 10, 50, 10, 10, 30, 50, 50, 10, 50);
  // order: TL(10) T(50) TR(10) R(50) BR(50) B(10) BL(50) L(10): bits 1,3,4,6 set.
  EXPECT_EQ(lbpCode(g, 1, 1), (1 << 1) | (1 << 3) | (1 << 4) | (1 << 6));
  cv::Mat flat(3, 3, CV_8U, cv::Scalar(7));
  EXPECT_EQ(lbpCode(flat, 1, 1), 255);
}

TEST(FeatureMaps, GradientOnAStepEdgeAndFlatArea) {
  cv::Mat img(20, 20, CV_8UC3, cv::Scalar(0, 0, 0));
  img.colRange(10, 20).setTo(cv::Scalar(255, 255, 255));
  FeatureMaps maps;
  FeatureSet set;
  set.gradient = true;
  maps.compute(img, cv::Rect(2, 2, 16, 16), set, Preprocess::None, 11, 3.0);
  EXPECT_FLOAT_EQ(maps.gradient(5, 10), 0.0f);   // flat
  EXPECT_FLOAT_EQ(maps.gradient(10, 10), 1.0f);  // on the edge (4 * 255, clipped)
  EXPECT_FLOAT_EQ(maps.gradient(15, 10), 0.0f);
  EXPECT_EQ(maps.region(), cv::Rect(2, 2, 16, 16));
}

TEST(FeatureMaps, ZeroCrossingsOnlyOnStrongEdges) {
  cv::Mat img(20, 40, CV_8UC3, cv::Scalar(100, 100, 100));
  img(cv::Rect(10, 0, 10, 20)).setTo(cv::Scalar(200, 200, 200));  // strong edge at x=10
  img(cv::Rect(30, 0, 10, 20)).setTo(cv::Scalar(102, 102, 102));  // faint edge at x=30
  FeatureMaps maps;
  FeatureSet set;
  set.laplacian = true;
  maps.compute(img, cv::Rect(0, 0, 40, 20), set, Preprocess::None, 11, 3.0);
  int strong = 0, faint = 0, flat = 0;
  for (int y = 2; y < 18; ++y) {
    strong += maps.zeroCrossing(9, y) + maps.zeroCrossing(10, y);
    faint += maps.zeroCrossing(29, y) + maps.zeroCrossing(30, y);
    flat += maps.zeroCrossing(4, y);
  }
  EXPECT_EQ(strong, 16);  // one crossing per row at the strong edge
  EXPECT_EQ(faint, 0);    // below the gradient threshold of 16
  EXPECT_EQ(flat, 0);
}

TEST(FeatureMaps, MotionIsFrameDifference) {
  cv::Mat a(10, 10, CV_8UC3, cv::Scalar(50, 50, 50)), b = a.clone();
  b.at<cv::Vec3b>(5, 5) = cv::Vec3b(101, 101, 101);
  FeatureMaps maps;
  FeatureSet set;
  set.motion = true;
  maps.compute(a, cv::Rect(0, 0, 10, 10), set, Preprocess::None, 11, 3.0);
  EXPECT_FLOAT_EQ(maps.motion(5, 5), 0.0f);  // no previous frame yet
  maps.compute(b, cv::Rect(0, 0, 10, 10), set, Preprocess::None, 11, 3.0);
  EXPECT_NEAR(maps.motion(5, 5), 51.0 / 255.0, 1e-6);
  EXPECT_FLOAT_EQ(maps.motion(2, 2), 0.0f);
}

TEST(FeatureMaps, SalientNeighbourhoodAroundCorners) {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(20, 20, 20, 20)).setTo(cv::Scalar(255, 255, 255));  // one corner at (20, 20)
  FeatureMaps maps;
  FeatureSet set;
  set.salient = true;
  maps.compute(img, cv::Rect(0, 0, 40, 40), set, Preprocess::None, 11, 3.0);
  EXPECT_EQ(maps.salient(20, 20), 1);
  EXPECT_EQ(maps.salient(5, 5), 0);
  EXPECT_EQ(maps.salient(30, 5), 0);
}

TEST(FeatureMaps, PreprocessingSmoothsNoise) {
  cv::Mat img(30, 30, CV_8UC3);
  cv::randu(img, 0, 255);
  FeatureMaps maps;
  auto spread = [&](Preprocess pre) {
    maps.compute(img, cv::Rect(5, 5, 20, 20), {}, pre, 11, 3.0);
    cv::Mat c(20, 20, CV_8UC3);
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x) c.at<cv::Vec3b>(y, x) = maps.colour(x + 5, y + 5);
    cv::Scalar mean, dev;
    cv::meanStdDev(c, mean, dev);
    return dev[0];
  };
  const double raw = spread(Preprocess::None);
  EXPECT_LT(spread(Preprocess::Gaussian), raw / 3);
  EXPECT_LT(spread(Preprocess::Median), raw / 1.5);
  EXPECT_LT(spread(Preprocess::Bilateral), raw);
}

// Memory follows the work (issue 20): maps the size of the region, only those asked for, and
// none at all for colour scents on unfiltered frames.
TEST(FeatureMaps, BuffersAreSizedToTheRegionAndTheFeatures) {
  cv::Mat frame(2160, 3840, CV_8UC3, cv::Scalar(40, 80, 120));
  const cv::Rect region(1000, 800, 100, 60);
  FeatureMaps maps;
  maps.compute(frame, region, {}, Preprocess::None, 11, 3.0);
  EXPECT_EQ(maps.bytes(), 0u);  // colours are read from the frame itself
  EXPECT_EQ(maps.colour(1050, 830), cv::Vec3b(40, 80, 120));

  FeatureSet all;
  all.gradient = all.laplacian = all.lbp = all.motion = all.salient = true;
  maps.compute(frame, region, all, Preprocess::Gaussian, 11, 3.0);
  maps.compute(frame, region, all, Preprocess::Gaussian, 11, 3.0);
  // Every map over the padded region, with room to double on each side: far below one
  // full-frame map (8.3 million floats).
  const size_t padded = size_t(100 + 12) * (60 + 12);
  EXPECT_GT(maps.bytes(), padded * 20);
  EXPECT_LT(maps.bytes(), padded * 40 * 4);
  FeatureSet gradient;
  gradient.gradient = true;
  FeatureMaps only_gradient;
  only_gradient.compute(frame, region, gradient, Preprocess::None, 11, 3.0);
  EXPECT_LT(only_gradient.bytes(), maps.bytes() * 3 / 5);  // grey and 4 float maps of 13
}

// The maps agree with whole-frame filtering inside the region, wherever the region lies
// (the accessors take frame coordinates), and a steady region reuses its buffers.
TEST(FeatureMaps, RegionMapsMatchWholeFrameFiltering) {
  cv::Mat frame(120, 160, CV_8UC3);
  cv::randu(frame, 0, 255);
  cv::GaussianBlur(frame, frame, {5, 5}, 0);
  cv::Mat grey, dx, dy, magnitude;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey, dx, CV_32F, 1, 0);
  cv::Sobel(grey, dy, CV_32F, 0, 1);
  cv::magnitude(dx, dy, magnitude);
  FeatureSet set;
  set.gradient = set.lbp = true;
  FeatureMaps maps;
  for (const cv::Rect region : {cv::Rect(50, 40, 30, 20), cv::Rect(0, 0, 20, 20),
                                cv::Rect(140, 100, 40, 40), cv::Rect(51, 41, 30, 20)}) {
    maps.compute(frame, region, set, Preprocess::None, 11, 3.0);
    const cv::Rect r = maps.region();
    EXPECT_EQ(r, region & cv::Rect(0, 0, 160, 120));
    for (int y = r.y; y < r.br().y; ++y)
      for (int x = r.x; x < r.br().x; ++x) {
        ASSERT_NEAR(maps.gradient(x, y), std::min(1.0f, magnitude.at<float>(y, x) / 255.f), 1e-5)
            << x << "," << y;
        ASSERT_EQ(maps.lbp(x, y), lbpCode(grey, x, y)) << x << "," << y;
        ASSERT_EQ(maps.colour(x, y), frame.at<cv::Vec3b>(y, x));
        ASSERT_EQ(maps.colourRow(y)[x - r.x], frame.at<cv::Vec3b>(y, x));
      }
  }
  const size_t held = maps.bytes();
  maps.compute(frame, cv::Rect(52, 42, 30, 20), set, Preprocess::None, 11, 3.0);
  EXPECT_EQ(maps.bytes(), held);
}

// Motion needs the previous frame under the pixel: where the region moved onto pixels not
// read last frame, there is no motion yet (not a difference with stale memory).
TEST(FeatureMaps, MotionOnlyWhereThePreviousFrameWasRead) {
  cv::Mat a(60, 80, CV_8UC3, cv::Scalar(50, 50, 50)), b(60, 80, CV_8UC3, cv::Scalar(90, 90, 90));
  FeatureSet set;
  set.motion = true;
  FeatureMaps maps;
  maps.compute(a, cv::Rect(10, 10, 20, 20), set, Preprocess::None, 3, 3.0);
  maps.compute(b, cv::Rect(20, 10, 30, 20), set, Preprocess::None, 3, 3.0);
  EXPECT_NEAR(maps.motion(25, 20), 40.0 / 255.0, 1e-6);  // read both times
  EXPECT_FLOAT_EQ(maps.motion(45, 20), 0.0f);            // new this frame
}
