#pragma once

#include <cstdint>
#include <vector>

#include "hitmap/common/Options.h"
#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// Uneven ground (30 x 20 m, fenced): a plateau in the middle, plateau_height_m above the floor, with a ramp
// on each side: two gentle ones (west 10 deg, north 15 deg) and two steep ones (east 40 deg, south 35 deg),
// plus two rough patches of seeded Gaussian ground noise (rough_stddev_m per cell, independent cells).
// Ramps and the plateau have top == ground, so they are floor to the ground truth; where their edge drops
// to the floor by more than the step limit (the plateau's rim, a ramp's sides) the edge cells are cliff
// walls: ground at the floor below, top at the edge's height.
// Note: the ground-truth collision (World::collidesDisc) does not model slope limits, so to the simulator
// even the 40 deg ramp is drivable; it is the mapping's traversability (slope, roughness, step) that
// refuses the steep ramps and the rough patches.
// Start west of the plateau, goal east of it, with the second rough patch between the east ramp and goal.
struct SlopesSceneParams {
  double resolution_m = 0.05;
  double plateau_height_m = 0.6;
  double rough_stddev_m = 0.03;
  double step_max_m = World::kDefaultStepMaxM;  // where an edge becomes a cliff wall (option step_max)
  std::uint64_t seed = 0;

  // Option keys: resolution, plateau_height, rough_stddev, step_max (shared with loadWorld), seed.
  static SlopesSceneParams fromOptions(const Options& options);
};

// A ramp rises linearly from its foot edge to its head edge (where it meets the plateau).
struct SlopeRamp {
  Vec2 foot;        // centre of the foot edge
  Vec2 head;        // centre of the head edge
  double width_m;   // across the ramp
  double slope_deg;
  bool steep;       // steep (35-45 deg) or gentle (10-15 deg)
};

struct RoughPatch {
  Bounds2 area;
  double stddev_m;
};

// The scene's geometry, as makeSlopesScene() paints it (the seed moves the rough patches).
struct SlopesLayout {
  Bounds2 plateau;
  double plateau_height_m = 0.0;
  std::vector<SlopeRamp> ramps;
  std::vector<RoughPatch> patches;
};

SlopesLayout slopesLayout(const SlopesSceneParams& params);
World makeSlopesScene(const SlopesSceneParams& params);

}  // namespace hitmap::world::scenes
