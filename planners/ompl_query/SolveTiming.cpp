#include "hitmap/planners/ompl_query/SolveTiming.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include <cmath>
#include <memory>
#include <utility>

#include "hitmap/common/Error.h"
#include "hitmap/common/Timer.h"
#include "hitmap/state_spaces/LocalMapSpace.h"

namespace hitmap::planners {

namespace ob = ompl::base;

SolveTiming::SolveTiming(ob::SpaceInformationPtr si, Params params) : si_(std::move(si)), params_(params) {
  if (!si_) throw Error("SolveTiming: no SpaceInformation");
  if (!(params_.time_limit_s > 0.0) || !std::isfinite(params_.time_limit_s))
    throw Error("SolveTiming: time_limit_s must be finite and > 0, got " + formatNumber(params_.time_limit_s));
}

ob::OptimizationObjectivePtr SolveTiming::objective() const {
  auto o = std::make_shared<ob::PathLengthOptimizationObjective>(si_);
  // isSatisfied(c) is c < threshold: with +inf every finite cost, so every solution, satisfies it.
  if (params_.first_solution) o->setCostThreshold(o->infiniteCost());
  return o;
}

SolveTiming::Run SolveTiming::run(ob::Planner& planner, const Vec2& start_O, const Vec2& goal_O,
                                  double goal_threshold_m) const {
  if (planner.getSpaceInformation() != si_)
    throw Error("SolveTiming: planner " + planner.getName() + " is on another SpaceInformation");
  auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
  ob::ScopedState<> s(si_->getStateSpace()), g(si_->getStateSpace());
  state_spaces::setPosition(s.get(), start_O);
  state_spaces::setPosition(g.get(), goal_O);
  pdef->setStartAndGoalStates(s, g, goal_threshold_m);
  pdef->setOptimizationObjective(objective());
  planner.clear();
  planner.setProblemDefinition(pdef);
  if (!planner.isSetup()) planner.setup();
  const ob::MotionValidatorPtr& mv = si_->getMotionValidator();
  mv->resetMotionCounter();

  const ob::PlannerTerminationCondition ptc =
      params_.first_solution
          ? ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(params_.time_limit_s),
                                              ob::exactSolnPlannerTerminationCondition(pdef))
          : ob::timedPlannerTerminationCondition(params_.time_limit_s);
  Run r;
  const Timer timer;
  r.status = planner.solve(ptc);
  r.solve_ms = timer.elapsedMs();

  r.motion_checks = mv->getValidMotionCount() + mv->getInvalidMotionCount();
  r.exact = r.status == ob::PlannerStatus::EXACT_SOLUTION;
  if (pdef->hasSolution()) r.path = pdef->getSolutionPath();
  if (r.exact && r.path) r.length_m = r.path->length();
  return r;
}

}  // namespace hitmap::planners
