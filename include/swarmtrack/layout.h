// Where a ragdoll's particles go and how they are linked (thesis 5.4.4, 6.2).
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace swarmtrack {

enum class Layout {
  SimpleGrid,    // grid, each particle linked to its 4 neighbours
  RigidGrid,     // grid, 8 neighbours
  DelaunayGrid,  // grid, Delaunay links
  Klt,           // KLT corners, Delaunay links
  Salient,       // scale-space (SIFT/DoG) keypoints sized by their scale, Delaunay links
};

struct LayoutParams {
  double particle_fraction = 0.2;  // particle side as a fraction of the box's smaller side
  double min_side = 8.0;           // ...but at least this many pixels (matching needs texture)
  double min_variance = 25.0;      // patches with less colour variance are rejected
  int max_particles = 200;
};

struct LayoutPoint {
  cv::Point2f at;
  float side;
};

struct LayoutResult {
  std::vector<LayoutPoint> points;
  std::vector<std::pair<int, int>> links;
};

// Lays particles out over `box` of an 8-bit BGR frame. Salient layouts fall back to the
// Delaunay grid when the box holds fewer than three usable points.
LayoutResult makeLayout(const cv::Mat& frame, const cv::Rect2d& box, Layout layout,
                        const LayoutParams& params);

// Edges of the Delaunay triangulation of `points` (OpenCV's Subdiv2D), each once, as index pairs.
std::vector<std::pair<int, int>> delaunayLinks(const std::vector<cv::Point2f>& points);

// Mean per-channel colour variance of the square patch (clipped to the frame).
double patchVariance(const cv::Mat& frame, cv::Point2f centre, float side);

}  // namespace swarmtrack
