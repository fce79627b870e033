// Scores of multi-object tracking as the MOTChallenge benchmark gives them: CLEAR MOT (MOTA:
// misses, false positives, identity switches; Bernardin and Stiefelhagen 2008) and IDF1 (the
// F1 of the best one-to-one pairing of true and tracked identities; Ristani et al. 2016).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace swarmtrack::eval {

// One box of one identity on one frame (ground truth or a tracker's output).
struct MotBox {
  int frame = 0;
  int id = 0;
  cv::Rect2d box;
  bool ignore = false;  // ground truth not to score (MOTChallenge's conf 0)
  double confidence = 1.0;  // a tracker's, as it reported it (the baselines report none)
};

struct MotScore {
  long truth = 0;     // ground-truth boxes scored
  long tracked = 0;   // tracker boxes scored (those on ignored truth left out)
  long matches = 0, misses = 0, false_positives = 0, switches = 0;
  long id_true_positives = 0;
  double mota() const;
  double idf1() const;
  MotScore& operator+=(const MotScore& o);  // pooling sequences
};

// Per frame, a tracker box matches a ground-truth box at IoU >= `iou`: the last frame's
// pairs first where they still hold, then the optimal assignment of the rest; a truth matched
// to another tracker identity than the one it last had is a switch. Tracker boxes matching
// an ignored truth box are left out, as the benchmark does.
MotScore scoreMot(const std::vector<MotBox>& truth, const std::vector<MotBox>& tracks,
                  double iou = 0.5);

}  // namespace swarmtrack::eval
