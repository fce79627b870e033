#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include <opencv2/imgproc.hpp>

#include "swarmtrack/bilinear_sampler.h"
#include "swarmtrack/distractors.h"
#include "swarmtrack/layout.h"
#include "swarmtrack/patch_matcher.h"
#include "swarmtrack/ragdoll.h"
#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/view_bank.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

namespace {
BodyParticle at(double x, double y, double inv_mass = 1.0) {
  BodyParticle p;
  p.x = p.x_prev = Vec2(x, y);
  p.inv_mass = inv_mass;
  return p;
}
cv::Mat texture(cv::Size size, unsigned seed) {
  cv::Mat img(size, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, {5, 5}, 0);
  return img;
}
}  // namespace

TEST(Verlet, Equation51) {
  Body body;
  BodyParticle p = at(1, 2);
  p.x_prev = Vec2(0, 0);  // moving at (1, 2) px per step
  body.particles = {p};
  body.integrate();
  EXPECT_NEAR(body.particles[0].x.x(), 2.0, 1e-12);
  EXPECT_NEAR(body.particles[0].x.y(), 4.0, 1e-12);
  EXPECT_NEAR(body.particles[0].x_prev.x(), 1.0, 1e-12);
  body.integrate();  // it keeps its velocity
  EXPECT_NEAR(body.particles[0].x.x(), 3.0, 1e-12);
  EXPECT_NEAR(body.particles[0].x.y(), 6.0, 1e-12);
}

TEST(Verlet, DragTakesItsShareOfTheSpeed) {
  Body body;
  BodyParticle p = at(4, 0);
  p.x_prev = Vec2(0, 0);  // 4 px per step
  body.particles = {p};
  body.integrate(0.25);
  EXPECT_NEAR(body.particles[0].x.x(), 7.0, 1e-12) << "three quarters of the speed kept";
  body.integrate(1.0);
  EXPECT_NEAR(body.particles[0].x.x(), 7.0, 1e-12) << "full drag: it stops";
  EXPECT_NEAR(body.particles[0].x_prev.x(), 7.0, 1e-12);
}

TEST(Constraint, EqualMassesMoveEqually) {
  BodyParticle p = at(0, 0), q = at(4, 0);
  satisfy(p, q, 2.0);
  EXPECT_NEAR(p.x.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.x.x(), 3.0, 1e-12);
  BodyParticle a = at(0, 0), b = at(1, 0);  // too close: pushed apart
  satisfy(a, b, 3.0);
  EXPECT_NEAR(a.x.x(), -1.0, 1e-12);
  EXPECT_NEAR(b.x.x(), 2.0, 1e-12);
}

TEST(Constraint, HeavierMovesLess) {
  BodyParticle p = at(0, 0, 1.0), q = at(4, 0, 3.0);  // p three times heavier
  satisfy(p, q, 2.0);
  EXPECT_NEAR(p.x.x(), 0.5, 1e-12);
  EXPECT_NEAR(q.x.x(), 2.5, 1e-12);
  EXPECT_NEAR((q.x - p.x).norm(), 2.0, 1e-12);
}

TEST(Relaxation, MoreIterationsAreStiffer) {
  auto residual = [](int iterations) {
    Body body;  // a chain of 10 links of rest 1, stretched to twice its length
    for (int i = 0; i <= 10; ++i) body.particles.push_back(at(2.0 * i, 0));
    for (int i = 0; i < 10; ++i) body.links.push_back({i, i + 1, 1.0});
    body.relax(iterations);
    double sum = 0;
    for (size_t i = 0; i < body.links.size(); ++i) sum += std::abs(body.strain(i));
    return sum / body.links.size();
  };
  const double r1 = residual(1), r5 = residual(5), r50 = residual(50);
  EXPECT_LT(r5, r1);
  EXPECT_LT(r50, r5);
  EXPECT_LT(r50, 0.05);
}

TEST(ViewBank, EvictsTheLeastUsefulAndKeepsTheCanonicView) {
  const cv::Mat a(3, 3, CV_8UC3, cv::Scalar(1)), b(3, 3, CV_8UC3, cv::Scalar(2)),
      c(3, 3, CV_8UC3, cv::Scalar(3)), d(3, 3, CV_8UC3, cv::Scalar(4));
  ViewBank bank(3, UpdatePolicy::Canonic);
  bank.start(a, 0);  // canonic, used once at frame 0: its utility decays to ~0
  bank.add(b, 1);
  bank.add(c, 2);
  for (int t = 3; t < 10; ++t) bank.use(1, t);  // b used a lot, recently
  bank.use(2, 4);                               // c used once, a while ago
  ASSERT_LT(utility(bank.views()[0], 20), utility(bank.views()[2], 20));
  bank.add(d, 20);  // full: c goes (a is least useful but canonic)
  ASSERT_EQ(bank.views().size(), 3u);
  EXPECT_TRUE(bank.views()[0].canonic);
  EXPECT_EQ(bank.views()[0].pixels.at<cv::Vec3b>(0, 0)[0], 1);
  EXPECT_EQ(bank.views()[1].pixels.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_EQ(bank.views()[2].pixels.at<cv::Vec3b>(0, 0)[0], 4);
  EXPECT_DOUBLE_EQ(utility(bank.views()[1], 9), 7.0);       // used 7 times, last at 9
  EXPECT_DOUBLE_EQ(utility(bank.views()[1], 13), 7.0 / 5.0);
}

TEST(ViewBank, FullUpdatingMayForgetTheFirstView) {
  const cv::Mat a(3, 3, CV_8UC3, cv::Scalar(1)), b(3, 3, CV_8UC3, cv::Scalar(2)),
      c(3, 3, CV_8UC3, cv::Scalar(3));
  ViewBank bank(2, UpdatePolicy::Full);
  bank.start(a, 0);
  bank.add(b, 5);
  bank.use(1, 6);
  bank.add(c, 10);  // a, never used again, goes: c takes its slot
  EXPECT_EQ(bank.views()[0].pixels.at<cv::Vec3b>(0, 0)[0], 3);
  EXPECT_EQ(bank.views()[1].pixels.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_FALSE(bank.views()[0].canonic);
  ViewBank none(2, UpdatePolicy::None);
  none.start(a, 0);
  EXPECT_FALSE(none.views()[0].canonic);
}

TEST(ContextRule, TwoMinimaAndTheUpdateDecision) {
  // A surface with a deep well (0 at (5, 5)) and a shallower one (30 at (15, 12)).
  cv::Mat surface(20, 20, CV_32F);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const float w1 = 0.5f * float((x - 5) * (x - 5) + (y - 5) * (y - 5));
      const float w2 = 30.f + 0.5f * float((x - 15) * (x - 15) + (y - 12) * (y - 12));
      surface.at<float>(y, x) = std::min(w1, w2);
    }
  cv::Point at;
  double m1, m2;
  twoBestMinima(surface, &at, &m1, &m2);
  EXPECT_EQ(at, cv::Point(5, 5));
  EXPECT_FLOAT_EQ(m1, 0.0);
  EXPECT_FLOAT_EQ(m2, 30.0);
  ContextRule rule;
  rule.reset(m1, m2);
  EXPECT_DOUBLE_EQ(rule.tau(), 15.0);
  EXPECT_FALSE(rule.shouldUpdate(2.0, 40.0));   // a good match, no look-alike
  EXPECT_TRUE(rule.shouldUpdate(16.0, 40.0));   // the view changed: m1 above tau
  EXPECT_TRUE(rule.shouldUpdate(2.0, 14.0));    // a look-alike came close: m2 below tau
  // Without a second well, m2 is the surface maximum.
  cv::Mat bowl(9, 9, CV_32F);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) bowl.at<float>(y, x) = float((x - 4) * (x - 4) + (y - 4) * (y - 4));
  twoBestMinima(bowl, &at, &m1, &m2);
  EXPECT_FLOAT_EQ(m2, 32.0);
}

TEST(Matcher, FindsAPatchAtItsPlaceAndAtAnotherScale) {
  const cv::Mat img = texture({120, 120}, 3);
  cv::Mat view;
  samplePatch(img, {60.0, 50.0}, 11, 11, view);
  SearchWindow w;
  cv::Mat surface;
  w.extract(img, {55.0, 54.0}, 11, 11, 3);  // searched from 4-5 px away
  Match m = matchTemplate(w, view, surface);
  EXPECT_NEAR(m.at.x, 60.0, 0.6);
  EXPECT_NEAR(m.at.y, 50.0, 0.6);
  EXPECT_LT(m.m1, 1.0);
  EXPECT_GT(m.m2, m.m1);
  // A 33-pixel patch resampled to 11: found the same way, in frame coordinates.
  samplePatch(img, {60.0, 60.0}, 33, 11, view);
  w.extract(img, {50.0, 66.0}, 33, 11, 3);
  m = matchTemplate(w, view, surface);
  EXPECT_NEAR(m.at.x, 60.0, 1.5);
  EXPECT_NEAR(m.at.y, 60.0, 1.5);
}

TEST(Matcher, DirectSsdEqualsOpenCvMatchTemplate) {
  for (int cn : {1, 3}) {
    cv::Mat window(33, 33, CV_8UC(cn)), templ(11, 11, CV_8UC(cn)), ours, theirs;
    cv::randu(window, 0, 255);
    cv::randu(templ, 0, 255);
    ssdSurface(window, templ, ours);
    cv::matchTemplate(window, templ, theirs, cv::TM_SQDIFF);
    theirs /= double(templ.total() * cn);
    ASSERT_EQ(ours.size(), theirs.size());
    double worst;
    cv::minMaxLoc(cv::abs(ours - theirs), nullptr, &worst);
    EXPECT_LT(worst, 0.05) << cn;  // OpenCV's float sums round; ours are exact integers
  }
}

// The oracle: the SSD summed directly at every place, in integers.
cv::Mat bruteForceSsd(const cv::Mat& image, const cv::Mat& templ) {
  const int cn = image.channels();
  cv::Mat out(image.rows - templ.rows + 1, image.cols - templ.cols + 1, CV_32F);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      int64_t sum = 0;
      for (int j = 0; j < templ.rows; ++j)
        for (int k = 0; k < templ.cols * cn; ++k) {
          const int d = int(image.ptr<uint8_t>(y + j)[x * cn + k]) - int(templ.ptr<uint8_t>(j)[k]);
          sum += d * d;
        }
      out.at<float>(y, x) = float(double(sum) / double(templ.total() * cn));
    }
  return out;
}

// Exactly the oracle for every channel count, odd and even template widths, non-square sizes,
// rows of places that fill no whole vector or more than one block of them, a template as large
// as the window, and extreme values; one prepared window serves several templates.
TEST(Matcher, SsdSearchEqualsTheDirectSum) {
  cv::RNG rng(7);
  const cv::Size windows[] = {{33, 33}, {12, 9}, {70, 41}, {5, 5}, {99, 63}};
  const cv::Size templs[] = {{11, 11}, {4, 3}, {7, 12}, {5, 5}, {63, 63}};
  for (int cn = 1; cn <= 4; ++cn)
    for (size_t i = 0; i < std::size(windows); ++i) {
      cv::Mat window(windows[i], CV_8UC(cn)), ours;
      rng.fill(window, cv::RNG::UNIFORM, 0, 256);
      if (i == 3) window.setTo(cv::Scalar::all(255));
      SsdSearch search;
      search.prepare(window, templs[i]);
      for (int k = 0; k < 3; ++k) {
        cv::Mat templ(templs[i], CV_8UC(cn));
        rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
        if (i == 3 && k == 0) templ.setTo(cv::Scalar::all(0));
        search.surface(templ, ours);
        const cv::Mat oracle = bruteForceSsd(window, templ);
        ASSERT_EQ(ours.size(), oracle.size());
        EXPECT_EQ(cv::norm(ours, oracle, cv::NORM_INF), 0.0)
            << cn << " channels, window " << windows[i] << ", template " << templs[i];
      }
    }
}

// The allocation-free sampler gives what cv::resize gives on the border-replicated square
// (area when shrinking, bilinear when enlarging), at integer and fractional scales.
TEST(Matcher, SquareSamplerEqualsOpenCvResize) {
  const cv::Mat img = texture({90, 70}, 5);
  SquareSampler sampler;
  struct Case {
    cv::Rect square;
    int size;
  };
  for (const Case& c : {Case{{10, 12, 33, 33}, 33}, Case{{5, 5, 66, 66}, 33},
                        Case{{3, 7, 50, 50}, 33}, Case{{20, 20, 47, 47}, 11},
                        Case{{30, 30, 7, 7}, 33}, Case{{40, 20, 20, 20}, 33},
                        Case{{-15, -9, 40, 40}, 33}, Case{{70, 50, 41, 41}, 11},
                        Case{{200, 200, 30, 30}, 11}}) {
    const cv::Rect inside = c.square & cv::Rect(0, 0, img.cols, img.rows);
    cv::Mat padded, expected, ours;
    if (inside.empty()) {
      const cv::Point near(std::clamp(c.square.x, 0, img.cols - 1),
                           std::clamp(c.square.y, 0, img.rows - 1));
      padded = cv::Mat(c.square.size(), img.type(), cv::Scalar(img.at<cv::Vec3b>(near)));
    } else {
      cv::copyMakeBorder(img(inside), padded, inside.y - c.square.y,
                         c.square.br().y - inside.br().y, inside.x - c.square.x,
                         c.square.br().x - inside.br().x, cv::BORDER_REPLICATE);
    }
    const bool shrink = c.square.width > c.size;
    cv::resize(padded, expected, {c.size, c.size}, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
    sampler.sample(img, c.square, c.size, ours);
    ASSERT_EQ(ours.size(), expected.size());
    ASSERT_EQ(ours.type(), expected.type());
    double worst;
    cv::Mat diff;
    cv::absdiff(ours, expected, diff);
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 1.0) << c.square << " -> " << c.size;  // OpenCV rounds in fixed point
  }
}

// The scaled picture's bilinear sampler gives what cv::resize's INTER_LINEAR gives on the
// whole picture, in every channel count (each channel different), shrinking (at 0.5 too,
// where cv::resize averages 2 x 2) and enlarging, on planes one pixel wide or high; a region
// of it is that region of the whole, wherever it lies, and past the picture the border
// repeats (the frame conversion samples only what a tracker reads, and 4:2:0 chroma regions
// can end a pixel past their plane).
TEST(Matcher, BilinearSamplerEqualsOpenCvResizeOfTheWhole) {
  const cv::Mat colour = texture({96, 70}, 6);
  cv::Mat one, two, four;
  cv::extractChannel(colour, one, 1);
  const cv::Mat pair[] = {one, 255 - one};
  cv::merge(pair, 2, two);
  std::vector<cv::Mat> planes;
  cv::split(colour, planes);
  planes.push_back(255 - planes[0]);
  cv::merge(planes, four);
  BilinearSampler sampler;
  auto check = [&](const cv::Mat& img, cv::Size size) {
    cv::Mat whole;
    cv::resize(img, whole, size, 0, 0, cv::INTER_LINEAR);
    const double sx = double(size.width) / img.cols, sy = double(size.height) / img.rows;
    for (const cv::Rect& region :
         {cv::Rect({0, 0}, size), cv::Rect(size.width / 3, size.height / 4, (size.width + 1) / 2, (size.height + 2) / 3),
          cv::Rect(size.width - 1, size.height - 1, 1, 1)}) {
      cv::Mat ours(region.size(), img.type());
      sampler.sample(img, region, sx, sy, ours);
      cv::Mat diff;
      cv::absdiff(ours, whole(region), diff);
      double worst;
      cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
      EXPECT_LE(worst, 1.0) << img.channels() << " channels, " << img.size() << " -> " << size
                            << ", " << region;
    }
  };
  for (const cv::Mat& img : {one, two, colour, four})
    for (cv::Size size : {cv::Size(41, 29), cv::Size(48, 35), cv::Size(60, 45), cv::Size(150, 110),
                          cv::Size(13, 9)})
      check(img, size);
  check(one.col(7).clone(), {1, 40});
  check(one.col(7).clone(), {1, 100});
  check(colour.row(9).clone(), {40, 1});
  check(four.row(9).clone(), {150, 1});
  // Past the picture's right and bottom edges: the plane's last column and row again.
  cv::Mat past(3, 3, one.type());
  sampler.sample(one, cv::Rect(48, 35, 3, 3), 0.5, 0.5, past);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(past.at<uchar>(y, x), one.at<uchar>(69, 95)) << x << "," << y;
}

TEST(Delaunay, LinksOfKnownPointSets) {
  // A square and its centre: 4 sides and 4 spokes, no diagonal.
  auto links = delaunayLinks({{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 5}});
  EXPECT_EQ(links.size(), 8u);
  for (int corner = 0; corner < 4; ++corner)
    EXPECT_NE(std::find(links.begin(), links.end(), std::make_pair(corner, 4)), links.end());
  // A rectangle alone: 4 sides and one diagonal.
  EXPECT_EQ(delaunayLinks({{0, 0}, {20, 0}, {20, 10}, {0, 10}}).size(), 5u);
  EXPECT_EQ(delaunayLinks({{0, 0}, {3, 4}}).size(), 1u);
  EXPECT_TRUE(delaunayLinks({{1, 1}}).empty());
}

class Layouts : public ::testing::TestWithParam<Layout> {};

TEST_P(Layouts, OnATexturedPatch) {
  cv::Mat frame(200, 200, CV_8UC3, cv::Scalar(90, 90, 90));
  texture({100, 80}, 7).copyTo(frame(cv::Rect(50, 60, 100, 80)));
  // Blobs of several sizes, for the scale-space detector.
  cv::circle(frame, {75, 85}, 12, cv::Scalar(250, 250, 250), cv::FILLED);
  cv::circle(frame, {120, 110}, 5, cv::Scalar(10, 10, 10), cv::FILLED);
  cv::circle(frame, {130, 80}, 3, cv::Scalar(250, 20, 20), cv::FILLED);
  const cv::Rect2d box(50, 60, 100, 80);
  const LayoutResult r = makeLayout(frame, box, GetParam(), LayoutParams());
  ASSERT_GE(r.points.size(), 3u);
  for (const auto& p : r.points) {
    EXPECT_TRUE(box.contains(p.at));
    EXPECT_GT(p.side, 0.f);
  }
  EXPECT_FALSE(r.links.empty());
  for (const auto& [a, b] : r.links) {
    EXPECT_LT(a, int(r.points.size()));
    EXPECT_LT(b, int(r.points.size()));
    EXPECT_NE(a, b);
  }
  if (GetParam() == Layout::SimpleGrid || GetParam() == Layout::RigidGrid) {
    // Side 16 (20% of 80), cell 8: 11 x 9 grid.
    ASSERT_EQ(r.points.size(), 99u);
    const size_t four = 10 * 9 + 11 * 8, diagonals = 2 * 10 * 8;
    EXPECT_EQ(r.links.size(), GetParam() == Layout::SimpleGrid ? four : four + diagonals);
  }
  if (GetParam() == Layout::Salient) {  // sized by scale: not all the same
    float lo = 1e9f, hi = 0.f;
    for (const auto& p : r.points) {
      lo = std::min(lo, p.side);
      hi = std::max(hi, p.side);
    }
    EXPECT_LT(lo, hi);
  }
}

TEST_P(Layouts, FlatPatchesAreRejected) {
  cv::Mat frame(200, 200, CV_8UC3, cv::Scalar(90, 90, 90));
  texture({50, 80}, 7).copyTo(frame(cv::Rect(50, 60, 50, 80)));  // left half textured
  const LayoutResult r = makeLayout(frame, cv::Rect2d(50, 60, 100, 80), GetParam(),
                                    LayoutParams());
  ASSERT_FALSE(r.points.empty());
  for (const auto& p : r.points) EXPECT_LT(p.at.x, 100 + p.side / 2) << "on the flat half";
}

INSTANTIATE_TEST_SUITE_P(All, Layouts,
                         ::testing::Values(Layout::SimpleGrid, Layout::RigidGrid,
                                           Layout::DelaunayGrid, Layout::Klt, Layout::Salient));

// The root (particle 0) covers the box, is linked to every other particle, and its motion
// carries them: an object jumping back and forth by more than a part's search reach (so
// neither the parts' windows nor their inertia find it) is followed with a root only.
TEST(RagdollTracker, RootLeadsThePartsThroughJumps) {
  const cv::Mat background = texture({320, 240}, 11), object = texture({60, 60}, 12);
  auto frame = [&](int t, cv::Mat& f) {
    background.copyTo(f);
    const cv::Rect2d box(130 + (t % 2 ? 16 : 0), 90, 60, 60);
    object.copyTo(f(cv::Rect(box)));
    return box;
  };
  RagdollParams p;
  p.layout = Layout::DelaunayGrid;
  p.layout_params.particle_fraction = 0.2;
  cv::Mat f;
  const cv::Rect2d first = frame(0, f);
  RagdollTracker rooted(p);
  rooted.init(f, first);
  ASSERT_GT(rooted.body().particles.size(), 3u);
  EXPECT_NEAR(rooted.body().particles[0].x.x(), 160.0, 1e-9);
  EXPECT_NEAR(rooted.body().particles[0].x.y(), 120.0, 1e-9);
  size_t star = 0;
  for (const auto& l : rooted.body().links) star += l.p == 0;
  EXPECT_EQ(star, rooted.body().particles.size() - 1) << "linked to every other particle";
  p.root = false;
  RagdollTracker alone(p);
  alone.init(f, first);
  std::vector<Vec2> start;
  for (const auto& q : rooted.body().particles) start.push_back(q.x);
  int with = 0, parts_on = 0, without = 0;
  for (int t = 1; t < 40; ++t) {
    const cv::Rect2d box = frame(t, f);
    const cv::Point2d c = (box.tl() + box.br()) * 0.5;
    with += cv::norm(rooted.update(f).centre - c) < 4.0;
    without += cv::norm(alone.update(f).centre - c) < 4.0;
    // The object moves rigidly: each part belongs where it started, shifted with the box.
    const Vec2 moved(box.x - first.x, box.y - first.y);
    double error = 0.0;
    for (size_t i = 1; i < start.size(); ++i)
      error += (rooted.body().particles[i].x - (start[i] + moved)).norm();
    parts_on += error / double(start.size() - 1) < 2.0;
  }
  EXPECT_GE(with, 37) << "the root follows every jump";
  EXPECT_GE(parts_on, 37) << "and carries the parts with it";
  EXPECT_LT(without, 30) << "the test must need the root";
}

// An object that moves fast and turns back (a bouncing ball, a jumping deer): at the turn the
// root's motion carries its window a whole step past the object, as far again as the step the
// object took back. Its last place, searched too, has the object; the default ragdoll follows
// every turn. (Without that second window it was on the object on 4 of the 32 frames.)
TEST(RagdollTracker, AFastObjectThatTurnsBackIsFollowed) {
  // A faint background: the filter, which learns the object's context too, would otherwise
  // hold on to the background it learnt around the object's first place.
  const cv::Mat background = texture({480, 200}, 31) * 0.25 + cv::Scalar::all(96);
  const cv::Mat object = texture({60, 60}, 32);
  constexpr int kStep = 60;  // pixels a frame: the object's width
  auto frame = [&](int t, cv::Mat& f) {
    background.copyTo(f);
    const int leg = t % 8, x = 40 + kStep * (leg <= 4 ? leg : 8 - leg);  // 0 1 2 3 4 3 2 1
    const cv::Rect box(x, 70, 60, 60);
    object.copyTo(f(box));
    return cv::Point2d(x + 30, 100);
  };
  // A second tracker sees only what it declares it reads (the element converts no more):
  // noise everywhere else. (CorrelationVisual.ATurnedObjectIsFoundWithinTheRegionOfItsLastPlace
  // has a step too long for this one to follow, where the last place's region is needed.)
  RagdollTracker tracker{RagdollParams()}, masked{RagdollParams()};
  cv::Mat f, noisy(background.size(), background.type());
  frame(0, f);
  tracker.init(f, cv::Rect2d(40, 70, 60, 60));
  masked.init(f, cv::Rect2d(40, 70, 60, 60));
  int on = 0, frames = 0;
  for (int t = 1; t < 33; ++t, ++frames) {
    const cv::Point2d centre = frame(t, f);
    cv::RNG(unsigned(t)).fill(noisy, cv::RNG::UNIFORM, 0, 255);
    const cv::Rect region = masked.readRegion(f.size());
    f(region).copyTo(noisy(region));
    const Estimate e = tracker.update(f);
    on += cv::norm(e.centre - centre) < 8.0;
    ASSERT_EQ(masked.update(noisy).centre, e.centre) << "frame " << t;
  }
  EXPECT_GE(on, frames - 1) << "on the object through four turns each way";
}

// The partner swarm: a ragdoll that cannot search (its windows are its patches) sees the
// object slide off its particles; the swarm follows it and, being the surer of the two,
// brings the ragdoll along. Without the swarm the ragdoll stays behind.
TEST(Distractors, ARememberedLookAlikeLosesToTheObject) {
  // A window with the object, seen darker than its view, and a look-alike that happens to be
  // nearer the view: brighter, but otherwise the object itself.
  const cv::Mat view = texture({11, 11}, 31);
  cv::Mat window = texture({33, 33}, 32);
  cv::Mat object = view - cv::Scalar::all(30), alike = view + cv::Scalar::all(20);
  object.copyTo(window(cv::Rect(3, 4, 11, 11)));
  alike.copyTo(window(cv::Rect(19, 18, 11, 11)));
  SearchWindow w;
  w.pixels = window;
  cv::Mat surface;
  const Match plain = matchTemplate(w, view, surface);
  EXPECT_NEAR(plain.at.x, 24.5, 0.6) << "by likeness alone the look-alike wins";
  EXPECT_NEAR(plain.at.y, 23.5, 0.6);

  Distractors none(0), remembered(4);
  SquareSampler sampler;
  Match met;
  met.at2 = {24.5, 23.5};  // where it came second once
  none.add(window, met, 11, 11, sampler);
  remembered.add(window, met, 11, 11, sampler);
  EXPECT_TRUE(none.empty()) << "no memory without capacity";
  ASSERT_EQ(remembered.size(), 1u);
  size_t view_index = 9;
  double worst = 0;
  const Match m = remembered.search(w, {surface}, view.size(), &view_index, &worst);
  // (Within half a window pixel: the place is refined between pixels.)
  EXPECT_NEAR(m.at.x, 8.5, 0.5) << "against the look-alike it met, the object wins";
  EXPECT_NEAR(m.at.y, 9.5, 0.5);
  EXPECT_EQ(view_index, 0u);
  EXPECT_NEAR(m.m1, 900.0, 50.0) << "m1 is still the likeness to the view (30 levels off)";
  EXPECT_DOUBLE_EQ(worst, m.m1);
  // A second place for the context rule, and not the known look-alike: that one is marked.
  ASSERT_GE(m.at2.x, 0.0);
  EXPECT_GT(cv::norm(m.at2 - cv::Point2d(24.5, 23.5)), 2.0);
  for (int k = 0; k < 6; ++k) remembered.add(window, met, 11, 11, sampler);
  EXPECT_EQ(remembered.size(), 4u) << "the oldest are replaced when full";
}

// The relative search with nothing remembered, and the colours' say in it.
TEST(Distractors, ColoursTipTheBalance) {
  const cv::Mat view = texture({11, 11}, 33);
  cv::Mat window = texture({33, 33}, 34);
  cv::Mat(view - cv::Scalar::all(20)).copyTo(window(cv::Rect(3, 4, 11, 11)));   // the object
  cv::Mat(view + cv::Scalar::all(15)).copyTo(window(cv::Rect(19, 18, 11, 11)));  // nearer
  SearchWindow w;
  w.pixels = window;
  cv::Mat surface;
  ssdSurface(window, view, surface);
  // Object-like colours at the object's place only.
  cv::Mat colour(surface.size(), CV_32F, cv::Scalar(0.2));
  colour.at<float>(4, 3) = 0.9f;
  Distractors none(0);
  size_t view_index = 9;
  double worst = 0;
  const Match plain = none.search(w, {surface}, view.size(), &view_index, &worst);
  EXPECT_NEAR(plain.at.x, 24.5, 0.5) << "nothing remembered: the nearest place";
  EXPECT_NEAR(plain.at.y, 23.5, 0.5);
  const Match coloured = none.search(w, {surface}, view.size(), &view_index, &worst, &colour, 0.3);
  EXPECT_NEAR(coloured.at.x, 8.5, 0.5) << "with the colours, the object";
  EXPECT_NEAR(coloured.at.y, 9.5, 0.5);
  EXPECT_NEAR(coloured.m1, 400.0, 30.0) << "m1 is still the likeness to the view";
}

// The relative search places the object between window pixels, as a plain match does: a
// window pixel is 3 frame pixels here, and the object's centre falls half-way between two.
TEST(Distractors, PlacesTheObjectBetweenPixels) {
  cv::Mat img = texture({120, 120}, 3);
  cv::GaussianBlur(img, img, {0, 0}, 4.0);  // smooth at the window's resolution
  cv::Mat view;
  samplePatch(img, {60.0, 50.0}, 33, 11, view);
  SearchWindow w;
  w.extract(img, {55.0, 54.0}, 33, 11, 3);
  cv::Mat surface;
  ssdSurface(w.pixels, view, surface);
  cv::Point at;
  cv::minMaxLoc(surface, nullptr, nullptr, &at);
  const cv::Point2d whole = w.toFrame(at, view.size());
  ASSERT_GT(cv::norm(whole - cv::Point2d(60.0, 50.0)), 1.4) << "the whole pixel is 1.5 px off";
  Distractors none(0);
  size_t view_index = 9;
  double worst = 0;
  const Match m = none.search(w, {surface}, view.size(), &view_index, &worst);
  EXPECT_NEAR(m.at.x, 60.0, 0.5);
  EXPECT_NEAR(m.at.y, 50.0, 0.5);
}

// A grid ragdoll with its root and without the partner swarm: what the root does shows.
// A root with the thesis' templates (its distractors and colours are the SSD search's).
static RagdollParams rootOnly() {
  RagdollParams p;
  p.visual = VisualProcess::Ssd;
  p.layout = Layout::DelaunayGrid;
  p.partner_swarm = false;
  return p;
}

// The largest centre error over frames 1..9 of a still object in `box`, drawn by `frame`.
static double largestError(const RagdollParams& p,
                           const std::function<void(int, cv::Mat&)>& frame,
                           const cv::Rect& box) {
  RagdollTracker t(p);
  cv::Mat f;
  frame(0, f);
  t.init(f, box);
  const cv::Point2d centre = (cv::Point2d(box.tl()) + cv::Point2d(box.br())) * 0.5;
  double error = 0.0;
  for (int i = 1; i < 10; ++i) {
    frame(i, f);
    error = std::max(error, cv::norm(t.update(f).centre - centre));
  }
  return error;
}

TEST(RagdollTracker, RootIsNotFooledByALookAlikeItMet) {
  // A look-alike (the object, brighter) stands beside the object from the first frame; then
  // the object darkens, and by likeness alone the look-alike is nearer its first view.
  // Coarse textures: the root sees a 40-pixel object through an 11-pixel template.
  auto coarse = [](cv::Size size, cv::Size cells, unsigned seed) {
    cv::Mat small(cells, CV_8UC3), big;
    cv::RNG(seed).fill(small, cv::RNG::UNIFORM, 30, 225);
    cv::resize(small, big, size, 0, 0, cv::INTER_LINEAR);
    return big;
  };
  const cv::Mat background = coarse({320, 240}, {64, 48}, 41), object = coarse({40, 40}, {8, 8}, 42);
  const cv::Rect box(140, 100, 40, 40), beside(180, 100, 40, 40);
  auto frame = [&](int t, cv::Mat& f) {
    background.copyTo(f);
    cv::Mat seen = t == 0 ? object.clone() : cv::Mat(object - cv::Scalar::all(30));
    seen.copyTo(f(box));
    cv::Mat(object + cv::Scalar::all(20)).copyTo(f(beside));
  };
  auto run = [&](int distractors) {
    RagdollParams p = rootOnly();
    p.distractors = distractors;
    return largestError(p, frame, box);
  };
  EXPECT_LT(run(4), 4.0) << "it remembered the look-alike and stays on the object";
  EXPECT_GT(run(0), 30.0) << "the test must need the distractors";
}

TEST(RagdollTracker, PeakConfidenceRunsFromALostPeakToATrackedOne) {
  EXPECT_DOUBLE_EQ(peakConfidence(0.0), 0.0);
  EXPECT_DOUBLE_EQ(peakConfidence(7.0), 0.0) << "Bolme's occluded level: nothing";
  EXPECT_DOUBLE_EQ(peakConfidence(8.0), 0.0);
  EXPECT_DOUBLE_EQ(peakConfidence(14.0), 0.5);
  EXPECT_DOUBLE_EQ(peakConfidence(20.0), 1.0);
  EXPECT_DOUBLE_EQ(peakConfidence(60.0), 1.0);
}

// Parts that each keep their own patch while the patches part: the ragdoll is stretched over
// something that no longer has the object's shape, and says so although every part still
// matches. Without the root and the partner swarm, which would hold the body together, the
// parts follow the two halves until the body gives up one of them.
TEST(RagdollTracker, ConfidenceFallsWhenItsPartsPullApart) {
  const cv::Mat background = texture({320, 240}, 21), object = texture({60, 60}, 22);
  auto frame = [&](int t, cv::Mat& f) {
    background.copyTo(f);
    const int apart = std::clamp(t - 10, 0, 30);  // from frame 10, 1 px a frame each way
    object(cv::Rect(0, 0, 30, 60)).copyTo(f(cv::Rect(130 - apart, 90, 30, 60)));
    object(cv::Rect(30, 0, 30, 60)).copyTo(f(cv::Rect(160 + apart, 90, 30, 60)));
  };
  RagdollParams p;
  p.layout = Layout::DelaunayGrid;
  p.layout_params.particle_fraction = 0.2;
  p.root = false;
  p.partner_swarm = false;
  RagdollTracker r(p);
  cv::Mat f;
  frame(0, f);
  r.init(f, cv::Rect2d(130, 90, 60, 60));
  int whole = 0;
  double most_strain = 0.0, least = 1.0;
  for (int t = 1; t < 40; ++t) {
    frame(t, f);
    const Estimate e = r.update(f);
    EXPECT_LE(e.confidence, partsAgreement(r.meanStrain())) << "frame " << t;
    if (t < 10) whole += e.confidence > 0.9;
    most_strain = std::max(most_strain, r.meanStrain());
    least = std::min(least, e.confidence);
  }
  EXPECT_EQ(whole, 9) << "a rigid object: confident";
  EXPECT_GT(most_strain, 0.15) << "the parts followed the halves";
  EXPECT_LT(least, 0.4) << "the stretched body doubts itself";
}

TEST(RagdollTracker, PartsAgreementFallsAsTheLinksStrain) {
  EXPECT_DOUBLE_EQ(partsAgreement(0.0), 1.0) << "the rest shape";
  EXPECT_DOUBLE_EQ(partsAgreement(0.12), 1.0) << "what a deforming object does";
  EXPECT_NEAR(partsAgreement(0.17), std::exp(-1.0), 1e-12);
  EXPECT_LT(partsAgreement(0.3), 0.05);
  for (double s = 0.0; s < 1.0; s += 0.01) EXPECT_GE(partsAgreement(s), partsAgreement(s + 0.01));
}

// The two trackers only correct each other when they see different places: more than half
// the box's diagonal apart (here 0.5 x 50 = 25 px), and then the clearly surer one leads.
TEST(RagdollTracker, PartnerMovesOnlyWhenApart) {
  const double reach = RagdollParams().partner_reach;
  auto estimate = [](double x, double confidence) {
    Estimate e;
    e.centre = {x, 100.0};
    e.box = cv::Rect2d(x - 20, 80, 40, 30);
    e.confidence = confidence;
    return e;
  };
  const Estimate ragdoll = estimate(100, 0.3);
  const Estimate sure = estimate(100, 0.9);
  EXPECT_EQ(partnerMove(ragdoll, estimate(120, 0.9), reach), PartnerMove::None) << "20 px apart";
  EXPECT_EQ(partnerMove(ragdoll, estimate(130, 0.9), reach), PartnerMove::SwarmMovesRagdoll);
  EXPECT_EQ(partnerMove(ragdoll, estimate(70, 0.5), reach), PartnerMove::None) << "not surer";
  EXPECT_EQ(partnerMove(sure, estimate(70, 0.5), reach), PartnerMove::RagdollMovesSwarm);
  EXPECT_EQ(partnerMove(sure, estimate(80, 0.1), reach), PartnerMove::None);
  EXPECT_EQ(partnerMove(ragdoll, estimate(120, 0.9), 0.0), PartnerMove::SwarmMovesRagdoll)
      << "reach 0: whenever one is clearly surer";
}

TEST(RagdollTracker, PartnerSwarmBringsItAlong) {
  SyntheticScene scene({320, 240}, {40, 40}, 7);
  auto run = [&](bool partner) {
    RagdollParams p;
    p.visual = VisualProcess::Ssd;  // a root that cannot follow alone (a correlation root can)
    p.partner_swarm = partner;
    p.search_factor = 1;
    RagdollTracker t(p);
    cv::Mat f;
    scene.render(0, f);
    t.init(f, scene.box(0));
    int inside = 0;
    for (int i = 1; i < 60; ++i) {
      scene.render(i, f);
      inside += scene.box(i).contains(t.update(f).centre);
    }
    return inside;
  };
  // (Measured: 46 of 59 frames with the swarm, 8 without.)
  EXPECT_GE(run(true), 40) << "on the object on two thirds of the frames or more";
  EXPECT_LT(run(false), 20) << "the test must need the swarm";
}

// The swarm moves the ragdoll only with its root's consent: the object falls in shadow (its
// structure stays, none of its exact colours) while a patch of its colours without its
// structure (its pixels shuffled) sits beside it. The colour-hunting swarm goes to the patch,
// surer than the ragdoll, whose colour views match less; the root's first-frame filter answers
// better on the object than on the patch, so the ragdoll stays. (Checked: without the consent
// it jumps onto the patch at frame 12 and stays there.)
TEST(RagdollTracker, TheSwarmNeedsTheRootsConsentToMoveIt) {
  const cv::Mat background = texture({320, 240}, 41).mul(cv::Scalar(0.6, 1.0, 0.3));
  const cv::Mat object = texture({40, 40}, 42).mul(cv::Scalar(0.3, 0.3, 1.0));
  const cv::Mat shadow = object * 0.5;
  cv::Mat shuffled = object.clone().reshape(3, 1);  // its colours, not its structure
  cv::randShuffle(shuffled, 1.0, nullptr);
  shuffled = shuffled.reshape(3, 40);
  const cv::Rect at(60, 100, 40, 40), beside(110, 100, 40, 40);
  RagdollTracker t;
  cv::Mat f;
  int stayed = 0, frames = 0;
  for (int i = 0; i < 40; ++i) {
    background.copyTo(f);
    (i < 5 ? object : shadow).copyTo(f(at));
    if (i >= 5) shuffled.copyTo(f(beside));
    if (i == 0) {
      t.init(f, cv::Rect2d(at));
      continue;
    }
    const Estimate e = t.update(f);
    if (i >= 5) {
      ++frames;
      stayed += cv::Rect2d(at).contains(e.centre);
    }
  }
  EXPECT_EQ(stayed, frames) << "on the object on every frame";
}

// When the swarm moves the ragdoll near the frame's edge, no particle is left outside it.
TEST(RagdollTracker, PartnerMovesKeepParticlesInside) {
  // Colours the swarm can tell apart: reddish object, greenish background.
  const cv::Mat background = texture({200, 150}, 31).mul(cv::Scalar(0.6, 1.0, 0.3));
  const cv::Mat object = texture({40, 40}, 32).mul(cv::Scalar(0.3, 0.3, 1.0));
  RagdollParams p;
  p.search_factor = 1;  // blind: only the swarm moves it
  RagdollTracker t(p);
  cv::Mat f;
  int moved_near_edge = 0;
  for (int i = 0; i < 40; ++i) {
    background.copyTo(f);
    const int x = std::max(-25, 60 - 3 * i);  // runs partly out of the picture, stays there
    const cv::Rect drawn = cv::Rect(x, 50, 40, 40) & cv::Rect(0, 0, f.cols, f.rows);
    object(drawn - cv::Point(x, 50)).copyTo(f(drawn));
    if (i == 0) {
      t.init(f, cv::Rect2d(60, 50, 40, 40));
      continue;
    }
    const double before = t.body().particles[0].x.x();
    t.update(f);
    moved_near_edge += before - t.body().particles[0].x.x() > 2.0 && x < 0;
    for (const auto& q : t.body().particles) {
      ASSERT_GE(q.x.x(), 0.0) << "frame " << i;
      ASSERT_GE(q.x.y(), 0.0) << "frame " << i;
      ASSERT_LE(q.x.x(), f.cols - 1.0) << "frame " << i;
      ASSERT_LE(q.x.y(), f.rows - 1.0) << "frame " << i;
    }
  }
  EXPECT_GT(moved_near_edge, 0) << "the swarm must have moved it near the edge";
}

// The end-to-end criterion: a deforming object, partly occluded for a while; the centre stays
// inside it and the ragdoll gets its shape back afterwards.
class RagdollEndToEnd : public ::testing::TestWithParam<Layout> {};

TEST_P(RagdollEndToEnd, DeformationAndOcclusion) {
  SyntheticScene scene({320, 240}, {60, 60}, 4);
  scene.setDeformation(0.15);
  scene.occlude(100, 140, 0.4);
  RagdollParams p;
  p.layout = GetParam();
  RagdollTracker t(p);
  cv::Mat f;
  scene.render(0, f);
  t.init(f, scene.box(0));
  int inside = 0;
  const int frames = 252;  // ends where the deformation is back to zero (sin(0.05 t) = 0)
  double strain_during = 0.0;
  std::vector<double> last;  // the strain of the last 10 frames, where the deformation is small
  for (int i = 1; i < frames; ++i) {
    scene.render(i, f);
    const Estimate e = t.update(f);
    inside += scene.box(i).contains(e.centre);
    if (i >= 100 && i < 140) strain_during = std::max(strain_during, t.meanStrain());
    if (i >= frames - 10) last.push_back(t.meanStrain());
  }
  EXPECT_GE(inside, 0.95 * (frames - 1));
  // Their median: one frame's strain jumps by 0.05 when a particle's match hops a pixel.
  // (Measured: 0.08 on the Delaunay grid, 0.04 salient; without relaxation 1.28 / 0.61, with
  // one pass 0.16 on the grid; without the occlusion 0.02 and less.)
  std::sort(last.begin(), last.end());
  EXPECT_LT(last[last.size() / 2], 0.1) << "shape recovered (worst during occlusion: "
                                        << strain_during << ")";
}

// (KLT layouts put particles on the object's corners, which share their patch with the
// background: one stays off after this occlusion, mean strain about 0.1.)
INSTANTIATE_TEST_SUITE_P(Layouts, RagdollEndToEnd,
                         ::testing::Values(Layout::DelaunayGrid, Layout::Salient));

// The particles' visual processes run in parallel and share nothing: one thread or two give
// the same ragdoll, frame after frame. (Under ThreadSanitizer the two threads are the test
// pool of thread_pool_backend.h, and TSan checks that they share nothing.)
TEST(Parallel, SameResultOnOneAndTwoThreads) {
  SyntheticScene scene({320, 240}, {60, 60}, 4);
  std::vector<cv::Mat> frames(60);
  for (size_t i = 0; i < frames.size(); ++i) scene.render(int(i), frames[i]);
  auto run = [&](int threads) {
    cv::setNumThreads(threads);
    RagdollParams p;
    p.layout = Layout::DelaunayGrid;
    RagdollTracker t(p);
    t.init(frames[0], scene.box(0));
    std::vector<cv::Point2d> out;
    for (size_t i = 1; i < frames.size(); ++i) {
      t.update(frames[i]);
      for (const auto& q : t.body().particles) out.emplace_back(q.x.x(), q.x.y());
    }
    return out;
  };
  const auto one = run(1), two = run(2);
  cv::setNumThreads(-1);
  ASSERT_EQ(one.size(), two.size());
  ASSERT_GT(one.size(), 59u * 10);
  for (size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << i;
}

TEST(RagdollTracker, RootPrefersTheObjectsColours) {
  // The object is bluish (blue 16 levels above grey, red 16 below), its look-alike beside it
  // and the background are the same textures reddish: every pixel's blue and red fall one
  // colour bin apart the other way. Then the object darkens by 30 levels, and by its views
  // alone (no distractors) the look-alike is nearer its first view. Its colours are not.
  auto tinted = [](cv::Size size, cv::Size cells, unsigned seed, int blue_over_red) {
    cv::Mat small(cells, CV_8U), grey;
    cv::RNG(seed).fill(small, cv::RNG::UNIFORM, 50, 200);
    cv::resize(small, grey, size, 0, 0, cv::INTER_LINEAR);
    cv::Mat channels[] = {grey + blue_over_red / 2, grey, grey - blue_over_red / 2}, out;
    cv::merge(channels, 3, out);
    return out;
  };
  const cv::Mat background = tinted({320, 240}, {64, 48}, 61, -32);
  const cv::Mat object = tinted({40, 40}, {8, 8}, 62, 32);
  const cv::Mat alike = tinted({40, 40}, {8, 8}, 62, -32);
  const cv::Rect box(140, 100, 40, 40), beside(180, 100, 40, 40);
  auto frame = [&](int t, cv::Mat& f) {
    background.copyTo(f);
    (t == 0 ? object : cv::Mat(object - cv::Scalar::all(30))).copyTo(f(box));
    alike.copyTo(f(beside));
  };
  auto run = [&](double colour_weight) {
    RagdollParams p = rootOnly();
    p.distractors = 0;
    p.colour_weight = colour_weight;
    return largestError(p, frame, box);
  };
  // (Measured: 0.26 px with the default weight, 40 px without colours.)
  EXPECT_LT(run(RagdollParams().colour_weight), 4.0) << "the default weighs colours enough";
  EXPECT_GT(run(0.0), 30.0) << "the test must need the colours";
}
