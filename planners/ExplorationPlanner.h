#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/hitmap/HiTMap.h"

namespace hitmap::planners {

// What a planner sees each frame (DESIGN 5.7): the robot's pose and goal in the odometry frame, and the
// representation the robot keeps (after this frame's update).
struct PlannerInput {
  std::uint32_t frame = 0;
  Pose2 T_O_B;
  Vec2 goal_O = Vec2::Zero();
  HiTMap* map = nullptr;
};

// A plan: waypoints in O for the controller (empty: none - the robot turns on the spot to look around), and
// what the planner is doing, for the logs.
struct Plan {
  std::vector<Vec2> waypoints_O;
  std::string mode;  // "backtrace", "explore", "none"
};

// An exploration planner: reach a goal in an unknown world (DESIGN 5.7). Created by name from the registry
// (Registry.h); step() once per frame, re-planning from scratch or keeping its own state as it likes.
class ExplorationPlanner {
 public:
  virtual ~ExplorationPlanner() = default;
  virtual std::string name() const = 0;
  virtual Plan step(const PlannerInput& input) = 0;
  // Forgets everything (a new episode).
  virtual void clear() {}
};

}  // namespace hitmap::planners
