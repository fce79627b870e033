#include "swarmtrack/target_tracker.h"

#include <cassert>

#include "swarmtrack/geometry.h"

namespace swarmtrack {

void TargetTracker::build(std::unique_ptr<Tracker> tracker, const TargetPolicy& policy) {
  tracker_ = std::move(tracker);
  policy_ = policy;
  resuming_ = near_pending_ = false;
}

void TargetTracker::discard() {
  tracker_.reset();
  relocated_ = resuming_ = near_pending_ = false;
}

void TargetTracker::start(const cv::Mat& frame, const cv::Rect2d& box, bool corrected) {
  assert(built());
  relocated_ = false;
  tracker_->init(frame, box);
  look_.learn(frame, box, corrected && ++restarts_ % kLevelRefresh != 0);
  hold_.start(box);
  verdict_.reset();
  resuming_ = near_pending_ = false;
  since_remembered_ = 0;
}

std::optional<Estimate> TargetTracker::step(const cv::Mat& frame, const cv::Rect2d& box,
                                            bool reacquire, bool starved) {
  assert(built());
  relocated_ = false;
  if (resuming_ && !resume(frame, box)) return std::nullopt;
  Estimate e = tracker_->update(frame);
  if (policy_.hold_to_look) hold_.step(look_, frame, *tracker_, e);
  verdict_.judge(look_, frame, policy_.look_weight, e);
  if (starved) e.lost = true;
  // Where it is followed as surely as a find needs, now and then, the look as it is now:
  // after a flush it knows the target where it was though it has changed since its first
  // frame. (Not merely not lost: a track drifting off is lost only frames later.)
  if (!e.lost && e.confidence >= verdict_.foundThreshold() &&
      ++since_remembered_ >= kRememberEvery) {
    look_.remember(frame, e.box);
    since_remembered_ = 0;
  }
  if (!reacquire) {
    look_.stop();
  } else if (const auto find = look_.step(frame, e.lost)) {
    moveTo(*find, e.box, frame);
  }
  return e;
}

void TargetTracker::flush() {
  resuming_ = near_pending_ = true;
  verdict_.markLost();
}

bool TargetTracker::resume(const cv::Mat& frame, const cv::Rect2d& box) {
  if (!look_.ready() || look_.confirms(frame, box) || look_.recalls(frame, box)) {
    // Without a look (a flat first box) only the tracker's confidence can tell: the verdict
    // stays lost until it reaches found-threshold.
    if (look_.ready()) verdict_.reset();
    resuming_ = near_pending_ = false;
    return true;
  }
  // The first frame after the flush: near where it was (the tile planned was that area);
  // without a find there, the sweep over the whole frame starts (from the next frame).
  std::optional<cv::Rect2d> find;
  if (near_pending_) {
    look_.stop();  // a sweep in progress planned no tile for this frame: it starts again
    find = look_.near(frame, box);
  }
  near_pending_ = false;
  if (!find) find = look_.step(frame, true);
  if (find) {
    moveTo(*find, box, frame);
    resuming_ = false;
  }
  return false;
}

void TargetTracker::moveTo(cv::Rect2d find, const cv::Rect2d& from, const cv::Mat& frame) {
  // A target of stripes found along them: every place there answers alike, and the search's
  // order would choose (the frame's top for vertical bars).
  const cv::Point2d was = centreOf(from), found = centreOf(find);
  const Vec2 to = look_.aperture().constrain(Vec2(was.x, was.y), Vec2(found.x, found.y),
                                             frame.size());
  find.x += to.x() - found.x;
  find.y += to.y() - found.y;
  tracker_->relocate(find & cv::Rect2d(0, 0, frame.cols, frame.rows));
  relocated_ = true;
}

double TargetTracker::likeness(const cv::Mat& frame, const cv::Rect2d& box) {
  return look_.ready() ? look_.evidence(frame, box) : -1.0;
}

cv::Rect TargetTracker::planSearch(const cv::Size& frame_size, const cv::Rect& tracked,
                                  const cv::Rect2d& box, bool reacquire) {
  if (!reacquire && !resuming_) return {};
  if (resuming_ && near_pending_) return look_.nearArea(frame_size, box);
  return look_.plan(frame_size, tracked, box.size());
}

}  // namespace swarmtrack
