#include "hitmap/planners/controller/PurePursuitController.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/planners/common/PathGeometry.h"

namespace hitmap::planners {

namespace {

constexpr double kLookMarginRad = 0.1;  // look_before_unknown turns this far past the edge of the view

// Squared distance from p to the square of side `side` centred at c.
double squaredDistanceToSquare(const Vec2& p, const Vec2& c, double side) {
  return ((p - c).cwiseAbs() - Vec2(0.5 * side, 0.5 * side)).cwiseMax(0.0).squaredNorm();
}

void requirePositive(double v, const char* key) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream s;
    s << "PurePursuitController: " << key << " must be finite and > 0, got " << v;
    throw Error(s.str());
  }
}

void requireNonNegative(double v, const char* key) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw Error(std::string("PurePursuitController: ") + key + " must be finite and >= 0");
}

}  // namespace

Pose2 driveArc(const Pose2& from, double v, double w, double t) {
  if (std::abs(w) < 1e-9) return Pose2(from.x + v * t * std::cos(from.yaw), from.y + v * t * std::sin(from.yaw), from.yaw);
  const double yaw = from.yaw + w * t;
  return Pose2(from.x + v / w * (std::sin(yaw) - std::sin(from.yaw)), from.y - v / w * (std::cos(yaw) - std::cos(from.yaw)),
               wrapAngle(yaw));
}

PurePursuitController::PurePursuitController(const Params& p) : params_(p) {
  requirePositive(p.max_linear_mps, "max_linear_mps");
  requirePositive(p.max_angular_rps, "max_angular_rps");
  requirePositive(p.lookahead_m, "lookahead_m");
  requirePositive(p.goal_tolerance_m, "goal_tolerance_m");
  requirePositive(p.rotate_in_place_rad, "rotate_in_place_rad");
  requirePositive(p.turn_gain, "turn_gain");
  requirePositive(p.slow_down_s, "slow_down_s");
  requirePositive(p.horizon_s, "horizon_s");
  requirePositive(p.check_step_m, "check_step_m");
  requireNonNegative(p.blocked_turn_rps, "blocked_turn_rps");
  requireNonNegative(p.near_radius_m, "near_radius_m");
  requireNonNegative(p.start_free_radius_m, "start_free_radius_m");
  requireNonNegative(p.body_radius_m, "body_radius_m");
  requireNonNegative(p.view_min_range_m, "view_min_range_m");
  requireNonNegative(p.look_path_m, "look_path_m");
  if (!(p.view_half_angle_rad > 0.0) || !(p.view_half_angle_rad <= M_PI))
    throw Error("PurePursuitController: view_half_angle_rad must be in (0, pi]");
}

bool PurePursuitController::arcIsFree(const Pose2& T_O_B, double v, double w, double duration_s,
                                      const map::OccupancyGrid& map) const {
  const double length = std::abs(v) * duration_s;
  const int steps = std::max(1, static_cast<int>(std::ceil(length / params_.check_step_m)));
  // A robot that stopped inside a margin may move out of it: within its first start_free_radius_m that mask is not
  // judged - neither mask inside the inflated obstacles' margin; with leave_hidden_margin, inside the hidden cells'
  // margin (a hidden cell may turn up beside a robot that arrived on cautious-free cells) the strict one, and the
  // arc must end out of that margin (so that it leads away from the hidden cell, not in). Otherwise every point is
  // judged.
  const Vec2 start = T_O_B.translation();
  const double body = params_.keep_body_off_obstacles ? params_.body_radius_m : 0.0;
  const bool escaping_obstacles =
      !map.isFree(start, map::FreeMask::Strict) || (body > 0.0 && discOverlapsObstacle(map, start, body));
  const bool escaping_hidden = params_.leave_hidden_margin && !map.isFree(start, map::FreeMask::Cautious);
  // Inside the robot's own cell the strict mask alone is judged, as cutAtUnknown does not judge that cell.
  int start_ix = -1, start_iy = -1;
  map.grid.cellOf(start, start_ix, start_iy);
  for (int i = 1; i <= steps; ++i) {
    const Vec2 p = driveArc(T_O_B, v, w, duration_s * i / steps).translation();
    if (params_.keep_disc_off_unknown && sweepsUnknown(map, start, p, params_.body_radius_m)) return false;
    const double from_start = (p - start).norm();
    const bool leaving = from_start <= params_.start_free_radius_m;
    if (escaping_obstacles && leaving) continue;
    int ix = -1, iy = -1;
    const bool in_start_cell = map.grid.cellOf(p, ix, iy) && ix == start_ix && iy == start_iy;
    const bool near = !params_.cautious || from_start <= params_.near_radius_m || in_start_cell ||
                      (escaping_hidden && leaving && i < steps);
    if (!map.isFree(p, near ? map::FreeMask::Strict : map::FreeMask::Cautious)) return false;
    if (body > 0.0 && discOverlapsObstacle(map, p, body)) return false;
  }
  return true;
}

bool PurePursuitController::discOverlapsObstacle(const map::OccupancyGrid& map, const Vec2& p_O, double radius_m) {
  const map::WindowGrid& g = map.grid;
  const double res = g.resolution_m, r2 = radius_m * radius_m;
  // The cells whose squares the disc's bounding box meets (clamped before the cast: p_O may lie far off).
  const auto cell = [&](double at_cells) {
    return static_cast<int>(std::clamp(std::floor(at_cells), -1.0, static_cast<double>(g.size)));
  };
  const Vec2 at = (p_O - g.origin_O) / res;
  const double reach = radius_m / res;
  const int x0 = std::max(0, cell(at.x() - reach)), x1 = std::min(g.size - 1, cell(at.x() + reach));
  const int y0 = std::max(0, cell(at.y() - reach)), y1 = std::min(g.size - 1, cell(at.y() + reach));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      if (map.classes[g.index(ix, iy)] != map::CellClass::NonTraversable) continue;
      if (squaredDistanceToSquare(p_O, g.cellCenter(ix, iy), res) < r2) return true;
    }
  return false;
}

namespace {

// A gap of at most three cells between known cells (fewer than three of its eight neighbours Unknown or off the
// window): the sparse floor hits of a low sensor leave such gaps in the open, and nothing that could stop the
// robot fits in one unseen.
bool isUnknownHole(const map::OccupancyGrid& map, int ix, int iy) {
  const map::WindowGrid& g = map.grid;
  int unknown = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const int jx = ix + dx, jy = iy + dy;
      if (jx < 0 || jy < 0 || jx >= g.size || jy >= g.size || map.classes[g.index(jx, jy)] == map::CellClass::Unknown)
        ++unknown;
    }
  return unknown < 3;
}

// Calls f(cell centre) for each Unknown cell, not a hole, that the disc at p_O covers and the disc at from_O does
// not (sweepsUnknown's cells) until f returns true; returns whether it did, or true when p_O is off the window.
template <typename F>
bool forEachSweptUnknown(const map::OccupancyGrid& map, const Vec2& from_O, const Vec2& p_O, double body_radius_m,
                         F&& f) {
  const map::WindowGrid& g = map.grid;
  const double r = map.robot_radius_m, r2 = r * r, b2 = body_radius_m * body_radius_m;
  int cx = 0, cy = 0;
  if (!g.cellOf(p_O, cx, cy)) return true;
  // Under the disc at q: the cell's centre within r of q, or (a body radius given) its square within that radius.
  const auto covers = [&](const Vec2& q, const Vec2& c) {
    return (c - q).squaredNorm() <= r2 || (body_radius_m > 0.0 && squaredDistanceToSquare(q, c, g.resolution_m) < b2);
  };
  // Every cell a disc of either radius can reach from anywhere in p_O's cell.
  const int reach = static_cast<int>(std::ceil(std::max(r, body_radius_m) / g.resolution_m)) + 1;
  for (int iy = std::max(0, cy - reach); iy <= std::min(g.size - 1, cy + reach); ++iy)
    for (int ix = std::max(0, cx - reach); ix <= std::min(g.size - 1, cx + reach); ++ix) {
      if (map.classes[g.index(ix, iy)] != map::CellClass::Unknown) continue;
      const Vec2 c = g.cellCenter(ix, iy);
      if (covers(p_O, c) && !covers(from_O, c) && !isUnknownHole(map, ix, iy) && f(c)) return true;
    }
  return false;
}

}  // namespace

bool PurePursuitController::sweepsUnknown(const map::OccupancyGrid& map, const Vec2& from_O, const Vec2& p_O,
                                          double body_radius_m) {
  return forEachSweptUnknown(map, from_O, p_O, body_radius_m, [](const Vec2&) { return true; });
}

double PurePursuitController::unseenAlongPath(const Vec2& robot, double yaw, const std::vector<Vec2>& path,
                                              const map::OccupancyGrid& map) const {
  if (params_.view_half_angle_rad >= M_PI || path.size() < 2) return 0.0;
  const double min_range2 = params_.view_min_range_m * params_.view_min_range_m;
  double bearing = 0.0;
  const auto unseen = [&](const Vec2& c) {
    const Vec2 d = c - robot;
    if (d.squaredNorm() < min_range2) return false;  // the sensor could not see it from here, whatever the heading
    const double b = wrapAngle(std::atan2(d.y(), d.x()) - yaw);
    if (std::abs(b) <= params_.view_half_angle_rad) return false;
    bearing = b;
    return true;
  };
  // The path from the point nearest to the robot on, every check_step_m up to look_path_m along it.
  const PathPoint nearest = nearestOnPath(path, robot);
  double along = 0.0;
  for (std::size_t i = nearest.segment; i + 1 < path.size() && along < params_.look_path_m; ++i) {
    const Vec2 a = i == nearest.segment ? Vec2(path[i] + nearest.t * (path[i + 1] - path[i])) : path[i];
    const Vec2 d = path[i + 1] - a;
    const double length = d.norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / params_.check_step_m)));
    for (int k = 1; k <= steps && along + length * k / steps <= params_.look_path_m; ++k) {
      const Vec2 p = a + d * (static_cast<double>(k) / steps);
      int ix = 0, iy = 0;
      if (!map.grid.cellOf(p, ix, iy)) return 0.0;  // beyond the window the map says nothing
      if (forEachSweptUnknown(map, robot, p, params_.body_radius_m, unseen)) return bearing;
    }
    along += length;
  }
  return 0.0;
}

int PurePursuitController::firstCut(const map::OccupancyGrid& map, const Vec2& robot, double unjudged_m, const Vec2& a,
                                    const Vec2& b, int* samples) {
  // The robot's own cell is not judged: its disc covers what it covers there already (a hidden cell turned up in
  // the margin beside a robot standing still - in the camera's blind zone it stays hidden - would cut every path
  // at the robot).
  int robot_ix = -1, robot_iy = -1;
  map.grid.cellOf(robot, robot_ix, robot_iy);
  const Vec2 d = b - a;
  const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / (0.5 * map.grid.resolution_m))));
  if (samples) *samples = n;
  for (int k = 1; k <= n; ++k) {
    const Vec2 p = a + d * (static_cast<double>(k) / n);
    int ix = 0, iy = 0;
    const bool judged =
        (p - robot).norm() > unjudged_m && map.grid.cellOf(p, ix, iy) && (ix != robot_ix || iy != robot_iy);
    if (judged && !map.isFree(p, map::FreeMask::Cautious)) return k;
  }
  return 0;
}

std::vector<Vec2> PurePursuitController::cutAtUnknown(const Vec2& robot, const std::vector<Vec2>& path,
                                                      const map::OccupancyGrid& map, bool* cut) const {
  if (cut) *cut = false;
  if (!params_.cautious || path.size() < 2) return path;
  // As for arcs (arcIsFree): a robot inside the inflated margin (with leave_hidden_margin, inside the hidden cells'
  // margin) does not judge its first start_free_radius_m.
  const bool escaping =
      !map.isFree(robot, params_.leave_hidden_margin ? map::FreeMask::Cautious : map::FreeMask::Strict);
  const double unjudged_m = std::max(params_.near_radius_m, escaping ? params_.start_free_radius_m : 0.0);
  std::vector<Vec2> out{path.front()};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    int n = 0;
    const int k = firstCut(map, robot, unjudged_m, path[i], path[i + 1], &n);
    if (k > 0) {
      const Vec2 last_ok = path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k - 1) / n);
      if (last_ok != out.back()) out.push_back(last_ok);
      if (cut) *cut = true;
      return out;
    }
    out.push_back(path[i + 1]);
  }
  return out;
}

PurePursuitController::Command PurePursuitController::compute(const Pose2& T_O_B, const std::vector<Vec2>& full_path,
                                                              const map::OccupancyGrid& map) const {
  Command c;
  if (full_path.empty()) return c;  // NoPath
  const Vec2 robot = T_O_B.translation();
  const std::vector<Vec2> path = cutAtUnknown(robot, full_path, map, &c.cut);
  if (c.cut) c.cut_at_O = path.back();
  const double to_goal = (path.back() - robot).norm();
  if (to_goal <= params_.goal_tolerance_m) {
    c.status = Status::Reached;
    return c;
  }

  // The point of the path nearest to the robot, then the lookahead point from there on.
  const PathPoint nearest = nearestOnPath(path, robot);
  const std::size_t seg = nearest.segment;
  const double seg_t = nearest.t;
  // The point of the path at `lookahead` from the robot, from the nearest point on (else the path's end).
  auto pointAhead = [&](double lookahead) {
    for (std::size_t i = seg; i + 1 < path.size(); ++i) {
      const Vec2 a = i == seg ? Vec2(path[i] + seg_t * (path[i + 1] - path[i])) : path[i];
      const Vec2 b = path[i + 1];
      if ((b - robot).norm() < lookahead) continue;
      // The point of a-b at lookahead distance from the robot (b is beyond it; a may be too).
      if ((a - robot).norm() >= lookahead) return a;
      const Vec2 d = b - a;
      const Vec2 f = a - robot;
      const double qa = d.squaredNorm(), qb = 2.0 * f.dot(d), qc = f.squaredNorm() - lookahead * lookahead;
      const double t = (-qb + std::sqrt(std::max(0.0, qb * qb - 4.0 * qa * qc))) / (2.0 * qa);
      return Vec2(a + std::clamp(t, 0.0, 1.0) * d);
    }
    return path.back();
  };

  const double w_max = params_.max_angular_rps;
  double alpha = 0.0;
  auto turnOnTheSpot = [&](Status status) {
    c.v_mps = 0.0;
    // Blocked: turn slowly towards the nearest point tried, to look around and to find the heading in between
    // from which an arc is free (a full turn to the near point would swing back past it: from there the far point
    // asks to turn the other way, and the robot rocks between the two headings).
    c.w_rps = status == Status::Blocked ? std::copysign(params_.blocked_turn_rps, alpha == 0.0 ? 1.0 : alpha)
                                        : std::clamp(params_.turn_gain * alpha, -w_max, w_max);
    c.status = status;
    return c;
  };
  // look_before_unknown: Unknown cells the disc would sweep along the next look_path_m of the path, out of the
  // sensor's view, make the robot turn on the spot towards them first.
  if (params_.look_before_unknown) {
    const double unseen = unseenAlongPath(robot, T_O_B.yaw, path, map);
    if (unseen != 0.0) {
      const double turn = std::abs(unseen) - params_.view_half_angle_rad + kLookMarginRad;
      c.v_mps = 0.0;
      c.w_rps = std::copysign(std::clamp(params_.turn_gain * turn, params_.blocked_turn_rps, w_max), unseen);
      c.status = Status::Following;
      return c;
    }
  }
  // The full lookahead point first, then nearer ones: a path that bends within the lookahead (round a pillar, into
  // a door) is followed to the bend instead of turning towards a point beyond it, into the corner.
  const Vec2 full_target = pointAhead(params_.lookahead_m);
  double full_alpha = 0.0;
  bool full_off_heading = false;
  for (const double fraction : {1.0, 0.5, 0.25}) {
    const Vec2 p_B = T_O_B.inverse() * (fraction >= 1.0 ? full_target : pointAhead(params_.lookahead_m * fraction));
    const double a = std::atan2(p_B.y(), p_B.x());
    if (fraction >= 1.0) full_alpha = a;
    if (std::abs(a) > params_.rotate_in_place_rad) {
      if (fraction >= 1.0) full_off_heading = true;
      // Far off the heading: not a way to drive now, but the way to turn if nothing is free (keeping the full
      // lookahead's angle here flips the blocked turn as the heading crosses it).
      alpha = a;
      continue;
    }
    alpha = a;

    const double d2 = p_B.squaredNorm();
    const double curvature = d2 > 1e-12 ? 2.0 * p_B.y() / d2 : 0.0;
    double v = std::min(params_.max_linear_mps, to_goal / params_.slow_down_s);
    double w = v * curvature;
    if (std::abs(w) > w_max) {
      w = std::copysign(w_max, w);
      v = std::abs(curvature) > 1e-12 ? std::abs(w / curvature) : v;
    }
    for (int attempt = 0; attempt < 4; ++attempt, v *= 0.5, w *= 0.5) {
      if (arcIsFree(T_O_B, v, w, params_.horizon_s, map)) {
        c.v_mps = v;
        c.w_rps = w;
        c.status = Status::Following;
        return c;
      }
    }
  }
  const Vec2& target = full_target;
  const double now = (target - robot).norm();
  const double v_try = 0.5 * std::min(params_.max_linear_mps, std::max(to_goal / params_.slow_down_s, 0.05));
  // The straight arc at v_try from `facing` is free and ends nearer the lookahead point (seek_free_heading below).
  const auto nearerAndFree = [&](const Pose2& facing) {
    return (driveArc(facing, v_try, 0.0, params_.horizon_s).translation() - target).norm() < now &&
           arcIsFree(facing, v_try, 0.0, params_.horizon_s, map);
  };
  // The path lies off the heading and no nearer point of it is ahead: turn towards it - unless facing it leaves
  // no straight arc free (seek_free_heading): then the robot looks for a heading below, as when no arc is free,
  // instead of turning back to face the path and away again for good (frontier, rooms layout 5).
  if (full_off_heading) {
    const Vec2 to_target = target - robot;
    if (!params_.seek_free_heading ||
        nearerAndFree(Pose2(robot.x(), robot.y(), std::atan2(to_target.y(), to_target.x())))) {
      alpha = full_alpha;
      return turnOnTheSpot(Status::Following);
    }
  }
  // No pursuit arc is free (a passage the lookahead arcs clip): sample arcs at half speed over the turn rates and
  // take the free one that ends nearest to the lookahead point, if it gets nearer than the robot is (DWA-like).
  double best_d = now - params_.check_step_m;
  bool found = false;
  constexpr int kTurnSamples = 9;
  constexpr int kHeadingSamples = 36;  // for the turn when no arc is free (10 degrees apart)
  for (int k = 0; k < kTurnSamples; ++k) {
    const double w = w_max * (2.0 * k / (kTurnSamples - 1) - 1.0);
    const double d = (driveArc(T_O_B, v_try, w, params_.horizon_s).translation() - target).norm();
    if (d < best_d && arcIsFree(T_O_B, v_try, w, params_.horizon_s, map)) {
      best_d = d;
      c.v_mps = v_try;
      c.w_rps = w;
      found = true;
    }
  }
  if (found) {
    c.status = Status::Following;
    return c;
  }
  // None ends a step nearer. A straight arc at that speed that ends nearer at all is driven; else the robot turns
  // on the spot towards the heading nearest to its own from which one would (a robot that stopped beside a
  // narrow door's margin may need to face across the door to leave its cell; turning towards the lookahead point
  // alone rocked about the heading that faces it, where nothing is free). The candidates depend on where the
  // robot stands, not on its heading, so the turn keeps its sense until the robot faces one.
  if (!params_.seek_free_heading) return turnOnTheSpot(Status::Blocked);
  if (nearerAndFree(T_O_B)) {
    c.v_mps = v_try;
    c.w_rps = 0.0;
    c.status = Status::Following;
    return c;
  }
  double best_turn = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kHeadingSamples; ++k) {
    const double heading = -M_PI + 2.0 * M_PI * k / kHeadingSamples;
    const double turn = std::remainder(heading - T_O_B.yaw, 2.0 * M_PI);
    if (std::abs(turn) < std::abs(best_turn) && nearerAndFree(Pose2(robot.x(), robot.y(), heading))) best_turn = turn;
  }
  if (std::isfinite(best_turn)) {
    c.v_mps = 0.0;
    c.w_rps = std::clamp(params_.turn_gain * best_turn, -w_max, w_max);
    c.status = Status::Blocked;
    return c;
  }
  return turnOnTheSpot(Status::Blocked);
}

}  // namespace hitmap::planners
