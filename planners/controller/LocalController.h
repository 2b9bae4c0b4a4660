#pragma once

#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// What turns a planner's waypoints into one frame's (v, w) on the local map (DESIGN 5.7). The navigation agent
// holds one (`controller.type`): PurePursuitController (the default) or TrajectoryRolloutController (the
// TrajectoryPlannerROS-style sampler the paper ran under both planners). A new local planner is one subclass.
//
// Life cycle: compute() once per frame; implementations are stateless apart from their parameters, so that a run
// is a function of its inputs.
class LocalController {
 public:
  enum class Status {
    Following,  // driving (or turning) along the path
    Reached,    // the path's end (or, with `cut`, as far along it as the map shows room)
    Blocked,    // no free motion along the path: the planner should re-plan
    NoPath
  };

  struct Command {
    double v_mps = 0.0;
    double w_rps = 0.0;
    Status status = Status::NoPath;
    bool cut = false;  // the path was cut at unknown space (Reached then means: as far as the map allows)
    Vec2 cut_at_O = Vec2::Zero();
  };

  virtual ~LocalController() = default;

  // path_O: the planner's waypoints in the odometry frame O, from the robot on; map: the frame's local map.
  virtual Command compute(const Pose2& T_O_B, const std::vector<Vec2>& path_O, const map::OccupancyGrid& map) const = 0;
};

}  // namespace hitmap::planners
