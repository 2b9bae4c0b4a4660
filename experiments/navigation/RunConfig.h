#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/navigation/NavigationAgent.h"
#include "hitmap/sim/Episode.h"

namespace hitmap::navigation {

// Everything one navigation episode is configured by, apart from the planner (its keys live under
// "<planner>." in the same table) and the seed.
struct RunConfig {
  NavigationAgent::Params agent;
  sim::EpisodeParams episode;
};

// The paper's configurations (Table I), by profile name:
//   sim:  depth camera (5 m), 5 m window at 0.1 m, roadmap every 0.3 m, submaps every 5 m (the same as
//         test/support/NavigationConfig.h simAgentConfig());
//   real: 32-beam lidar (15 m), 15 m window at 0.2 m, roadmap every 0.8 m, submaps every 10 m, place recognition on.
// Both: the local area of DESIGN 5.5 (one hop, the submaps in the window, at most 12), obstacles inflated by the
// robot's radius plus half a cell and 2 cm
// (inflation grows from cell centres), the robot limits 0.26 m/s and 1.8 rad/s, 1500 frames at most.
// Throws hitmap::Error for another name.
RunConfig runProfile(const std::string& name);

// Binds the agent under map.* (HiTMap::Params) and controller.* (PurePursuitController::Params and the agent's
// look_around_rps), the episode under episode.* (frame_period_s, max_frames, goal_tolerance_m, stuck_window_s,
// stuck_radius_m, place_recognition, sensor, and the groups camera., lidar., robot., drift., recognizer.).
// The struct must outlive the table; applyTo() turns episode.sensor into the flag the episode takes.
class RunConfigBinding {
 public:
  RunConfigBinding(io::ParamTable& table, RunConfig& config);
  // Copies the choice-valued keys into config (call after the last change to the table).
  void applyTo(RunConfig& config) const;

 private:
  std::string sensor_;
};

// "ompl:RRT" -> "ompl_rrt": a planner name as a ParamTable group (lower case, [a-z0-9_]).
std::string plannerKeyPrefix(const std::string& planner);

}  // namespace hitmap::navigation
