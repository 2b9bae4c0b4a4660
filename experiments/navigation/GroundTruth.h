#pragma once

#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/world/World.h"

namespace hitmap::navigation {

// The shortest route the robot could have driven, on the ground truth (for summary.json's optimal_length_m).
struct GroundTruthPath {
  double length_m = 0.0;       // the shortened route's length; +inf when the goal cannot be reached
  double grid_length_m = 0.0;  // the 8-connected cell route's length (up to 8 % longer); +inf unreachable
  std::vector<Vec2> cells_W;   // cell centres from the start's cell to the last one (empty when unreachable)
  std::vector<Vec2> route_W;   // the shortened route: the start, corners, the last cell
};

// A* over the world's 8-connected cells whose centre keeps a disc of radius_m (the agent's inflation radius,
// so the route is one the agent could take) clear of the world's blocked cells; a diagonal step needs both side
// cells clear (no corner cutting). The route runs from the start's cell until a cell centre lies within
// goal_tolerance_m of the goal (the episode's success test; 0: the goal's own cell). Unreachable (a start or goal
// outside the world, a start not clear, no route) gives length +inf. The cell route is then shortened by line of
// sight (from each corner, on to the farthest following cell the straight segment to which stays on clear cells,
// sampled every quarter cell): an 8-connected route alone is longer than a straight drive (by up to 8 %) and
// would not bound the robot's path from below.
GroundTruthPath shortestGroundTruthPath(const world::World& world, const Vec2& start_W, const Vec2& goal_W,
                                        double radius_m, double goal_tolerance_m = 0.0);

}  // namespace hitmap::navigation
