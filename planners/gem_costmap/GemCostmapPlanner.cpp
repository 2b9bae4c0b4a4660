#include "hitmap/planners/gem_costmap/GemCostmapPlanner.h"

#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::planners {

GemCostmapPlanner::GemCostmapPlanner(const Params& p) : params_(p) {
  if (!std::isfinite(p.start_radius_m) || p.start_radius_m <= 0.0)
    throw Error("GemCostmapPlanner: start_radius_m must be finite and > 0");
  if (!std::isfinite(p.margin_m) || p.margin_m < 0.0) throw Error("GemCostmapPlanner: margin_m must be finite and >= 0");
  if (p.grow_cells < 1 || p.grow_cells > 4096) throw Error("GemCostmapPlanner: grow_cells must be in 1..4096");
  if (p.clearance_cells < 0 || p.clearance_cells > 10) throw Error("GemCostmapPlanner: clearance_cells must be in 0..10");
}

void bindParams(io::ParamTable& t, const std::string& prefix, GemCostmapPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, start_radius_m, "a start cell this near when the robot's own cell is not free");
  HITMAP_PARAM(t, prefix, p, margin_m, "costmap window margin around the known area, the robot and the goal");
  HITMAP_PARAM(t, prefix, p, grow_cells, "the costmap window grows in steps of this many cells");
  HITMAP_PARAM(t, prefix, p, follow_corrections, "re-fuse the global map after loop corrections (GEM does)");
  HITMAP_PARAM(t, prefix, p, clearance_cells, "cells a path keeps off the inflated obstacles when it can (0: none)");
}

void GemCostmapPlanner::clear() {
  recovery_.clear();
  costmap_.reset();
  clear_ = {};
  times_ = {};
}

Plan GemCostmapPlanner::step(const PlannerInput& in) {
  updateGlobalCostmap(costmap_, in, "GemCostmapPlanner", times_, [this](GlobalCostmap::Params& cp) {
    cp.margin_m = params_.margin_m;
    cp.grow_cells = params_.grow_cells;
    cp.follow_corrections = params_.follow_corrections;
  });

  const Timer t;
  const map::OccupancyGrid* clear = nullptr;
  if (params_.clearance_cells > 0) {
    keepClearOfObstacles(costmap_->occupancy(), params_.clearance_cells, clear_);
    clear = &clear_;
  }
  Plan plan = planOn(search_, costmap_->occupancy(), clear, in.T_O_B.translation(), in.goal_O, params_.start_radius_m);
  recovery_.apply(in, plan.waypoints_O);
  times_.plan_ms = t.elapsedMs();
  return plan;
}

Plan GemCostmapPlanner::planOn(GridSearch& search, const map::OccupancyGrid& map, const map::OccupancyGrid* clear,
                               const Vec2& robot_O, const Vec2& goal_O, double start_radius_m) {
  Plan plan;
  if (clear) plan.waypoints_O = search.shortestPath(*clear, map::FreeMask::Optimistic, robot_O, goal_O, start_radius_m);
  if (plan.waypoints_O.empty())
    plan.waypoints_O = search.shortestPath(map, map::FreeMask::Optimistic, robot_O, goal_O, start_radius_m);
  plan.mode = plan.waypoints_O.empty() ? "none" : "goal";
  return plan;
}

}  // namespace hitmap::planners
