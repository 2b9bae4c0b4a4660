#include "hitmap/map/Inflation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hitmap/common/Rng.h"
#include "support/Expect.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::Inflation;
using hitmap::map::WindowGrid;
using hitmap::test::errorOf;
using hitmap::test::expectContains;

namespace {

WindowGrid window(int size, double resolution_m, Vec2 origin_O = Vec2(-1.234, 5.678)) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = resolution_m;
  g.origin_O = origin_O;
  return g;
}

Inflation::Params radius(double robot_radius_m, bool unknown_is_obstacle = false) {
  Inflation::Params p;
  p.robot_radius_m = robot_radius_m;
  p.unknown_is_obstacle = unknown_is_obstacle;
  return p;
}

// Independent reference: the distance from each cell centre to the nearest obstacle centre, in metres, by
// trying every obstacle; infinity when there is none.
std::vector<double> bruteClearance(const WindowGrid& g, const std::vector<CellClass>& classes,
                                   bool unknown_is_obstacle) {
  std::vector<Vec2> obstacles;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const CellClass c = classes[g.index(ix, iy)];
      if (c == CellClass::NonTraversable || (unknown_is_obstacle && c == CellClass::Unknown))
        obstacles.push_back(g.cellCenter(ix, iy));
    }
  std::vector<double> d(g.cellCount(), std::numeric_limits<double>::infinity());
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix)
      for (const Vec2& o : obstacles)
        d[g.index(ix, iy)] = std::min(d[g.index(ix, iy)], (g.cellCenter(ix, iy) - o).norm());
  return d;
}

// A random classification: mostly Traversable, with scattered NonTraversable cells and Unknown and
// NonTraversable blobs of a few cells.
std::vector<CellClass> randomClasses(const WindowGrid& g, Rng& rng) {
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  const double scatter = rng.uniform(0.0, 0.05);
  for (auto& c : classes)
    if (rng.uniform01() < scatter) c = CellClass::NonTraversable;
  const int blobs = static_cast<int>(rng.uniformInt(0, 12));
  for (int b = 0; b < blobs; ++b) {
    const CellClass c = rng.uniform01() < 0.6 ? CellClass::NonTraversable : CellClass::Unknown;
    const int cx = static_cast<int>(rng.uniformInt(0, g.size - 1));
    const int cy = static_cast<int>(rng.uniformInt(0, g.size - 1));
    const int r = static_cast<int>(rng.uniformInt(0, 3));
    for (int iy = cy - r; iy <= cy + r; ++iy)
      for (int ix = cx - r; ix <= cx + r; ++ix)
        if (g.isInside(ix, iy) && (ix - cx) * (ix - cx) + (iy - cy) * (iy - cy) <= r * r) classes[g.index(ix, iy)] = c;
  }
  return classes;
}

}  // namespace

TEST(Inflation, SingleObstacleGrowsIntoADiscOfTheRobotRadius) {
  struct Case {
    int size;
    double resolution_m, robot_radius_m;
    int ox, oy;
    int disc_cells;  // lattice points within the radius, counted by hand (-1: not counted)
  };
  const Case cases[] = {
      {50, 0.1, 0.2, 25, 25, 13},   // simulation config: radius 2 cells, a tie at (2, 0)
      {75, 0.2, 0.2, 37, 37, 5},    // real-world-like config: radius 1 cell
      {50, 0.1, 0.25, 10, 31, 21},  // 2.5 cells: adds (+-2, +-1) and (+-1, +-2)
      {50, 0.1, 0.3, 7, 40, 29},    // 3 cells, 0.3 / 0.1 = 2.9999999999999996 in double: (3, 0) still blocked
      {75, 0.2, 0.5, 1, 0, -1},     // at the window edge: the disc is clipped
      {40, 0.05, 0.2, 39, 39, -1},  // corner
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("size " + std::to_string(c.size) + " res " + std::to_string(c.resolution_m) + " radius " +
                 std::to_string(c.robot_radius_m) + " obstacle (" + std::to_string(c.ox) + ", " + std::to_string(c.oy) +
                 ")");
    const WindowGrid g = window(c.size, c.resolution_m);
    std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
    classes[g.index(c.ox, c.oy)] = CellClass::NonTraversable;
    Inflation inflation(radius(c.robot_radius_m));
    inflation.update(g, classes);
    const Vec2 obstacle = g.cellCenter(c.ox, c.oy);
    int blocked = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const bool within = (g.cellCenter(ix, iy) - obstacle).norm() <= c.robot_radius_m + 1e-9;
        EXPECT_EQ(inflation.isFree(ix, iy), !within) << "cell (" << ix << ", " << iy << ")";
        blocked += within ? 1 : 0;
      }
    if (c.disc_cells >= 0) {
      EXPECT_EQ(blocked, c.disc_cells);
    }
    EXPECT_EQ(inflation.freeCount(), g.cellCount() - static_cast<std::size_t>(blocked));
  }
}

TEST(Inflation, ACellExactlyOneRadiusAwayIsNotFree) {
  const WindowGrid g = window(20, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(10, 10)] = CellClass::NonTraversable;
  Inflation inflation(radius(0.2));
  inflation.update(g, classes);
  EXPECT_EQ(inflation.blockedSquaredCells(), 4);
  EXPECT_FALSE(inflation.isFree(12, 10));  // centre exactly 0.2 m away
  EXPECT_FALSE(inflation.isFree(10, 8));
  EXPECT_FLOAT_EQ(inflation.clearance_m()[g.index(12, 10)], 0.2f);
  EXPECT_TRUE(inflation.isFree(13, 10));   // 0.3 m
  EXPECT_TRUE(inflation.isFree(12, 11));   // sqrt(5) * 0.1 = 0.2236 m
  EXPECT_FALSE(inflation.isFree(11, 11));  // 0.1414 m

  // A hair wider keeps it blocked, a hair narrower frees it.
  Inflation wider(radius(0.2 + 1e-6));
  wider.update(g, classes);
  EXPECT_FALSE(wider.isFree(12, 10));
  Inflation narrower(radius(0.2 - 1e-6));
  narrower.update(g, classes);
  EXPECT_TRUE(narrower.isFree(12, 10));
  EXPECT_FALSE(narrower.isFree(11, 11));
}

TEST(Inflation, ClearanceIsExactOnHandMadeConfigurations) {
  const WindowGrid g = window(30, 0.1);
  Inflation inflation(radius(0.2));

  // No obstacle: every cell has kNoObstacle and every Traversable cell is free.
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(3, 3)] = CellClass::Unknown;
  inflation.update(g, classes);
  for (std::size_t i = 0; i < g.cellCount(); ++i) EXPECT_EQ(inflation.clearance_m()[i], Inflation::kNoObstacle);
  EXPECT_EQ(inflation.freeCount(), g.cellCount() - 1);
  EXPECT_FALSE(inflation.isFree(3, 3));  // Unknown is never free

  // One obstacle: a 3-4-5 triangle, a diagonal, the far corner.
  classes[g.index(10, 10)] = CellClass::NonTraversable;
  inflation.update(g, classes);
  const auto& c = inflation.clearance_m();
  EXPECT_EQ(c[g.index(10, 10)], 0.0f);
  EXPECT_NEAR(c[g.index(13, 14)], 0.5, 1e-6);
  EXPECT_NEAR(c[g.index(7, 6)], 0.5, 1e-6);
  EXPECT_NEAR(c[g.index(11, 11)], 0.1 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(c[g.index(29, 29)], 0.1 * std::sqrt(2.0 * 19 * 19), 1e-6);
  EXPECT_NEAR(c[g.index(3, 3)], 0.1 * std::sqrt(2.0 * 7 * 7), 1e-6);  // Unknown cells get a clearance too

  // A second obstacle takes over where it is nearer; a wall row gives the distance to the row.
  classes[g.index(20, 10)] = CellClass::NonTraversable;
  inflation.update(g, classes);
  EXPECT_NEAR(c[g.index(15, 10)], 0.5, 1e-6);
  EXPECT_NEAR(c[g.index(16, 13)], 0.5, 1e-6);              // (4, 3) from (20, 10)
  EXPECT_NEAR(c[g.index(12, 11)], std::sqrt(0.05), 1e-6);  // (2, 1) from (10, 10)
  for (int ix = 0; ix < g.size; ++ix) classes[g.index(ix, 25)] = CellClass::NonTraversable;
  inflation.update(g, classes);
  for (int ix = 0; ix < g.size; ++ix) {
    EXPECT_NEAR(c[g.index(ix, 28)], 0.3, 1e-6);
    EXPECT_NEAR(c[g.index(ix, 22)], 0.3, 1e-6);
    EXPECT_FALSE(inflation.isFree(ix, 23));
    EXPECT_TRUE(inflation.isFree(ix, 22));
  }
}

TEST(Inflation, ClearanceAndFreeMatchABruteForceOnRandomMaps) {
  struct Config {
    int size;
    double resolution_m, robot_radius_m;
  };
  const Config configs[] = {{50, 0.1, 0.2}, {75, 0.2, 0.2}, {33, 0.1, 0.35}, {1, 0.5, 0.2}, {2, 0.2, 0.2}};
  for (const Config& cfg : configs) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      for (bool unknown_is_obstacle : {false, true}) {
        SCOPED_TRACE("seed " + std::to_string(seed) + " size " + std::to_string(cfg.size) +
                     (unknown_is_obstacle ? " unknown_is_obstacle" : ""));
        Rng rng(seed);
        const WindowGrid g = window(cfg.size, cfg.resolution_m, Vec2(rng.uniform(-50, 50), rng.uniform(-50, 50)));
        const auto classes = randomClasses(g, rng);
        Inflation inflation(radius(cfg.robot_radius_m, unknown_is_obstacle));
        inflation.update(g, classes);
        const auto truth = bruteClearance(g, classes, unknown_is_obstacle);
        std::size_t free_count = 0;
        for (std::size_t i = 0; i < g.cellCount(); ++i) {
          if (std::isinf(truth[i])) {
            EXPECT_EQ(inflation.clearance_m()[i], Inflation::kNoObstacle) << "cell " << i;
          } else {
            EXPECT_NEAR(inflation.clearance_m()[i], truth[i], 1e-5) << "cell " << i;
          }
          const bool is_free = classes[i] == CellClass::Traversable && truth[i] > cfg.robot_radius_m + 1e-9;
          EXPECT_EQ(inflation.freeMask()[i], is_free ? 1 : 0) << "cell " << i;
          free_count += is_free ? 1 : 0;
        }
        EXPECT_EQ(inflation.freeCount(), free_count);
      }
    }
  }
}

TEST(Inflation, UnknownCellsAreInflatedOnlyOnRequest) {
  const WindowGrid g = window(20, 0.1);
  std::vector<CellClass> classes(g.cellCount(), CellClass::Traversable);
  classes[g.index(10, 10)] = CellClass::Unknown;

  Inflation lenient(radius(0.2, false));
  lenient.update(g, classes);
  EXPECT_FALSE(lenient.isFree(10, 10));
  EXPECT_TRUE(lenient.isFree(11, 10));  // a frontier cell can be free
  EXPECT_EQ(lenient.freeCount(), g.cellCount() - 1);

  Inflation strict(radius(0.2, true));
  strict.update(g, classes);
  EXPECT_FALSE(strict.isFree(11, 10));
  EXPECT_FALSE(strict.isFree(12, 10));
  EXPECT_TRUE(strict.isFree(13, 10));
  EXPECT_EQ(strict.freeCount(), g.cellCount() - 13);
  EXPECT_EQ(strict.clearance_m()[g.index(10, 10)], 0.0f);
}

TEST(Inflation, ReusesItsBuffersFrameAfterFrame) {
  const WindowGrid g = window(50, 0.1);
  Inflation inflation(radius(0.2));
  Rng rng(7);
  inflation.update(g, randomClasses(g, rng));
  const float* clearance = inflation.clearance_m().data();
  const std::uint8_t* free_mask = inflation.freeMask().data();
  const std::size_t bytes = inflation.memoryBytes();
  EXPECT_GE(bytes, g.cellCount() * (sizeof(float) + 1 + sizeof(std::int32_t)));
  for (int frame = 0; frame < 20; ++frame) {
    WindowGrid moved = g;
    moved.origin_O += Vec2(0.1 * frame, -0.1 * frame);  // scrolling moves the origin, not the size
    inflation.update(moved, randomClasses(moved, rng));
    EXPECT_EQ(inflation.clearance_m().data(), clearance);
    EXPECT_EQ(inflation.freeMask().data(), free_mask);
    EXPECT_EQ(inflation.memoryBytes(), bytes);
  }
}

TEST(Inflation, RefusesBadParametersAndInput) {
  expectContains(errorOf([] { Inflation bad(radius(-0.1)); }), {"Inflation", "robot_radius_m", ">= 0"});
  expectContains(errorOf([] { Inflation bad(radius(std::nan(""))); }), {"Inflation", "robot_radius_m"});

  Inflation inflation(radius(0.2));
  const WindowGrid g = window(10, 0.1);
  expectContains(errorOf([&] { inflation.update(g, std::vector<CellClass>(99, CellClass::Traversable)); }),
                 {"Inflation", "classes has 99 cells", "100", "10 x 10"});
  expectContains(errorOf([&] { inflation.update(window(3, 0.1), std::vector<CellClass>(9)); }),
                 {"Inflation", "narrower than the robot", "robot_radius_m"});
  expectContains(errorOf([&] { inflation.update(window(10, 0.0), std::vector<CellClass>(100)); }),
                 {"Inflation", "resolution_m", "positive"});
  expectContains(errorOf([&] { inflation.update(window(0, 0.1), std::vector<CellClass>()); }),
                 {"Inflation", "window size"});
}
