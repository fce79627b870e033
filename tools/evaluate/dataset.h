// OTB-style sequences: NAME/img/0001.jpg..., NAME/groundtruth_rect.txt (1-based x,y,w,h).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace swarmtrack::eval {

struct Sequence {
  std::string name, dir;
  std::vector<cv::Rect2d> truth;  // 0-based; NaN where the target is not visible
  int first = 1;                  // image number of truth[0] (later starts of --starts)
  int scale = 1;                  // frames upscaled this many times before the tracker
};

// The sequence started again at truth index `start` (temporal robustness, OTB's TRE).
Sequence startingAt(const Sequence& seq, size_t start);

// The sequence as seen upscaled `factor` times: its boxes multiplied (NaN kept).
Sequence scaledBy(const Sequence& seq, int factor);

// The sequence as seen at a K-th of its frame rate (`k` > 1): its frames first, first + k, ...
// as symbolic links numbered from 1 under `folder` (which must exist), and their truth. The
// target moves k times as far between frames. False if a link cannot be made.
bool everyKth(const Sequence& seq, int k, const std::string& folder, Sequence* out);
// Removes what everyKth() made under `folder`, and `folder`.
void removeEveryKth(const std::vector<Sequence>& made, const std::string& folder);

// Reads a ground-truth file's text (comma, tab or space separated). False when empty.
bool parseGroundTruth(const std::string& text, std::vector<cv::Rect2d>* truth);
bool loadSequence(const std::string& root, const std::string& name, Sequence* seq);
// Every folder of `root` with a groundtruth_rect.txt, sorted.
std::vector<std::string> listSequences(const std::string& root);

}  // namespace swarmtrack::eval
