// How a track is drawn: which parts (the element's draw flags) and in what colours.
#pragma once

#include "overlay.h"
#include "track_set.h"

namespace swarmtrack {

// The parts a track can draw; each element offers the ones it has.
enum DrawPart : unsigned {
  kDrawBox = 1u << 0,
  kDrawCentroid = 1u << 1,
  kDrawParticles = 1u << 2,
  kDrawTrails = 1u << 3,
  kDrawLinks = 1u << 4,   // ragdolltrack only
  kDrawMasses = 1u << 5,  // ragdolltrack only
  kDrawIds = 1u << 6,
};

// Points of the centroid's path drawn as its trail (the trail-length property's default):
// about two seconds at 30 frames per second.
constexpr size_t kDefaultTrailLength = 64;

// Adds track `t`'s parts named in `draw` to the overlay, within a `frame`-sized picture.
// `trail` points of the centroid's path at most.
void drawTrack(Overlay& overlay, const Track& t, unsigned draw, cv::Size frame,
               size_t trail = kDefaultTrailLength);

}  // namespace swarmtrack
