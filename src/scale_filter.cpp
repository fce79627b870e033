#include "swarmtrack/scale_filter.h"

#include <cmath>

#include "swarmtrack/geometry.h"
#include "swarmtrack/patch_matcher.h"

namespace swarmtrack {

namespace {
constexpr int kMaxTaps = 3;  // source pixels averaged per sample pixel and axis, at most

}  // namespace

void ScaleFilter::init(const cv::Mat& frame, const cv::Rect2d& box, bool colour,
                       const ScaleFilterParams& params) {
  CV_Assert(frame.type() == CV_8UC3 && box.width > 0 && box.height > 0);
  params_ = params;
  const ScaleFilterParams& p = params_;
  colour_ = colour;
  box_size_ = box.size();
  filter_ = CorrelationFilter(p.lambda);
  // The samples keep the box's proportions at about cells^2 cells.
  const double aspect = box.width / box.height;
  model_ = cv::Size(p.cell * std::max(2, int(std::lround(p.cells * std::sqrt(aspect)))),
                    p.cell * std::max(2, int(std::lround(p.cells / std::sqrt(aspect)))));
  const int dims = (model_.width / p.cell) * (model_.height / p.cell) *
                   CellFeatures::channels(colour_);
  factors_.resize(size_t(p.scales));
  for (int n = 0; n < p.scales; ++n)
    factors_[size_t(n)] = std::pow(p.step, n - (p.scales - 1) / 2.0);
  work_.resize(size_t(p.scales));
  samples_.resize(size_t(dims));
  for (auto& s : samples_) s.create(1, p.scales, CV_32F);
  window_.init(cv::Size(p.scales, 1), dims);
  estimate(frame, box.tl() + cv::Point2d(box.width / 2, box.height / 2), 1.0);
  filter_.train(window_, target_, 1.0);
}

// The samples come from one patch of the largest one, sampled once from the frame at the
// smallest one's resolution: one read of the frame instead of one per scale.
void ScaleFilter::sample(const cv::Mat& frame, cv::Point2d centre, double scale) {
  const double lo = factors_.front(), hi = factors_.back();
  const cv::Size all(int(std::ceil(model_.width * hi / lo)), int(std::ceil(model_.height * hi / lo)));
  const cv::Size2d largest = box_size_ * ((1 + params_.padding) * scale * hi);
  // The patch's exact frame size, so its pixels are the smallest sample's.
  const cv::Size2d exact(largest.width * all.width / (model_.width * hi / lo),
                         largest.height * all.height / (model_.height * hi / lo));
  sampler_.sample(frame, rectAround(centre, exact), all, all_, kMaxTaps);
  struct {
    cv::Point2d middle;
    double lo;
  } at{cv::Point2d(all.width / 2.0, all.height / 2.0), lo};
  // Each scale in its own workspace: in parallel, and the same whatever the threads. (The
  // lambda holds two pointers, so std::function keeps it without allocating.)
  cv::parallel_for_(cv::Range(0, int(factors_.size())), [this, &at](const cv::Range& range) {
    for (int n = range.start; n < range.end; ++n) {
      Workspace& w = work_[size_t(n)];
      const double f = factors_[size_t(n)] / at.lo;
      w.sampler.sample(all_, rectAround(at.middle, cv::Size2d(model_) * f), model_, w.patch,
                       kMaxTaps);
      w.features.compute(w.patch, params_.cell, colour_, w.maps);
      size_t d = 0;
      for (const cv::Mat& map : w.maps)
        for (int y = 0; y < map.rows; ++y) {
          const float* m = map.ptr<float>(y);
          for (int x = 0; x < map.cols; ++x) samples_[d++].at<float>(0, n) = m[x];
        }
    }
  });
  window_.transform(samples_);
}

double ScaleFilter::estimate(const cv::Mat& frame, cv::Point2d centre, double scale) {
  sample(frame, centre, scale);
  double best = (params_.scales - 1) / 2.0, found = 1.0;
  if (filter_.trained()) {
    filter_.respond(window_, response_);
    response_.convertTo(surface_, CV_32F, -1.0);
    cv::Point at;
    cv::minMaxLoc(surface_, nullptr, nullptr, &at);
    best = subPixelMinimum(surface_, at).x;
    found = std::pow(params_.step, best - (params_.scales - 1) / 2.0);
  }
  window_.gaussian(cv::Point2d(best, 0), params_.sigma, target_);
  return found;
}

}  // namespace swarmtrack
