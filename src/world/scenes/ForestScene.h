#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// A square forest inside a fence: trees are discs of seeded radius at seeded positions. Every pair of
// trunks, every trunk and the fence, and every trunk and the start or goal keep at least clearance_m of
// free floor between them; with clearance_m above the robot's diameter the trees grown by the robot
// radius are disjoint and touch nothing, so the free space stays connected and the goal reachable.
// Trees are placed by dart throwing: when the density asks for more trees than fit, fewer are placed.
// Start in the middle of the west edge, goal in the middle of the east edge.
struct ForestSceneParams {
  double resolution_m = 0.05;
  double size_m = 30.0;
  double density = 10.0;        // trees per 100 m^2
  double clearance_m = 1.0;     // free gap between trunks; >= 0.45 so a 0.2 m radius robot passes
  double min_radius_m = 0.1;
  double max_radius_m = 0.4;
  double tree_height_m = 4.0;
  std::uint64_t seed = 0;

  // Option keys: resolution, size_m, density, clearance, min_radius, max_radius, seed.
  static ForestSceneParams fromOptions(const Options& options);
};

World makeForestScene(const ForestSceneParams& params);

}  // namespace hitmap::world::scenes
