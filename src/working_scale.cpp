#include "swarmtrack/working_scale.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

WorkingScale::WorkingScale(int step) : step_(step), scale_(std::pow(2.0, -0.5 * step)) {}

WorkingScale WorkingScale::forBox(const cv::Rect2d& box) {
  if (box.area() <= kArea) return WorkingScale();
  // The least step that brings the box within kArea.
  return WorkingScale(std::min(kSteps, int(std::ceil(std::log2(box.area() / kArea) - 1e-9))));
}

cv::Size WorkingScale::picture(cv::Size full) const {
  if (!active()) return full;
  // Whole working pixels only: each then lies inside the frame, and regions sample it at
  // exactly the working scale.
  return {std::max(1, int(full.width * scale_)), std::max(1, int(full.height * scale_))};
}

cv::Rect2d WorkingScale::in(const cv::Rect2d& b) const {
  return {b.x * scale_, b.y * scale_, b.width * scale_, b.height * scale_};
}

cv::Rect2d WorkingScale::out(const cv::Rect2d& b) const {
  return {b.x / scale_, b.y / scale_, b.width / scale_, b.height / scale_};
}

void WorkingScale::out(Estimate& e) const {
  if (!active()) return;
  e.box = out(e.box);
  e.centre /= scale_;
  e.velocity /= scale_;
  e.dispersion /= scale_;
}

void WorkingScale::out(std::vector<ParticleSample>& particles) const {
  if (!active()) return;
  for (ParticleSample& p : particles) {
    p.x = float(p.x / scale_);
    p.y = float(p.y / scale_);
  }
}

void WorkingScale::out(std::vector<LinkSample>& links) const {
  if (!active()) return;
  for (LinkSample& l : links) l.rest = float(l.rest / scale_);  // strains keep their ratio
}

}  // namespace swarmtrack
