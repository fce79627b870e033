#include "swarmtrack/patch_matcher.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

namespace {

// The integer square of side `side` around `centre`.
cv::Rect squareAround(cv::Point2d centre, double side) {
  const int s = std::max(1, int(std::lround(side)));
  return {int(std::lround(centre.x - s / 2.0)), int(std::lround(centre.y - s / 2.0)), s, s};
}

// Vertex offset of a parabola through (-1, l), (0, c), (1, r).
double parabola(double l, double c, double r) {
  const double d = l - 2 * c + r;
  return d > 1e-12 ? std::clamp(0.5 * (l - r) / d, -0.5, 0.5) : 0.0;
}

}  // namespace

void samplePatch(const cv::Mat& frame, cv::Point2d centre, double side, int size, cv::Mat& out,
                 SquareSampler& sampler) {
  sampler.sample(frame, squareAround(centre, side), size, out);
}

void samplePatch(const cv::Mat& frame, cv::Point2d centre, double side, int size, cv::Mat& out) {
  SquareSampler sampler;
  samplePatch(frame, centre, side, size, out, sampler);
}

void SearchWindow::extract(const cv::Mat& frame, cv::Point2d centre, double side,
                           int template_size, int factor) {
  const cv::Rect square = squareAround(centre, side * factor);
  const int size = template_size * factor;
  sampler.sample(frame, square, size, pixels);
  origin = cv::Point2d(square.x, square.y);
  scale = double(square.width) / size;
  search.forget();
}

void SearchWindow::ssd(const cv::Mat& templ, cv::Mat& surface) {
  if (!search.preparedFor(templ.size())) search.prepare(pixels, templ.size());
  search.surface(templ, surface);
}

namespace {
// Whether no neighbour of (x, y) in its 3x3 neighbourhood is smaller than v.
bool isLocalMinimum(const cv::Mat& surface, int x, int y, float v) {
  if (x > 0 && y > 0 && x + 1 < surface.cols && y + 1 < surface.rows) {  // all 8 inside
    const float* up = surface.ptr<float>(y - 1) + x;
    const float* row = surface.ptr<float>(y) + x;
    const float* down = surface.ptr<float>(y + 1) + x;
    return !(up[-1] < v || up[0] < v || up[1] < v || row[-1] < v || row[1] < v ||
             down[-1] < v || down[0] < v || down[1] < v);
  }
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const int nx = x + i, ny = y + j;
      if ((i || j) && nx >= 0 && ny >= 0 && nx < surface.cols && ny < surface.rows &&
          surface.at<float>(ny, nx) < v)
        return false;
    }
  return true;
}
}  // namespace

void twoBestMinima(const cv::Mat& surface, cv::Point* at, double* m1, double* m2, int exclusion,
                   cv::Point* at2) {
  CV_Assert(surface.type() == CV_32F);
  double lo, hi;
  cv::minMaxLoc(surface, &lo, &hi, at, nullptr);
  *m1 = lo;
  double second = hi;
  if (at2) *at2 = cv::Point(-1, -1);
  for (int y = 0; y < surface.rows; ++y) {
    const float* row = surface.ptr<float>(y);
    const bool band = std::abs(y - at->y) <= exclusion;
    for (int x = 0; x < surface.cols; ++x) {
      const float v = row[x];
      if (v >= second || (band && std::abs(x - at->x) <= exclusion)) continue;
      if (isLocalMinimum(surface, x, y, v)) {
        second = v;
        if (at2) *at2 = cv::Point(x, y);
      }
    }
  }
  *m2 = second;
}

void ssdSurface(const cv::Mat& image, const cv::Mat& templ, cv::Mat& surface) {
  CV_Assert(templ.type() == image.type());
  SsdSearch search;
  search.prepare(image, templ.size());
  search.surface(templ, surface);
}

cv::Point2d subPixelMinimum(const cv::Mat& surface, cv::Point at) {
  CV_Assert(surface.type() == CV_32F);
  const float c = surface.at<float>(at);
  double dx = 0, dy = 0;
  if (at.x > 0 && at.x + 1 < surface.cols)
    dx = parabola(surface.at<float>(at.y, at.x - 1), c, surface.at<float>(at.y, at.x + 1));
  if (at.y > 0 && at.y + 1 < surface.rows)
    dy = parabola(surface.at<float>(at.y - 1, at.x), c, surface.at<float>(at.y + 1, at.x));
  return {at.x + dx, at.y + dy};
}

Match matchTemplate(SearchWindow& window, const cv::Mat& view, cv::Mat& surface) {
  window.ssd(view, surface);
  return matchOnSurface(window, surface, view.size());
}

Match matchOnSurface(const SearchWindow& window, const cv::Mat& surface, cv::Size view) {
  Match m;
  cv::Point at, at2;
  twoBestMinima(surface, &at, &m.m1, &m.m2, 2, &at2);
  if (at2.x >= 0) m.at2 = window.toFrame(at2, view);
  m.at = window.toFrame(subPixelMinimum(surface, at), view);
  m.m1 = std::max(0.0, m.m1);
  return m;
}

}  // namespace swarmtrack
