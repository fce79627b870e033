#include "swarmtrack/first_look.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "swarmtrack/geometry.h"

namespace swarmtrack {

namespace {
// The looks' areas in pixels (as an 8 x 8 and a 20 x 20 square): a tall or wide target
// costs the search no more than a square one. matchTemplate's cost is places x look pixels.
constexpr double kCoarseArea = 8 * 8, kFineArea = 20 * 20;
constexpr double kLeastCoarse = 0.4, kLeastFine = 0.6;  // whatever the background did
// A find must close this share of the gap between the best look-alike of the first frame and
// a perfect match (0.5 let a look-alike on Woman through: docs/design/look.md#reacquire-margin).
constexpr double kMargin = 0.6;
constexpr int kCandidates = 2;  // coarse peaks checked per tile
// Up to this many pixels a tile's search costs about the same (the answers at the coarse
// look's places dominate): about 0.1 ms, one tracked swarm frame.
constexpr double kTilePixels = 256 * 256;
constexpr double kZooms[] = {1.0, 0.8, 1.25};  // one per sweep, in turn
// Evidence runs from no likeness (an answer of 0.3 or less) to full (0.9 or more); chosen on
// the tuning part (docs/design/look.md#evidence).
constexpr double kAnswerNone = 0.3, kAnswerFull = 0.9;
constexpr int kTaps = 8;  // per axis, in shrinking an area (the cost stays flat at 4K)

cv::Rect inside(const cv::Rect& r, const cv::Size& size) { return r & cv::Rect({0, 0}, size); }

// The peak `at` of `response` to a fraction of a place, from a parabola through its
// neighbours on each axis (none at an edge, or where the answer is not curved there).
cv::Point2d subcellPeak(const cv::Mat& response, cv::Point at) {
  auto offset = [](double before, double peak, double after) {
    const double curvature = before - 2 * peak + after;
    return curvature < 0 ? std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5) : 0.0;
  };
  auto value = [&](int x, int y) { return double(response.at<float>(y, x)); };
  cv::Point2d peak(at);
  if (at.x > 0 && at.x + 1 < response.cols)
    peak.x += offset(value(at.x - 1, at.y), value(at.x, at.y), value(at.x + 1, at.y));
  if (at.y > 0 && at.y + 1 < response.rows)
    peak.y += offset(value(at.x, at.y - 1), value(at.x, at.y), value(at.x, at.y + 1));
  return peak;
}

// The place of `response`'s maximum; where several places answer it exactly, the nearest to
// `centre` (response coordinates). A periodic texture (a checkerboard) answers alike a
// period apart, and the first of them in raster order carried the box a period up and to
// the left on every frame. (Ties only: answers a hair apart, 10^-4, already change 9 of the
// swarm's 12 one-pass tracks.)
cv::Point bestNear(const cv::Mat& response, cv::Point2d centre, double* score) {
  cv::Point at;
  cv::minMaxLoc(response, nullptr, score, nullptr, &at);
  const float level = float(*score);
  double nearest = cv::norm(cv::Point2d(at) - centre);
  for (int y = 0; y < response.rows; ++y) {
    const float* row = response.ptr<float>(y);
    for (int x = 0; x < response.cols; ++x) {
      if (row[x] < level) continue;
      const double d = cv::norm(cv::Point2d(x, y) - centre);
      if (d < nearest) nearest = d, at = {x, y};
    }
  }
  return at;
}

cv::Size scaled(const cv::Size2d& s, double f) {
  return {std::max(1, int(std::lround(s.width * f))), std::max(1, int(std::lround(s.height * f)))};
}
}  // namespace

cv::Mat FirstLook::shrink(const cv::Mat& frame, const cv::Rect2d& area, cv::Size size,
                          KeptBuffer& into) {
  cv::Mat out = into.view(size, frame.type());
  sampler_.sample(frame, area, size, out, kTaps);
  return out;
}

void FirstLook::learn(const cv::Mat& frame, const cv::Rect2d& box, bool keep_level) {
  CV_Assert(frame.type() == CV_8UC3);
  const bool keep = keep_level && ready();
  coarse_.release();
  fine_.release();
  recent_.release();
  looks_zoom_ = 0.0;
  searching_ = false;
  const cv::Rect r = inside(cv::Rect(box), frame.size());
  aperture_.learn(frame, box);
  cv::Scalar mean, sd;
  if (r.width < 3 || r.height < 3) return;
  cv::meanStdDev(frame(r), mean, sd);
  if (std::max({sd[0], sd[1], sd[2]}) <= kFlatLevels) return;  // nothing to know it by
  first_size_ = r.size();
  coarse_scale_ = std::min(1.0, std::sqrt(kCoarseArea / r.area()));
  fine_scale_ = std::min(1.0, std::sqrt(kFineArea / r.area()));
  shrink(frame, r, scaled(first_size_, coarse_scale_), small_).copyTo(coarse_);
  shrink(frame, r, scaled(first_size_, fine_scale_), small_).copyTo(fine_);
  fine_ncc_.setTemplate(fine_);
  if (keep) return;
  // The best look-alike elsewhere in the first frame: what the background can do.
  const cv::Rect2d away(r.x - r.width, r.y - r.height, 3.0 * r.width, 3.0 * r.height);
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  const cv::Rect2d first(r);
  coarseSearch(frame, whole, 1.0, away, &first);
  const Candidate rival = nextPeak(whole);
  const double fine = rival.score > -1.0 ? fineCheck(frame, rival.centre, 1.0, whole).score : 0.0;
  coarse_level_ = std::max(kLeastCoarse, rival.score);
  fine_level_ = std::max(kLeastFine, fine + kMargin * (1.0 - fine));
  place_level_ = std::max(kLeastFine, fine);
}

cv::Rect FirstLook::plan(const cv::Size& frame_size, const cv::Rect& tracked,
                         const cv::Size2d& size) {
  tile_ = {};
  if (!searching_ || !ready()) return tile_;
  zoom_ = zoomOf(size) *
          kZooms[sweep_ % std::size(kZooms)];
  // Tiles overlap by one target, so that each holds it whole somewhere; row by row over the
  // frame. Four targets each way, unless that reads more than the tracker does or kTilePixels
  // (a search's cost is mostly per call up to there); never less than two.
  const cv::Size object = scaled(first_size_, zoom_);
  const double most = std::max(double(tracked.area()), kTilePixels);
  const double shrink = std::clamp(std::sqrt(most / (16.0 * object.area())), 0.5, 1.0);
  const int rows = std::min(frame_size.height, int(4 * shrink * object.height));
  const int cols = std::min(frame_size.width, int(4 * shrink * object.width));
  if (next_.x >= frame_size.width - object.width) next_ = {0, next_.y + rows - object.height};
  if (next_.y >= frame_size.height - object.height) next_ = {0, 0};
  // The last of a row or column ends at the frame's edge rather than being cut by it.
  const cv::Point at(std::min(next_.x, frame_size.width - cols),
                     std::min(next_.y, frame_size.height - rows));
  tile_ = inside({at, cv::Size(cols, rows)}, frame_size);
  next_.y = tile_.y;
  next_.x = tile_.br().x - object.width;
  const bool last = tile_.br().x >= frame_size.width && tile_.br().y >= frame_size.height;
  if (last)  // the next sweep, at another zoom (other tiles), starts again from the top
    next_ = {0, 0};
  else if (tile_.br().x >= frame_size.width)
    next_ = {frame_size.width, next_.y};  // row done
  sweep_ += last;
  return tile_;
}

std::optional<cv::Rect2d> FirstLook::step(const cv::Mat& frame, bool lost) {
  if (!ready()) return std::nullopt;
  if (!lost) {
    searching_ = false;
    return std::nullopt;
  }
  if (!searching_) {  // the sweep starts on the next frame, with a tile planned for it
    searching_ = true;
    next_ = {0, 0};
    sweep_ = 0;
    return std::nullopt;
  }
  if (tile_.empty()) return std::nullopt;
  coarseSearch(frame, tile_, zoom_);
  const cv::Size2d size = first_size_ * zoom_;
  for (int k = 0; k < kCandidates; ++k) {
    const Candidate c = nextPeak(tile_);
    if (c.score < coarse_level_) break;
    const Candidate f = fineCheck(frame, c.centre, zoom_, tile_);
    if (f.score >= fine_level_)
      return cv::Rect2d(f.centre.x - size.width / 2, f.centre.y - size.height / 2, size.width,
                        size.height);
  }
  return std::nullopt;
}

void FirstLook::zoomLooks(double zoom) {
  if (zoom == looks_zoom_) return;
  looks_zoom_ = zoom;
  coarse_zoomed_ = zoomed_.view(scaled(first_size_, coarse_scale_ * zoom), CV_8UC3);
  sampler_.sample(coarse_, cv::Rect2d({0, 0}, coarse_.size()), coarse_zoomed_.size(),
                  coarse_zoomed_, kTaps);
  coarse_ncc_.setTemplate(coarse_zoomed_);
}

void FirstLook::coarseSearch(const cv::Mat& frame, const cv::Rect& area, double zoom,
                             const cv::Rect2d& skip, const cv::Rect2d* stripes_of) {
  zoomLooks(zoom);
  const cv::Mat small = shrink(frame, area, scaled(area.size(), coarse_scale_), small_);
  if (small.cols < coarse_zoomed_.cols || small.rows < coarse_zoomed_.rows) {
    response_ = cv::Mat();
    return;
  }
  response_ = coarse_ncc_.compute(small);
  if (skip.area() <= 0) return;
  for (int y = 0; y < response_.rows; ++y) {
    float* row = response_.ptr<float>(y);
    for (int x = 0; x < response_.cols; ++x) {
      const cv::Point2d p = centreOf(area, {x, y});
      if (skip.contains(p) || (stripes_of && aperture_.onStripesOf(*stripes_of, p)))
        row[x] = -1.f;
    }
  }
}

cv::Point2d FirstLook::centreOf(const cv::Rect& area, cv::Point at) const {
  return {area.x + (at.x + coarse_zoomed_.cols / 2.0) / coarse_scale_,
          area.y + (at.y + coarse_zoomed_.rows / 2.0) / coarse_scale_};
}

FirstLook::Candidate FirstLook::nextPeak(const cv::Rect& area) {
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

FirstLook::Candidate FirstLook::answer(const cv::Mat& frame, const cv::Rect2d& box,
                                      bool aligned) {
  if (!ready()) return {};
  return answerOf(fine_ncc_, frame, box, aligned);
}

FirstLook::Candidate FirstLook::answerOf(NccSurface& ncc, const cv::Mat& frame,
                                        const cv::Rect2d& box, bool aligned) {
  return fineCheck(ncc, frame, swarmtrack::centreOf(box), zoomOf(box.size()),
                   {{0, 0}, frame.size()}, aligned);
}

double FirstLook::zoomOf(const cv::Size2d& size) const {
  return std::clamp(std::sqrt(size.area() / first_size_.area()), kLeastScale, kMostScale);
}

double FirstLook::evidence(const cv::Mat& frame, const cv::Rect2d& box) {
  const double score = answer(frame, box).score;  // -1 where there is nothing to look at
  return std::clamp((score - kAnswerNone) / (kAnswerFull - kAnswerNone), 0.0, 1.0);
}

void FirstLook::remember(const cv::Mat& frame, const cv::Rect2d& box) {
  if (!ready() || box.empty()) return;
  // What recalls() compares it with: the first look's shape at the box's zoom (a box the
  // tracker clipped at the frame's edge has another shape), around the box's centre.
  const cv::Rect2d area = rectAround(swarmtrack::centreOf(box), first_size_ * zoomOf(box.size()));
  if ((area & cv::Rect2d(0, 0, frame.cols, frame.rows)) != area) return;
  shrink(frame, area, fine_.size(), small_).copyTo(recent_);
  recent_ncc_.setTemplate(recent_);
}

bool FirstLook::recalls(const cv::Mat& frame, const cv::Rect2d& box) {
  return ready() && !recent_.empty() &&
         answerOf(recent_ncc_, frame, box, true).score >= place_level_;
}

cv::Rect FirstLook::nearArea(const cv::Size& frame_size, const cv::Rect2d& box) const {
  const cv::Rect2d r(box.x - box.width, box.y - box.height, 3 * box.width, 3 * box.height);
  return inside(cv::Rect(r), frame_size);
}

std::optional<cv::Rect2d> FirstLook::near(const cv::Mat& frame, const cv::Rect2d& box) {
  if (!ready() || box.empty()) return std::nullopt;
  const double zoom = zoomOf(box.size());
  const cv::Rect area = nearArea(frame.size(), box);
  coarseSearch(frame, area, zoom);
  for (int k = 0; k < kCandidates; ++k) {
    const Candidate c = nextPeak(area);
    if (c.score < coarse_level_) break;
    Candidate best = fineCheck(fine_ncc_, frame, c.centre, zoom, area, true);
    if (!recent_.empty()) {
      const Candidate r = fineCheck(recent_ncc_, frame, c.centre, zoom, area, true);
      if (r.score > best.score) best = r;
    }
    if (best.score >= place_level_) return rectAround(best.centre, first_size_ * zoom);
  }
  return std::nullopt;
}

FirstLook::Candidate FirstLook::fineCheck(const cv::Mat& frame, cv::Point2d near, double zoom,
                                          const cv::Rect& within, bool aligned) {
  return fineCheck(fine_ncc_, frame, near, zoom, within, aligned);
}

FirstLook::Candidate FirstLook::fineCheck(NccSurface& ncc, const cv::Mat& frame,
                                          cv::Point2d near, double zoom, const cv::Rect& within,
                                          bool aligned) {
  Candidate best;
  const cv::Size2d size = first_size_ * zoom;
  // Two coarse pixels of play around the coarse place.
  const double play_x = 2 / coarse_scale_, play_y = 2 / coarse_scale_;
  const cv::Rect2d wanted(near.x - size.width / 2 - play_x, near.y - size.height / 2 - play_y,
                         size.width + 2 * play_x, size.height + 2 * play_y);
  cv::Rect2d area = wanted & cv::Rect2d(inside(within, frame.size()));
  // The frame is brought to the fine look's scale exactly (rather than the look to the
  // frame's, or the area to whole pixels), so that every zoom is compared with the same look
  // at the zoom it says: sizes rounded to whole pixels would bias the box's size.
  const double scale = fine_scale_ / zoom;
  const cv::Size n(int(area.width * scale), int(area.height * scale));
  if (n.width < fine_.cols || n.height < fine_.rows) return best;
  area.width = n.width / scale;
  area.height = n.height / scale;
  const cv::Mat small = shrink(frame, area, n, small_);
  const cv::Mat response = ncc.compute(small);
  const cv::Point2d wanted_at((near.x - area.x) * scale - fine_.cols / 2.0,
                              (near.y - area.y) * scale - fine_.rows / 2.0);
  const cv::Point at = bestNear(response, wanted_at, &best.score);
  // To a fraction of a cell (a parabola through the peak's neighbours), and the answer of the
  // look aligned there: misplaced by part of a cell, the look's border meets the background,
  // and a smaller zoom (which keeps its border on the object) would answer better.
  const cv::Point2d peak = subcellPeak(response, at);
  best.centre = {area.x + (peak.x + fine_.cols / 2.0) / scale,
                 area.y + (peak.y + fine_.rows / 2.0) / scale};
  if (!aligned) return best;
  // Within what may be read; the area can be a fraction of a pixel narrower than the look
  // (its size was rounded), so no std::clamp, whose bounds must be ordered.
  auto into = [](double v, double lo, double hi) { return v < lo ? lo : hi < v ? hi : v; };
  const cv::Rect2d placed(into(best.centre.x - size.width / 2, area.x, area.br().x - size.width),
                          into(best.centre.y - size.height / 2, area.y, area.br().y - size.height),
                          size.width, size.height);
  const cv::Mat there = shrink(frame, placed, fine_.size(), small_);
  best.score = std::max(best.score, double(ncc.compute(there).at<float>(0, 0)));
  return best;
}

}  // namespace swarmtrack
