// Scores of single-object tracking: per frame (IoU, centre error, the thesis' epsilons) and per
// sequence (success AUC, precision at 20 px, medians, fraction lost).
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack::eval {

double iou(const cv::Rect2d& a, const cv::Rect2d& b);
double centreError(const cv::Rect2d& truth, const cv::Point2d& centre);
// Radius of the circle enclosing a box: half its diagonal (the thesis' object size m_s).
double enclosingRadius(const cv::Rect2d& box);
// Equation 6.1: centre distance over the target's enclosing radius.
double epsilonS(const cv::Rect2d& truth, const cv::Point2d& centre);
// Equation 6.2: distance in (position, size) space over the target's enclosing radius, with
// `size` the tracker's size (a ragdoll: its centre's distance to the furthest particle).
double epsilonA(const cv::Rect2d& truth, const cv::Point2d& centre, double size);

// Area under the success curve: the fraction of frames with IoU above t, averaged over
// t = 0, 0.05, ..., 1.
double successAuc(const std::vector<double>& ious);
// Fraction of frames with centre error at most `pixels`.
double precisionAt(const std::vector<double>& errors, double pixels = 20.0);
double median(std::vector<double> values);

// What a tracker reported on one frame.
struct Report {
  cv::Rect2d box;
  cv::Point2d centre;
  double size = 0.0;    // for epsilon(A); the box's enclosing radius when there are no particles
  bool reported = false;
  bool lost = false;
  double confidence = std::numeric_limits<double>::quiet_NaN();  // NaN: the tracker gives none
};

// How far a tracker's own `lost` flag and `confidence` can be trusted. A frame is on target
// at IoU >= 0.5, off target at IoU < 0.1 or where the target is absent; frames in between
// count for neither. A frame without a report counts as flagged lost.
struct TrustFrames {
  int on = 0, off = 0;                  // frames on and off target
  int on_flagged = 0, off_flagged = 0;  // of those, the ones flagged lost
  std::vector<double> confidence_on, confidence_off;  // where the tracker gave a confidence
  void pool(const TrustFrames& other);
};

struct TrustScore {
  double lost_precision = 0, lost_recall = 0, lost_f1 = 0;  // of `lost` against off target
  double on_flagged = 0;                                    // share of on-target frames flagged
  double confidence_auc = std::numeric_limits<double>::quiet_NaN();  // ROC AUC, on vs off
};
TrustScore summariseTrust(const TrustFrames& frames);

// Area under the ROC curve of a score separating `positives` from `negatives`: the
// probability that a positive scores above a negative (ties count half). NaN if either is
// empty.
double rocAuc(const std::vector<double>& positives, const std::vector<double>& negatives);

struct FrameScores {
  std::vector<double> iou, error, eps_s, eps_a;
  std::vector<double> size_ratio;  // sqrt(reported box area / true area): does size follow?
  std::vector<double> confidence;  // with `iou`: the confidence reported (NaN: none)
  int lost = 0;  // frames reported lost or not reported at all
  TrustFrames trust;
};

struct SequenceScore {
  int frames = 0;
  double auc = 0, precision20 = 0, mean_iou = 0, mean_error = 0, median_eps_s = 0,
         median_eps_a = 0, lost_fraction = 0, ms_per_frame = 0;
};

// One-pass protocol: frames 2..N are scored (the first is the initialisation), frames whose
// truth is NaN or empty are skipped; a frame without a report keeps the previous report.
FrameScores scoreFrames(const std::vector<cv::Rect2d>& truth, const std::vector<Report>& reports);
SequenceScore summarise(const FrameScores& frames);

}  // namespace swarmtrack::eval
