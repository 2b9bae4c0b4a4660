#pragma once

#include <cstdint>

#include "hitmap/common/Options.h"
#include "hitmap/world/World.h"

namespace hitmap::world::scenes {

// The paper's simulation environment (15 x 20 m), a double trap. From south to north: a U-shaped pocket
// around the start whose opening faces south, away from the goal; a dividing wall across the map with one
// gap near the west wall; the goal inside a box whose door faces north, away from the start. A robot that
// heads straight for the goal runs into the U first, then into the dividing wall. The shortest path of a
// 0.2 m disc is 28-30 m over seeds 0-4 (an 8-connected 0.1 m lattice; the test holds it to 25-40 m):
// ~115 s at 0.26 m/s, ~230 frames of 0.5 s without any detour. The seed moves the gap and the door slightly.
struct BugTrapSceneParams {
  double resolution_m = 0.05;
  double wall_height_m = 1.0;  // taller than the sensors, so nothing is seen over a wall
  double gap_width_m = 1.5;    // the gap in the dividing wall
  double door_width_m = 1.2;   // the goal box's door
  std::uint64_t seed = 0;

  // Option keys: resolution, wall_height, gap_width, door_width, seed.
  static BugTrapSceneParams fromOptions(const Options& options);
};

World makeBugTrapScene(const BugTrapSceneParams& params);

}  // namespace hitmap::world::scenes
