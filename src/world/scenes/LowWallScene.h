#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// The false-loop scene (22 x 12 m). A long low wall runs east from the west border along y = 6 and stops
// short of the east border. It is higher than the robot can climb (World::kDefaultStepMaxM) but lower than
// the depth camera mount (0.12 m), so the camera sees the floor beyond it and place recognition fires
// across it, while the two sides connect only by the long way round its east end. The halves are mirror
// images (the seed places crates along the tall outer walls, mirrored), so places on both sides look alike.
// Start south of the wall facing it, goal straight across: 3 m apart, about 31 m by the way round.
struct LowWallSceneParams {
  double resolution_m = 0.05;
  double wall_height_m = 0.09;  // climb limit 0.05 < this < 0.12 camera mount
  double wall_length_m = 18.0;  // from the west border; the way round passes its east end
  std::uint64_t seed = 0;

  // Option keys: resolution, wall_height, wall_length, seed.
  static LowWallSceneParams fromOptions(const Options& options);
};

World makeLowWallScene(const LowWallSceneParams& params);

}  // namespace hitmap::world::scenes
