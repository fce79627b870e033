#include "metrics.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack::eval {

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double i = (a & b).area();
  const double u = a.area() + b.area() - i;
  return u > 0 ? i / u : 0.0;
}

double centreError(const cv::Rect2d& t, const cv::Point2d& c) {
  return std::hypot(t.x + t.width / 2 - c.x, t.y + t.height / 2 - c.y);
}

double enclosingRadius(const cv::Rect2d& b) { return std::hypot(b.width, b.height) / 2; }

double epsilonS(const cv::Rect2d& t, const cv::Point2d& c) {
  return centreError(t, c) / enclosingRadius(t);
}

double epsilonA(const cv::Rect2d& t, const cv::Point2d& c, double size) {
  const double ms = enclosingRadius(t);
  return std::hypot(centreError(t, c), size - ms) / ms;
}

double successAuc(const std::vector<double>& ious) {
  if (ious.empty()) return 0.0;
  double auc = 0.0;
  for (int k = 0; k <= 20; ++k) {
    const double th = k * 0.05;
    auc += double(std::count_if(ious.begin(), ious.end(), [&](double v) { return v > th; })) /
           double(ious.size());
  }
  return auc / 21.0;
}

double precisionAt(const std::vector<double>& errors, double pixels) {
  if (errors.empty()) return 0.0;
  return double(std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= pixels; })) /
         double(errors.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2) return v[mid];
  const double upper = v[mid];
  return (*std::max_element(v.begin(), v.begin() + mid) + upper) / 2;
}

FrameScores scoreFrames(const std::vector<cv::Rect2d>& truth, const std::vector<Report>& reports) {
  FrameScores s;
  Report last = reports.empty() ? Report{} : reports[0];
  for (size_t i = 1; i < truth.size(); ++i) {
    const bool have = i < reports.size() && reports[i].reported;
    if (have) last = reports[i];
    const cv::Rect2d& t = truth[i];
    if (std::isnan(t.x) || std::isnan(t.width) || t.width <= 0 || t.height <= 0) continue;
    s.iou.push_back(iou(t, last.box));
    s.error.push_back(centreError(t, last.centre));
    s.eps_s.push_back(epsilonS(t, last.centre));
    s.eps_a.push_back(epsilonA(t, last.centre, last.size));
    s.lost += !have || reports[i].lost;
  }
  return s;
}

SequenceScore summarise(const FrameScores& f) {
  SequenceScore s;
  s.frames = int(f.iou.size());
  if (!s.frames) return s;
  s.auc = successAuc(f.iou);
  s.precision20 = precisionAt(f.error);
  for (double v : f.iou) s.mean_iou += v / s.frames;
  for (double v : f.error) s.mean_error += v / s.frames;
  s.median_eps_s = median(f.eps_s);
  s.median_eps_a = median(f.eps_a);
  s.lost_fraction = double(f.lost) / s.frames;
  return s;
}

}  // namespace swarmtrack::eval
