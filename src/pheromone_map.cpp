#include "swarmtrack/pheromone_map.h"

#include <algorithm>
#include <cmath>

namespace swarmtrack {

namespace {
constexpr size_t kFirstTiles = 64;  // room for a swarm of about 250 x 250 pixels before growing
}

void PheromoneMap::reset(const cv::Size& size, double evaporation) {
  size_ = size;
  columns_ = (size.width + kTile - 1) / kTile;
  index_.assign(size_t(columns_) * size_t((size.height + kTile - 1) / kTile), -1);
  tiles_.clear();
  tiles_.reserve(std::max(kFirstTiles, tiles_.capacity()));
  now_ = 0;
  setEvaporation(evaporation);
}

float PheromoneMap::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= size_.width || y >= size_.height) return 0.0f;
  const int t = index_[slot(x, y)];
  if (t < 0) return 0.0f;
  const size_t i = size_t(y % kTile) * kTile + size_t(x % kTile);
  const Tile& tile = tiles_[size_t(t)];
  const int age = now_ - tile.stamp[i];
  const float v = tile.value[i];
  return age == 0 || v == 0.0f ? v : float(v * std::pow(keep_, age));
}

void PheromoneMap::deposit(int x, int y, double amount) {
  if (x < 0 || y < 0 || x >= size_.width || y >= size_.height) return;
  const float before = at(x, y);
  int& t = index_[slot(x, y)];
  if (t < 0) {
    t = int(tiles_.size());
    tiles_.emplace_back();
    Tile& fresh = tiles_.back();
    std::fill(std::begin(fresh.value), std::end(fresh.value), 0.0f);
    std::fill(std::begin(fresh.stamp), std::end(fresh.stamp), now_);
  }
  const size_t i = size_t(y % kTile) * kTile + size_t(x % kTile);
  Tile& tile = tiles_[size_t(t)];
  tile.value[i] = std::min(1.0f, before + float(amount));
  tile.stamp[i] = now_;
}

}  // namespace swarmtrack
