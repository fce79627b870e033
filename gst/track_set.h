// The tracks an element runs, one core tracker each: they follow the user's targets, start
// from upstream detections, rescale with the picture, and end. Every ending goes through
// end(), which keeps the ended track (with its last estimate) and why, for the element to
// report. Plain C++, without GStreamer.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swarmtrack/assignment.h"
#include "swarmtrack/target_tracker.h"
#include "swarmtrack/working_scale.h"
#include "target_requests.h"

namespace swarmtrack {

enum class EndReason {
  Removed,       // the user removed it (remove-target, a new roi or set-target)
  Reset,         // the reset signal
  LostTimeout,   // lost for lost-timeout frames in a row
  OutsideFrame,  // its box has no pixel in the frame
  Failed,        // the core tracker failed (OpenCV raised an error)
  NewStream,     // a new stream started (STREAM_START): detection-seeded tracks end
  NoDetections,  // a detection-seeded track no detection matched for its rounds (DetectionRules)
  Merged,        // it followed the same object as an older track, which goes on
  Unconfirmed,   // a tentative track a round did not match (never reported: no message)
};
const char* endReasonName(EndReason reason);

// What a detection from upstream (roi-from) does to a track it overlaps.
enum class Correction { Never, WhenLost, Always };

struct Detection {
  int id = -1;  // the upstream meta's id
  cv::Rect2d box;
};

// The life of a detection-seeded track, in detection rounds (the frames the detector ran on).
// 0 in any field: chosen for the detector's interval (resolved()).
struct DetectionRules {
  // A new detection starts a tentative track, reported (with its id) once it was matched on
  // this many rounds in a row; in the stream's first rounds it is reported at once (as SORT).
  unsigned confirm_rounds = 0;
  // A confirmed track that no detection matches for this many rounds in a row is reported
  // lost (the visual tracker still carries it, and a detection that matches finds it again,
  // same id) ...
  unsigned lost_rounds = 0;
  // ... or, for a tracker that does not hold its object between rounds
  // (TargetPolicy::holds_between_rounds), reported lost after this many, matched meanwhile
  // as a followed track is (0: lost_rounds where it is set, else the rounds of three frames:
  // 3 on every frame, 1 from every 3rd frame on; docs/design/detection-rounds.md#doubt) ...
  unsigned doubt_rounds = 0;
  // ... and after this many it ends, counting only the rounds it was not alone (another
  // confirmed track, not starved, near it: TrackSet::alone) ...
  unsigned end_rounds = 0;
  // ... or after this many in all, alone or not (0: chosen for the interval where end_rounds
  // is too, else end_rounds).
  unsigned alone_end_rounds = 0;

  // For a detector run every `interval` frames (0: not known): confirming and going lost
  // (doubt_rounds aside) take at least three frames and at least two rounds (3 rounds with
  // detections on every frame, as SORT's min_hits; 2 from every other frame on: +0.03 MOTA
  // and IDF1 every 5th frame on TUD-Stadtmitte and KITTI-17,
  // docs/design/detection-rounds.md#interval); ending takes kEndFrames, so that a lost track
  // can be found again by its look when a detection of it returns
  // (docs/design/detection-rounds.md#reidentify), and kAloneEndFrames for a track alone.
  DetectionRules resolved(unsigned interval) const;
  static unsigned roundsFor(unsigned interval);
  static unsigned doubtRoundsFor(unsigned interval);
  static unsigned endRoundsFor(unsigned interval);
  // Frames without a detection before a track ends: 30 measured against 10 and 100 (every
  // frame), and against 50 and 150 with detections every 5th frame.
  static constexpr unsigned kEndFrames = 30;
  // A lost track with nobody near it has nobody to be confused with: it waits for its object
  // (a face the detector misses while it turns away) up to kAloneEndFrames (Girl with
  // facedetect: one id on the face in 38% of the frames it is detected -> 95%, 150 frames
  // the same; MOT scores identical: docs/design/detection-rounds.md#alone).
  static constexpr unsigned kAloneEndFrames = 300;
  static unsigned endAloneRoundsFor(unsigned interval);
};

// The centroid's recent path, oldest first, in a fixed ring (no allocation per frame).
class Trail {
 public:
  static constexpr size_t kLength = 256;  // the most trail-length can ask for
  void clear() { size_ = 0; }
  void push(cv::Point2f p) {
    points_[(head_ + size_) % kLength] = p;
    if (size_ < kLength) ++size_;
    else head_ = (head_ + 1) % kLength;
  }
  size_t size() const { return size_; }
  cv::Point2f operator[](size_t i) const { return points_[(head_ + i) % kLength]; }

 private:
  std::array<cv::Point2f, kLength> points_;
  size_t head_ = 0, size_ = 0;
};

struct Track {
  unsigned id = 0;
  // How the target is followed and judged: the core's, built by the element.
  TargetTracker target;
  // A large target works on the frame scaled down (chosen as it starts): its target tracker
  // sees `working` (the picture of its scale, shared by the tracks of that scale), in its
  // pixels; the rest of the track is in frame pixels.
  WorkingScale work;
  cv::Mat working;
  bool need_init = true;
  cv::Rect2d target_box;  // where it started (the user's box, or the detection's)
  cv::Rect2d box;         // where the target is now
  bool lost = false;
  bool lost_changed = false;  // on the last frame
  unsigned lost_for = 0;      // frames in a row
  int parent_id = -1;         // the upstream detection matched to it on this frame, or -1
  bool seeded = false;        // started by a detection rather than by the user
  Estimate estimate;          // the last frame's
  Trail trail;
  std::vector<ParticleSample> particles;
  std::vector<LinkSample> links;
  std::string failure;        // what the core said when it failed on this frame
  bool started = false;       // its core has been initialised from the box it was given
  bool waiting = false;       // that box is featureless: it waits for something to track
  bool warned_waiting = false;
  bool lost_at_flush = false;  // its lost message gives reason "flush"
  // Detection-driven life (DetectionRules): user tracks are confirmed from the start.
  bool confirmed = true;
  unsigned age = 0;     // frames it has been followed, since it started (a restart keeps it)
  bool matched = false;  // a detection matched it on the last round (associate())
  unsigned hits = 0;    // rounds in a row a detection matched it
  unsigned missed = 0;  // rounds in a row no detection did
  unsigned missed_near = 0;  // of those, the rounds it was not alone (TrackSet::alone)
  unsigned doubled = 0;  // rounds in a row unmatched on an older track's object
  bool starved = false;    // no detection matched it for lost_rounds rounds: reported lost
  // No detection matched it for doubt_rounds rounds, and its tracker does not hold between
  // rounds: reported lost, though it is still associated as a followed track is (it covers
  // its place against new tracks, is not taken over or evicted, and counts as near).
  bool doubted = false;
  // Reported lost because detections stopped matching it (starved or doubted).
  bool lostForWantOfDetections() const { return starved || doubted; }
  unsigned born_round = 0;   // the detection round it started on (seeded tracks)
  unsigned starved_round = 0;  // the round it was last reported lost for want of detections
  bool corrected = false;  // restarted from a matched detection (TargetTracker::start)

  // Starts again on the next frame from `from`: as a new track from a box it was given
  // (`fresh`: the user's or a detection's), or going on from where it is (a new picture size,
  // a flush, new settings).
  void rearm(const cv::Rect2d& from, bool fresh = false);
  // Starts again from a matched detection, learning its look anew (`corrected`); a lost
  // track is reported found on the next frame.
  void correct(const cv::Rect2d& detection);
  // A flush: a started track waits for its look to confirm a place
  // (TargetTracker::flush()); one not started yet (or waiting on a flat box) is left as it
  // is: it starts from its box.
  void flush();
  // Takes the core tracker's estimate of this frame.
  void record(const Estimate& e);
};

struct EndedTrack {
  Track track;
  EndReason reason;
};

class TrackSet {
 public:
  std::vector<Track>& tracks() { return tracks_; }
  const std::vector<Track>& tracks() const { return tracks_; }
  bool empty() const { return tracks_.empty(); }

  // The user's targets as they now stand: user tracks whose id is gone end (Removed), new
  // targets start. Detection-seeded tracks are kept.
  void follow(const std::vector<TargetRequest>& targets);
  // Ends the track with this id, if there is one.
  void end(unsigned id, EndReason reason);
  void endAll(EndReason reason);
  // A new stream: detection-seeded tracks end, user tracks start again from their boxes.
  void restart();
  // Every track starts again on the next frame, from its first box or from where it is.
  void rearm(bool from_start);
  // A flush (a seek): every track as Track::flush().
  void flush();
  // The picture changed size: boxes keep their place in it, and tracks start again there.
  void rescale(cv::Size from, cv::Size to);
  // A detection round: one optimal assignment of the detections to the tracks (IoU with each
  // track's predicted box, at least kGate); matched tracks are restarted as `correction`
  // says and count towards confirmation; seeded tracks no detection matched end as `rules`
  // say; the other detections start tentative tracks (up to `max_tracks`, for which the
  // track lost for want of detections nearest its end makes way; ids from `new_id`);
  // a seeded track on the same object as an older one ends (Merged). Returns how many
  // births max_tracks refused.
  // `likeness`, if given, says how well a detection looks like a track (the track's own first
  // look answering at the detection's box: 0..1, negative when the track has no look yet);
  // it is asked only for pairs inside the gate, and adds to their cost.
  using Likeness = std::function<double(Track&, const cv::Rect2d&)>;
  size_t associate(const std::vector<Detection>& detections, Correction correction,
                   size_t max_tracks, const DetectionRules& rules,
                   const std::function<unsigned()>& new_id, const Likeness& likeness = {});
  // The stream starts again (flush, new stream, READY): rounds are counted from 0.
  void resetRounds() { rounds_ = 0; }
  static constexpr double kGate = 0.3;   // least IoU of a match (SORT's)
  // What a match's unlikeness weighs against its overlap: cost = (1 - IoU) + weight x (1 -
  // likeness); a track with no look yet counts as half like (0.5 measured as 0 on
  // TUD-Stadtmitte and KITTI-17, 1 and 2 lower: docs/design/detection-rounds.md).
  static constexpr double kLikenessWeight = 0.5;
  // The least likeness of a match: below it the detection is someone else (0.2 gained
  // +0.02 MOTA and IDF1 on TUD-Stadtmitte and KITTI-17; docs/design/detection-rounds.md).
  static constexpr double kLeastLikeness = 0.2;
  // A track lost for want of detections (lost_rounds) matches a detection only where its
  // look answers at least this well, and no other track overlaps it: it may have drifted
  // onto someone else.
  static constexpr double kStarvedLikeness = 0.5;
  // What a lost track's double pays for a detection the lost track could take: more than
  // any difference of overlap and likeness, so the lost track has it (David with
  // end-rounds=300: one id on the face 79% -> 93%; docs/design/detection-rounds.md).
  static constexpr double kDoubleYields = 1.0;
  static constexpr double kMerge = 0.6;  // IoU above which two tracks follow one object
  // A tentative track about to be confirmed is a lost track found again, which goes on with
  // its id in its place, where the lost track's look answers at its detection at least
  // kLeastLikeness and the detection is within this many of its diagonals of the lost
  // track's box (1 measured against 0.5, 2 and 3 on TUD-Stadtmitte and KITTI-17:
  // docs/design/detection-rounds.md#reidentify).
  static constexpr double kReidentifyReach = 1.0;
  // A lost track is alone when no other confirmed track that is not lost has its centre
  // within this many of its diagonals of its centre (2 and 4 measured alike on TUD-Stadtmitte,
  // KITTI-17 and Girl, 1 a little lower on TUD + KITTI, with an earlier count of who is near:
  // docs/design/detection-rounds.md#alone).
  static constexpr double kAloneReach = 2.0;
  // Rounds in a row a track must go unmatched on an older one's object before it merges: two
  // people who cross each keep their own detection, a duplicate track has none (2 measured
  // alike on TUD-Stadtmitte and KITTI-17, docs/design/detection-rounds.md#merge-rounds).
  static constexpr unsigned kMergeRounds = 1;
  // Tracks about to start get their box clipped to the frame; those with no pixel in it end.
  void clipStarting(cv::Size frame);
  // Tracks whose core failed on the last frame end (Failed), and tracks lost for `timeout`
  // frames in a row end (LostTimeout; 0: never).
  void endFailedAndTimedOut(unsigned timeout);

  // The tracks ended since clearEnded(), in order.
  const std::vector<EndedTrack>& ended() const { return ended_; }
  void clearEnded() { ended_.clear(); }

 private:
  static constexpr double kForbidden = 1e18;  // the cost of a pair that may not be made
  // associate()'s steps: the cost of each detection (rows) with each track (columns), in a
  // view of cost_buffer_; the unmatched seeded tracks lost or ended; duplicates merged; the
  // births admitted (how many max_tracks refused).
  cv::Mat costs(const std::vector<Detection>& detections, const Likeness& likeness);
  void endUnmatched(const DetectionRules& rules);
  void mergeDoubles();
  size_t admitBirths(size_t max_tracks, const std::function<unsigned()>& new_id,
                     const DetectionRules& rules);
  // The track lost for want of detections, unmatched on this round, within kReidentifyReach
  // of `detection`, that looks most like it (at least kLeastLikeness); else the one alone
  // that overlaps it most (at least kGate); -1 if none.
  int lostLookAlike(const cv::Rect2d& detection, const Likeness& likeness);
  // Whether nothing is near `track` to be taken for its object (kAloneReach).
  bool alone(size_t track) const;
  // `lost` goes on from detection `d`, found again with its id.
  static void takeOver(Track& lost, const Detection& d);
  // Whether `other` started on `lost`'s own object since it was lost: its double, not a
  // neighbour.
  static bool isDouble(const Track& other, const Track& lost);
  // Whether a track other than `track` (its doubles aside) overlaps `detection` within the
  // gate.
  bool contested(size_t track, const cv::Rect2d& detection) const;
  // The rounds without a detection a confirmed seeded track has left before it ends.
  static unsigned roundsLeft(const Track& t, const DetectionRules& rules);
  // Ends the track lost for want of detections that is nearest its end, to make room for a
  // birth; false if no track is lost so.
  bool evictNearestEnd(const DetectionRules& rules);

  std::vector<Track> tracks_;
  std::vector<EndedTrack> ended_;
  unsigned rounds_ = 0;
  // Scratch of associate(), kept from round to round.
  cv::Mat cost_buffer_;
  MinCostAssignment assignment_;
  std::vector<Track> born_;
  std::vector<int> match_;
};

// Intersection over union of two boxes (0 when they do not meet).
double overlap(const cv::Rect2d& a, const cv::Rect2d& b);

// Whether `box` of the 8-bit BGR frame holds nothing a tracker could follow: every channel
// flat to within a few levels (a black, uniform or fading-in picture).
bool isFeatureless(const cv::Mat& bgr, const cv::Rect2d& box);

}  // namespace swarmtrack
