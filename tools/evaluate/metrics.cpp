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

void TrustFrames::pool(const TrustFrames& o) {
  on += o.on;
  off += o.off;
  on_flagged += o.on_flagged;
  off_flagged += o.off_flagged;
  confidence_on.insert(confidence_on.end(), o.confidence_on.begin(), o.confidence_on.end());
  confidence_off.insert(confidence_off.end(), o.confidence_off.begin(), o.confidence_off.end());
}

double rocAuc(const std::vector<double>& positives, const std::vector<double>& negatives) {
  if (positives.empty() || negatives.empty()) return std::numeric_limits<double>::quiet_NaN();
  // Mann-Whitney: the positives' rank sum among all, ties given their mean rank.
  std::vector<std::pair<double, bool>> all;
  all.reserve(positives.size() + negatives.size());
  for (double v : positives) all.emplace_back(v, true);
  for (double v : negatives) all.emplace_back(v, false);
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  double rank_sum = 0.0;
  for (size_t i = 0; i < all.size();) {
    size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double mean_rank = (double(i + 1) + double(j)) / 2.0;
    for (size_t k = i; k < j; ++k)
      if (all[k].second) rank_sum += mean_rank;
    i = j;
  }
  const double np = double(positives.size()), nn = double(negatives.size());
  return (rank_sum - np * (np + 1) / 2.0) / (np * nn);
}

TrustScore summariseTrust(const TrustFrames& f) {
  TrustScore s;
  const int flagged = f.on_flagged + f.off_flagged;
  s.lost_precision = flagged ? double(f.off_flagged) / flagged : 0.0;
  s.lost_recall = f.off ? double(f.off_flagged) / f.off : 0.0;
  s.lost_f1 = s.lost_precision + s.lost_recall > 0
                  ? 2 * s.lost_precision * s.lost_recall / (s.lost_precision + s.lost_recall)
                  : 0.0;
  s.on_flagged = f.on ? double(f.on_flagged) / f.on : 0.0;
  s.confidence_auc = rocAuc(f.confidence_on, f.confidence_off);
  return s;
}

FrameScores scoreFrames(const std::vector<cv::Rect2d>& truth, const std::vector<Report>& reports) {
  FrameScores s;
  Report last = reports.empty() ? Report{} : reports[0];
  for (size_t i = 1; i < truth.size(); ++i) {
    const bool have = i < reports.size() && reports[i].reported;
    if (have) last = reports[i];
    const bool flagged = !have || reports[i].lost;
    const double confidence =
        have ? reports[i].confidence : std::numeric_limits<double>::quiet_NaN();
    auto count = [&](bool on_target) {
      (on_target ? s.trust.on : s.trust.off) += 1;
      (on_target ? s.trust.on_flagged : s.trust.off_flagged) += flagged;
      if (!std::isnan(confidence))
        (on_target ? s.trust.confidence_on : s.trust.confidence_off).push_back(confidence);
    };
    const cv::Rect2d& t = truth[i];
    if (std::isnan(t.x) || std::isnan(t.width) || t.width <= 0 || t.height <= 0) {
      count(false);  // the target is absent: any box is off it
      continue;
    }
    const double overlap = iou(t, last.box);
    if (overlap >= 0.5) count(true);
    else if (overlap < 0.1) count(false);
    s.confidence.push_back(confidence);
    s.iou.push_back(overlap);
    s.error.push_back(centreError(t, last.centre));
    s.eps_s.push_back(epsilonS(t, last.centre));
    s.eps_a.push_back(epsilonA(t, last.centre, last.size));
    s.size_ratio.push_back(std::sqrt(last.box.area() / t.area()));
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
