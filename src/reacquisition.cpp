#include "swarmtrack/reacquisition.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {
constexpr double kCoarseSide = 12;  // the coarse look's shorter side, pixels
constexpr double kFineSide = 32;    // the fine look's
constexpr double kLeastCoarse = 0.4, kLeastFine = 0.6;  // whatever the background did
// A find must close this share of the gap between the best look-alike of the first frame
// and a perfect match.
constexpr double kMargin = 0.5;
constexpr int kCandidates = 3;  // coarse peaks checked per band
constexpr double kZooms[] = {1.0, 0.8, 1.25};  // one per sweep, in turn
constexpr double kFlat = 3.0;   // a first look flatter than this (levels) cannot be searched

cv::Rect inside(const cv::Rect& r, const cv::Size& size) { return r & cv::Rect({0, 0}, size); }

cv::Size scaled(const cv::Size2d& s, double f) {
  return {std::max(1, int(std::lround(s.width * f))), std::max(1, int(std::lround(s.height * f)))};
}
}  // namespace

void Reacquisition::learn(const cv::Mat& frame, const cv::Rect2d& box) {
  CV_Assert(frame.type() == CV_8UC3);
  coarse_.release();
  fine_.release();
  searching_ = false;
  band_ = {};
  const cv::Rect r = inside(cv::Rect(box), frame.size());
  cv::Scalar mean, sd;
  if (r.width < 3 || r.height < 3) return;
  cv::meanStdDev(frame(r), mean, sd);
  if (std::max({sd[0], sd[1], sd[2]}) <= kFlat) return;  // nothing to know it by
  first_size_ = r.size();
  const double side = std::min(r.width, r.height);
  coarse_scale_ = std::min(1.0, kCoarseSide / side);
  fine_scale_ = std::min(1.0, kFineSide / side);
  cv::resize(frame(r), coarse_, scaled(first_size_, coarse_scale_), 0, 0, cv::INTER_AREA);
  cv::resize(frame(r), fine_, scaled(first_size_, fine_scale_), 0, 0, cv::INTER_AREA);
  // The best look-alike elsewhere in the first frame: what the background can do.
  const cv::Rect2d away(r.x - r.width, r.y - r.height, 3.0 * r.width, 3.0 * r.height);
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  coarseSearch(frame, whole, 1.0, away);
  const Candidate rival = nextPeak(whole);
  const double fine = rival.score > -1.0 ? fineCheck(frame, rival.centre, 1.0).score : 0.0;
  coarse_level_ = std::max(kLeastCoarse, rival.score);
  fine_level_ = std::max(kLeastFine, fine + kMargin * (1.0 - fine));
}

cv::Rect Reacquisition::plan(const cv::Size& frame_size, const cv::Rect& tracked,
                             const cv::Size2d& size) {
  band_ = {};
  if (!searching_ || !ready()) return band_;
  zoom_ = std::clamp(std::sqrt(size.area() / first_size_.area()), 0.25, 4.0) *
          kZooms[sweep_ % std::size(kZooms)];
  // The band holds the target whole: at least twice its height, and bands overlap by one.
  const int object = int(std::ceil(first_size_.height * zoom_));
  const int rows = std::max(2 * object, int(tracked.area() / std::max(1, frame_size.width)));
  if (next_row_ >= frame_size.height - object) next_row_ = 0;
  band_ = inside({0, next_row_, frame_size.width, rows}, frame_size);
  const bool last = band_.br().y >= frame_size.height;
  next_row_ = last ? 0 : band_.br().y - object;
  sweep_ += last;
  return band_;
}

std::optional<cv::Rect2d> Reacquisition::step(const cv::Mat& frame, bool lost) {
  if (!ready()) return std::nullopt;
  if (!lost) {
    searching_ = false;
    return std::nullopt;
  }
  if (!searching_) {  // the sweep starts on the next frame, with a band planned for it
    searching_ = true;
    next_row_ = 0;
    sweep_ = 0;
    return std::nullopt;
  }
  if (band_.empty()) return std::nullopt;
  coarseSearch(frame, band_, zoom_);
  const cv::Size2d size = first_size_ * zoom_;
  for (int k = 0; k < kCandidates; ++k) {
    const Candidate c = nextPeak(band_);
    if (c.score < coarse_level_) break;
    const Candidate f = fineCheck(frame, c.centre, zoom_);
    if (f.score >= fine_level_)
      return cv::Rect2d(f.centre.x - size.width / 2, f.centre.y - size.height / 2, size.width,
                        size.height);
  }
  return std::nullopt;
}

void Reacquisition::coarseSearch(const cv::Mat& frame, const cv::Rect& area, double zoom,
                                 const cv::Rect2d& skip) {
  cv::resize(coarse_, coarse_zoomed_, scaled(first_size_, coarse_scale_ * zoom), 0, 0,
             cv::INTER_LINEAR);
  cv::resize(frame(area), small_, scaled(area.size(), coarse_scale_), 0, 0, cv::INTER_AREA);
  if (small_.cols < coarse_zoomed_.cols || small_.rows < coarse_zoomed_.rows) {
    response_.release();
    return;
  }
  cv::matchTemplate(small_, coarse_zoomed_, response_, cv::TM_CCOEFF_NORMED);
  cv::patchNaNs(response_, -1.0);  // flat places answer nothing
  if (skip.area() <= 0) return;
  for (int y = 0; y < response_.rows; ++y) {
    float* row = response_.ptr<float>(y);
    for (int x = 0; x < response_.cols; ++x)
      if (skip.contains(centreOf(area, {x, y}))) row[x] = -1.f;
  }
}

cv::Point2d Reacquisition::centreOf(const cv::Rect& area, cv::Point at) const {
  return {area.x + (at.x + coarse_zoomed_.cols / 2.0) / coarse_scale_,
          area.y + (at.y + coarse_zoomed_.rows / 2.0) / coarse_scale_};
}

Reacquisition::Candidate Reacquisition::nextPeak(const cv::Rect& area) {
  Candidate best;
  if (response_.empty()) return best;
  cv::Point at;
  cv::minMaxLoc(response_, nullptr, &best.score, nullptr, &at);
  best.centre = centreOf(area, at);
  // The next peak is another place: not this one's template-wide neighbourhood.
  const cv::Rect near(at.x - coarse_zoomed_.cols / 2, at.y - coarse_zoomed_.rows / 2,
                      coarse_zoomed_.cols + 1, coarse_zoomed_.rows + 1);
  response_(inside(near, response_.size())).setTo(-1.f);
  return best;
}

Reacquisition::Candidate Reacquisition::fineCheck(const cv::Mat& frame, cv::Point2d near,
                                                  double zoom) {
  Candidate best;
  const cv::Size2d size = first_size_ * zoom;
  // A coarse pixel's worth of play around the coarse place, and then some.
  const double play_x = 0.25 * size.width + 2 / coarse_scale_;
  const double play_y = 0.25 * size.height + 2 / coarse_scale_;
  const cv::Rect area = inside(cv::Rect(cv::Rect2d(near.x - size.width / 2 - play_x,
                                                   near.y - size.height / 2 - play_y,
                                                   size.width + 2 * play_x,
                                                   size.height + 2 * play_y)),
                               frame.size()) &
                        (band_.empty() ? cv::Rect({0, 0}, frame.size()) : band_);
  cv::resize(fine_, fine_zoomed_, scaled(first_size_, fine_scale_ * zoom), 0, 0,
             cv::INTER_LINEAR);
  if (area.empty()) return best;
  cv::resize(frame(area), small_, scaled(area.size(), fine_scale_), 0, 0, cv::INTER_AREA);
  if (small_.cols < fine_zoomed_.cols || small_.rows < fine_zoomed_.rows) return best;
  cv::matchTemplate(small_, fine_zoomed_, fine_response_, cv::TM_CCOEFF_NORMED);
  cv::patchNaNs(fine_response_, -1.0);
  cv::Point at;
  cv::minMaxLoc(fine_response_, nullptr, &best.score, nullptr, &at);
  best.centre = {area.x + (at.x + fine_zoomed_.cols / 2.0) / fine_scale_,
                 area.y + (at.y + fine_zoomed_.rows / 2.0) / fine_scale_};
  return best;
}

}  // namespace swarmtrack
