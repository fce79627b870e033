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

void NeighbourGrid::cellOf(const Vec2& p, int* cx, int* cy) const {
  *cx = std::clamp(int((p.x() - x0_) / cell_), 0, cols_ - 1);
  *cy = std::clamp(int((p.y() - y0_) / cell_), 0, rows_ - 1);
}

void NeighbourGrid::build(const std::vector<Vec2>& positions, double cell) {
  cell_ = std::max(1.0, cell);
  cols_ = rows_ = 0;
  if (positions.empty()) return;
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
  // Counting sort by cell.
  start_.assign(size_t(cols_) * rows_ + 1, 0);
  cell_index_.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    int cx, cy;
    cellOf(positions[i], &cx, &cy);
    cell_index_[i] = cy * cols_ + cx;
    ++start_[size_t(cell_index_[i]) + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  xs_.resize(positions.size());
  ys_.resize(positions.size());
  slot_.assign(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < positions.size(); ++i) {
    const int slot = slot_[size_t(cell_index_[i])]++;
    xs_[size_t(slot)] = positions[i].x();
    ys_[size_t(slot)] = positions[i].y();
  }
}

template <class F>
void NeighbourGrid::forRuns(const Vec2& p, F&& f) const {
  int cx, cy;
  cellOf(p, &cx, &cy);
  const int c0 = std::max(0, cx - 1), c1 = std::min(cols_ - 1, cx + 1);
  for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y)
    f(start_[size_t(y) * cols_ + c0], start_[size_t(y) * cols_ + c1 + 1]);
}

Vec2 NeighbourGrid::separation(const std::vector<Vec2>& positions, size_t self, int n) const {
  if (cols_ == 0) return Vec2::Zero();
  const double px = positions[self].x(), py = positions[self].y(), limit = n * 0.5;
  double ax = 0.0, ay = 0.0;
  forRuns(positions[self], [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {  // branch-free, so it vectorises
      const double dx = px - xs_[size_t(k)], dy = py - ys_[size_t(k)];
      const double in = (std::abs(dx) + std::abs(dy) < limit) ? 1.0 : 0.0;
      ax += in * dx;
      ay += in * dy;
    }
  });
  return Vec2(ax, ay);  // the particle itself adds a zero vector
}

}  // namespace swarmtrack
