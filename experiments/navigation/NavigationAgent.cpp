#include "hitmap/navigation/NavigationAgent.h"

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"

namespace hitmap::navigation {

NavigationAgent::NavigationAgent(const Params& params, std::unique_ptr<planners::ExplorationPlanner> planner)
    : params_(params),
      map_(std::make_unique<HiTMap>(params.map)),
      planner_(std::move(planner)),
      controller_(params.controller) {
  if (!planner_) throw Error("NavigationAgent: no planner");
}

sim::AgentCommand NavigationAgent::step(const sim::AgentInput& in) {
  std::optional<LoopCandidate> candidate;
  if (in.loop_candidate) candidate = LoopCandidate{in.loop_candidate->submap_id, in.loop_candidate->T_K_B};
  map_->update(*in.cloud_S, in.T_O_S, in.T_O_B, in.base_z_O, candidate);

  const Timer t;
  planners::PlannerInput pin;
  pin.frame = in.frame;
  pin.T_O_B = in.T_O_B;
  pin.goal_O = in.goal_O;
  pin.map = map_.get();
  plan_ = planner_->step(pin);
  planning_ms_ = t.elapsedMs();

  sim::AgentCommand cmd;
  if (plan_.waypoints_O.empty()) {
    cmd.w_rps = params_.look_around_rps;
    return cmd;
  }
  const auto c = controller_.compute(in.T_O_B, plan_.waypoints_O, map_->occupancy());
  cmd.v_mps = c.v_mps;
  cmd.w_rps = c.w_rps;
  return cmd;
}

}  // namespace hitmap::navigation
