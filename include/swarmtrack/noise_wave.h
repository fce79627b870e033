// Noise wave (thesis 4.5.2): a smooth random signal in [0, 1] made of cosine-interpolated
// sections between random key points, each section with a random length.
#pragma once

#include <random>

namespace swarmtrack {

// Equation 4.9. The thesis prints cos(p) with p in [0, 1]; the cosine interpolation it cites
// (and the continuity it relies on) needs cos(pi * p), which is what this computes.
double cosineInterpolate(double a, double b, double p);

class NoiseWave {
 public:
  // Each section advances p by a random step in [min_step, max_step] per call, so a section
  // lasts between 1/max_step and 1/min_step calls.
  NoiseWave(std::mt19937& rng, double min_step = 0.02, double max_step = 0.2);

  // The next value of the signal (the algorithm of 4.5.2, one call per frame).
  double next(std::mt19937& rng);
  double value() const { return current_value_; }

 private:
  double min_step_, max_step_;
  double p_ = 1.0;
  double step_ = 0.0;
  double current_amplitude_;
  double next_amplitude_ = 0.0;
  double current_value_;
};

}  // namespace swarmtrack
