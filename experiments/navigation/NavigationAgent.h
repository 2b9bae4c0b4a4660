#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/controller/LocalController.h"
#include "hitmap/planners/controller/PurePursuitController.h"
#include "hitmap/planners/controller/TrajectoryRolloutController.h"
#include "hitmap/sim/Episode.h"

namespace hitmap::navigation {

// The robot's software for an episode (DESIGN 3): HiTMap's representation, an exploration planner and the
// shared local controller (controller_type) behind sim::Agent. Each frame: update the map, ask the planner, follow its
// waypoints; with no plan, turn on the spot to look around.
//
// Lives above planners and sim (module `navigation`, cmake/layers.txt): it is the one place where the robot's
// side meets the simulator's interface.
class NavigationAgent : public sim::Agent {
 public:
  struct Params {
    // The robot assumes the ground it starts on (the camera's blind zone, 0.4 m) known, so that the cautious
    // controller (its disc never over unknown cells) can move off the start.
    HiTMap::Params map = [] {
      HiTMap::Params m;
      m.mapper.initial_ground_radius_m = 0.5;
      m.mapper.footprint_ground_radius_m = 0.2;  // the robot's disc (DESIGN 5.2)
      return m;
    }();
    // The local controller: "pure_pursuit" (PurePursuitController, the default) or "rollout"
    // (TrajectoryRolloutController, the TrajectoryPlannerROS-style sampler; it judges its rollouts with
    // `controller`'s limits and unseen-space rules).
    std::string controller_type = "pure_pursuit";
    planners::PurePursuitController::Params controller;
    planners::TrajectoryRolloutController::Params rollout;
    double look_around_rps = 0.9;  // turn rate when the planner has nothing
    // The goal is given in the world, which is submap 0's frame: on, it moves with submap 0's anchor when a loop
    // correction moves that anchor in O; off, it stays where the odometry frame put it at the start. Off by
    // default: in the drifted campus patrol (experiments/paper_campus.yaml) on ended stuck 6.5 m from the goal
    // (the corrections moved submap 0 further than the drift had), off reached it (issue 6 notes).
    bool goal_follows_corrections = false;
  };

  NavigationAgent(const Params& params, std::unique_ptr<planners::ExplorationPlanner> planner);

  sim::AgentCommand step(const sim::AgentInput& input) override;
  int currentSubmap() const override { return map_->currentSubmap(); }
  bool startedSubmap() const override { return map_->lastFrame().new_submap; }
  std::vector<int> retiredSubmaps() const override { return map_->retiredThisFrame(); }

  HiTMap& map() { return *map_; }
  const HiTMap& map() const { return *map_; }
  const planners::Plan& lastPlan() const { return plan_; }
  double planningMs() const { return planning_ms_; }  // the last step's planner time
  planners::LocalController::Status lastControl() const { return control_; }

 private:
  Params params_;
  std::unique_ptr<HiTMap> map_;
  std::unique_ptr<planners::ExplorationPlanner> planner_;
  std::unique_ptr<planners::LocalController> controller_;
  planners::Plan plan_;
  double planning_ms_ = 0.0;
  planners::LocalController::Status control_ = planners::LocalController::Status::NoPath;
  planners::ControlFeedback feedback_;
  std::optional<Pose2> first_anchor_O_;  // submap 0's anchor in O when it was made
};

}  // namespace hitmap::navigation
