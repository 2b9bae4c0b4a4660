#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GlobalCostmap.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/nbv/ViewGain.h"
#include "hitmap/planners/nbv/ViewTree.h"

namespace hitmap::planners {

// Receding-horizon next-best-view exploration (Bircher et al., "Receding Horizon 'Next-Best-View' Planner for 3D
// Exploration", ICRA 2016), in 2.5D on the planner's own GlobalCostmap (DESIGN 5.7 `nbv`).
//
// Each planning step grows an RRT rooted at the robot in known free space (map::FreeMask::Strict; an edge of at
// most extension_m, checked with map::segmentIsFree including overshoot_m past its end): samples uniform in a disc
// of sample_radius_m around the root, parent = the nearest node. A node's gain is the unknown area a view from it
// along its edge would see (ViewGain: range, horizontal FOV, occlusion by obstacle cells); its score is
// score(parent) + gain * exp(-lambda * path length from the root). The tree grows to at least min_nodes nodes,
// and on until some score exceeds zero_gain or max_nodes / max_samples is reached. The first edge of the best
// branch is executed (the robot drives to its end, or until the controller reports Reached or Blocked, or
// max_edge_frames pass); the rest of the branch is re-inserted into the next tree (nearest node, steered,
// re-checked, gains recomputed on the current map). No gain: back to the previous root (NBVP's history), else an
// empty plan (the robot turns on the spot). When the goal is reachable in known free space (GridSearch A*,
// Strict) the planner heads for it (mode "goal").
//
// Where the 2.5D version differs from the paper: states (x, y, yaw) with the yaw along the edge (NBVP samples it
// at random; our controller drives facing along the path), the gain counts unknown cells of the 2.5D grid in a
// planar fan instead of voxels in a frustum, the sample disc is sample_radius_m around the root instead of the
// exploration box's diagonal, and exploration never "shuts down": it waits (turning) for new gain instead.
class NbvPlanner : public ExplorationPlanner {
 public:
  struct Params {
    std::size_t seed = 1;          // the planner's own Rng
    int min_nodes = 15;            // NBVP initial_iterations
    int max_nodes = 200;           // NBVP cutoff_iterations
    int max_samples = 4000;        // sampling attempts per step
    double extension_m = 1.0;      // NBVP extension_range
    double overshoot_m = 0.2;      // an edge is checked this far past its end
    double sample_radius_m = 6.0;
    double lambda = 0.5;           // NBVP degressive_coeff (flat demo)
    double zero_gain = 5.0;        // cells: a score above this is a gain found
    double range_m = 5.0;          // the depth camera (DESIGN 5.2)
    double min_range_m = 0.4;
    double hfov_deg = 77.0;
    double reach_tolerance_m = 0.25;  // the edge's end counts as reached this near
    int max_edge_frames = 40;      // re-plan after this many frames on one edge
    double start_radius_m = 0.5;   // how far the root's free cell may be from the robot
    int stall_frames = 20;         // a path is given up when the robot stays within 0.3 m for this many frames
    int goal_check_frames = 5;     // goal reachability check period (frames) while a path is followed
    std::size_t history = 50;      // previous roots kept for going back
  };

  explicit NbvPlanner(const Params& params);
  std::string name() const override { return "nbv"; }
  Plan step(const PlannerInput& input) override;
  void clear() override;
  std::size_t memoryBytes() const override;
  PlannerTimes lastTimes() const override { return times_; }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

  // The decision on a given costmap (step() after its costmap update; public for tests).
  Plan decide(const map::OccupancyGrid& map, const Pose2& T_O_B, const Vec2& goal_O, const ControlFeedback& last);
  // The tree of the last re-plan.
  const ViewTree& tree() const { return tree_; }
  const ViewGainParams& viewParams() const { return view_; }

 private:
  Plan replan(const map::OccupancyGrid& map, const Vec2& robot);
  TreeGrowth growth() const {
    return {params_.min_nodes, params_.max_nodes, params_.max_samples, params_.zero_gain, params_.sample_radius_m,
            params_.extension_m};
  }

  Params params_;
  ViewGainParams view_;
  Rng rng_;
  std::unique_ptr<GlobalCostmap> costmap_;
  GridSearch search_;
  ViewTree tree_;
  std::vector<Vec2> kept_;      // the best branch's remainder, to seed the next tree
  std::vector<Vec2> history_;   // previous roots
  std::vector<Vec2> path_;      // what is being executed (an edge, or the way back), empty: nothing
  std::string target_mode_;
  int edge_frames_ = 0;
  GoalCheck goal_check_;
  MotionWatch watch_;
  PlannerTimes times_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, NbvPlanner::Params& p);

// The view parameters of a planner's range / min range / hfov (degrees).
ViewGainParams viewGainParams(double range_m, double min_range_m, double hfov_deg);

}  // namespace hitmap::planners
