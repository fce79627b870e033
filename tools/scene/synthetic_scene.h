// A generated test scene: a textured object moving over a textured background, with its true
// box on every frame. Used by the tests and by the main job when no input video is given.
#pragma once

#include <opencv2/core.hpp>

namespace swarmtrack {

// Gaussian sensor noise of `sigma` levels on an 8-bit BGR frame, the same for the same seed.
void addSensorNoise(cv::Mat& frame, double sigma, unsigned seed);

class SyntheticScene {
 public:
  SyntheticScene(cv::Size frame = {320, 240}, cv::Size object = {40, 40}, unsigned seed = 1);
  // Frame `t` (8-bit BGR) and the object's box on it.
  void render(int t, cv::Mat& frame_bgr) const;
  cv::Rect2d box(int t) const;
  cv::Size frameSize() const { return background_.size(); }
  // When true, frames in [hide_from, hide_to) show no object (it has left the scene).
  void hide(int from, int to) { hide_from_ = from; hide_to_ = to; }
  bool visible(int t) const { return t < hide_from_ || t >= hide_to_; }
  // Scales the object's speed along its path (1 = up to about 3 pixels per frame).
  void setSpeed(double speed) { speed_ = speed; }
  // Standard deviation of the per-frame sensor noise (1.5 by default; 0 renders faster).
  void setNoise(double sigma) { noise_ = sigma; }
  // The object stretches and squashes by up to this fraction (0 = rigid).
  void setDeformation(double amplitude) { deformation_ = amplitude; }
  // The object comes closer and goes away: its size times exp(amplitude * sin(2 pi t /
  // period)), so from 1 to e^amplitude, back, down to e^-amplitude and back (0 = fixed).
  void setZoom(double amplitude, double period) {
    zoom_amplitude_ = amplitude;
    zoom_period_ = period;
  }
  // Frames in [from, to) hide `fraction` of the object's width (its left part) behind a bar.
  void occlude(int from, int to, double fraction) {
    occlude_from_ = from;
    occlude_to_ = to;
    occlude_fraction_ = fraction;
  }

 private:
  cv::Mat background_, object_;
  unsigned seed_;
  int hide_from_ = -1, hide_to_ = -1;
  double speed_ = 1.0;
  double noise_ = 1.5;
  double deformation_ = 0.0;
  double zoom_amplitude_ = 0.0, zoom_period_ = 1.0;
  int occlude_from_ = -1, occlude_to_ = -1;
  double occlude_fraction_ = 0.0;
  cv::Size2d objectSize(int frame) const;
};

}  // namespace swarmtrack
