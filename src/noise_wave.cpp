#include "swarmtrack/noise_wave.h"

#include <cmath>

namespace swarmtrack {

double cosineInterpolate(double a, double b, double p) {
  const double f = (1.0 - std::cos(p * M_PI)) / 2.0;
  return a * (1.0 - f) + b * f;
}

NoiseWave::NoiseWave(std::mt19937& rng, double min_step, double max_step)
    : min_step_(min_step), max_step_(max_step) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  current_amplitude_ = unit(rng);
  current_value_ = current_amplitude_;
}

double NoiseWave::next(std::mt19937& rng) {
  p_ += step_;
  if (p_ >= 1.0) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_real_distribution<double> step(min_step_, max_step_);
    next_amplitude_ = unit(rng);
    step_ = step(rng);
    current_amplitude_ = current_value_;
    p_ = 0.0;
  }
  current_value_ = cosineInterpolate(current_amplitude_, next_amplitude_, p_);
  return current_value_;
}

}  // namespace swarmtrack
