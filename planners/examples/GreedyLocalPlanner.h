#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GridSearch.h"

namespace hitmap::planners {

// The example of README "Adding a planner": a memoryless local planner in one class. Each frame it searches the
// local map only (HiTMap's rolling window, unknown cells counted as free) and drives to the reachable cell that
// minimises  distance from the robot * path_weight + straight-line distance to the goal  - the goal itself when
// it lies in the window and is reachable. No roadmap, no topology: it shows what HiTMap's memory adds (it gets
// caught in the bug trap, as a bug algorithm without its wall-following would).
class GreedyLocalPlanner : public ExplorationPlanner {
 public:
  struct Params {
    double path_weight = 0.3;     // the cost of one metre of path, against one metre nearer the goal
    double start_radius_m = 0.5;  // a start cell this near when the robot's own cell is not free
  };

  explicit GreedyLocalPlanner(const Params& params);  // throws hitmap::Error naming a bad field
  std::string name() const override { return "example_greedy"; }
  Plan step(const PlannerInput& input) override;

 private:
  Params params_;
  GridSearch search_;  // its buffers are reused frame to frame
};

// The parameter keys (`--set example_greedy.path_weight=0.5`), bound by the registry's ParamsFactory.
void bindParams(io::ParamTable& table, const std::string& prefix, GreedyLocalPlanner::Params& p);

}  // namespace hitmap::planners
