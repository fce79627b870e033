#include "track_set.h"

#include <algorithm>
#include <cmath>

#include "swarmtrack/assignment.h"
#include "swarmtrack/geometry.h"

namespace swarmtrack {

const char* endReasonName(EndReason reason) {
  switch (reason) {
    case EndReason::Removed: return "removed";
    case EndReason::Reset: return "reset";
    case EndReason::LostTimeout: return "lost-timeout";
    case EndReason::OutsideFrame: return "outside-frame";
    case EndReason::Failed: return "failed";
    case EndReason::NewStream: return "new-stream";
    case EndReason::NoDetections: return "no-detections";
    case EndReason::Merged: return "merged";
    case EndReason::Unconfirmed: return "unconfirmed";
  }
  return "unknown";
}

double overlap(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter > 0 ? inter / (a.area() + b.area() - inter) : 0.0;
}

bool isFeatureless(const cv::Mat& bgr, const cv::Rect2d& box) {
  const cv::Rect r = cv::Rect(box) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.empty()) return true;
  cv::Scalar mean, sd;
  cv::meanStdDev(bgr(r), mean, sd);
  return sd[0] <= kFlatLevels && sd[1] <= kFlatLevels && sd[2] <= kFlatLevels;
}

namespace {
constexpr unsigned kRuleFrames = 3;  // confirming and going lost take at least this many frames
}

unsigned DetectionRules::roundsFor(unsigned interval) {
  constexpr unsigned kLeastRounds = 2;
  return std::max(kLeastRounds, doubtRoundsFor(interval));
}

unsigned DetectionRules::doubtRoundsFor(unsigned interval) {
  if (interval == 0) return kRuleFrames;  // as if on every frame
  return (kRuleFrames + interval - 1) / interval;
}

// The rounds a detector run every `interval` frames makes in `frames` frames, rounded up.
static unsigned roundsIn(unsigned frames, unsigned interval) {
  const unsigned every = std::max(1u, interval);
  return (frames + every - 1) / every;
}

unsigned DetectionRules::endRoundsFor(unsigned interval) {
  return std::max(roundsFor(interval), roundsIn(kEndFrames, interval));
}

unsigned DetectionRules::endAloneRoundsFor(unsigned interval) {
  return std::max(endRoundsFor(interval), roundsIn(kAloneEndFrames, interval));
}

DetectionRules DetectionRules::resolved(unsigned interval) const {
  DetectionRules r = *this;
  if (!r.alone_end_rounds)
    r.alone_end_rounds = r.end_rounds ? r.end_rounds : endAloneRoundsFor(interval);
  if (!r.confirm_rounds) r.confirm_rounds = roundsFor(interval);
  if (!r.end_rounds) r.end_rounds = endRoundsFor(interval);
  if (!r.doubt_rounds) r.doubt_rounds = r.lost_rounds ? r.lost_rounds : doubtRoundsFor(interval);
  if (!r.lost_rounds) r.lost_rounds = roundsFor(interval);
  return r;
}

void Track::rearm(const cv::Rect2d& from, bool fresh) {
  target.discard();
  box = from;
  need_init = true;
  corrected = false;
  lost = false;
  lost_for = 0;
  waiting = false;
  lost_at_flush = false;
  if (fresh) started = warned_waiting = false;
  trail.clear();
}

void Track::correct(const cv::Rect2d& detection) {
  const bool was_lost = lost;
  const bool warned = warned_waiting;  // a track warns once that its box is flat
  rearm(detection, true);
  warned_waiting = warned;
  corrected = true;
  lost = was_lost;  // a lost track found by a detection says so (a found message)
}

void Track::flush() {
  if (!started || need_init || !target.built()) return;  // it starts from its box anyway
  target.flush();
  lost_at_flush = !lost;
  trail.clear();
}

void Track::record(const Estimate& e) {
  estimate = e;
  box = e.box;
  lost_changed = e.lost != lost;
  lost = e.lost;
  lost_for = e.lost ? lost_for + 1 : 0;
  ++age;
  trail.push(cv::Point2f(float(e.centre.x), float(e.centre.y)));
}

void TrackSet::end(unsigned id, EndReason reason) {
  auto it = std::find_if(tracks_.begin(), tracks_.end(),
                         [id](const Track& t) { return t.id == id; });
  if (it == tracks_.end()) return;
  ended_.push_back({std::move(*it), reason});
  tracks_.erase(it);
}

void TrackSet::endAll(EndReason reason) {
  for (Track& t : tracks_) ended_.push_back({std::move(t), reason});
  tracks_.clear();
}

void TrackSet::follow(const std::vector<TargetRequest>& targets) {
  auto wanted = [&](unsigned id) {
    return std::any_of(targets.begin(), targets.end(),
                       [id](const TargetRequest& r) { return r.id == id; });
  };
  for (size_t i = tracks_.size(); i-- > 0;)
    if (!tracks_[i].seeded && !wanted(tracks_[i].id)) end(tracks_[i].id, EndReason::Removed);
  for (const TargetRequest& r : targets) {
    if (std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.id == r.id; }))
      continue;
    Track t;
    t.id = r.id;
    t.target_box = t.box = r.box;
    tracks_.push_back(std::move(t));
  }
}

void TrackSet::restart() {
  for (size_t i = tracks_.size(); i-- > 0;)
    if (tracks_[i].seeded) end(tracks_[i].id, EndReason::NewStream);
  rearm(true);
}

void TrackSet::rearm(bool from_start) {
  for (Track& t : tracks_) t.rearm(from_start ? t.target_box : t.box, from_start);
}

void TrackSet::flush() {
  for (Track& t : tracks_) t.flush();
}

void TrackSet::rescale(cv::Size from, cv::Size to) {
  const double sx = double(to.width) / from.width, sy = double(to.height) / from.height;
  auto scale = [&](const cv::Rect2d& b) {
    return cv::Rect2d(b.x * sx, b.y * sy, b.width * sx, b.height * sy);
  };
  for (Track& t : tracks_) {
    t.target_box = scale(t.target_box);
    t.rearm(scale(t.box));
  }
}

cv::Mat TrackSet::costs(const std::vector<Detection>& detections, const Likeness& likeness) {
  // Each track where it should be now: its last box, moved on by its velocity.
  const int rows = int(detections.size()), cols = int(tracks_.size());
  // The buffer grows only (no allocation a round); an empty matrix needs none.
  if (rows > 0 && cols > 0 && (cost_buffer_.rows < rows || cost_buffer_.cols < cols))
    cost_buffer_.create(std::max(rows, cost_buffer_.rows), std::max(cols, cost_buffer_.cols),
                        CV_64F);
  cv::Mat cost = rows > 0 && cols > 0 ? cost_buffer_(cv::Rect(0, 0, cols, rows))
                                      : cv::Mat(rows, cols, CV_64F);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      Track& t = tracks_[size_t(j)];
      const cv::Rect2d predicted = t.box + cv::Point2d(t.estimate.velocity);
      const cv::Rect2d& d = detections[size_t(i)].box;
      const double o = overlap(predicted, d);
      double& c = cost.at<double>(i, j);
      c = o >= kGate ? 1.0 - o : kForbidden;
      if (c < kForbidden && likeness) {
        const double like = likeness(t, d);
        c += kLikenessWeight * (1.0 - (like < 0 ? 0.5 : like));
        // A detection that looks nothing like the track is not its, however it overlaps
        // (a crowd, a group's box; it starts no track either, being covered); a track lost
        // for want of detections has drifted, so only a clear likeness vouches for it.
        if (like >= 0 && like < (t.starved ? kStarvedLikeness : kLeastLikeness)) c = kForbidden;
        // Nor does it take a detection another track overlaps too: in a crowd a lost track
        // would come back on a look-alike neighbour.
        if (t.starved && c < kForbidden && contested(size_t(j), d)) c = kForbidden;
      }
    }
  // A double of a lost track yields it the detections they could both take.
  for (int j = 0; j < cols; ++j) {
    if (!tracks_[size_t(j)].starved) continue;
    for (int k = 0; k < cols; ++k) {
      if (!isDouble(tracks_[size_t(k)], tracks_[size_t(j)])) continue;
      for (int i = 0; i < rows; ++i)
        if (cost.at<double>(i, j) < kForbidden && cost.at<double>(i, k) < kForbidden)
          cost.at<double>(i, k) += kDoubleYields;
    }
  }
  return cost;
}

int TrackSet::lostLookAlike(const cv::Rect2d& detection, const Likeness& likeness) {
  int best = -1, lone = -1;
  double best_like = kLeastLikeness, lone_overlap = kGate;
  const cv::Point2d at = centreOf(detection);
  const double reach = kReidentifyReach * std::hypot(detection.width, detection.height);
  for (size_t j = 0; j < tracks_.size(); ++j) {
    Track& lost = tracks_[j];
    if (!lost.starved || lost.matched) continue;
    if (cv::norm(centreOf(lost.box) - at) > reach) continue;
    const double like = likeness(lost, detection);
    if (like >= best_like) best = int(j), best_like = like;
    // Where nobody else is, a lost track still on the detection is its object, however its
    // look has changed (a face that turned away and back), or without a look at all.
    const double o = overlap(lost.box, detection);
    if (o >= lone_overlap && alone(j)) lone = int(j), lone_overlap = o;
  }
  return best >= 0 ? best : lone;
}

bool TrackSet::alone(size_t track) const {
  const Track& t = tracks_[track];
  const cv::Point2d at = centreOf(t.box);
  const double reach = kAloneReach * std::hypot(t.box.width, t.box.height);
  for (size_t k = 0; k < tracks_.size(); ++k) {
    const Track& o = tracks_[k];
    if (k != track && o.confirmed && !o.starved &&
        cv::norm(centreOf(o.box) - at) <= reach)
      return false;
  }
  return true;
}

void TrackSet::takeOver(Track& lost, const Detection& d) {
  lost.hits = 1;
  lost.missed = lost.missed_near = 0;
  lost.starved = lost.doubted = false;
  lost.correct(d.box);
  lost.parent_id = d.id;
}

bool TrackSet::isDouble(const Track& other, const Track& lost) {
  return &other != &lost && other.seeded && other.born_round > lost.starved_round &&
         overlap(other.box, lost.box) > kMerge;
}

size_t TrackSet::associate(const std::vector<Detection>& detections, Correction correction,
                           size_t max_tracks, const DetectionRules& given,
                           const std::function<unsigned()>& new_id,
                           const Likeness& likeness) {
  ++rounds_;
  const DetectionRules rules = given.resolved(0);  // fields left to choose: as every frame
  match_ = assignment_.solve(costs(detections, likeness), kForbidden);
  for (Track& t : tracks_) t.matched = false;
  for (int j : match_)
    if (j >= 0) tracks_[size_t(j)].matched = true;
  born_.clear();
  for (size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    if (match_[i] >= 0) {
      Track& t = tracks_[size_t(match_[i])];
      ++t.hits;
      t.missed = t.missed_near = 0;
      t.starved = t.doubted = false;
      if (!t.confirmed && t.hits >= rules.confirm_rounds) {
        const int j = likeness ? lostLookAlike(d.box, likeness) : -1;
        if (j >= 0) {  // the lost track goes on here, with its id; this one ends unseen
          t.matched = false;
          takeOver(tracks_[size_t(j)], d);
          tracks_[size_t(j)].matched = true;
          continue;
        }
        t.confirmed = true;
      }
      if (correction == Correction::Always || (correction == Correction::WhenLost && t.lost)) {
        t.correct(d.box);
      }
      t.parent_id = d.id;
      continue;
    }
    // A second detection of a tracked object starts nothing (a lost track is not sure), nor
    // a second box of an object another detection of this round starts a track on (a
    // detector without non-maximum suppression): both tracks would take a detection every
    // round, so neither would ever merge.
    auto covers = [&](const Track& t) { return overlap(t.box, d.box) > kGate; };
    if (std::any_of(tracks_.begin(), tracks_.end(),
                    [&](const Track& t) { return !t.starved && covers(t); }) ||
        std::any_of(born_.begin(), born_.end(), covers))
      continue;
    Track t;
    t.target_box = t.box = d.box;
    t.parent_id = d.id;
    t.seeded = true;
    t.born_round = rounds_;
    t.hits = 1;
    t.confirmed = rounds_ <= rules.confirm_rounds || t.hits >= rules.confirm_rounds;
    born_.push_back(std::move(t));
  }
  endUnmatched(rules);
  mergeDoubles();
  return admitBirths(max_tracks, new_id, rules);
}

void TrackSet::endUnmatched(const DetectionRules& rules) {
  // Seeded tracks no detection matched: a tentative one ends (its detection was a one-off),
  // a confirmed one is lost after lost_rounds rounds (doubt_rounds if its tracker does not
  // hold between rounds) and ends after end_rounds of them with another track near it, or
  // after alone_end_rounds in all.
  for (size_t j = tracks_.size(); j-- > 0;) {
    Track& t = tracks_[j];
    if (t.matched) continue;
    t.hits = 0;  // rounds in a row: a user's target's too
    if (!t.seeded) continue;
    ++t.missed;
    if (!t.confirmed) {
      end(t.id, EndReason::Unconfirmed);
      continue;
    }
    if (!alone(j)) ++t.missed_near;
    if (roundsLeft(t, rules) == 0) {
      end(t.id, EndReason::NoDetections);
      continue;
    }
    if (t.missed >= rules.lost_rounds && !t.starved) {
      t.starved = true;
      t.starved_round = rounds_;
    }
    if (!t.target.policy().holds_between_rounds && t.missed >= rules.doubt_rounds)
      t.doubted = true;
  }
}

void TrackSet::mergeDoubles() {
  // Two tracks on one object: the younger (seeded) one, which no detection of its own
  // matched for kMergeRounds rounds, ends; the older id goes on.
  for (size_t b = tracks_.size(); b-- > 1;) {
    Track& t = tracks_[b];
    const bool own = t.matched;
    const bool doubled = t.seeded && !own && std::any_of(tracks_.begin(), tracks_.begin() + long(b),
        [&](const Track& older) { return overlap(older.box, t.box) > kMerge; });
    t.doubled = doubled ? t.doubled + 1 : 0;
    if (t.doubled >= kMergeRounds)
      end(t.id, t.confirmed ? EndReason::Merged : EndReason::Unconfirmed);
  }
}

size_t TrackSet::admitBirths(size_t max_tracks, const std::function<unsigned()>& new_id,
                             const DetectionRules& rules) {
  // Room for the births: the track lost for want of detections nearest its end makes way,
  // or the birth is refused.
  size_t refused = 0;
  for (Track& t : born_) {
    if (tracks_.size() >= max_tracks && !evictNearestEnd(rules)) {
      ++refused;
      continue;
    }
    t.id = new_id();
    tracks_.push_back(std::move(t));
  }
  return refused;
}

bool TrackSet::contested(size_t track, const cv::Rect2d& detection) const {
  const Track& lost = tracks_[track];
  for (size_t k = 0; k < tracks_.size(); ++k) {
    const Track& other = tracks_[k];
    if (k == track || overlap(other.box, detection) < kGate) continue;
    if (isDouble(other, lost)) continue;
    return true;
  }
  return false;
}

unsigned TrackSet::roundsLeft(const Track& t, const DetectionRules& rules) {
  const unsigned near = rules.end_rounds - std::min(rules.end_rounds, t.missed_near);
  const unsigned all = rules.alone_end_rounds - std::min(rules.alone_end_rounds, t.missed);
  return std::min(near, all);
}

bool TrackSet::evictNearestEnd(const DetectionRules& rules) {
  const auto lost = std::min_element(tracks_.begin(), tracks_.end(),
      [&](const Track& a, const Track& b) { return a.starved > b.starved ||
          (a.starved == b.starved && roundsLeft(a, rules) < roundsLeft(b, rules)); });
  if (lost == tracks_.end() || !lost->starved) return false;
  end(lost->id, EndReason::NoDetections);
  return true;
}

void TrackSet::clipStarting(cv::Size frame) {
  const cv::Rect2d frame_rect(0, 0, frame.width, frame.height);
  for (size_t i = tracks_.size(); i-- > 0;) {
    Track& t = tracks_[i];
    if (!t.need_init) continue;
    const cv::Rect2d clipped = t.box & frame_rect;
    if (clipped.width < 1 || clipped.height < 1) {
      t.estimate = Estimate();  // never followed: its box as given, and no confidence
      t.estimate.box = t.box;
      t.estimate.centre = centreOf(t.box);
      t.estimate.confidence = 0.0;
      t.estimate.lost = true;
      end(t.id, EndReason::OutsideFrame);
      continue;
    }
    t.box = clipped;
  }
}

void TrackSet::endFailedAndTimedOut(unsigned timeout) {
  for (size_t i = tracks_.size(); i-- > 0;) {
    const Track& t = tracks_[i];
    if (!t.failure.empty()) end(t.id, EndReason::Failed);
    else if (timeout > 0 && t.lost_for >= timeout) end(t.id, EndReason::LostTimeout);
  }
}

}  // namespace swarmtrack
