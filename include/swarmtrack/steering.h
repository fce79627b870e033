// Steering rules of the tracking swarm (thesis 4.4). Each rule returns a vector; the caller
// weighs and adds them (equation 4.8), as in Reynolds' boids.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

namespace swarmtrack {

using Vec2 = Eigen::Vector2d;

// Keeps a position on the pixels of a width x height frame.
inline void clampToFrame(Vec2& x, int width, int height) {
  x.x() = std::clamp(x.x(), 0.0, width - 1.0);
  x.y() = std::clamp(x.y(), 0.0, height - 1.0);
}

struct HuntResult {
  Vec2 vector = Vec2::Zero();  // V1, equation 4.3
  double comfort = 0.0;        // c_p, equation 4.4
};

// Rule 1, hunt: the interest-weighted mean offset to the preys of the n x n window around x
// (every `stride` pixels, for pyramid-like wide searches), reading only the preys inside
// `readable`. `rowInterest(qy, first, count)` returns the interest of row qy: a function of
// qx giving beta_qp >= 0, asked for the `count` columns first, first + stride, ... (a row at
// a time, so a map's row is looked up, or the row's interests computed, once per row).
template <class RowInterest>
HuntResult hunt(const Vec2& x, int n, int stride, const cv::Rect& readable,
                RowInterest&& rowInterest) {
  HuntResult r;
  const int half = n / 2;
  const int cx = int(std::lround(x.x())), cy = int(std::lround(x.y()));
  // The window's steps i (and rows j) whose pixels lie inside `readable`.
  auto floorDiv = [](int a, int b) { return a >= 0 ? a / b : -((b - 1 - a) / b); };
  auto steps = [&](int centre, int lo, int size, int& first, int& last) {
    first = std::max(-half, -floorDiv(centre - lo, stride));
    last = std::min(half, floorDiv(lo + size - 1 - centre, stride));
  };
  int i0, i1, j0, j1;
  steps(cx, readable.x, readable.width, i0, i1);
  steps(cy, readable.y, readable.height, j0, j1);
  double sum = 0.0, sx = 0.0, sy = 0.0, comfort = 0.0;
  for (int j = j0; j <= j1 && i0 <= i1; ++j) {
    const int qy = cy + j * stride;
    const auto interest = rowInterest(qy, cx + i0 * stride, i1 - i0 + 1);
    // Row by row: a row's preys share their vertical offset, so it multiplies their sum once.
    // No branch per prey: one that does not attract adds nothing (a zero) to the sums.
    double row_sum = 0.0, row_sx = 0.0;
    for (int i = i0; i <= i1; ++i) {
      const int qx = cx + i * stride;
      const double interest_q = interest(qx);
      const double beta = interest_q > 0.0 ? interest_q : 0.0;
      row_sum += beta;
      row_sx += (qx - x.x()) * beta;
      comfort = std::max(comfort, beta);
    }
    sum += row_sum;
    sx += row_sx;
    sy += (qy - x.y()) * row_sum;
  }
  r.comfort = comfort;
  if (sum > 0.0) r.vector = Vec2(sx / sum, sy / sum);
  return r;
}

// The row interest of hunt() for an interest(qx, qy) of single pixels.
template <class Interest>
auto perPixel(const Interest& interest) {
  return [&interest](int qy, int, int) {
    return [&interest, qy](int qx) { return interest(qx, qy); };
  };
}

// Sums over the whole swarm, from which each particle's view of its flockmates (everyone but
// itself) is derived in O(1).
struct SwarmSums {
  Vec2 weighted_position = Vec2::Zero();  // sum of c_r x_r
  Vec2 weighted_velocity = Vec2::Zero();  // sum of c_r v_r
  double weight = 0.0;                    // sum of c_r
};

// Rule 2, cohesion (4.5): towards the comfort-weighted centre of the flockmates.
Vec2 cohesion(const Vec2& x, const Vec2& v, double c, const SwarmSums& sums);
// Rule 3, alignment (4.6): the comfort-weighted mean velocity of the flockmates.
Vec2 alignment(const Vec2& x, const Vec2& v, double c, const SwarmSums& sums);
// Rule 4, separation (4.7): away from each flockmate closer than n/2 (Manhattan distance).
Vec2 separation(const Vec2& x, const std::vector<Vec2>& neighbours, int n);

// Equations 4.1 and 4.2: the comfort-weighted centroid and velocity of a swarm, with the
// weighted RMS distance to the centroid. With all weights zero, plain means.
struct SwarmCentre {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double dispersion = 0.0;
};
SwarmCentre weightedCentre(const std::vector<Vec2>& x, const std::vector<Vec2>& v,
                           const std::vector<double>& weight);

// Rule 4 for every particle at once, at a cost that does not grow with the swarm's density.
// With u = x + y and v = x - y the Manhattan ball |dx| + |dy| < n/2 is the open square
// |du| < n/2, |dv| < n/2, and the rule is (count * x - sum of positions) over that square:
// an offline sweep along u with a Fenwick tree over v ranks gives both in O(N log N).
class SeparationSweep {
 public:
  // away[i] == separation(positions[i], every other position, n), up to rounding.
  void compute(const std::vector<Vec2>& positions, int n, std::vector<Vec2>& away);

 private:
  struct Sums {
    double count = 0, x = 0, y = 0;
  };
  void add(int rank, const Sums& s);
  Sums prefix(int rank) const;  // over ranks 0 .. rank-1
  std::vector<double> u_, v_;
  std::vector<int> by_u_, by_v_, rank_, lo_, hi_;  // v rank and v range of each particle
  std::vector<Sums> tree_, inside_;
};

}  // namespace swarmtrack
