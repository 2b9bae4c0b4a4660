#include "hitmap/planners/controller/TrajectoryRolloutController.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/planners/common/PathGeometry.h"

namespace hitmap::planners {

namespace {

constexpr int kUnreachable = std::numeric_limits<int>::max();

void require(bool ok, const char* key, double value, const char* what) {
  if (ok) return;
  std::ostringstream s;
  s << "TrajectoryRolloutController: " << key << " must be " << what << ", got " << value;
  throw Error(s.str());
}

// base_local_planner's MapGrid: 4-connected grid distances (in cells) from the seed cells through passable cells.
std::vector<int> gridDistances(const map::WindowGrid& g, const std::vector<std::uint8_t>& passable,
                               const std::vector<std::size_t>& seeds) {
  std::vector<int> dist(g.cellCount(), kUnreachable);
  std::deque<std::size_t> queue;
  for (const std::size_t s : seeds)
    if (dist[s] != 0) {
      dist[s] = 0;
      queue.push_back(s);
    }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int ix = static_cast<int>(i % g.size), iy = static_cast<int>(i / g.size);
    const int next = dist[i] + 1;
    const auto visit = [&](int jx, int jy) {
      if (jx < 0 || jy < 0 || jx >= g.size || jy >= g.size) return;
      const std::size_t j = g.index(jx, jy);
      if (!passable[j] || dist[j] <= next) return;
      dist[j] = next;
      queue.push_back(j);
    };
    visit(ix + 1, iy);
    visit(ix - 1, iy);
    visit(ix, iy + 1);
    visit(ix, iy - 1);
  }
  return dist;
}

}  // namespace

TrajectoryRolloutController::TrajectoryRolloutController(const PurePursuitController::Params& checks, const Params& p)
    : checks_(checks), params_(p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(positive(p.sim_time_s), "sim_time_s", p.sim_time_s, "finite and > 0");
  require(p.vx_samples >= 1, "vx_samples", p.vx_samples, ">= 1");
  require(p.vtheta_samples >= 2, "vtheta_samples", p.vtheta_samples, ">= 2");
  require(positive(p.min_vel_x_mps) && p.min_vel_x_mps <= checks.max_linear_mps, "min_vel_x_mps", p.min_vel_x_mps,
          "> 0 and <= controller.max_linear_mps");
  require(non_negative(p.min_in_place_vel_theta_rps) && p.min_in_place_vel_theta_rps <= checks.max_angular_rps,
          "min_in_place_vel_theta_rps", p.min_in_place_vel_theta_rps, ">= 0 and <= controller.max_angular_rps");
  require(non_negative(p.pdist_scale), "pdist_scale", p.pdist_scale, "finite and >= 0");
  require(non_negative(p.gdist_scale), "gdist_scale", p.gdist_scale, "finite and >= 0");
  require(non_negative(p.occdist_scale), "occdist_scale", p.occdist_scale, "finite and >= 0");
  require(p.heading_samples >= 4, "heading_samples", p.heading_samples, ">= 4");
  require(std::isfinite(p.escape_vel_mps) && p.escape_vel_mps <= 0.0 && -p.escape_vel_mps <= checks.max_linear_mps,
          "escape_vel_mps", p.escape_vel_mps, "<= 0 and no faster than controller.max_linear_mps");
  require(non_negative(p.inflation_radius_m), "inflation_radius_m", p.inflation_radius_m, "finite and >= 0");
  require(non_negative(p.cost_scaling_factor), "cost_scaling_factor", p.cost_scaling_factor, "finite and >= 0");
}

double TrajectoryRolloutController::occupancyCost(const map::OccupancyGrid& map, const Vec2& p_O) const {
  const map::WindowGrid& g = map.grid;
  const double reach = params_.inflation_radius_m;
  const Vec2 at = (p_O - g.origin_O) / g.resolution_m;
  const int r = static_cast<int>(std::ceil(reach / g.resolution_m)) + 1;
  const int cx = static_cast<int>(std::floor(at.x())), cy = static_cast<int>(std::floor(at.y()));
  double nearest2 = std::numeric_limits<double>::infinity();
  for (int iy = std::max(0, cy - r); iy <= std::min(g.size - 1, cy + r); ++iy)
    for (int ix = std::max(0, cx - r); ix <= std::min(g.size - 1, cx + r); ++ix)
      if (map.classes[g.index(ix, iy)] == map::CellClass::NonTraversable)
        nearest2 = std::min(nearest2, (g.cellCenter(ix, iy) - p_O).squaredNorm());
  const double d = std::sqrt(nearest2);
  if (!(d <= reach)) return 0.0;
  if (d <= map.robot_radius_m) return 253.0;  // costmap_2d's INSCRIBED_INFLATED_OBSTACLE
  return 252.0 * std::exp(-params_.cost_scaling_factor * (d - map.robot_radius_m));
}

LocalController::Command TrajectoryRolloutController::compute(const Pose2& T_O_B, const std::vector<Vec2>& full_path,
                                                              const map::OccupancyGrid& map) const {
  Command c;
  if (full_path.empty()) return c;  // NoPath
  const PurePursuitController::Params& limits = checks_.params();
  const Vec2 robot = T_O_B.translation();
  const std::vector<Vec2> path = checks_.cutAtUnknown(robot, full_path, map, &c.cut);
  if (c.cut) c.cut_at_O = path.back();
  if ((path.back() - robot).norm() <= limits.goal_tolerance_m) {
    c.status = Status::Reached;
    return c;
  }

  // Passable for the distance fields: free cells (MapGrid skips inscribed and unknown cells), and the known ground
  // a robot standing in a margin may leave over (PurePursuitController's start_free_radius_m).
  const map::WindowGrid& g = map.grid;
  std::vector<std::uint8_t> passable = map.free;
  const double leave_m = limits.start_free_radius_m + g.resolution_m;
  const int reach = static_cast<int>(std::ceil(leave_m / g.resolution_m)) + 1;
  int robot_x = 0, robot_y = 0;
  const bool robot_inside = g.cellOf(robot, robot_x, robot_y);
  for (int iy = std::max(0, robot_y - reach); robot_inside && iy <= std::min(g.size - 1, robot_y + reach); ++iy)
    for (int ix = std::max(0, robot_x - reach); ix <= std::min(g.size - 1, robot_x + reach); ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (map.classes[i] == map::CellClass::Traversable && (g.cellCenter(ix, iy) - robot).norm() <= leave_m)
        passable[i] = 1;
    }

  // The path from its point nearest the robot on (base_local_planner prunes the plan behind the robot), sampled
  // every half cell while it stays in the window: its passable cells seed path_dist, the last sample is the
  // local goal.
  const PathPoint nearest = nearestOnPath(path, robot);
  std::vector<std::size_t> path_cells;
  std::size_t local_goal = 0;
  bool have_goal = false, left_window = false, have_carrot = false;
  Vec2 carrot = path.back();  // the first sample lookahead_m away: the way to turn when blocked
  for (std::size_t i = nearest.segment; i + 1 < path.size() && !left_window; ++i) {
    const Vec2 a = i == nearest.segment ? Vec2(path[i] + nearest.t * (path[i + 1] - path[i])) : path[i];
    const Vec2 d = path[i + 1] - a;
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / (0.5 * g.resolution_m))));
    for (int k = 0; k <= n; ++k) {
      const Vec2 p = a + d * (static_cast<double>(k) / n);
      if (!have_carrot && (p - robot).norm() >= limits.lookahead_m) {
        carrot = p;
        have_carrot = true;
      }
      int ix = 0, iy = 0;
      if (!g.cellOf(p, ix, iy)) {
        left_window = true;
        break;
      }
      const std::size_t cell = g.index(ix, iy);
      if (!passable[cell]) continue;
      path_cells.push_back(cell);
      local_goal = cell;
      have_goal = true;
    }
  }
  const double w_max = limits.max_angular_rps;
  const Vec2 carrot_B = T_O_B.inverse() * carrot;
  const double turn_sign = std::atan2(carrot_B.y(), carrot_B.x()) >= 0.0 ? 1.0 : -1.0;
  const auto blocked = [&] {
    c.v_mps = 0.0;
    c.w_rps = turn_sign * std::max(params_.min_in_place_vel_theta_rps, limits.blocked_turn_rps);
    c.status = Status::Blocked;
    return c;
  };
  if (!have_goal) return blocked();
  const std::vector<int> path_dist = gridDistances(g, passable, path_cells);
  const std::vector<int> goal_dist = gridDistances(g, passable, {local_goal});

  // The distance terms of a rollout ending in cell `end`; negative where the distance fields do not reach.
  const auto distanceTerms = [&](std::size_t end) {
    if (path_dist[end] == kUnreachable || goal_dist[end] == kUnreachable) return -1.0;
    return params_.pdist_scale * path_dist[end] + params_.gdist_scale * goal_dist[end];
  };

  // The score of a rollout (v, w) from `from`; negative: it collides, or ends where the distance fields do not
  // reach. A rollout whose distance terms alone reach `bound` cannot win: its score is returned unchecked (the
  // collision check and the obstacle cost are most of the work).
  const auto score = [&](const Pose2& from, double v, double w, double bound) {
    int ix = 0, iy = 0;
    if (!g.cellOf(driveArc(from, v, w, params_.sim_time_s).translation(), ix, iy)) return -1.0;
    const double distances = distanceTerms(g.index(ix, iy));
    if (distances < 0.0 || distances >= bound) return distances;
    if (!checks_.arcIsFree(from, v, w, params_.sim_time_s, map)) return -1.0;
    double occ = 0.0;
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(v) * params_.sim_time_s / limits.check_step_m)));
    for (int i = 0; i <= steps; ++i)
      occ = std::max(occ, occupancyCost(map, driveArc(from, v, w, params_.sim_time_s * i / steps).translation()));
    return distances + params_.occdist_scale * occ;
  };

  // The cheapest forward rollout from `from`: vx from min_vel_x_mps to the speed limit, w over vtheta_samples from
  // -w_max to w_max, and straight on (base_local_planner samples w = 0 first); cost < 0: none is free, or (with a
  // finite bound) none costs less than `bound`.
  struct Rollout {
    double cost = -1.0, v = 0.0, w = 0.0;
  };
  const double v_max = limits.max_linear_mps;
  const auto bestForward = [&](const Pose2& from, double bound) {
    Rollout best;
    for (int i = 0; i < params_.vx_samples; ++i) {
      const double v = params_.vx_samples == 1
                           ? v_max
                           : params_.min_vel_x_mps + (v_max - params_.min_vel_x_mps) * i / (params_.vx_samples - 1);
      const auto consider = [&](double w) {
        const double s = score(from, v, w, best.cost < 0.0 ? bound : std::min(bound, best.cost));
        if (s >= 0.0 && s < bound && (best.cost < 0.0 || s < best.cost)) best = {s, v, w};
      };
      consider(0.0);
      for (int k = 0; k < params_.vtheta_samples; ++k)
        consider(-w_max + 2.0 * w_max * k / (params_.vtheta_samples - 1));
    }
    return best;
  };
  constexpr double kNoBound = std::numeric_limits<double>::infinity();
  const Rollout forward = bestForward(T_O_B, kNoBound);
  const bool forward_free = forward.cost >= 0.0;

  // Turning on the spot costs what standing costs; it replaces the forward rollout when that costs no less (a slow
  // tight arc ending in the robot's own cell costs what the turn does). The turn heads for the one of
  // heading_samples absolute headings whose best forward rollout costs least, and less than standing (ties: the
  // nearest heading); when there is none, the forward rollout stands.
  // base_local_planner instead lets the goal distance of a point ahead of the turned robot choose the way, holding
  // the choice with flags over frames; stateless, that rocked the robot between two headings in a door. The target
  // depends on where the robot stands, not on its heading, so a turn goes on the same way until the robot faces it.
  const double standing_distances = robot_inside ? distanceTerms(g.index(robot_x, robot_y)) : -1.0;
  const double standing_cost =
      standing_distances >= 0.0 ? standing_distances + params_.occdist_scale * occupancyCost(map, robot) : -1.0;
  if (standing_cost >= 0.0 && (!forward_free || standing_cost <= forward.cost)) {
    const double step = 2.0 * M_PI / params_.heading_samples;
    double target_cost = standing_cost, turn_by = 0.0;
    bool found = false;
    for (int k = 0; k < params_.heading_samples; ++k) {
      const double diff = wrapAngle(k * step - T_O_B.yaw);
      const Rollout r = bestForward(Pose2(robot.x(), robot.y(), T_O_B.yaw + diff), target_cost + 1e-9);
      const bool better =
          r.cost >= 0.0 &&
          (r.cost < target_cost - 1e-9 || (found && r.cost < target_cost + 1e-9 && std::abs(diff) < std::abs(turn_by)));
      if (!better) continue;
      target_cost = std::min(target_cost, r.cost);
      turn_by = diff;
      found = true;
    }
    if (found) {
      // turn_gain * angle lands on the heading within one 0.5 s frame (controller.turn_gain 2); at least the slowest
      // turn on the spot while farther than half a heading step.
      const double rate = limits.turn_gain * std::abs(turn_by);
      c.v_mps = 0.0;
      c.w_rps = std::copysign(
          std::min(w_max, std::abs(turn_by) > 0.5 * step ? std::max(rate, params_.min_in_place_vel_theta_rps) : rate),
          turn_by);
      c.status = forward_free ? Status::Following : Status::Blocked;
      return c;
    }
  }
  if (forward_free) {
    c.v_mps = forward.v;
    c.w_rps = forward.w;
    c.status = Status::Following;
    return c;
  }
  // Nothing free: back up slowly, straight (base_local_planner's escape), if that is free; else turn on the spot.
  if (params_.escape_vel_mps < 0.0 && checks_.arcIsFree(T_O_B, params_.escape_vel_mps, 0.0, params_.sim_time_s, map)) {
    c.v_mps = params_.escape_vel_mps;
    c.w_rps = 0.0;
    c.status = Status::Blocked;
    return c;
  }
  return blocked();
}

}  // namespace hitmap::planners
