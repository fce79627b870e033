// The articulated body of a sentient ragdoll (thesis 5.3): particles integrated with Verlet,
// held together by distance constraints solved by relaxation (Jakobsen 2001).
#pragma once

#include <limits>
#include <vector>

#include "swarmtrack/steering.h"  // Vec2

namespace swarmtrack {

struct BodyParticle {
  Vec2 x = Vec2::Zero();       // position now
  Vec2 x_prev = Vec2::Zero();  // position at the previous step (x*)
  Vec2 a = Vec2::Zero();       // accumulated acceleration
  // Inverse mass, so that the cases of 5.3.3 are plain numbers:
  //   > 0  an ordinary particle: the heavier (smaller inv_mass), the less it is corrected;
  //   0    infinite mass: never moved by a constraint;
  //   kFollower  the thesis' "zero mass": it is moved fully and pulls nobody.
  double inv_mass = 1.0;
  static constexpr double kFollower = std::numeric_limits<double>::infinity();
};

struct DistanceConstraint {
  int p = 0, q = 0;
  double rest = 0.0;  // d: the distance p and q should keep
};

// Moves p and q along their line so that they stand `rest` apart, each by the share of its
// inverse mass (an immovable particle does not move; a follower takes the whole correction).
void satisfy(BodyParticle& p, BodyParticle& q, double rest);

class Body {
 public:
  std::vector<BodyParticle> particles;
  std::vector<DistanceConstraint> links;

  // Equation 5.1 for every particle, with Jakobsen's drag: x' = x + (1 - drag)(x - x*) + a dt^2
  // (drag 0 is 5.1 itself: x' = 2x - x* + a dt^2); then accelerations are cleared.
  void integrate(double dt = 1.0, double drag = 0.0);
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
