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
// (An unseen wall end beside the field of view: a robot turning round a door jamb may sweep its disc into it unless
// Unknown cells next to obstacles count as hidden, makeOccupancyGrid's hide_unknown_beside_obstacles.)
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
  OccupancyGrid occupancy(const std::vector<std::uint8_t>* looked_over, bool hide_beside_obstacles = false) const {
    Inflation::Params p;
    p.robot_radius_m = 0.2;
    Inflation inflation(p);
    inflation.update(grid, classes);
    OccupancyGrid out;
    hitmap::map::makeOccupancyGrid(classes, inflation, out, looked_over, hide_beside_obstacles);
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

// hide_unknown_beside_obstacles: the Unknown cell (10, 10) next to the wall's last known cell (10, 9) is hidden, so
// the disc keeps the radius plus a cell (0.3 m) off it; the wall's unseen rest beyond it is not (not next to a
// NonTraversable cell), nor is the unseen patch in the open. The other masks do not change.
TEST(CautiousMask, HidesUnknownCellsBesideObstaclesWhenAsked) {
  const Scene s;
  const std::vector<std::uint8_t> nothing_looked_over(s.grid.cellCount(), 0);
  const OccupancyGrid plain = s.occupancy(&nothing_looked_over);
  const OccupancyGrid g = s.occupancy(&nothing_looked_over, true);
  EXPECT_EQ(g.free, plain.free);
  EXPECT_EQ(g.free_optimistic, plain.free_optimistic);
  // (12, 12): 0.28 m from the centre of (10, 10), within 0.3 m: no longer cautious.
  EXPECT_TRUE(plain.isFree(s.at(12, 12), FreeMask::Cautious));
  EXPECT_FALSE(g.isFree(s.at(12, 12), FreeMask::Cautious));
  // (12, 14): 0.45 m from (10, 10), 0.2 m from the unseen rest at (10, 14), which is not hidden: cautious.
  EXPECT_TRUE(g.isFree(s.at(12, 14), FreeMask::Cautious));
  EXPECT_TRUE(g.isFree(s.at(23, 25), FreeMask::Cautious));
  // Exactly the cells within 0.3 m of a hidden cell's centre changed.
  for (int iy = 0; iy < s.grid.size; ++iy)
    for (int ix = 0; ix < s.grid.size; ++ix) {
      const std::size_t i = s.grid.index(ix, iy);
      if (!plain.free_cautious[i]) continue;
      SCOPED_TRACE(::testing::Message() << "cell " << ix << "," << iy);
      const bool near_hidden = (s.at(ix, iy) - s.at(10, 10)).norm() <= 0.3 + 1e-9;
      EXPECT_EQ(g.free_cautious[i] == 0, near_hidden);
    }
}
