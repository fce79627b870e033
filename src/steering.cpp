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

void SeparationSweep::add(int rank, const Sums& s) {
  for (size_t i = size_t(rank) + 1; i < tree_.size(); i += i & (~i + 1)) {
    tree_[i].count += s.count;
    tree_[i].x += s.x;
    tree_[i].y += s.y;
  }
}

SeparationSweep::Sums SeparationSweep::prefix(int rank) const {
  Sums s;
  for (size_t i = size_t(rank); i > 0; i -= i & (~i + 1)) {
    s.count += tree_[i].count;
    s.x += tree_[i].x;
    s.y += tree_[i].y;
  }
  return s;
}

void SeparationSweep::compute(const std::vector<Vec2>& positions, int n,
                              std::vector<Vec2>& away) {
  const size_t count = positions.size();
  away.assign(count, Vec2::Zero());
  const double limit = n * 0.5;
  if (count < 2 || limit <= 0.0) return;
  // Relative to the first particle, so the prefix sums stay small and exact enough.
  const Vec2 origin = positions[0];
  u_.resize(count);
  v_.resize(count);
  by_u_.resize(count);
  by_v_.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const Vec2 d = positions[i] - origin;
    u_[i] = d.x() + d.y();
    v_[i] = d.x() - d.y();
    by_u_[i] = by_v_[i] = int(i);
  }
  std::sort(by_u_.begin(), by_u_.end(), [&](int a, int b) { return u_[a] < u_[b]; });
  std::sort(by_v_.begin(), by_v_.end(), [&](int a, int b) { return v_[a] < v_[b]; });
  // Each particle's v range (v - L, v + L) as ranks lo .. hi-1: two pointers over v order.
  rank_.resize(count);
  lo_.resize(count);
  hi_.resize(count);
  for (size_t r = 0, lo = 0, hi = 0; r < count; ++r) {
    const double v = v_[size_t(by_v_[r])];
    while (v_[size_t(by_v_[lo])] <= v - limit) ++lo;
    while (hi < count && v_[size_t(by_v_[hi])] < v + limit) ++hi;
    const size_t i = size_t(by_v_[r]);
    rank_[i] = int(r);
    lo_[i] = int(lo);
    hi_[i] = int(hi);
  }
  // Inside the open square = (u < u_i + L) minus (u <= u_i - L), within the v range. Both
  // edges come in u order: merging them is the sweep.
  tree_.assign(count + 1, Sums{});
  inside_.assign(count, Sums{});
  size_t next = 0;  // in u order: the first particle not yet in the tree
  auto insertWhile = [&](auto&& before) {
    for (; next < count && before(u_[size_t(by_u_[next])]); ++next) {
      const size_t j = size_t(by_u_[next]);
      add(rank_[j], {1.0, u_[j] * 0.5 + v_[j] * 0.5, u_[j] * 0.5 - v_[j] * 0.5});
    }
  };
  auto count_in = [&](size_t i, double sign) {
    const Sums a = prefix(hi_[i]), b = prefix(lo_[i]);
    inside_[i].count += sign * (a.count - b.count);
    inside_[i].x += sign * (a.x - b.x);
    inside_[i].y += sign * (a.y - b.y);
  };
  for (size_t upper = 0, lower = 0; upper < count;) {
    const size_t iu = size_t(by_u_[upper]);
    const double edge_u = u_[iu] + limit;
    if (lower < count && u_[size_t(by_u_[lower])] - limit < edge_u) {
      const size_t il = size_t(by_u_[lower++]);
      const double edge = u_[il] - limit;
      insertWhile([edge](double u) { return u <= edge; });
      count_in(il, -1.0);
    } else {
      insertWhile([edge_u](double u) { return u < edge_u; });
      count_in(iu, 1.0);
      ++upper;
    }
  }
  for (size_t i = 0; i < count; ++i) {
    const Vec2 x = positions[i] - origin;  // the particle itself adds a zero vector
    away[i] = Vec2(inside_[i].count * x.x() - inside_[i].x, inside_[i].count * x.y() - inside_[i].y);
  }
}

}  // namespace swarmtrack
