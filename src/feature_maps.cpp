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

void FeatureMaps::allocate(const cv::Size& size) {
  if (size == size_) return;
  size_ = size;
  colour_.create(size, CV_8UC3);
  grey_.create(size, CV_8UC1);
  previous_grey_.create(size, CV_8UC1);
  dx_.create(size, CV_32FC1);
  dy_.create(size, CV_32FC1);
  raw_gradient_.create(size, CV_32FC1);
  gradient_.create(size, CV_32FC1);
  laplacian_.create(size, CV_16SC1);
  zero_crossing_.create(size, CV_8UC1);
  lbp_.create(size, CV_8UC1);
  motion_.create(size, CV_32FC1);
  difference_.create(size, CV_8UC1);
  salient_.create(size, CV_8UC1);
  have_previous_ = false;
}

void FeatureMaps::compute(const cv::Mat& frame, const cv::Rect& requested, const FeatureSet& set,
                          Preprocess preprocess, int gaussian_aperture, double salient_radius) {
  allocate(frame.size());
  const cv::Rect frame_rect(0, 0, frame.cols, frame.rows);
  region_ = requested & frame_rect;
  if (region_.empty()) return;

  // Filters read beyond the region: work on a padded copy and keep the inner part.
  const int aperture = gaussian_aperture | 1;
  const int pad = std::max(2, aperture / 2 + 1);
  const cv::Rect padded =
      cv::Rect(region_.x - pad, region_.y - pad, region_.width + 2 * pad,
               region_.height + 2 * pad) & frame_rect;
  // Unfiltered colours are read from the frame itself: no copy.
  colour_view_ = preprocess == Preprocess::None ? frame : colour_;
  cv::Mat src = frame(padded), colour = colour_view_(padded);
  switch (preprocess) {
    case Preprocess::None: break;
    case Preprocess::Gaussian: cv::GaussianBlur(src, colour, {aperture, aperture}, 0); break;
    case Preprocess::Median: cv::medianBlur(src, colour, 5); break;
    case Preprocess::Bilateral: cv::bilateralFilter(src, colour, 5, 64, 3); break;
  }

  const bool need_grey = set.gradient || set.laplacian || set.lbp || set.motion || set.salient;
  if (!need_grey) return;
  cv::Mat grey = grey_(padded);
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect inner = region_ - padded.tl();  // region in padded coordinates

  const bool need_gradient = set.gradient || set.laplacian;
  if (need_gradient) {
    cv::Mat dx = dx_(padded), dy = dy_(padded), raw = raw_gradient_(padded);
    cv::Sobel(grey, dx, CV_32F, 1, 0);
    cv::Sobel(grey, dy, CV_32F, 0, 1);
    cv::magnitude(dx, dy, raw);
    cv::Mat normalised = gradient_(region_);
    raw(inner).convertTo(normalised, CV_32F, 1.0 / 255.0);
    cv::min(normalised, 1.0, normalised);
  }
  if (set.laplacian) {
    cv::Mat lap = laplacian_(padded), raw = raw_gradient_(padded);
    cv::Laplacian(grey, lap, CV_16S);
    cv::Mat out = zero_crossing_(region_);
    for (int y = 0; y < inner.height; ++y)
      for (int x = 0; x < inner.width; ++x)
        out.at<uint8_t>(y, x) =
            isZeroCrossing(lap, raw, x + inner.x, y + inner.y, kMinZeroCrossingGradient);
  }
  if (set.lbp) {
    cv::Mat out = lbp_(region_);
    for (int y = 0; y < inner.height; ++y)
      for (int x = 0; x < inner.width; ++x)
        out.at<uint8_t>(y, x) = lbpCode(grey, x + inner.x, y + inner.y);
  }
  if (set.motion) {
    cv::Mat out = motion_(region_);
    if (have_previous_) {
      cv::Mat diff = difference_(region_);
      cv::absdiff(grey_(region_), previous_grey_(region_), diff);
      diff.convertTo(out, CV_32F, 1.0 / 255.0);
    } else {
      out.setTo(0.0f);
    }
    // Keep this frame's grey levels (the padded area too, for a region that moves).
    grey.copyTo(previous_grey_(padded));
    have_previous_ = true;
  }
  if (set.salient) {
    cv::Mat mask = salient_(region_);
    mask.setTo(0);
    const int max_corners = std::max(16, region_.area() / 64);
    cv::goodFeaturesToTrack(grey(inner), corners_, max_corners, 0.01, 3.0);
    const int radius = std::max(1, int(std::lround(salient_radius)));
    for (const auto& c : corners_)
      cv::circle(mask, cv::Point(cvRound(c.x), cvRound(c.y)), radius, cv::Scalar(1), cv::FILLED);
  }
}

}  // namespace swarmtrack
