#pragma once

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Path.h>
#include <ompl/base/Planner.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <limits>

#include "hitmap/common/Types.h"

namespace hitmap::planners {

// Times a planner's own solve() on one start/goal query, without ompl::tools::Benchmark's harness: Benchmark
// runs each solve under a termination-condition thread and a progress-sampling thread (0.1-1 ms a run), more
// than HiTMapBacktrace's whole solve, so its "time" column measures the harness for fast planners.
//
// One run(): a fresh ProblemDefinition (start, goal within goal_threshold_m, the objective below);
// planner.clear(); setProblemDefinition; setup() when the planner is not set up yet; the motion validator's
// counters reset. All of that is outside the timer, which holds only solve(ptc). ptc starts no thread:
//   first_solution: timedPlannerTerminationCondition(time_limit_s) (no interval: the clock is read when the
//                   planner asks) OR exactSolnPlannerTerminationCondition(pdef), joined with
//                   plannerOrTerminationCondition (`a + b` would mean solve(0.0)); the objective is path length
//                   with an infinite cost threshold, so isSatisfied() holds for any solution: PRM (which keeps
//                   growing its roadmap until its objective is satisfied), RRTstar and kin return at their first
//                   solution, RRT, RRTConnect and HiTMapBacktrace stop there anyway.
//   otherwise:      the time limit alone and path length with OMPL's default threshold (never satisfied): an
//                   optimising planner runs the whole time (the RRTstar path-length reference).
//
// Life cycle: stateless between runs apart from the planner it is given. A planner is set up on its first run,
// and set-up choices such as PRM's and RRTstar's objective come from that run's problem definition: give one
// planner runs with one Params only.
class SolveTiming {
 public:
  struct Params {
    double time_limit_s = 1.0;
    bool first_solution = true;  // stop at the first solution (false: run to the time limit)
  };
  struct Run {
    ompl::base::PlannerStatus status = ompl::base::PlannerStatus::UNKNOWN;
    bool exact = false;  // an exact solution (status EXACT_SOLUTION)
    double solve_ms = std::numeric_limits<double>::quiet_NaN();   // wall-clock time inside solve()
    double length_m = std::numeric_limits<double>::quiet_NaN();   // the exact solution's length
    std::uint64_t motion_checks = 0;  // checkMotion calls counted by the motion validator during solve()
    ompl::base::PathPtr path;         // the solution (exact or approximate; null if none)
  };

  // Throws hitmap::Error when si is null or time_limit_s is not finite and > 0.
  SolveTiming(ompl::base::SpaceInformationPtr si, Params params);

  // The planner must be on this SpaceInformation (throws hitmap::Error otherwise).
  Run run(ompl::base::Planner& planner, const Vec2& start_O, const Vec2& goal_O, double goal_threshold_m) const;

  // The objective run() puts in the problem definition.
  ompl::base::OptimizationObjectivePtr objective() const;
  const Params& params() const { return params_; }

 private:
  ompl::base::SpaceInformationPtr si_;
  Params params_;
};

}  // namespace hitmap::planners
