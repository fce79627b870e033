// A MOTChallenge sequence (seqinfo.ini, img1/, gt/gt.txt, det/det.txt) and the runs scored on
// it: the references (SORT, IOU tracker) and an element fed the public detections as upstream
// ROI meta through the real element path.
#pragma once

#include <string>
#include <vector>

#include "mot_baselines.h"

namespace swarmtrack::eval {

struct MotSequence {
  std::string name, dir;
  int frames = 0, fps = 25;
  cv::Size size;
  std::vector<MotBox> truth;              // 0-based pixels; conf 0 rows marked ignore
  std::map<int, std::vector<Detection2d>> detections;  // all of them, 0-based pixels
};

// Reads `dir`; false (with `why`) when it is not such a sequence.
bool loadMotSequence(const std::string& dir, MotSequence* out, std::string* why);
// The sequences of `root` (folders with a seqinfo.ini), by name.
std::vector<std::string> motSequenceDirs(const std::string& root);

// What the trackers get: detections with score >= `min_score`, on frames 1, 1 + every, ...
MotInput motInput(const MotSequence& s, double min_score, int every);

// The element line run on the sequence, given `in`'s detections on their frames as ROI meta
// of roi_type "det" (add roi-from=det to the line); its tracks that are not lost, per frame.
// `ms_per_frame`: the time spent in the element. Empty with `why` set if it could not run.
std::vector<MotBox> runElementOnMot(const MotSequence& s, const MotInput& in,
                                    const std::string& element_line, double* ms_per_frame,
                                    std::string* why);

}  // namespace swarmtrack::eval
