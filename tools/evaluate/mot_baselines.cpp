#include "mot_baselines.h"

#include <cmath>
#include <opencv2/video/tracking.hpp>

#include "metrics.h"
#include "swarmtrack/assignment.h"

namespace swarmtrack::eval {

namespace {

constexpr double kForbidden = 1e18;

// SORT's box tracker: state (u, v, s, r, u', v', s'): centre, area, aspect and their speeds.
class KalmanBox {
 public:
  KalmanBox(const cv::Rect2d& box, int id) : kf_(7, 4, 0, CV_64F), id_(id) {
    cv::setIdentity(kf_.transitionMatrix);
    for (int k = 0; k < 3; ++k) kf_.transitionMatrix.at<double>(k, k + 4) = 1.0;
    kf_.measurementMatrix = cv::Mat::eye(4, 7, CV_64F);
    kf_.measurementNoiseCov = cv::Mat::diag((cv::Mat_<double>(4, 1) << 1, 1, 10, 10));
    kf_.errorCovPost = cv::Mat::diag((cv::Mat_<double>(7, 1) << 10, 10, 10, 10, 1e4, 1e4, 1e4));
    kf_.processNoiseCov =
        cv::Mat::diag((cv::Mat_<double>(7, 1) << 1, 1, 1, 1, 0.01, 0.01, 1e-4));
    kf_.statePost = cv::Mat::zeros(7, 1, CV_64F);
    measure(box).copyTo(kf_.statePost.rowRange(0, 4));
  }
  int id() const { return id_; }
  void predict() {
    cv::Mat& x = kf_.statePost;
    if (x.at<double>(2) + x.at<double>(6) <= 0) x.at<double>(6) = 0.0;  // no negative area
    kf_.predict();
    kf_.statePost = kf_.statePre.clone();
    kf_.errorCovPost = kf_.errorCovPre.clone();
  }
  void correct(const cv::Rect2d& box) { kf_.correct(measure(box)); }
  cv::Rect2d box() const {
    const cv::Mat& x = kf_.statePost;
    const double s = std::max(x.at<double>(2), 1e-6), r = std::max(x.at<double>(3), 1e-6);
    const double w = std::sqrt(s * r), h = s / w;
    return {x.at<double>(0) - w / 2, x.at<double>(1) - h / 2, w, h};
  }
  int rounds_since_update = 0, hit_streak = 0;

 private:
  static cv::Mat measure(const cv::Rect2d& b) {
    return (cv::Mat_<double>(4, 1) << b.x + b.width / 2, b.y + b.height / 2, b.area(),
            b.width / std::max(b.height, 1e-6));
  }
  cv::KalmanFilter kf_;
  int id_;
};

// Detection i with track j, by IoU at least `least` (the rows are the detections).
std::vector<int> matchByIou(const std::vector<Detection2d>& dets, const std::vector<cv::Rect2d>& boxes,
                            double least) {
  cv::Mat cost(int(dets.size()), int(boxes.size()), CV_64F);
  for (int i = 0; i < cost.rows; ++i)
    for (int j = 0; j < cost.cols; ++j) {
      const double o = iou(dets[size_t(i)].box, boxes[size_t(j)]);
      cost.at<double>(i, j) = o >= least ? -o : kForbidden;
    }
  return assignMinCost(cost, kForbidden);
}

}  // namespace

std::vector<MotBox> runSort(const MotInput& in, const SortParams& p) {
  std::vector<MotBox> out;
  std::vector<KalmanBox> tracks;
  int next_id = 1, rounds = 0;
  static const std::vector<Detection2d> kNone;
  for (int f = 1; f <= in.frames; ++f) {
    for (KalmanBox& t : tracks) t.predict();  // the motion model steps every frame
    const auto reported = [&](const KalmanBox& t) {
      return t.rounds_since_update == 0 && (t.hit_streak >= p.min_hits || rounds <= p.min_hits);
    };
    if (!in.round(f)) {  // between rounds: the prediction of the tracks reported
      for (const KalmanBox& t : tracks)
        if (reported(t)) out.push_back({f, t.id(), t.box()});
      continue;
    }
    ++rounds;
    auto it = in.detections.find(f);
    const std::vector<Detection2d>& dets = it != in.detections.end() ? it->second : kNone;
    for (KalmanBox& t : tracks) {
      if (t.rounds_since_update > 0) t.hit_streak = 0;
      ++t.rounds_since_update;
    }
    std::vector<cv::Rect2d> predicted;
    for (const KalmanBox& t : tracks) predicted.push_back(t.box());
    const std::vector<int> a = matchByIou(dets, predicted, p.iou);
    for (size_t i = 0; i < dets.size(); ++i) {
      if (a[i] >= 0) {
        KalmanBox& t = tracks[size_t(a[i])];
        t.correct(dets[i].box);
        t.rounds_since_update = 0;
        ++t.hit_streak;
      } else {
        tracks.emplace_back(dets[i].box, next_id++);
        tracks.back().hit_streak = 1;
      }
    }
    for (const KalmanBox& t : tracks)
      if (reported(t)) out.push_back({f, t.id(), t.box()});
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                [&](const KalmanBox& t) { return t.rounds_since_update > p.max_age; }),
                 tracks.end());
  }
  return out;
}

std::vector<MotBox> runIouTracker(const MotInput& in, const IouTrackerParams& p) {
  struct Track {
    int id;
    std::vector<MotBox> boxes;
  };
  std::vector<MotBox> out;
  std::vector<Track> active;
  int next_id = 1;
  auto finish = [&](Track& t) {
    if (int(t.boxes.size()) >= p.t_min) out.insert(out.end(), t.boxes.begin(), t.boxes.end());
  };
  for (int f = 1; f <= in.frames; ++f) {
    if (!in.round(f)) continue;
    auto it = in.detections.find(f);
    std::vector<Detection2d> dets = it != in.detections.end() ? it->second : std::vector<Detection2d>();
    for (size_t k = active.size(); k-- > 0;) {
      Track& t = active[k];
      int best = -1;
      double best_iou = p.sigma_iou;
      for (size_t d = 0; d < dets.size(); ++d) {
        const double o = iou(t.boxes.back().box, dets[d].box);
        if (o >= best_iou) {
          best_iou = o;
          best = int(d);
        }
      }
      if (best >= 0) {
        t.boxes.push_back({f, t.id, dets[size_t(best)].box});
        dets.erase(dets.begin() + best);
      } else {
        finish(t);
        active.erase(active.begin() + long(k));
      }
    }
    for (const Detection2d& d : dets) active.push_back({next_id, {{f, next_id, d.box}}}), ++next_id;
  }
  for (Track& t : active) finish(t);
  return out;
}

}  // namespace swarmtrack::eval
