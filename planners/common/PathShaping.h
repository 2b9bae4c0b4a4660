#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// Three ways the grid baselines (gem_costmap, frontier) shape the paths they hand to the shared controller, standing
// in for move_base's inflation cost, DWA's corner handling and its recovery behaviours.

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

// Where the shared controller stopped a plan at the robot: Reached with the plan cut at space the local map does not
// show cautious-free (the controller drives only as far as the map shows room). Cells the camera cannot see stay
// that way while the robot stands - those within its minimum range, those a wall or a drop hides - and the
// baselines' global maps may call them free, so they plan the same path again and the robot stands for ever
// (move_base would rotate, clear its costmaps and abort). So at such a stop the cells that the local map does not
// show cautious-free within radius_m of the point radius_m / 2 past the cut (along the last plan) are taken over
// as obstacles into the planner's grid: a spot. It is released when the local map shows all of its cells
// cautious-free (the robot saw the place from elsewhere), else after hold_frames frames. Beside a drop the spots
// pile up along the edge until the plan goes round (to a ramp).
//
// Use per step: update() with the frame, the controller's feedback on the plan given to remember() last and the
// local map; search on applyTo(the planner's grid); remember() the new plan.
class BlockedSpots {
 public:
  struct Params {
    double radius_m = 0.4;
    int hold_frames = 300;
    // Cells this near the robot are never painted, nor ever the robot's own cell (its start). 0.15 m until stop 25:
    // a robot at its cell's edge then kept the next cell too, whose corner the controller's cut had clipped, and
    // `frontier` stood in a rooms door for good (BaselinePlanners.BlockedSpotsKeepOnlyTheRobotsOwnCell).
    double robot_keep_m = 0.0;
  };
  struct Spot {
    Vec2 center_O = Vec2::Zero();
    std::uint32_t until_frame = 0;  // active while frame < until_frame
    std::vector<Vec2> cells_O;      // centres of the local map's cells that were not cautious-free
  };

  BlockedSpots() = default;
  // Throws hitmap::Error for a radius that is not finite and > 0, hold_frames < 1 or a negative robot_keep_m.
  explicit BlockedSpots(const Params& params);

  // Drops the spots that expired or whose cells `local` (the shared local map; nullptr: none) now shows
  // cautious-free, then adds one when `feedback` says Reached at a cut (a spot at the same place is replaced).
  void update(std::uint32_t frame, const ControlFeedback& feedback, const map::OccupancyGrid* local);
  // The cells holding a spot's points, except robot_O's own and those within robot_keep_m of it, become NonTraversable
  // in `grid` (a planner's copy), free in no mask: no start cell is chosen across a spot either.
  void paint(map::OccupancyGrid& grid, const Vec2& robot_O) const;
  // What a planner searches: `grid` itself while no spot is active, else a copy of it with the spots painted in
  // (kept here, its buffers reused; valid until the next call).
  const map::OccupancyGrid& applyTo(const map::OccupancyGrid& grid, const Vec2& robot_O);
  void remember(const std::vector<Vec2>& plan_O) { last_plan_ = plan_O; }
  bool active() const { return !spots_.empty(); }
  const std::vector<Spot>& spots() const { return spots_; }
  void clear() {
    spots_.clear();
    last_plan_.clear();
    painted_ = {};
  }

 private:
  Params params_;
  std::vector<Spot> spots_;
  std::vector<Vec2> last_plan_;
  map::OccupancyGrid painted_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, BlockedSpots::Params& p);

}  // namespace hitmap::planners
