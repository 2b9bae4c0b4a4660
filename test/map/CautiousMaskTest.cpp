#include "hitmap/map/OccupancyGrid.h"

#include <gtest/gtest.h>

#include <vector>

#include "hitmap/map/Inflation.h"

using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::FreeMask;
using hitmap::map::Inflation;
using hitmap::map::OccupancyGrid;
using hitmap::map::WindowGrid;

namespace {

// A 30 x 30 window of 0.1 m cells at the origin: a wall along x = 1.0 m for y < 1.0 m, the same wall's unseen rest
// (Unknown, y 1.0 - 1.5 m), and an unseen patch in the open at (2.5, 2.5) m. Robot radius 0.2 m.
// (Known gap, issue 5 note: an unseen wall end beside the field of view is not hidden, so a robot turning round
// a door jamb may sweep its disc into it; treating Unknown cells next to obstacles as hidden fixed that and
// stranded the optimistic baselines, whose plans hug walls.)
struct Scene {
  WindowGrid grid;
  std::vector<CellClass> classes;
  Scene() {
    grid.size = 30;
    grid.resolution_m = 0.1;
    classes.assign(grid.cellCount(), CellClass::Traversable);
    for (int iy = 0; iy < 10; ++iy) classes[grid.index(10, iy)] = CellClass::NonTraversable;
    for (int iy = 10; iy < 15; ++iy) classes[grid.index(10, iy)] = CellClass::Unknown;
    classes[grid.index(25, 25)] = CellClass::Unknown;
  }
  OccupancyGrid occupancy(const std::vector<std::uint8_t>* looked_over) const {
    Inflation::Params p;
    p.robot_radius_m = 0.2;
    Inflation inflation(p);
    inflation.update(grid, classes);
    OccupancyGrid out;
    hitmap::map::makeOccupancyGrid(classes, inflation, out, looked_over);
    return out;
  }
  Vec2 at(int ix, int iy) const { return grid.cellCenter(ix, iy); }
};

}  // namespace

TEST(CautiousMask, KeepsTheDiscOffLookedOverUnknownCellsOnly) {
  const Scene s;
  const std::vector<std::uint8_t> nothing_looked_over(s.grid.cellCount(), 0);
  const OccupancyGrid g = s.occupancy(&nothing_looked_over);
  // Beside the wall's unseen rest (not looked over): strictly free 0.36 m from the known wall, and cautious.
  EXPECT_TRUE(g.isFree(s.at(12, 12), FreeMask::Strict));
  EXPECT_TRUE(g.isFree(s.at(12, 12), FreeMask::Cautious));
  // Beside the unseen patch in the open: nothing hides it and nothing leads into it, so it does not stop the robot.
  EXPECT_TRUE(g.isFree(s.at(23, 25), FreeMask::Cautious));
  // Looked over, the same patch is hidden: the disc keeps the radius plus a cell off it.
  std::vector<std::uint8_t> looked_over = nothing_looked_over;
  looked_over[s.grid.index(25, 25)] = 1;
  const OccupancyGrid h = s.occupancy(&looked_over);
  EXPECT_FALSE(h.isFree(s.at(23, 25), FreeMask::Cautious));
  EXPECT_TRUE(h.isFree(s.at(23, 25), FreeMask::Strict));
  EXPECT_TRUE(h.isFree(s.at(21, 25), FreeMask::Cautious));
  // Without a looked-over layer every Unknown cell is hidden.
  const OccupancyGrid all = s.occupancy(nullptr);
  EXPECT_FALSE(all.isFree(s.at(23, 25), FreeMask::Cautious));
}
