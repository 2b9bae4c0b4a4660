#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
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
// free_cautious[i] == 1: free, and farther than the robot radius plus one cell from every hidden cell centre, so
// that a disc on the cell covers no hidden cell, nor the last known cell before one. Hidden: Unknown and looked
// over by the sensor (LocalElevationMap::isLookedOver: something hid it from a sensor that looked its way), or
// every Unknown cell when no looked-over layer is given. This is the mask to drive on: the cells beyond a drop's
// edge stay unknown (the edge hides them), and the known cell at the edge may hold the drop (seen from above, a
// cliff's top is a plateau); Unknown cells that no ray passed over (the camera's blind zone, beside the field of
// view) are merely unobserved - unless they lie next to a NonTraversable cell (makeOccupancyGrid's
// hide_unknown_beside_obstacles): a wall seen up to the edge of the field of view goes on where it was not seen.
enum class FreeMask : std::uint8_t { Strict, Optimistic, Cautious };
const char* freeMaskName(FreeMask m);  // "strict", "optimistic", "cautious"

struct OccupancyGrid {
  WindowGrid grid;
  std::vector<CellClass> classes;
  std::vector<std::uint8_t> free;
  std::vector<std::uint8_t> free_optimistic;
  std::vector<std::uint8_t> free_cautious;
  double robot_radius_m = 0.0;
  // free was computed with Unknown cells inflated like obstacles (Inflation::Params::unknown_is_obstacle): then
  // a free cell is also farther than robot_radius_m from every Unknown cell centre (free_optimistic still
  // ignores Unknown cells). The FCL checker reads it to apply the same rule with the robot's disc.
  bool unknown_inflated = false;

  // The cell holding p_O is free (free_optimistic when optimistic); false outside the window.
  bool isFree(const Vec2& p_O, bool optimistic = false) const;
  bool isFree(const Vec2& p_O, FreeMask mask) const;
  const std::vector<std::uint8_t>& mask(FreeMask m) const;
  std::size_t memoryBytes() const;
};

// Throws hitmap::Error, its message starting with `who`, unless map is usable: a window of size > 0 with a finite,
// positive resolution, and classes, free, free_optimistic and free_cautious of grid.cellCount() cells each.
void checkOccupancyGrid(const OccupancyGrid& map, const std::string& who);

// Fills out from a classification and the Inflation computed from it (same grid); reuses out's buffers (it
// allocates when out is new or the window size changed, and on every call for free_cautious's distance transform
// of the Unknown cells, and for free_optimistic's when the Inflation inflates Unknown cells).
// Throws hitmap::Error when the sizes disagree or a cell the Inflation calls free is not Traversable in classes.
// looked_over (window order, optional): the sensor's looked-over flags for free_cautious (see there);
// hide_unknown_beside_obstacles: Unknown cells 8-adjacent to a NonTraversable cell count as hidden too.
void makeOccupancyGrid(const std::vector<CellClass>& classes, const Inflation& inflation, OccupancyGrid& out,
                       const std::vector<std::uint8_t>* looked_over = nullptr,
                       bool hide_unknown_beside_obstacles = false);

// True when every cell that the segment a_O-b_O passes through (its supercover: each cell whose closed
// square the segment touches, so a segment through a cell corner checks all four cells) is free in the
// sense of isFree(.., optimistic). False when any part lies outside the window. a == b checks one cell.
// Ties are decided with a tolerance of kSupercoverTolerance cells: a cell counts as touched when the segment
// comes within that distance of its square (per axis), so a centre-to-centre diagonal through cell corners, or
// a segment along a grid line, checks the cells on both sides whatever the rounding of its coordinates.
// Cells outside the window that only the tolerance (or a segment along the window's lower or left edge) touches
// are ignored. An integer walk over the cells in the order the segment meets them; no allocation.
bool segmentIsFree(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, bool optimistic = false);
bool segmentIsFree(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, FreeMask mask);

constexpr double kSupercoverTolerance = 1e-6;  // cells

// The same walk, for a motion validator's last valid state: true when segmentIsFree(map, a_O, b_O, optimistic).
// Otherwise t_contact is the parameter in [0, 1] along a_O -> b_O at which the segment (widened by the
// tolerance) first touches a cell that is not free, or leaves the window; the point there lies in a free
// cell, unless t_contact == 0 because a_O itself is outside the window or not free.
bool segmentFreeUntil(const OccupancyGrid& map, const Vec2& a_O, const Vec2& b_O, bool optimistic,
                      double& t_contact);

}  // namespace hitmap::map
