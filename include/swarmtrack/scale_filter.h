// DSST's scale filter (Danelljan et al. 2014): a one-dimensional correlation filter over
// samples of the object at a range of scales, each sample a few gradient-orientation cells
// (plus colour) of the box with its outline. Its peak says how much the object grew or shrank.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "swarmtrack/cell_features.h"
#include "swarmtrack/correlation_filter.h"
#include "swarmtrack/square_sampler.h"

namespace swarmtrack {

struct ScaleFilterParams {
  int scales = 17;          // samples step^-8 .. step^8 of the box
  double step = 1.03;
  double sigma = 0.75;      // the target response's width, in scale steps (DSST's for 17)
  double rate = 0.025;      // learning rate
  int cells = 6;            // each sample: about cells x cells cells
  double padding = 0.5;     // ... of (1 + padding) times the box: with its outline
  int cell = 4;             // model pixels per cell
  double lambda = 1e-4;     // ridge regulariser
};

class ScaleFilter {
 public:
  // Learns the object of `box` (8-bit BGR frame); colour features only when `colour`.
  void init(const cv::Mat& frame, const cv::Rect2d& box, bool colour,
            const ScaleFilterParams& params);

  // The object's size around `centre` against `scale` times the first box's (1: unchanged).
  // The samples read stay for learn().
  double estimate(const cv::Mat& frame, cv::Point2d centre, double scale);
  // Learns the last estimate()'s samples, with their peak as the object's scale.
  void learn() { filter_.train(window_, target_, params_.rate); }

  // The largest scale sampled, against the one searched at.
  double largest() const { return factors_.back(); }

 private:
  void sample(const cv::Mat& frame, cv::Point2d centre, double scale);

  ScaleFilterParams params_;
  bool colour_ = true;
  cv::Size2d box_size_;
  cv::Size model_;               // model pixels of each sample
  std::vector<double> factors_;  // the scales sampled, against the one searched at
  struct Workspace {  // one scale's sample
    SquareSampler sampler;
    CellFeatures features;
    cv::Mat patch;
    std::vector<cv::Mat> maps;
  };
  SquareSampler sampler_;
  std::vector<Workspace> work_;
  cv::Mat all_, target_, response_, surface_;
  std::vector<cv::Mat> samples_;
  SpectralWindow window_;
  CorrelationFilter filter_;
};

}  // namespace swarmtrack
