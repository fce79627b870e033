// The feature detection network (thesis 4.2.1, 6.1.2): per-pixel features computed only inside
// a region of the frame (around the swarm), never over the whole frame.
#pragma once

#include <opencv2/core.hpp>
#include <array>
#include <vector>

#include "swarmtrack/kept_buffer.h"

namespace swarmtrack {

enum class Preprocess { None, Gaussian, Median, Bilateral };

// Which maps to build. Scents and intensities ask for the maps they read.
struct FeatureSet {
  bool gradient = false;   // Sobel magnitude, |grad| / 255 clipped to 0..1
  bool laplacian = false;  // Laplacian zero crossings where the Sobel magnitude exceeds 16
  bool lbp = false;        // simplified 8-neighbour LBP codes
  bool motion = false;     // |I(t) - I(t-1)| / 255 on grey levels
  bool salient = false;    // 1 within `salient_radius` of a KLT point, else 0
};

class FeatureMaps {
 public:
  // Builds the requested maps over `region` (clipped to the frame) of an 8-bit BGR frame,
  // which must outlive the reads of this frame's maps (unfiltered colours come from it).
  // Only the maps asked for are kept, each the size of the region with a small pad: memory
  // follows the work, not the frame. Buffers grow with the region and never shrink, so a
  // swarm of steady size allocates nothing per frame.
  void compute(const cv::Mat& frame, const cv::Rect& region, const FeatureSet& set,
               Preprocess preprocess, int gaussian_aperture, double salient_radius);
  // Forgets the previous frame (motion starts again from zero).
  void resetMotion() { previous_rect_ = cv::Rect(); }

  const cv::Rect& region() const { return region_; }

  // Accessors in frame coordinates; (x, y) must lie inside region().
  const cv::Vec3b& colour(int x, int y) const { return colour_.at<cv::Vec3b>(y - o_.y, x - o_.x); }
  // Row y of the colours from the region's left edge: [0] is (region().x, y).
  const cv::Vec3b* colourRow(int y) const {
    return colour_.ptr<cv::Vec3b>(y - o_.y) + (region_.x - o_.x);
  }
  float gradient(int x, int y) const { return gradient_.at<float>(y - o_.y, x - o_.x); }
  uint8_t zeroCrossing(int x, int y) const { return zero_crossing_.at<uint8_t>(y - o_.y, x - o_.x); }
  uint8_t lbp(int x, int y) const { return lbp_.at<uint8_t>(y - o_.y, x - o_.x); }
  float motion(int x, int y) const { return motion_.at<float>(y - o_.y, x - o_.x); }
  uint8_t salient(int x, int y) const { return salient_.at<uint8_t>(y - o_.y, x - o_.x); }

  // Bytes held by the buffers (for the memory test).
  size_t bytes() const;

 private:
  // compute()'s stages, over padded_: the colours (filtered or the frame's own), then from
  // the grey levels the gradient, the Laplacian's zero crossings, LBP codes, motion against
  // the previous frame and salient points.
  void computeColours(const cv::Mat& frame, Preprocess preprocess, int aperture);
  void computeGradient(cv::Size frame);
  void computeZeroCrossings(cv::Size frame);
  void computeLbp(cv::Size frame);
  void computeMotion(cv::Size frame);
  void computeSalient(cv::Size frame, double salient_radius);
  // A view of kept storage `which` (a Store).
  cv::Mat store(int which, cv::Size size, int type, cv::Size frame);

  cv::Rect region_, padded_;
  cv::Point o_;  // the padded region's top-left: buffers start there
  // Views of this frame's padded region into kept storage.
  cv::Mat colour_;  // the frame itself when unfiltered, else filtered_
  cv::Mat filtered_, grey_, dx_, dy_, raw_gradient_, gradient_, laplacian_, zero_crossing_,
      lbp_, motion_, difference_, salient_;
  // Kept storage behind each view but colour_.
  enum Store { kFiltered, kGrey, kDx, kDy, kRawGradient, kGradient, kLaplacian,
               kZeroCrossing, kLbp, kMotion, kDifference, kSalient, kStores };
  std::array<KeptBuffer, kStores> storage_;
  // The previous frame's grey levels, over previous_rect_ (empty: none).
  cv::Mat previous_grey_;
  KeptBuffer previous_storage_;
  cv::Rect previous_rect_;
  std::vector<cv::Point2f> corners_;
};

// Simplified LBP code of the 3x3 neighbourhood centred on (x, y) of an 8-bit grey image:
// bit k is set when neighbour k (clockwise from the top-left) is >= the centre.
uint8_t lbpCode(const cv::Mat& grey, int x, int y);

// Laplacian zero crossing at (x, y): the sign changes towards the right or lower neighbour and
// the gradient magnitude exceeds `min_gradient`.
bool isZeroCrossing(const cv::Mat& laplacian16s, const cv::Mat& gradient32f, int x, int y,
                    float min_gradient);

}  // namespace swarmtrack
