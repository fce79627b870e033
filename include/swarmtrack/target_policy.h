// How a target tracker judges the tracker it runs (TargetTracker): what each kind of tracker
// needs beside its own estimate. The two elements' trackers differ here, and only here.
#pragma once

namespace swarmtrack {

struct SwarmParams;
struct RagdollParams;

struct TargetPolicy {
  // The box is held on the target's first look after every update (LookHold): for a
  // tracker whose centre wanders over its object and that has no sense of size.
  bool hold_to_look = false;
  // The share of the first look's evidence in the reported confidence (TargetTracker): 0
  // where the tracker's own evidence cannot be faked by the background.
  double look_weight = 0.0;
  // Whether the tracker alone holds a detector's object through a round that did not detect
  // it (the rounds are the plugin's: gst/track_set.h). If not, a track such rounds left
  // unmatched is reported lost once they span three frames, rather than after the default
  // lost-rounds (DetectionRules::doubt_rounds).
  bool holds_between_rounds = true;
};

// The swarm's particles settle on any pixels of the target's colours, on the object or off
// it (a wide window finds prey colours off the object too), so their comfort alone cannot
// tell a background of those colours from the target: the look weighs half (issue 17;
// docs/design/swarm.md#look-weight), and the box is held on it (issue 20;
// docs/design/swarm.md#look-hold) unless hold-look is off. Between a detector's rounds its box
// slides off a person the detector missed more often than it stays (on the tuning sequences,
// 34-40% of such frames on a person, the ragdoll's 54%): it does not hold between rounds
// (docs/design/detection-rounds.md#doubt).
TargetPolicy targetPolicy(const SwarmParams& params);
// The ragdoll's patches answer only where their own texture is: its confidence stands alone.
TargetPolicy targetPolicy(const RagdollParams& params);
// A new kind of tracker says its own (element_template.h asks for one per Params type).

}  // namespace swarmtrack
