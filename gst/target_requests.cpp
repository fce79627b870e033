#include "target_requests.h"

#include <algorithm>
#include <glib.h>

namespace swarmtrack {

std::string boxToString(const cv::Rect2d& b) {
  gchar buf[4][G_ASCII_DTOSTR_BUF_SIZE];
  std::string out = g_ascii_formatd(buf[0], sizeof buf[0], "%.6g", b.x);
  out += ',';
  out += g_ascii_formatd(buf[1], sizeof buf[1], "%.6g", b.y);
  out += ',';
  out += g_ascii_formatd(buf[2], sizeof buf[2], "%.6g", b.width);
  out += ',';
  out += g_ascii_formatd(buf[3], sizeof buf[3], "%.6g", b.height);
  return out;
}

std::vector<unsigned> TargetRequests::set(const std::vector<cv::Rect2d>& boxes, size_t max) {
  targets_.clear();
  std::vector<unsigned> ids;
  for (size_t i = 0; i < boxes.size() && i < max; ++i) {
    targets_.push_back({next_id_++, boxes[i]});
    ids.push_back(targets_.back().id);
  }
  targets_changed_ = true;
  return ids;
}

void TargetRequests::clear() {
  targets_.clear();
  removed_.clear();
  targets_changed_ = true;
  end_all_ = true;
}

size_t TargetRequests::running() const {
  // Live tracks not among the targets (detection-seeded ones) count against the maximum too.
  size_t n = targets_.size();
  for (const LiveTrack& t : live_)
    if (std::none_of(targets_.begin(), targets_.end(),
                     [&](const TargetRequest& r) { return r.id == t.id; }))
      ++n;
  return n;
}

unsigned TargetRequests::add(const cv::Rect2d& box, size_t max) {
  if (running() >= max) return 0;
  targets_.push_back({next_id_++, box});
  targets_changed_ = true;
  return targets_.back().id;
}

bool TargetRequests::remove(unsigned id) {
  auto it = std::find_if(targets_.begin(), targets_.end(),
                         [id](const TargetRequest& r) { return r.id == id; });
  auto live = std::find_if(live_.begin(), live_.end(), [id](const LiveTrack& t) { return t.id == id; });
  const bool found = it != targets_.end() || live != live_.end();
  if (it != targets_.end()) {
    targets_.erase(it);
    targets_changed_ = true;
  } else if (live != live_.end() && std::find(removed_.begin(), removed_.end(), id) == removed_.end()) {
    removed_.push_back(id);
  }
  if (live != live_.end()) live_.erase(live);  // it ends on the next frame: not listed now
  return found;
}

bool TargetRequests::takeChanges(TargetChanges* out) {
  if (!targets_changed_ && !end_all_ && removed_.empty()) return false;
  out->targets_changed = targets_changed_;
  if (targets_changed_) out->targets = targets_;
  out->end_all = end_all_;
  out->removed.swap(removed_);
  removed_.clear();
  targets_changed_ = end_all_ = false;
  return true;
}

ReportChanges TargetRequests::report(const std::vector<LiveTrack>& live,
                                     const std::vector<unsigned>& ended) {
  ReportChanges changes;
  changes.tracks = live != live_ || !ended.empty();
  live_.assign(live.begin(), live.end());  // keeps its capacity: no allocation per frame
  if (ended.empty()) return changes;
  const size_t before = targets_.size();
  targets_.erase(std::remove_if(targets_.begin(), targets_.end(),
                                [&](const TargetRequest& r) {
                                  return std::find(ended.begin(), ended.end(), r.id) !=
                                         ended.end();
                                }),
                 targets_.end());
  changes.roi = targets_.size() != before;
  return changes;
}

std::string TargetRequests::roi() const {
  std::string out;
  for (const TargetRequest& t : targets_) out += (out.empty() ? "" : ";") + boxToString(t.box);
  return out;
}

std::string TargetRequests::tracks() const {
  std::string out;
  auto append = [&](unsigned id, const cv::Rect2d& box) {
    out += (out.empty() ? "" : ";") + std::to_string(id) + ":" + boxToString(box);
  };
  for (const LiveTrack& t : live_) append(t.id, t.box);
  for (const TargetRequest& r : targets_)
    if (std::none_of(live_.begin(), live_.end(),
                     [&](const LiveTrack& t) { return t.id == r.id; }))
      append(r.id, r.box);
  return out;
}

}  // namespace swarmtrack
