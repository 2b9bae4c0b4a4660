#pragma once

#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// Two ways the grid baselines (gem_costmap, frontier) shape the paths they hand to the shared controller, standing
// in for move_base's inflation cost and DWA's corner handling.

// `out` = `in` with the cells within `cells` (8-neighbourhood steps) of a cell that is not free_optimistic (an
// inflated obstacle) removed from free, free_optimistic and free_cautious; unknown space does not grow. Cells at
// the window's edge count as next to an obstacle. Reuses out's buffers. For the baselines' paths: one cell of
// slack beside the inflated margin lets the controller cut a corner. Throws hitmap::Error for cells < 0.
void keepClearOfObstacles(const map::OccupancyGrid& in, int cells, map::OccupancyGrid& out);

// After the shared controller reports Blocked (pure pursuit cutting a corner just past a door jamb, its lookahead
// point beyond the corner), the baselines send only the plan's first leg - up to its first waypoint at least
// kMinLegM away - and hold it until the robot gets there (the controller says Reached) or for kFrames frames; then the
// full plan again. The controller reaches a nearby corner without cutting it.
class CornerRecovery {
 public:
  static constexpr double kMinLegM = 0.2;  // beyond the controller's goal tolerance (0.15 m)
  static constexpr int kFrames = 10;
  // Replaces `waypoints` (this frame's plan, from the robot on) by the held leg while recovering.
  void apply(const PlannerInput& input, std::vector<Vec2>& waypoints);
  void clear() {
    leg_.clear();
    frames_left_ = 0;
  }
  bool active() const { return frames_left_ > 0; }

 private:
  std::vector<Vec2> leg_;
  int frames_left_ = 0;
};

}  // namespace hitmap::planners
