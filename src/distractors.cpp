#include "swarmtrack/distractors.h"

#include <algorithm>

namespace swarmtrack {

namespace {
// How much a distractor's likeness counts against a place (measured in
// docs/design/ragdoll.md#distractor-weight).
constexpr float kDistractorWeight = 4.0f;
// An SSD of this much (10 levels RMS) in the denominator keeps flat places comparable.
constexpr float kFloor = 100.0f;

// Per-position minimum of `surfaces` into `out`.
void nearestOf(const std::vector<cv::Mat>& surfaces, cv::Mat& out) {
  surfaces[0].copyTo(out);
  for (size_t k = 1; k < surfaces.size(); ++k) cv::min(out, surfaces[k], out);
}
}  // namespace

void Distractors::add(const cv::Mat& frame, const Match& m, double side, int size,
                      SquareSampler& sampler) {
  if (capacity_ == 0 || m.at2.x < 0) return;
  if (patches_.size() < size_t(capacity_)) {
    patches_.emplace_back();
    samplePatch(frame, m.at2, side, size, patches_.back(), sampler);
    return;
  }
  samplePatch(frame, m.at2, side, size, patches_[oldest_], sampler);
  oldest_ = (oldest_ + 1) % patches_.size();
}

Match Distractors::search(SearchWindow& window, const std::vector<cv::Mat>& view_surfaces,
                          cv::Size templ, size_t* view, double* worst, const cv::Mat* colour,
                          double colour_weight) {
  CV_Assert(!view_surfaces.empty());
  nearestOf(view_surfaces, nearest_);
  for (size_t k = 0; k < patches_.size(); ++k) {
    window.ssd(patches_[k], k ? scratch_ : distractor_);
    if (k) cv::min(distractor_, scratch_, distractor_);
  }
  relative_.create(nearest_.size(), CV_32F);
  const bool blend = colour && colour_weight > 0.0;
  CV_Assert(!blend || colour->size() == nearest_.size());
  const float a = blend ? float(colour_weight) : 0.0f;
  for (int y = 0; y < nearest_.rows; ++y) {
    const float* near = nearest_.ptr<float>(y);
    const float* far = patches_.empty() ? nullptr : distractor_.ptr<float>(y);
    const float* like = blend ? colour->ptr<float>(y) : nullptr;
    float* out = relative_.ptr<float>(y);
    for (int x = 0; x < nearest_.cols; ++x) {
      const float unlike = far ? kDistractorWeight * far[x] : 0.0f;
      out[x] = near[x] / (near[x] + kFloor + unlike);
      if (like) out[x] = (1.0f - a) * out[x] + a * (1.0f - like[x]);
    }
  }
  cv::Point at, at2;
  double r1, r2;
  twoBestMinima(relative_, &at, &r1, &r2, 2, &at2);
  Match m;
  // Sub-pixel, as a plain match: a whole window pixel is side / template_size frame pixels
  // (4 for a 48-pixel root), and those steps are jitter in the root's Verlet velocity.
  m.at = window.toFrame(subPixelMinimum(relative_, at), templ);
  m.m1 = std::max(0.0f, nearest_.at<float>(at));
  m.m2 = at2.x >= 0 ? nearest_.at<float>(at2) : m.m1;
  if (at2.x >= 0) m.at2 = window.toFrame(at2, templ);
  *view = 0;
  *worst = view_surfaces[0].at<float>(at);
  for (size_t k = 1; k < view_surfaces.size(); ++k) {
    const double d = view_surfaces[k].at<float>(at);
    if (d < view_surfaces[*view].at<float>(at)) *view = k;
    *worst = std::max(*worst, d);
  }
  return m;
}

}  // namespace swarmtrack
