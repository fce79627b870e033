#include "track_drawing.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {

cv::Scalar weightColour(float w) { return cv::Scalar(255 * (1 - w), 255 * w, 0); }

// White at rest, towards red when stretched and blue when compressed (full at 50%).
cv::Scalar strainColour(float strain) {
  const double t = std::clamp(std::abs(strain) * 2.0, 0.0, 1.0);
  return strain > 0 ? cv::Scalar(255, 255 * (1 - t), 255 * (1 - t))
                    : cv::Scalar(255 * (1 - t), 255 * (1 - t), 255);
}

const cv::Scalar kOnTarget(40, 255, 40), kLost(255, 40, 40);

}  // namespace

void drawTrack(Overlay& o, const Track& t, unsigned draw, cv::Size frame, size_t trail) {
  const Estimate& e = t.estimate;
  const size_t points = std::min(trail, t.trail.size());
  if (draw & kDrawTrails && points >= 2) {
    o.beginPath(cv::Scalar(0, 200, 255), 1);
    for (size_t i = t.trail.size() - points; i < t.trail.size(); ++i) o.point(t.trail[i]);
  }
  if (draw & kDrawLinks)
    for (const auto& l : t.links) {
      const auto &a = t.particles[l.a], &b = t.particles[l.b];
      o.line(cv::Point2f(a.x, a.y), cv::Point2f(b.x, b.y), strainColour(l.strain), 1);
    }
  if (draw & (kDrawParticles | kDrawMasses)) {
    float heaviest = 0.f;
    for (const auto& p : t.particles) heaviest = std::max(heaviest, p.mass);
    const bool by_mass = (draw & kDrawMasses) && heaviest > 0.f;
    for (const auto& p : t.particles)
      o.circle(cv::Point2d(p.x, p.y), by_mass ? 2.5f : 1.5f,
               weightColour(by_mass ? p.mass / heaviest : p.weight), cv::FILLED);
  }
  const cv::Scalar colour = e.lost ? kLost : kOnTarget;
  if (draw & kDrawBox) o.rect(e.box, colour, 2);
  if (draw & kDrawIds) {
    // Above the box's top-left corner, or just inside it when the box touches the top; as
    // large on a 4K frame as on a 480-line one.
    char text[16];
    std::snprintf(text, sizeof text, "%u", t.id);
    const double size = std::max(1.0, frame.height / 480.0);
    const double h = Overlay::labelHeight(size);
    const double x = std::clamp(e.box.x, 0.0, std::max(0.0, frame.width - 2 * h));
    const double y = e.box.y >= h ? e.box.y - 3 : std::min(e.box.y + h, double(frame.height));
    // On a dark plate, so that it reads on any background (green on green, too).
    const double margin = std::max(1.0, size);
    o.rect(cv::Rect2d(x, y - h + margin, Overlay::labelWidth(text, size) + 2 * margin, h),
           cv::Scalar(0, 0, 0), cv::FILLED);
    o.label(text, cv::Point2d(x + margin, y), colour, size);
  }
  if (draw & kDrawCentroid) o.circle(e.centre, 3.f, cv::Scalar(255, 255, 0), cv::FILLED);
}

}  // namespace swarmtrack
