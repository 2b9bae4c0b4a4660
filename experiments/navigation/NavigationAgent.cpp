#include "hitmap/navigation/NavigationAgent.h"

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::navigation {

namespace {

std::unique_ptr<planners::LocalController> makeController(const NavigationAgent::Params& p) {
  if (p.controller_type == "pure_pursuit") return std::make_unique<planners::PurePursuitController>(p.controller);
  if (p.controller_type == "rollout")
    return std::make_unique<planners::TrajectoryRolloutController>(p.controller, p.rollout);
  throw Error("NavigationAgent: controller.type '" + p.controller_type +
              "' is not a controller (pure_pursuit, rollout)");
}

}  // namespace

NavigationAgent::NavigationAgent(const Params& params, std::unique_ptr<planners::ExplorationPlanner> planner)
    : params_(params),
      map_(std::make_unique<HiTMap>(params.map)),
      planner_(std::move(planner)),
      controller_(makeController(params)) {
  if (!planner_) throw Error("NavigationAgent: no planner");
}

sim::AgentCommand NavigationAgent::step(const sim::AgentInput& in) {
  std::optional<LoopCandidate> candidate;
  if (in.loop_candidate) candidate = LoopCandidate{in.loop_candidate->submap_id, in.loop_candidate->T_K_B};
  map_->update(*in.cloud_S, in.T_O_S, in.T_O_B, in.base_z_O, candidate);

  const Timer t;
  planners::PlannerInput pin;
  pin.frame = in.frame;
  pin.time_s = in.time_s;
  pin.T_O_B = in.T_O_B;
  pin.goal_O = in.goal_O;
  if (params_.goal_follows_corrections && map_->topology().submapCount() > 0) {
    const Pose2 now = map_->topology().anchorInOdometry(0);
    if (!first_anchor_O_) first_anchor_O_ = now;
    pin.goal_O = now * (first_anchor_O_->inverse() * in.goal_O);
  }
  pin.cloud_S = in.cloud_S;
  pin.T_O_S = in.T_O_S;
  pin.base_z_O = in.base_z_O;
  pin.map = map_.get();
  pin.last_control = feedback_;
  plan_ = planner_->step(pin);
  planning_ms_ = t.elapsedMs();

  sim::AgentCommand cmd;
  control_ = planners::LocalController::Status::NoPath;
  feedback_ = planners::ControlFeedback{};
  if (plan_.waypoints_O.empty()) {
    cmd.w_rps = params_.look_around_rps;
    return cmd;
  }
  const auto c = controller_->compute(in.T_O_B, plan_.waypoints_O, map_->occupancy());
  control_ = c.status;
  using S = planners::LocalController::Status;
  feedback_.status = c.status == S::Following ? planners::ControlFeedback::Status::Following
                     : c.status == S::Reached ? planners::ControlFeedback::Status::Reached
                     : c.status == S::Blocked ? planners::ControlFeedback::Status::Blocked
                                              : planners::ControlFeedback::Status::None;
  feedback_.cut = c.cut;
  feedback_.cut_at_O = c.cut_at_O;
  cmd.v_mps = c.v_mps;
  cmd.w_rps = c.w_rps;
  return cmd;
}

}  // namespace hitmap::navigation
