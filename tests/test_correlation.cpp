// The discriminative visual process: a correlation filter on gradient cells that finds a
// shifted patch to sub-pixel accuracy, a scale filter that recovers a zoom, on colour and
// gray frames alike.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "swarmtrack/cell_features.h"
#include "swarmtrack/correlation_filter.h"
#include "swarmtrack/correlation_visual.h"
#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/scale_filter.h"

using namespace swarmtrack;

namespace {

// A textured scene, shifted by (dx, dy) and zoomed by `zoom` about (cx, cy); smooth enough
// that a sub-pixel shift is a real sub-pixel shift.
cv::Mat scene(double dx, double dy, double zoom = 1.0, bool gray = false, unsigned seed = 3) {
  cv::Mat base(240, 320, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(base, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(base, base, cv::Size(0, 0), 2.0);
  cv::rectangle(base, cv::Rect(140, 100, 40, 40), cv::Scalar(30, 200, 240), -1);
  cv::circle(base, cv::Point(160, 120), 9, cv::Scalar(200, 40, 60), -1);
  cv::line(base, cv::Point(140, 100), cv::Point(180, 140), cv::Scalar(10, 10, 10), 3);
  cv::GaussianBlur(base, base, cv::Size(0, 0), 1.0);
  const double cx = 160, cy = 120;
  cv::Mat m = (cv::Mat_<double>(2, 3) << zoom, 0, cx + dx - zoom * cx, 0, zoom, cy + dy - zoom * cy);
  cv::Mat out;
  cv::warpAffine(base, out, m, base.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  if (gray) {
    cv::cvtColor(out, out, cv::COLOR_BGR2GRAY);
    cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  }
  return out;
}

const cv::Rect2d kBox(140, 100, 40, 40);

}  // namespace

// A window one row high transforms all its channels in one call (the scale filter's
// hundreds): each channel's spectrum is still the DFT of that channel times the Hann window.
TEST(SpectralWindow, OneRowGridsTransformEveryChannel) {
  for (const cv::Size grid : {cv::Size(17, 1), cv::Size(8, 6)}) {
    const int channels = 40;
    SpectralWindow window;
    window.init(grid, channels);
    std::vector<cv::Mat> maps(channels);
    cv::RNG rng(5);
    for (auto& m : maps) {
      m.create(grid, CV_32F);
      rng.fill(m, cv::RNG::UNIFORM, -1.0, 1.0);
    }
    window.transform(maps);
    cv::Mat hann(grid, CV_32F), expected;
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < grid.width; ++x) {
        auto h = [](int i, int n) { return n > 1 ? 0.5 - 0.5 * std::cos(2 * CV_PI * i / (n - 1)) : 1.0; };
        hann.at<float>(y, x) = float(h(y, grid.height) * h(x, grid.width));
      }
    for (int l = 0; l < channels; ++l) {
      cv::dft(maps[size_t(l)].mul(hann), expected, cv::DFT_COMPLEX_OUTPUT);
      ASSERT_EQ(window.spectra()[size_t(l)].size(), grid);
      EXPECT_LT(cv::norm(window.spectra()[size_t(l)], expected, cv::NORM_INF), 1e-4)
          << grid << " channel " << l;
    }
  }
}

TEST(CellFeatures, OrientationsFollowTheEdge) {
  cv::Mat patch(32, 32, CV_8UC3, cv::Scalar::all(0));
  patch(cv::Rect(16, 0, 16, 32)).setTo(cv::Scalar::all(255));  // a vertical edge
  CellFeatures f;
  std::vector<cv::Mat> maps;
  f.compute(patch, 4, true, maps);
  ASSERT_EQ(int(maps.size()), CellFeatures::channels(true));
  // A vertical edge has a horizontal gradient: orientation 0, bin 0 (and its neighbour 8).
  const cv::Point at(3, 4);  // the cell left of the edge
  EXPECT_GT(maps[0].at<float>(at), 0.1f);
  for (int b = 2; b < 7; ++b) EXPECT_LT(maps[size_t(b)].at<float>(at), 1e-3f) << b;
  // Far from the edge, no gradient at all.
  EXPECT_LT(maps[0].at<float>(4, 0), 1e-3f);
  // Intensity: dark left, bright right.
  EXPECT_LT(maps[9].at<float>(4, 0), -0.4f);
  EXPECT_GT(maps[9].at<float>(4, 7), 0.4f);
}

TEST(CellFeatures, GrayHasNoColour) {
  EXPECT_TRUE(hasColour(scene(0, 0), cv::Rect(kBox)));
  EXPECT_FALSE(hasColour(scene(0, 0, 1.0, true), cv::Rect(kBox)));
}

TEST(CorrelationVisual, FindsAShiftedPatchToSubPixelAccuracy) {
  for (bool gray : {false, true}) {
    CorrelationVisual v;
    v.init(scene(0, 0, 1.0, gray), kBox);
    EXPECT_EQ(v.colour(), !gray);
    const cv::Point2d centre(160, 120);
    for (cv::Point2d shift : {cv::Point2d(3.4, -2.7), cv::Point2d(-6.25, 4.5),
                              cv::Point2d(0.5, 0.5), cv::Point2d(11.0, 7.3)}) {
      const CorrelationMatch m = v.locate(scene(shift.x, shift.y, 1.0, gray), centre, 1.0);
      EXPECT_NEAR(m.at.x, centre.x + shift.x, 0.5) << shift << " gray " << gray;
      EXPECT_NEAR(m.at.y, centre.y + shift.y, 0.5) << shift << " gray " << gray;
      EXPECT_NEAR(m.scale, 1.0, 0.02);
      EXPECT_GT(m.peak, m.second);
      EXPECT_GT(m.sharpness, 8.0);
    }
  }
}

// A small target is resampled to the working size, as CSRT and ECO resample theirs: a 10-pixel
// box gets as many cells as a 40- or 160-pixel one, and is found to a fraction of its pixels,
// shifted by most of its side.
TEST(CorrelationVisual, ASmallTargetIsSearchedAtTheWorkingSize) {
  auto small = [](double dx, double dy) {
    cv::Mat base(120, 160, CV_8UC3);
    cv::RNG rng(5);
    rng.fill(base, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(base, base, cv::Size(0, 0), 1.5);
    cv::rectangle(base, cv::Rect(75, 55, 10, 10), cv::Scalar(30, 200, 240), -1);
    cv::circle(base, cv::Point(80, 60), 2, cv::Scalar(200, 40, 60), -1);
    cv::GaussianBlur(base, base, cv::Size(0, 0), 0.7);
    cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy), out;
    cv::warpAffine(base, out, m, base.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    return out;
  };
  CorrelationVisual large, tiny;
  large.init(scene(0, 0), kBox);
  tiny.init(small(0, 0), cv::Rect2d(75, 55, 10, 10));
  EXPECT_EQ(tiny.grid(), large.grid()) << "the same cells for a 10- and a 40-pixel box";
  CorrelationVisual huge;
  cv::Mat big;
  cv::resize(scene(0, 0), big, cv::Size(), 4.0, 4.0, cv::INTER_LINEAR);
  huge.init(big, cv::Rect2d(kBox.x * 4, kBox.y * 4, kBox.width * 4, kBox.height * 4));
  EXPECT_EQ(huge.grid(), large.grid()) << "and for a 160-pixel one";
  const cv::Point2d centre(80, 60);
  for (cv::Point2d shift : {cv::Point2d(1.3, -0.8), cv::Point2d(-4.5, 3.25), cv::Point2d(6.0, 5.5)}) {
    const CorrelationMatch m = tiny.locate(small(shift.x, shift.y), centre, 1.0);
    EXPECT_NEAR(m.at.x, centre.x + shift.x, 0.3) << shift;
    EXPECT_NEAR(m.at.y, centre.y + shift.y, 0.3) << shift;
    EXPECT_GT(m.sharpness, 8.0) << shift;
  }
}

TEST(CorrelationVisual, RecoversAZoom) {
  for (double zoom : {0.85, 0.92, 1.1, 1.2}) {
    CorrelationVisual v;
    v.init(scene(0, 0), kBox);
    // Followed a few frames at a time, as the ragdoll does: each search within the filter's
    // range of scales, the size carried on.
    double scale = 1.0;
    cv::Point2d at(160, 120);
    for (int step = 1; step <= 12; ++step) {  // six frames of zoom, six to settle
      const double z = std::pow(zoom, std::min(step, 6) / 6.0);
      const cv::Mat frame = scene(0, 0, z);
      const CorrelationMatch m = v.locate(frame, at, scale);
      at = m.at;
      scale *= m.scale;
      v.learn(frame, at, scale);
    }
    EXPECT_NEAR(scale, zoom, 0.03 * zoom) << zoom;
    EXPECT_NEAR(at.x, 160, 1.0);
    EXPECT_NEAR(at.y, 120, 1.0);
  }
}

// The scale samples are taken in parallel: the answer must not depend on the threads.
TEST(ScaleFilter, TheSameEstimateWhateverTheThreads) {
  const int threads = cv::getNumThreads();
  double grew[2][2];  // [threads one or many][first, second frame]
  for (int k = 0; k < 2; ++k) {
    cv::setNumThreads(k ? std::max(2, threads) : 1);
    ScaleFilter f;
    f.init(scene(0, 0), kBox, true, ScaleFilterParams{});
    grew[k][0] = f.estimate(scene(1.5, -0.5, 1.06), cv::Point2d(161.5, 119.5), 1.0);
    f.learn();
    grew[k][1] = f.estimate(scene(2, -1, 1.12), cv::Point2d(162, 119), grew[k][0]);
  }
  cv::setNumThreads(threads);
  EXPECT_EQ(grew[0][0], grew[1][0]);
  EXPECT_EQ(grew[0][1], grew[1][1]);
  EXPECT_NEAR(grew[0][0], 1.06, 0.03);  // and it saw the object grow
}

// The element converts only the region trackers declare: what lies outside must not matter,
// even when the object is far off the predicted place (a second look, and learning, there).
TEST(CorrelationVisual, ReadsNothingOutsideItsRegion) {
  for (cv::Point2d shift : {cv::Point2d(2, 1), cv::Point2d(14, -10), cv::Point2d(-18, 16)}) {
    CorrelationVisual clean, masked;
    clean.init(scene(0, 0), kBox);
    masked.init(scene(0, 0), kBox);
    const cv::Point2d predicted(160, 120);
    const cv::Mat frame = scene(shift.x, shift.y, 1.1);
    cv::Mat noisy(frame.size(), frame.type());
    cv::RNG(5).fill(noisy, cv::RNG::UNIFORM, 0, 255);
    const cv::Rect region = masked.readRegion(predicted, 1.0) & cv::Rect(0, 0, 320, 240);
    frame(region).copyTo(noisy(region));
    const CorrelationMatch a = clean.locate(frame, predicted, 1.0);
    const CorrelationMatch b = masked.locate(noisy, predicted, 1.0);
    EXPECT_EQ(a.at, b.at) << shift;
    EXPECT_EQ(a.scale, b.scale) << shift;
    EXPECT_EQ(a.canonic, b.canonic) << shift;
    clean.learn(frame, a.at, a.scale);
    masked.learn(noisy, b.at, b.scale);
    // What each learnt shows in the next search, on the clean frame.
    EXPECT_EQ(clean.locate(frame, a.at, a.scale).at, masked.locate(frame, a.at, a.scale).at)
        << shift;
  }
}

// Given the object's last place, where it turned back to, locate() finds it there and reads
// within readRegion() of the prediction and of that place together; the prediction's alone
// would leave it reading noise.
TEST(CorrelationVisual, ATurnedObjectIsFoundWithinTheRegionOfItsLastPlace) {
  CorrelationVisual clean, masked, unmasked;
  for (CorrelationVisual* v : {&clean, &masked, &unmasked}) v->init(scene(0, 0), kBox);
  const cv::Point2d last(162, 121), predicted(282, 121);  // a step of 120 px, turned back
  const cv::Mat frame = scene(2, 1);
  const cv::Rect whole(0, 0, 320, 240);
  auto seen = [&](const cv::Rect& region) {
    cv::Mat noisy(frame.size(), frame.type());
    cv::RNG(5).fill(noisy, cv::RNG::UNIFORM, 0, 255);
    frame(region & whole).copyTo(noisy(region & whole));
    return noisy;
  };
  const CorrelationMatch a = clean.locate(frame, predicted, 1.0, &last);
  EXPECT_LT(cv::norm(a.at - last), 1.0) << "found where it turned back to";
  const CorrelationMatch b = masked.locate(
      seen(masked.readRegion(predicted, 1.0) | masked.readRegion(last, 1.0)), predicted, 1.0,
      &last);
  EXPECT_EQ(a.at, b.at);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.canonic, b.canonic);
  const CorrelationMatch c =
      unmasked.locate(seen(unmasked.readRegion(predicted, 1.0)), predicted, 1.0, &last);
  EXPECT_FALSE(a.at == c.at && a.scale == c.scale && a.canonic == c.canonic)
      << "the test must need the last place's region";
  EXPECT_GT(clean.locate(frame, predicted, 1.0).at.x, 200.0) << "and the last place searched";
}

TEST(CorrelationVisual, TheCanonicFilterKnowsTheObjectFromTheBackground) {
  CorrelationVisual v;
  v.init(scene(0, 0), kBox);
  const CorrelationMatch on = v.locate(scene(2, 1), cv::Point2d(160, 120), 1.0);
  const CorrelationMatch off = v.locate(scene(2, 1), cv::Point2d(60, 60), 1.0);
  EXPECT_GT(on.canonic, 0.5);
  EXPECT_LT(off.canonic, 0.5 * on.canonic);
  EXPECT_GT(on.sharpness, 2.0 * off.sharpness);
}

// The whole ragdoll takes the root's scale: its box grows with the object, in colour or gray.
TEST(RagdollTracker, TheBoxFollowsAZoom) {
  for (bool gray : {false, true}) {
    RagdollParams p;
    p.partner_swarm = false;  // the root's scale alone
    RagdollTracker t(p);
    t.init(scene(0, 0, 1.0, gray), kBox);
    const double zoom = 1.25;
    Estimate e;
    for (int i = 1; i <= 30; ++i)  // 20 frames of zoom, 10 to settle
      e = t.update(scene(0, 0, std::pow(zoom, std::min(i, 20) / 20.0), gray));
    EXPECT_NEAR(e.box.width, kBox.width * zoom, 0.05 * kBox.width * zoom) << "gray " << gray;
    EXPECT_NEAR(e.box.height, kBox.height * zoom, 0.05 * kBox.height * zoom) << "gray " << gray;
    EXPECT_NEAR(e.centre.x, 160, 2.0);
    EXPECT_NEAR(e.centre.y, 120, 2.0);
    EXPECT_NEAR(t.scale(), zoom, 0.05 * zoom);
  }
}

namespace {
// A red object of `size` centred at `centre` on a textured blue-green background (seeded).
cv::Mat colouredScene(cv::Point2d centre, cv::Size2d size, bool ellipse = false) {
  cv::Mat img(96, 96, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(90, 90, 0), cv::Scalar(200, 160, 60));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  const cv::Scalar red(40, 40, 220);
  if (ellipse)
    cv::ellipse(img, cv::Point(centre), cv::Size(size * 0.5), 0, 0, 360, red, -1);
  else
    cv::rectangle(img, cv::Rect2d(centre - cv::Point2d(size) * 0.5, size), red, -1);
  return img;
}
}  // namespace

// The colours' answer is high where a box holds the object's colours and low on its context,
// whatever the object's shape now.
TEST(ColourResponse, AnswersWhereTheObjectsColoursAre) {
  ColourResponse colours;
  const cv::Size2d box(24, 24);
  colours.learn(colouredScene({48, 48}, box), cv::Rect2d(36, 36, 24, 24), 1.0);
  ASSERT_TRUE(colours.trained());
  // The object moved 16 pixels right and 8 down and became an ellipse, taller than wide.
  cv::Mat answer;
  colours.respond(colouredScene({64, 56}, {18, 30}, true), box, 4, cv::Size(24, 24), answer);
  ASSERT_EQ(answer.size(), cv::Size(24, 24));
  cv::Point best;
  double top;
  cv::minMaxLoc(answer, nullptr, &top, nullptr, &best);
  EXPECT_NEAR(best.x, 64 / 4 - 0.5, 1.0);  // cell centres at (i + 0.5) * 4 pixels
  EXPECT_NEAR(best.y, 56 / 4 - 0.5, 1.0);
  EXPECT_GT(top, 0.5);  // most of the box: the ellipse fills 3/4 of its 18 x 30
  EXPECT_LT(answer.at<float>(3, 3), 0.05f);  // a box on the context
  // Learnt again with a rate, from a frame that calls a corner of the context the object, the
  // answer there moves only part of the way.
  ColourResponse blended = colours;
  blended.learn(colouredScene({48, 48}, box), cv::Rect2d(0, 0, 24, 24), 0.04);
  cv::Mat after;
  blended.respond(colouredScene({64, 56}, {18, 30}, true), box, 4, cv::Size(24, 24), after);
  EXPECT_GT(after.at<float>(3, 3), answer.at<float>(3, 3) + 0.01f);
  EXPECT_LT(after.at<float>(3, 3), 0.5f);
}

namespace {
// A 24 x 24 patch of seeded blobs in `base` colour.
cv::Mat texturedPatch(const cv::Scalar& base) {
  cv::Mat t(24, 24, CV_8UC1);
  cv::RNG rng(11);
  rng.fill(t, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 1.5);
  cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
  cv::Mat out(24, 24, CV_8UC3);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const double k = 0.5 + t.at<uint8_t>(y, x) / 255.0;
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(base[0] * k),
                                          cv::saturate_cast<uint8_t>(base[1] * k),
                                          cv::saturate_cast<uint8_t>(base[2] * k));
    }
  return out;
}
}  // namespace

// Where the filter and the colours disagree, the colours' weight decides: the object's
// texture went, in other colours, to where the object was, and its colours to a plain blob
// nearby.
TEST(CorrelationVisual, TheColoursWeighInWhereThePeakIs) {
  const cv::Point2d start(48, 48), blob(60, 56);
  cv::Mat first = colouredScene(start, {1, 1});
  texturedPatch(cv::Scalar(40, 40, 200)).copyTo(first(cv::Rect(36, 36, 24, 24)));
  cv::Mat next = colouredScene(blob, {20, 20}, true);
  texturedPatch(cv::Scalar(120, 200, 120)).copyTo(next(cv::Rect(36, 36, 24, 24)));
  cv::Point2d at[2];
  for (int w : {0, 1}) {
    CorrelationParams p;
    p.colour_merge = w;
    CorrelationVisual v(p);
    v.init(first, cv::Rect2d(36, 36, 24, 24));
    const CorrelationMatch m = v.locate(next, start, 1.0);
    at[w] = m.at;
    EXPECT_GT(m.sharpness, 2.0) << w;
  }
  EXPECT_LT(cv::norm(at[0] - start), 2.0);  // the filter alone: the texture
  EXPECT_LT(cv::norm(at[1] - blob), 4.0);   // the colours alone: the blob
  // Turned on while tracking, the colours weigh in once they are learnt.
  CorrelationParams p;
  p.colour_merge = 0;
  CorrelationVisual v(p);
  v.init(first, cv::Rect2d(36, 36, 24, 24));
  v.setColourMerge(1);
  v.learn(first, start, 1.0);
  EXPECT_LT(cv::norm(v.locate(next, start, 1.0).at - blob), 4.0);
}
