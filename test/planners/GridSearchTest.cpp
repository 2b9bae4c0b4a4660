#include "hitmap/planners/common/GridSearch.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/OccupancyMaps.h"

using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::map::CellClass;
using hitmap::map::FreeMask;
using hitmap::planners::GridSearch;

namespace {

// 60 x 60 cells of 0.1 m, a wall along x = 3.0 m (global cell 30) with a gap at y in [4.0, 5.0) m, unknown
// cells in the lower-left corner (x, y < 1.0 m).
CellClass wallWithGap(int gx, int gy) {
  if (gx == 30 && !(gy >= 40 && gy < 50)) return CellClass::NonTraversable;
  if (gx < 10 && gy < 10) return CellClass::Unknown;
  return CellClass::Traversable;
}

double length(const std::vector<Vec2>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

}  // namespace

TEST(GridSearch, ShortestPathGoesThroughTheGapAndStaysFree) {
  const auto map = hitmap::test::makeMap(60, 0.1, Vec2i(0, 0), wallWithGap, 0.2);
  GridSearch search;
  const Vec2 start(1.55, 1.55), goal(5.05, 1.55);
  double len = 0.0;
  const auto path = search.shortestPath(map, FreeMask::Strict, start, goal, 0.5, &len);
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front(), start);
  EXPECT_NEAR(length(path), len, 1e-9);
  // Through the gap: the robot's centre passes within the free part of the gap (y in [4.2, 4.8] after inflation).
  bool through_gap = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(hitmap::map::segmentIsFree(map, path[i - 1], path[i], FreeMask::Strict)) << "segment " << i;
    const Vec2 a = path[i - 1], b = path[i];
    if ((a.x() - 3.05) * (b.x() - 3.05) <= 0.0) {
      const double t = (3.05 - a.x()) / (b.x() - a.x());
      const double y = a.y() + t * (b.y() - a.y());
      through_gap = y > 4.15 && y < 4.85;
    }
  }
  EXPECT_TRUE(through_gap);
  // The optimum in the plane round the gap's near free corner (3.05, 4.25): two straight legs, and the grid path
  // (8-connected then shortened) is within a few percent of it.
  const Vec2 corner(3.05, 4.25);
  const double optimum = (corner - start).norm() + (goal - corner).norm();
  EXPECT_GE(len, optimum - 0.15);
  EXPECT_LE(len, optimum * 1.05);
}

TEST(GridSearch, UnknownCellsBlockStrictButNotOptimisticPaths) {
  const auto map = hitmap::test::makeMap(60, 0.1, Vec2i(0, 0), wallWithGap, 0.2);
  GridSearch search;
  // The goal in the unknown corner: unreachable on known free cells, reachable when unknown counts as free.
  EXPECT_TRUE(search.shortestPath(map, FreeMask::Strict, Vec2(2.05, 2.05), Vec2(0.45, 0.45)).empty());
  EXPECT_FALSE(search.shortestPath(map, FreeMask::Optimistic, Vec2(2.05, 2.05), Vec2(0.45, 0.45)).empty());
  // Off the window: no path.
  EXPECT_TRUE(search.shortestPath(map, FreeMask::Optimistic, Vec2(2.05, 2.05), Vec2(-1.0, 0.45)).empty());
}

TEST(GridSearch, DistancesMatchTheOctileMetricOnOpenFloorAndStartNearTheWall) {
  const auto map = hitmap::test::makeMap(60, 0.1, Vec2i(0, 0), wallWithGap, 0.2);
  GridSearch search;
  // A start inside the wall's inflated margin: the nearest free cell (0.3 m west of the wall's centre line) starts.
  ASSERT_TRUE(search.distances(map, FreeMask::Strict, Vec2(2.95, 2.05), 0.5));
  const auto& d = search.distanceField();
  const auto& g = map.grid;
  int sx = -1, sy = -1;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix)
      if (d[g.index(ix, iy)] == 0.0f) sx = ix, sy = iy;
  ASSERT_EQ(sx, 27);  // cells 28, 29 are within 0.2 m of the wall's cell centres
  EXPECT_EQ(sy, 20);
  // On open floor west of the wall, away from the unknown corner, the distance is the octile distance.
  for (const Vec2i& c : {Vec2i(20, 20), Vec2i(20, 30), Vec2i(15, 35), Vec2i(27, 45)}) {
    const int dx = std::abs(c.x() - sx), dy = std::abs(c.y() - sy);
    const double octile = 0.1 * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
    EXPECT_NEAR(d[g.index(c.x(), c.y())], octile, 1e-4) << c.transpose();
  }
  // East of the wall only through the gap: farther than the straight line.
  const double east = d[g.index(35, 20)];
  EXPECT_GT(east, 0.1 * 8 + 2.0);
  EXPECT_TRUE(std::isinf(d[g.index(30, 20)]));  // the wall itself
}

// A robot inside an inflated margin starts from the nearest free cell whose straight line from it passes no
// obstacle cell (a goal inside a margin likewise, cellOrNearestFree): not from one behind a thin wall.
TEST(GridSearch, NearestFreeCellIsNotBehindAWall) {
  // 30 x 30 cells of 0.1 m: a wall one cell thick along x = 1.05 m (column 10); robot radius 0.2 m.
  const auto map = hitmap::test::makeMap(30, 0.1, {0, 0}, [](int ix, int) {
    return ix == 10 ? CellClass::NonTraversable : CellClass::Traversable;
  });
  // At x = 1.25 m (0.2 m right of the wall's centre line) the robot stands in the margin. The free cells nearest
  // to it are column 13 (x = 1.35 m, 0.1 m away) on its own side and column 7 (x = 0.75 m) behind the wall.
  const Vec2 robot(1.25, 1.55);
  ASSERT_FALSE(map.isFree(robot, FreeMask::Strict));
  const std::int64_t c = GridSearch::nearestFreeCell(map, FreeMask::Strict, robot, 1.0);
  ASSERT_GE(c, 0);
  EXPECT_EQ(c % map.grid.size, 13);
  // From x = 0.95 m (left of the wall, in the margin): column 7 on the same side, never 13.
  const std::int64_t l = GridSearch::nearestFreeCell(map, FreeMask::Strict, Vec2(0.95, 1.55), 1.0);
  ASSERT_GE(l, 0);
  EXPECT_EQ(l % map.grid.size, 7);
  // Only cells behind the wall within the radius: none.
  const auto walled = hitmap::test::makeMap(30, 0.1, {0, 0}, [](int ix, int) {
    return ix == 10 ? CellClass::NonTraversable : ix > 10 && ix < 18 ? CellClass::Unknown : CellClass::Traversable;
  });
  EXPECT_LT(GridSearch::nearestFreeCell(walled, FreeMask::Strict, Vec2(1.15, 1.55), 0.5), 0);
  // cellOrNearestFree: a free cell itself.
  EXPECT_EQ(GridSearch::cellOrNearestFree(map, FreeMask::Strict, Vec2(2.05, 1.55), 0.5),
            static_cast<std::int64_t>(map.grid.index(20, 15)));
}
