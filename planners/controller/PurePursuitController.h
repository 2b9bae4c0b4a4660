#pragma once

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// The local controller every planner shares (DESIGN 5.7): pure pursuit along a waypoint polyline in the
// odometry frame O, with the commanded arc checked against the local map before it is sent.
//
// Each call: the lookahead point is the first point of the path, from the point nearest to the robot on, that
// lies lookahead_m away (else the path's end). With heading error alpha to it, |alpha| > rotate_in_place_rad
// turns on the spot (w = clamp(turn_gain alpha)); otherwise v = max_linear_mps (slowed to reach the goal
// within one slow_down_s), w = v * curvature (2 y / d^2 of the point in the body frame), both within the
// limits (w clamped scales v down to keep the arc). The arc is then checked: the robot's centre at every
// check_step_m along v * horizon_s must stay on free cells (map::OccupancyGrid::isFree, strict unless
// optimistic); if it does not, v is halved up to three times, and then the robot turns on the spot towards the
// point (a disc turning in place cannot collide) and the status says Blocked, for the planner to re-plan.
// When the robot's own cell is not free (it stopped inside the inflated margin of an obstacle), the arc's
// first start_free_radius_m are not checked, so that it can move out instead of being stranded; on free space
// every point is checked.
//
// Life cycle: stateless apart from Params; compute() once per frame.
class PurePursuitController {
 public:
  struct Params {
    double max_linear_mps = 0.26;  // DESIGN 5.2 robot limits
    double max_angular_rps = 1.8;
    double lookahead_m = 0.5;
    double goal_tolerance_m = 0.15;
    double rotate_in_place_rad = 0.8;
    double turn_gain = 2.0;          // w = turn_gain * alpha when turning on the spot
    double slow_down_s = 1.0;        // v <= distance to the goal / slow_down_s
    double horizon_s = 1.0;          // the commanded arc is checked this far ahead
    double check_step_m = 0.05;
    double start_free_radius_m = 0.15;
    bool optimistic = false;         // unknown cells count as free in the arc check
  };

  enum class Status { Following, Reached, Blocked, NoPath };

  struct Command {
    double v_mps = 0.0;
    double w_rps = 0.0;
    Status status = Status::NoPath;
  };

  // Throws hitmap::Error naming the first invalid parameter.
  explicit PurePursuitController(const Params& params);

  const Params& params() const { return params_; }

  Command compute(const Pose2& T_O_B, const std::vector<Vec2>& path_O, const map::OccupancyGrid& map) const;

  // True when the robot's centre stays on free cells along the arc (v, w) for duration_s from T_O_B (see the
  // class comment for a start inside the inflated margin).
  bool arcIsFree(const Pose2& T_O_B, double v_mps, double w_rps, double duration_s, const map::OccupancyGrid& map) const;

 private:
  Params params_;
};

// The pose reached after driving (v, w) for t seconds from `from` (exact arc).
Pose2 driveArc(const Pose2& from, double v_mps, double w_rps, double t_s);

}  // namespace hitmap::planners
