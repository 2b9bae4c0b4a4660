#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/frontier/FrontierDetector.h"
#include "hitmap/map/GlobalElevationMap.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/OccupancyGrid.h"
#include "hitmap/map/Traversability.h"
#include "hitmap/planners/ExplorationPlanner.h"

namespace hitmap::planners {

// The global map the baselines plan on (DESIGN 5.7: "the baselines other than hitmap plan on the
// GlobalElevationMap, as their originals plan on one global map"): every frame's cloud fused into a
// map::GlobalElevationMap, then traversability, inflation, an OccupancyGrid and wave-front frontiers over a
// square window that covers everything known, the robot and any points the caller names (the goal), plus a margin.
//
// Keyframes and corrections follow the shared HiTMap: a GEM submap starts whenever HiTMap starts one (same id,
// anchored where HiTMap anchors it), and after a loop correction every submap's observations are re-fused at
// the corrected anchors (GEM's cost, proportional to everything stored: the paper's point).
//
// The window only grows (in steps of grow_cells), so its buffers are reused between frames. The costmap is
// recomputed over the whole window every frame, as a global costmap is: its cost grows with the explored area.
// Uses the same traversability, inflation and frontier parameters as the local map, so a comparison isolates the
// representation.
class GlobalCostmap {
 public:
  struct Params {
    map::GlobalElevationMap::Params elevation;
    map::Traversability::Params traversability;
    map::Inflation::Params inflation;
    frontier::FrontierDetector::Params frontiers;
    double margin_m = 1.0;  // around what the window must cover
    int grow_cells = 32;    // the window's side grows in multiples of this
    bool follow_corrections = true;  // re-fuse after HiTMap's loop corrections
  };

  // The local map's parameters, at its resolution.
  static Params fromLocal(const LocalMapper::Params& local);

  explicit GlobalCostmap(const Params& params);

  // Fuses the frame (input.cloud_S at input.T_O_S) and recomputes the costmap; `cover_O`: points the window must
  // hold besides the known area and the robot (a goal, to plan towards it through unknown space). Throws
  // hitmap::Error without a cloud or a map in the input.
  void update(const PlannerInput& input, const std::vector<Vec2>& cover_O = {});

  const map::GlobalElevationMap& elevation() const { return elevation_; }
  const map::OccupancyGrid& occupancy() const { return occupancy_; }
  const frontier::FrontierResult& frontiers() const { return frontiers_; }
  // The robot's cell in the window at the last update.
  int robotIx() const { return robot_ix_; }
  int robotIy() const { return robot_iy_; }

  // Times of the last update: all of it, and the re-fusion after a correction within it.
  double lastUpdateMs() const { return update_ms_; }
  double lastCorrectionMs() const { return correction_ms_; }
  bool correctedLastUpdate() const { return corrected_; }

  std::size_t memoryBytes() const;

 private:
  Params params_;
  map::GlobalElevationMap elevation_;
  map::Traversability traversability_;
  map::Inflation inflation_;
  frontier::FrontierDetector detector_;
  map::OccupancyGrid occupancy_;
  frontier::FrontierResult frontiers_;
  map::WindowGrid window_;
  std::int64_t window_x0_ = 0, window_y0_ = 0;  // the window's lower-left cell
  std::vector<float> heights_, variances_;
  int robot_ix_ = 0, robot_iy_ = 0;
  double update_ms_ = 0.0, correction_ms_ = 0.0;
  bool corrected_ = false;
};

// What the baselines' step() starts with: makes `costmap` on the first frame from the shared local map's parameters
// (`configure`, when given, adjusts them), fuses the frame with the goal inside the window, and records the update's
// times in `times`. Throws hitmap::Error naming `planner` when the input has no map.
GlobalCostmap& updateGlobalCostmap(std::unique_ptr<GlobalCostmap>& costmap, const PlannerInput& input,
                                   const char* planner, PlannerTimes& times,
                                   const std::function<void(GlobalCostmap::Params&)>& configure = nullptr);

}  // namespace hitmap::planners
