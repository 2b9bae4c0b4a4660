#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/planners/common/GlobalCostmap.h"

namespace hitmap::planners {

// The OMPL geometric planners the factory knows, by their OMPL class names (RRT, RRTConnect, RRTstar, PRM, ...).
std::vector<std::string> omplPlannerNames();
// A new planner of that class on si. Throws hitmap::Error naming the unknown planner and listing the known ones.
ompl::base::PlannerPtr makeOmplPlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si);

// Makes the SpaceInformation's sampling reproducible from a seed: the state sampler (uniform over the bounds,
// OMPL's RealVectorStateSampler) and the valid-state sampler (OMPL's UniformValidStateSampler over that state
// sampler: rejection sampling, so uniform over the valid area, as TraversableStateSampler is) draw from
// ompl::RNGs with local seeds derived from `seed` in allocation order. What stays outside: each planner's own
// ompl::RNG (RRT's goal bias, PRM's and KPIECE's choices), which OMPL seeds from its process-wide sequence
// (reproducible only when ompl::RNG::setSeed ran before the first OMPL object), and the wall-clock time limit,
// which decides how many iterations an anytime planner (RRTstar, PRMstar, BITstar) makes.
void seedSamplers(const ompl::base::SpaceInformationPtr& si, std::uint64_t seed);

// `ompl:<Name>` (DESIGN 5.7): re-planning every frame with an OMPL geometric planner on the baselines' global
// map, optimistic about unknown space (the controller cuts a plan where it enters unknown cells).
// Each step: the planner's own GlobalCostmap is updated (covering the goal), a SpaceInformation is built over a
// copy of its OccupancyGrid (makeLocalMapSpaceInformation, optimistic), a fresh planner of the named class
// runs from the robot to the goal for plan_time_s, and its path, shortened greedily by line of sight (the
// motion validator), becomes the waypoints. A robot or goal on a cell that is not free moves to the nearest
// free cell within start_radius_m / goal_radius_m. An approximate solution is followed too (mode
// "approximate"): it ends where the planner got nearest to the goal.
//
// Reproducibility: samplers are seeded per step from (seed, frame) (seedSamplers); see there for what is not.
//
// Life cycle: built by the registry's factory with a planner name checked at construction; the costmap is
// made on the first step from the shared local map's parameters; clear() drops it.
class OmplReplanner : public ExplorationPlanner {
 public:
  struct Params {
    double plan_time_s = 0.05;   // per frame
    std::size_t seed = 1;        // samplers' seed, derived per frame
    double start_radius_m = 0.5; // how far the robot's start cell may move to a free one
    double goal_radius_m = 0.5;
    std::string checker = "grid";  // grid | fcl (state_spaces::checkerFromName)
    bool simplify = true;          // greedy line-of-sight shortening
  };

  // Throws hitmap::Error for an unknown planner name (listing the known ones) or bad parameters.
  OmplReplanner(const std::string& planner, const Params& params);

  std::string name() const override { return "ompl:" + planner_; }
  Plan step(const PlannerInput& input) override;
  void clear() override { costmap_.reset(); }
  std::size_t memoryBytes() const override { return costmap_ ? costmap_->memoryBytes() : 0; }
  PlannerTimes lastTimes() const override { return times_; }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

  // The last step's OMPL status as text ("Exact solution", ...; empty before one ran).
  const std::string& lastStatus() const { return status_; }

 private:
  std::string planner_;
  Params params_;
  std::unique_ptr<GlobalCostmap> costmap_;
  PlannerTimes times_;
  std::string status_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, OmplReplanner::Params& p);

// The registry's factory of "ompl:<planner>" (the name without the prefix); throws for an unknown planner.
std::unique_ptr<PlannerFactory> omplReplannerFactory(const std::string& planner);

}  // namespace hitmap::planners
