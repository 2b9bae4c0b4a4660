#include "hitmap/planners/gem_costmap/GemCostmapPlanner.h"

#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::planners {

GemCostmapPlanner::GemCostmapPlanner(const Params& p) : params_(p), spots_(p.blocked) {
  if (!std::isfinite(p.start_radius_m) || p.start_radius_m <= 0.0)
    throw Error("GemCostmapPlanner: start_radius_m must be finite and > 0");
  if (!std::isfinite(p.margin_m) || p.margin_m < 0.0) throw Error("GemCostmapPlanner: margin_m must be finite and >= 0");
  if (p.grow_cells < 1 || p.grow_cells > 4096) throw Error("GemCostmapPlanner: grow_cells must be in 1..4096");
  if (p.clearance_cells < 0 || p.clearance_cells > 10) throw Error("GemCostmapPlanner: clearance_cells must be in 0..10");
  if (!std::isfinite(p.goal_radius_m) || p.goal_radius_m < 0.0)
    throw Error("GemCostmapPlanner: goal_radius_m must be finite and >= 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, GemCostmapPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, start_radius_m, "a start cell this near when the robot's own cell is not free");
  HITMAP_PARAM(t, prefix, p, margin_m, "costmap window margin around the known area, the robot and the goal");
  HITMAP_PARAM(t, prefix, p, grow_cells, "the costmap window grows in steps of this many cells");
  HITMAP_PARAM(t, prefix, p, follow_corrections, "re-fuse the global map after loop corrections (GEM does)");
  HITMAP_PARAM(t, prefix, p, clearance_cells, "cells a path keeps off the inflated obstacles when it can (0: none)");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "a goal cell this near when the goal's own cell is not free");
  bindParams(t, prefix + ".blocked", p.blocked);
}

void GemCostmapPlanner::clear() {
  recovery_.clear();
  spots_.clear();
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
  const Vec2 robot = in.T_O_B.translation();
  spots_.update(in.frame, in.last_control, in.map ? &in.map->occupancy() : nullptr);
  const map::OccupancyGrid& map = spots_.applyTo(costmap_->occupancy(), robot);
  const map::OccupancyGrid* clear = nullptr;
  if (params_.clearance_cells > 0) {
    keepClearOfObstacles(map, params_.clearance_cells, clear_);
    clear = &clear_;
  }
  Plan plan = planOn(search_, map, clear, robot, in.goal_O, params_.start_radius_m, params_.goal_radius_m);
  recovery_.apply(in, plan.waypoints_O);
  spots_.remember(plan.waypoints_O);
  times_.plan_ms = t.elapsedMs();
  return plan;
}

Plan GemCostmapPlanner::planOn(GridSearch& search, const map::OccupancyGrid& map, const map::OccupancyGrid* clear,
                               const Vec2& robot_O, const Vec2& goal_O, double start_radius_m, double goal_radius_m) {
  Plan plan;
  for (const map::OccupancyGrid* m : {clear, &map}) {
    if (m == nullptr) continue;
    const std::int64_t goal_cell = GridSearch::cellOrNearestFree(*m, map::FreeMask::Optimistic, goal_O, goal_radius_m);
    if (goal_cell < 0) continue;
    const bool goal_free = m->isFree(goal_O, map::FreeMask::Optimistic);
    const Vec2 to = goal_free ? goal_O
                              : m->grid.cellCenter(static_cast<int>(goal_cell % m->grid.size),
                                                   static_cast<int>(goal_cell / m->grid.size));
    plan.waypoints_O = search.shortestPath(*m, map::FreeMask::Optimistic, robot_O, to, start_radius_m);
    if (plan.waypoints_O.empty()) continue;
    if (!goal_free) plan.waypoints_O.push_back(goal_O);
    break;
  }
  plan.mode = plan.waypoints_O.empty() ? "none" : "goal";
  return plan;
}

}  // namespace hitmap::planners
