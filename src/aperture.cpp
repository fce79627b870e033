#include "swarmtrack/aperture.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace swarmtrack {

void Aperture::learn(const cv::Mat& frame, const cv::Rect2d& box) {
  forget();
  // Clipped before it is rounded, so that every caller's box gives the same pixels.
  const cv::Rect r(box & cv::Rect2d(0, 0, frame.cols, frame.rows));
  if (r.width < kLeastSide || r.height < kLeastSide) return;
  // Gradients of the box smoothed first: a camera's noise has gradients in every direction,
  // and unsmoothed they outweigh a few stripes' edges (colour bars at a noise of 3 levels:
  // a ratio of 0.15 to 0.95 unsmoothed, 0.002 to 0.04 smoothed). A margin around the box keeps
  // the smoothing's border off it. (Once per start; the scratch is kept, though OpenCV's
  // filters allocate their own.)
  const int m = int(std::ceil(3 * kSmoothing)) + 1;
  const cv::Rect around = cv::Rect(r.x - m, r.y - m, r.width + 2 * m, r.height + 2 * m) &
                          cv::Rect(0, 0, frame.cols, frame.rows);
  cv::GaussianBlur(frame(around), smoothed_, cv::Size(), kSmoothing);
  const cv::Mat inner = smoothed_(r - around.tl());
  cv::Sobel(inner, gx_, CV_32F, 1, 0);
  cv::Sobel(inner, gy_, CV_32F, 0, 1);
  // The tensor summed over the box and the channels.
  auto total = [this](const cv::Mat& a, const cv::Mat& b) {
    cv::multiply(a, b, product_);
    const cv::Scalar s = cv::sum(product_);
    return s[0] + s[1] + s[2] + s[3];
  };
  const double xx = total(gx_, gx_), xy = total(gx_, gy_), yy = total(gy_, gy_);
  const double mean = 0.5 * (xx + yy), half = std::hypot(0.5 * (xx - yy), xy);
  const double larger = mean + half, smaller = mean - half;
  if (larger <= 0.0) return;  // flat: no direction at all
  ratio_ = std::max(0.0, smaller) / larger;
  // The larger eigenvalue's eigenvector, (xy, larger - xx), or (larger - yy, xy): the better
  // conditioned of the two.
  const Vec2 v = std::abs(xx - larger) < std::abs(yy - larger) ? Vec2(larger - yy, xy)
                                                             : Vec2(xy, larger - xx);
  across_ = v.norm() > 0.0 ? Vec2(v.normalized()) : Vec2::UnitX();
  one_direction_ = ratio_ < kOneDirection && sameAlong(frame, r, Vec2(-across_.y(), across_.x()));
}

bool Aperture::sameAlong(const cv::Mat& frame, const cv::Rect& r, const Vec2& along) {
  // The box's length along the stripes (its extent in that direction), and how far it can go
  // each way inside the frame.
  const double length = std::abs(along.x()) * r.width + std::abs(along.y()) * r.height;
  const cv::Mat box = frame(r);
  int compared = 0;
  for (const int sign : {-1, 1}) {
    const Vec2 way = sign * along;
    auto room = [](double step, int from, int size, int limit) {
      return step > 1e-9 ? (limit - (from + size)) / step
                         : step < -1e-9 ? from / -step : std::numeric_limits<double>::infinity();
    };
    const double most = std::min(room(way.x(), r.x, r.width, frame.cols),
                                 room(way.y(), r.y, r.height, frame.rows));
    // Half a length, or as far as the frame allows (a box longer than half the frame). Not
    // further: colour bars end somewhere too (smpte's, 50 px below a box in the middle of
    // them), and a box within half a length of its stripes' end cannot tell that end by its
    // own look either.
    const double d = std::min(0.5 * length, most);
    if (d >= kLeastSide / 2.0) {
      // (getRectSubPix's centre is its middle pixel's: the box's own is at x + (w - 1) / 2.)
      const cv::Point2d centre(r.x + 0.5 * (r.width - 1) + d * way.x(),
                               r.y + 0.5 * (r.height - 1) + d * way.y());
      cv::getRectSubPix(frame, r.size(), centre, moved_);
      cv::matchTemplate(moved_, box, answer_, cv::TM_CCOEFF_NORMED);
      if (answer_.at<float>(0, 0) < kSameAlong) return false;
      ++compared;
    }
  }
  return compared > 0;
}

}  // namespace swarmtrack
