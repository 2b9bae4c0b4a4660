#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GlobalCostmap.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/nbv/ViewGain.h"
#include "hitmap/planners/nbv/ViewTree.h"

namespace hitmap::planners {

// Autonomous Exploration Planner (Selin et al., "Efficient Autonomous Exploration Planning of Large-Scale 3-D
// Environments", RA-L 2019), in 2.5D on the planner's own GlobalCostmap (DESIGN 5.7 `aep`).
//
// Locally NBV: a tree rooted at the robot in known free space (map::FreeMask::Strict, as the nbv planner; ViewTree)
// with RRT* parent choice (the cheapest node within extension_m + 0.5 m whose edge is free), samples in a disc of
// sample_radius_m around the robot. A node's gain is the best yaw window of unknown area: ViewGain over
// azimuth_bins sectors, the best window of hfov; score(n) = score(parent) + gain * exp(-lambda * edge length).
// The tree grows to min_nodes, and on to max_nodes while the best score stays below zero_gain. Above it, the robot
// drives to the first node of the best branch (the rest seeds the next tree). Every evaluated node goes into a
// cache (one per cache_cell_m square, the latest wins) with its gain. When the local score stays below zero_gain,
// the cached nodes with gain above frontier_gain are the global frontiers: those reachable (Dijkstra, Strict) are
// re-evaluated on the current map (the cache decays as the map fills), and the robot takes the GridSearch path to
// the one maximising gain * exp(-global_lambda * distance) (mode "global"); with no frontier left, the best local
// branch is taken if it has any gain (the original would stop: "exploration complete"). When the goal is reachable in known free
// space (GridSearch A*, Strict) the planner heads for it (mode "goal").
//
// Where the 2.5D version differs from the paper: states (x, y, yaw), the gain is unknown area in a planar fan (no
// vertical cubature), no Gaussian-process gain estimate (every node is evaluated explicitly; the cache only serves
// the global step and is re-evaluated there instead of on a 5 s timer), no rewiring, the global path is grid A*
// instead of a second RRT*, and the robot's heading at a node follows the path (the node's best yaw is only
// recorded, our controller does not turn to it).
class AepPlanner : public ExplorationPlanner {
 public:
  struct Params {
    std::size_t seed = 1;
    int min_nodes = 15;            // AEP init_iterations
    int max_nodes = 60;            // AEP cutoff_iterations (30 in the paper's config)
    int max_samples = 4000;
    double extension_m = 1.0;
    double overshoot_m = 0.2;
    double sample_radius_m = 10.0;  // AEP max_sampling_radius
    double lambda = 0.75;          // AEP config
    // Gains in cells (0.1 m: the fan of 77 deg from 0.4 to 5 m holds about 1670): AEP's zero_gain 25 m^3 and
    // frontier threshold 16 m^3 are about 40 % and 27 % of its best single view; these are about 20 % and 12 %.
    double zero_gain = 350.0;
    double frontier_gain = 200.0;
    double global_lambda = 0.1;    // global frontier value = gain * exp(-global_lambda * path length)
    double cache_cell_m = 0.5;
    int max_reevaluations = 300;   // cached nodes re-evaluated per global step (nearest first)
    int azimuth_bins = 72;         // 5 deg sectors
    double range_m = 5.0;
    double min_range_m = 0.4;
    double hfov_deg = 77.0;
    double reach_tolerance_m = 0.25;
    int max_edge_frames = 40;      // re-plan after this many frames on one edge
    int max_global_frames = 400;   // ... on one global path
    double start_radius_m = 0.5;
    int stall_frames = 20;         // a path is given up when the robot stays within 0.3 m for this many frames
    int goal_check_frames = 5;     // goal reachability check period (frames) while a path is followed
  };

  struct CachedNode {
    Vec2 p_O = Vec2::Zero();
    double gain = 0.0;
    double yaw_rad = 0.0;
  };

  explicit AepPlanner(const Params& params);
  std::string name() const override { return "aep"; }
  Plan step(const PlannerInput& input) override;
  void clear() override;
  std::size_t memoryBytes() const override;
  PlannerTimes lastTimes() const override { return times_; }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

  // The decision on a given costmap (public for tests).
  Plan decide(const map::OccupancyGrid& map, const Pose2& T_O_B, const Vec2& goal_O, const ControlFeedback& last);
  const ViewTree& tree() const { return tree_; }
  std::vector<CachedNode> cache() const;
  // The AEP gain of a view from p_O: the best hfov window of unknown area, and its yaw.
  BestYaw gainAt(const map::OccupancyGrid& map, const Vec2& p_O);

 private:
  Plan replan(const map::OccupancyGrid& map, const Vec2& robot);
  TreeGrowth growth() const {
    return {params_.min_nodes, params_.max_nodes, params_.max_samples, params_.zero_gain, params_.sample_radius_m,
            params_.extension_m};
  }
  Plan global(const map::OccupancyGrid& map, const Vec2& robot);
  std::pair<std::int64_t, std::int64_t> cacheKey(const Vec2& p) const;
  void cacheNode(const Vec2& p, const BestYaw& g);

  Params params_;
  ViewGainParams view_;
  int window_ = 1;
  Rng rng_;
  std::unique_ptr<GlobalCostmap> costmap_;
  GridSearch search_;
  ViewTree tree_;
  std::vector<double> sectors_;
  std::vector<int> near_;
  std::map<std::pair<std::int64_t, std::int64_t>, CachedNode> cache_;
  std::vector<Vec2> kept_;
  std::vector<Vec2> path_;
  std::string path_mode_;
  std::pair<std::int64_t, std::int64_t> global_key_{0, 0};  // the cached node a global path goes to
  int path_frames_ = 0;
  GoalCheck goal_check_;
  MotionWatch watch_;
  PlannerTimes times_;
};

void bindParams(io::ParamTable& table, const std::string& prefix, AepPlanner::Params& p);

}  // namespace hitmap::planners
