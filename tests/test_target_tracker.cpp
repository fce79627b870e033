// The core's TargetTracker (issue 40): the reported confidence is the one formula of
// target_tracker.h, the policy decides the hold, a starved track is lost, and after a flush the
// tracker is not stepped until its first look confirms the target or finds it.
#include <gtest/gtest.h>

#include <memory>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "swarmtrack/geometry.h"
#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/swarm_tracker.h"
#include "swarmtrack/target_tracker.h"
#include "synthetic_scene.h"

using namespace swarmtrack;

namespace {


template <class Core, class Params>
TargetTracker targetOf(const Params& params) {
  TargetTracker target;
  target.build(std::make_unique<Core>(params), targetPolicy(params));
  target.setThresholds(0.25, 0.4);
  return target;
}

SwarmParams unheldSwarm() {
  SwarmParams p;
  p.hold_look = false;
  return p;
}

}  // namespace

// The swarm's reported confidence is half its own and half its look's evidence at its box; the
// ragdoll's is its own. The box is the tracker's where the policy does not hold it.
TEST(TargetTracker, ReportsTheDocumentedConfidence) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    cv::Mat f0, f1;
    scene.render(0, f0);
    scene.render(1, f1);
    const cv::Rect2d box = scene.box(0);

    TargetTracker swarm = targetOf<SwarmTracker>(unheldSwarm());
    SwarmTracker bare(unheldSwarm());
    FirstLook look;
    swarm.start(f0, box);
    bare.init(f0, box);
    look.learn(f0, box);
    const std::optional<Estimate> e = swarm.step(f1, box, false, false);
    ASSERT_TRUE(e);
    const Estimate own = bare.update(f1);
    EXPECT_EQ(e->box, own.box) << "not held: the swarm's own box";
    EXPECT_NEAR(e->confidence, 0.5 * own.confidence + 0.5 * look.evidence(f1, own.box), 1e-12)
        << "seed " << seed;

    TargetTracker ragdoll = targetOf<RagdollTracker>(RagdollParams());
    RagdollTracker bare_ragdoll;
    ragdoll.start(f0, box);
    bare_ragdoll.init(f0, box);
    const std::optional<Estimate> r = ragdoll.step(f1, box, false, false);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->confidence, bare_ragdoll.update(f1).confidence) << "seed " << seed;
  }
}

// Held (the swarm's default), the box is moved onto the first look: within a pixel or two of
// the object, where the free swarm's centroid wanders several pixels off it.
TEST(TargetTracker, HoldsTheSwarmWhereItsPolicySays) {
  double held = 0.0, free = 0.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const SyntheticScene scene({320, 240}, {40, 40}, seed);
    std::vector<cv::Mat> frames(100);
    for (size_t i = 0; i < frames.size(); ++i) scene.render(int(i), frames[i]);
    for (const bool hold : {true, false}) {
      SwarmParams params;
      params.hold_look = hold;
      TargetTracker target = targetOf<SwarmTracker>(params);
      target.start(frames[0], scene.box(0));
      double& error = hold ? held : free;  // the centre's mean distance to the object's
      for (int i = 1; i < 100; ++i)
        error += cv::norm(target.step(frames[size_t(i)], scene.box(i), false, false)->centre -
                          centreOf(scene.box(i))) / 396;
    }
  }
  EXPECT_LE(held, 2.0);
  EXPECT_LT(held, 0.5 * free) << "held " << held << " px, free " << free << " px";
}

// A policy given while running applies from the next step: a held swarm told not to hold
// follows exactly as one that never held.
TEST(TargetTracker, TakesANewPolicyWhileRunning) {
  const SyntheticScene scene({320, 240}, {40, 40}, 2);
  TargetTracker never = targetOf<SwarmTracker>(unheldSwarm());
  TargetTracker told = targetOf<SwarmTracker>(SwarmParams());
  cv::Mat f;
  scene.render(0, f);
  never.start(f, scene.box(0));
  told.start(f, scene.box(0));
  told.setPolicy(targetPolicy(unheldSwarm()));
  for (int i = 1; i < 30; ++i) {
    scene.render(i, f);
    const Estimate a = *never.step(f, scene.box(i), false, false);
    const Estimate b = *told.step(f, scene.box(i), false, false);
    ASSERT_EQ(a.box, b.box) << "frame " << i;
    ASSERT_EQ(a.confidence, b.confidence) << "frame " << i;
  }
}

// A track no detection supports any more is reported lost, however sure its tracker is.
TEST(TargetTracker, AStarvedTrackIsLost) {
  SyntheticScene scene({320, 240}, {40, 40}, 2);
  TargetTracker target = targetOf<RagdollTracker>(RagdollParams());
  cv::Mat f;
  scene.render(0, f);
  target.start(f, scene.box(0));
  scene.render(1, f);
  const std::optional<Estimate> e = target.step(f, scene.box(0), false, true);
  ASSERT_TRUE(e);
  EXPECT_GT(e->confidence, 0.5);
  EXPECT_TRUE(e->lost);
}

// How well a detection looks like the target: its first look's answer, high on the object
// and low beside it; -1 before the target has a look.
TEST(TargetTracker, LikenessIsTheFirstLooksAnswer) {
  SyntheticScene scene({320, 240}, {40, 40}, 3);
  TargetTracker target = targetOf<SwarmTracker>(SwarmParams());
  cv::Mat f;
  scene.render(0, f);
  EXPECT_EQ(target.likeness(f, scene.box(0)), -1.0);
  target.start(f, scene.box(0));
  scene.render(5, f);
  const cv::Rect2d on = scene.box(5);
  EXPECT_GE(target.likeness(f, on), 0.8);
  EXPECT_LE(target.likeness(f, on + cv::Point2d(on.x > 160 ? -60 : 60, 0)), 0.2);
}

// After a flush the tracker is not stepped while its look sees nothing where the target was
// (the object hidden), and the search runs even with re-acquisition off; once the object is
// back, the look confirms or finds it and the track goes on, on the object.
TEST(TargetTracker, AfterAFlushWaitsForTheLook) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SyntheticScene scene({320, 240}, {40, 40}, seed);
    scene.hide(20, 30);
    TargetTracker target = targetOf<RagdollTracker>(RagdollParams());
    cv::Mat f;
    scene.render(0, f);
    target.start(f, scene.box(0));
    cv::Rect2d box = scene.box(0);
    for (int i = 1; i < 20; ++i) {
      scene.render(i, f);
      box = target.step(f, box, false, false)->box;
    }
    const cv::Rect own = target.readRegion(f.size());
    EXPECT_TRUE(target.planSearch(f.size(), own, box, false).empty())
        << "re-acquisition off: no search";
    target.flush();
    EXPECT_TRUE(target.resuming());
    for (int i = 20; i < 30; ++i) {
      // The sweep starts once the look has failed to confirm the target where it was.
      if (i > 20) {
        EXPECT_FALSE(target.planSearch(f.size(), own, box, false).empty())
            << "a flush searches anyway";
      }
      scene.render(i, f);
      EXPECT_FALSE(target.step(f, box, false, false)) << "seed " << seed << ", frame " << i;
    }
    int back = -1;
    for (int i = 30; i < 150 && back < 0; ++i) {
      target.planSearch(f.size(), own, box, false);
      scene.render(i, f);
      if (target.step(f, box, false, false) || target.relocated()) back = i;
    }
    ASSERT_GE(back, 0) << "seed " << seed << ": never found again";
    EXPECT_FALSE(target.resuming());
    std::optional<Estimate> e;
    for (int i = back + 1; i < back + 6; ++i) {
      scene.render(i, f);
      e = target.step(f, box, false, false);
      ASSERT_TRUE(e);
      box = e->box;
    }
    EXPECT_LE(cv::norm(e->centre - centreOf(scene.box(back + 5))), 6.0) << "seed " << seed;
  }
}

// Bars moving across at 2 px a frame, a flushing seek 40 frames on: along the bars every
// place answers the first look alike, and the search's first place in raster order put both
// elements' boxes on the frame's top edge. The find keeps the box where it was along them
// (aperture.h).
TEST(TargetTracker, AStripedTargetFoundAfterASeekStaysWhereItWasAlongItsStripes) {
  // Bars of random colours and widths (8 to 40 px), so that no other place across them looks
  // like the target; they wrap round the frame.
  std::vector<cv::Vec3b> column(320);
  cv::RNG rng(3);
  for (int x = 0; x < 320;) {
    const cv::Vec3b c(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    for (int end = std::min(320, x + rng.uniform(8, 41)); x < end; ++x) column[size_t(x)] = c;
  }
  auto bars = [&](int t, cv::Mat& f) {
    f.create(240, 320, CV_8UC3);
    for (int x = 0; x < 320; ++x) f.col(x).setTo(column[size_t((x + 320 - (2 * t) % 320) % 320)]);
  };
  const cv::Rect2d first(100, 60, 60, 60);
  for (const bool swarm : {true, false}) {
    SCOPED_TRACE(swarm ? "swarm" : "ragdoll");
    TargetTracker target = swarm ? targetOf<SwarmTracker>(SwarmParams())
                                 : targetOf<RagdollTracker>(RagdollParams());
    cv::Mat f;
    bars(0, f);
    target.start(f, first);
    cv::Rect2d box = first;
    for (int t = 1; t < 10; ++t) {
      bars(t, f);
      box = target.step(f, box, true, false)->box;
    }
    target.flush();
    int followed = 0;
    for (int t = 50; t < 80; ++t) {
      const cv::Rect own = target.readRegion(f.size());
      target.planSearch(f.size(), own, box, true);
      bars(t, f);
      if (const auto e = target.step(f, box, true, false)) {
        box = e->box;
        EXPECT_NEAR(box.y, first.y, 2.0) << "frame " << t;
        ++followed;
      }
    }
    // (Across them, an edge between two bars looks like another: where along x it resumes
    // depends on the element.)
    EXPECT_GE(followed, 25) << "found again";
  }
}

// A seek a few frames on, early in the stream (before any recent look): the target moved a
// third of its box or more while the stream jumped. Its looks find it near where it was on
// the first frame after the flush, and the track goes on from there; with the target gone,
// nothing near is taken for it.
TEST(TargetTracker, AfterAShortSeekTheTargetIsFoundNearItsBox) {
  for (const bool gone : {false, true}) {
    SCOPED_TRACE(gone ? "the target gone" : "the target a third of a box away");
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SyntheticScene scene({320, 240}, {40, 40}, seed);
      // Where the stream lands: the first frame with the object 13 px or more from frame 3's.
      int at = 4;
      while (cv::norm(centreOf(scene.box(at)) - centreOf(scene.box(3))) < 13.0) ++at;
      if (gone) scene.hide(at, 1 << 30);
      for (const bool ragdoll : {true, false}) {
        const char* which = ragdoll ? "ragdoll" : "swarm";
        TargetTracker target = ragdoll ? targetOf<RagdollTracker>(RagdollParams())
                                       : targetOf<SwarmTracker>(SwarmParams());
        cv::Mat f;
        scene.render(0, f);
        target.start(f, scene.box(0));
        cv::Rect2d box = scene.box(0);
        for (int i = 1; i <= 3; ++i) {
          scene.render(i, f);
          box = target.step(f, box, false, false)->box;
        }
        target.flush();
        const cv::Rect planned =
            target.planSearch(f.size(), target.readRegion(f.size()), box, false);
        EXPECT_EQ(planned & cv::Rect(scene.box(at)), cv::Rect(scene.box(at)))
            << which << " " << seed << ": the area searched holds the object";
        scene.render(at, f);
        EXPECT_FALSE(target.step(f, box, false, false)) << which << " " << seed;
        if (gone) {
          EXPECT_FALSE(target.relocated()) << which << " " << seed << ": nothing near it";
          continue;
        }
        ASSERT_TRUE(target.relocated()) << which << " " << seed << ": found near its box";
        std::optional<Estimate> e;
        for (int i = at + 1; i < at + 7; ++i) {
          scene.render(i, f);
          e = target.step(f, box, false, false);
          ASSERT_TRUE(e);
          box = e->box;
        }
        EXPECT_LE(cv::norm(e->centre - centreOf(scene.box(at + 6))), 6.0) << which << " " << seed;
      }
    }
  }
}

// A restart by a detection keeps the level the background set when the target was first
// seen, but for one restart in kLevelRefresh, which searches the frame for the best
// look-alike again: here a copy of the target that appeared after the first look.
TEST(TargetTracker, ARestartKeepsTheLookLevelButForOneInKLevelRefresh) {
  cv::RNG rng(7);
  cv::Mat patch(40, 40, CV_8UC3);
  rng.fill(patch, cv::RNG::UNIFORM, 0, 255);
  cv::Mat alone(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Rect box(40, 40, 40, 40), copy(220, 150, 40, 40);
  patch.copyTo(alone(box));
  cv::Mat twin = alone.clone();
  patch.copyTo(twin(copy));  // a look-alike the first frame did not have
  TargetTracker target = targetOf<RagdollTracker>(RagdollParams());
  target.start(alone, box);
  const double first = target.lookLevel();
  for (unsigned k = 1; k < TargetTracker::kLevelRefresh; ++k) {
    target.start(twin, box, true);
    ASSERT_EQ(target.lookLevel(), first) << "restart " << k << " keeps the level";
  }
  target.start(twin, box, true);
  EXPECT_GT(target.lookLevel(), first + 0.1) << "restart " << TargetTracker::kLevelRefresh
                                             << " sees the look-alike";
  target.start(twin, box);
  EXPECT_GT(target.lookLevel(), first + 0.1) << "a fresh start searches too";
}

// A target that no longer looks like its first frame (its texture fades into another over 40
// frames) is still known after a flush where it was, by the recent look taken while it was
// followed, so the track goes on at once; after a flush that leaves background at the box, it
// is not (the target moved on while the stream jumped).
TEST(TargetTracker, AfterAFlushTheRecentLookKnowsAChangedTarget) {
  cv::RNG rng(3);
  cv::Mat background(240, 320, CV_8UC3), first(40, 40, CV_8UC3), later(40, 40, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(background, background, cv::Size(0, 0), 2.0);
  rng.fill(first, cv::RNG::UNIFORM, 0, 255);
  rng.fill(later, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(first, first, cv::Size(0, 0), 1.0);
  cv::GaussianBlur(later, later, cv::Size(0, 0), 1.0);
  auto frame = [&](int t, cv::Point at, cv::Mat& f) {
    background.copyTo(f);
    const double a = 0.45 * std::min(1.0, t / 40.0);
    cv::Mat object;
    cv::addWeighted(first, 1.0 - a, later, a, 0.0, object);
    object.copyTo(f(cv::Rect(at, cv::Size(40, 40))));
    return cv::Rect2d(at.x, at.y, 40, 40);
  };
  auto path = [](int t) { return cv::Point(100 + t / 2, 90 + (t % 20) / 4); };
  for (const bool moved : {false, true}) {
    SCOPED_TRACE(moved ? "background at the box after the flush" : "the target where it was");
    TargetTracker target = targetOf<RagdollTracker>(RagdollParams());
    cv::Mat f;
    cv::Rect2d box = frame(0, path(0), f);
    target.start(f, box);
    for (int t = 1; t <= 60; ++t) {
      frame(t, path(t), f);
      const std::optional<Estimate> e = target.step(f, box, false, false);
      ASSERT_TRUE(e);
      EXPECT_FALSE(e->lost) << t;
      box = e->box;
    }
    EXPECT_LT(target.likeness(f, box), 0.5) << "the first look no longer knows it";
    target.flush();
    const cv::Point after = moved ? cv::Point(220, 170) : path(61);
    frame(61, after, f);
    const std::optional<Estimate> e = target.step(f, box, false, false);
    if (moved) {
      EXPECT_FALSE(e) << "the background at the box is not taken for the target";
      EXPECT_TRUE(target.resuming());
    } else {
      ASSERT_TRUE(e) << "followed on at once";
      EXPECT_FALSE(target.resuming());
      EXPECT_TRUE(cv::Rect2d(after, cv::Size2d(40, 40)).contains(e->centre)) << "on the object";
    }
  }
}
