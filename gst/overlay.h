// What an element draws on a frame, kept as shapes so the same drawing lands correctly on
// every supported layout (packed RGB with any channel order, or the planes of I420/NV12).
#pragma once

#include <gst/video/video.h>
#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

struct OverlayShape {
  enum class Kind { Rect, Circle, Polyline } kind;
  std::vector<cv::Point2f> points;  // Rect: two corners; Circle: centre; Polyline: the path
  float radius = 0.f;
  cv::Scalar rgb;
  int thickness = 1;                // cv::FILLED fills
};

class Overlay {
 public:
  void clear() { shapes_.clear(); }
  bool empty() const { return shapes_.empty(); }
  void rect(const cv::Rect2d& r, cv::Scalar rgb, int thickness = 2);
  void circle(cv::Point2d c, float radius, cv::Scalar rgb, int thickness = 1);
  void polyline(const std::vector<cv::Point2f>& path, cv::Scalar rgb, int thickness = 1);
  // Draws every shape into the frame (mapped writable).
  void render(GstVideoFrame* frame) const;

 private:
  void renderPlane(cv::Mat plane, double scale, const int* offsets, int value_kind) const;
  std::vector<OverlayShape> shapes_;
};

}  // namespace swarmtrack
