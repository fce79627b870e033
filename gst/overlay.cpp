#include "overlay.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "frame_convert.h"

namespace swarmtrack {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;

// The 8-bit Y, U, V codes of an RGB colour in the frame's matrix and range.
cv::Scalar rgbToYuv(const cv::Scalar& rgb, const YuvCoding& c) {
  const double r = rgb[0] / 255.0, g = rgb[1] / 255.0, b = rgb[2] / 255.0;
  const double y = c.kr * r + (1 - c.kr - c.kb) * g + c.kb * b;
  const double pb = (b - y) / (2 * (1 - c.kb)), pr = (r - y) / (2 * (1 - c.kr));
  return {c.y_offset + c.y_scale * y, c.c_offset + c.c_scale * pb, c.c_offset + c.c_scale * pr};
}

cv::Mat planeMat(GstVideoFrame* frame, int plane, int comp, int channels) {
  return cv::Mat(GST_VIDEO_FRAME_COMP_HEIGHT(frame, comp), GST_VIDEO_FRAME_COMP_WIDTH(frame, comp),
                 CV_8UC(channels), GST_VIDEO_FRAME_PLANE_DATA(frame, plane),
                 size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, plane)));
}

}  // namespace

void Overlay::add(Kind kind, size_t count, float radius, cv::Scalar rgb, int thickness) {
  shapes_.push_back({kind, points_.size() - count, count, radius, rgb, thickness, {}});
}

void Overlay::rect(const cv::Rect2d& r, cv::Scalar rgb, int thickness) {
  points_.emplace_back(float(r.x), float(r.y));
  points_.emplace_back(float(r.x + r.width), float(r.y + r.height));
  add(Kind::Rect, 2, 0.f, rgb, thickness);
}

void Overlay::circle(cv::Point2d c, float radius, cv::Scalar rgb, int thickness) {
  points_.emplace_back(float(c.x), float(c.y));
  add(Kind::Circle, 1, radius, rgb, thickness);
}

void Overlay::line(cv::Point2f a, cv::Point2f b, cv::Scalar rgb, int thickness) {
  points_.push_back(a);
  points_.push_back(b);
  add(Kind::Path, 2, 0.f, rgb, thickness);
}

void Overlay::beginPath(cv::Scalar rgb, int thickness) { add(Kind::Path, 0, 0.f, rgb, thickness); }

void Overlay::point(cv::Point2f p) {
  points_.push_back(p);
  ++shapes_.back().count;
}

void Overlay::label(const char* text, cv::Point2d at, cv::Scalar rgb, double size) {
  points_.emplace_back(float(at.x), float(at.y));
  add(Kind::Label, 1, float(size), rgb, std::max(1, int(std::lround(size))));
  std::strncpy(shapes_.back().text.data(), text, shapes_.back().text.size() - 1);
}

int Overlay::labelHeight(double size) {
  int baseline = 0;
  const int thickness = std::max(1, int(std::lround(size)));
  return cv::getTextSize("0", kFont, kFontScale * size, thickness, &baseline).height + baseline +
         2;
}

int Overlay::labelWidth(const char* text, double size) {
  int baseline = 0;
  const int thickness = std::max(1, int(std::lround(size)));
  return cv::getTextSize(text, kFont, kFontScale * size, thickness, &baseline).width;
}

// `offsets[k]` is the channel that receives value k (R,G,B or Y/U/V), or -1; channels not named
// (alpha, padding) are set to 255 so the drawing is opaque.
void Overlay::renderPlane(cv::Mat plane, double scale, const int* offsets, bool yuv,
                          const GstVideoInfo* info, cv::Point2f origin) const {
  const YuvCoding coding = yuvCoding(info);
  for (const Shape& s : shapes_) {
    const cv::Scalar v = yuv ? rgbToYuv(s.rgb, coding) : s.rgb;
    cv::Scalar colour(255, 255, 255, 255);
    for (int k = 0; k < 3; ++k)
      if (offsets[k] >= 0) colour[offsets[k]] = v[k];
    const int thickness =
        s.thickness == cv::FILLED ? cv::FILLED : std::max(1, int(std::lround(s.thickness * scale)));
    auto at = [&](size_t i) {
      const cv::Point2f p = points_[s.first + i] - origin;
      return cv::Point(int(std::lround(p.x * scale)), int(std::lround(p.y * scale)));
    };
    switch (s.kind) {
      case Kind::Rect:
        cv::rectangle(plane, at(0), at(1), colour, thickness);
        break;
      case Kind::Circle:
        cv::circle(plane, at(0), std::max(1, int(std::lround(s.radius * scale))), colour,
                   thickness);
        break;
      case Kind::Path:
        // Segment by segment: cv::polylines copies its points into a new vector every call.
        for (size_t i = 1; i < s.count; ++i) cv::line(plane, at(i - 1), at(i), colour, thickness);
        break;
      case Kind::Label:
        cv::putText(plane, s.text.data(), at(0), kFont, kFontScale * s.radius * scale, colour,
                    std::max(1, int(std::lround(s.thickness * scale))));
        break;
    }
  }
}

cv::Rect Overlay::bounds(cv::Size frame) const {
  cv::Rect box;
  for (const Shape& s : shapes_) {
    const int pad = int(std::ceil(s.radius)) + s.thickness + 2;
    for (size_t i = 0; i < s.count; ++i) {
      const cv::Point p(cvFloor(points_[s.first + i].x), cvFloor(points_[s.first + i].y));
      cv::Rect around(p.x - pad, p.y - pad, 2 * pad + 1, 2 * pad + 1);
      if (s.kind == Kind::Label)  // text runs right of and above its corner
        around |= cv::Rect(p.x - 2, p.y - labelHeight(s.radius) - 2,
                           labelWidth(s.text.data(), s.radius) + 4, labelHeight(s.radius) + 4);
      box |= around;
    }
  }
  return box & cv::Rect(cv::Point(), frame);
}

void Overlay::renderYuv422(GstVideoFrame* frame) const {
  const int width = GST_VIDEO_FRAME_WIDTH(frame), pairs = (width + 1) / 2;
  const cv::Rect r = bounds({width, GST_VIDEO_FRAME_HEIGHT(frame)});
  if (r.empty()) return;
  cv::Mat packed(GST_VIDEO_FRAME_HEIGHT(frame), pairs, CV_8UC4,
                 GST_VIDEO_FRAME_PLANE_DATA(frame, 0),
                 size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, 0)));
  const Yuv422Layout layout = yuv422Layout(GST_VIDEO_FRAME_FORMAT(frame));
  const int x0 = r.x & ~1, x1 = std::min(2 * pairs, (r.x + r.width + 1) & ~1);
  cv::Mat rows = packed.rowRange(r.y, r.y + r.height);
  unpackYuv422(rows, x0, x1, layout, yuv444_);
  yuv444_.copyTo(unpacked_);
  const int yuv[3] = {0, 1, 2};
  renderPlane(yuv444_, 1.0, yuv, true, &frame->info, cv::Point2f(float(x0), float(r.y)));
  packYuv422(yuv444_, unpacked_, x0, layout, rows);
}

void Overlay::render(GstVideoFrame* frame) const {
  if (shapes_.empty()) return;
  const GstVideoInfo* info = &frame->info;
  switch (GST_VIDEO_FRAME_FORMAT(frame)) {
    case GST_VIDEO_FORMAT_I420: {
      const int y[3] = {0, -1, -1}, u[3] = {-1, 0, -1}, v[3] = {-1, -1, 0};
      renderPlane(planeMat(frame, 0, 0, 1), 1.0, y, true, info);
      renderPlane(planeMat(frame, 1, 1, 1), 0.5, u, true, info);
      renderPlane(planeMat(frame, 2, 2, 1), 0.5, v, true, info);
      break;
    }
    case GST_VIDEO_FORMAT_NV12: {
      const int y[3] = {0, -1, -1}, uv[3] = {-1, 0, 1};
      renderPlane(planeMat(frame, 0, 0, 1), 1.0, y, true, info);
      renderPlane(planeMat(frame, 1, 1, 2), 0.5, uv, true, info);
      break;
    }
    case GST_VIDEO_FORMAT_GRAY8: {
      const int y[3] = {0, -1, -1};
      renderPlane(planeMat(frame, 0, 0, 1), 1.0, y, true, info);
      break;
    }
    case GST_VIDEO_FORMAT_YUY2:
    case GST_VIDEO_FORMAT_UYVY:
      renderYuv422(frame);
      break;
    default: {
      const int channels = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
      const int rgb[3] = {int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 0)),
                          int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 1)),
                          int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 2))};
      renderPlane(planeMat(frame, 0, 0, channels), 1.0, rgb, false, info);
      break;
    }
  }
}

}  // namespace swarmtrack
