#include "swarmtrack/feature_maps.h"

#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {
constexpr float kMinZeroCrossingGradient = 16.0f;  // thesis 6.1.2, on the raw Sobel scale
}

uint8_t lbpCode(const cv::Mat& grey, int x, int y) {
  static const int dx[8] = {-1, 0, 1, 1, 1, 0, -1, -1};
  static const int dy[8] = {-1, -1, -1, 0, 1, 1, 1, 0};
  const uint8_t centre = grey.at<uint8_t>(y, x);
  uint8_t code = 0;
  for (int k = 0; k < 8; ++k) {
    const int nx = std::clamp(x + dx[k], 0, grey.cols - 1);
    const int ny = std::clamp(y + dy[k], 0, grey.rows - 1);
    if (grey.at<uint8_t>(ny, nx) >= centre) code |= uint8_t(1u << k);
  }
  return code;
}

bool isZeroCrossing(const cv::Mat& laplacian16s, const cv::Mat& gradient32f, int x, int y,
                    float min_gradient) {
  if (gradient32f.at<float>(y, x) <= min_gradient) return false;
  const int v = laplacian16s.at<int16_t>(y, x);
  const bool right = x + 1 < laplacian16s.cols && v * laplacian16s.at<int16_t>(y, x + 1) < 0;
  const bool below = y + 1 < laplacian16s.rows && v * laplacian16s.at<int16_t>(y + 1, x) < 0;
  return right || below;
}

size_t FeatureMaps::bytes() const {
  size_t n = previous_storage_.bytes();
  for (const KeptBuffer& b : storage_) n += b.bytes();
  return n;
}

cv::Mat FeatureMaps::store(int which, cv::Size size, int type, cv::Size frame) {
  return storage_[size_t(which)].view(size, type, frame);
}

void FeatureMaps::compute(const cv::Mat& frame, const cv::Rect& requested, const FeatureSet& set,
                          Preprocess preprocess, int gaussian_aperture, double salient_radius) {
  const cv::Rect frame_rect(0, 0, frame.cols, frame.rows);
  region_ = requested & frame_rect;
  if (region_.empty()) return;
  // Filters read beyond the region: work on a padded area and read only its inner part.
  const int aperture = gaussian_aperture | 1;
  const int pad = std::max(2, aperture / 2 + 1);
  padded_ = cv::Rect(region_.x - pad, region_.y - pad, region_.width + 2 * pad,
                     region_.height + 2 * pad) & frame_rect;
  o_ = padded_.tl();
  computeColours(frame, preprocess, aperture);

  const bool need_grey = set.gradient || set.laplacian || set.lbp || set.motion || set.salient;
  if (!need_grey) return;
  grey_ = store(kGrey, padded_.size(), CV_8UC1, frame.size());
  cv::cvtColor(colour_, grey_, cv::COLOR_BGR2GRAY);
  if (set.gradient || set.laplacian) computeGradient(frame.size());
  if (set.laplacian) computeZeroCrossings(frame.size());
  if (set.lbp) computeLbp(frame.size());
  if (set.motion) computeMotion(frame.size());
  if (set.salient) computeSalient(frame.size(), salient_radius);
}

void FeatureMaps::computeColours(const cv::Mat& frame, Preprocess preprocess, int aperture) {
  const cv::Mat src = frame(padded_);
  // Unfiltered colours are read from the frame itself: no copy.
  if (preprocess == Preprocess::None) {
    colour_ = src;
    return;
  }
  filtered_ = store(kFiltered, padded_.size(), CV_8UC3, frame.size());
  switch (preprocess) {
    case Preprocess::None: break;
    case Preprocess::Gaussian: cv::GaussianBlur(src, filtered_, {aperture, aperture}, 0); break;
    case Preprocess::Median: cv::medianBlur(src, filtered_, 5); break;
    case Preprocess::Bilateral: cv::bilateralFilter(src, filtered_, 5, 64, 3); break;
  }
  colour_ = filtered_;
}

void FeatureMaps::computeGradient(cv::Size frame) {
  const cv::Size size = padded_.size();
  dx_ = store(kDx, size, CV_32FC1, frame);
  dy_ = store(kDy, size, CV_32FC1, frame);
  raw_gradient_ = store(kRawGradient, size, CV_32FC1, frame);
  gradient_ = store(kGradient, size, CV_32FC1, frame);
  cv::Sobel(grey_, dx_, CV_32F, 1, 0);
  cv::Sobel(grey_, dy_, CV_32F, 0, 1);
  cv::magnitude(dx_, dy_, raw_gradient_);
  raw_gradient_.convertTo(gradient_, CV_32F, 1.0 / 255.0);
  cv::min(gradient_, 1.0, gradient_);
}

void FeatureMaps::computeZeroCrossings(cv::Size frame) {
  laplacian_ = store(kLaplacian, padded_.size(), CV_16SC1, frame);
  zero_crossing_ = store(kZeroCrossing, padded_.size(), CV_8UC1, frame);
  cv::Laplacian(grey_, laplacian_, CV_16S);
  const cv::Rect inner = region_ - o_;
  for (int y = inner.y; y < inner.y + inner.height; ++y)
    for (int x = inner.x; x < inner.x + inner.width; ++x)
      zero_crossing_.at<uint8_t>(y, x) =
          isZeroCrossing(laplacian_, raw_gradient_, x, y, kMinZeroCrossingGradient);
}

void FeatureMaps::computeLbp(cv::Size frame) {
  lbp_ = store(kLbp, padded_.size(), CV_8UC1, frame);
  const cv::Rect inner = region_ - o_;
  for (int y = inner.y; y < inner.y + inner.height; ++y)
    for (int x = inner.x; x < inner.x + inner.width; ++x)
      lbp_.at<uint8_t>(y, x) = lbpCode(grey_, x, y);
}

void FeatureMaps::computeMotion(cv::Size frame) {
  motion_ = store(kMotion, padded_.size(), CV_32FC1, frame);
  motion_.setTo(0.0f);
  // Motion only where the previous frame was read too.
  const cv::Rect both = previous_rect_ & padded_;
  if (!both.empty()) {
    difference_ = store(kDifference, both.size(), CV_8UC1, frame);
    cv::absdiff(grey_(both - o_), previous_grey_(both - previous_rect_.tl()), difference_);
    difference_.convertTo(motion_(both - o_), CV_32F, 1.0 / 255.0);
  }
  previous_grey_ = previous_storage_.view(padded_.size(), CV_8UC1, frame);
  grey_.copyTo(previous_grey_);
  previous_rect_ = padded_;
}

void FeatureMaps::computeSalient(cv::Size frame, double salient_radius) {
  salient_ = store(kSalient, padded_.size(), CV_8UC1, frame);
  salient_.setTo(0);
  const int max_corners = std::max(16, region_.area() / 64);
  cv::goodFeaturesToTrack(grey_(region_ - o_), corners_, max_corners, 0.01, 3.0);
  const int radius = std::max(1, int(std::lround(salient_radius)));
  cv::Mat mask = salient_(region_ - o_);
  for (const auto& c : corners_)
    cv::circle(mask, cv::Point(cvRound(c.x), cvRound(c.y)), radius, cv::Scalar(1), cv::FILLED);
}

}  // namespace swarmtrack
