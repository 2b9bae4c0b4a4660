#pragma once

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/planners/controller/LocalController.h"
#include "hitmap/planners/controller/PurePursuitController.h"

namespace hitmap::planners {

// A trajectory-rollout local planner after ROS's base_local_planner (TrajectoryPlannerROS), which the paper ran
// under HiTMap and under GEM (its section IV.A): sample (v, w) pairs, roll each out for sim_time_s, drop those
// that collide, and score the rest by where they end -
//   cost = pdist_scale * path_dist + gdist_scale * goal_dist + occdist_scale * occ_cost,
// path_dist and goal_dist being grid distances (4-connected, in cells, through free cells) from the end cell to
// the path's cells in the window and to the local goal (the last point of the path inside the window), occ_cost
// the highest costmap cost (costmap_2d's inflation: 252 exp(-cost_scaling_factor (d - robot radius)) within
// inflation_radius_m of an obstacle cell) along the rollout. The cheapest forward rollout is taken. When standing
// costs no more (the path lies behind), or no forward rollout is free, the robot turns on the spot towards the
// heading whose best forward rollout costs least, and less than standing (of heading_samples absolute headings);
// with no such heading the forward rollout stands, and with nothing free the robot backs up at escape_vel_mps (if
// that is free) or turns slowly the path's way, and the status says Blocked.
//
// Where it differs from base_local_planner: stateless (no escape mode held over frames, no oscillation flags; the
// velocity window is the robot's whole range, which one 0.5 s frame at its acceleration limits spans). The way to
// turn on the spot is chosen by the forward rollouts from the turned pose, not by the goal distance of a point
// ahead of it (which, without the flags, rocked the robot in a door). Collisions are judged by
// PurePursuitController::arcIsFree on the local map's masks (the same rules for unseen space as the default controller,
// its parameters `controller.*`), and the path is first cut at unknown space as that controller cuts it (cutAtUnknown),
// so that both drive only where the map shows room.
//
// Life cycle: stateless apart from its parameters; compute() once per frame.
class TrajectoryRolloutController : public LocalController {
 public:
  struct Params {  // base_local_planner's names and defaults unless noted
    double sim_time_s = 1.0;
    int vx_samples = 3;
    int vtheta_samples = 20;
    double min_vel_x_mps = 0.1;
    double min_in_place_vel_theta_rps = 0.4;
    double pdist_scale = 0.6;
    double gdist_scale = 0.8;
    double occdist_scale = 0.01;
    int heading_samples = 36;  // not base_local_planner's (class comment): headings a turn on the spot may aim at
    double escape_vel_mps = -0.1;
    double inflation_radius_m = 0.55;   // costmap_2d's inflation layer
    double cost_scaling_factor = 10.0;  // costmap_2d's inflation layer
  };

  // checks: the speed limits, goal tolerance, check spacing and unseen-space rules (PurePursuitController's
  // parameters; its pursuit-only ones are not used). Throws hitmap::Error naming the first invalid parameter.
  TrajectoryRolloutController(const PurePursuitController::Params& checks, const Params& params);

  const Params& params() const { return params_; }

  Command compute(const Pose2& T_O_B, const std::vector<Vec2>& path_O, const map::OccupancyGrid& map) const override;

  // costmap_2d's inflated cost at p_O: 0 beyond inflation_radius_m of every NonTraversable cell centre (or with
  // none in the window), 252 exp(-cost_scaling_factor (d - map.robot_radius_m)) nearer, 253 within the radius.
  double occupancyCost(const map::OccupancyGrid& map, const Vec2& p_O) const;

 private:
  PurePursuitController checks_;
  Params params_;
};

}  // namespace hitmap::planners
