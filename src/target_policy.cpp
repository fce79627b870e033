#include "swarmtrack/target_policy.h"

#include "swarmtrack/ragdoll_tracker.h"
#include "swarmtrack/swarm_tracker.h"

namespace swarmtrack {

TargetPolicy targetPolicy(const SwarmParams& params) {
  TargetPolicy p;
  p.hold_to_look = params.hold_look;
  p.look_weight = 0.5;
  p.holds_between_rounds = false;
  return p;
}

TargetPolicy targetPolicy(const RagdollParams&) { return {}; }

}  // namespace swarmtrack
