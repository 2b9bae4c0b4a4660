#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hitmap/common/Types.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/WindowGrid.h"

namespace hitmap::map {

// What a validity checker, the roadmap and the planners read of one map: a window-ordered snapshot of the
// classification and of the inflated free space (DESIGN 5.4, 5.6). A plain value, copied per frame (a few
// kilobytes), so that a planner's SpaceInformation can keep it while the mapper goes on.
//
// free[i] == 1: the robot's centre may stand on cell i - the cell is Traversable and farther than the robot
// radius from every NonTraversable cell centre (exactly Inflation::freeMask()).
// free_optimistic[i] == 1: the same, but Unknown cells count as standing room too (planning that is
// optimistic about unknown space): the cell is not NonTraversable and is clear of NonTraversable cells.
struct OccupancyGrid {
  WindowGrid grid;
  std::vector<CellClass> classes;
  std::vector<std::uint8_t> free;
  std::vector<std::uint8_t> free_optimistic;
  double robot_radius_m = 0.0;

  // The cell holding p_O is free (free_optimistic when optimistic); false outside the window.
  bool isFree(const Vec2& p_O, bool optimistic = false) const;
  std::size_t memoryBytes() const;
};

// Fills out from a classification and the Inflation computed from it (same grid); reuses out's buffers.
// Throws hitmap::Error when the sizes disagree.
void makeOccupancyGrid(const std::vector<CellClass>& classes, const Inflation& inflation, OccupancyGrid& out);

// True when every cell that the segment a_O-b_O passes through (its supercover: each cell whose closed
// square the segment touches, so a segment through a cell corner checks all four cells) is free in the
// sense of isFree(.., optimistic). False when any part lies outside the window. a == b checks one cell.
bool segmentIsFree(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, bool optimistic = false);

}  // namespace hitmap::map
