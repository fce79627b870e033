// A discriminative visual process (thesis 7.3 item 2): a correlation filter that learns from
// its own window what answers high on the patch and low on the context around it, on
// gradient-orientation cells plus colour (CellFeatures), with a one-dimensional filter over
// scales beside it (DSST, Danelljan et al. 2014). The filter learnt on the first frame stays
// as the canonic view; the other one follows the object with a learning rate.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "swarmtrack/cell_features.h"
#include "swarmtrack/colour_response.h"
#include "swarmtrack/correlation_filter.h"
#include "swarmtrack/scale_filter.h"
#include "swarmtrack/square_sampler.h"

namespace swarmtrack {

struct CorrelationParams {
  // The window is (1 + padding) times the box on each side. KCF's 1.5 measured worse here
  // (docs/design/ragdoll.md#correlation-padding).
  double padding = 2.0;
  int cell = 4;             // model pixels per cell
  int cells = 24;           // the window is about cells x cells cells (its area kept)
  double sigma = 0.1;       // the target response's width, times the box's side in cells
  double lambda = 1e-4;     // ridge regulariser
  double rate = 0.02;       // learning rate of the translation filter
  int scales = 17;          // scale filter: samples 1.03^-8 .. 1.03^8 of the box
  double scale_step = 1.03;
  double scale_sigma = 0.75;  // the scale response's width, in scale steps (DSST's for 17)
  double scale_rate = 0.025;
  int scale_cells = 6;      // each scale sample: about scale_cells x scale_cells cells
  double scale_padding = 0.5;  // ... of (1 + scale_padding) times the box: with its outline
  // The colours' answer (ColourResponse) weighs this much in where the peak is (Staple's
  // 0.3); 0 places by the filter alone. Its histograms learn at colour_rate (Staple's 0.04),
  // the object's from the middle colour_inner of its box (Staple's inner padding of 0.2).
  // Measured in docs/design/ragdoll.md#colour-answer.
  double colour_merge = 0.3;
  double colour_rate = 0.04;
  double colour_inner = 0.8;
};

struct CorrelationMatch {
  cv::Point2d at;           // frame position of the response's peak
  cv::Point2d at2{-1, -1};  // the best other local peak (x < 0: none)
  double peak = 0.0;        // the response there (m1's counterpart: higher is better)
  double second = 0.0;      // the best other local peak's response (m2's)
  double sharpness = 0.0;   // peak-to-sidelobe ratio (Bolme et al.)
  double canonic = 0.0;     // the first frame's filter's response at `at`
  double scale = 1.0;       // the object's size against the size searched at
};

class CorrelationVisual {
 public:
  explicit CorrelationVisual(const CorrelationParams& params = {}) : params_(params) {}

  // Learns both filters on `box` of the first frame (8-bit BGR); colour features only when
  // the box has colour.
  void init(const cv::Mat& frame, const cv::Rect2d& box);

  // Searches the window around `centre` for the object at `scale` times the first box's size.
  // `last`, if given, is where the object was on the frame before, `centre` being where its
  // motion would have carried it: where the peak around `centre` is less sharp than a lost
  // object's (kLostSharpness), the object may have turned back or stopped, and the window
  // around `last` is searched too; the higher peak wins (docs/design/ragdoll.md#turning-back).
  CorrelationMatch locate(const cv::Mat& frame, cv::Point2d centre, double scale,
                          const cv::Point2d* last = nullptr);
  // Bolme et al.'s peak-to-sidelobe ratio of an occluded or lost object: about 7 (a tracked
  // one's is 20 to 60).
  static constexpr double kLostSharpness = 7.0;
  // Frame pixels per cell of the window at `scale`.
  double cellPixels(double scale) const { return pixel_scale_ * params_.cell * scale; }

  // Learns the object at `centre` and `scale` (where locate() found it): the translation
  // filter from a window centred there, the scale filter from the last locate()'s samples.
  void learn(const cv::Mat& frame, cv::Point2d centre, double scale);

  // Every frame pixel locate() around `centre` at `scale`, and learn() where it found the
  // object, may read (the element converts only these); a locate() given `last` reads
  // readRegion(last, scale) too.
  cv::Rect readRegion(cv::Point2d centre, double scale) const;

  bool colour() const { return colour_; }
  // The translation filter's cells: the working size every box is resampled to, about
  // CorrelationParams::cells on a side, whatever the box's size in the frame.
  cv::Size grid() const { return grid_; }
  // The colours' weight (CorrelationParams::colour_merge) from now on; turned on while
  // tracking, the colours are learnt at the next learn().
  void setColourMerge(double weight) { params_.colour_merge = weight; }

 private:
  cv::Rect2d windowAt(cv::Point2d centre, double scale) const;
  CorrelationMatch peakAround(const cv::Mat& frame, cv::Point2d centre, double scale);
  cv::Point2d sampleWindow(const cv::Mat& frame, cv::Point2d centre, double scale);
  cv::Point2d gridToFrame(cv::Point2d cell) const;  // of the last window
  cv::Point2d frameToGrid(cv::Point2d at) const;
  cv::Rect2d objectInPatch(cv::Point2d centre) const;  // the box at `centre`, in the last window
  const cv::Mat& mergedAnswer();  // the filter's and the colours' answers (Staple)

  CorrelationParams params_;
  bool colour_ = true;
  cv::Size2d box_size_;        // the first box
  double pixel_scale_ = 1.0;   // frame pixels per model pixel at scale 1
  double sigma_ = 1.0;         // cells
  cv::Size grid_;              // the translation filter's cells
  SquareSampler sampler_;
  CellFeatures features_;
  cv::Mat patch_, response_, surface_, target_;
  std::vector<cv::Mat> maps_;
  SpectralWindow window_;
  CorrelationFilter translation_, canonic_;
  ScaleFilter scale_;
  ColourResponse colours_;
  cv::Mat colour_answer_;
  cv::Rect2d last_window_;     // the window locate() read last
};

}  // namespace swarmtrack
