#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// The walls the robot has seen, on a coarse grid, for HiTMapPlanner's goal_distance = known_walls (issue 5): the
// frontier utility's dist(F, goal) becomes the shortest 8-connected path from the goal to F in which the coarse
// cells holding seen obstacles are blocked and everything else - unknown space included - is free. In the bug
// trap the Euclidean distance ranks the U's inner corners first although a wall the robot has seen lies between
// them and the goal.
//
// A coarse cell (cell_m, in the odometry frame O, cell (cx, cy) covering [cx * cell_m, (cx + 1) * cell_m) ...) is
// blocked when a frame's local map holds at least ceil(min_fraction * cell_m / resolution) NonTraversable cells in
// it (their centres): a wall seen face-on is a line of cells one or two cells thick, not most of the coarse cell.
// It is unblocked when a frame sees the whole coarse cell without any NonTraversable cell and at least half of it
// Traversable (noise, a wall that odometry drift moved). Diagonal steps may not cut the corner of a blocked cell,
// so a diagonal wall seen as a staircase of coarse cells stays closed. Coarse cells of 0.25-0.5 m keep a 1 m door
// open: at most one partly-walled coarse cell at each jamb is blocked.
//
// Approximations: 8-connected path lengths exceed the Euclidean length in open space by up to 8.2% (at 22.5
// degrees) and a path hugs blocked cells at cell resolution; the memory is kept in the odometry frame the planner
// gets, so with odometry drift (profile real) a wall seen long ago sits where the drifted odometry put it (loop
// corrections do not move it) - accepted, since it only ranks frontiers and the robot drives on the local map.
//
// Memory: a hash set of the blocked coarse cells (sparse: it grows with the walls seen, not the area) and the
// explored box; the search (one float and one byte per coarse cell of the box, and its heap) is kept from frame to
// frame - continued while the blocked cells and the goal stay - and counted in memoryBytes().
//
// Life cycle: built from Params; update() once per frame with the shared local map; goalDistances() any number of
// times; clear() for a new episode.
class ObstacleMemory {
 public:
  struct Params {
    double cell_m = 0.3;         // coarse cell side
    double min_fraction = 0.5;   // of the cell side a line of NonTraversable cells must cover to block it
    double margin_m = 3.0;       // the search box: the explored area, the goal and the points, plus this margin
  };

  explicit ObstacleMemory(const Params& params);

  // Records the NonTraversable cells of the local map (classes in window order).
  void update(const map::OccupancyGrid& map);
  // out[i]: the length from goal_O to points_O[i] - from each to its coarse cell centre, plus the shortest
  // 8-connected path between the centres through unblocked cells within the search box (a blocked cell holding
  // the goal or a point is entered or left only as the path's end). Infinity where no such path exists.
  void goalDistances(const Vec2& goal_O, const std::vector<Vec2>& points_O, std::vector<double>& out);

  bool isBlocked(const Vec2& p_O) const;
  std::size_t blockedCount() const { return blocked_.size(); }
  // Counts the changes to the blocked set.
  std::uint64_t version() const { return version_; }
  std::size_t memoryBytes() const;
  void clear();
  const Params& params() const { return params_; }

 private:
  std::pair<int, int> cellOf(const Vec2& p_O) const;
  Vec2 cellCenter(int cx, int cy) const { return Vec2((cx + 0.5) * params_.cell_m, (cy + 0.5) * params_.cell_m); }
  static std::int64_t key(int cx, int cy) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32 |
                                     static_cast<std::uint32_t>(cy));
  }

  Params params_;
  std::unordered_set<std::int64_t> blocked_;
  std::uint64_t version_ = 0;
  bool explored_ = false;
  int min_cx_ = 0, min_cy_ = 0, max_cx_ = 0, max_cy_ = 0;  // coarse cells any local map covered
  // Scratch, reused: per-frame counts in update(), the search's costs, flags and heap in goalDistances().
  std::vector<std::uint16_t> obstacles_, traversable_, total_;
  std::vector<float> cost_;
  std::vector<std::uint8_t> flags_;
  std::vector<std::pair<float, int>> heap_;
  std::vector<std::size_t> targets_;            // the last call's point cells (flagged kTarget)
  std::vector<std::pair<int, int>> cells_;
  // The search kept from the last call: valid for this blocked set (version), goal cell and box.
  bool search_valid_ = false;
  std::uint64_t search_version_ = 0;
  std::pair<int, int> search_goal_{0, 0};
  int bx0_ = 0, by0_ = 0, bx1_ = 0, by1_ = 0;
};

}  // namespace hitmap::planners
