#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "swarmtrack/colour_contrast.h"
#include "swarmtrack/geometry.h"
#include "swarmtrack/look_hold.h"
#include "swarmtrack/swarm_tracker.h"
#include "swarmtrack/target_policy.h"
#include "swarmtrack/track_verdict.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

namespace {
// A flat image with one patch of another colour.
cv::Mat twoColours(cv::Vec3b bg, cv::Vec3b patch) {
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  img(cv::Rect(20, 20, 20, 20)).setTo(cv::Scalar(patch[0], patch[1], patch[2]));
  return img;
}
}  // namespace

TEST(Attraction, Equation410WithDelta5) {
  cv::Mat img = twoColours({100, 100, 100}, {110, 102, 100});  // L1 distance 12
  SwarmParams p;
  p.particles = 4;
  SwarmTracker t(p);
  t.init(img, cv::Rect2d(20, 20, 20, 20));
  const auto& particle = t.swarm()[0];
  EXPECT_NEAR(t.attraction(particle, 30, 30), 1.0, 1e-12);              // its own colour
  EXPECT_NEAR(t.attraction(particle, 21, 30), 1.0, 1e-12);
  // A background pixel in its window (x = 19 is 1 pixel left of the patch).
  EXPECT_NEAR(t.attraction(particle, 19, 25), std::exp(-12.0 / 5.0), 1e-12);
}

TEST(Attraction, ScentListTakesTheBestMatch) {
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int x = 0; x < 40; ++x) img.col(x).setTo(cv::Scalar(x * 6, 0, 0));  // a ramp
  SwarmParams p;
  p.particles = 1;
  p.scent_list_size = 8;
  p.min_objectness = 0;  // the prey under the particle, so the list is around (20, 20)
  SwarmTracker t(p);
  t.init(img, cv::Rect2d(10, 10, 20, 20));
  const auto& particle = t.swarm()[0];
  double best = 0.0;
  for (const auto& s : particle.scents)
    best = std::max(best, std::exp(-std::abs(int(img.at<cv::Vec3b>(15, 25)[0]) - s.colour[0]) / 5.0));
  ASSERT_EQ(particle.scents.size(), 8u);
  EXPECT_NEAR(t.attraction(particle, 25, 15), best, 1e-12);
  EXPECT_GT(best, std::exp(-6.0));
}

TEST(Intensity, ProductAndAverage) {
  // On a step edge: gradient 1 there, 0 away from it.
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  img.colRange(20, 40).setTo(cv::Scalar(255, 255, 255));
  SwarmParams p;
  p.particles = 4;
  p.intensity = kIntensityGradient | kIntensitySalient;
  SwarmTracker t(p);
  t.init(img, cv::Rect2d(10, 10, 20, 20));
  // Away from the edge and from any corner: gradient 0, salient 0.5.
  EXPECT_NEAR(t.intensity(12, 20), 0.0, 1e-12);
  p.combination = IntensityCombination::Average;
  t.setParams(p);
  EXPECT_NEAR(t.intensity(12, 20), (0.0 + 0.5) / 2, 1e-12);
  p.intensity = kIntensityInvertedGradient;
  SwarmTracker inv(p);
  inv.init(img, cv::Rect2d(10, 10, 20, 20));
  EXPECT_NEAR(inv.intensity(12, 20), 1.0, 1e-12);
  EXPECT_NEAR(inv.intensity(20, 20), 0.0, 1e-12);
}

// P(object | colour) against the ring around the box: a colour only the box has, one only
// the ring has, one both have as often, one neither has.
TEST(ColourContrast, ObjectOnlyContextOnlyAndShared) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(0, 200, 0));       // the surroundings: green
  img(cv::Rect(40, 40, 20, 20)).setTo(cv::Scalar(0, 0, 200));  // the box: red...
  img(cv::Rect(40, 40, 20, 10)).setTo(cv::Scalar(0, 200, 0));  // ...whose top half is green
  ColourContrast c;
  c.build(img, cv::Rect(40, 40, 20, 20));
  EXPECT_DOUBLE_EQ(c.objectness({0, 0, 200}), 1.0);
  EXPECT_LT(c.objectness({0, 200, 0}), 0.5);  // the ring (10 px around) has more green
  EXPECT_DOUBLE_EQ(c.objectness({200, 0, 0}), 0.5);  // seen nowhere
}

// The interpolated objectness rises smoothly from the ring's colour to the box's, also across
// the bins' edge between them, where the binned one jumps from 0 to 1: two converters'
// rounding must not flip which colours count as the object's. (Beyond every colour either
// side has, it falls to the even odds of the unknown within a level.) Gray input keeps its
// contrast: votes and look-ups share the bins, so a level between two bins is not "unknown".
TEST(ColourContrast, SmoothObjectnessIsContinuousInTheColour) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(0, 0, 170));       // the ring: darker red
  img(cv::Rect(40, 40, 20, 20)).setTo(cv::Scalar(0, 0, 200));  // the box: red
  ColourContrast c;
  c.build(img, cv::Rect(40, 40, 20, 20));
  EXPECT_DOUBLE_EQ(c.objectness({0, 0, 192}) - c.objectness({0, 0, 191}), 1.0);
  EXPECT_GT(c.smoothObjectness({0, 0, 200}), 0.7);  // 30 levels apart: less than a bin
  EXPECT_LT(c.smoothObjectness({0, 0, 170}), 0.3);
  double largest = 0.0;
  for (int r = 150; r < 230; ++r)
    largest = std::max(largest, std::abs(c.smoothObjectness({0, 0, uchar(r + 1)}) -
                                         c.smoothObjectness({0, 0, uchar(r)})));
  EXPECT_LT(largest, 0.1);

  cv::Mat gray(100, 100, CV_8UC3, cv::Scalar::all(60));
  gray(cv::Rect(40, 40, 20, 20)).setTo(cv::Scalar::all(130));
  c.build(gray, cv::Rect(40, 40, 20, 20));
  EXPECT_GT(c.smoothObjectness({130, 130, 130}), 0.99);  // between two bins' centres
  EXPECT_LT(c.smoothObjectness({60, 60, 60}), 0.01);
}

// The mean objectness of every patch, laid out as a matching surface, equals the plain mean.
TEST(ColourContrast, PatchObjectnessIsTheMeanOverEachPatch) {
  cv::Mat img(60, 60, CV_8UC3);
  cv::RNG(3).fill(img, cv::RNG::UNIFORM, 0, 256);
  ColourContrast c;
  c.build(img, cv::Rect(20, 20, 20, 20));
  const cv::Mat window = img(cv::Rect(10, 12, 33, 31)).clone();
  cv::Mat out, pixels, sums;
  c.patchObjectness(window, {11, 7}, out, pixels, sums);
  ASSERT_EQ(out.size(), cv::Size(23, 25));
  for (int y = 0; y < out.rows; y += 3)
    for (int x = 0; x < out.cols; x += 2) {
      double sum = 0;
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 11; ++i) sum += c.objectness(window.at<cv::Vec3b>(y + j, x + i));
      EXPECT_NEAR(out.at<float>(y, x), sum / 77, 1e-5) << x << "," << y;
    }
}

// With min-objectness, a particle born on a colour the surroundings share hunts a colour of
// its window that only the object has; with 0 it keeps the prey under it.
TEST(SwarmTracker, ParticlesHuntObjectLikeColours) {
  cv::Mat img(120, 120, CV_8UC3, cv::Scalar(0, 200, 0));
  img(cv::Rect(40, 40, 40, 40)).setTo(cv::Scalar(0, 200, 0));
  for (int x = 40; x < 80; x += 4) img(cv::Rect(x, 40, 2, 40)).setTo(cv::Scalar(0, 0, 200));
  auto red = [](const SwarmTracker& t) {
    int n = 0;
    for (const auto& q : t.swarm()) n += q.scents[0].colour == cv::Vec3b(0, 0, 200);
    return double(n) / t.swarm().size();
  };
  SwarmParams p;
  SwarmTracker chosen(p);
  chosen.init(img, cv::Rect2d(40, 40, 40, 40));
  EXPECT_EQ(red(chosen), 1.0) << "every particle hunts the object's own colour";
  p.min_objectness = 0;
  SwarmTracker kept(p);
  kept.init(img, cv::Rect2d(40, 40, 40, 40));
  EXPECT_LT(red(kept), 0.7) << "half the box is the background's green";
}

TEST(SwarmTracker, LaysOutAboutTheRequestedParticlesInsideTheBox) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(1, 2, 3));
  SwarmParams p;
  p.particles = 150;  // the thesis' swarm
  p.window = 11;
  SwarmTracker t(p);
  t.init(img, cv::Rect2d(10, 20, 40, 30));
  EXPECT_NEAR(double(t.swarm().size()), 150.0, 15.0);
  for (const auto& q : t.swarm()) {
    EXPECT_GT(q.x.x(), 10);
    EXPECT_LT(q.x.x(), 50);
    EXPECT_GT(q.x.y(), 20);
    EXPECT_LT(q.x.y(), 50);
  }
  // The tracker only asks for the area around the swarm.
  const cv::Rect r = t.readRegion(img.size());
  EXPECT_LT(r.area(), 60 * 50);
  EXPECT_TRUE(r.contains(cv::Point(10, 20)));
}

TEST(SwarmTracker, FollowsAPatchThatJumps) {
  cv::Mat a = twoColours({30, 200, 30}, {20, 20, 220});
  SwarmParams p;
  p.particles = 50;
  p.weighting = Weighting::Static;  // noise waves let it wander inside a flat patch
  SwarmTracker t(p);
  t.init(a, cv::Rect2d(20, 20, 20, 20));
  cv::Mat b(60, 60, CV_8UC3, cv::Scalar(30, 200, 30));
  b(cv::Rect(24, 22, 20, 20)).setTo(cv::Scalar(20, 20, 220));  // moved by (4, 2)
  Estimate e;
  for (int i = 0; i < 10; ++i) e = t.update(b);
  EXPECT_NEAR(e.centre.x, 34.0, 2.0);
  EXPECT_NEAR(e.centre.y, 32.0, 2.0);
  EXPECT_GT(e.confidence, 0.9);
}

// The swarm's own confidence on a vanished target, judged as the elements judge it (the
// verdict on the swarm's confidence alone: lost after 3 frames, found again).
TEST(SwarmTracker, LosesATargetThatVanishes) {
  cv::Mat a = twoColours({30, 200, 30}, {20, 20, 220});
  SwarmTracker t;
  TrackVerdict verdict;
  FirstLook no_look;  // not learnt: the swarm's confidence alone
  verdict.setThresholds(0.25, 0.4);
  t.init(a, cv::Rect2d(20, 20, 20, 20));
  cv::Mat empty(60, 60, CV_8UC3, cv::Scalar(30, 200, 30));
  Estimate e;
  for (int i = 0; i < 5; ++i) {
    e = t.update(empty);
    verdict.judge(no_look, empty, 0.0, e);
  }
  EXPECT_LT(e.confidence, 0.05);
  EXPECT_TRUE(e.lost);
  for (int i = 0; i < 3; ++i) {
    e = t.update(a);
    verdict.judge(no_look, a, 0.0, e);
  }
  EXPECT_FALSE(e.lost);
}

TEST(SwarmTracker, SameSeedSameTrack) {
  SyntheticScene scene;
  SwarmParams p;
  p.weighting = Weighting::NoiseWave;
  p.seed = 3;
  SwarmTracker a(p), b(p);
  cv::Mat f;
  scene.render(0, f);
  a.init(f, scene.box(0));
  b.init(f, scene.box(0));
  for (int i = 1; i < 30; ++i) {
    scene.render(i, f);
    const Estimate ea = a.update(f), eb = b.update(f);
    ASSERT_EQ(ea.centre, eb.centre);
  }
}

// A row's distances at once (16 pixels a step, then one at a time) against one pixel at a
// time, for every row length up to three steps and the extreme colours.
TEST(ColourDistances, SameAsOnePixelAtATime) {
  cv::RNG rng(11);
  cv::Mat row(1, 48, CV_8UC3);
  uint16_t got[48];
  for (int n = 0; n <= 48; ++n)
    for (const cv::Vec3b& colour :
         {cv::Vec3b(0, 0, 0), cv::Vec3b(255, 255, 255), cv::Vec3b(7, 130, 201)}) {
      rng.fill(row, cv::RNG::UNIFORM, 0, 256);
      row.at<cv::Vec3b>(0, n / 2) = cv::Vec3b(255 - colour[0], 255 - colour[1], 255 - colour[2]);
      colourDistances(row.ptr<cv::Vec3b>(0), n, colour, got);
      for (int k = 0; k < n; ++k)
        ASSERT_EQ(got[k], colourDistance(row.at<cv::Vec3b>(0, k), colour)) << k << " of " << n;
    }
}

// Rule 1 against equations 4.3, 4.4 and 4.10 summed directly from the frame's pixels: the
// nearest scent of the list (L1 in RGB) sets each prey's attraction exp(-d / delta).
TEST(SwarmTracker, HuntIsTheAttractionWeightedMeanOffsetOfTheWindow) {
  SyntheticScene scene({90, 70}, {36, 36}, 8);
  cv::Mat f;
  scene.render(0, f);
  for (int list : {1, 3}) {
    SwarmParams p;
    p.scent_list_size = list;
    p.delta = 9.0;
    p.pyramid_levels = 2;  // a margin wide enough for the maps to cover the whole frame
    SwarmTracker t(p);
    t.init(f, scene.box(0));
    scene.render(3, f);
    ASSERT_EQ(t.readRegion(f.size()), cv::Rect(0, 0, f.cols, f.rows));
    t.update(f);  // maps of a later frame, particles off their preys
    const int n = t.window(), half = n / 2;
    for (const auto& q : t.swarm())
      for (int stride : {1, 2}) {
        double sum = 0, sx = 0, sy = 0, comfort = 0;
        const int cx = int(std::lround(q.x.x())), cy = int(std::lround(q.x.y()));
        for (int j = -half; j <= half; ++j)
          for (int i = -half; i <= half; ++i) {
            const int x = cx + i * stride, y = cy + j * stride;
            if (x < 0 || y < 0 || x >= f.cols || y >= f.rows) continue;
            const cv::Vec3b c = f.at<cv::Vec3b>(y, x);
            double beta = 0;
            for (const auto& s : q.scents) {
              const int d = std::abs(c[0] - s.colour[0]) + std::abs(c[1] - s.colour[1]) +
                            std::abs(c[2] - s.colour[2]);
              beta = std::max(beta, std::exp(-d / p.delta));
            }
            sum += beta, sx += (x - q.x.x()) * beta, sy += (y - q.x.y()) * beta;
            comfort = std::max(comfort, beta);
          }
        const HuntResult r = t.huntAt(q, stride);
        ASSERT_NEAR(r.comfort, comfort, 1e-12);
        ASSERT_GT(sum, 0.0);
        ASSERT_NEAR((r.vector - Vec2(sx / sum, sy / sum)).norm(), 0.0, 1e-9);
      }
  }
}

TEST(SwarmTracker, ALostParticleStillHeadsForTheLeastBadPrey) {
  // Rule 1 normalises by the sum of interests: even when every prey is far from the scent
  // (attractions around 1e-9 and below), the hunt vector points at the most similar ones.
  cv::Mat first(60, 60, CV_8UC3, cv::Scalar(0, 0, 200));  // the particles' scent: red
  cv::Mat later(60, 60, CV_8UC3, cv::Scalar(0, 200, 0));  // green all over (distance 400)...
  later(cv::Rect(33, 0, 27, 60)).setTo(cv::Scalar(0, 100, 100));  // ...but 200 on the right
  for (unsigned scent : {unsigned(kScentColour), unsigned(kScentColour | kScentGradient)}) {
    SwarmParams p;
    p.particles = 1;
    p.scent = scent;  // the attraction table, then exp() of the mixed distance
    p.weighting = Weighting::Static;
    SwarmTracker t(p);
    t.init(first, cv::Rect2d(20, 20, 20, 20));  // one particle at (30, 30)
    t.update(later);
    const auto& q = t.swarm()[0];
    EXPECT_GT(q.comfort, 0.0) << scent;
    EXPECT_GT(q.x.x(), 33.0) << scent;  // hunted right (the window's preys at x >= 33)
    EXPECT_NEAR(q.x.y(), 30.0, 1e-9) << scent;
  }
}

// The end-to-end criterion: the centre stays on the object on at least 95% of the frames of a
// textured object moving over a textured background.
class EndToEnd : public ::testing::TestWithParam<Weighting> {};

TEST_P(EndToEnd, CentreStaysOnTheObject) {
  SyntheticScene scene({320, 240}, {40, 40}, 5);
  SwarmParams p;
  p.weighting = GetParam();
  SwarmTracker t(p);
  cv::Mat f;
  scene.render(0, f);
  t.init(f, scene.box(0));
  const int frames = 300;
  int inside = 0;
  for (int i = 1; i < frames; ++i) {
    scene.render(i, f);
    const Estimate e = t.update(f);
    inside += scene.box(i).contains(e.centre);
  }
  EXPECT_GE(inside, 0.95 * (frames - 1));
}

INSTANTIATE_TEST_SUITE_P(Weights, EndToEnd,
                         ::testing::Values(Weighting::Static, Weighting::NoiseWave));

// The automatic window (window = 0) is three quarters of the first box's mean side, odd, within
// the thesis' 11 and 61; a set window stays as set.
TEST(SwarmTracker, AutomaticWindowFollowsTheFirstBox) {
  EXPECT_EQ(windowFor({40, 40}), 31);
  EXPECT_EQ(windowFor({17, 50}), 23);
  EXPECT_EQ(windowFor({5, 5}), 11);
  EXPECT_EQ(windowFor({400, 300}), 61);
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(1, 2, 3));
  SwarmParams p;
  ASSERT_EQ(p.window, 0);
  SwarmTracker t(p);
  t.init(img, cv::Rect2d(100, 100, 40, 40));
  // The swarm reads its window's half plus 2 pixels beyond its leftmost particle, or beyond
  // its box (the first look is checked there) where that reaches further.
  auto leftmost = [&] {
    double x = 100.0;
    for (const auto& q : t.swarm()) x = std::min(x, q.x.x());
    return int(std::floor(x));
  };
  EXPECT_EQ(t.readRegion(img.size()).x, leftmost() - (31 / 2 + 2));
  p.window = 11;
  t.setParams(p);
  t.init(img, cv::Rect2d(100, 100, 40, 40));
  EXPECT_EQ(t.readRegion(img.size()).x, leftmost() - (11 / 2 + 2));
}

namespace {

// Frame `t` of `scene`, or its gray copy (three equal channels, as a monochrome camera gives).
void frameOf(const SyntheticScene& scene, int t, bool gray, cv::Mat& f) {
  scene.render(t, f);
  if (!gray) return;
  cv::cvtColor(f, f, cv::COLOR_BGR2GRAY);
  cv::cvtColor(f, f, cv::COLOR_GRAY2BGR);
}

// A swarm on `scene`, held on its first look after each update or not, started on `start`
// (the object's first box unless given).
struct HeldSwarm {
  SwarmTracker tracker;
  FirstLook look;
  LookHold hold;
  bool held;

  HeldSwarm(const SyntheticScene& scene, bool held, bool gray = false, cv::Rect2d start = {})
      : tracker(params(held)), held(targetPolicy(tracker.params()).hold_to_look) {
    cv::Mat f;
    frameOf(scene, 0, gray, f);
    if (start.area() <= 0) start = scene.box(0);
    tracker.init(f, start);
    look.learn(f, scene.box(0));
    hold.start(start);
  }
  static SwarmParams params(bool held) {
    SwarmParams p;
    p.hold_look = held;
    return p;
  }
  Estimate step(const cv::Mat& f) {
    Estimate e = tracker.update(f);
    if (held) hold.step(look, f, tracker, e);
    return e;
  }
};

// Mean centre error over frames 1..frames-1 of `scene`; `inside`, if given, counts the
// frames whose centre is inside the object.
double meanCentreError(const SyntheticScene& scene, bool held, int frames, bool gray = false,
                       int* inside = nullptr) {
  HeldSwarm s(scene, held, gray);
  cv::Mat f;
  double error = 0.0;
  for (int i = 1; i < frames; ++i) {
    frameOf(scene, i, gray, f);
    const Estimate e = s.step(f);
    error += cv::norm(centreOf(e.box) - centreOf(scene.box(i)));
    if (inside) *inside += scene.box(i).contains(e.centre);
  }
  return error / (frames - 1);
}
}  // namespace

// The hold (issue 20, look_hold.h): a box beside the object is moved onto it, the swarm with
// it; where the look does not answer, nothing moves (whether the swarm is held at all is its
// policy: TargetTracker.HoldsTheSwarmWhereItsPolicySays).
TEST(LookHold, MovesTheSwarmOntoItsFirstLookNearby) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    cv::Mat f;
    scene.render(0, f);
    const cv::Rect2d truth = scene.box(0);
    const cv::Point2d off(6, -5);  // within the look's play of two coarse pixels (10 here)
    for (const cv::Point2d& d : {off, -off}) {
      HeldSwarm s(scene, true, false, truth + d);  // the swarm started beside the object
      std::vector<ParticleSample> before, after;
      s.tracker.particles(before);
      Estimate e;
      e.box = truth + d;
      e.centre = centreOf(e.box);
      ASSERT_TRUE(s.hold.step(s.look, f, s.tracker, e)) << "seed " << seed;
      EXPECT_LE(cv::norm(centreOf(e.box) - centreOf(truth)), 1.5) << "seed " << seed;
      EXPECT_LE(cv::norm(e.centre - centreOf(truth)), 1.5) << "seed " << seed;
      EXPECT_EQ(e.box.size(), truth.size()) << "the size is tried every 4 frames only";
      // The swarm went with the box: every particle moved back by about d.
      s.tracker.particles(after);
      ASSERT_EQ(after.size(), before.size());
      for (size_t i = 0; i < after.size(); ++i)
        EXPECT_LE(cv::norm(cv::Point2d(after[i].x - before[i].x, after[i].y - before[i].y) + d),
                  1.5)
            << "seed " << seed << ", particle " << i;
    }

    HeldSwarm s(scene, true);
    Estimate away;  // on the background, 60 pixels aside: the look does not answer there
    away.box = truth + cv::Point2d(truth.x > 160 ? -60 : 60, 0);
    away.centre = centreOf(away.box);
    const Estimate before = away;
    EXPECT_FALSE(s.hold.step(s.look, f, s.tracker, away)) << "seed " << seed;
    EXPECT_EQ(away.box, before.box);

  }
}

// A frozen checkerboard answers the first look alike a square apart: the first of those
// places in raster order carried the box a square up and to the left on every frame (to the
// frame's corner). The place nearest the box's centre wins a tie: the box stays within a
// square or two of where it started (the swarm's centroid wanders by about a square).
TEST(LookHold, AFrozenCheckerboardHoldsTheBox) {
  cv::Mat f(240, 320, CV_8UC3);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x)
      f.at<cv::Vec3b>(y, x) =
          ((x / 8 + y / 8) % 2) ? cv::Vec3b(40, 40, 40) : cv::Vec3b(220, 200, 180);
  const cv::Rect2d first(200, 160, 40, 40);
  SwarmTracker tracker;
  FirstLook look;
  LookHold hold;
  tracker.init(f, first);
  look.learn(f, first);
  hold.start(first);
  double furthest = 0.0;
  for (int i = 1; i < 40; ++i) {
    Estimate e = tracker.update(f);
    hold.step(look, f, tracker, e);
    furthest = std::max(furthest, cv::norm(e.box.tl() - first.tl()));
  }
  EXPECT_LE(furthest, 2 * 8.0 * std::sqrt(2.0));
}

// What the hold is for: without it the centroid wanders over the object (its colours are
// everywhere on it); held, the box's centre stays within a few pixels of the object's.
TEST(LookHold, KeepsTheCentreOnTheObject) {
  double held = 0.0, free = 0.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    held += meanCentreError(scene, true, 150) / 4;
    free += meanCentreError(scene, false, 150) / 4;
  }
  EXPECT_LE(held, 2.0);
  EXPECT_LT(held, 0.5 * free) << "held " << held << " px, free " << free << " px";
}

// Issue 20's box that follows the object's size: the object comes closer (40 -> 56 px) and
// goes away (-> 29 px) over 400 frames; after 30 frames to settle, the box's area is within
// 15% of the object's on nearly every frame, and the box is still the first box's shape.
// An object that keeps its size keeps its box's too (no drift either way).
TEST(LookHold, TheBoxFollowsAnObjectThatGrowsAndShrinks) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SyntheticScene rigid({320, 240}, {40, 40}, seed);
    HeldSwarm r(rigid, true);
    cv::Mat f;
    int kept = 0;
    for (int i = 1; i < 200; ++i) {
      rigid.render(i, f);
      kept += std::abs(r.step(f).box.area() / rigid.box(i).area() - 1.0) <= 0.15;
    }
    EXPECT_GE(kept, 0.95 * 199) << "seed " << seed << ": a rigid object";

    SyntheticScene scene({320, 240}, {40, 40}, seed);
    scene.setZoom(std::log(1.4), 400);
    HeldSwarm s(scene, true);
    int within = 0, frames = 0;
    double smallest = 1e9, largest = 0.0;
    for (int i = 1; i < 400; ++i) {
      scene.render(i, f);
      const Estimate e = s.step(f);
      EXPECT_NEAR(s.hold.size().width, s.hold.size().height, 1e-9);
      if (i < 30) continue;
      const double ratio = e.box.area() / scene.box(i).area();
      within += std::abs(ratio - 1.0) <= 0.15;
      ++frames;
      smallest = std::min(smallest, e.box.width);
      largest = std::max(largest, e.box.width);
    }
    EXPECT_GE(within, 0.95 * frames) << "seed " << seed;
    EXPECT_GT(largest, 52.0) << "seed " << seed << ": it grew with the object";
    EXPECT_LT(smallest, 31.0) << "seed " << seed << ": it shrank with the object";
  }
  // Without the hold the box keeps its first size.
  SyntheticScene scene({320, 240}, {40, 40}, 1);
  scene.setZoom(std::log(1.4), 400);
  HeldSwarm s(scene, false);
  cv::Mat f;
  scene.render(100, f);
  EXPECT_EQ(s.step(f).box.size(), cv::Size2d(40, 40));
}

// Gray input (issue 20): on each of six scenes the held swarm keeps its centre on the object,
// and without the hold it still stays on it (its prey are gray levels then) on nearly all
// frames, pooled: a free swarm may wander off for a while on one scene (scene 5 with the
// interpolated objectness, for 70 frames), never on most.
TEST(LookHold, TracksOnGrayInput) {
  const int frames = 300, scenes = 6;
  int free_inside = 0;
  for (unsigned seed = 1; seed <= scenes; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    int inside = 0;
    const double error = meanCentreError(scene, true, frames, true, &inside);
    EXPECT_GE(inside, 0.95 * (frames - 1)) << "held, scene " << seed;
    EXPECT_LE(error, 2.5) << "scene " << seed << ": mean centre error, pixels (8 to 18 free)";
    meanCentreError(scene, false, frames, true, &free_inside);
  }
  EXPECT_GE(free_inside, 0.95 * scenes * (frames - 1)) << "free";
}
