// What an element draws on a frame, kept as shapes so the same drawing lands correctly on
// every supported layout (packed RGB with any channel order, or the planes of I420/NV12, in
// the caps' colour matrix and range). Shapes and their points live in flat arrays that keep
// their capacity, so drawing allocates nothing per frame once warm.
#pragma once

#include <array>
#include <gst/video/video.h>
#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

class Overlay {
 public:
  void clear() {
    shapes_.clear();
    points_.clear();
  }
  bool empty() const { return shapes_.empty(); }
  void rect(const cv::Rect2d& r, cv::Scalar rgb, int thickness = 2);
  void circle(cv::Point2d c, float radius, cv::Scalar rgb, int thickness = 1);
  void line(cv::Point2f a, cv::Point2f b, cv::Scalar rgb, int thickness = 1);
  // An open path: add its points with point() after beginPath().
  void beginPath(cv::Scalar rgb, int thickness = 1);
  void point(cv::Point2f p);
  // A short text (up to 15 characters) with its bottom-left corner at `at`, `size` times the
  // base size (about 10 pixels high).
  void label(const char* text, cv::Point2d at, cv::Scalar rgb, double size = 1.0);
  // Height in pixels of label() text of that size, with its margin.
  static int labelHeight(double size = 1.0);
  // Width in pixels of `text` drawn by label() at that size.
  static int labelWidth(const char* text, double size = 1.0);
  // Draws every shape into the frame (mapped writable).
  void render(GstVideoFrame* frame) const;

 private:
  enum class Kind { Rect, Circle, Path, Label };
  struct Shape {
    Kind kind;
    size_t first, count;  // its points in points_
    float radius;         // Circle: its radius; Label: its size
    cv::Scalar rgb;
    int thickness;        // cv::FILLED fills
    std::array<char, 16> text;
  };
  void add(Kind kind, size_t count, float radius, cv::Scalar rgb, int thickness);
  // Draws every shape on `plane`, whose pixel (0, 0) is frame point `origin` * `scale`.
  void renderPlane(cv::Mat plane, double scale, const int* offsets, bool yuv,
                   const GstVideoInfo* info, cv::Point2f origin = {}) const;
  // Packed 4:2:2: the shapes' bounding region unpacked to 4:4:4, drawn, packed back.
  void renderYuv422(GstVideoFrame* frame) const;
  // The frame pixels the shapes may touch.
  cv::Rect bounds(cv::Size frame) const;
  std::vector<Shape> shapes_;
  std::vector<cv::Point2f> points_;
  mutable cv::Mat yuv444_, unpacked_;  // renderYuv422's scratch
};

}  // namespace swarmtrack
