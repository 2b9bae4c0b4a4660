#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GlobalCostmap.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/PathShaping.h"

namespace hitmap::planners {

// The HiTMap paper's baseline, "GEM with costmap" (Xu et al., HiTMap, section V; GEM: Pan et al. 2020, cited there
// as pan2020gem): every observation kept in one global elevation map, converted to a global costmap, and the ROS
// A* global planner (unknown cells allowed) re-planning from the robot to the goal on it every frame.
//
// Each step: update the GlobalCostmap (it fuses the frame, follows HiTMap's keyframes and loop corrections by
// re-fusing every submap, and recomputes the costmap over the whole known area: the cost that grows with the
// explored area), then A* on its OccupancyGrid with FreeMask::Optimistic (unknown counts as free); the waypoints
// are the path. No path (the goal is walled off in what is known, or lies inside an inflated obstacle): an empty
// plan, mode "none", and the robot turns on the spot.
//
// Where our 2.5D version differs from theirs:
// - the global map is a map::GlobalElevationMap (submaps of fused cells) rather than GEM's concatenated submap
//   point clouds, and its costmap uses the local map's traversability and inflation at the local resolution
//   (GEM: traver < 0.7 lethal, inflation radius 0, 0.2 m cells) so the comparison isolates the representation;
// - the costmap's window covers the known area and the goal and only grows, instead of a 200 m rolling window;
// - the DWA local planner is replaced by the shared pure-pursuit controller (it cuts the plan where it enters
//   unknown space), and the A* path is shortened by line of sight instead of following navfn's gradient;
// - instead of navfn's inflation cost (which keeps paths off obstacles), the A* first runs on the costmap with the
//   inflated obstacles grown by clearance_cells (keepClearOfObstacles), and on the costmap itself only when that
//   finds no path: a path hugging the inflated margin leaves the controller no room to cut a corner;
// - after the controller reports Blocked, CornerRecovery sends only the plan's first leg for a while; where it
//   stopped the plan at the robot (Reached at a cut), BlockedSpots block that place for a while (move_base would
//   rotate, clear its costmaps and abort);
// - a goal inside an inflated margin is planned to the nearest free cell within goal_radius_m, then straight on
//   (global_planner's default_tolerance; the controller goes as far as the local map allows).
class GemCostmapPlanner : public ExplorationPlanner {
 public:
  struct Params {
    double start_radius_m = 0.5;     // a start cell this near when the robot's own cell is not free
    double margin_m = 1.0;           // costmap window margin around the known area, the robot and the goal
    int grow_cells = 32;             // the window grows in steps of this
    bool follow_corrections = true;  // re-fuse the global map after HiTMap's loop corrections (GEM does)
    int clearance_cells = 1;         // cells a path keeps off the inflated obstacles when it can (0: none)
    double goal_radius_m = 0.3;      // a goal cell this near when the goal's own cell is not free
    BlockedSpots::Params blocked;    // where the controller stopped the plan at the robot
  };

  // Throws hitmap::Error naming the first invalid field.
  explicit GemCostmapPlanner(const Params& params);

  std::string name() const override { return "gem_costmap"; }
  Plan step(const PlannerInput& input) override;
  void clear() override;
  std::size_t memoryBytes() const override { return costmap_ ? costmap_->memoryBytes() : 0; }
  PlannerTimes lastTimes() const override { return times_; }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

  const GlobalCostmap* costmap() const { return costmap_.get(); }
  const BlockedSpots& blockedSpots() const { return spots_; }

  // The decision rule: A* from the robot to the goal on `map` with unknown cells counted as free, on `clear` (the
  // map with its obstacles grown, see keepClearOfObstacles) first when given; the plan is the path (mode "goal"),
  // or empty with mode "none" when there is none. A goal whose cell is not free: the nearest free cell within
  // goal_radius_m instead, and the goal itself appended to the path.
  static Plan planOn(GridSearch& search, const map::OccupancyGrid& map, const map::OccupancyGrid* clear,
                     const Vec2& robot_O, const Vec2& goal_O, double start_radius_m, double goal_radius_m);

 private:
  Params params_;
  std::unique_ptr<GlobalCostmap> costmap_;  // made on the first step, from the shared local map's parameters
  map::OccupancyGrid clear_;  // the costmap kept clear of obstacles by clearance_cells (buffers reused)
  CornerRecovery recovery_;
  BlockedSpots spots_;
  GridSearch search_;
  PlannerTimes times_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, GemCostmapPlanner::Params& p);

}  // namespace hitmap::planners
