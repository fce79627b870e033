#include "swarmtrack/correlation_visual.h"

#include <algorithm>
#include <cmath>

#include "swarmtrack/geometry.h"
#include "swarmtrack/patch_matcher.h"

namespace swarmtrack {

namespace {

constexpr int kMaxTaps = 3;  // source pixels averaged per window pixel and axis, at most
constexpr double kRecentre = 1.0;  // cells off the window's centre that call for a second look

// Mean and standard deviation of `response` outside the square of half side `e` around `at`.
void sidelobe(const cv::Mat& response, cv::Point at, int e, double* mean, double* sd) {
  double s = 0, s2 = 0;
  int n = 0;
  for (int y = 0; y < response.rows; ++y) {
    const float* r = response.ptr<float>(y);
    const bool near_row = std::abs(y - at.y) <= e;
    for (int x = 0; x < response.cols; ++x) {
      if (near_row && std::abs(x - at.x) <= e) continue;
      s += r[x];
      s2 += double(r[x]) * r[x];
      ++n;
    }
  }
  *mean = n ? s / n : 0.0;
  *sd = n ? std::sqrt(std::max(0.0, s2 / n - *mean * *mean)) : 0.0;
}

}  // namespace

void CorrelationVisual::init(const cv::Mat& frame, const cv::Rect2d& box) {
  CV_Assert(frame.type() == CV_8UC3 && box.width > 0 && box.height > 0);
  const CorrelationParams& p = params_;
  box_size_ = box.size();
  colour_ = hasColour(frame, cv::Rect(box));
  const double side = std::sqrt(box.width * box.height);
  pixel_scale_ = side * (1 + p.padding) / (p.cells * p.cell);
  const double cell_px = pixel_scale_ * p.cell;  // frame pixels per cell at scale 1
  grid_ = cv::Size(cv::getOptimalDFTSize(std::max(4, int(std::lround(box.width * (1 + p.padding) / cell_px)))),
                   cv::getOptimalDFTSize(std::max(4, int(std::lround(box.height * (1 + p.padding) / cell_px)))));
  sigma_ = p.sigma * side / cell_px;
  window_.init(grid_, CellFeatures::channels(colour_));
  translation_ = canonic_ = CorrelationFilter(p.lambda);
  ScaleFilterParams sp;
  sp.scales = p.scales;
  sp.step = p.scale_step;
  sp.sigma = p.scale_sigma;
  sp.rate = p.scale_rate;
  sp.cells = p.scale_cells;
  sp.padding = p.scale_padding;
  sp.cell = p.cell;
  sp.lambda = p.lambda;
  scale_.init(frame, box, colour_, sp);

  const cv::Point2d centre(box.x + box.width / 2, box.y + box.height / 2);
  window_.gaussian(sampleWindow(frame, centre, 1.0), sigma_, target_);
  translation_.train(window_, target_, 1.0);
  canonic_.train(window_, target_, 1.0);
  colours_ = ColourResponse();
  if (p.colour_merge > 0) colours_.learn(patch_, objectInPatch(centre), 1.0);
}

// The object's histogram reads the middle of its box: the box's edges hold mostly context.
cv::Rect2d CorrelationVisual::objectInPatch(cv::Point2d centre) const {
  const double f = double(patch_.cols) / last_window_.width;  // model pixels a frame pixel
  const cv::Size2d size = box_size_ * (params_.colour_inner / pixel_scale_);
  return rectAround((centre - last_window_.tl()) * f, size);
}

// Staple's merge: the answer the peak is placed on, (1 - w) times the filter's plus w times
// the colours' (the filter's alone while the colours are off or not learnt yet).
const cv::Mat& CorrelationVisual::mergedAnswer() {
  if (params_.colour_merge <= 0 || !colours_.trained()) return response_;
  colours_.respond(patch_, box_size_ * (1.0 / pixel_scale_), params_.cell, grid_, colour_answer_);
  cv::addWeighted(response_, 1 - params_.colour_merge, colour_answer_, params_.colour_merge, 0,
                  colour_answer_);
  return colour_answer_;
}

cv::Rect2d CorrelationVisual::windowAt(cv::Point2d centre, double scale) const {
  const double cell_px = pixel_scale_ * params_.cell * scale;
  return rectAround(centre, cv::Size2d(grid_.width * cell_px, grid_.height * cell_px));
}

// The peak can lie anywhere in the first window, and the second look, the scale samples and
// the learning window (at the new scale) are all centred on it: half a window, plus half the
// largest of those, beyond the prediction each way.
cv::Rect CorrelationVisual::readRegion(cv::Point2d centre, double scale) const {
  const double largest = scale_.largest() * params_.scale_step;  // with its sub-step
  const cv::Size2d window = windowAt(centre, scale).size();
  const cv::Size2d reach = window * 0.5 + window * (0.5 * largest);
  const cv::Rect2d r = rectAround(centre, reach * 2.0);
  return {int(std::floor(r.x)) - 1, int(std::floor(r.y)) - 1, int(std::ceil(r.width)) + 3,
          int(std::ceil(r.height)) + 3};
}

// The window around `centre` at `scale`, its features' spectra, and where `centre` falls on
// its grid of cells.
cv::Point2d CorrelationVisual::sampleWindow(const cv::Mat& frame, cv::Point2d centre,
                                            double scale) {
  last_window_ = windowAt(centre, scale);
  sampler_.sample(frame, last_window_,
                  cv::Size(grid_.width * params_.cell, grid_.height * params_.cell), patch_,
                  kMaxTaps);
  features_.compute(patch_, params_.cell, colour_, maps_);
  window_.transform(maps_);
  return frameToGrid(centre);
}

cv::Point2d CorrelationVisual::frameToGrid(cv::Point2d at) const {
  const double cw = double(last_window_.width) / grid_.width;
  const double ch = double(last_window_.height) / grid_.height;
  return {(at.x - last_window_.x) / cw - 0.5, (at.y - last_window_.y) / ch - 0.5};
}

cv::Point2d CorrelationVisual::gridToFrame(cv::Point2d cell) const {
  const double cw = double(last_window_.width) / grid_.width;
  const double ch = double(last_window_.height) / grid_.height;
  return {last_window_.x + (cell.x + 0.5) * cw, last_window_.y + (cell.y + 0.5) * ch};
}

CorrelationMatch CorrelationVisual::locate(const cv::Mat& frame, cv::Point2d centre,
                                           double scale, const cv::Point2d* last) {
  CorrelationMatch m;
  m.at = centre;
  if (translation_.trained()) {
    m = peakAround(frame, centre, scale);
    if (last && m.sharpness < kLostSharpness) {
      const CorrelationMatch there = peakAround(frame, *last, scale);
      if (there.peak > m.peak) {
        centre = *last;
        m = there;
      } else if (cv::norm(m.at - centre) <= kRecentre * cellPixels(scale)) {
        m = peakAround(frame, centre, scale);  // its window again (below, the canonic's)
      }  // (otherwise the look again around the peak below samples its window)
    }
    // Far off the window's centre the cosine window fades the object and pulls the peak
    // inwards: look again with the window centred on what was found.
    if (cv::norm(m.at - centre) > kRecentre * cellPixels(scale))
      m = peakAround(frame, m.at, scale);
    // The canonic filter's answer at the peak, in the window the peak was found in.
    canonic_.respond(window_, surface_);
    const cv::Point2d cell = frameToGrid(m.at);
    m.canonic = surface_.at<float>(std::clamp(int(std::lround(cell.y)), 0, grid_.height - 1),
                                   std::clamp(int(std::lround(cell.x)), 0, grid_.width - 1));
  }
  m.scale = scale_.estimate(frame, m.at, scale);
  return m;
}

// The translation filter's peak in the window around `centre`, with the best other local
// peak, the peak's sharpness, and the canonic filter's answer there.
CorrelationMatch CorrelationVisual::peakAround(const cv::Mat& frame, cv::Point2d centre,
                                               double scale) {
  CorrelationMatch m;
  sampleWindow(frame, centre, scale);
  translation_.respond(window_, response_);
  mergedAnswer().convertTo(surface_, CV_32F, -1.0);  // a surface to minimise, as SSD's
  const double box_cells = std::min(box_size_.width, box_size_.height) /
                           (pixel_scale_ * params_.cell);
  const int exclusion = std::max(2, int(std::lround(0.5 * box_cells)));
  cv::Point at, at2;
  double m1, m2;
  twoBestMinima(surface_, &at, &m1, &m2, exclusion, &at2);
  m.peak = -m1;
  m.second = -m2;
  m.at = gridToFrame(subPixelMinimum(surface_, at));
  if (at2.x >= 0) m.at2 = gridToFrame(cv::Point2d(at2));
  // The sharpness of the filter's own answer there: the confidence is calibrated on it.
  double mean, sd;
  sidelobe(response_, at, exclusion, &mean, &sd);
  m.sharpness = (response_.at<float>(at) - mean) / std::max(1e-6, sd);
  return m;
}

void CorrelationVisual::learn(const cv::Mat& frame, cv::Point2d centre, double scale) {
  // A window centred on the object again: off centre, the cosine window would fade it.
  window_.gaussian(sampleWindow(frame, centre, scale), sigma_, target_);
  translation_.train(window_, target_, params_.rate);
  if (params_.colour_merge > 0) colours_.learn(patch_, objectInPatch(centre), params_.colour_rate);
  scale_.learn();
}

}  // namespace swarmtrack
