#include "mot_metrics.h"

#include <algorithm>
#include <map>
#include <utility>

#include "metrics.h"
#include "swarmtrack/assignment.h"

namespace swarmtrack::eval {

double MotScore::mota() const {
  return truth > 0 ? 1.0 - double(misses + false_positives + switches) / double(truth) : 0.0;
}

double MotScore::idf1() const {
  return truth + tracked > 0 ? 2.0 * double(id_true_positives) / double(truth + tracked) : 0.0;
}

MotScore& MotScore::operator+=(const MotScore& o) {
  truth += o.truth;
  tracked += o.tracked;
  matches += o.matches;
  misses += o.misses;
  false_positives += o.false_positives;
  switches += o.switches;
  id_true_positives += o.id_true_positives;
  return *this;
}

namespace {

constexpr double kForbidden = 1e18;

std::map<int, std::vector<const MotBox*>> byFrame(const std::vector<MotBox>& boxes) {
  std::map<int, std::vector<const MotBox*>> out;
  for (const MotBox& b : boxes) out[b.frame].push_back(&b);
  return out;
}

// The tracker boxes on ignored truth leave the scoring (pairs at `thr`, optimal).
std::vector<const MotBox*> withoutIgnored(const std::vector<const MotBox*>& tracks,
                                          const std::vector<const MotBox*>& ignored, double thr) {
  if (ignored.empty() || tracks.empty()) return tracks;
  cv::Mat cost(int(ignored.size()), int(tracks.size()), CV_64F);
  for (int i = 0; i < cost.rows; ++i)
    for (int j = 0; j < cost.cols; ++j) {
      const double o = iou(ignored[size_t(i)]->box, tracks[size_t(j)]->box);
      cost.at<double>(i, j) = o >= thr ? 1.0 - o : kForbidden;
    }
  std::vector<char> drop(tracks.size(), 0);
  for (int j : assignMinCost(cost, kForbidden))
    if (j >= 0) drop[size_t(j)] = 1;
  std::vector<const MotBox*> out;
  for (size_t j = 0; j < tracks.size(); ++j)
    if (!drop[j]) out.push_back(tracks[j]);
  return out;
}

}  // namespace

MotScore scoreMot(const std::vector<MotBox>& truth, const std::vector<MotBox>& tracks,
                  double thr) {
  MotScore s;
  const auto truth_at = byFrame(truth), tracks_at = byFrame(tracks);
  std::map<int, int> paired;     // truth id -> tracker id, as on the last frame
  std::map<int, int> last_seen;  // truth id -> the tracker id it was last matched to
  std::map<std::pair<int, int>, long> overlap_frames;  // (truth, tracker) frames matched at thr
  std::map<int, long> truth_boxes, track_boxes;
  std::vector<int> frames;
  for (const auto& [f, _] : truth_at) frames.push_back(f);
  for (const auto& [f, _] : tracks_at) frames.push_back(f);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());

  for (int f : frames) {
    std::vector<const MotBox*> gt, ignored, tr;
    if (auto it = truth_at.find(f); it != truth_at.end())
      for (const MotBox* b : it->second) (b->ignore ? ignored : gt).push_back(b);
    if (auto it = tracks_at.find(f); it != tracks_at.end()) tr = it->second;
    tr = withoutIgnored(tr, ignored, thr);
    s.truth += long(gt.size());
    s.tracked += long(tr.size());
    for (const MotBox* g : gt) ++truth_boxes[g->id];
    for (const MotBox* t : tr) ++track_boxes[t->id];
    // IDF1's counts: every (truth, tracker) pair overlapping on this frame.
    for (const MotBox* g : gt)
      for (const MotBox* t : tr)
        if (iou(g->box, t->box) >= thr) ++overlap_frames[{g->id, t->id}];

    // CLEAR MOT: last frame's pairs kept where they still hold.
    std::vector<int> gt_match(gt.size(), -1);
    std::vector<char> tr_used(tr.size(), 0);
    for (size_t i = 0; i < gt.size(); ++i) {
      auto p = paired.find(gt[i]->id);
      if (p == paired.end()) continue;
      for (size_t j = 0; j < tr.size(); ++j)
        if (!tr_used[j] && tr[j]->id == p->second && iou(gt[i]->box, tr[j]->box) >= thr) {
          gt_match[i] = int(j);
          tr_used[j] = 1;
        }
    }
    std::vector<size_t> free_gt, free_tr;
    for (size_t i = 0; i < gt.size(); ++i)
      if (gt_match[i] < 0) free_gt.push_back(i);
    for (size_t j = 0; j < tr.size(); ++j)
      if (!tr_used[j]) free_tr.push_back(j);
    if (!free_gt.empty() && !free_tr.empty()) {
      cv::Mat cost(int(free_gt.size()), int(free_tr.size()), CV_64F);
      for (int i = 0; i < cost.rows; ++i)
        for (int j = 0; j < cost.cols; ++j) {
          const double o = iou(gt[free_gt[size_t(i)]]->box, tr[free_tr[size_t(j)]]->box);
          cost.at<double>(i, j) = o >= thr ? 1.0 - o : kForbidden;
        }
      const std::vector<int> a = assignMinCost(cost, kForbidden);
      for (size_t i = 0; i < a.size(); ++i)
        if (a[i] >= 0) gt_match[free_gt[i]] = int(free_tr[size_t(a[i])]);
    }
    paired.clear();
    for (size_t i = 0; i < gt.size(); ++i) {
      if (gt_match[i] < 0) {
        ++s.misses;
        continue;
      }
      const int g = gt[i]->id, t = tr[size_t(gt_match[i])]->id;
      ++s.matches;
      if (auto last = last_seen.find(g); last != last_seen.end() && last->second != t) ++s.switches;
      last_seen[g] = t;
      paired[g] = t;
    }
    s.false_positives += long(tr.size()) - long(std::count_if(gt_match.begin(), gt_match.end(),
                                                              [](int j) { return j >= 0; }));
  }

  // IDF1: identities paired one to one so that the frames they share are most.
  std::vector<int> gt_ids, tr_ids;
  for (const auto& [id, _] : truth_boxes) gt_ids.push_back(id);
  for (const auto& [id, _] : track_boxes) tr_ids.push_back(id);
  if (!gt_ids.empty() && !tr_ids.empty()) {
    cv::Mat cost(int(gt_ids.size()), int(tr_ids.size()), CV_64F, cv::Scalar(kForbidden));
    for (const auto& [pair, n] : overlap_frames) {
      const int i = int(std::lower_bound(gt_ids.begin(), gt_ids.end(), pair.first) - gt_ids.begin());
      const int j = int(std::lower_bound(tr_ids.begin(), tr_ids.end(), pair.second) - tr_ids.begin());
      cost.at<double>(i, j) = -double(n);
    }
    const std::vector<int> a = assignMinCost(cost, kForbidden);
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i] >= 0) s.id_true_positives += long(-cost.at<double>(int(i), a[i]));
  }
  return s;
}

}  // namespace swarmtrack::eval
