#include "swarmtrack/ragdoll.h"

#include <cmath>

namespace swarmtrack {

void satisfy(BodyParticle& p, BodyParticle& q, double rest) {
  const Vec2 delta = q.x - p.x;
  const double length = delta.norm();
  if (length < 1e-12) return;  // coincident: no direction to push along
  const Vec2 correction = delta * ((length - rest) / length);
  const double total = p.inv_mass + q.inv_mass;
  p.x += (p.inv_mass / total) * correction;
  q.x -= (q.inv_mass / total) * correction;
}

void Body::integrate(double drag) {
  for (BodyParticle& p : particles) {
    const Vec2 next = predicted(p, drag);
    p.x_prev = p.x;
    p.x = next;
  }
}

void Body::relax(int iterations) {
  for (int it = 0; it < iterations; ++it)
    for (const DistanceConstraint& c : links) satisfy(particles[c.p], particles[c.q], c.rest);
}

double Body::strain(size_t i) const {
  const DistanceConstraint& c = links[i];
  const double length = (particles[c.q].x - particles[c.p].x).norm();
  return c.rest > 0.0 ? (length - c.rest) / c.rest : 0.0;
}

void Body::index() {
  links_of_.assign(particles.size(), {});
  for (size_t i = 0; i < links.size(); ++i) {
    links_of_[links[i].p].push_back(int(i));
    links_of_[links[i].q].push_back(int(i));
  }
}

}  // namespace swarmtrack
