#include "hitmap/planners/hitmap/HiTMapPlanner.h"

#include <cmath>
#include <limits>

#include "hitmap/common/Error.h"

namespace hitmap::planners {

HiTMapPlanner::HiTMapPlanner(const Params& p) : params_(p) {
  if (!(p.w_d >= 0.0) || !(p.w_l >= 0.0) || !std::isfinite(p.w_d) || !std::isfinite(p.w_l) || p.w_d + p.w_l <= 0.0)
    throw Error("HiTMapPlanner: w_d and w_l must be finite, >= 0 and not both 0");
  if (!(p.goal_radius_m > 0.0) || !(p.start_radius_m > 0.0))
    throw Error("HiTMapPlanner: goal_radius_m and start_radius_m must be > 0");
  if (p.blocked_frames < 1) throw Error("HiTMapPlanner: blocked_frames must be >= 1");
  if (!(p.give_up_radius_m >= 0.0) || !std::isfinite(p.give_up_radius_m))
    throw Error("HiTMapPlanner: give_up_radius_m must be finite and >= 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, HiTMapPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, w_d, "weight of the frontier's distance to the goal (paper 0.8)");
  HITMAP_PARAM(t, prefix, p, w_l, "weight of the frontier's distance to the last chosen frontier (paper 0.2)");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "a reachable node this near the goal makes the goal known (backtrace)");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far the robot's node may be");
  HITMAP_PARAM(t, prefix, p, min_frontier_distance_m, "frontier nodes nearer to the robot are not candidates");
  HITMAP_PARAM(t, prefix, p, blocked_frames, "frames blocked in a row before the chosen frontier is given up");
  HITMAP_PARAM(t, prefix, p, give_up_radius_m, "frontier nodes this near a given-up one are not chosen again");
}

Plan HiTMapPlanner::step(const PlannerInput& in) {
  Plan plan;
  plan.mode = "none";
  if (in.map == nullptr) throw Error("HiTMapPlanner: no map");
  // Give up the frontier the robot cannot get to (see Params::blocked_frames).
  using Control = ControlFeedback::Status;
  blocked_ = in.last_control.status == Control::Blocked ? blocked_ + 1 : 0;
  const bool stopped_at_cut = in.last_control.cut && in.last_control.status == Control::Reached;
  if (last_frontier_ && (blocked_ >= params_.blocked_frames || stopped_at_cut)) {
    given_up_.push_back(*last_frontier_);
    last_frontier_.reset();
    blocked_ = 0;
  }
  auto givenUp = [&](const Vec2& f) {
    for (const Vec2& g : given_up_)
      if ((g - f).norm() <= params_.give_up_radius_m) return true;
    return false;
  };

  const topology::LocalArea& area = in.map->localArea();
  const auto& nodes = area.nodes();
  const Vec2 robot = in.T_O_B.translation();

  // The robot's node: the nearest one it reaches in a straight line. Optimistic about unknown cells: the
  // sensor's blind zone around the robot (the camera sees nothing nearer than 0.4 m) is unknown at the start.
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const double d = (nodes[n].position_O - robot).norm();
    if (d < best && d <= params_.start_radius_m &&
        map::segmentIsFree(in.map->occupancy(), robot, nodes[n].position_O, /*optimistic=*/true)) {
      best = d;
      start = static_cast<int>(n);
    }
  }
  if (start < 0) return plan;
  const std::vector<std::uint8_t> reach = area.reachableFrom(static_cast<std::uint32_t>(start));

  auto pathTo = [&](std::uint32_t target) {
    const auto ids = area.shortestPath(static_cast<std::uint32_t>(start), target);
    std::vector<Vec2> w;
    w.reserve(ids.size() + 1);
    w.push_back(robot);
    for (std::uint32_t id : ids) w.push_back(nodes[id].position_O);
    return w;
  };

  // Backtrace: the goal is in the known roadmap.
  int goal_node = -1;
  best = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const double d = (nodes[n].position_O - in.goal_O).norm();
    if (reach[n] && d <= params_.goal_radius_m && d < best) {
      best = d;
      goal_node = static_cast<int>(n);
    }
  }
  if (goal_node >= 0) {
    plan.waypoints_O = pathTo(static_cast<std::uint32_t>(goal_node));
    plan.waypoints_O.push_back(in.goal_O);
    plan.mode = "backtrace";
    return plan;
  }

  // Explore: the frontier utility.
  int chosen = -1;
  best = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (!reach[n] || !nodes[n].frontier || static_cast<int>(n) == start) continue;
    const Vec2& f = nodes[n].position_O;
    if ((f - robot).norm() < params_.min_frontier_distance_m || givenUp(f)) continue;
    const double u = params_.w_d * (f - in.goal_O).norm() + (last_frontier_ ? params_.w_l * (*last_frontier_ - f).norm() : 0.0);
    if (u < best) {
      best = u;
      chosen = static_cast<int>(n);
    }
  }
  if (chosen < 0) return plan;
  last_frontier_ = nodes[chosen].position_O;
  plan.waypoints_O = pathTo(static_cast<std::uint32_t>(chosen));
  plan.mode = "explore";
  return plan;
}

}  // namespace hitmap::planners
