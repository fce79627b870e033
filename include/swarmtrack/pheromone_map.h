// Pheromone map (thesis 4.7.4): particles deposit, the map evaporates with time. Evaporation is
// applied lazily per pixel (value * (1 - rate)^age) so a frame costs only what is deposited or read.
// The map is sparse: square tiles, made where the swarm first deposits, so memory follows
// where the swarm has been rather than the frame's size.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

class PheromoneMap {
 public:
  static constexpr int kTile = 32;  // pixels per tile side

  void reset(const cv::Size& size, double evaporation);
  void setEvaporation(double evaporation) { keep_ = 1.0 - evaporation; }
  // Advances time by one frame.
  void tick() { ++now_; }
  // Adds `amount` at (x, y), saturating at 1.
  void deposit(int x, int y, double amount);
  // Concentration at (x, y) now, 0..1.
  float at(int x, int y) const;
  size_t tiles() const { return tiles_.size(); }

 private:
  struct Tile {
    float value[kTile * kTile];
    int stamp[kTile * kTile];  // frame of the last write
  };
  // Where (x, y)'s tile is listed in index_.
  size_t slot(int x, int y) const { return size_t(y / kTile) * columns_ + size_t(x / kTile); }
  cv::Size size_;
  int columns_ = 0;
  std::vector<int> index_;   // per tile position: its tile in tiles_, or -1 (all zero)
  std::vector<Tile> tiles_;  // kept capacity: a reset allocates nothing
  int now_ = 0;
  double keep_ = 0.9;
};

}  // namespace swarmtrack
