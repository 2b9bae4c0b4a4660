#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hitmap/common/Pose2.h"
#include "hitmap/common/Types.h"
#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// What the shared controller did with the previous frame's plan (PurePursuitController::Command).
struct ControlFeedback {
  enum class Status { None, Following, Reached, Blocked };
  Status status = Status::None;
  bool cut = false;           // the plan was cut where it entered unknown space (the robot goes only so far)
  Vec2 cut_at_O = Vec2::Zero();
};

// What a planner sees each frame (DESIGN 5.7): the frame's sensor data and poses in the odometry frame O (for
// planners that keep a map of their own), the goal in O, the shared representation after this frame's update,
// and what the controller did with the last plan.
struct PlannerInput {
  std::uint32_t frame = 0;
  double time_s = 0.0;
  Pose2 T_O_B;
  Vec2 goal_O = Vec2::Zero();
  const pcl::PointCloud<pcl::PointXYZ>* cloud_S = nullptr;
  Iso3 T_O_S = Iso3::Identity();
  double base_z_O = 0.0;
  // The shared local map and HiTMap layers (every planner gets them: the local map drives the controller; the
  // topology's submaps and anchors tell a planner with its own global map when keyframes start and how a loop
  // correction moved them).
  HiTMap* map = nullptr;
  ControlFeedback last_control;
};

// A plan: waypoints in O for the controller, from the robot on (empty: none - the robot turns on the spot to
// look around), and what the planner is doing, for the logs.
struct Plan {
  std::vector<Vec2> waypoints_O;
  std::string mode;  // "backtrace", "explore", "goal", "none", ... (planner-specific, one word)
};

// Per-frame times of a planner's own work (milliseconds), beyond the shared HiTMap update.
struct PlannerTimes {
  double map_ms = 0.0;         // its own map's update (a global map, a costmap), including corrections
  double correction_ms = 0.0;  // of which re-fusing after a loop correction
  double plan_ms = 0.0;        // the decision and the path search
};

// An exploration planner: reach a goal in an unknown world (DESIGN 5.7). Created by name from the registry
// (Registry.h); step() once per frame, re-planning from scratch or keeping its own state as it likes. The
// shared controller follows the waypoints on the local map, cutting them where they would run into unknown
// space, so a planner may be optimistic about what it has not seen.
//
// To add one: derive, implement name() and step(), and register it in Registry.cpp (README "Adding a planner").
class ExplorationPlanner {
 public:
  virtual ~ExplorationPlanner() = default;
  virtual std::string name() const = 0;
  virtual Plan step(const PlannerInput& input) = 0;
  // Forgets everything (a new episode).
  virtual void clear() {}
  // Bytes of the representation the planner keeps beyond the shared HiTMap layers (a global map, a tree).
  virtual std::size_t memoryBytes() const { return 0; }
  // The last step's own times.
  virtual PlannerTimes lastTimes() const { return {}; }
  // A global map the planner plans on, for pictures (nullptr: it plans on HiTMap's layers).
  virtual const map::OccupancyGrid* globalMap() const { return nullptr; }
};

}  // namespace hitmap::planners
