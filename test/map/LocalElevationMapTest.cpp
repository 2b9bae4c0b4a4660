#include "hitmap/map/LocalElevationMap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"
#include "hitmap/sim/DepthCamera.h"
#include "hitmap/sim/Lidar.h"
#include "hitmap/world/HeightFieldRayCaster.h"
#include "hitmap/world/World.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"

using hitmap::Iso3;
using hitmap::Pose2;
using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec2i;
using hitmap::Vec3;
using hitmap::map::circularIndex;
using hitmap::map::floorMod;
using hitmap::map::FusionOutcome;
using hitmap::map::fuseHeight;
using hitmap::map::HeightCell;
using hitmap::map::HeightFusionParams;
using hitmap::map::IntegrationStats;
using hitmap::map::LocalElevationMap;
using hitmap::map::pointVariance;
using hitmap::map::robotCellIndex;
using hitmap::map::WindowGrid;
using hitmap::sim::DepthCamera;
using hitmap::sim::Lidar;
using hitmap::sim::SensorFrame;
using hitmap::test::errorOf;
using hitmap::test::expectContains;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::World;

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

LocalElevationMap::Params mapParams(double size_m, double resolution_m) {
  LocalElevationMap::Params p;
  p.size_m = size_m;
  p.resolution_m = resolution_m;
  return p;
}

std::size_t total(const IntegrationStats& s) {
  return s.non_finite + s.outside_window + s.outside_band + s.initialized + s.fused + s.replaced + s.rejected;
}

// The true tops over a map cell's footprint, closed: world cells touching its border count too, because a
// ray that hits a wall face lying on a cell border may round into either cell.
struct Truth {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  bool uniform() const { return lo == hi; }
};

Truth truthOf(const World& w, const WindowGrid& g, int ix, int iy, int dilate_cells = 0) {
  const double eps = 1e-6 + dilate_cells * g.resolution_m;
  const Vec2 lo = g.origin_O + Vec2(ix * g.resolution_m, iy * g.resolution_m) - Vec2(eps, eps);
  const Vec2 hi = g.origin_O + Vec2((ix + 1) * g.resolution_m, (iy + 1) * g.resolution_m) + Vec2(eps, eps);
  const hitmap::Bounds2 b = w.bounds();
  const double r = w.resolution();
  Truth t;
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - b.min_x) / r)));
  const int x1 = std::min(w.sizeX() - 1, static_cast<int>(std::floor((hi.x() - b.min_x) / r)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - b.min_y) / r)));
  const int y1 = std::min(w.sizeY() - 1, static_cast<int>(std::floor((hi.y() - b.min_y) / r)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      t.lo = std::min(t.lo, w.top(x, y));
      t.hi = std::max(t.hi, w.top(x, y));
    }
  return t;
}

// Compares every known cell with the truth: a cell whose footprint has one true top must hold it to
// uniform_tol; any other cell must lie within [lowest - tol, highest + tol] of its footprint's tops.
// Returns the number of known cells.
int expectMatchesTruth(const LocalElevationMap& map, const World& w, float uniform_tol, float mixed_tol) {
  const WindowGrid g = map.grid();
  int known = 0, failures = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      if (!map.isKnown(ix, iy)) continue;
      ++known;
      const Truth t = truthOf(w, g, ix, iy);
      const float h = map.height(ix, iy);
      const bool ok = t.uniform() ? std::abs(h - t.lo) <= uniform_tol
                                  : (h >= t.lo - mixed_tol && h <= t.hi + mixed_tol);
      if (!ok && ++failures <= 5)
        ADD_FAILURE() << "cell (" << ix << ", " << iy << ") at " << g.cellCenter(ix, iy).transpose() << ": height "
                      << h << ", true tops [" << t.lo << ", " << t.hi << "]";
    }
  EXPECT_EQ(failures, 0);
  return known;
}

// 20 x 20 m floor at z = 0 (origin in the middle) with boxes of 0.05-0.45 m, some aligned with the 0.1 m
// map grid and some not, and a clear disc of 1 m around the origin for the robot.
World boxWorld(std::uint64_t seed) {
  World w("boxes", "test", -10.0, -10.0, 400, 400, 0.05);
  Rng rng(seed);
  for (int i = 0; i < 60; ++i) {
    const Vec2 c(rng.uniform(-9.0, 9.0), rng.uniform(-9.0, 9.0));
    if (c.norm() < 1.8) continue;
    w.raiseRect(c, Vec2(rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0)), rng.uniform(-M_PI, M_PI),
                static_cast<float>(rng.uniform(0.05, 0.45)));
  }
  return w;
}

// A point per storage slot with random heights, the same cloud for the map and a reference model.
Cloud randomCellCloud(const WindowGrid& g, Rng& rng, double fill_fraction) {
  Cloud c;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      if (rng.uniform01() >= fill_fraction) continue;
      const Vec2 p = g.cellCenter(ix, iy);
      c.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(rng.uniform(-0.5, 0.5))));
    }
  return c;
}

}  // namespace

// --- Index math ----------------------------------------------------------------------------------------------

TEST(LocalElevationMapIndex, FloorModIsNonNegativeForEitherSign) {
  EXPECT_EQ(floorMod(0, 5), 0);
  EXPECT_EQ(floorMod(7, 5), 2);
  EXPECT_EQ(floorMod(-1, 5), 4);
  EXPECT_EQ(floorMod(-5, 5), 0);
  EXPECT_EQ(floorMod(-6, 5), 4);
  EXPECT_EQ(floorMod(-1073741824LL, 75), ((-1073741824LL % 75) + 75) % 75);
  for (std::int64_t a = -200; a <= 200; ++a)
    for (int n : {1, 3, 50, 75}) {
      const int m = floorMod(a, n);
      ASSERT_GE(m, 0);
      ASSERT_LT(m, n);
      ASSERT_EQ((a - m) % n, 0) << a << " mod " << n;
    }
}

TEST(LocalElevationMapIndex, CircularIndexIsABijectionThatMatchesTheGlobalSlot) {
  for (int n : {3, 4, 50, 75})
    for (int start = 0; start < n; ++start) {
      std::vector<int> seen(static_cast<std::size_t>(n), 0);
      for (int i = 0; i < n; ++i) {
        const int s = circularIndex(i, start, n);
        ASSERT_GE(s, 0);
        ASSERT_LT(s, n);
        ++seen[static_cast<std::size_t>(s)];
        // Window cell i of a window whose origin cell o has floorMod(o, n) == start is global cell o + i.
        for (std::int64_t o : {static_cast<std::int64_t>(start), static_cast<std::int64_t>(start) - 7 * n})
          ASSERT_EQ(s, floorMod(o + i, n));
      }
      for (int k : seen) ASSERT_EQ(k, 1);
    }
}

TEST(LocalElevationMapIndex, RobotCellIsTheCentreForOddSizesAndAboveItForEven) {
  EXPECT_EQ(robotCellIndex(75), 37);  // 37 cells on either side
  EXPECT_EQ(robotCellIndex(50), 25);  // 25 below, 24 above
  EXPECT_EQ(robotCellIndex(3), 1);
}

// After moveTo(p) the robot's cell, by the grid's own cellOf, is (n/2, n/2) and the origin is a whole
// multiple of the resolution, for random positions, both parities of n, including cell borders.
TEST(LocalElevationMap, MoveToPutsTheRobotInTheRobotCellOnAWholeCellOrigin) {
  const std::uint64_t seed = 11;
  SCOPED_TRACE("seed " + std::to_string(seed));
  Rng rng(seed);
  for (const auto& [size, res] : {std::pair{5.0, 0.1}, std::pair{15.0, 0.2}, std::pair{1.0, 0.3333333333333333}}) {
    LocalElevationMap map(mapParams(size, res));
    const int n = map.size();
    EXPECT_EQ(n, static_cast<int>(std::lround(size / res)));
    int exact = 0;
    for (int i = 0; i < 2000; ++i) {
      Vec2 p(rng.uniform(-1000.0, 1000.0), rng.uniform(-1000.0, 1000.0));
      if (i % 3 == 0) p = Vec2(std::round(p.x() / res) * res, std::round(p.y() / res) * res);  // on borders
      map.moveTo(p);
      const WindowGrid g = map.grid();
      int ix = -1, iy = -1;
      ASSERT_TRUE(g.cellOf(p, ix, iy));
      // Exactly the robot cell, except within rounding of a cell border (see the class comment).
      const auto onBorder = [&](double c) { return std::abs(c / res - std::round(c / res)) < 1e-9; };
      if (onBorder(p.x())) ASSERT_LE(std::abs(ix - robotCellIndex(n)), 1) << p.transpose();
      else ASSERT_EQ(ix, robotCellIndex(n)) << p.transpose();
      if (onBorder(p.y())) ASSERT_LE(std::abs(iy - robotCellIndex(n)), 1) << p.transpose();
      else ASSERT_EQ(iy, robotCellIndex(n)) << p.transpose();
      exact += ix == robotCellIndex(n) && iy == robotCellIndex(n);
      ASSERT_EQ(g.origin_O.x(), map.originCell().x() * res);
      ASSERT_EQ(g.origin_O.y(), map.originCell().y() * res);
      ASSERT_EQ(g.size, n);
      ASSERT_EQ(g.resolution_m, res);
    }
    EXPECT_GE(exact, 1333);  // at least every position off the borders
  }
  // A new map is centred on the O origin.
  const LocalElevationMap fresh(mapParams(5.0, 0.1));
  EXPECT_EQ(fresh.originCell(), Vec2i(-25, -25));
}

// --- Fusion of one point ----------------------------------------------------------------------------------------

TEST(HeightFusion, PointVarianceFollowsTheRangeModelWithinTheClamps) {
  HeightFusionParams p;
  p.noise_a_m = 0.02f;
  p.noise_b_per_m = 0.001f;
  p.min_variance_m2 = 1e-4f;
  p.max_variance_m2 = 0.01f;
  EXPECT_FLOAT_EQ(pointVariance(9.0f, p), (0.02f + 0.009f) * (0.02f + 0.009f));  // range 3 m
  EXPECT_FLOAT_EQ(pointVariance(0.0f, p), 0.02f * 0.02f);
  EXPECT_FLOAT_EQ(pointVariance(1e6f, p), 0.01f);  // far: the ceiling
  p.noise_a_m = 0.0f;
  EXPECT_FLOAT_EQ(pointVariance(0.0f, p), 1e-4f);  // noise-free: the floor
}

TEST(HeightFusion, KalmanInsideTheGateReplaceAboveRejectBelow) {
  HeightFusionParams p;
  p.gate_sq = 9.0f;
  p.min_variance_m2 = 1e-6f;
  p.max_variance_m2 = 1.0f;
  HeightCell c;
  EXPECT_EQ(fuseHeight(c, 0.5f, 0.01f, p), FusionOutcome::Initialized);
  EXPECT_EQ(c.height, 0.5f);
  EXPECT_EQ(c.variance, 0.01f);
  EXPECT_EQ(c.count, 1u);
  // Inside the gate (0.1 < 3 * sqrt(0.02)): the variance-weighted mean; equal variances halve.
  EXPECT_EQ(fuseHeight(c, 0.6f, 0.01f, p), FusionOutcome::Fused);
  EXPECT_NEAR(c.height, 0.55f, 1e-6);
  EXPECT_NEAR(c.variance, 0.005f, 1e-8);
  EXPECT_EQ(c.count, 2u);
  // Unequal: h = (v * h0 + v0 * z) / (v0 + v), var = v0 v / (v0 + v).
  EXPECT_EQ(fuseHeight(c, 0.45f, 0.015f, p), FusionOutcome::Fused);
  EXPECT_NEAR(c.height, (0.015 * 0.55 + 0.005 * 0.45) / 0.02, 1e-6);
  EXPECT_NEAR(c.variance, 0.005 * 0.015 / 0.02, 1e-8);
  EXPECT_EQ(c.count, 3u);
  const HeightCell before = c;
  // Far below (0.5 m > 3 sigma of the innovation): ignored, nothing changes.
  EXPECT_EQ(fuseHeight(c, -0.1f, 0.01f, p), FusionOutcome::Rejected);
  EXPECT_EQ(c.height, before.height);
  EXPECT_EQ(c.variance, before.variance);
  EXPECT_EQ(c.count, before.count);
  // Far above: replaces (a wall keeps its top), the count restarts.
  EXPECT_EQ(fuseHeight(c, 1.2f, 0.002f, p), FusionOutcome::Replaced);
  EXPECT_EQ(c.height, 1.2f);
  EXPECT_EQ(c.variance, 0.002f);
  EXPECT_EQ(c.count, 1u);
  // The gate is on the innovation's sigma: 3 * sqrt(0.002 + 0.002) = 0.19; 0.18 above fuses, 0.2 replaces.
  HeightCell d = c;
  EXPECT_EQ(fuseHeight(d, 1.38f, 0.002f, p), FusionOutcome::Fused);
  d = c;
  EXPECT_EQ(fuseHeight(d, 1.40f, 0.002f, p), FusionOutcome::Replaced);
  // The cell variance never drops below the floor.
  p.min_variance_m2 = 1e-3f;
  HeightCell e;
  fuseHeight(e, 0.0f, 1e-3f, p);
  for (int i = 0; i < 10; ++i) fuseHeight(e, 0.0f, 1e-3f, p);
  EXPECT_EQ(e.variance, 1e-3f);
  EXPECT_EQ(e.count, 11u);
}

// --- Parameters and misuse --------------------------------------------------------------------------------------

TEST(LocalElevationMap, RefusesImpossibleParametersNamingThem) {
  using P = LocalElevationMap::Params;
  const auto check = [](P p, const std::string& key, const std::string& what) {
    SCOPED_TRACE(key);
    expectContains(errorOf([&] { LocalElevationMap m(p); }), {"LocalElevationMap", key, what});
  };
  P p;
  p.resolution_m = 0.0; check(p, "resolution_m", "> 0");
  p = P(); p.resolution_m = -0.1; check(p, "resolution_m", "> 0");
  p = P(); p.resolution_m = std::nan(""); check(p, "resolution_m", "finite");
  p = P(); p.size_m = 0.5; check(p, "size_m", ">= 1.0");
  p = P(); p.size_m = 5.05; check(p, "size_m", "whole number of cells");
  p = P(); p.size_m = 1.0; p.resolution_m = 0.5; check(p, "size_m", "at least 3 cells");
  p = P(); p.size_m = 1000.0; p.resolution_m = 0.01; check(p, "size_m", "at most 4096 cells");
  p = P(); p.band_below_m = -1.0; check(p, "band_below_m", ">= 0");
  p = P(); p.band_above_m = INFINITY; check(p, "band_above_m", "finite");
  p = P(); p.mahalanobis_threshold = 0.0; check(p, "mahalanobis_threshold", "> 0");
  p = P(); p.min_variance_m2 = 0.0; check(p, "min_variance_m2", ">= 1e-12");
  p = P(); p.max_variance_m2 = 1e-5; check(p, "max_variance_m2", ">= min_variance_m2");
  p = P(); p.noise_a_m = -0.01; check(p, "noise_a_m", ">= 0");
  p = P(); p.noise_b_per_m = std::nan(""); check(p, "noise_b_per_m", "finite");
  p = P();
  p.surface_side_m = -1e-6;
  check(p, "surface_side_m", "[0, resolution_m / 2]");
  p = P();
  p.surface_side_m = 0.06;
  check(p, "surface_side_m", "[0, resolution_m / 2]");
  p = P();
  p.surface_side_m = std::nan("");
  check(p, "surface_side_m", "[0, resolution_m / 2]");

  // Both parities are fine: 5 m / 0.1 (50 cells) and 15 m / 0.2 (75 cells), and the smallest window.
  EXPECT_EQ(LocalElevationMap(mapParams(5.0, 0.1)).size(), 50);
  EXPECT_EQ(LocalElevationMap(mapParams(15.0, 0.2)).size(), 75);
  EXPECT_EQ(LocalElevationMap(mapParams(1.0, 0.1)).size(), 10);
}

TEST(LocalElevationMap, RefusesBadPosesAndOutOfWindowCells) {
  LocalElevationMap map;
  expectContains(errorOf([&] { map.moveTo(Vec2(std::nan(""), 0.0)); }), {"moveTo", "not finite"});
  expectContains(errorOf([&] { map.moveTo(Vec2(0.0, 1e12)); }), {"moveTo", "too far"});
  Cloud cloud;
  cloud.push_back(pcl::PointXYZ(0.0f, 0.0f, 0.0f));
  Iso3 bad = Iso3::Identity();
  bad.translation().x() = std::nan("");
  expectContains(errorOf([&] { map.integrate(cloud, bad, 0.0); }), {"integrate", "T_O_S", "not finite"});
  expectContains(errorOf([&] { map.integrate(cloud, Iso3::Identity(), INFINITY); }), {"integrate", "base_z_O"});
  expectContains(errorOf([&] { map.integrate(cloud, Iso3::Identity(), 2e6); }), {"integrate", "base_z_O"});
  expectContains(errorOf([&] { map.height(50, 0); }), {"(50, 0)", "outside", "50 x 50"});
  expectContains(errorOf([&] { map.count(0, -1); }), {"(0, -1)", "outside"});
  for (int iy = 0; iy < map.size(); ++iy)
    for (int ix = 0; ix < map.size(); ++ix) ASSERT_FALSE(map.isKnown(ix, iy));  // nothing was written
}

// --- Bad points ---------------------------------------------------------------------------------------------------

TEST(LocalElevationMap, CountsAndDropsBadPointsWithoutWritingThem) {
  LocalElevationMap map;  // 5 m / 0.1 m around the origin: x, y in [-2.5, 2.5)
  map.moveTo(Vec2(0.0, 0.0));
  EXPECT_EQ(map.grid().origin_O, Vec2(-2.5, -2.5));

  const IntegrationStats empty = map.integrate(Cloud(), Iso3::Identity(), 0.0);
  EXPECT_EQ(empty.points_in, 0u);
  EXPECT_EQ(total(empty), 0u);

  const float inf = std::numeric_limits<float>::infinity();
  Cloud c;
  c.push_back(pcl::PointXYZ(kNaN, 0.0f, 0.0f));
  c.push_back(pcl::PointXYZ(0.0f, inf, 0.0f));
  c.push_back(pcl::PointXYZ(0.0f, 0.0f, -inf));
  c.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  c.push_back(pcl::PointXYZ(1e30f, 0.0f, 0.0f));  // far outside
  c.push_back(pcl::PointXYZ(-3e38f, 3e38f, 0.0f));
  c.push_back(pcl::PointXYZ(2.5f, 0.0f, 0.0f));   // the window is half-open: x = 2.5 is out
  c.push_back(pcl::PointXYZ(0.0f, -2.6f, 0.0f));
  c.push_back(pcl::PointXYZ(0.05f, 0.05f, 1.0f));  // above the band (base 0.1 + 0.8)
  c.push_back(pcl::PointXYZ(0.05f, 0.05f, -5.0f));  // below it (base 0.1 - 5)
  c.push_back(pcl::PointXYZ(0.15f, 0.05f, 0.3f));   // good: cell (26, 25)
  c.push_back(pcl::PointXYZ(-2.5f, -2.5f, 0.2f));   // good: corner cell (0, 0)
  // base 0.1 m: the band is [-4.9, 0.9] (in float: the two good points and the rejected ones are clear of it).
  const IntegrationStats s = map.integrate(c, Iso3::Identity(), 0.1);
  EXPECT_EQ(s.points_in, c.size());
  EXPECT_EQ(s.non_finite, 4u);
  EXPECT_EQ(s.outside_window, 4u);
  EXPECT_EQ(s.outside_band, 2u);
  EXPECT_EQ(s.initialized, 2u);
  EXPECT_EQ(s.written(), 2u);
  EXPECT_EQ(total(s), s.points_in);
  int known = 0;
  for (int iy = 0; iy < map.size(); ++iy)
    for (int ix = 0; ix < map.size(); ++ix) known += map.isKnown(ix, iy);
  EXPECT_EQ(known, 2);
  EXPECT_FLOAT_EQ(map.height(26, 25), 0.3f);
  EXPECT_FLOAT_EQ(map.height(0, 0), 0.2f);
  EXPECT_TRUE(std::isnan(map.height(25, 25)));
  EXPECT_TRUE(std::isnan(map.variance(25, 25)));
  EXPECT_EQ(map.count(25, 25), 0u);
  // The default noise model: sigma = 0.018 + 0.0006 * range^2, range from the sensor (here at the origin).
  const float r2 = 0.15f * 0.15f + 0.05f * 0.05f + 0.3f * 0.3f;
  const float sigma = 0.018f + 0.0006f * r2;
  EXPECT_NEAR(map.variance(26, 25), sigma * sigma, 1e-9);
}

// --- Scrolling ----------------------------------------------------------------------------------------------------

// Random moves (fractions of a cell up to more than the window, both ways) with random fills between them:
// every still-covered cell keeps its exact values, every newly covered cell is unknown. The reference is a
// map from global cell to HeightCell kept by the test itself.
TEST(LocalElevationMap, ScrollingKeepsStillCoveredCellsAndClearsTheRest) {
  for (const auto& [size, res] : {std::pair{5.0, 0.1}, std::pair{15.0, 0.2}, std::pair{1.0, 0.25}}) {
    const std::uint64_t seed = 1234;
    SCOPED_TRACE("seed " + std::to_string(seed) + ", window " + std::to_string(size));
    Rng rng(seed);
    LocalElevationMap map(mapParams(size, res));
    const int n = map.size();
    std::map<std::pair<int, int>, HeightCell> reference;  // global cell -> expected content
    Vec2 robot(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
    std::vector<float> h, v;
    for (int step = 0; step < 150; ++step) {
      map.moveTo(robot);
      const Vec2i o = map.originCell();
      // Forget reference cells that left the window.
      for (auto it = reference.begin(); it != reference.end();) {
        const int gx = it->first.first, gy = it->first.second;
        const bool inside = gx >= o.x() && gx < o.x() + n && gy >= o.y() && gy < o.y() + n;
        it = inside ? std::next(it) : reference.erase(it);
      }
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const auto it = reference.find({o.x() + ix, o.y() + iy});
          if (it == reference.end()) {
            ASSERT_FALSE(map.isKnown(ix, iy)) << "step " << step << " cell " << ix << ", " << iy;
          } else {
            ASSERT_EQ(map.count(ix, iy), it->second.count) << "step " << step << " cell " << ix << ", " << iy;
            ASSERT_EQ(map.height(ix, iy), it->second.height);
            ASSERT_EQ(map.variance(ix, iy), it->second.variance);
          }
        }
      // unroll() agrees with the accessors.
      map.unroll(h, v);
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const std::size_t k = map.grid().index(ix, iy);
          if (map.isKnown(ix, iy)) {
            ASSERT_EQ(h[k], map.height(ix, iy));
            ASSERT_EQ(v[k], map.variance(ix, iy));
          } else {
            ASSERT_TRUE(std::isnan(h[k]) && std::isnan(v[k]));
          }
        }

      // Fill part of the window and mirror it in the reference.
      const Cloud cloud = randomCellCloud(map.grid(), rng, 0.3);
      const IntegrationStats s = map.integrate(cloud, Iso3::Identity(), 0.0);
      ASSERT_EQ(s.written() + s.rejected, cloud.size());
      HeightFusionParams fp;
      fp.gate_sq = static_cast<float>(map.params().mahalanobis_threshold * map.params().mahalanobis_threshold);
      fp.min_variance_m2 = static_cast<float>(map.params().min_variance_m2);
      fp.max_variance_m2 = static_cast<float>(map.params().max_variance_m2);
      fp.noise_a_m = static_cast<float>(map.params().noise_a_m);
      fp.noise_b_per_m = static_cast<float>(map.params().noise_b_per_m);
      for (const auto& pt : cloud.points) {
        int ix, iy;
        ASSERT_TRUE(map.grid().cellOf(Vec2(pt.x, pt.y), ix, iy));
        const float r2 = static_cast<float>(Vec3(pt.x, pt.y, pt.z).squaredNorm());
        fuseHeight(reference[{o.x() + ix, o.y() + iy}], pt.z, pointVariance(r2, fp), fp);
      }

      // Next move: mostly within the window, sometimes beyond it, sometimes a fraction of a cell.
      const double reach = (step % 10 == 9) ? 2.5 * size : (step % 3 == 0 ? 0.6 * res : 0.7 * size);
      robot += Vec2(rng.uniform(-reach, reach), rng.uniform(-reach, reach));
    }
  }
}

TEST(LocalElevationMap, UnrollReusesTheCallersVectors) {
  LocalElevationMap map;
  std::vector<float> h, v;
  map.unroll(h, v);
  ASSERT_EQ(h.size(), 2500u);
  ASSERT_EQ(v.size(), 2500u);
  const float* hp = h.data();
  const float* vp = v.data();
  Cloud c;
  c.push_back(pcl::PointXYZ(0.0f, 0.0f, 0.1f));
  map.integrate(c, Iso3::Identity(), 0.0);
  map.unroll(h, v);
  EXPECT_EQ(h.data(), hp);
  EXPECT_EQ(v.data(), vp);
  EXPECT_FLOAT_EQ(h[map.grid().index(25, 25)], 0.1f);
}

// --- Against simulator truth -------------------------------------------------------------------------------------

// Noise-free sensing: every point lies exactly on the true surface, so a cell whose footprint (closed, see
// truthOf) holds a single true top gets it up to float rounding (1 mm is generous). A cell spanning several
// tops (a box edge crossing it, a face on its border) holds points from all of them and must lie between
// the lowest and the highest; the tolerance covers rounding only.
TEST(LocalElevationMap, NoiseFreeDepthCameraAndLidarMatchTheTrueTops) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed);
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params cp;
  cp.pitch_rad = 0.25;  // looks down a little: floor from about 0.3 m on
  cp.mount_height_m = 0.5;
  const DepthCamera camera(caster, cp);
  const Lidar lidar(caster, Lidar::Params());
  Rng rng(seed);
  const std::vector<Pose2> poses = {{0.0, 0.0, 0.0}, {0.0, 0.0, 1.3}, {0.3, -0.2, -2.4}};
  for (const Pose2& pose : poses) {
    SCOPED_TRACE("pose " + std::to_string(pose.x) + ", " + std::to_string(pose.y) + ", " + std::to_string(pose.yaw));
    {
      LocalElevationMap map(mapParams(5.0, 0.1));
      map.moveTo(pose.translation());
      const SensorFrame f = camera.capture(pose, rng);
      const IntegrationStats s = map.integrate(f.cloud, f.T_W_S, w.groundHeight(pose.x, pose.y));
      EXPECT_EQ(total(s), s.points_in);
      EXPECT_EQ(s.non_finite, 0u);
      EXPECT_GT(s.outside_window, 0u);  // the camera sees 5 m, the window holds 2.5 m
      const int known = expectMatchesTruth(map, w, 1e-3f, 1e-3f);
      EXPECT_GT(known, 300);
    }
    {
      LocalElevationMap map(mapParams(15.0, 0.2));
      map.moveTo(pose.translation());
      const SensorFrame f = lidar.capture(pose, rng);
      const IntegrationStats s = map.integrate(f.cloud, f.T_W_S, w.groundHeight(pose.x, pose.y));
      EXPECT_EQ(total(s), s.points_in);
      const int known = expectMatchesTruth(map, w, 1e-3f, 1e-3f);
      EXPECT_GT(known, 1000);  // 32 beams leave rings of unseen cells far out
    }
  }
}

// Replacement in one cell: floor points, then one far above (a wall's top): the cell takes it and keeps
// it against later floor points, which are ignored; a point near the new top fuses with it.
TEST(LocalElevationMap, AHighPointReplacesTheCellAndLowerOnesAreIgnored) {
  LocalElevationMap::Params p;
  p.vertical_span_m = std::numeric_limits<double>::infinity();  // the point-by-point rule alone
  LocalElevationMap map(p);  // cell (25, 25) covers [0, 0.1)^2
  Cloud c;
  for (int i = 0; i < 5; ++i) c.push_back(pcl::PointXYZ(0.02f + 0.01f * i, 0.03f, 0.0f));
  c.push_back(pcl::PointXYZ(0.05f, 0.05f, 0.3f));
  for (int i = 0; i < 3; ++i) c.push_back(pcl::PointXYZ(0.06f, 0.01f * i, 0.001f));
  c.push_back(pcl::PointXYZ(0.07f, 0.02f, 0.305f));
  const IntegrationStats s = map.integrate(c, Iso3::Identity(), 0.0);
  EXPECT_EQ(s.initialized, 1u);
  EXPECT_EQ(s.fused, 5u);
  EXPECT_EQ(s.replaced, 1u);
  EXPECT_EQ(s.rejected, 3u);
  EXPECT_GT(map.height(25, 25), 0.3f);
  EXPECT_LT(map.height(25, 25), 0.305f);
  EXPECT_EQ(map.count(25, 25), 2u);
}

// Seen from above by the lidar (0.5 m mount), a 0.3 m box's top cells hold its top; a 2 m wall is cut by
// the band (0.8 m above the base): its face cells end between the lidar's height and the band's top (the
// face points climb beam by beam; each one far above the estimate replaces it, the last few in-band
// beams are averaged). A face that lies on a cell border may round into either neighbour, so the walls
// here have their faces mid-cell.
TEST(LocalElevationMap, WallsKeepTheirTopAndTheBandCutsTallOnes) {
  World w("walls", "test", -5.0, -5.0, 200, 200, 0.05);
  w.raiseRect(Vec2(2.05, 0.0), Vec2(0.4, 3.0), 0.0, 2.0f);     // x in [1.85, 2.25]: 2 m tall
  w.raiseRect(Vec2(-1.5, 0.0), Vec2(1.0, 1.0), 0.0, 0.3f);     // [-2, -1] x [-0.5, 0.5]
  const HeightFieldRayCaster caster(w);
  const Lidar lidar(caster, Lidar::Params());
  Rng rng(3);
  LocalElevationMap map(mapParams(5.0, 0.1));
  map.moveTo(Vec2(0.0, 0.0));
  const SensorFrame f = lidar.capture(Pose2(0.0, 0.0, 0.0), rng);
  const IntegrationStats s = map.integrate(f.cloud, f.T_W_S, 0.0);
  EXPECT_GT(s.replaced, 0u);
  EXPECT_GT(s.outside_band, 0u);  // face points above 0.8 m
  const WindowGrid g = map.grid();
  int wall_cells = 0, box_cells = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const Vec2 c = g.cellCenter(ix, iy);
      if (c.x() > 1.8 && c.x() < 1.9 && std::abs(c.y()) < 1.0) {  // the cells holding the tall wall's face
        ASSERT_TRUE(map.isKnown(ix, iy)) << c.transpose();
        EXPECT_LE(map.height(ix, iy), 0.8f + 1e-4f) << c.transpose();
        EXPECT_GE(map.height(ix, iy), 0.5f) << c.transpose();
        ++wall_cells;
      }
      if (c.x() > -2.0 && c.x() < -1.0 && std::abs(c.y()) < 0.5 && map.isKnown(ix, iy)) {
        EXPECT_NEAR(map.height(ix, iy), 0.3f, 1e-4f) << c.transpose();
        ++box_cells;
      }
    }
  EXPECT_EQ(wall_cells, 20);
  EXPECT_GE(box_cells, 10);
}

// The lowwall scene (a 0.09 m wall below the sensors): the wall's cells hold its top and the floor seen
// over it stays known at floor height, both with the lidar (15 m / 0.2 m) and with the low depth camera
// (0.12 m mount; the floor reappears 4 wall-distances behind the wall, so a 10 m window is used).
TEST(LocalElevationMap, LowWallLeavesTheFloorBehindItKnown) {
  const World w = hitmap::world::loadWorld("scene:lowwall?seed=2");
  const HeightFieldRayCaster caster(w);
  Rng rng(2);
  // Wall along y = 6 (thickness 0.2: y in [5.9, 6.1]) from x = 0 to 17.9.
  // Per window column within 1 m of the robot: the cells holding part of the wall lie between the floor and
  // its top, and the highest of them holds the top (a cell that got no top point, only the face and the
  // floor in front, holds a blend: GEM's fusion); the floor behind the wall is known at floor height.
  const auto check = [&](const LocalElevationMap& map, const Pose2& pose, double behind_from, double behind_to,
                         int min_columns, int min_floor_cells) {
    const WindowGrid g = map.grid();
    int columns = 0, floor_known = 0;
    for (int ix = 0; ix < g.size; ++ix) {
      if (std::abs(g.cellCenter(ix, 0).x() - pose.x) > 1.0) continue;
      float top = -1.0f;
      for (int iy = 0; iy < g.size; ++iy) {
        const Vec2 c = g.cellCenter(ix, iy);
        if (!map.isKnown(ix, iy)) continue;
        const double y0 = c.y() - 0.5 * g.resolution_m, y1 = c.y() + 0.5 * g.resolution_m;
        if (y1 > 5.91 && y0 < 6.09) {
          EXPECT_GE(map.height(ix, iy), -1e-3f) << c.transpose();
          EXPECT_LE(map.height(ix, iy), 0.09f + 1e-3f) << c.transpose();
          top = std::max(top, map.height(ix, iy));
        } else if (c.y() > behind_from && c.y() < behind_to) {
          EXPECT_NEAR(map.height(ix, iy), 0.0f, 1e-3f) << c.transpose();
          ++floor_known;
        }
      }
      if (top < 0.0f) continue;  // the wall is not in view in this column
      EXPECT_NEAR(top, 0.09f, 1e-3f) << "column x = " << g.cellCenter(ix, 0).x();
      ++columns;
    }
    EXPECT_GE(columns, min_columns);
    EXPECT_GE(floor_known, min_floor_cells);
  };
  {
    SCOPED_TRACE("lidar");
    const Lidar lidar(caster, Lidar::Params());
    const Pose2 pose(3.0, 4.5, M_PI / 2.0);  // the scene's start, facing the wall 1.4 m away
    LocalElevationMap map(mapParams(15.0, 0.2));
    map.moveTo(pose.translation());
    const SensorFrame f = lidar.capture(pose, rng);
    map.integrate(f.cloud, f.T_W_S, w.groundHeight(pose.x, pose.y));
    check(map, pose, 6.3, 10.0, 10, 15);  // 0.2 m cells: 10 columns within 1 m
  }
  {
    SCOPED_TRACE("depth camera");
    const DepthCamera camera(caster, DepthCamera::Params());
    const Pose2 pose(3.0, 5.4, M_PI / 2.0);  // 0.5 m from the wall: the floor shows from y = 8.2 on
    LocalElevationMap map(mapParams(10.0, 0.1));
    map.moveTo(pose.translation());
    const SensorFrame f = camera.capture(pose, rng);
    map.integrate(f.cloud, f.T_W_S, w.groundHeight(pose.x, pose.y));
    check(map, pose, 6.3, 10.4, 7, 50);  // the camera sees 0.8 m of wall
  }
}

// Noisy depth frames from one pose: the mean variance of the observed cells shrinks frame after frame
// towards the floor, and the fused heights of flat cells get closer to the truth than one frame's.
TEST(LocalElevationMap, NoisySensingConvergesOverRepeatedFrames) {
  const std::uint64_t seed = 99;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = boxWorld(seed);
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params cp;
  cp.pitch_rad = 0.25;
  cp.mount_height_m = 0.5;
  cp.noise_a_m = 0.01;
  cp.noise_b_per_m = 0.005;
  const DepthCamera camera(caster, cp);
  LocalElevationMap::Params mp = mapParams(5.0, 0.1);
  mp.noise_a_m = cp.noise_a_m;  // the map knows the sensor's model
  mp.noise_b_per_m = cp.noise_b_per_m;
  mp.min_variance_m2 = 1e-6;
  // Noisy points of one frame span several sigmas in a cell: the vertical-surface rule would take their top.
  mp.vertical_span_m = std::numeric_limits<double>::infinity();
  LocalElevationMap map(mp);
  const Pose2 pose(0.0, 0.0, 0.4);
  map.moveTo(pose.translation());
  Rng rng(seed);
  SensorFrame f;
  double previous_variance = std::numeric_limits<double>::infinity();
  double first_rms = 0.0, last_rms = 0.0;
  const WindowGrid g = map.grid();
  for (int frame = 0; frame < 10; ++frame) {
    camera.capture(pose, rng, f);
    map.integrate(f.cloud, f.T_W_S, 0.0);
    double var_sum = 0.0, err_sq = 0.0;
    int known = 0, flat = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        if (!map.isKnown(ix, iy)) continue;
        ++known;
        var_sum += map.variance(ix, iy);
        EXPECT_GE(map.variance(ix, iy), 1e-6f);
        const Truth t = truthOf(w, g, ix, iy, 1);  // 3 x 3 flat: noisy neighbours' points cannot matter
        if (t.uniform()) {
          err_sq += std::pow(map.height(ix, iy) - t.lo, 2.0);
          ++flat;
        }
      }
    ASSERT_GT(flat, 200);
    const double mean_var = var_sum / known;
    const double rms = std::sqrt(err_sq / flat);
    SCOPED_TRACE("frame " + std::to_string(frame));
    EXPECT_LT(mean_var, previous_variance);
    previous_variance = mean_var;
    if (frame == 0) first_rms = rms;
    last_rms = rms;
  }
  EXPECT_LT(last_rms, 0.6 * first_rms);
  EXPECT_LT(last_rms, 0.01);
}

// Driving 100 m through the box world (moveTo + integrate every 0.2 m, scrolling all the time): the
// memory stays what the constructor allocated, and the map still matches the truth where it is known.
TEST(LocalElevationMap, MemoryIsConstantOverA100MetreDrive) {
  const std::uint64_t seed = 5;
  SCOPED_TRACE("seed " + std::to_string(seed));
  World w("loop", "test", -10.0, -10.0, 400, 400, 0.05);
  Rng rng(seed);
  for (int i = 0; i < 80; ++i) {  // boxes away from the 6 m circle the robot drives
    const Vec2 c(rng.uniform(-9.5, 9.5), rng.uniform(-9.5, 9.5));
    if (std::abs(c.norm() - 6.0) < 1.2) continue;
    w.raiseRect(c, Vec2(rng.uniform(0.2, 1.0), rng.uniform(0.2, 1.0)), rng.uniform(-M_PI, M_PI),
                static_cast<float>(rng.uniform(0.05, 0.6)));
  }
  const HeightFieldRayCaster caster(w);
  DepthCamera::Params cp;
  cp.pitch_rad = 0.25;
  cp.mount_height_m = 0.5;
  const DepthCamera camera(caster, cp);
  LocalElevationMap map(mapParams(5.0, 0.1));
  const std::size_t bytes = map.memoryBytes();
  EXPECT_GE(bytes, 2500 * sizeof(HeightCell));
  const double radius = 6.0, step = 0.2;
  const int frames = static_cast<int>(100.0 / step);
  SensorFrame f;
  double driven = 0.0;
  Vec2 last(radius, 0.0);
  for (int i = 0; i <= frames; ++i) {
    const double a = i * step / radius;
    const Pose2 pose(radius * std::cos(a), radius * std::sin(a), a + M_PI / 2.0);
    driven += (pose.translation() - last).norm();
    last = pose.translation();
    map.moveTo(pose.translation());
    camera.capture(pose, rng, f);
    const IntegrationStats s = map.integrate(f.cloud, f.T_W_S, 0.0);
    ASSERT_EQ(total(s), s.points_in);
    ASSERT_EQ(map.memoryBytes(), bytes) << "frame " << i;
  }
  EXPECT_GT(driven, 99.0);
  EXPECT_GT(expectMatchesTruth(map, w, 1e-3f, 1e-3f), 300);
}

// Two walls whose faces lie on cell boundaries (x = 1.3 and x = -1.3 on the window's 0.1 m cells), each seen face-on
// by the robot between them: with surface_side_m the faces' points are binned on the walls' side, so the floor cells
// in front keep the floor and each wall starts at its face. (At 0 a hit at a face falls on either side as its rounding
// goes, and the floor cell before the face takes the wall's top - here all 12: a door between two such faces reads two
// cells narrower.)
TEST(LocalElevationMap, FacesOnCellBoundariesStayOnTheWallsSide) {
  World w("faces", "test", -5.0, -5.0, 200, 200, 0.05);
  w.raiseRect(Vec2(1.7, 0.6), Vec2(0.8, 0.8), 0.0, 1.0f);    // x in [1.3, 2.1], y in [0.2, 1.0]
  w.raiseRect(Vec2(-1.7, -0.6), Vec2(0.8, 0.8), 0.0, 1.0f);  // x in [-2.1, -1.3], y in [-1.0, -0.2]
  const HeightFieldRayCaster caster(w);
  const DepthCamera camera(caster, DepthCamera::Params());
  for (const double side_m : {1e-6, 0.0}) {
    SCOPED_TRACE("surface_side_m " + std::to_string(side_m));
    Rng rng(1);
    LocalElevationMap::Params p = mapParams(5.0, 0.1);
    p.surface_side_m = side_m;
    LocalElevationMap map(p);
    map.moveTo(Vec2(0.0, 0.0));
    for (const double yaw : {0.0, M_PI}) {
      const SensorFrame f = camera.capture(Pose2(0.0, 0.0, yaw), rng);
      map.integrate(f.cloud, f.T_W_S, 0.0);
    }
    const WindowGrid g = map.grid();
    int floor_cells = 0, wall_cells = 0, wrong = 0;
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const Vec2 c = g.cellCenter(ix, iy);
        if (std::abs(std::abs(c.y()) - 0.6) > 0.3 || c.x() * c.y() < 0.0 || !map.isKnown(ix, iy)) continue;
        if (std::abs(std::abs(c.x()) - 1.25) < 1e-6) {  // in front of a face
          ++floor_cells;
          if (std::abs(map.height(ix, iy)) > 1e-3f || map.isVertical(ix, iy)) ++wrong;
        }
        if (std::abs(std::abs(c.x()) - 1.35) < 1e-6 && map.height(ix, iy) >= 0.5f) ++wall_cells;  // a face's own cell
      }
    EXPECT_EQ(floor_cells, 12);
    if (side_m > 0.0) {
      EXPECT_EQ(wrong, 0);
      EXPECT_EQ(wall_cells, 12);
    } else {
      EXPECT_GT(wrong, 0) << "the boundary error surface_side_m is for did not occur (12 of 12 cells when written)";
    }
  }
}
