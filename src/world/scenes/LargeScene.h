#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// A city for scaling runs: size_m x size_m inside a perimeter wall, a grid of streets (6-10 m wide, a 6 m
// ring road along the wall) at a seeded ~39 m pitch, and blocks between them. A block is a park (trees
// with 1.5 m between trunks), a plaza (a few pillars) or, mostly, buildings: set back 1-2.5 m from the
// street and split into up to 3 x 2 lots by 2.5 m alleys. Nothing encloses floor, so all free space is
// one connected region. Start at the south-west corner of the ring road, goal at the north-east corner.
struct LargeSceneParams {
  double resolution_m = 0.1;
  double size_m = 200.0;
  std::uint64_t seed = 0;

  // Option keys: resolution, size_m, seed.
  static LargeSceneParams fromOptions(const Options& options);
};

World makeLargeScene(const LargeSceneParams& params);

}  // namespace hitmap::world::scenes
