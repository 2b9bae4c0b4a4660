#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/ExplorationPlanner.h"
#include "hitmap/planners/common/GlobalCostmap.h"
#include "hitmap/planners/common/GridSearch.h"
#include "hitmap/planners/common/PathShaping.h"

namespace hitmap::planners {

// Nearest-frontier exploration in the style of explore_lite (J. Horner, m-explore, 2016), then the goal once it is
// known; on its own GlobalCostmap (DESIGN 5.7).
//
// Each step: update the costmap; Dijkstra from the robot over known free cells (FreeMask::Strict). When the goal's
// cell is reached by it (a path through known free space exists), go to the goal: mode "goal". Otherwise pick the
// frontier cluster of least cost = potential_scale * distance - gain_scale * size (distance: the Dijkstra distance
// to the cluster's nearest reachable cell, in m; size: its cells * resolution, in m, as explore_lite's), and follow
// the path to that nearest cell: mode "explore". A frontier target is blacklisted (its cells within
// blacklist_radius_m stop being candidates) when the robot's path distance to it has not shrunk for
// progress_timeout_s, or when the controller stopped near it (Reached at the end of a plan cut at unknown space, or
// Blocked, within near_target_m): going there did not clear it. Whatever the target, the robot standing within
// stand_radius_m of one point for progress_timeout_s blacklists the target it has then: two targets the choice
// alternates between each reset the other's progress (the robot turned from one to the other on a plateau's edge in
// `slopes` layout 1 until the episode ended `stuck`).
//
// Where it differs from explore_lite:
// - frontier cells are the free cells next to unknown ones (the costmap's wave-front detector), not the unknown
//   cells next to free ones; the goal is the cluster's nearest reachable cell, not its centroid (which may lie in
//   unreachable space, a known explore_lite weakness), and distance is the path distance, not the Euclidean one
//   (explore_lite's quirk of multiplying a distance already in metres by the resolution is not reproduced);
// - cells nearer than min_frontier_distance_m are not candidates: the camera never sees the cells around and under
//   the robot (its 0.4 m minimum range), so such a frontier never clears by going to it;
// - it plans every frame (explore_lite: 0.33 Hz to move_base), and blacklisting also reads the shared controller's
//   feedback (explore_lite: move_base aborting);
// - when every frontier is blacklisted it forgets the blacklist and tries again (explore_lite stops: "done").
//   No frontier at all: an empty plan, mode "none" (the robot turns on the spot);
// - like gem_costmap, the search runs first on the costmap with obstacles grown by clearance_cells (instead of
//   move_base's inflation cost), and the shared CornerRecovery holds the first leg after the controller is Blocked;
//   BlockedSpots block where the controller stopped a plan at the robot (the local map showing no room where the
//   global one does);
// - a goal inside an inflated margin counts as reached through the nearest free cell within goal_radius_m (then
//   straight on: the controller goes as far as the local map allows).
class FrontierPlanner : public ExplorationPlanner {
 public:
  struct Params {
    double potential_scale = 3.0;       // explore_lite default
    double gain_scale = 1.0;            // explore_lite default
    double min_frontier_size_m = 0.5;   // explore_lite default: smaller clusters (cells * resolution) are skipped
    double progress_timeout_s = 30.0;   // explore_lite default; inf: never blacklist for lack of progress
    double blacklist_radius_m = 0.5;    // explore_lite: 5 cells (of a 0.1 m grid)
    double near_target_m = 1.0;         // the controller stopping this near the target blacklists it
    double stand_radius_m = 0.5;  // standing this near one point for progress_timeout_s blacklists the target (0: off)
    double min_frontier_distance_m = 1.0;  // frontier cells nearer (path distance) are not candidates
    double start_radius_m = 1.0;        // start cell this near when the robot's own cell is not known free
    double margin_m = 1.0;              // costmap window margin
    int grow_cells = 32;                // the costmap window grows in steps of this
    bool follow_corrections = true;     // re-fuse the global map after HiTMap's loop corrections
    int clearance_cells = 1;            // cells a path keeps off the inflated obstacles when it can (0: none)
    double goal_radius_m = 0.3;         // a goal cell this near when the goal's own cell is not free
    BlockedSpots::Params blocked;       // where the controller stopped the plan at the robot
  };

  // The chosen frontier target.
  struct Choice {
    int cluster = -1;         // index in FrontierResult::clusters; -1: none
    std::uint32_t cell = 0;   // window index of the cluster's nearest candidate cell
    double distance_m = 0.0;  // path distance to it
    double size_m = 0.0;      // candidate cells * resolution
    double cost = 0.0;
  };

  // Throws hitmap::Error naming the first invalid field.
  explicit FrontierPlanner(const Params& params);

  std::string name() const override { return "frontier"; }
  Plan step(const PlannerInput& input) override;
  void clear() override;
  std::size_t memoryBytes() const override;
  PlannerTimes lastTimes() const override { return times_; }
  const map::OccupancyGrid* globalMap() const override { return costmap_ ? &costmap_->occupancy() : nullptr; }

  const std::vector<Vec2>& blacklist() const { return blacklist_; }
  const BlockedSpots& blockedSpots() const { return spots_; }

  // The decision rule: the least-cost frontier cluster of `frontiers` on `map`, given the path distances `dist_m`
  // (window order, infinity where unreachable; GridSearch::distanceField) and the blacklisted points.
  // A cluster's candidate cells are its reachable cells at least min_frontier_distance_m away and farther than
  // blacklist_radius_m from every blacklisted point; clusters with fewer than min_frontier_size_m of them are
  // skipped. Ties: the first cluster.
  static Choice chooseFrontier(const map::OccupancyGrid& map, const frontier::FrontierResult& frontiers,
                               const std::vector<float>& dist_m, const std::vector<Vec2>& blacklist,
                               const Params& params);

 private:
  // The decision after the costmap's update: the plan (without the corner recovery).
  Plan decide(const PlannerInput& input);

  Params params_;
  std::unique_ptr<GlobalCostmap> costmap_;
  map::OccupancyGrid clear_;  // the costmap kept clear of obstacles (keepClearOfObstacles)
  CornerRecovery recovery_;
  BlockedSpots spots_;
  GridSearch search_;
  PlannerTimes times_;
  std::vector<Vec2> blacklist_;
  std::optional<Vec2> target_;  // the frontier target of the last step
  double best_distance_m_ = 0.0;   // the least path distance to it so far
  double last_progress_s_ = 0.0;   // when that distance last shrank (or the target changed)
  std::optional<Vec2> stand_at_;   // where the robot has stood since stand_since_s_ (within stand_radius_m)
  double stand_since_s_ = 0.0;
};

void bindParams(io::ParamTable& table, const std::string& prefix, FrontierPlanner::Params& p);

}  // namespace hitmap::planners
