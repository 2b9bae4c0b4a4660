#include "hitmap/planners/examples/GreedyLocalPlanner.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::planners {

GreedyLocalPlanner::GreedyLocalPlanner(const Params& p) : params_(p) {
  if (!std::isfinite(p.path_weight) || p.path_weight < 0.0)
    throw Error("GreedyLocalPlanner: path_weight must be finite and >= 0");
  if (!std::isfinite(p.start_radius_m) || !(p.start_radius_m > 0.0))
    throw Error("GreedyLocalPlanner: start_radius_m must be finite and > 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, GreedyLocalPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, path_weight, "cost of a metre of path against a metre nearer the goal");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "a start cell this near when the robot's own cell is not free");
}

Plan GreedyLocalPlanner::step(const PlannerInput& in) {
  if (in.map == nullptr) throw Error("GreedyLocalPlanner: no map in the planner input");
  const map::OccupancyGrid& m = in.map->occupancy();  // the local window, inflated for the robot
  const Vec2 robot = in.T_O_B.translation();
  Plan plan;
  plan.mode = "none";
  if (!search_.distances(m, map::FreeMask::Optimistic, robot, params_.start_radius_m)) return plan;
  // The goal in the window: go there. Else the reachable cell with the least cost.
  int gx = 0, gy = 0;
  if (m.grid.cellOf(in.goal_O, gx, gy) && std::isfinite(search_.distanceField()[m.grid.index(gx, gy)])) {
    plan.waypoints_O = search_.pathTo(m, map::FreeMask::Optimistic, static_cast<std::uint32_t>(m.grid.index(gx, gy)));
    plan.mode = "goal";
    return plan;
  }
  const std::vector<float>& dist = search_.distanceField();
  double best = std::numeric_limits<double>::infinity();
  std::int64_t target = -1;
  for (int iy = 0; iy < m.grid.size; ++iy)
    for (int ix = 0; ix < m.grid.size; ++ix) {
      const std::size_t c = m.grid.index(ix, iy);
      if (!std::isfinite(dist[c])) continue;
      const double cost = params_.path_weight * dist[c] + (m.grid.cellCenter(ix, iy) - in.goal_O).norm();
      if (cost < best) {
        best = cost;
        target = static_cast<std::int64_t>(c);
      }
    }
  if (target < 0) return plan;
  plan.waypoints_O = search_.pathTo(m, map::FreeMask::Optimistic, static_cast<std::uint32_t>(target));
  plan.mode = plan.waypoints_O.empty() ? "none" : "explore";
  return plan;
}

}  // namespace hitmap::planners
