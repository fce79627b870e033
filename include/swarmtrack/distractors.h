// A particle's memory of look-alikes (thesis 7.3: features chosen against the context). The
// places that came second to its match are remembered, and a search then prefers the place
// that is nearer the object's views than these distractors: the relative similarity of TLD's
// nearest-neighbour classifier (Kalal et al. 2012), on SSD distances.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "swarmtrack/patch_matcher.h"

namespace swarmtrack {

class Distractors {
 public:
  Distractors() = default;
  explicit Distractors(int capacity) : capacity_(std::max(0, capacity)) {}
  bool empty() const { return patches_.empty(); }
  size_t size() const { return patches_.size(); }
  // Remembers the patch of side `side` at the match's second place, if it has one; when full
  // it replaces the oldest.
  void add(const cv::Mat& frame, const Match& m, double side, int size, SquareSampler& sampler);
  // The best place in `window` given each view's SSD surface there (same sizes): the one whose
  // distance to the nearest view, over that plus `weight` times the distance to the nearest
  // distractor (none remembered: over that alone), is smallest. With `colour` (the object-
  // likeness of the colours at each place, 0..1, same size) that relative distance r is
  // blended with it as Staple blends its template and colour scores (Bertinetto et al. 2016):
  // the place with the smallest (1 - colour_weight) r + colour_weight (1 - colour).
  // m1/m2 are the nearest view's SSD at the best and second places; `*view` is the view
  // nearest at the best place and `*worst` the farthest view's SSD there.
  Match search(SearchWindow& window, const std::vector<cv::Mat>& view_surfaces,
               cv::Size templ, size_t* view, double* worst, const cv::Mat* colour = nullptr,
               double colour_weight = 0.0);

 private:
  int capacity_ = 0;
  size_t oldest_ = 0;
  std::vector<cv::Mat> patches_;
  cv::Mat nearest_, scratch_, distractor_, relative_;  // surfaces, reused every frame
};

}  // namespace swarmtrack
