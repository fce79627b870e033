#include "swarmtrack/correlation_filter.h"

#include <cmath>

namespace swarmtrack {

namespace {

// cv::createHanningWindow needs both sides above 1: the scale filter's grid is one row.
cv::Mat hann(int n) {
  cv::Mat w(1, n, CV_32F);
  for (int i = 0; i < n; ++i)
    w.at<float>(i) = n > 1 ? float(0.5 - 0.5 * std::cos(2.0 * CV_PI * i / (n - 1))) : 1.0f;
  return w;
}

}  // namespace

void SpectralWindow::init(cv::Size grid, int channels) {
  CV_Assert(grid.width > 0 && grid.height > 0 && channels > 0);
  grid_ = grid;
  forward_ = cv::hal::DFT2D::create(grid.width, grid.height, CV_32F, 1, 2,
                                    cv::DFT_COMPLEX_OUTPUT, 0);
  backward_ = cv::hal::DFT2D::create(grid.width, grid.height, CV_32F, 2, 1,
                                     cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE, 0);
  window_ = hann(grid.height).t() * hann(grid.width);
  windowed_.create(grid, CV_32F);
  gauss_.create(grid, CV_32F);
  spectra_.resize(size_t(channels));
  if (grid.height == 1) {
    forward_rows_ = cv::hal::DFT2D::create(grid.width, channels, CV_32F, 1, 2,
                                           cv::DFT_COMPLEX_OUTPUT | cv::DFT_ROWS, 0);
    rows_windowed_.create(channels, grid.width, CV_32F);
    rows_spectra_.create(channels, grid.width, CV_32FC2);
    for (int l = 0; l < channels; ++l) spectra_[size_t(l)] = rows_spectra_.row(l);
  } else {
    forward_rows_.release();
    for (auto& s : spectra_) s.create(grid, CV_32FC2);
  }
}

void SpectralWindow::transform(const std::vector<cv::Mat>& features) {
  CV_Assert(features.size() == spectra_.size());
  if (forward_rows_) {
    const float* w = window_.ptr<float>();
    for (size_t l = 0; l < features.size(); ++l) {
      CV_Assert(features[l].size() == grid_ && features[l].type() == CV_32F);
      const float* f = features[l].ptr<float>();
      float* out = rows_windowed_.ptr<float>(int(l));
      for (int x = 0; x < grid_.width; ++x) out[x] = f[x] * w[x];
    }
    forward_rows_->apply(rows_windowed_.data, rows_windowed_.step, rows_spectra_.data,
                         rows_spectra_.step);
    return;
  }
  for (size_t l = 0; l < features.size(); ++l) {
    CV_Assert(features[l].size() == grid_ && features[l].type() == CV_32F);
    cv::multiply(features[l], window_, windowed_);
    forward_->apply(windowed_.data, windowed_.step, spectra_[l].data, spectra_[l].step);
  }
}

void SpectralWindow::gaussian(cv::Point2d centre, double sigma, cv::Mat& spectrum) {
  const double k = -0.5 / (sigma * sigma);
  for (int y = 0; y < grid_.height; ++y) {
    // The cyclic distance to the centre: the filter sees every shift as a wrap-around.
    const double dy = std::remainder(y - centre.y, double(grid_.height));
    for (int x = 0; x < grid_.width; ++x) {
      const double dx = std::remainder(x - centre.x, double(grid_.width));
      gauss_.at<float>(y, x) = float(std::exp(k * (dx * dx + dy * dy)));
    }
  }
  spectrum.create(grid_, CV_32FC2);
  forward_->apply(gauss_.data, gauss_.step, spectrum.data, spectrum.step);
}

void SpectralWindow::inverse(const cv::Mat& spectrum, cv::Mat& real) {
  real.create(grid_, CV_32F);
  backward_->apply(spectrum.data, spectrum.step, real.data, real.step);
}

void CorrelationFilter::train(const SpectralWindow& window, const cv::Mat& target, double rate) {
  const auto& F = window.spectra();
  const cv::Size grid = window.grid();
  if (num_.size() != F.size() || den_.size() != grid || rate >= 1.0) {
    rate = 1.0;  // start over: nothing of the old model (nor of fresh buffers) may remain
    num_.resize(F.size());
    for (auto& a : num_) {
      a.create(grid, CV_32FC2);
      a.setTo(0);
    }
    den_.create(grid, CV_32F);
    den_.setTo(0);
  }
  const float r = float(rate), keep = 1.0f - r;
  for (int y = 0; y < grid.height; ++y) {
    const cv::Vec2f* g = target.ptr<cv::Vec2f>(y);
    float* b = den_.ptr<float>(y);
    for (int x = 0; x < grid.width; ++x) {
      float energy = 0;
      for (size_t l = 0; l < F.size(); ++l) {
        const cv::Vec2f f = F[l].ptr<cv::Vec2f>(y)[x];
        cv::Vec2f& a = num_[l].ptr<cv::Vec2f>(y)[x];
        // conj(G) F
        const float re = g[x][0] * f[0] + g[x][1] * f[1];
        const float im = g[x][0] * f[1] - g[x][1] * f[0];
        a = cv::Vec2f(keep * a[0] + r * re, keep * a[1] + r * im);
        energy += f[0] * f[0] + f[1] * f[1];
      }
      b[x] = keep * b[x] + r * energy;
    }
  }
}

void CorrelationFilter::respond(SpectralWindow& window, cv::Mat& response) {
  CV_Assert(trained());
  const auto& Z = window.spectra();
  CV_Assert(Z.size() == num_.size());
  const cv::Size grid = window.grid();
  sum_.create(grid, CV_32FC2);
  for (int y = 0; y < grid.height; ++y) {
    const float* b = den_.ptr<float>(y);
    cv::Vec2f* s = sum_.ptr<cv::Vec2f>(y);
    for (int x = 0; x < grid.width; ++x) {
      float re = 0, im = 0;
      for (size_t l = 0; l < Z.size(); ++l) {
        const cv::Vec2f a = num_[l].ptr<cv::Vec2f>(y)[x];
        const cv::Vec2f z = Z[l].ptr<cv::Vec2f>(y)[x];
        // conj(A) Z
        re += a[0] * z[0] + a[1] * z[1];
        im += a[0] * z[1] - a[1] * z[0];
      }
      const float d = 1.0f / (b[x] + float(lambda_));
      s[x] = cv::Vec2f(re * d, im * d);
    }
  }
  window.inverse(sum_, response);
}

}  // namespace swarmtrack
