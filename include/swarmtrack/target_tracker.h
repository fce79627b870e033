// One target, followed (issue 40): its tracker, the target's first look, the look hold, the
// verdict and the search that re-acquires it, put together once for every element.
//
// What is reported of the target on each frame, one formula:
//   confidence = (1 - w) x c + w x look
//     c     the tracker's own confidence (Estimate::confidence, 0..1 against its first
//           frames: ConfidenceScale for the swarm's comfort, the ragdoll's patches' mean);
//     look  the first look's evidence at the box (FirstLook::evidence), checked when the
//           tracker doubts itself, while lost and every TrackVerdict::kRefresh frames;
//     w     the tracker's policy (TargetPolicy::look_weight: 0.5 swarm, 0 ragdoll), and 0
//           while the target has no look (a flat first box);
//   lost    after LossDetector::lost_frames frames in a row below lost-threshold, found again
//           at found-threshold; and whenever the detector no longer supports the track.
// After a flush the tracker is not stepped (step() gives nothing: the element reports the
// box lost, with no confidence) until the first look, or the recent look taken where it was
// last followed, confirms the target where it was, or the first look finds it.
// Plain C++, without GStreamer.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "swarmtrack/first_look.h"
#include "swarmtrack/look_hold.h"
#include "swarmtrack/target_policy.h"
#include "swarmtrack/track_verdict.h"
#include "swarmtrack/tracker.h"

namespace swarmtrack {

class TargetTracker {
 public:
  // Takes `tracker`, judged by `policy`; the target starts with start().
  void build(std::unique_ptr<Tracker> tracker, const TargetPolicy& policy);
  // Lets the tracker go (it is built again for the next start); what the target looked like
  // stays until then.
  void discard();
  bool built() const { return tracker_ != nullptr; }
  // The tracker (built() only, as start(), step() and readRegion()).
  Tracker& tracker() { return *tracker_; }
  const Tracker& tracker() const { return *tracker_; }
  void setPolicy(const TargetPolicy& policy) { policy_ = policy; }
  const TargetPolicy& policy() const { return policy_; }
  void setThresholds(double lost, double found) { verdict_.setThresholds(lost, found); }

  // Starts on `box` of `frame` (8-bit BGR): the tracker, the first look, the hold and the
  // verdict. `corrected`: a detection restarts the same target, whose new look is learnt
  // against the background level already known.
  void start(const cv::Mat& frame, const cv::Rect2d& box, bool corrected = false);
  // Follows the target into `frame`: the tracker's update, the hold, the verdict; `starved`:
  // no detection supports the track any more, so it is lost. While lost, and if `reacquire`,
  // the first look searches the tile planSearch() chose beyond the tracker's window and
  // moves the tracker onto a find. After a flush: nothing until the first look confirms the
  // target at `box` (where it was, in `frame`'s pixels) or finds it (see flush()).
  std::optional<Estimate> step(const cv::Mat& frame, const cv::Rect2d& box, bool reacquire,
                               bool starved);
  // A flush (a seek): the target may be anywhere. The tracker keeps what it learnt but is
  // not stepped, so it learns nothing of what its box holds now, and the target is lost,
  // until its first look or its recent look (taken every kRememberEvery frames it was
  // followed at found-threshold or more) confirms it where it was (step() goes on at once),
  // or either look finds it within a box of there on the first frame after the flush (a
  // short seek), or the first look finds it anywhere later (the tracker is moved onto a
  // find, and found again once its confidence says so).
  void flush();
  bool resuming() const { return resuming_; }

  // How well the target's first look answers at `box` of `frame` (0..1); -1 with no look.
  // (Not const: the look keeps its scratch.)
  double likeness(const cv::Mat& frame, const cv::Rect2d& box);
  bool hasLook() const { return look_.ready(); }
  // The level a find of the look must reach (what the background's best look-alike did).
  double lookLevel() const { return look_.fineLevel(); }
  // The part of the next frame step() reads with the tracker.
  cv::Rect readRegion(const cv::Size& frame_size) const { return tracker_->readRegion(frame_size); }
  // Chooses the tile of the next frame the search reads beyond `tracked` (what the tracker
  // reads), for the target at `box`, and returns it; empty when it does not search
  // (`reacquire` off, and no flush). Once per frame, before step(), which searches it.
  cv::Rect planSearch(const cv::Size& frame_size, const cv::Rect& tracked, const cv::Rect2d& box,
                      bool reacquire);
  // Whether the last step moved the tracker onto a find of the search.
  bool relocated() const { return relocated_; }

  // A restart by a detection learns the new look of the same target; the level the
  // background set is kept rather than searched for again over the whole frame, but for one
  // restart in kLevelRefresh (the scene changes: never refreshed, a lost face was found
  // again in 33% of its frames against 79%; docs/design/detection-rounds.md#keep-level).
  static constexpr unsigned kLevelRefresh = 30;
  // Frames between two recent looks (FirstLook::remember), counting those the target is
  // followed at found-threshold or more.
  static constexpr int kRememberEvery = 10;

 private:
  // The first or the recent look confirms the target at `box` after a flush, or the search
  // finds it; whether the tracker steps on this frame.
  bool resume(const cv::Mat& frame, const cv::Rect2d& box);
  // The tracker onto a find of the search, the target having been at `from`.
  void moveTo(cv::Rect2d find, const cv::Rect2d& from, const cv::Mat& frame);

  std::unique_ptr<Tracker> tracker_;
  TargetPolicy policy_;
  FirstLook look_;
  LookHold hold_;
  TrackVerdict verdict_;
  unsigned restarts_ = 0;  // by detections, since the target was first built
  bool relocated_ = false;
  bool resuming_ = false;
  bool near_pending_ = false;  // after a flush, the look searches near the box first
  int since_remembered_ = 0;
};

}  // namespace swarmtrack
