#include <gtest/gtest.h>

#include <cmath>

#include "swarmtrack/pheromone_map.h"

using namespace swarmtrack;

TEST(PheromoneMap, DepositsEvaporateAndSaturate) {
  PheromoneMap map;
  map.reset({3840, 2160}, 0.1);
  EXPECT_FLOAT_EQ(map.at(100, 100), 0.0f);
  map.deposit(100, 100, 0.5);
  EXPECT_FLOAT_EQ(map.at(100, 100), 0.5f);
  EXPECT_FLOAT_EQ(map.at(101, 100), 0.0f);  // the same tile, untouched
  for (int i = 0; i < 3; ++i) map.tick();
  EXPECT_NEAR(map.at(100, 100), 0.5 * std::pow(0.9, 3), 1e-6);
  map.deposit(100, 100, 0.9);
  EXPECT_FLOAT_EQ(map.at(100, 100), 1.0f);  // saturates
  map.deposit(-1, 5, 1.0);                   // off the frame: ignored
  map.deposit(3839, 2159, 0.25);             // the last pixel, in a partial tile
  EXPECT_FLOAT_EQ(map.at(3839, 2159), 0.25f);
  EXPECT_FLOAT_EQ(map.at(4000, 10), 0.0f);
}

// Memory follows where the swarm has been: a 4K map with deposits in one corner holds a few
// tiles, not 8 bytes for each of its 8.3 million pixels; a reset forgets them.
TEST(PheromoneMap, TilesOnlyWhereDeposited) {
  PheromoneMap map;
  map.reset({3840, 2160}, 0.1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) map.deposit(1000 + x, 500 + y, 0.1);
  EXPECT_EQ(map.tiles(), size_t((64 / PheromoneMap::kTile + 1) * (64 / PheromoneMap::kTile + 1)));
  map.reset({3840, 2160}, 0.1);
  EXPECT_EQ(map.tiles(), 0u);
  EXPECT_FLOAT_EQ(map.at(1010, 510), 0.0f);
}
