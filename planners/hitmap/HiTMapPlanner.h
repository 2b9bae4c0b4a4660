#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// HiTMap's two planning modes (the paper's III.F, DESIGN 5.7), on the local-area graph:
// - backtrace: when a node the robot can reach lies within goal_radius_m of the goal, A* to it, then the goal;
// - explore: otherwise the reachable frontier node F minimising U(F) = W_d * dist(F, goal) + W_l * dist(F_last, F)
//   (F_last: the frontier chosen last; the W_l term is 0 before the first), and A* to it.
// The robot's node is the nearest node it reaches in a straight line on the local map. Frontier nodes nearer
// than min_frontier_distance_m are skipped. No node or no frontier reachable: an empty plan (the robot turns
// on the spot).
// Where it differs from the paper: the A* runs over the merged local area (current submap and its neighbours
// within the local area's hops) rather than over the topology first and the local area second; with hops large
// enough to hold the explored submaps the two give the same path.
class HiTMapPlanner : public ExplorationPlanner {
 public:
  struct Params {
    double w_d = 0.8;              // paper
    double w_l = 0.2;              // paper
    double goal_radius_m = 0.45;   // a node this close to the goal makes it known (about one lattice diagonal)
    double start_radius_m = 0.6;   // how far the robot's node may be
    // Frontier nodes nearer than this are not candidates: the cells around and under the robot stay unknown to a
    // forward camera that sees nothing nearer than 0.4 m, so a frontier there never clears by going to it.
    double min_frontier_distance_m = 1.0;
    // A frontier the robot cannot get to - the controller blocked for blocked_frames frames in a row, or it stopped
    // where the plan was cut at hidden space - is given up: no frontier node within give_up_radius_m of it is
    // chosen again in this episode.
    int blocked_frames = 6;
    double give_up_radius_m = 0.6;
  };

  explicit HiTMapPlanner(const Params& params);
  std::string name() const override { return "hitmap"; }
  Plan step(const PlannerInput& input) override;
  void clear() override {
    last_frontier_.reset();
    given_up_.clear();
    blocked_ = 0;
  }
  const std::vector<Vec2>& givenUp() const { return given_up_; }

 private:
  Params params_;
  std::optional<Vec2> last_frontier_;
  std::vector<Vec2> given_up_;
  int blocked_ = 0;
};

void bindParams(io::ParamTable& table, const std::string& prefix, HiTMapPlanner::Params& p);

}  // namespace hitmap::planners
