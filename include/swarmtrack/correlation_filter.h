// Correlation filters solved in closed form in the Fourier domain: ridge regression of a
// Gaussian response over every cyclic shift of a training window (MOSSE, Bolme et al. 2010),
// on several feature channels at once (DSST, Danelljan et al. 2014):
//   A_l = conj(G) F_l,  B = sum_l conj(F_l) F_l,  response = IDFT(sum_l conj(A_l) Z_l / (B + lambda))
// with A and B running averages over frames (the learning rate). The transforms are OpenCV's
// (cv::hal::DFT2D plans, made once: cv::dft allocates on every call).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <vector>

namespace swarmtrack {

// The spectra of a set of feature maps, each weighted by a Hann window first so the cyclic
// shifts do not see the window's edges; and the transforms back.
class SpectralWindow {
 public:
  // Plans for `channels` maps of `grid` cells (a grid one row high is a one-dimensional
  // filter, as DSST's scale filter).
  void init(cv::Size grid, int channels);
  cv::Size grid() const { return grid_; }

  // The windowed DFT of every map (CV_32FC2, full complex).
  void transform(const std::vector<cv::Mat>& features);
  const std::vector<cv::Mat>& spectra() const { return spectra_; }

  // The DFT of a Gaussian of width `sigma` centred at `centre` (grid coordinates, sub-cell
  // allowed), wrapped cyclically: the response a filter should give to its training window.
  void gaussian(cv::Point2d centre, double sigma, cv::Mat& spectrum);

  // The real signal of a spectrum (scaled inverse DFT).
  void inverse(const cv::Mat& spectrum, cv::Mat& real);

 private:
  cv::Size grid_;
  cv::Ptr<cv::hal::DFT2D> forward_, backward_;
  cv::Mat window_, windowed_, gauss_;
  std::vector<cv::Mat> spectra_;
  // A grid one row high (hundreds of channels of a few values: the scale filter's) is
  // transformed in one call, a channel a row: one call per channel cost more than the rest
  // of the scale search. spectra_ are then headers of rows_spectra_'s rows.
  cv::Ptr<cv::hal::DFT2D> forward_rows_;
  cv::Mat rows_windowed_, rows_spectra_;
};

class CorrelationFilter {
 public:
  explicit CorrelationFilter(double lambda = 1e-4) : lambda_(lambda) {}
  bool trained() const { return !num_.empty(); }

  // Learns the window's spectra against the target response spectrum `target`: rate 1 starts
  // over, a smaller rate blends into what was learnt (a running average, as MOSSE).
  void train(const SpectralWindow& window, const cv::Mat& target, double rate);

  // The filter's response to the window's spectra (grid sized, CV_32F).
  void respond(SpectralWindow& window, cv::Mat& response);

 private:
  double lambda_;
  std::vector<cv::Mat> num_;  // A_l, CV_32FC2
  cv::Mat den_;               // B, CV_32F
  cv::Mat sum_;               // scratch: the response's spectrum
};

}  // namespace swarmtrack
