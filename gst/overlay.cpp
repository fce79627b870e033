#include "overlay.h"

#include <opencv2/imgproc.hpp>

namespace swarmtrack {

namespace {

// BT.601 limited range, as decoders produce for SD and most web video.
cv::Scalar rgbToYuv(const cv::Scalar& rgb) {
  const double r = rgb[0], g = rgb[1], b = rgb[2];
  return {16 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0,
          128 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0,
          128 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0};
}

cv::Mat planeMat(GstVideoFrame* frame, int plane, int comp, int channels) {
  return cv::Mat(GST_VIDEO_FRAME_COMP_HEIGHT(frame, comp), GST_VIDEO_FRAME_COMP_WIDTH(frame, comp),
                 CV_8UC(channels), GST_VIDEO_FRAME_PLANE_DATA(frame, plane),
                 size_t(GST_VIDEO_FRAME_PLANE_STRIDE(frame, plane)));
}

enum ValueKind { kRgb = 0, kYuv = 1 };

}  // namespace

void Overlay::rect(const cv::Rect2d& r, cv::Scalar rgb, int thickness) {
  shapes_.push_back({OverlayShape::Kind::Rect,
                     {cv::Point2f(float(r.x), float(r.y)),
                      cv::Point2f(float(r.x + r.width), float(r.y + r.height))},
                     0.f, rgb, thickness});
}

void Overlay::circle(cv::Point2d c, float radius, cv::Scalar rgb, int thickness) {
  shapes_.push_back({OverlayShape::Kind::Circle, {cv::Point2f(float(c.x), float(c.y))}, radius,
                     rgb, thickness});
}

void Overlay::polyline(const std::vector<cv::Point2f>& path, cv::Scalar rgb, int thickness) {
  if (path.size() >= 2) shapes_.push_back({OverlayShape::Kind::Polyline, path, 0.f, rgb, thickness});
}

// `offsets[k]` is the channel that receives value k (R,G,B or Y/U/V), or -1; channels not named
// (alpha, padding) are set to 255 so the drawing is opaque.
void Overlay::renderPlane(cv::Mat plane, double scale, const int* offsets, int kind) const {
  std::vector<cv::Point> pts;
  for (const OverlayShape& s : shapes_) {
    const cv::Scalar v = kind == kYuv ? rgbToYuv(s.rgb) : s.rgb;
    cv::Scalar colour(255, 255, 255, 255);
    for (int k = 0; k < 3; ++k)
      if (offsets[k] >= 0) colour[offsets[k]] = v[k];
    const int thickness =
        s.thickness == cv::FILLED ? cv::FILLED : std::max(1, int(std::lround(s.thickness * scale)));
    auto at = [&](const cv::Point2f& p) {
      return cv::Point(int(std::lround(p.x * scale)), int(std::lround(p.y * scale)));
    };
    switch (s.kind) {
      case OverlayShape::Kind::Rect:
        cv::rectangle(plane, at(s.points[0]), at(s.points[1]), colour, thickness);
        break;
      case OverlayShape::Kind::Circle:
        cv::circle(plane, at(s.points[0]), std::max(1, int(std::lround(s.radius * scale))), colour,
                   thickness);
        break;
      case OverlayShape::Kind::Polyline:
        pts.clear();
        for (const auto& p : s.points) pts.push_back(at(p));
        cv::polylines(plane, pts, false, colour, thickness);
        break;
    }
  }
}

void Overlay::render(GstVideoFrame* frame) const {
  if (shapes_.empty()) return;
  switch (GST_VIDEO_FRAME_FORMAT(frame)) {
    case GST_VIDEO_FORMAT_I420: {
      const int y[3] = {0, -1, -1}, u[3] = {-1, 0, -1}, v[3] = {-1, -1, 0};
      renderPlane(planeMat(frame, 0, 0, 1), 1.0, y, kYuv);
      renderPlane(planeMat(frame, 1, 1, 1), 0.5, u, kYuv);
      renderPlane(planeMat(frame, 2, 2, 1), 0.5, v, kYuv);
      break;
    }
    case GST_VIDEO_FORMAT_NV12: {
      const int y[3] = {0, -1, -1}, uv[3] = {-1, 0, 1};
      renderPlane(planeMat(frame, 0, 0, 1), 1.0, y, kYuv);
      renderPlane(planeMat(frame, 1, 1, 2), 0.5, uv, kYuv);
      break;
    }
    default: {
      const int channels = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
      const int rgb[3] = {int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 0)),
                          int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 1)),
                          int(GST_VIDEO_FRAME_COMP_POFFSET(frame, 2))};
      renderPlane(planeMat(frame, 0, 0, channels), 1.0, rgb, kRgb);
      break;
    }
  }
}

}  // namespace swarmtrack
