// The user's side of the targets: the boxes asked for (roi, action signals, the mouse), each
// with the track id it was given, and the tracks as the stream last reported them. Plain C++:
// the element keeps one under its object lock and hands changes to the streaming thread.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace swarmtrack {

struct TargetRequest {
  unsigned id = 0;
  cv::Rect2d box;
};

// A track as the stream reported it after a frame.
struct LiveTrack {
  unsigned id = 0;
  cv::Rect2d box;
  bool lost = false;
  bool operator==(const LiveTrack& o) const { return id == o.id && box == o.box && lost == o.lost; }
};

// Which of the user-visible lists a report changed (for `notify`).
struct ReportChanges {
  bool roi = false;     // targets ended and left the user's targets
  bool tracks = false;  // the live tracks moved, started, ended or changed lost
};

// What the streaming thread takes before a frame.
struct TargetChanges {
  bool targets_changed = false;     // `targets` is the new list of user targets
  std::vector<TargetRequest> targets;
  bool end_all = false;             // reset: detection-seeded tracks end too
  std::vector<unsigned> removed;    // detection-seeded tracks removed by id
};

class TargetRequests {
 public:
  // These boxes replace every user target, each with a new id (at most `max`; the rest are
  // left out). Returns the ids given.
  std::vector<unsigned> set(const std::vector<cv::Rect2d>& boxes, size_t max);
  // Every track ends, detection-seeded ones too.
  void clear();
  // One more target; its id, or 0 when `max` tracks already run or are asked for.
  unsigned add(const cv::Rect2d& box, size_t max);
  // The tracks that run or are asked for: the targets, and live detection-seeded tracks.
  size_t running() const;
  // Ends the target or detection-seeded track with this id (it leaves `tracks` at once);
  // whether there was one.
  bool remove(unsigned id);
  // An id for a track the element starts itself (from an upstream detection).
  unsigned newId() { return next_id_++; }

  // Streaming thread, before a frame: what changed since the last call (false: nothing).
  bool takeChanges(TargetChanges* out);
  // Streaming thread, after a frame: the live tracks, and the ids that ended on it (they
  // leave the user's targets, so they do not start again).
  ReportChanges report(const std::vector<LiveTrack>& live, const std::vector<unsigned>& ended);

  // The `roi` property: the user's targets as "x,y,w,h;...".
  std::string roi() const;
  // The `tracks` property: "id:x,y,w,h;..." for every live track, then every target asked
  // for and not started yet.
  std::string tracks() const;
  // How many tracks live after the last frame (lost ones included).
  size_t liveCount() const { return live_.size(); }

 private:
  std::vector<TargetRequest> targets_;
  std::vector<LiveTrack> live_;
  std::vector<unsigned> removed_;
  bool targets_changed_ = false;
  bool end_all_ = false;
  unsigned next_id_ = 1;
};

// "x,y,w,h" with up to 6 significant digits, locale-independent.
std::string boxToString(const cv::Rect2d& box);

}  // namespace swarmtrack
