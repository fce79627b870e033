// The articulated body of a sentient ragdoll (thesis 5.3): particles integrated with Verlet,
// held together by distance constraints solved by relaxation (Jakobsen 2001).
#pragma once

#include <vector>

#include "swarmtrack/steering.h"  // Vec2

namespace swarmtrack {

struct BodyParticle {
  Vec2 x = Vec2::Zero();       // position now
  Vec2 x_prev = Vec2::Zero();  // position at the previous step (x*)
  // Inverse mass (> 0): the heavier the particle (the surer its patch), the less a constraint
  // corrects it. The thesis' immovable and weightless particles (5.3.3) are not used: every
  // mass comes from a patch's quality.
  double inv_mass = 1.0;
};

struct DistanceConstraint {
  int p = 0, q = 0;
  double rest = 0.0;  // d: the distance p and q should keep
};

// Moves p and q along their line so that they stand `rest` apart, each by the share of its
// inverse mass.
void satisfy(BodyParticle& p, BodyParticle& q, double rest);

class Body {
 public:
  std::vector<BodyParticle> particles;
  std::vector<DistanceConstraint> links;

  // Equation 5.1 for every particle, with Jakobsen's drag: x' = x + (1 - drag)(x - x*) (drag 0
  // is 5.1 itself, x' = 2x - x*, with no force: the patches move the particles, not forces).
  void integrate(double drag = 0.0);
  // Where integrate() will put `p`.
  static Vec2 predicted(const BodyParticle& p, double drag = 0.0) {
    return p.x + (1.0 - drag) * (p.x - p.x_prev);
  }
  // Relaxation: every constraint satisfied in turn, `iterations` times.
  void relax(int iterations);
  // (length - rest) / rest of link i.
  double strain(size_t i) const;
  // Links a particle takes part in (indices into `links`), rebuilt by index().
  void index();
  const std::vector<int>& linksOf(size_t particle) const { return links_of_[particle]; }

 private:
  std::vector<std::vector<int>> links_of_;
};

}  // namespace swarmtrack
