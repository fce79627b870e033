// The interface every swarmtrack core tracker implements (OpenCV-style: init, then update).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

// What a tracker says about its target after a frame.
struct Estimate {
  cv::Rect2d box;              // estimated box, in frame pixels
  cv::Point2d centre;          // weighted centroid (may differ from the box centre)
  cv::Point2d velocity;        // pixels per frame
  double dispersion = 0.0;     // weighted RMS distance of the particles to the centre
  double confidence = 0.0;     // 0 (no evidence) .. 1 (as good as on the first frame)
  bool lost = false;           // decided by TargetTracker on the confidence; trackers leave it
};

// One particle as applications see it (for drawing or analysis).
struct ParticleSample {
  float x = 0.f;
  float y = 0.f;
  float weight = 0.f;  // the particle's own tracking quality, 0..1
  float mass = 0.f;    // its mass in a ragdoll, relative (0 where particles have none)
};

// A distance constraint between two particles, as applications see it.
struct LinkSample {
  unsigned a = 0, b = 0;  // particle indices
  float rest = 0.f;       // rest length, pixels
  float strain = 0.f;     // (length - rest) / rest: > 0 stretched, < 0 compressed
};

// Lost/found decision with hysteresis (TrackVerdict's, for every tracker): lost after
// `lost_frames` consecutive frames below `lost_threshold`, found again at `found_threshold`.
class LossDetector {
 public:
  double lost_threshold = 0.25;
  double found_threshold = 0.4;
  int lost_frames = 3;

  void reset() { lost_ = false; below_ = 0; }
  // Lost now, found again only at found_threshold (a flush: the target may be anywhere).
  void markLost() { lost_ = true; below_ = lost_frames; }
  bool update(double confidence);
  bool lost() const { return lost_; }

 private:
  bool lost_ = false;
  int below_ = 0;
};

// Turns a raw quality (mean comfort, mean match quality...) into a confidence in 0..1 by
// comparing it with the level reached over the first frames of the track, which includes the
// video's own noise and the target's own look.
class ConfidenceScale {
 public:
  static constexpr int kFrames = 10;
  void reset() { reference_ = 0.0; frames_ = 0; }
  double operator()(double raw);

 private:
  double reference_ = 0.0;
  int frames_ = 0;
};

class Tracker {
 public:
  virtual ~Tracker() = default;

  // Starts tracking `box` in `frame` (8-bit BGR). The box must lie inside the frame.
  virtual void init(const cv::Mat& frame, const cv::Rect2d& box) = 0;

  // Follows the target into the next frame (same size as the one given to init).
  virtual Estimate update(const cv::Mat& frame) = 0;

  // The part of the next frame that update() will read, so callers can prepare only that
  // (e.g. convert colour) instead of the whole frame. Before init: the whole frame.
  virtual cv::Rect readRegion(const cv::Size& frame_size) const = 0;

  // Puts the tracker onto `box` (a search beyond its window found the target there),
  // keeping what it knows of the target's look; its confidence on the next frames says
  // whether it is on it.
  virtual void relocate(const cv::Rect2d& box) = 0;

  // Gives the tracker's box `size` from now on: for a tracker with no sense of size of its own
  // (the swarm, whose box LookHold sizes on the target's first look); others keep theirs.
  virtual void resize(const cv::Size2d& size) { (void)size; }

  // The particles after the last init/update.
  virtual void particles(std::vector<ParticleSample>& out) const = 0;
  // The links between particles (none for trackers without structure).
  virtual void links(std::vector<LinkSample>& out) const { out.clear(); }
};

}  // namespace swarmtrack
