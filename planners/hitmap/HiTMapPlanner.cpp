#include "hitmap/planners/hitmap/HiTMapPlanner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/PathGeometry.h"

namespace hitmap::planners {

namespace {
constexpr double kSameNodeM = 0.15;    // half the paper's 0.3 m lattice
constexpr double kStallRadiusM = 0.3;  // as the view planners' MotionWatch

// The rest of `path` from the robot on: from the waypoint after the path point nearest to the robot.
std::vector<Vec2> remainingPath(const std::vector<Vec2>& path, const Vec2& robot) {
  const std::size_t seg = nearestOnPath(path, robot).segment;
  std::vector<Vec2> rest{robot};
  rest.insert(rest.end(), path.begin() + static_cast<std::ptrdiff_t>(std::min(seg + 1, path.size() - 1)), path.end());
  return rest;
}

ObstacleMemory::Params wallParams(const HiTMapPlanner::Params& p) {
  ObstacleMemory::Params w;
  w.cell_m = p.known_walls_cell_m;
  w.min_fraction = p.known_walls_min_fraction;
  return w;
}
}  // namespace

HiTMapPlanner::HiTMapPlanner(const Params& p)
    : params_(p), known_walls_(p.goal_distance == "known_walls"), walls_(wallParams(p)) {
  if (p.goal_distance != "euclidean" && p.goal_distance != "known_walls")
    throw Error("HiTMapPlanner: goal_distance must be euclidean or known_walls, got '" + p.goal_distance + "'");
  if (!(p.w_d >= 0.0) || !(p.w_l >= 0.0) || !std::isfinite(p.w_d) || !std::isfinite(p.w_l) || p.w_d + p.w_l <= 0.0)
    throw Error("HiTMapPlanner: w_d and w_l must be finite, >= 0 and not both 0");
  if (!(p.goal_radius_m > 0.0) || !(p.start_radius_m > 0.0))
    throw Error("HiTMapPlanner: goal_radius_m and start_radius_m must be > 0");
  if (p.blocked_frames < 1 || p.stall_frames < 1)
    throw Error("HiTMapPlanner: blocked_frames and stall_frames must be >= 1");
  if (p.hold_frames < 0) throw Error("HiTMapPlanner: hold_frames must be >= 0");
  if (!(p.give_up_radius_m >= 0.0) || !std::isfinite(p.give_up_radius_m))
    throw Error("HiTMapPlanner: give_up_radius_m must be finite and >= 0");
  if (!(p.arrive_radius_m >= 0.0) || !std::isfinite(p.arrive_radius_m))
    throw Error("HiTMapPlanner: arrive_radius_m must be finite and >= 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, HiTMapPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, w_d, "weight of the frontier's distance to the goal (paper 0.8)");
  HITMAP_PARAM(t, prefix, p, w_l, "weight of the frontier's distance to the last chosen frontier (paper 0.2)");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "a reachable node this near the goal makes the goal known (backtrace)");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far the robot's node may be");
  HITMAP_PARAM(t, prefix, p, min_frontier_distance_m, "frontier nodes nearer to the robot are not candidates");
  HITMAP_PARAM(t, prefix, p, blocked_frames, "frames blocked in a row before the chosen frontier is given up");
  HITMAP_PARAM(t, prefix, p, give_up_radius_m, "frontier nodes this near a given-up one are not chosen again");
  HITMAP_PARAM(t, prefix, p, arrive_radius_m, "the chosen frontier is given up once the robot is this near it");
  HITMAP_PARAM(t, prefix, p, stall_frames, "... or once the robot stayed within 0.3 m this many frames driving to it");
  HITMAP_PARAM(t, prefix, p, hold_frames, "frames the last path is kept when its frontier drops out of the graph");
  t.addChoice(io::ParamTable::join(prefix, "goal_distance"), &p.goal_distance, {"euclidean", "known_walls"},
              "dist(frontier, goal): straight line (paper) or around the walls seen so far");
  HITMAP_PARAM(t, prefix, p, known_walls_cell_m, "known_walls: coarse cell of the seen-walls memory");
  HITMAP_PARAM(t, prefix, p, known_walls_min_fraction,
               "known_walls: a coarse cell is blocked when seen obstacle cells span this fraction of its side");
}

Plan HiTMapPlanner::step(const PlannerInput& in) {
  Plan plan;
  plan.mode = "none";
  if (in.map == nullptr) throw Error("HiTMapPlanner: no map");
  times_ = PlannerTimes();
  if (known_walls_) {
    const Timer t;
    walls_.update(in.map->occupancy());
    times_.map_ms = t.elapsedMs();
  }
  // Give up the frontier the robot cannot get to (see Params::blocked_frames).
  using Control = ControlFeedback::Status;
  blocked_ = in.last_control.status == Control::Blocked ? blocked_ + 1 : 0;
  const bool stopped_at_cut = in.last_control.cut && in.last_control.status == Control::Reached;
  const Vec2 robot = in.T_O_B.translation();
  const bool arrived = last_frontier_ && (*last_frontier_ - robot).norm() <= params_.arrive_radius_m;
  const bool stalled = last_frontier_ && watch_.stalled(robot, kStallRadiusM, params_.stall_frames);
  if (last_frontier_ && (blocked_ >= params_.blocked_frames || stopped_at_cut || arrived || stalled)) {
    given_up_.push_back(*last_frontier_);
    last_frontier_.reset();
    blocked_ = 0;
    watch_.reset(robot);
  }
  // A backtrace the robot cannot follow (stalled in a passage the controller cannot thread) pauses for
  // stall_frames frames, in which the robot explores, then is tried again.
  if (backtrace_pause_ > 0) {
    --backtrace_pause_;
  } else if (backtracing_ && backtrace_watch_.stalled(robot, kStallRadiusM, params_.stall_frames)) {
    backtrace_pause_ = params_.stall_frames;
    backtrace_watch_.reset(robot);
  }
  backtracing_ = false;
  auto givenUp = [&](const Vec2& f) {
    for (const Vec2& g : given_up_)
      if ((g - f).norm() <= params_.give_up_radius_m) return true;
    return false;
  };

  const topology::LocalArea& area = in.map->localArea();
  const auto& nodes = area.nodes();

  // The robot's nodes: those within start_radius_m it reaches in a straight line, each with its distance from the
  // robot. Optimistic about unknown cells: the sensor's blind zone around the robot (the camera sees nothing nearer
  // than 0.4 m) is unknown at the start. Several, not the nearest alone: where submaps overlap, the local area
  // holds a frozen submap's vertices beside the live ones, joined only here and there, and the nearest node may
  // lie in the other graph - its path then begins with a detour, and the robot, a step further, flips between
  // the two. The searches start from all of them at their distances; a path begins where it is shortest in total.
  // A robot that stopped inside an inflated margin (its cell not free) steps out first, to the nearest free cell
  // (the controller's escape rule lets it), and the straight-line test starts there.
  const map::OccupancyGrid& occupancy = in.map->occupancy();
  Vec2 from = robot;
  if (!occupancy.isFree(robot, map::FreeMask::Optimistic)) {
    const std::int64_t c = GridSearch::nearestFreeCell(occupancy, map::FreeMask::Optimistic, robot, params_.start_radius_m);
    if (c < 0) return plan;
    from = occupancy.grid.cellCenter(static_cast<int>(c % occupancy.grid.size), static_cast<int>(c / occupancy.grid.size));
  }
  const double step_out_m = (from - robot).norm();
  std::vector<topology::LocalArea::Start> starts;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const double d = step_out_m + (nodes[n].position_O - from).norm();
    if (d <= params_.start_radius_m + step_out_m &&
        map::segmentIsFree(occupancy, from, nodes[n].position_O, /*optimistic=*/true))
      starts.push_back({static_cast<std::uint32_t>(n), d});
  }
  if (starts.empty()) return plan;
  const std::vector<std::uint8_t> reach = area.reachableFrom(starts);
  std::vector<std::uint8_t> is_start(nodes.size(), 0);
  for (const auto& s : starts) is_start[s.node] = 1;
  double best = std::numeric_limits<double>::infinity();

  auto pathTo = [&](std::uint32_t target) {
    const auto ids = area.shortestPath(starts, target);
    std::vector<Vec2> w;
    w.reserve(ids.size() + 2);
    w.push_back(robot);
    if (step_out_m > 0.0) w.push_back(from);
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
  if (goal_node >= 0 && backtrace_pause_ == 0) {
    plan.waypoints_O = pathTo(static_cast<std::uint32_t>(goal_node));
    plan.waypoints_O.push_back(in.goal_O);
    plan.mode = "backtrace";
    backtracing_ = true;
    return plan;
  }

  // Explore: the frontier utility.
  candidates_.clear();
  candidate_points_.clear();
  bool current_found = false;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (!reach[n] || !nodes[n].frontier || is_start[n]) continue;
    const Vec2& f = nodes[n].position_O;
    // The node of the frontier being driven to (it may shift by a cell as the roadmap is re-placed) stays a candidate.
    const bool current = last_frontier_ && (*last_frontier_ - f).norm() <= kSameNodeM;
    if ((!current && (f - robot).norm() < params_.min_frontier_distance_m) || givenUp(f)) continue;
    current_found = current_found || current;
    candidates_.push_back(static_cast<std::uint32_t>(n));
    candidate_points_.push_back(f);
  }
  goal_distances_.assign(candidate_points_.size(), std::numeric_limits<double>::infinity());
  if (known_walls_) walls_.goalDistances(in.goal_O, candidate_points_, goal_distances_);
  if (std::none_of(goal_distances_.begin(), goal_distances_.end(), [](double d) { return std::isfinite(d); }))
    for (std::size_t i = 0; i < candidate_points_.size(); ++i) goal_distances_[i] = (candidate_points_[i] - in.goal_O).norm();
  int chosen = -1;
  best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    const Vec2& f = candidate_points_[i];
    const double u = params_.w_d * goal_distances_[i] + (last_frontier_ ? params_.w_l * (*last_frontier_ - f).norm() : 0.0);
    if (u < best) {
      best = u;
      chosen = static_cast<int>(candidates_[i]);
    }
  }
  // The frontier being driven to dropped out of the graph (an edge through a narrow door flickers as the cells at its
  // jambs change class): keep to the last path for a while instead of turning to another frontier.
  if (last_frontier_ && !current_found && !last_path_.empty() && held_ < params_.hold_frames) {
    ++held_;
    plan.waypoints_O = remainingPath(last_path_, robot);
    plan.mode = "explore";
    return plan;
  }
  held_ = 0;
  if (chosen < 0) {
    last_path_.clear();
    return plan;
  }
  last_frontier_ = nodes[static_cast<std::size_t>(chosen)].position_O;
  plan.waypoints_O = pathTo(static_cast<std::uint32_t>(chosen));
  plan.mode = "explore";
  last_path_ = plan.waypoints_O;
  return plan;
}

}  // namespace hitmap::planners
