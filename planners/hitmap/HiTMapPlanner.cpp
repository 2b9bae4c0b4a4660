#include "hitmap/planners/hitmap/HiTMapPlanner.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/PathGeometry.h"
#include "hitmap/planners/controller/PurePursuitController.h"

namespace hitmap::planners {

namespace {
constexpr double kSameNodeM = 0.15;    // half the paper's 0.3 m lattice
constexpr double kStallRadiusM = 0.3;  // as the view planners' MotionWatch
constexpr double kMinInitialTurnRad = 0.01;  // a frame's turn below this ends Params::initial_turn_rad
constexpr std::size_t kMaxPins = 3;    // routes' submaps pinned at once (the newest)
constexpr double kTrailSpacingM = 0.3;     // Params::retreat_after_frames: the trail's spacing (the roadmap's)
constexpr std::size_t kTrailPoints = 400;  // ... and its length (120 m; older points are dropped)

// The points of `cloud_S` (in O by T_O_S) fill every one of kBearingBins bearings around `robot`.
constexpr int kBearingBins = 36;
bool seesAllRound(const pcl::PointCloud<pcl::PointXYZ>& cloud_S, const Iso3& T_O_S, const Vec2& robot) {
  std::bitset<kBearingBins> bins;
  for (const auto& p : cloud_S.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d q = T_O_S * Eigen::Vector3d(p.x, p.y, p.z);
    const double bearing = std::atan2(q.y() - robot.y(), q.x() - robot.x());  // [-pi, pi]
    const int bin = std::min(kBearingBins - 1, static_cast<int>((bearing + M_PI) / (2.0 * M_PI) * kBearingBins));
    bins.set(static_cast<std::size_t>(bin));
    if (bins.all()) return true;
  }
  return false;
}

// A looked-over Unknown cell (hidden from a sensor that looked its way: beyond a drop) lies within the robot radius
// and two cells of p_O (Params::look_frames: no look there).
bool cutAtLookedOver(const HiTMap& map, const Vec2& p_O) {
  const map::OccupancyGrid& occ = map.occupancy();
  const auto& looked = map.mapper().lookedOver();
  const map::WindowGrid& g = occ.grid;
  const double r = occ.robot_radius_m + 2.0 * g.resolution_m;
  int cx = 0, cy = 0;
  if (!g.cellOf(p_O, cx, cy) || looked.size() != g.cellCount()) return false;
  const int reach = static_cast<int>(std::ceil(r / g.resolution_m));
  for (int iy = std::max(0, cy - reach); iy <= std::min(g.size - 1, cy + reach); ++iy)
    for (int ix = std::max(0, cx - reach); ix <= std::min(g.size - 1, cx + reach); ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (occ.classes[i] == map::CellClass::Unknown && looked[i] != 0 && (g.cellCenter(ix, iy) - p_O).norm() <= r)
        return true;
    }
  return false;
}

// The rest of `path` from the robot on: from the waypoint after the path point nearest to the robot.
std::vector<Vec2> remainingPath(const std::vector<Vec2>& path, const Vec2& robot) {
  const std::size_t seg = nearestOnPath(path, robot).segment;
  std::vector<Vec2> rest{robot};
  rest.insert(rest.end(), path.begin() + static_cast<std::ptrdiff_t>(std::min(seg + 1, path.size() - 1)), path.end());
  return rest;
}

// The controller would cut the segment from-to (a start node's, from the robot) at a cell that is not
// cautious-free (PurePursuitController::firstCut, nothing near the robot unjudged but its own cell), or it leaves
// the window.
bool crossesHidden(const map::OccupancyGrid& occupancy, const Vec2& from, const Vec2& to) {
  int ix = 0, iy = 0;
  if (!occupancy.grid.cellOf(from, ix, iy) || !occupancy.grid.cellOf(to, ix, iy)) return true;
  return PurePursuitController::firstCut(occupancy, from, 0.0, from, to) > 0;
}

ObstacleMemory::Params wallParams(const HiTMapPlanner::Params& p) {
  ObstacleMemory::Params w;
  w.cell_m = p.known_walls_cell_m;
  w.min_fraction = p.known_walls_min_fraction;
  return w;
}
}  // namespace

HiTMapPlanner::HiTMapPlanner(const Params& p)
    : params_(p),
      known_walls_(p.goal_distance == "known_walls"),
      walls_(wallParams(p)),
      avoided_(AvoidedPlaces::Params{p.avoid_ahead_m, p.start_radius_m, p.avoid_radius_m}) {
  if (p.goal_distance != "euclidean" && p.goal_distance != "known_walls")
    throw Error("HiTMapPlanner: goal_distance must be euclidean or known_walls, got '" + p.goal_distance + "'");
  if (!(p.w_d >= 0.0) || !(p.w_l >= 0.0) || !std::isfinite(p.w_d) || !std::isfinite(p.w_l) || p.w_d + p.w_l <= 0.0)
    throw Error("HiTMapPlanner: w_d and w_l must be finite, >= 0 and not both 0");
  if (!(p.w_r >= 0.0) || !std::isfinite(p.w_r)) throw Error("HiTMapPlanner: w_r must be finite and >= 0");
  if (!(p.hidden_start_penalty_m >= 0.0) || !std::isfinite(p.hidden_start_penalty_m))
    throw Error("HiTMapPlanner: hidden_start_penalty_m must be finite and >= 0");
  if (!(p.goal_radius_m > 0.0) || !(p.start_radius_m > 0.0))
    throw Error("HiTMapPlanner: goal_radius_m and start_radius_m must be > 0");
  if (p.blocked_frames < 1 || p.stall_frames < 1)
    throw Error("HiTMapPlanner: blocked_frames and stall_frames must be >= 1");
  if (p.avoid_frames < 0 || p.pin_frames < 0) throw Error("HiTMapPlanner: avoid_frames and pin_frames must be >= 0");
  if (!(p.avoid_ahead_m >= 0.0) || !std::isfinite(p.avoid_ahead_m) || !(p.avoid_radius_m >= 0.0) ||
      !std::isfinite(p.avoid_radius_m))
    throw Error("HiTMapPlanner: avoid_ahead_m and avoid_radius_m must be finite and >= 0");
  if (p.hold_frames < 0 || p.look_frames < 0 || p.detour_frames < 0)
    throw Error("HiTMapPlanner: hold_frames, look_frames and detour_frames must be >= 0");
  if (!(p.initial_turn_rad >= 0.0) || !std::isfinite(p.initial_turn_rad))
    throw Error("HiTMapPlanner: initial_turn_rad must be finite and >= 0");
  if (!(p.detour_m > 0.0) || !std::isfinite(p.detour_m)) throw Error("HiTMapPlanner: detour_m must be finite and > 0");
  if (p.retreat_after_frames < 0) throw Error("HiTMapPlanner: retreat_after_frames must be >= 0");
  if (!(p.retreat_m > 0.0) || !std::isfinite(p.retreat_m))
    throw Error("HiTMapPlanner: retreat_m must be finite and > 0");
  if (!(p.give_up_radius_m >= 0.0) || !std::isfinite(p.give_up_radius_m))
    throw Error("HiTMapPlanner: give_up_radius_m must be finite and >= 0");
  if (!(p.arrive_radius_m >= 0.0) || !std::isfinite(p.arrive_radius_m))
    throw Error("HiTMapPlanner: arrive_radius_m must be finite and >= 0");
}

void bindParams(io::ParamTable& t, const std::string& prefix, HiTMapPlanner::Params& p) {
  HITMAP_PARAM(t, prefix, p, w_d, "weight of the frontier's distance to the goal (paper 0.8)");
  HITMAP_PARAM(t, prefix, p, w_r, "weight of the path length from the robot to the frontier (not the paper's: 0)");
  HITMAP_PARAM(t, prefix, p, w_l, "weight of the frontier's distance to the last chosen frontier (paper 0.2)");
  HITMAP_PARAM(t, prefix, p, goal_radius_m, "a reachable node this near the goal makes the goal known (backtrace)");
  HITMAP_PARAM(t, prefix, p, start_radius_m, "how far the robot's node may be");
  HITMAP_PARAM(t, prefix, p, hidden_start_penalty_m, "extra cost of a start node the robot reaches only across hidden cells");
  HITMAP_PARAM(t, prefix, p, min_frontier_distance_m, "frontier nodes nearer to the robot are not candidates");
  HITMAP_PARAM(t, prefix, p, blocked_frames, "frames blocked in a row before the chosen frontier is given up");
  HITMAP_PARAM(t, prefix, p, give_up_radius_m, "frontier nodes this near a given-up one are not chosen again");
  HITMAP_PARAM(t, prefix, p, arrive_radius_m, "the chosen frontier is given up once the robot is this near it");
  HITMAP_PARAM(t, prefix, p, look_frames, "frames the robot turns to look when its path is cut at hidden cells beside it");
  HITMAP_PARAM(t, prefix, p, look_at_drop_edges, "... also where the cut lies at looked-over cells (a drop's edge)");
  HITMAP_PARAM(t, prefix, p, initial_turn_rad,
               "the robot turns on the spot this much before its first choice (0: off; not the paper's)");
  HITMAP_PARAM(
      t, prefix, p, detour_frames,
      "frames the plans begin with a path over the local map's cells after one was cut beside the robot (0: off)");
  HITMAP_PARAM(t, prefix, p, detour_m, "... up to their first waypoint this far along");
  HITMAP_PARAM(t, prefix, p, stall_frames, "... or once the robot stayed within 0.3 m this many frames driving to it");
  HITMAP_PARAM(t, prefix, p, avoid_frames,
               "frames the next avoid_ahead_m of a path the robot stalled on stay out of the searches (0: off)");
  HITMAP_PARAM(t, prefix, p, avoid_ahead_m, "how far along the stalled path nodes are avoided");
  HITMAP_PARAM(t, prefix, p, avoid_radius_m, "nodes this near an avoided waypoint are avoided (every submap's)");
  HITMAP_PARAM(t, prefix, p, pin_frames, "frames the submap a route beyond the local area leads into stays merged");
  HITMAP_PARAM(t, prefix, p, hold_frames, "frames the last path is kept when its frontier drops out of the graph");
  HITMAP_PARAM(
      t, prefix, p, retreat_after_frames,
      "frames with nothing to drive to before the robot drives back along its trail (0: off; not the paper's)");
  HITMAP_PARAM(t, prefix, p, retreat_m, "... this far along it");
  t.addChoice(io::ParamTable::join(prefix, "goal_distance"), &p.goal_distance, {"euclidean", "known_walls"},
              "dist(frontier, goal): straight line (paper) or around the walls seen so far");
  HITMAP_PARAM(t, prefix, p, known_walls_cell_m, "known_walls: coarse cell of the seen-walls memory");
  HITMAP_PARAM(t, prefix, p, known_walls_min_fraction,
               "known_walls: a coarse cell is blocked when seen obstacle cells span this fraction of its side");
}

Plan HiTMapPlanner::step(const PlannerInput& in) {
  Plan plan = decide(in);
  retreatIfStuck(in.T_O_B.translation(), plan);
  detoured_ = in.frame < detour_until_ && plan.waypoints_O.size() >= 2;
  if (detoured_) detourNearRobot(in.map->occupancy(), plan.waypoints_O);
  last_plan_ = plan.waypoints_O;  // what the controller's next feedback, and the robot's motion, are about
  return plan;
}

void HiTMapPlanner::retreatIfStuck(const Vec2& robot, Plan& plan) {
  if (params_.retreat_after_frames == 0) return;
  const bool nothing = plan.waypoints_O.empty() && plan.mode == "none";
  if (!nothing) {
    nothing_frames_ = 0;
    retreat_.clear();
  }
  // The way the robot came; not the way back (the trail is cut where a retreat ends).
  if (retreat_.empty() && (trail_.empty() || (robot - trail_.back()).norm() >= kTrailSpacingM)) {
    trail_.push_back(robot);
    if (trail_.size() > kTrailPoints) trail_.erase(trail_.begin());
  }
  if (!nothing || ++nothing_frames_ <= params_.retreat_after_frames) return;
  // A new retreat when none is under way or the last one arrived: back along the trail for retreat_m, the trail cut
  // there so that the next one goes further back.
  if (retreat_.empty() || (robot - retreat_.back()).norm() <= kStallRadiusM) {
    retreat_.clear();
    if (trail_.size() < 2) return;
    retreat_.push_back(robot);
    double along = 0.0;
    while (trail_.size() > 1 && along < params_.retreat_m) {
      trail_.pop_back();
      along += (trail_.back() - retreat_.back()).norm();
      retreat_.push_back(trail_.back());
    }
  }
  plan.waypoints_O = remainingPath(retreat_, robot);
  plan.mode = "retreat";
}

bool HiTMapPlanner::initialTurn(const PlannerInput& in) {
  if (initial_turn_done_) return false;
  const double yaw = in.T_O_B.yaw;
  // A sensor that sees all round (a lidar) has nothing to turn for: its first frame's points lie in every one of
  // kBearingBins bearings around the robot, where a camera's fill a few.
  if (!initial_yaw_ && in.cloud_S != nullptr && seesAllRound(*in.cloud_S, in.T_O_S, in.T_O_B.translation())) {
    initial_turn_done_ = true;
    return false;
  }
  if (initial_yaw_) {
    const double turned = std::abs(wrapAngle(yaw - *initial_yaw_));
    initial_turned_rad_ += turned;
    // A robot that did not turn in the last frame (held, or wheels stuck) stops trying.
    if (turned < kMinInitialTurnRad) initial_turn_done_ = true;
  }
  initial_yaw_ = yaw;
  if (initial_turned_rad_ >= params_.initial_turn_rad) initial_turn_done_ = true;
  return !initial_turn_done_;
}

Plan HiTMapPlanner::decide(const PlannerInput& in) {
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
  bool stopped_at_cut = in.last_control.cut && in.last_control.status == Control::Reached;
  const Vec2 robot = in.T_O_B.translation();
  // Params::initial_turn_rad: the turn so far is counted every frame; the robot turns instead of exploring below.
  const bool initial_turn = initialTurn(in);
  const bool cut_beside = stopped_at_cut && (in.last_control.cut_at_O - robot).norm() <= kStallRadiusM;
  // Cut beside the robot on a plan that did not detour: the next plans do (Params::detour_frames), and the cut
  // counts for nothing yet.
  if (cut_beside && !detoured_ && params_.detour_frames > 0) {
    detour_until_ = in.frame + static_cast<std::uint32_t>(params_.detour_frames);
    stopped_at_cut = false;
  }
  // A path cut right at the robot (hidden cells beside it): turn on the spot to look at them first, for look_frames
  // frames at this spot, before the frontier is given up - the cells are often only out of the camera's view, and
  // every other path from here would be cut the same way. Not where the sensor looked over them (beyond a drop).
  if ((robot - look_spot_).norm() > kStallRadiusM) {
    looked_ = 0;
    look_spot_ = robot;
  }
  if (last_frontier_ && stopped_at_cut && (in.last_control.cut_at_O - robot).norm() <= kStallRadiusM &&
      looked_ < params_.look_frames &&
      (params_.look_at_drop_edges || !cutAtLookedOver(*in.map, in.last_control.cut_at_O))) {
    ++looked_;
    plan.mode = "look";  // no waypoints: the agent turns on the spot
    return plan;
  }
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
  // Whatever the mode, a robot that stays within 0.3 m for stall_frames frames while following a path leaves the
  // next avoid_ahead_m of every path it was given meanwhile out of the searches for avoid_frames frames
  // (AvoidedPlaces): a robot turning from one path to another (each looks free while the camera faces the other)
  // stalls on both.
  avoided_.expire(in.frame);
  if (last_plan_.empty() || params_.avoid_frames == 0) {
    progress_watch_.reset(robot);
    avoided_.forgetNoted();
  } else {
    const bool stood = progress_watch_.stalled(robot, kStallRadiusM, params_.stall_frames);
    if (progress_watch_.frames() == 1) avoided_.forgetNoted();  // the robot moved on: a new spot
    avoided_.note(remainingPath(last_plan_, robot));
    if (stood) {
      avoided_.avoidNoted(in.frame, params_.avoid_frames);
      progress_watch_.reset(robot);
    }
  }
  auto givenUp = [&](const Vec2& f) {
    for (const Vec2& g : given_up_)
      if ((g - f).norm() <= params_.give_up_radius_m) return true;
    return false;
  };

  // The submaps recent routes continued into are pinned: where many laps' submaps neighbour the current one, the
  // cap leaves them out, and the robot reaches the route's exit to find the route no further on (the soak's
  // stall). A pin lasts pin_frames frames: merged, the submap turns the route into a local path that no longer
  // pins it, and unpinned the next frame the route leaves by the exit again - the robot turned from one to the
  // other.
  pins_.erase(std::remove_if(pins_.begin(), pins_.end(), [&](const auto& p) { return in.frame >= p.second; }),
              pins_.end());
  pinned_ids_.clear();
  for (const auto& p : pins_) pinned_ids_.push_back(p.first);
  in.map->setPinnedSubmaps(pinned_ids_);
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
  // A node whose segment crosses hidden cells (free only on the optimistic mask) costs hidden_start_penalty_m more:
  // the controller checks paths on the cautious mask and cuts such a one at the robot, which then stops there.
  // No node within start_radius_m (a robot that cut a corner of the real profile's 0.8 m lattice, the node beside
  // it behind the corner's margin): those within twice that.
  std::vector<topology::LocalArea::Start> starts;
  for (const double radius : {params_.start_radius_m, 2.0 * params_.start_radius_m}) {
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const double d = step_out_m + (nodes[n].position_O - from).norm();
      if (d > radius + step_out_m || !map::segmentIsFree(occupancy, from, nodes[n].position_O, /*optimistic=*/true))
        continue;
      const bool hidden = crossesHidden(occupancy, from, nodes[n].position_O);
      starts.push_back({static_cast<std::uint32_t>(n), d + (hidden ? params_.hidden_start_penalty_m : 0.0)});
    }
    if (!starts.empty()) break;
  }
  if (starts.empty()) return plan;
  std::vector<std::uint8_t> is_start(nodes.size(), 0);
  for (const auto& s : starts) is_start[s.node] = 1;
  // Two passes. The second runs only when the first finds nothing to drive to (it would leave the robot turning on
  // the spot): it starts the searches from every node the robot reaches over the local map's strictly free cells as
  // well (gridStarts: each at its grid distance, its path beginning with the grid path to it), because the roadmap
  // may hold no edge out of where the robot stands though the cells do - a door two cells wide on the current map,
  // which a frozen edge clipped and no live one threads. Without it the robot in a room whose door the roadmap lost
  // turned there for good (an ablation rooms run, W_d 1 / W_l 0.2, `stuck` after 263 frames).
  std::vector<std::int64_t> grid_start_cells;  // pass 2: per node, the cell of a grid start (-1: not one)
  // The avoided places, except the robot's own start nodes (the robot is there already). The second pass's grid
  // starts are not exempt (gridStarts skips them), else the places would not hold in that pass.
  const std::vector<std::uint8_t>* avoid = nullptr;
  if (!avoided_.empty() && avoided_.mask(nodes, avoid_mask_)) {
    for (const auto& s : starts) avoid_mask_[s.node] = 0;
    avoid = &avoid_mask_;
  }
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1 && !gridStarts(occupancy, robot, nodes, is_start, avoid, starts, grid_start_cells)) break;
    // One search over the local area gives every node's cost from the robot (what it reaches, where the route
    // beyond starts); the path to the one chosen is an A* of its own (its ties broken towards the target).
    area.costsFrom(starts, cost_, avoid);
    auto reached = [&](std::size_t n) { return std::isfinite(cost_[n]); };

    auto pathTo = [&](std::uint32_t target) {
      const auto ids = area.shortestPath(starts, target, nullptr, avoid);
      std::vector<Vec2> w;
      w.reserve(ids.size() + 2);
      if (!ids.empty() && ids.front() < grid_start_cells.size() && grid_start_cells[ids.front()] >= 0) {
        // A grid start (pass 2): the grid path to its cell first, traced for the one path that begins there.
        w = grid_starts_.pathTo(occupancy, map::FreeMask::Strict,
                                static_cast<std::uint32_t>(grid_start_cells[ids.front()]));
        // The grid path knows no avoided place: one that crosses a place is no way.
        if (avoid != nullptr && avoided_.blocks(w, robot, params_.start_radius_m)) return std::vector<Vec2>();
      } else {
        w.push_back(robot);
        if (step_out_m > 0.0) w.push_back(from);
      }
      for (std::uint32_t id : ids) w.push_back(nodes[id].position_O);
      return w;
    };
    searchBeyond(*in.map, area);
    // The way to a target beyond the local area: the local path to the exit the component route leaves by, then
    // the vertex across (one roadmap edge further; the next frames' local areas take the rest).
    auto routeTo = [&](const FarTarget& t) {
      std::uint32_t exit = 0;
      Vec2 across = Vec2::Zero();
      int across_submap = -1;
      if (!routeExit(*in.map, area, t, exit, across, across_submap)) return std::vector<Vec2>();
      pin(across_submap, in.frame);
      std::vector<Vec2> w = pathTo(exit);
      w.push_back(across);
      return w;
    };

    // Backtrace: the goal is in the known roadmap, in the local area or beyond it.
    int goal_node = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const double d = (nodes[n].position_O - in.goal_O).norm();
      if (reached(n) && d <= params_.goal_radius_m && d < best) {
        best = d;
        goal_node = static_cast<int>(n);
      }
    }
    if (backtrace_pause_ == 0) {
      std::optional<FarTarget> far_goal;
      if (goal_node < 0) far_goal = farGoal(*in.map, area, in.goal_O);
      if (goal_node >= 0 || far_goal) {
        plan.waypoints_O = goal_node >= 0 ? pathTo(static_cast<std::uint32_t>(goal_node)) : routeTo(*far_goal);
        if (goal_node >= 0) plan.waypoints_O.push_back(in.goal_O);
        plan.mode = "backtrace";
        backtracing_ = true;
        if (!plan.waypoints_O.empty()) {
          initial_turn_done_ = true;  // the goal is known: nothing to look round for
          return plan;
        }
        plan.mode = "none";
        backtracing_ = false;
      }
    }
    if (initial_turn) {
      plan.mode = "look";  // no waypoints: the agent turns on the spot
      return plan;
    }

    // Explore: the frontier utility over the local area's reachable frontier nodes and the frozen frontier vertices
    // of the components the robot reaches beyond it.
    candidates_.clear();
    bool current_found = false;
    auto utility = [&](const Vec2& f, double goal_distance, double robot_cost) {
      return params_.w_d * goal_distance + (last_chosen_ ? params_.w_l * (*last_chosen_ - f).norm() : 0.0) +
             params_.w_r * robot_cost;
    };
    double bound = std::numeric_limits<double>::infinity();  // the best Euclidean utility considered so far
    auto consider = [&](const Vec2& f, std::uint32_t node, const FarTarget& target, double robot_cost) {
      // The node of the frontier being driven to (it may shift by a cell as the roadmap is re-placed) stays a
      // candidate.
      const bool current = last_frontier_ && (*last_frontier_ - f).norm() <= kSameNodeM;
      if ((!current && (f - robot).norm() < params_.min_frontier_distance_m) || givenUp(f)) return;
      current_found = current_found || current;
      candidates_.push_back({f, node, target, robot_cost});
      bound = std::min(bound, utility(f, (f - in.goal_O).norm(), robot_cost));
    };
    for (std::size_t n = 0; n < nodes.size(); ++n)
      if (reached(n) && nodes[n].frontier && !is_start[n])
        consider(nodes[n].position_O, static_cast<std::uint32_t>(n), FarTarget{}, cost_[n]);
    // Frontier vertices beyond the local area, component by component in the order of a lower bound of their
    // utility (no vertex of a component is nearer to the goal, or to F_last, than its centroid less its radius):
    // once the bound reaches the best utility found, the rest cannot win and is not read, so the work does not grow
    // with the frontier left behind. With known_walls dist(F, goal) is a path length, which the bound does not
    // cover: every component is read. A component that may hold the frontier being driven to is read always.
    const topology::ComponentGraph& graph = in.map->components();
    far_order_.clear();
    for (std::uint32_t c = 0; c < graph.componentCount(); ++c) {
      const auto& comp = graph.component(c);
      if (comp.frontiers.empty() || !beyond(*in.map, area, c)) continue;
      const Vec2& centre = centroids_O_[c];
      const double b =
          known_walls_
              ? 0.0
              : params_.w_d * std::max(0.0, (centre - in.goal_O).norm() - comp.radius_m) +
                    (last_chosen_ ? params_.w_l * std::max(0.0, (centre - *last_chosen_).norm() - comp.radius_m) : 0.0);
      far_order_.push_back({b, c});
    }
    std::sort(far_order_.begin(), far_order_.end());
    for (const auto& [b, c] : far_order_) {
      const auto& comp = graph.component(c);
      const bool may_hold_current =
          last_frontier_ && (centroids_O_[c] - *last_frontier_).norm() <= comp.radius_m + kSameNodeM;
      if (!known_walls_ && b >= bound && !may_hold_current) continue;
      for (const FarTarget& t : farFrontiers(*in.map, c))
        consider(t.position_O, topology::LocalArea::kNoNode, t,
                 component_cost_[c] + (t.position_O - centroids_O_[c]).norm());
    }
    candidate_points_.resize(candidates_.size());
    for (std::size_t i = 0; i < candidates_.size(); ++i) candidate_points_[i] = candidates_[i].position_O;
    goal_distances_.assign(candidate_points_.size(), std::numeric_limits<double>::infinity());
    if (known_walls_) walls_.goalDistances(in.goal_O, candidate_points_, goal_distances_);
    if (std::none_of(goal_distances_.begin(), goal_distances_.end(), [](double d) { return std::isfinite(d); }))
      for (std::size_t i = 0; i < candidate_points_.size(); ++i)
        goal_distances_[i] = (candidate_points_[i] - in.goal_O).norm();
    // The candidates in the order of their utility (ties: the order considered).
    ranked_.resize(candidates_.size());
    for (std::size_t i = 0; i < candidates_.size(); ++i)
      ranked_[i] = {utility(candidate_points_[i], goal_distances_[i], candidates_[i].robot_cost),
                    static_cast<std::uint32_t>(i)};
    std::sort(ranked_.begin(), ranked_.end());
    // The frontier being driven to dropped out of the graph (an edge through a narrow door flickers as the cells at its
    // jambs change class): keep to the last path for a while instead of turning to another frontier - unless it leads
    // through a place the stall rule avoids (the searches leave those out; the held path must too).
    std::vector<Vec2> held_path;
    if (pass == 0 && last_frontier_ && !current_found && !last_path_.empty() && held_ < params_.hold_frames)
      held_path = remainingPath(last_path_, robot);
    if (!held_path.empty() && !avoided_.blocks(held_path, robot, params_.start_radius_m)) {
      ++held_;
      plan.waypoints_O = std::move(held_path);
      plan.mode = "explore";
      return plan;
    }
    held_ = 0;
    // The best candidate with a way to it. A frontier beyond the local area may have none this frame: its component is
    // reached through one of the local area's components, but no vertex of that one reached here links on (the live
    // map cut the submap's frozen roadmap, or the vertex across is avoided). Choosing it anyway left the robot turning
    // on the spot with no path until the stall rule gave it up, 21 frames for each such frontier (a `rooms` run of
    // the W_d / W_l ablation went through five of them and ended `stuck`).
    for (const auto& [u, i] : ranked_) {
      if (!(u < std::numeric_limits<double>::infinity())) break;  // no way to the goal from it (known_walls)
      const Candidate& c = candidates_[i];
      std::vector<Vec2> path = c.node != topology::LocalArea::kNoNode ? pathTo(c.node) : routeTo(c.far);
      if (path.empty()) continue;
      last_frontier_ = last_chosen_ = c.position_O;
      plan.waypoints_O = std::move(path);
      plan.mode = "explore";
      last_path_ = plan.waypoints_O;
      return plan;
    }
  }  // pass
  last_path_.clear();
  // Nothing left to drive to: the frontiers given up are tried again from the next frame (the robot turns on the
  // spot meanwhile). Where each was given up the map may have changed since, and without this a robot that gave up
  // its way out (a door it was blocked at, before the map showed it wide enough) stands for ever.
  given_up_.clear();
  return plan;
}

bool HiTMapPlanner::gridStarts(const map::OccupancyGrid& occupancy, const Vec2& robot,
                               const std::vector<topology::LocalAreaNode>& nodes,
                               const std::vector<std::uint8_t>& is_start, const std::vector<std::uint8_t>* avoid,
                               std::vector<topology::LocalArea::Start>& starts, std::vector<std::int64_t>& cells) {
  if (!grid_starts_.distances(occupancy, map::FreeMask::Strict, robot, params_.start_radius_m)) return false;
  const std::vector<float>& d = grid_starts_.distanceField();
  cells.assign(nodes.size(), -1);
  bool added = false;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    int ix = 0, iy = 0;
    if (is_start[n] || (avoid != nullptr && (*avoid)[n] != 0) || !occupancy.grid.cellOf(nodes[n].position_O, ix, iy))
      continue;
    const std::size_t cell = occupancy.grid.index(ix, iy);
    if (!std::isfinite(d[cell])) continue;
    cells[n] = static_cast<std::int64_t>(cell);
    // The grid path to the cell ends at its centre; the node lies a straight step on.
    starts.push_back({static_cast<std::uint32_t>(n),
                      static_cast<double>(d[cell]) + (nodes[n].position_O - occupancy.grid.cellCenter(ix, iy)).norm()});
    added = true;
  }
  return added;
}

bool HiTMapPlanner::detourNearRobot(const map::OccupancyGrid& occupancy, std::vector<Vec2>& path) {
  std::size_t k = 0;
  double along = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    along += (path[i] - path[i - 1]).norm();
    if (along >= params_.detour_m && occupancy.isFree(path[i], map::FreeMask::Cautious)) {
      k = i;
      break;
    }
  }
  for (std::size_t i = path.size() - 1; k == 0 && i >= 1; --i)
    if (occupancy.isFree(path[i], map::FreeMask::Cautious)) k = i;
  if (k == 0) return false;
  std::vector<Vec2> leg =
      detour_search_.shortestPath(occupancy, map::FreeMask::Cautious, path.front(), path[k], params_.start_radius_m);
  // A leg through an avoided place (Params::avoid_frames) would undo the rule the searches kept.
  if (leg.size() < 2 || avoided_.blocks(leg, path.front(), params_.start_radius_m)) return false;
  leg.insert(leg.end(), path.begin() + static_cast<std::ptrdiff_t>(k + 1), path.end());
  path = std::move(leg);
  return true;
}

void HiTMapPlanner::pin(int submap, std::uint32_t frame) {
  const std::uint32_t until = frame + 1 + static_cast<std::uint32_t>(params_.pin_frames);
  for (auto& p : pins_)
    if (p.first == submap) {
      p.second = until;
      return;
    }
  pins_.emplace_back(submap, until);
  if (pins_.size() > kMaxPins) pins_.erase(pins_.begin());  // the oldest
}

void HiTMapPlanner::searchBeyond(const HiTMap& map, const topology::LocalArea& area) {
  const topology::ComponentGraph& graph = map.components();
  graph.centroidsInOdometry(map.topology(), centroids_O_);
  // The components the robot reaches inside the local area start the search, each at its cheapest node. The
  // search does not follow an edge from one of them to another component of the local area's submaps: the local
  // area's own graph (with the live map's cuts) says whether the robot gets there, and a route through an edge it
  // contradicts leads to a component the robot does not reach, with no exit to drive to (routeExit). A route may
  // still leave the local area and come back into it (round a loop longer than the area).
  std::vector<topology::ComponentGraph::Start> starts;
  in_area_.assign(graph.componentCount(), 0);
  for (std::uint32_t c = 0; c < graph.componentCount(); ++c) in_area_[c] = area.hasSubmap(graph.component(c).submap);
  const auto& nodes = area.nodes();
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (!std::isfinite(cost_[n]) || nodes[n].ref.isLive()) continue;
    const std::int64_t c = graph.componentOf(nodes[n].ref.submap, nodes[n].ref.index);
    if (c >= 0) starts.push_back({static_cast<std::uint32_t>(c), cost_[n]});
  }
  graph.search(starts, centroids_O_, component_cost_, component_parent_, &in_area_);
}

bool HiTMapPlanner::beyond(const HiTMap& map, const topology::LocalArea& area, std::uint32_t c) const {
  return std::isfinite(component_cost_[c]) && !area.hasSubmap(map.components().component(c).submap);
}

std::optional<HiTMapPlanner::FarTarget> HiTMapPlanner::farGoal(const HiTMap& map, const topology::LocalArea& area,
                                                               const Vec2& goal_O) const {
  const topology::ComponentGraph& graph = map.components();
  std::optional<FarTarget> best;
  double best_d = params_.goal_radius_m;
  for (std::uint32_t c = 0; c < graph.componentCount(); ++c) {
    const auto& comp = graph.component(c);
    if (!beyond(map, area, c) || (centroids_O_[c] - goal_O).norm() > comp.radius_m + params_.goal_radius_m) continue;
    const auto submap = map.topology().submap(comp.submap);
    const PointTransform2 T_O_M(map.topology().anchorInOdometry(comp.submap));
    for (std::uint32_t i = 0; i < submap->vertexCount(); ++i) {
      if (graph.componentOf(comp.submap, i) != c) continue;
      const Vec2 p = T_O_M(submap->positionInAnchor(i));
      const double d = (p - goal_O).norm();
      if (d <= best_d) {
        best_d = d;
        best = FarTarget{c, i, p};
      }
    }
  }
  return best;
}

std::vector<HiTMapPlanner::FarTarget> HiTMapPlanner::farFrontiers(const HiTMap& map, std::uint32_t c) const {
  std::vector<FarTarget> out;
  const auto& comp = map.components().component(c);
  const auto submap = map.topology().submap(comp.submap);
  const PointTransform2 T_O_M(map.topology().anchorInOdometry(comp.submap));
  for (std::uint32_t i : comp.frontiers)
    if (map.topology().isFrontier(comp.submap, i)) out.push_back({c, i, T_O_M(submap->positionInAnchor(i))});
  return out;
}

bool HiTMapPlanner::routeExit(const HiTMap& map, const topology::LocalArea& area, const FarTarget& target,
                              std::uint32_t& exit, Vec2& across_O, int& across_submap) const {
  const topology::ComponentGraph& graph = map.components();
  const topology::Topology& topology = map.topology();
  // The route, target back to a start; `next` is the first component on it outside the local area, `inside` the
  // one before it (a start lies in the local area, so there is one).
  std::vector<std::uint32_t> route;
  for (std::uint32_t c = target.component; c != topology::ComponentGraph::kNone; c = component_parent_[c]) route.push_back(c);
  std::reverse(route.begin(), route.end());
  std::size_t j = 0;
  while (j < route.size() && area.hasSubmap(graph.component(route[j]).submap)) ++j;
  if (j == 0 || j == route.size()) return false;
  const std::uint32_t inside = route[j - 1], next = route[j];
  const int s_in = graph.component(inside).submap, s_next = graph.component(next).submap;
  // Exits: the reached vertices of `inside` with a roadmap edge into `next`; the cheapest counting the way on,
  // straight to the target when `next` holds it, else to `next`'s centroid.
  const Vec2 onward = next == target.component ? target.position_O : centroids_O_[next];
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t l : topology.linksOf(s_in)) {
    const topology::SubmapLink& link = topology.links()[l];
    if (link.a != s_next && link.b != s_next) continue;
    for (const auto& [ia, ib] : link.pairs) {
      const std::uint32_t i_in = link.a == s_in ? ia : ib, i_next = link.a == s_in ? ib : ia;
      if (graph.componentOf(s_in, i_in) != inside || graph.componentOf(s_next, i_next) != next) continue;
      const std::int64_t n = area.nodeOf(s_in, i_in);
      if (n < 0 || !std::isfinite(cost_[static_cast<std::size_t>(n)])) continue;
      const Vec2 p_next = topology.positionInOdometry(s_next, i_next);
      if (avoided_.contains(p_next)) continue;  // a vertex across that the robot stalled at
      const Vec2& p_in = area.nodes()[static_cast<std::size_t>(n)].position_O;
      const double total = cost_[static_cast<std::size_t>(n)] + (p_next - p_in).norm() + (onward - p_next).norm();
      if (total < best) {
        best = total;
        exit = static_cast<std::uint32_t>(n);
        across_O = p_next;
        across_submap = s_next;
      }
    }
  }
  return std::isfinite(best);
}

}  // namespace hitmap::planners
