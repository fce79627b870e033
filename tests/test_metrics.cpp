#include <gtest/gtest.h>

#include <cmath>

#include "dataset.h"
#include "metrics.h"
#include "mot_metrics.h"
#include "runner.h"

#include <gst/video/gstvideometa.h>

using namespace swarmtrack::eval;

TEST(Metrics, IouOfKnownBoxes) {
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {2, 2, 5, 5}), 25.0 / 100.0);
}

TEST(Metrics, CentreErrorAndEpsilons) {
  const cv::Rect2d t(0, 0, 6, 8);  // centre (3, 4), enclosing radius 5
  EXPECT_DOUBLE_EQ(enclosingRadius(t), 5.0);
  EXPECT_DOUBLE_EQ(centreError(t, {6, 8}), 5.0);
  EXPECT_DOUBLE_EQ(epsilonS(t, {6, 8}), 1.0);  // on the enclosing circle
  EXPECT_DOUBLE_EQ(epsilonS(t, {3, 4}), 0.0);
  // eps(A): position 3 px off, size 4 px short of 5: sqrt(9 + 16) / 5.
  EXPECT_DOUBLE_EQ(epsilonA(t, {6, 4}, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(epsilonA(t, {3, 4}, 5.0), 0.0);
}

TEST(Metrics, SuccessAucPrecisionMedian) {
  EXPECT_DOUBLE_EQ(successAuc({1.0, 1.0}), 20.0 / 21.0);  // IoU > 1 never holds
  EXPECT_DOUBLE_EQ(successAuc({0.0, 0.0}), 0.0);
  // IoU 0.5: above thresholds 0, 0.05, ..., 0.45 (10 of 21).
  EXPECT_NEAR(successAuc({0.5}), 10.0 / 21.0, 1e-12);
  EXPECT_NEAR(successAuc({0.5, 1.0}), (10.0 / 21.0 + 20.0 / 21.0) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(precisionAt({1, 19.9, 20, 20.1}, 20), 0.75);
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
}

TEST(Metrics, OnePassScoringSkipsNanAndKeepsTheLastBox) {
  const std::vector<cv::Rect2d> truth = {
      {0, 0, 10, 10}, {1, 0, 10, 10}, {NAN, NAN, NAN, NAN}, {3, 0, 10, 10}, {4, 0, 10, 10}};
  std::vector<Report> reports(5);
  for (int i = 0; i < 5; ++i) {
    reports[i].reported = i != 3;  // nothing on frame 3: it keeps frame 2's box
    reports[i].box = cv::Rect2d(i, 0, 10, 10);
    reports[i].centre = cv::Point2d(i + 5, 5);
    reports[i].size = enclosingRadius(reports[i].box);
  }
  reports[4].lost = true;
  const FrameScores f = scoreFrames(truth, reports);
  ASSERT_EQ(f.iou.size(), 3u);  // frames 1, 3, 4 (frame 0 initialises, frame 2 is NaN)
  EXPECT_DOUBLE_EQ(f.iou[0], 1.0);
  EXPECT_DOUBLE_EQ(f.error[1], 1.0);  // frame 3 scored with frame 2's box, 1 px behind
  EXPECT_DOUBLE_EQ(f.iou[2], 1.0);
  EXPECT_EQ(f.lost, 2);               // frame 3 (no report) and frame 4 (lost)
  const SequenceScore s = summarise(f);
  EXPECT_EQ(s.frames, 3);
  EXPECT_NEAR(s.lost_fraction, 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.precision20, 1.0);
}

TEST(Dataset, GroundTruthFormats) {
  std::vector<cv::Rect2d> t;
  ASSERT_TRUE(parseGroundTruth("1,2,3,4\n5\t6\t7\t8\nNaN,NaN,NaN,NaN\n292.83,125.71,150.35,139.58\n", &t));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0], cv::Rect2d(0, 1, 3, 4));  // 1-based corners become 0-based
  EXPECT_EQ(t[1], cv::Rect2d(4, 5, 7, 8));
  EXPECT_TRUE(std::isnan(t[2].x));
  EXPECT_NEAR(t[3].x, 291.83, 1e-9);
  EXPECT_FALSE(parseGroundTruth("", &t));
}

// --scale: the truth follows the upscaled frames, and a later start keeps the scale.
TEST(Dataset, ScaledByMultipliesTheTruth) {
  Sequence seq;
  seq.truth = {cv::Rect2d(1, 2, 3, 4), cv::Rect2d(NAN, NAN, NAN, NAN), cv::Rect2d(5, 6, 7, 8)};
  const Sequence twice = scaledBy(seq, 2);
  EXPECT_EQ(twice.scale, 2);
  EXPECT_EQ(twice.truth[0], cv::Rect2d(2, 4, 6, 8));
  EXPECT_TRUE(std::isnan(twice.truth[1].x));
  const Sequence later = startingAt(twice, 2);
  EXPECT_EQ(later.scale, 2);
  EXPECT_EQ(later.truth[0], cv::Rect2d(10, 12, 14, 16));
}

TEST(Metrics, RocAucCountsOrderedPairsAndHalfTies) {
  EXPECT_DOUBLE_EQ(rocAuc({0.9, 0.8}, {0.1, 0.2}), 1.0);
  EXPECT_DOUBLE_EQ(rocAuc({0.1, 0.2}, {0.9, 0.8}), 0.0);
  EXPECT_DOUBLE_EQ(rocAuc({0.5}, {0.5}), 0.5);
  // Pairs (0.9 > 0.5, 0.9 > 0.1, 0.5 = 0.5, 0.5 > 0.1): (3 + 0.5) / 4.
  EXPECT_DOUBLE_EQ(rocAuc({0.9, 0.5}, {0.5, 0.1}), 3.5 / 4.0);
  EXPECT_TRUE(std::isnan(rocAuc({}, {0.3})));
}

// Frames on target (IoU >= 0.5), off target (IoU < 0.1, or no target) and in between, with
// the tracker's own lost flag and confidence.
TEST(Metrics, TrustInLostAndConfidence) {
  const double nan = std::nan("");
  const cv::Rect2d t(0, 0, 10, 10);
  std::vector<cv::Rect2d> truth = {t, t, t, t, t, t, {nan, nan, nan, nan}};
  auto report = [](cv::Rect2d box, bool lost, double confidence) {
    Report r;
    r.box = box;
    r.centre = (box.tl() + box.br()) * 0.5;
    r.reported = true;
    r.lost = lost;
    r.confidence = confidence;
    return r;
  };
  const std::vector<Report> reports = {
      report(t, false, 1.0),
      report(t, false, 0.9),                  // on, not flagged
      report(t, true, 0.6),                   // on, flagged: a false alarm
      report({3, 0, 10, 10}, false, 0.5),     // IoU 7/13: on
      report({6, 0, 10, 10}, true, 0.4),      // IoU 4/16: in between, counts for neither
      report({50, 50, 10, 10}, true, 0.2),    // off, flagged
      report({50, 50, 10, 10}, false, 0.7)};  // target absent: off, missed
  const FrameScores f = scoreFrames(truth, reports);
  EXPECT_EQ(f.trust.on, 3);
  EXPECT_EQ(f.trust.off, 2);
  EXPECT_EQ(f.trust.on_flagged, 1);
  EXPECT_EQ(f.trust.off_flagged, 1);
  const TrustScore s = summariseTrust(f.trust);
  EXPECT_DOUBLE_EQ(s.lost_precision, 0.5);
  EXPECT_DOUBLE_EQ(s.lost_recall, 0.5);
  EXPECT_DOUBLE_EQ(s.lost_f1, 0.5);
  EXPECT_DOUBLE_EQ(s.on_flagged, 1.0 / 3.0);
  // On: 0.9, 0.6, 0.5; off: 0.2, 0.7. Above: 0.9 twice, 0.6 and 0.5 over 0.2 only: 4 of 6.
  EXPECT_DOUBLE_EQ(s.confidence_auc, 4.0 / 6.0);
  EXPECT_EQ(f.confidence.size(), f.iou.size());
  TrustFrames pooled;
  pooled.pool(f.trust);
  pooled.pool(f.trust);
  EXPECT_EQ(pooled.off_flagged, 2);
  EXPECT_EQ(pooled.confidence_on.size(), 6u);
}

// ---- Multi-object scores (CLEAR MOT, IDF1) on hand-made cases whose answer is known ----

namespace {

std::vector<MotBox> path(int id, int from, int to, double x0, double dx) {
  std::vector<MotBox> out;
  for (int f = from; f < to; ++f) out.push_back({f, id, {x0 + dx * f, 50, 20, 40}});
  return out;
}

std::vector<MotBox> operator+(std::vector<MotBox> a, const std::vector<MotBox>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

TEST(MotMetrics, PerfectTracksScoreOne) {
  const auto truth = path(1, 0, 10, 0, 3) + path(2, 0, 10, 200, -3);
  auto tracks = truth;
  for (MotBox& b : tracks) b.id += 40;  // any ids
  const MotScore s = scoreMot(truth, tracks);
  EXPECT_EQ(s.truth, 20);
  EXPECT_EQ(s.matches, 20);
  EXPECT_EQ(s.switches, 0);
  EXPECT_DOUBLE_EQ(s.mota(), 1.0);
  EXPECT_DOUBLE_EQ(s.idf1(), 1.0);
}

// Two objects whose tracker identities swap half-way: one switch per object; each identity
// pairs with one truth for half the frames.
TEST(MotMetrics, ASwapIsOneSwitchPerObject) {
  const auto truth = path(1, 0, 10, 0, 3) + path(2, 0, 10, 200, 3);
  std::vector<MotBox> tracks;
  for (const MotBox& b : truth) tracks.push_back({b.frame, (b.id == 1) == (b.frame < 5) ? 7 : 8, b.box});
  const MotScore s = scoreMot(truth, tracks);
  EXPECT_EQ(s.switches, 2);
  EXPECT_EQ(s.misses, 0);
  EXPECT_EQ(s.false_positives, 0);
  EXPECT_DOUBLE_EQ(s.mota(), 1.0 - 2.0 / 20.0);
  EXPECT_DOUBLE_EQ(s.idf1(), 0.5);
}

// A truth covered half by one track and half by another: IDF1 0.5, one switch.
TEST(MotMetrics, HalfCoverageIsHalfIdf1) {
  const auto truth = path(1, 0, 10, 0, 3);
  auto tracks = path(5, 0, 5, 0, 3) + path(6, 5, 10, 0, 3);
  const MotScore s = scoreMot(truth, tracks);
  EXPECT_EQ(s.switches, 1);
  EXPECT_DOUBLE_EQ(s.idf1(), 0.5);
  // One track over half the truth, nothing after: half missed, IDF1 2 * 5 / (10 + 5).
  const MotScore h = scoreMot(truth, path(5, 0, 5, 0, 3));
  EXPECT_EQ(h.misses, 5);
  EXPECT_DOUBLE_EQ(h.idf1(), 10.0 / 15.0);
}

// A track elsewhere is a false positive on each frame, the truth a miss.
TEST(MotMetrics, FarTracksAreFalsePositivesAndMisses) {
  const MotScore s = scoreMot(path(1, 0, 4, 0, 3), path(9, 0, 4, 300, 0));
  EXPECT_EQ(s.misses, 4);
  EXPECT_EQ(s.false_positives, 4);
  EXPECT_DOUBLE_EQ(s.mota(), -1.0);
  EXPECT_DOUBLE_EQ(s.idf1(), 0.0);
}

// A tracker box on an ignored truth box counts neither way.
TEST(MotMetrics, IgnoredTruthIsNotScored) {
  auto truth = path(1, 0, 4, 0, 3);
  for (MotBox& b : truth) b.ignore = true;
  const MotScore s = scoreMot(truth, path(3, 0, 4, 0, 3));
  EXPECT_EQ(s.truth, 0);
  EXPECT_EQ(s.tracked, 0);
  EXPECT_EQ(s.false_positives, 0);
}

// Last frame's pair is kept while it holds, even when another track overlaps more now.
TEST(MotMetrics, APairHoldsWhileItOverlaps) {
  const auto truth = path(1, 0, 6, 0, 0);
  std::vector<MotBox> tracks = path(4, 0, 6, 0, 0);
  for (MotBox& b : tracks) b.box.x += b.frame >= 3 ? 4 : 0;  // still IoU >= 0.5
  tracks = tracks + path(5, 3, 6, 0, 0);                     // a better one from frame 3
  const MotScore s = scoreMot(truth, tracks);
  EXPECT_EQ(s.switches, 0);
  EXPECT_EQ(s.false_positives, 3);
}

// cvtracker reports a box that reaches past the left or top edge as it is, and ROI meta keeps
// coordinates unsigned: x = -5 arrives as 2^32 - 5. Read wrapped, it put CSRT's box 4e9 pixels
// away on a frame of Deer and Girl (a mean centre error of 2.5e7 px, and an IoU of 0 there).
TEST(Metrics, ReportReadsABoxPastTheTopLeftEdge) {
  gst_init(nullptr, nullptr);
  GstBuffer* buf = gst_buffer_new();
  gst_buffer_add_video_region_of_interest_meta(buf, "object", guint(-5), guint(-3), 20, 30);
  const Report r = reportOf(buf);
  EXPECT_TRUE(r.reported);
  EXPECT_DOUBLE_EQ(r.box.x, -5.0);
  EXPECT_DOUBLE_EQ(r.box.y, -3.0);
  EXPECT_DOUBLE_EQ(r.box.width, 20.0);
  EXPECT_DOUBLE_EQ(r.box.height, 30.0);
  EXPECT_DOUBLE_EQ(r.centre.x, 5.0);
  EXPECT_DOUBLE_EQ(r.centre.y, 12.0);
  gst_buffer_unref(buf);
}
