// The plugin's plain C++ parts, without a harness: the set of tracks, the user's target
// requests and their ids, the mouse selection, and the roi syntax's refusals.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "detector_pace.h"
#include "mouse_selection.h"
#include "roi_parse.h"
#include "target_requests.h"
#include "track_set.h"

using namespace swarmtrack;

namespace {

std::vector<unsigned> ids(const TrackSet& set) {
  std::vector<unsigned> out;
  for (const Track& t : set.tracks()) out.push_back(t.id);
  return out;
}

std::vector<std::pair<unsigned, EndReason>> endings(TrackSet& set) {
  std::vector<std::pair<unsigned, EndReason>> out;
  for (const EndedTrack& e : set.ended()) out.emplace_back(e.track.id, e.reason);
  set.clearEnded();
  return out;
}

using Ends = std::vector<std::pair<unsigned, EndReason>>;

// A track set fed detection rounds, its new tracks numbered from 1.
class DetectionRounds : public ::testing::Test {
 protected:
  TrackSet set;
  unsigned next = 1;
  const std::function<unsigned()> new_id = [this] { return next++; };
  // Rules with a lost stage: lost after `lost` rounds without a detection, ended after `end`.
  static DetectionRules lostThenEnded(unsigned lost, unsigned end) {
    DetectionRules rules;
    rules.lost_rounds = lost;
    rules.end_rounds = end;
    return rules;
  }
};

}  // namespace

TEST(TrackSet, FollowsTheTargetsAndEndsTheOnesRemoved) {
  TrackSet set;
  set.follow({{1, {10, 10, 20, 20}}, {2, {50, 50, 20, 20}}});
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  set.tracks()[0].need_init = false;  // running
  set.follow({{1, {10, 10, 20, 20}}, {3, {90, 90, 5, 5}}});
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 3}));
  EXPECT_FALSE(set.tracks()[0].need_init) << "a kept track is not restarted";
  EXPECT_EQ(endings(set), (Ends{{2, EndReason::Removed}}));
}

TEST(TrackSet, DetectionsSeedTracksAndCorrectLostOnes) {
  TrackSet set;
  unsigned next = 10;
  auto new_id = [&] { return next++; };
  const DetectionRules rules;
  set.follow({{1, {0, 0, 20, 20}}});
  set.tracks()[0].need_init = false;
  // One detection over the user's track, one elsewhere: only the second starts a track.
  set.associate({{7, {2, 2, 20, 20}}, {8, {100, 100, 30, 30}}}, Correction::WhenLost, 16, rules,
                new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 10}));
  EXPECT_FALSE(set.tracks()[0].need_init) << "not lost: not corrected";
  EXPECT_TRUE(set.tracks()[1].seeded);
  EXPECT_EQ(set.tracks()[1].parent_id, 8);
  // Lost: the overlapping detection restarts it from its box.
  set.tracks()[0].lost = true;
  set.associate({{9, {3, 3, 20, 20}}, {12, {100, 100, 30, 30}}}, Correction::WhenLost, 16, rules,
                new_id);
  EXPECT_TRUE(set.tracks()[0].need_init);
  EXPECT_EQ(set.tracks()[0].box, cv::Rect2d(3, 3, 20, 20));
  EXPECT_EQ(set.tracks()[0].parent_id, 9);
  // Never more than the maximum (and the refusal is counted).
  EXPECT_EQ(set.associate({{11, {200, 0, 10, 10}}, {13, {100, 100, 30, 30}}}, Correction::Never,
                          2, rules, new_id), 1u);
  EXPECT_EQ(set.tracks().size(), 2u);
  // Seeded tracks stay when the user's targets change, and end on a new stream.
  set.follow({});
  EXPECT_EQ(ids(set), (std::vector<unsigned>{10}));
  set.restart();
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(endings(set), (Ends{{1, EndReason::Removed}, {10, EndReason::NewStream}}));
}

// A track's life in detection rounds: tentative until matched confirm_rounds times (at once in
// the stream's first rounds), a one-off detection ends unseen, a confirmed track ends after
// end_rounds rounds without a match, and a second track on the same object merges.
TEST_F(DetectionRounds, DetectionRoundsConfirmEndAndMerge) {
  DetectionRules rules;
  rules.confirm_rounds = 3;
  rules.end_rounds = 2;
  const cv::Rect2d person(50, 50, 20, 40), ghost(200, 10, 20, 20);
  for (int r = 0; r < 3; ++r) set.associate({{1, person}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_TRUE(set.tracks()[0].confirmed) << "born in the stream's first rounds";
  // A detection seen once, after the first rounds: tentative, then ended unseen.
  set.associate({{1, person}, {2, ghost}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  EXPECT_FALSE(set.tracks()[1].confirmed);
  set.associate({{1, person}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_EQ(endings(set), (Ends{{2, EndReason::Unconfirmed}}));
  // Seen on three rounds in a row: confirmed.
  for (int r = 0; r < 3; ++r) set.associate({{1, person}, {3, ghost}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 3}));
  EXPECT_TRUE(set.tracks()[1].confirmed);
  // Its detections stop: it ends after end_rounds rounds.
  set.associate({{1, person}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 3}));
  set.associate({{1, person}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_EQ(endings(set), (Ends{{3, EndReason::NoDetections}}));
  // A track that comes onto the object of an older one merges into it.
  set.associate({{1, person}, {4, ghost}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 4}));
  set.tracks()[1].confirmed = true;
  set.tracks()[1].box = person + cv::Point2d(2, 1);
  set.associate({{1, person}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_EQ(endings(set), (Ends{{4, EndReason::Merged}})) << "no detection of its own";
}

// A detector that boxes an object twice (no non-maximum suppression, or two detectors merged):
// one track per object, however long the doubles go on, and one for an object that comes in
// boxed twice later: a box that overlaps one a track starts on (IoU above kGate, as a box
// a track covers) starts none; a box beside another is another object.
TEST_F(DetectionRounds, TwoBoxesOfOneObjectStartOneTrack) {
  const DetectionRules rules;
  const cv::Rect2d a(20, 20, 40, 40), b(120, 20, 40, 40), c(20, 120, 40, 40);
  for (int r = 0; r < 10; ++r)
    set.associate({{1, a}, {2, a}, {3, b}, {4, b + cv::Point2d(3, 2)}}, Correction::Never, 16,
                  rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  for (int r = 0; r < 10; ++r)
    set.associate({{1, a}, {3, b}, {5, c}, {6, c}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 2, 3}));
  const cv::Rect2d beside(200, 20, 40, 40), next_to_it(230, 20, 40, 40);  // IoU 0.14
  set.associate({{1, a}, {3, b}, {5, c}, {7, beside}, {8, next_to_it}}, Correction::Never, 16,
                rules, new_id);
  EXPECT_EQ(set.tracks().size(), 5u);
  const cv::Rect2d d(200, 120, 40, 40), loose_double(215, 120, 40, 40);  // IoU 0.45
  set.associate({{1, a}, {3, b}, {5, c}, {7, beside}, {8, next_to_it}, {9, d}, {10, loose_double}},
                Correction::Never, 16, rules, new_id);
  EXPECT_EQ(set.tracks().size(), 6u);
}

// `hits` counts the rounds in a row a detection matched a track, a user's target's too.
TEST_F(DetectionRounds, HitsCountRoundsInARowForAUsersTargetToo) {
  const DetectionRules rules;
  set.follow({{1, {20, 20, 40, 40}}});
  set.tracks()[0].need_init = false;
  for (int r = 0; r < 3; ++r)
    set.associate({{9, {21, 20, 40, 40}}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(set.tracks()[0].hits, 3u);
  set.associate({}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(set.tracks()[0].hits, 0u) << "its detections stopped";
}

// Two people who cross: each track's predicted box (its box moved on by its velocity) takes
// its own detection as they pass, where boxes alone would swap them.
TEST_F(DetectionRounds, TracksThatCrossKeepTheirIds) {
  const DetectionRules rules;
  auto at = [](double x) { return cv::Rect2d(x, 50, 20, 40); };
  for (int f = 0; f < 12; ++f) {
    const double a = 20 + 6 * f, b = 120 - 6 * f;  // they meet at f = 8
    // The tracker has followed each person to where it is now (its estimate).
    for (Track& t : set.tracks()) {
      const bool right = t.id == 1;
      t.box = at(right ? a - 6 : b + 6);
      t.estimate.velocity = {right ? 6.0 : -6.0, 0.0};
    }
    set.associate({{100 + f, at(a)}, {10 + f, at(b)}}, Correction::Never, 16, rules, new_id);
    ASSERT_EQ(set.tracks().size(), 2u) << f;
    for (const Track& t : set.tracks())
      EXPECT_EQ(t.parent_id, t.id == 1 ? 100 + f : 10 + f) << "frame " << f << ", track " << t.id;
  }
}

// Two tracks where both detections overlap them alike (a crossing, a crowd): how each
// detection looks like each track decides, against a slightly better overlap.
TEST_F(DetectionRounds, LikenessDecidesWhereOverlapCannot) {
  const DetectionRules rules;
  const cv::Rect2d a(50, 50, 20, 40), b(54, 50, 20, 40);
  set.associate({{1, a}, {2, b + cv::Point2d(100, 0)}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  set.tracks()[0].box = b;  // track 1 drifted onto the place of detection 4 ...
  set.tracks()[1].box = a;  // ... and track 2 onto that of detection 3
  // Detection 3 shows what track 1 looks like, detection 4 what track 2 does.
  auto likeness = [&](Track& t, const cv::Rect2d& d) {
    const bool like = (t.id == 1) == (d.x < 52);
    return like ? 0.9 : 0.1;
  };
  set.associate({{3, a}, {4, b}}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_EQ(set.tracks()[0].parent_id, 3);
  EXPECT_EQ(set.tracks()[1].parent_id, 4);
  // Without the look, overlap alone pairs them the other way.
  set.tracks()[0].box = b;
  set.tracks()[1].box = a;
  set.associate({{5, a}, {6, b}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(set.tracks()[0].parent_id, 6);
  EXPECT_EQ(set.tracks()[1].parent_id, 5);
  // A detection that looks nothing like a track is not its, however well it overlaps.
  set.tracks()[0].parent_id = set.tracks()[1].parent_id = -1;
  auto unlike = [](Track&, const cv::Rect2d&) { return TrackSet::kLeastLikeness / 2; };
  set.associate({{7, set.tracks()[0].box}}, Correction::Never, 16, rules, new_id, unlike);
  EXPECT_EQ(set.tracks()[0].parent_id, -1);
  EXPECT_EQ(set.tracks()[0].missed, 1u);
}

// A confirmed track with no detection for lost_rounds rounds is lost (starved), and found
// again, same id, by a detection its look vouches for; one that does not look like it starts
// a tentative track instead. It ends after end_rounds.
TEST_F(DetectionRounds, TracksWithoutDetectionsAreLostThenFoundOrEnded) {
  const DetectionRules rules = lostThenEnded(2, 4);
  const cv::Rect2d person(50, 50, 20, 40);
  double look = 0.9;
  auto likeness = [&](Track&, const cv::Rect2d&) { return look; };
  for (int r = 0; r < 3; ++r) set.associate({{r, person}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1}));
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_FALSE(set.tracks()[0].starved) << "one round missed";
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_TRUE(set.tracks()[0].starved) << "lost_rounds missed";
  set.associate({{7, person}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_FALSE(set.tracks()[0].starved) << "found again";
  EXPECT_EQ(set.tracks()[0].parent_id, 7);
  // Starved again; a detection at its place that does not look like it is someone else.
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_TRUE(set.tracks()[0].starved);
  look = 0.2;
  set.associate({{8, person}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2})) << "a new tentative track";
  EXPECT_TRUE(set.tracks()[0].starved) << "still lost";
  EXPECT_EQ(set.tracks()[1].parent_id, 8);
  EXPECT_FALSE(set.tracks()[1].confirmed);
  set.associate({{9, person}}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{2})) << "ended after end_rounds";
  EXPECT_EQ(endings(set), (Ends{{1, EndReason::NoDetections}}));
}

// A track whose tracker does not hold its object between rounds is reported lost (doubted)
// from doubt_rounds on, yet matched meanwhile as a followed track is: by a detection its look
// vouches for less than a starved track's needs. One that holds goes on until lost_rounds.
TEST_F(DetectionRounds, ATrackerThatDoesNotHoldIsDoubtedFromDoubtRounds) {
  const DetectionRules rules = DetectionRules().resolved(5);
  ASSERT_EQ(rules.doubt_rounds, 1u);
  ASSERT_EQ(rules.lost_rounds, 2u);
  const cv::Rect2d a(50, 50, 20, 40), b(150, 50, 20, 40);
  for (int r = 0; r < 3; ++r)
    set.associate({{r, a}, {10 + r, b}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  TargetPolicy drifts;
  drifts.holds_between_rounds = false;
  set.tracks()[0].target.setPolicy(drifts);
  auto likeness = [](Track&, const cv::Rect2d&) {
    return (TrackSet::kLeastLikeness + TrackSet::kStarvedLikeness) / 2;
  };
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_TRUE(set.tracks()[0].doubted) << "one round missed, its tracker does not hold";
  EXPECT_FALSE(set.tracks()[0].starved) << "not starved: a followed track's match rules";
  EXPECT_FALSE(set.tracks()[1].doubted) << "its tracker holds";
  EXPECT_FALSE(set.tracks()[1].starved);
  set.associate({{20, a}, {21, b}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2})) << "both found again, same ids";
  EXPECT_FALSE(set.tracks()[0].doubted);
  EXPECT_EQ(set.tracks()[0].parent_id, 20);
  EXPECT_EQ(set.tracks()[1].parent_id, 21);
}

// A lost track a detection restarts stays lost until its next estimate, so that the element
// reports it found (a found message), as any track that stops being lost.
TEST_F(DetectionRounds, ALostTrackRestartedByADetectionIsReportedFound) {
  const DetectionRules rules = lostThenEnded(1, 100);
  const cv::Rect2d person(50, 50, 20, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  for (int r = 0; r < 3; ++r)
    set.associate({{r, person}}, Correction::Always, 16, rules, new_id, likeness);
  set.associate({}, Correction::Always, 16, rules, new_id, likeness);
  Track& t = set.tracks()[0];
  ASSERT_TRUE(t.starved);
  Estimate lost;
  lost.box = person;
  lost.lost = true;
  t.record(lost);  // what the element reported on that frame
  set.associate({{5, person}}, Correction::Always, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1}));
  Track& again = set.tracks()[0];
  EXPECT_TRUE(again.need_init) << "restarted from the detection";
  EXPECT_TRUE(again.lost) << "still lost until its next estimate";
  Estimate found;
  found.box = person;
  again.record(found);
  EXPECT_TRUE(again.lost_changed) << "found: a found message";
}

// Two new tracks that both look like one lost track: one takes it over, the other is
// confirmed as someone new (the lost track is not taken twice, nor are both dropped).
TEST_F(DetectionRounds, ALostTrackIsTakenOverOnce) {
  const DetectionRules rules = lostThenEnded(1, 100);
  const cv::Rect2d a(50, 50, 20, 40), left(40, 50, 20, 40), right(60, 50, 20, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  for (int r = 0; r < 3; ++r) set.associate({{r, a}}, Correction::Never, 16, rules, new_id, likeness);
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_TRUE(set.tracks()[0].starved);
  set.tracks()[0].box = a + cv::Point2d(0, 30);  // drifted: no detection overlaps it
  for (int r = 0; r < 3; ++r)
    set.associate({{10 + r, left}, {20 + r, right}}, Correction::Never, 16, rules, new_id,
                  likeness);
  ASSERT_EQ(set.tracks().size(), 2u);
  EXPECT_EQ(set.tracks()[0].id, 1u) << "taken over";
  EXPECT_FALSE(set.tracks()[0].starved);
  EXPECT_TRUE(set.tracks()[1].confirmed);
}

// A tentative track that ends before a matched track in the set does not lend it its
// "unmatched": the matched one, though on an older track's object, does not merge.
TEST_F(DetectionRounds, AnEndingTrackDoesNotShiftAnothersMatch) {
  const cv::Rect2d a(50, 50, 40, 80), one_off(300, 50, 20, 20), b(300, 150, 40, 80);
  const DetectionRules rules;
  for (int r = 0; r < 4; ++r) set.associate({{r, a}}, Correction::Never, 16, rules, new_id);
  set.associate({{4, a}, {5, one_off}, {6, b}}, Correction::Never, 16, rules, new_id);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2, 3}));
  // The third one comes onto the first one's object with its own detection; the one-off
  // has none and ends.
  const cv::Rect2d onto = a + cv::Point2d(4, 0);
  set.tracks()[2].box = onto;
  set.associate({{7, onto}}, Correction::Never, 16, rules, new_id);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1, 3})) << "the one-off ended, the third goes on";
}

// A lost track does not come back on a detection another track overlaps too (a look-alike
// neighbour in a crowd), and it makes way for a birth when max_tracks are running.
TEST_F(DetectionRounds, ALostTrackLeavesContestedDetectionsAndMakesWay) {
  const DetectionRules rules = lostThenEnded(1, 100);
  const cv::Rect2d a(50, 50, 20, 40), b(58, 50, 20, 40), far(300, 50, 20, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  for (int r = 0; r < 3; ++r)
    set.associate({{1, a}, {2, far}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2}));
  set.associate({{3, far}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_TRUE(set.tracks()[0].starved);
  set.tracks()[1].box = b;  // track 2 comes next to where track 1 was lost
  set.associate({{4, a}}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_TRUE(set.tracks()[0].starved) << "contested by track 2";
  EXPECT_EQ(set.tracks()[1].parent_id, 4);
  set.tracks()[1].box = far;
  set.associate({{5, a}, {6, far}}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_FALSE(set.tracks()[0].starved) << "found again where nothing else is";
  // Full: the lost track makes way for a new one.
  set.associate({{7, far}}, Correction::Never, 2, rules, new_id, likeness);
  ASSERT_TRUE(set.tracks()[0].starved);
  endings(set);
  EXPECT_EQ(set.associate({{8, far}, {9, cv::Rect2d(150, 150, 20, 20)}}, Correction::Never, 2,
                          rules, new_id, likeness), 0u);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{2, 3}));
  EXPECT_EQ(endings(set), (Ends{{1, EndReason::NoDetections}}));
  EXPECT_EQ(set.associate({{10, far}, {11, cv::Rect2d(150, 150, 20, 20)},
                           {12, cv::Rect2d(200, 200, 20, 20)}}, Correction::Never, 2, rules,
                          new_id, likeness), 1u) << "nothing lost to make way";
}

TEST(TrackSet, RescaleKeepsThePlaceInThePicture) {
  TrackSet set;
  set.follow({{1, {32, 24, 64, 48}}});
  set.tracks()[0].need_init = false;
  set.tracks()[0].box = cv::Rect2d(40, 30, 64, 48);  // it moved
  set.rescale({320, 240}, {640, 120});
  const Track& t = set.tracks()[0];
  EXPECT_EQ(t.box, cv::Rect2d(80, 15, 128, 24));
  EXPECT_EQ(t.target_box, cv::Rect2d(64, 12, 128, 24));
  EXPECT_TRUE(t.need_init);
}

TEST(TrackSet, StartingBoxesAreClippedOrEnded) {
  TrackSet set;
  set.follow({{1, {-10, -10, 30, 30}}, {2, {400, 10, 20, 20}}, {3, {5, 5, 0.5, 0.5}}});
  set.clipStarting({320, 240});
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1}));
  EXPECT_EQ(set.tracks()[0].box, cv::Rect2d(0, 0, 20, 20));
  EXPECT_EQ(endings(set), (Ends{{3, EndReason::OutsideFrame}, {2, EndReason::OutsideFrame}}));
}

TEST(TrackSet, FailedAndTimedOutTracksEnd) {
  TrackSet set;
  set.follow({{1, {0, 0, 10, 10}}, {2, {20, 0, 10, 10}}, {3, {40, 0, 10, 10}}});
  Estimate lost;
  lost.lost = true;
  for (int i = 0; i < 5; ++i) set.tracks()[1].record(lost);
  set.tracks()[2].failure = "OpenCV said no";
  set.endFailedAndTimedOut(6);
  EXPECT_EQ(endings(set), (Ends{{3, EndReason::Failed}}));
  set.tracks()[1].record(lost);
  set.endFailedAndTimedOut(6);
  EXPECT_EQ(endings(set), (Ends{{2, EndReason::LostTimeout}}));
  set.endFailedAndTimedOut(0);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1}));
}

TEST(TrackSet, TrailKeepsTheLastPointsInOrder) {
  Trail trail;
  for (int i = 0; i < 300; ++i) trail.push(cv::Point2f(float(i), 0));
  ASSERT_EQ(trail.size(), Trail::kLength);
  EXPECT_EQ(trail[0].x, 300 - float(Trail::kLength));
  EXPECT_EQ(trail[Trail::kLength - 1].x, 299);
}

TEST(TargetRequests, IdsRoiAndTracks) {
  TargetRequests r;
  EXPECT_EQ(r.set({{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 9, 9, 9}}, 2), (std::vector<unsigned>{1, 2}));
  EXPECT_EQ(r.roi(), "1,2,3,4;5,6,7,8");
  EXPECT_EQ(r.tracks(), "1:1,2,3,4;2:5,6,7,8") << "asked for, not started yet";
  TargetChanges c;
  ASSERT_TRUE(r.takeChanges(&c));
  EXPECT_TRUE(c.targets_changed);
  EXPECT_EQ(c.targets.size(), 2u);
  EXPECT_FALSE(r.takeChanges(&c)) << "nothing new";

  // The stream reports track 1 moved, a detection-seeded track 7, and track 2 ended.
  r.report({{1, {1.5, 2, 3, 4}, false}, {7, {50, 50, 10, 10}, true}}, {2});
  EXPECT_EQ(r.roi(), "1,2,3,4") << "an ended target does not come back";
  EXPECT_EQ(r.tracks(), "1:1.5,2,3,4;7:50,50,10,10");
  EXPECT_FALSE(r.takeChanges(&c)) << "an ending is not a change to follow";

  EXPECT_EQ(r.add({0, 0, 1, 1}, 3), 3u);
  EXPECT_EQ(r.add({0, 0, 1, 1}, 3), 0u) << "targets 1, 3 and seeded track 7 make 3";
  EXPECT_TRUE(r.remove(7)) << "a detection-seeded track can be removed by id";
  EXPECT_FALSE(r.remove(42));
  ASSERT_TRUE(r.takeChanges(&c));
  EXPECT_EQ(c.removed, (std::vector<unsigned>{7}));
  EXPECT_TRUE(r.remove(3));
  r.clear();
  ASSERT_TRUE(r.takeChanges(&c));
  EXPECT_TRUE(c.end_all);
  EXPECT_TRUE(c.targets.empty());
  EXPECT_EQ(r.roi(), "");
}

TEST(MouseSelection, ADragIsABoxAndAClickIsNot) {
  MouseSelection m;
  EXPECT_FALSE(m.release({10, 10})) << "no press";
  m.press({50, 40});
  EXPECT_EQ(*m.release({20, 10}), cv::Rect2d(20, 10, 30, 30));
  m.press({50, 40});
  EXPECT_FALSE(m.release({52, 42})) << "a click";
  m.press({50, 40});
  m.cancel();
  EXPECT_FALSE(m.release({0, 0}));
}

TEST(RoiParse, RefusalsSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"abc", "it has 1 value, not 4"},
      {"NaN,1,2,3", "x nan is not a finite pixel position"},
      {"1,2,3e7,4", "width 3e+07 is too large for a pixel position"},
      {"1e30,1,2,3", "x 1e+30 is too large for a pixel position"},
      {"0x10,10,40,40", "x \"0x10\" is not a number"},
      {"10,10,20", "it has 3 values, not 4"},
      {"10,10,0,0", "its width and height are not positive"},
      {"10,10,5,-1", "its height is not positive"},
      {"1,2,3,4;", "box 2 is empty"},
      {"1,2,3,4;5,x,7,8", "box 2 \"5,x,7,8\": y \"x\" is not a number"},
  };
  for (const auto& [text, expected] : cases) {
    std::vector<cv::Rect2d> boxes;
    std::string why;
    EXPECT_FALSE(parseRois(text, &boxes, &why)) << text;
    EXPECT_NE(why.find(expected), std::string::npos) << text << ": " << why;
  }
  std::vector<cv::Rect2d> boxes;
  ASSERT_TRUE(parseRois(" 1, 2 ,3,4 ; 5,6,7.5,8", &boxes));
  EXPECT_EQ(boxes[1], cv::Rect2d(5, 6, 7.5, 8));
}

TEST(TrackSet, FeaturelessBoxesAndFreshStarts) {
  cv::Mat bgr(100, 100, CV_8UC3, cv::Scalar(40, 40, 40));
  EXPECT_TRUE(isFeatureless(bgr, {10, 10, 30, 30})) << "uniform";
  cv::randn(bgr, cv::Scalar::all(128), cv::Scalar::all(1.5));
  EXPECT_TRUE(isFeatureless(bgr, {10, 10, 30, 30})) << "sensor noise on a flat wall";
  cv::rectangle(bgr, cv::Rect(20, 20, 10, 10), cv::Scalar(200, 30, 30), cv::FILLED);
  EXPECT_FALSE(isFeatureless(bgr, {10, 10, 30, 30})) << "an object in the box";
  EXPECT_TRUE(isFeatureless(bgr, {500, 500, 10, 10})) << "no pixel of the frame";
  Track t;
  t.started = true;
  t.rearm({0, 0, 5, 5});
  EXPECT_TRUE(t.started) << "going on from where it is";
  t.rearm({0, 0, 5, 5}, true);
  EXPECT_FALSE(t.started) << "a box given anew";
}

// Boxes up to the working area are tracked at full resolution; larger ones at the scale that
// brings them to it, and what comes back is in frame pixels.
TEST(WorkingScale, BoundsTheAreaAndMapsBack) {
  EXPECT_FALSE(WorkingScale::forBox({0, 0, 200, 200}).active());
  EXPECT_DOUBLE_EQ(WorkingScale::forBox({0, 0, 201, 201}).scale(), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(WorkingScale::forBox({0, 0, 283, 283}).scale(), 0.5);  // 2.002 x the area
  const WorkingScale w = WorkingScale::forBox({100, 50, 400, 400});
  EXPECT_DOUBLE_EQ(w.scale(), 0.5);
  EXPECT_EQ(w.step(), 2);
  EXPECT_EQ(w.picture({4000, 3000}), cv::Size(2000, 1500));
  EXPECT_EQ(w.in({100, 50, 400, 400}), cv::Rect2d(50, 25, 200, 200));
  Estimate e;
  e.box = {50, 25, 200, 200};
  e.centre = {150, 125};
  e.velocity = {1, -2};
  e.dispersion = 10;
  w.out(e);
  EXPECT_EQ(e.box, cv::Rect2d(100, 50, 400, 400));
  EXPECT_EQ(e.centre, cv::Point2d(300, 250));
  EXPECT_EQ(e.velocity, cv::Point2d(2, -4));
  EXPECT_EQ(e.dispersion, 20);
  std::vector<ParticleSample> p{{10.f, 20.f, 1.f, 0.f}};
  w.out(p);
  EXPECT_EQ(p[0].x, 20.f);
  EXPECT_EQ(p[0].y, 40.f);
  std::vector<LinkSample> l{{0, 1, 5.f, 0.1f}};
  w.out(l);
  EXPECT_EQ(l[0].rest, 10.f);
  EXPECT_EQ(l[0].strain, 0.1f);
}

// Rounds left to choose (0) follow the detector's interval: confirming and going lost take at
// least three frames and two rounds, ending at least 30 frames; what the user set stays.
TEST(TrackSet, DetectionRulesFollowTheInterval) {
  const DetectionRules chosen;
  EXPECT_EQ(chosen.resolved(1).confirm_rounds, 3u);
  EXPECT_EQ(chosen.resolved(1).lost_rounds, 3u);
  EXPECT_EQ(chosen.resolved(1).doubt_rounds, 3u) << "three frames, as lost_rounds";
  EXPECT_EQ(chosen.resolved(1).end_rounds, 30u);
  EXPECT_EQ(chosen.resolved(0).confirm_rounds, 3u) << "interval not known: as every frame";
  EXPECT_EQ(chosen.resolved(0).end_rounds, 30u) << "interval not known: as every frame";
  for (unsigned k : {2u, 3u, 5u, 30u}) {
    EXPECT_EQ(chosen.resolved(k).confirm_rounds, 2u) << k;
    EXPECT_EQ(chosen.resolved(k).lost_rounds, 2u) << k;
    EXPECT_EQ(chosen.resolved(k).doubt_rounds, k < 3 ? 2u : 1u) << k;
    EXPECT_EQ(chosen.resolved(k).end_rounds, std::max(2u, (30 + k - 1) / k)) << k;
  }
  DetectionRules set;
  set.confirm_rounds = 5;
  set.end_rounds = 300;
  const DetectionRules r = set.resolved(5);
  EXPECT_EQ(r.confirm_rounds, 5u);
  EXPECT_EQ(r.end_rounds, 300u);
  EXPECT_EQ(r.lost_rounds, 2u) << "lost after the usual rounds, ended after 300";
  EXPECT_EQ(r.doubt_rounds, 1u) << "the rounds of three frames";
  set.lost_rounds = 4;
  EXPECT_EQ(set.resolved(5).doubt_rounds, 4u) << "what the user set is for every tracker";
}

// A lost track that drifted off its object (no detection overlaps it) is found again where a
// detection that looks like it, within a diagonal of its box, would be confirmed as a new
// track: it goes on there with its id, and the tentative track ends unseen. One that looks
// nothing like it, or one too far, leaves the new track its own id.
TEST_F(DetectionRounds, ALostTrackIsFoundAgainByItsLookWhereANewTrackWouldBeConfirmed) {
  const DetectionRules rules = lostThenEnded(1, 100);
  const cv::Rect2d a(50, 50, 20, 40);
  for (const double like : {0.9, 0.1}) {
    for (const double away : {20.0, 60.0}) {  // the lost track's drift; a's diagonal is 45
      TrackSet s;
      unsigned n = 1;
      auto id = [&n] { return n++; };
      double look = 0.9;  // track 1's look at the detections
      auto likeness = [&](Track& t, const cv::Rect2d&) { return t.id == 1 ? look : 0.9; };
      for (int r = 0; r < 3; ++r) s.associate({{r, a}}, Correction::Never, 16, rules, id, likeness);
      TargetPolicy drifts;  // reported lost as the swarm's are: doubted too
      drifts.holds_between_rounds = false;
      s.tracks()[0].target.setPolicy(drifts);
      s.associate({}, Correction::Never, 16, rules, id, likeness);
      ASSERT_TRUE(s.tracks()[0].starved);
      ASSERT_TRUE(s.tracks()[0].doubted);
      s.tracks()[0].box = a + cv::Point2d(away, 0);  // drifted: IoU with a below the gate
      look = like;
      for (int r = 0; r < 3; ++r)
        s.associate({{10 + r, a}}, Correction::Never, 16, rules, id, likeness);
      const bool found = like >= TrackSet::kLeastLikeness && away < 45;
      if (found) {
        EXPECT_EQ(ids(s), (std::vector<unsigned>{1})) << like << " " << away;
        EXPECT_FALSE(s.tracks()[0].lostForWantOfDetections()) << "found, reported again";
        EXPECT_EQ(s.tracks()[0].box, a) << "it goes on from the detection";
        EXPECT_EQ(s.tracks()[0].parent_id, 12);
        EXPECT_EQ(endings(s), (Ends{{2, EndReason::Unconfirmed}}));
      } else {
        EXPECT_EQ(ids(s), (std::vector<unsigned>{1, 2})) << like << " " << away;
        EXPECT_TRUE(s.tracks()[1].confirmed);
        EXPECT_TRUE(s.tracks()[0].starved);
      }
    }
  }
}

// The detector's runs: every set interval from the stream's first frame; inferred, every
// smallest gap between the frames that carried detections, from the last of them (a run that
// found nothing is still a round), following a detector that changes pace; forgotten on a
// restart.
TEST(DetectorPace, RoundsAreTheDetectorsRuns) {
  auto rounds = [](DetectorPace& pace, const std::vector<int>& carrying, int frames,
                   unsigned set) {
    std::vector<int> out;
    for (int f = 0; f < frames; ++f) {
      const bool carries = std::find(carrying.begin(), carrying.end(), f) != carrying.end();
      if (pace.next(carries, set)) out.push_back(f);
    }
    return out;
  };
  DetectorPace pace;
  EXPECT_EQ(rounds(pace, {0, 7}, 16, 5), (std::vector<int>{0, 5, 7, 10, 15}));
  EXPECT_EQ(pace.interval(), 5u);
  pace.restart();
  // Runs every 5th frame; those on 15 and 20 found nothing.
  EXPECT_EQ(rounds(pace, {0, 5, 10, 25}, 31, 0), (std::vector<int>{0, 5, 10, 15, 20, 25, 30}));
  EXPECT_EQ(pace.interval(), 5u);
  pace.restart();
  EXPECT_EQ(pace.interval(), 0u);
  EXPECT_EQ(rounds(pace, {3}, 10, 0), (std::vector<int>{3})) << "one carrying frame: no pace";
  // Every frame from 10 on (the gaps of 5 before leave the window): a round on every frame.
  pace.restart();
  std::vector<int> carrying = {0, 5};
  for (int f = 10; f < 30; ++f) carrying.push_back(f);
  const std::vector<int> r = rounds(pace, carrying, 40, 0);
  EXPECT_EQ(pace.interval(), 1u);
  EXPECT_EQ(r.back(), 39) << "frames after the last detection are still the detector's runs";
  EXPECT_EQ(r.size(), size_t(2 + 30)) << "0, 5, then every frame from 10";
  // Every 5th frame, one frame dropped on the way (a gap of 4, once): still every 5th.
  pace.restart();
  rounds(pace, {0, 5, 10, 15, 19, 24, 29, 34}, 36, 0);
  EXPECT_EQ(pace.interval(), 5u);
}

// A track started on a lost track's own object while it was lost is its double, not a
// neighbour: it does not keep the lost one from its detection, yields it to it, and then
// merges into it.
TEST_F(DetectionRounds, ADoubleBornWhileATrackWasLostDoesNotContestIt) {
  const DetectionRules rules = lostThenEnded(1, 100);
  const cv::Rect2d a(50, 50, 20, 40);
  double look = 0.9;
  auto likeness = [&](Track& t, const cv::Rect2d&) { return t.id == 1 ? look : 0.9; };
  for (int r = 0; r < 3; ++r) set.associate({{r, a}}, Correction::Never, 16, rules, new_id, likeness);
  set.associate({}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_TRUE(set.tracks()[0].starved);
  look = 0.3;  // the object turned: its detection does not vouch for the lost track
  set.associate({{5, a}}, Correction::Never, 16, rules, new_id, likeness);
  ASSERT_EQ(ids(set), (std::vector<unsigned>{1, 2})) << "a new track on it";
  // The double overlaps the detection better than the lost track does: still the lost one
  // has it.
  set.tracks()[0].box = a + cv::Point2d(2, 1);
  look = 0.9;
  set.associate({{6, a}}, Correction::Never, 16, rules, new_id, likeness);
  EXPECT_FALSE(set.tracks()[0].starved) << "found again";
  EXPECT_EQ(set.tracks()[0].parent_id, 6);
  EXPECT_EQ(ids(set), (std::vector<unsigned>{1})) << "the double merged into it";
}

// A lost track with no other live track near it has nobody to be confused with: it waits
// for its object up to DetectionRules::kAloneEndFrames rather than kEndFrames, and ends after
// kEndFrames where a track that is still followed comes near it (two of its diagonals).
TEST(AloneRounds, ALoneLostTrackWaitsLongerForItsObject) {
  const DetectionRules rules;  // the defaults: every frame, 30 rounds, 300 alone
  const DetectionRules r = rules.resolved(0);
  ASSERT_EQ(r.end_rounds, DetectionRules::kEndFrames);
  ASSERT_EQ(r.alone_end_rounds, DetectionRules::kAloneEndFrames);
  const cv::Rect2d face(50, 50, 40, 40), far(400, 50, 40, 40), near(130, 50, 40, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  for (const cv::Rect2d& other : {far, near}) {
    TrackSet s;
    unsigned n = 1;
    auto id = [&n] { return n++; };
    for (int k = 0; k < 3; ++k)
      s.associate({{1, face}, {2, other}}, Correction::Never, 16, rules, id, likeness);
    ASSERT_EQ(ids(s), (std::vector<unsigned>{1, 2}));
    int rounds = 0;  // the face's detections stop; the other's go on
    while (s.tracks().size() == 2 && rounds < 1000) {
      s.associate({{3, other}}, Correction::Never, 16, rules, id, likeness);
      ++rounds;
    }
    EXPECT_EQ(ids(s), (std::vector<unsigned>{2}));
    EXPECT_EQ(endings(s), (Ends{{1, EndReason::NoDetections}}));
    EXPECT_EQ(rounds, int(other == far ? r.alone_end_rounds : r.end_rounds))
        << (other == far ? "alone" : "near a track that is followed");
  }
  // A user's end-rounds is the life, alone or not.
  DetectionRules user;
  user.end_rounds = 50;
  EXPECT_EQ(user.resolved(0).alone_end_rounds, 50u);
}

// Alone, a lost track still on the place of a new track about to be confirmed (overlapping
// its detection within the gate) is its object even where its look no longer answers there
// (a face that turned away and back): it goes on with its id. With a followed track near it,
// its look must vouch for it as before.
TEST(AloneRounds, ALoneLostTrackOnANewTracksPlaceIsItsObject) {
  DetectionRules rules;
  rules.lost_rounds = 1;
  rules.end_rounds = 100;
  const cv::Rect2d face(50, 50, 40, 40);
  for (const int variant : {0, 1, 2}) {  // alone; a followed track near; alone, drifted off
    const bool neighbour = variant == 1;
    const cv::Rect2d moved = variant == 2 ? cv::Rect2d(80, 52, 40, 40) : cv::Rect2d(58, 52, 40, 40);
    TrackSet s;
    unsigned n = 1;
    auto id = [&n] { return n++; };
    double look = 0.9;  // track 1's look at the detections
    auto likeness = [&](Track& t, const cv::Rect2d&) { return t.id == 1 ? look : 0.9; };
    std::vector<Detection> others;
    if (neighbour) others.push_back({9, cv::Rect2d(120, 50, 40, 40)});
    auto with = [&](std::vector<Detection> d) {
      d.insert(d.end(), others.begin(), others.end());
      return d;
    };
    for (int k = 0; k < 3; ++k)
      s.associate(with({{1, face}}), Correction::Never, 16, rules, id, likeness);
    s.associate(with({}), Correction::Never, 16, rules, id, likeness);
    ASSERT_TRUE(s.tracks()[0].starved);
    look = 0.0;
    for (int k = 0; k < 3; ++k)
      s.associate(with({{10 + k, moved}}), Correction::Never, 16, rules, id, likeness);
    if (variant == 0) {
      EXPECT_EQ(ids(s), (std::vector<unsigned>{1}));
      EXPECT_FALSE(s.tracks()[0].starved);
      EXPECT_EQ(s.tracks()[0].parent_id, 12);
    } else {
      const size_t n_tracks = neighbour ? 3u : 2u;
      ASSERT_EQ(s.tracks().size(), n_tracks) << variant;
      EXPECT_TRUE(s.tracks()[0].starved) << (neighbour ? "not alone" : "not on its place");
      EXPECT_EQ(s.tracks().back().id, unsigned(n_tracks));
      EXPECT_TRUE(s.tracks().back().confirmed);
    }
  }
}

// Only the rounds with a followed track near count towards end_rounds: a track alone for 100
// rounds ends end_rounds after one comes near; a match (or a take-over) starts the count
// again; a neighbour that is itself lost does not count.
TEST(AloneRounds, OnlyTheRoundsWithANeighbourCount) {
  const DetectionRules rules;  // the defaults: every frame, 30 rounds, 300 alone
  const unsigned end = rules.resolved(0).end_rounds;
  const cv::Rect2d face(50, 50, 40, 40), far(400, 50, 40, 40), near(130, 50, 40, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  struct Scene {
    TrackSet s;
    unsigned n = 1;
    std::function<unsigned()> id = [this] { return n++; };
  };
  auto start = [&](Scene& sc, const cv::Rect2d& other) {
    for (int k = 0; k < 3; ++k)
      sc.s.associate({{1, face}, {2, other}}, Correction::Never, 16, rules, sc.id, likeness);
    ASSERT_EQ(ids(sc.s), (std::vector<unsigned>{1, 2}));
  };
  auto roundsToEnd = [&](Scene& sc, const std::vector<Detection>& each) {
    int rounds = 0;
    while (sc.s.tracks().front().id == 1 && rounds < 1000) {
      sc.s.associate(each, Correction::Never, 16, rules, sc.id, likeness);
      ++rounds;
    }
    return rounds;
  };
  {  // alone for 100 rounds, then the other track comes near
    Scene sc;
    start(sc, far);
    for (int k = 0; k < 100; ++k)
      sc.s.associate({{3, far}}, Correction::Never, 16, rules, sc.id, likeness);
    ASSERT_EQ(sc.s.tracks().size(), 2u) << "alone: still waiting";
    sc.s.tracks()[1].box = near;
    EXPECT_EQ(roundsToEnd(sc, {{3, near}}), int(end));
  }
  {  // near for 20 rounds, found again by a detection, then lost near again
    Scene sc;
    start(sc, near);
    for (int k = 0; k < 20; ++k)
      sc.s.associate({{3, near}}, Correction::Never, 16, rules, sc.id, likeness);
    sc.s.associate({{4, face}, {3, near}}, Correction::Never, 16, rules, sc.id, likeness);
    ASSERT_FALSE(sc.s.tracks()[0].starved) << "found again";
    EXPECT_EQ(roundsToEnd(sc, {{3, near}}), int(end)) << "the count starts again";
  }
  {  // near for 20 rounds, taken over by a new track on its object, then lost near again
    Scene sc;
    start(sc, near);
    for (int k = 0; k < 20; ++k)
      sc.s.associate({{3, near}}, Correction::Never, 16, rules, sc.id, likeness);
    sc.s.tracks()[0].box = face + cv::Point2d(0, 25);  // drifted: the detections miss it
    for (int k = 0; k < 3; ++k)
      sc.s.associate({{5, face}, {3, near}}, Correction::Never, 16, rules, sc.id, likeness);
    ASSERT_EQ(ids(sc.s), (std::vector<unsigned>{1, 2})) << "taken over";
    ASSERT_FALSE(sc.s.tracks()[0].starved);
    EXPECT_EQ(roundsToEnd(sc, {{3, near}}), int(end)) << "the count starts again";
  }
  {  // the neighbour is lost too: neither has a followed track near
    Scene sc;
    start(sc, near);
    for (int k = 0; k < 100; ++k)
      sc.s.associate({}, Correction::Never, 16, rules, sc.id, likeness);
    EXPECT_EQ(ids(sc.s), (std::vector<unsigned>{1, 2})) << "both alone, both waiting";
  }
}

// When max_tracks run, the lost track nearest its end makes way for a birth: not a lone one
// lost longer, which has more rounds left.
TEST(AloneRounds, TheLostTrackNearestItsEndMakesWay) {
  const DetectionRules rules;
  const cv::Rect2d lone(50, 50, 40, 40), crowded(400, 50, 40, 40), neighbour(460, 50, 40, 40),
      newcomer(200, 300, 40, 40);
  auto likeness = [](Track&, const cv::Rect2d&) { return 0.9; };
  TrackSet s;
  unsigned n = 1;
  auto id = [&n] { return n++; };
  for (int k = 0; k < 3; ++k)
    s.associate({{1, lone}, {2, crowded}, {3, neighbour}}, Correction::Never, 3, rules, id,
                likeness);
  for (int k = 0; k < 5; ++k)  // the lone one's detections stop first
    s.associate({{2, crowded}, {3, neighbour}}, Correction::Never, 3, rules, id, likeness);
  for (int k = 0; k < 26; ++k)
    s.associate({{3, neighbour}}, Correction::Never, 3, rules, id, likeness);
  ASSERT_EQ(ids(s), (std::vector<unsigned>{1, 2, 3}));
  ASSERT_TRUE(s.tracks()[0].starved && s.tracks()[1].starved);
  EXPECT_EQ(s.associate({{3, neighbour}, {4, newcomer}}, Correction::Never, 3, rules, id,
                        likeness), 0u);
  EXPECT_EQ(ids(s), (std::vector<unsigned>{1, 3, 4})) << "track 2 had 3 rounds left, 1 had 269";
}
