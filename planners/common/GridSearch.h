#pragma once

#include <cstdint>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/OccupancyGrid.h"

namespace hitmap::planners {

// Shortest paths on an OccupancyGrid's cells (the baselines' global costmap, or any local map): 8-connected
// over the cells free in `mask`, a diagonal step only when both cells beside it are free too (no corner
// cutting), step costs 1 and sqrt(2) cells. The start is the cell holding `start_O`, or when that cell is not
// free the nearest free cell within start_radius_m (a robot inside an inflated margin, or in the camera's
// blind zone, must still plan). Paths are cell centres from the start on, shortened where a straight segment
// is free in the mask (map::segmentIsFree), and begin with start_O itself.
//
// Life cycle: a value holding reusable buffers; each call is independent. Not thread-safe.
class GridSearch {
 public:
  // A* to the cell holding goal_O (that cell must be free in the mask, else no path). Empty when unreachable or
  // when a point is outside the window. length_m (optional): the path's length.
  std::vector<Vec2> shortestPath(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O,
                                 const Vec2& goal_O, double start_radius_m = 0.5, double* length_m = nullptr);

  // Dijkstra from the start over the whole window: distances in metres per cell in window order (infinity where
  // unreachable). Returns false (all infinite) when no start cell is found.
  bool distances(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O, double start_radius_m = 0.5);
  const std::vector<float>& distanceField() const { return dist_; }
  // After distances(): the path to cell `target` (window index; empty when unreachable), shortened as above.
  std::vector<Vec2> pathTo(const map::OccupancyGrid& map, map::FreeMask mask, std::uint32_t target) const;

  // The free cell nearest to p_O within radius_m (by centre distance) whose straight line from p_O passes no
  // NonTraversable cell, or -1.
  static std::int64_t nearestFreeCell(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& p_O,
                                      double radius_m);
  // The cell holding p_O when it is free, else nearestFreeCell(map, mask, p_O, radius_m) (a goal inside an
  // inflated margin, like global_planner's default_tolerance).
  static std::int64_t cellOrNearestFree(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& p_O,
                                        double radius_m);

 private:
  bool search(const map::OccupancyGrid& map, map::FreeMask mask, const Vec2& start_O, double start_radius_m,
              std::int64_t goal);
  std::vector<Vec2> trace(const map::OccupancyGrid& map, map::FreeMask mask, std::uint32_t target) const;

  std::vector<float> dist_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint8_t> closed_;
  Vec2 start_O_ = Vec2::Zero();
  std::uint32_t start_cell_ = 0;
};

}  // namespace hitmap::planners
