#include "swarmtrack/layout.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace swarmtrack {

double patchVariance(const cv::Mat& frame, cv::Point2f c, float side) {
  const cv::Rect r = cv::Rect(int(std::lround(c.x - side / 2)), int(std::lround(c.y - side / 2)),
                              int(std::lround(side)), int(std::lround(side))) &
                     cv::Rect(0, 0, frame.cols, frame.rows);
  if (r.area() < 2) return 0.0;
  cv::Scalar mean, dev;
  cv::meanStdDev(frame(r), mean, dev);
  return (dev[0] * dev[0] + dev[1] * dev[1] + dev[2] * dev[2]) / 3.0;
}

std::vector<std::pair<int, int>> delaunayLinks(const std::vector<cv::Point2f>& points) {
  std::vector<std::pair<int, int>> links;
  if (points.size() < 2) return links;
  if (points.size() == 2) return {{0, 1}};
  cv::Rect2f bounds = cv::boundingRect(points);
  cv::Subdiv2D subdiv(cv::Rect(int(std::floor(bounds.x)) - 1, int(std::floor(bounds.y)) - 1,
                               int(std::ceil(bounds.width)) + 3, int(std::ceil(bounds.height)) + 3));
  std::map<std::pair<float, float>, int> index;
  for (size_t i = 0; i < points.size(); ++i) {
    index[{points[i].x, points[i].y}] = int(i);
    subdiv.insert(points[i]);
  }
  std::vector<cv::Vec4f> edges;
  subdiv.getEdgeList(edges);
  for (const cv::Vec4f& e : edges) {
    const auto a = index.find({e[0], e[1]}), b = index.find({e[2], e[3]});
    if (a == index.end() || b == index.end()) continue;  // an edge to the outer virtual vertices
    links.emplace_back(std::min(a->second, b->second), std::max(a->second, b->second));
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end()), links.end());
  return links;
}

namespace {

float particleSide(const cv::Rect2d& box, const LayoutParams& p) {
  const double smaller = std::min(box.width, box.height);
  return float(std::min(smaller, std::max(p.min_side, p.particle_fraction * smaller)));
}

// A grid of cell half a particle side (so neighbours overlap by 50%), with its (row, col)
// neighbours linked (4 or 8 of them) or a Delaunay triangulation.
LayoutResult grid(const cv::Mat& frame, const cv::Rect2d& box, Layout layout,
                  const LayoutParams& p) {
  const float side = particleSide(box, p);
  float spacing = side / 2;
  int cols = std::max(1, int((box.width - side) / spacing) + 1);
  int rows = std::max(1, int((box.height - side) / spacing) + 1);
  while (cols * rows > p.max_particles && spacing < side) {  // too many: a coarser grid
    spacing *= 1.1f;
    cols = std::max(1, int((box.width - side) / spacing) + 1);
    rows = std::max(1, int((box.height - side) / spacing) + 1);
  }
  while (cols * rows > p.max_particles) (cols >= rows ? cols : rows)--;  // keep the centre
  const float x0 = float(box.x + box.width / 2 - (cols - 1) * spacing / 2);
  const float y0 = float(box.y + box.height / 2 - (rows - 1) * spacing / 2);
  std::vector<int> id(size_t(cols) * rows, -1);
  LayoutResult out;
  for (int pass = 0; pass < 2 && out.points.empty(); ++pass)  // all flat: keep them all
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const cv::Point2f at(x0 + c * spacing, y0 + r * spacing);
        if (pass == 0 && patchVariance(frame, at, side) < p.min_variance) continue;
        id[size_t(r) * cols + c] = int(out.points.size());
        out.points.push_back({at, side});
      }
  if (layout == Layout::DelaunayGrid) {
    std::vector<cv::Point2f> pts;
    for (const auto& q : out.points) pts.push_back(q.at);
    out.links = delaunayLinks(pts);
    return out;
  }
  const int dr[4] = {0, 1, 1, 1}, dc[4] = {1, 0, 1, -1};  // right, down, diagonals
  const int directions = layout == Layout::RigidGrid ? 4 : 2;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int a = id[size_t(r) * cols + c];
      if (a < 0) continue;
      for (int k = 0; k < directions; ++k) {
        const int rr = r + dr[k], cc = c + dc[k];
        if (rr >= rows || cc < 0 || cc >= cols) continue;
        const int b = id[size_t(rr) * cols + cc];
        if (b >= 0) out.links.emplace_back(a, b);
      }
    }
  return out;
}

// Keeps points (strongest first) whose patches overlap any kept one by at most half a side.
std::vector<LayoutPoint> spread(const std::vector<LayoutPoint>& sorted, int max_points) {
  std::vector<LayoutPoint> kept;
  for (const LayoutPoint& q : sorted) {
    bool ok = true;
    for (const LayoutPoint& k : kept) {
      const float need = 0.5f * std::max(q.side, k.side);
      if (std::abs(q.at.x - k.at.x) < need && std::abs(q.at.y - k.at.y) < need) {
        ok = false;
        break;
      }
    }
    if (ok) kept.push_back(q);
    if (int(kept.size()) >= max_points) break;
  }
  return kept;
}

}  // namespace

LayoutResult makeLayout(const cv::Mat& frame, const cv::Rect2d& box, Layout layout,
                        const LayoutParams& p) {
  if (layout == Layout::SimpleGrid || layout == Layout::RigidGrid ||
      layout == Layout::DelaunayGrid)
    return grid(frame, box, layout, p);

  const float side = particleSide(box, p);
  const cv::Rect roi = cv::Rect(box) & cv::Rect(0, 0, frame.cols, frame.rows);
  cv::Mat grey;
  cv::cvtColor(frame(roi), grey, cv::COLOR_BGR2GRAY);
  std::vector<LayoutPoint> candidates;
  if (layout == Layout::Klt) {
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(grey, corners, p.max_particles * 2, 0.01, side / 2);
    for (const auto& c : corners) candidates.push_back({c + cv::Point2f(roi.tl()), side});
  } else {
    std::vector<cv::KeyPoint> keys;
    cv::SIFT::create()->detect(grey, keys);
    std::sort(keys.begin(), keys.end(),
              [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    const float largest = float(std::min(box.width, box.height) * 0.5);
    // The keypoint's scale gives its patch: twice its diameter, so the blob has context.
    const float smallest = std::min(float(p.min_side), largest);
    for (const auto& k : keys)
      candidates.push_back({k.pt + cv::Point2f(roi.tl()), std::clamp(2 * k.size, smallest, largest)});
  }
  std::vector<LayoutPoint> usable;
  for (const auto& c : candidates)
    if (patchVariance(frame, c.at, c.side) >= p.min_variance) usable.push_back(c);
  LayoutResult out;
  out.points = spread(usable, p.max_particles);
  if (out.points.size() < 3) return grid(frame, box, Layout::DelaunayGrid, p);
  std::vector<cv::Point2f> pts;
  for (const auto& q : out.points) pts.push_back(q.at);
  out.links = delaunayLinks(pts);
  return out;
}

}  // namespace swarmtrack
