#include "hitmap/map/OccupancyGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Rng.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/Traversability.h"
#include "support/Expect.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::Inflation;
using hitmap::map::OccupancyGrid;
using hitmap::map::Traversability;
using hitmap::map::WindowGrid;
using hitmap::map::kSupercoverTolerance;
using hitmap::map::segmentFreeUntil;
using hitmap::map::segmentIsFree;
using hitmap::test::errorOf;
using hitmap::test::expectContains;

namespace {

using Cell = std::pair<int, int>;
using CellSet = std::set<Cell>;

WindowGrid window(int size, double resolution_m, Vec2 origin_O = Vec2(-1.234, 5.678)) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = resolution_m;
  g.origin_O = origin_O;
  return g;
}

// A map given by its free mask only (what segmentIsFree reads); the optimistic mask is the strict one.
OccupancyGrid maskMap(const WindowGrid& g, const std::vector<std::uint8_t>& free) {
  OccupancyGrid m;
  m.grid = g;
  m.classes.assign(g.cellCount(), CellClass::Traversable);
  for (std::size_t i = 0; i < free.size(); ++i)
    if (!free[i]) m.classes[i] = CellClass::NonTraversable;
  m.free = free;
  m.free_optimistic = free;
  m.robot_radius_m = 0.2;
  return m;
}

// Reference supercover, independent of the walk: a cell is touched when the segment (in cell units, converted
// as WindowGrid::cellOf does) meets its closed square widened by the tolerance - separating axes: the boxes
// overlap and the square's corners do not all lie strictly on one side of the segment's line.
bool touches(double ax, double ay, double bx, double by, int ix, int iy) {
  const double e = kSupercoverTolerance;
  const double x0 = ix - e, x1 = ix + 1 + e, y0 = iy - e, y1 = iy + 1 + e;
  if (std::max(ax, bx) < x0 || std::min(ax, bx) > x1 || std::max(ay, by) < y0 || std::min(ay, by) > y1) return false;
  const double dx = bx - ax, dy = by - ay;
  int pos = 0, neg = 0;
  for (const double cx : {x0, x1})
    for (const double cy : {y0, y1}) {
      const double cross = dx * (cy - ay) - dy * (cx - ax);
      pos += cross > 0.0;
      neg += cross < 0.0;
    }
  return !(pos == 4 || neg == 4);
}

CellSet bruteSupercover(const WindowGrid& g, const Vec2& a, const Vec2& b) {
  const double ax = (a.x() - g.origin_O.x()) / g.resolution_m, ay = (a.y() - g.origin_O.y()) / g.resolution_m;
  const double bx = (b.x() - g.origin_O.x()) / g.resolution_m, by = (b.y() - g.origin_O.y()) / g.resolution_m;
  CellSet out;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix)
      if (touches(ax, ay, bx, by, ix, iy)) out.insert({ix, iy});
  return out;
}

// The cells the walk actually checks: those whose blocking alone makes the segment not free.
CellSet walkedCells(const WindowGrid& g, const Vec2& a, const Vec2& b) {
  std::vector<std::uint8_t> free(g.cellCount(), 1);
  CellSet out;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      free[g.index(ix, iy)] = 0;
      if (!segmentIsFree(maskMap(g, free), a, b)) out.insert({ix, iy});
      free[g.index(ix, iy)] = 1;
    }
  return out;
}

std::string text(const CellSet& s) {
  std::string out;
  for (const Cell& c : s) out += "(" + std::to_string(c.first) + "," + std::to_string(c.second) + ")";
  return out;
}

std::string seedText(std::uint64_t seed) { return "seed " + std::to_string(seed); }

Vec2 randomPoint(const WindowGrid& g, Rng& rng, double margin_cells) {
  const double lo = -margin_cells, hi = g.size + margin_cells;
  return g.origin_O + g.resolution_m * Vec2(rng.uniform(lo, hi), rng.uniform(lo, hi));
}

bool inWindow(const WindowGrid& g, const Vec2& p) {
  int ix = 0, iy = 0;
  return g.cellOf(p, ix, iy);
}

}  // namespace

TEST(SegmentIsFree, MatchesBruteForceSupercoverOnRandomGrids) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seedText(seed));
    Rng rng(seed);
    const int size = static_cast<int>(rng.uniformInt(5, 30));
    const WindowGrid g = window(size, rng.uniform(0.05, 0.5), Vec2(rng.uniform(-50, 50), rng.uniform(-50, 50)));
    std::vector<std::uint8_t> free(g.cellCount());
    const double blocked = rng.uniform(0.0, 0.3);
    for (auto& f : free) f = rng.uniform01() < blocked ? 0 : 1;
    const OccupancyGrid map = maskMap(g, free);
    int free_segments = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec2 a = randomPoint(g, rng, 0.5), b = randomPoint(g, rng, 0.5);
      bool expected = inWindow(g, a) && inWindow(g, b);
      if (expected)
        for (const Cell& c : bruteSupercover(g, a, b)) expected = expected && free[g.index(c.first, c.second)];
      EXPECT_EQ(segmentIsFree(map, a, b), expected) << "segment " << k;
      EXPECT_EQ(segmentIsFree(map, b, a), expected) << "reversed segment " << k;
      free_segments += expected;
    }
    if (blocked < 0.02) {
      EXPECT_GT(free_segments, 0);  // the test sees both outcomes over the seeds
    }
  }
}

TEST(SegmentIsFree, WalksExactlyTheSupercoverCells) {
  const std::uint64_t seed = 77;
  SCOPED_TRACE(seedText(seed));
  Rng rng(seed);
  const WindowGrid g = window(12, 0.1);
  for (int k = 0; k < 150; ++k) {
    // Mostly short segments, some long, and some axis-parallel ones.
    const Vec2 a = randomPoint(g, rng, -0.01);
    Vec2 b = k % 3 == 0 ? randomPoint(g, rng, -0.01) : a + g.resolution_m * Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3));
    if (k % 10 == 1) b.x() = a.x();
    if (k % 10 == 2) b.y() = a.y();
    if (!inWindow(g, b)) continue;
    const CellSet expected = bruteSupercover(g, a, b);
    const CellSet walked = walkedCells(g, a, b);
    EXPECT_EQ(text(walked), text(expected)) << "segment " << k;
  }
}

// Centre-to-centre diagonals pass exactly through cell corners, and segments along grid lines touch two rows
// or columns: in floating point these ties come out either way, so the walk widens the segment by 1e-6 cell
// and checks the cells on both sides. The origin and resolution make every coordinate inexact in binary.
TEST(SegmentIsFree, TiesAtCornersAndAlongGridLinesCheckBothSides) {
  const WindowGrid g = window(8, 0.1);
  const auto at = [&](double cx, double cy) -> Vec2 { return g.origin_O + g.resolution_m * Vec2(cx, cy); };
  struct Case {
    const char* name;
    Vec2 a, b;
    CellSet cells;
  };
  const Case cases[] = {
      {"diagonal through corners", g.cellCenter(0, 0), g.cellCenter(3, 3),
       {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}, {3, 2}, {2, 3}, {3, 3}}},
      {"anti-diagonal through corners", g.cellCenter(3, 0), g.cellCenter(0, 3),
       {{3, 0}, {2, 0}, {3, 1}, {2, 1}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {1, 3}, {0, 3}}},
      {"along the grid line x = 2", at(2, 0.5), at(2, 3.5),
       {{1, 0}, {2, 0}, {1, 1}, {2, 1}, {1, 2}, {2, 2}, {1, 3}, {2, 3}}},
      {"along the grid line y = 5", at(6.5, 5), at(4.5, 5), {{6, 4}, {6, 5}, {5, 4}, {5, 5}, {4, 4}, {4, 5}}},
      {"from a corner", at(1, 1), at(1.5, 1.5), {{0, 0}, {1, 0}, {0, 1}, {1, 1}}},
      {"to a vertical grid line", g.cellCenter(0, 0), at(2, 0.5), {{0, 0}, {1, 0}, {2, 0}}},
      {"knight's move through an edge midpoint", g.cellCenter(0, 0), g.cellCenter(2, 1),
       {{0, 0}, {1, 0}, {1, 1}, {2, 1}}},
      {"along a row of centres", g.cellCenter(1, 4), g.cellCenter(5, 4), {{1, 4}, {2, 4}, {3, 4}, {4, 4}, {5, 4}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(text(walkedCells(g, c.a, c.b)), text(c.cells));
    EXPECT_EQ(text(walkedCells(g, c.b, c.a)), text(c.cells));
    EXPECT_EQ(text(bruteSupercover(g, c.a, c.b)), text(c.cells));
  }
}

TEST(SegmentIsFree, OutsideTheWindowIsNotFree) {
  const WindowGrid g = window(10, 0.2);
  const OccupancyGrid map = maskMap(g, std::vector<std::uint8_t>(g.cellCount(), 1));
  const Vec2 inside = g.cellCenter(5, 5);
  const Vec2 upper = g.origin_O + Vec2(2.0, 1.0);  // x on the window's right edge: outside (half-open cells)
  EXPECT_TRUE(segmentIsFree(map, inside, g.cellCenter(9, 0)));
  EXPECT_TRUE(segmentIsFree(map, inside, g.origin_O));  // the lower-left corner is inside
  EXPECT_FALSE(segmentIsFree(map, inside, upper));
  EXPECT_FALSE(segmentIsFree(map, upper, inside));
  EXPECT_FALSE(segmentIsFree(map, inside, g.origin_O + Vec2(-0.01, 1.0)));
  EXPECT_FALSE(segmentIsFree(map, g.origin_O + Vec2(-5, -5), g.origin_O + Vec2(7, 7)));  // crosses the window
  EXPECT_FALSE(segmentIsFree(map, upper, upper));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(segmentIsFree(map, inside, Vec2(nan, 6.0)));
  EXPECT_FALSE(segmentIsFree(map, inside, Vec2(std::numeric_limits<double>::infinity(), 6.0)));
  // A map whose masks were never filled has no free cell.
  OccupancyGrid empty;
  empty.grid = g;
  EXPECT_FALSE(segmentIsFree(empty, inside, inside));
  EXPECT_FALSE(empty.isFree(inside));
}

TEST(SegmentIsFree, APointChecksItsCellAndOptimisticReadsTheOtherMask) {
  const WindowGrid g = window(6, 0.1);
  std::vector<std::uint8_t> free(g.cellCount(), 1);
  free[g.index(2, 3)] = 0;
  OccupancyGrid map = maskMap(g, free);
  map.free_optimistic.assign(g.cellCount(), 1);
  const Vec2 p = g.cellCenter(2, 3);
  EXPECT_FALSE(segmentIsFree(map, p, p));
  EXPECT_FALSE(map.isFree(p));
  EXPECT_TRUE(segmentIsFree(map, p, p, true));
  EXPECT_TRUE(map.isFree(p, true));
  EXPECT_TRUE(segmentIsFree(map, g.cellCenter(2, 2), g.cellCenter(2, 2)));
  EXPECT_FALSE(segmentIsFree(map, g.cellCenter(0, 3), g.cellCenter(5, 3)));
  EXPECT_TRUE(segmentIsFree(map, g.cellCenter(0, 3), g.cellCenter(5, 3), true));
}

TEST(SegmentFreeUntil, ReportsTheFirstContactWithABlockedCellOrTheBorder) {
  const WindowGrid g = window(10, 0.1);
  std::vector<std::uint8_t> free(g.cellCount(), 1);
  free[g.index(6, 5)] = 0;
  const OccupancyGrid map = maskMap(g, free);
  const Vec2 a = g.cellCenter(0, 5), b = g.cellCenter(9, 5);
  double t = -1.0;
  ASSERT_FALSE(segmentFreeUntil(map, a, b, false, t));
  EXPECT_NEAR(t, (6.0 - kSupercoverTolerance - 0.5) / 9.0, 1e-9);
  EXPECT_TRUE(map.isFree(a + t * (b - a)));
  ASSERT_FALSE(segmentFreeUntil(map, b, a, false, t));  // from the other side: contact at x = 7
  EXPECT_NEAR(t, (9.5 - 7.0 - kSupercoverTolerance) / 9.0, 1e-9);
  EXPECT_TRUE(map.isFree(b + t * (a - b)));

  EXPECT_TRUE(segmentFreeUntil(map, g.cellCenter(0, 0), g.cellCenter(9, 0), false, t));
  // The diagonal passes the corner of (6, 5) at (6, 6): blocked by the tie.
  EXPECT_FALSE(segmentFreeUntil(map, g.cellCenter(0, 0), g.cellCenter(9, 9), false, t));
  EXPECT_NEAR(t, (6.0 - kSupercoverTolerance - 0.5) / 9.0, 1e-9);
  // Leaving the window through the right edge at x = 10 cells, half-way along.
  const Vec2 c = g.cellCenter(0, 2), d = g.origin_O + g.resolution_m * Vec2(19.5, 2.5);
  ASSERT_FALSE(segmentFreeUntil(map, c, d, false, t));
  EXPECT_NEAR(t, (10.0 - kSupercoverTolerance - 0.5) / 19.0, 1e-9);
  EXPECT_TRUE(map.isFree(c + t * (d - c)));
  // A start that is not free (or outside) gives contact 0.
  ASSERT_FALSE(segmentFreeUntil(map, g.cellCenter(6, 5), a, false, t));
  EXPECT_EQ(t, 0.0);
  ASSERT_FALSE(segmentFreeUntil(map, d, a, false, t));
  EXPECT_EQ(t, 0.0);
}

TEST(SegmentFreeUntil, AgreesWithSegmentIsFreeAndItsContactIsTheFirstBlockedPoint) {
  const std::uint64_t seed = 4242;
  SCOPED_TRACE(seedText(seed));
  Rng rng(seed);
  const WindowGrid g = window(20, 0.2, Vec2(3.3, -7.1));
  std::vector<std::uint8_t> free(g.cellCount());
  for (auto& f : free) f = rng.uniform01() < 0.1 ? 0 : 1;
  const OccupancyGrid map = maskMap(g, free);
  for (int k = 0; k < 500; ++k) {
    const Vec2 a = randomPoint(g, rng, 0.0), b = randomPoint(g, rng, 2.0);
    double t = -1.0;
    const bool ok = segmentFreeUntil(map, a, b, false, t);
    ASSERT_EQ(ok, segmentIsFree(map, a, b)) << "segment " << k;
    if (ok || !map.isFree(a)) continue;
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1.0);
    const Vec2 p = a + t * (b - a);
    EXPECT_TRUE(map.isFree(p)) << "segment " << k << " t " << t;
    EXPECT_TRUE(segmentIsFree(map, a, a + 0.999 * t * (b - a))) << "segment " << k;
    // Just past the contact the (unwidened) segment is blocked: a point 1e-4 cell further is in a blocked cell
    // or outside, or the widened segment already touches one.
    const Vec2 q = a + std::min(1.0, t + 1e-4 * g.resolution_m / std::max(1e-12, (b - a).norm())) * (b - a);
    EXPECT_FALSE(segmentIsFree(map, a, q)) << "segment " << k;
  }
}

// A small map through the real pipeline: a 0.5 m wall, an unobserved corner (NaN heights), floor elsewhere.
TEST(MakeOccupancyGrid, CopiesTheLayersAndDerivesTheOptimisticMask) {
  const WindowGrid g = window(24, 0.1, Vec2(0.0, 0.0));
  std::vector<float> heights(g.cellCount(), 0.0f);
  for (int iy = 4; iy < 18; ++iy) heights[g.index(12, iy)] = 0.5f;
  for (int iy = 18; iy < 24; ++iy)
    for (int ix = 0; ix < 7; ++ix) heights[g.index(ix, iy)] = std::numeric_limits<float>::quiet_NaN();
  Traversability trav{Traversability::Params()};
  trav.update(g, heights, {});
  const std::vector<CellClass>& classes = trav.classes();
  ASSERT_GT(trav.counts().non_traversable, 0u);
  ASSERT_GT(trav.counts().unknown, 0u);

  for (const bool unknown_is_obstacle : {false, true}) {
    SCOPED_TRACE(unknown_is_obstacle ? "Unknown inflated" : "Unknown not inflated");
    Inflation::Params ip;
    ip.robot_radius_m = 0.25;
    ip.unknown_is_obstacle = unknown_is_obstacle;
    Inflation inflation(ip);
    inflation.update(g, classes);
    OccupancyGrid map;
    makeOccupancyGrid(classes, inflation, map);
    EXPECT_EQ(map.grid.size, g.size);
    EXPECT_EQ(map.classes, classes);
    EXPECT_EQ(map.free, inflation.freeMask());
    EXPECT_EQ(map.robot_radius_m, 0.25);
    EXPECT_EQ(map.unknown_inflated, unknown_is_obstacle);
    EXPECT_GE(map.memoryBytes(), 3 * g.cellCount());
    // free_optimistic by definition: not NonTraversable and every NonTraversable centre farther than the radius.
    std::size_t unknown_free = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const std::size_t i = g.index(ix, iy);
        bool expected = classes[i] != CellClass::NonTraversable;
        for (int oy = 0; oy < g.size && expected; ++oy)
          for (int ox = 0; ox < g.size && expected; ++ox)
            if (classes[g.index(ox, oy)] == CellClass::NonTraversable)
              expected = (ox - ix) * (ox - ix) + (oy - iy) * (oy - iy) > 6;  // 2.5 cells: d2 <= 6.25 blocks
        EXPECT_EQ(map.free_optimistic[i], expected ? 1 : 0) << "cell (" << ix << ", " << iy << ")";
        if (map.free[i]) {
          EXPECT_TRUE(map.free_optimistic[i]) << "cell (" << ix << ", " << iy << ")";
        }
        unknown_free += expected && classes[i] == CellClass::Unknown;
        EXPECT_EQ(map.isFree(g.cellCenter(ix, iy)), map.free[i] != 0);
        EXPECT_EQ(map.isFree(g.cellCenter(ix, iy), true), map.free_optimistic[i] != 0);
      }
    EXPECT_GT(unknown_free, 10u);
  }
}

TEST(MakeOccupancyGrid, ReusesItsBuffers) {
  const WindowGrid g = window(16, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(3, 3)] = CellClass::NonTraversable;
  Inflation inflation{Inflation::Params()};
  inflation.update(g, classes);
  OccupancyGrid map;
  makeOccupancyGrid(classes, inflation, map);
  const auto* free_data = map.free.data();
  const auto* optimistic_data = map.free_optimistic.data();
  classes[g.index(9, 9)] = CellClass::Unknown;
  inflation.update(g, classes);
  makeOccupancyGrid(classes, inflation, map);
  EXPECT_EQ(map.free.data(), free_data);
  EXPECT_EQ(map.free_optimistic.data(), optimistic_data);
  EXPECT_FALSE(map.free[g.index(9, 9)]);
  EXPECT_TRUE(map.free_optimistic[g.index(9, 9)]);
}

TEST(MakeOccupancyGrid, RefusesMismatchedInputsNamingWhatIsWrong) {
  const WindowGrid g = window(10, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  Inflation inflation{Inflation::Params()};
  OccupancyGrid map;
  expectContains(errorOf([&] { makeOccupancyGrid(classes, inflation, map); }),
                 {"makeOccupancyGrid", "classes has 100 cells", "window 0 cells"});
  inflation.update(g, classes);
  std::vector<CellClass> shorter(50, CellClass::Traversable);
  expectContains(errorOf([&] { makeOccupancyGrid(shorter, inflation, map); }),
                 {"makeOccupancyGrid", "classes has 50 cells", "window 100 cells", "10 x 10"});
  std::vector<CellClass> other = classes;
  other[g.index(4, 7)] = CellClass::Unknown;
  expectContains(errorOf([&] { makeOccupancyGrid(other, inflation, map); }),
                 {"makeOccupancyGrid", "ix 4, iy 7", "not Traversable", "another classification"});
}

TEST(CheckOccupancyGrid, NamesTheCallerAndTheBadLayer) {
  OccupancyGrid map;
  expectContains(errorOf([&] { hitmap::map::checkOccupancyGrid(map, "MyChecker"); }), {"MyChecker", "empty map"});
  map.grid = window(4, 0.1);
  map.grid.resolution_m = -1.0;
  expectContains(errorOf([&] { hitmap::map::checkOccupancyGrid(map, "MyChecker"); }), {"MyChecker", "resolution_m"});
  map.grid.resolution_m = 0.1;
  map.classes.assign(16, CellClass::Traversable);
  map.free.assign(16, 1);
  map.free_optimistic.assign(15, 1);
  expectContains(errorOf([&] { hitmap::map::checkOccupancyGrid(map, "MyChecker"); }),
                 {"MyChecker", "free_optimistic has 15 cells", "window 16 cells"});
  map.free_optimistic.assign(16, 1);
  hitmap::map::checkOccupancyGrid(map, "MyChecker");
}
