// The reference points of detection-driven tracking, run on the same detections as the
// elements: SORT (Bewley et al. 2016: a constant-velocity Kalman filter on centre, area and
// aspect, and a Hungarian assignment on IoU) and the IOU tracker (Bochinski et al. 2017:
// each track takes the detection that overlaps it most). Written after the papers.
#pragma once

#include <map>
#include <vector>

#include "mot_metrics.h"

namespace swarmtrack::eval {

struct Detection2d {
  cv::Rect2d box;
  double score = 0.0;
};

// Detections by frame (frames with none may be missing). `rounds`: the frames the detector
// ran on (with detections every K frames, 1, 1 + K, ...): only they bring detections.
struct MotInput {
  int frames = 0;
  std::map<int, std::vector<Detection2d>> detections;
  int every = 1;  // a detector round every this many frames, from frame 1
  bool round(int frame) const { return (frame - 1) % every == 0; }
};

struct SortParams {
  int max_age = 1;      // rounds a track may go unmatched
  int min_hits = 3;     // rounds matched in a row before it is reported
  double iou = 0.3;     // least overlap of a match
};
// Between rounds SORT reports its prediction of the tracks that are reported.
std::vector<MotBox> runSort(const MotInput& in, const SortParams& p = {});

struct IouTrackerParams {
  double sigma_iou = 0.5;  // least overlap to extend a track
  int t_min = 3;           // detections a track needs to be kept
};
std::vector<MotBox> runIouTracker(const MotInput& in, const IouTrackerParams& p = {});

}  // namespace swarmtrack::eval
