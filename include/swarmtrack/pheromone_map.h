// Pheromone map (thesis 4.7.4): particles deposit, the map evaporates with time. Evaporation is
// applied lazily per pixel (value * (1 - rate)^age) so a frame costs only what is deposited or read.
#pragma once

#include <opencv2/core.hpp>

namespace swarmtrack {

class PheromoneMap {
 public:
  void reset(const cv::Size& size, double evaporation);
  void setEvaporation(double evaporation) { keep_ = 1.0 - evaporation; }
  // Advances time by one frame.
  void tick() { ++now_; }
  // Adds `amount` at (x, y), saturating at 1.
  void deposit(int x, int y, double amount);
  // Concentration at (x, y) now, 0..1.
  float at(int x, int y) const;

 private:
  float decayed(int x, int y) const;
  cv::Mat value_;  // CV_32F
  cv::Mat stamp_;  // CV_32S, frame of the last write
  int now_ = 0;
  double keep_ = 0.9;
};

}  // namespace swarmtrack
