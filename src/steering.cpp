#include "swarmtrack/steering.h"

#include <algorithm>

namespace swarmtrack {

Vec2 cohesion(const Vec2& x, const Vec2&, double c, const SwarmSums& sums) {
  const double weight = sums.weight - c;
  if (weight <= 1e-12) return Vec2::Zero();
  const Vec2 centre = (sums.weighted_position - c * x) / weight;
  return centre - x;
}

Vec2 alignment(const Vec2&, const Vec2& v, double c, const SwarmSums& sums) {
  const double weight = sums.weight - c;
  if (weight <= 1e-12) return Vec2::Zero();
  return (sums.weighted_velocity - c * v) / weight;
}

Vec2 separation(const Vec2& x, const std::vector<Vec2>& neighbours, int n) {
  Vec2 away = Vec2::Zero();
  const double limit = n * 0.5;
  for (const Vec2& r : neighbours) {
    const Vec2 d = x - r;
    if (d.cwiseAbs().sum() < limit) away += d;
  }
  return away;
}

SwarmCentre weightedCentre(const std::vector<Vec2>& x, const std::vector<Vec2>& v,
                           const std::vector<double>& weight) {
  SwarmCentre c;
  if (x.empty()) return c;
  double total = 0.0;
  for (double w : weight) total += w;
  const bool plain = total <= 1e-12;
  if (plain) total = double(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double w = plain ? 1.0 : weight[i];
    c.position += w * x[i];
    c.velocity += w * v[i];
  }
  c.position /= total;
  c.velocity /= total;
  double spread = 0.0;
  for (size_t i = 0; i < x.size(); ++i)
    spread += (plain ? 1.0 : weight[i]) * (x[i] - c.position).squaredNorm();
  c.dispersion = std::sqrt(spread / total);
  return c;
}

int NeighbourGrid::cellIndex(const Vec2& p, int* cx, int* cy) const {
  *cx = std::clamp(int((p.x() - x0_) / cell_), 0, cols_ - 1);
  *cy = std::clamp(int((p.y() - y0_) / cell_), 0, rows_ - 1);
  return *cy * cols_ + *cx;
}

void NeighbourGrid::build(const std::vector<Vec2>& positions, double cell) {
  cell_ = std::max(1.0, cell);
  if (positions.empty()) {
    cols_ = rows_ = 0;
    return;
  }
  Vec2 lo = positions[0], hi = positions[0];
  for (const Vec2& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  x0_ = lo.x();
  y0_ = lo.y();
  // Bound the grid so a scattered swarm cannot ask for a huge table.
  cols_ = std::clamp(int((hi.x() - lo.x()) / cell_) + 1, 1, 1024);
  rows_ = std::clamp(int((hi.y() - lo.y()) / cell_) + 1, 1, 1024);
  head_.assign(size_t(cols_) * rows_, -1);
  next_.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    int cx, cy;
    const int c = cellIndex(positions[i], &cx, &cy);
    next_[i] = head_[c];
    head_[c] = int(i);
  }
}

void NeighbourGrid::near(const std::vector<Vec2>& positions, size_t self,
                         std::vector<Vec2>& out) const {
  out.clear();
  if (cols_ == 0) return;
  int cx, cy;
  cellIndex(positions[self], &cx, &cy);
  for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y)
    for (int x = std::max(0, cx - 1); x <= std::min(cols_ - 1, cx + 1); ++x)
      for (int i = head_[size_t(y) * cols_ + x]; i >= 0; i = next_[i])
        if (size_t(i) != self) out.push_back(positions[i]);
}

}  // namespace swarmtrack
