#include "hitmap/world/HeightFieldRayCaster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::world::HeightFieldRayCaster;
using hitmap::world::RayHit;
using hitmap::world::World;

namespace {

// An odd-sized world (no power-of-two blocks line up with its edges) with a sloped, bumpy ground, walls,
// pillars, low boxes and void patches.
World randomWorld(std::uint64_t seed) {
  Rng rng(seed);
  World w("random", "test", -3.7, 2.1, 173, 219, 0.05);
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      const Vec2 c = w.cellCenter(ix, iy);
      const float g = static_cast<float>(0.04 * c.x() - 0.03 * c.y() + 0.02 * std::sin(3.0 * c.x()) +
                                         0.005 * rng.uniform01());
      w.setCell(ix, iy, g, g);
    }
  const hitmap::Bounds2 b = w.bounds();
  for (int i = 0; i < 25; ++i) {  // walls of random height and orientation
    const Vec2 c(rng.uniform(b.min_x, b.max_x), rng.uniform(b.min_y, b.max_y));
    w.raiseRectAboveGround(c, Vec2(rng.uniform(0.5, 4.0), rng.uniform(0.05, 0.3)), rng.uniform(-M_PI, M_PI),
                           rng.uniform(0.1, 2.0));
  }
  for (int i = 0; i < 40; ++i) {  // pillars
    const Vec2 c(rng.uniform(b.min_x, b.max_x), rng.uniform(b.min_y, b.max_y));
    w.raiseDisc(c, rng.uniform(0.05, 0.4), static_cast<float>(rng.uniform(0.2, 2.5)));
  }
  for (int i = 0; i < 8; ++i) {  // void patches
    const int x0 = static_cast<int>(rng.uniformInt(0, w.sizeX() - 20));
    const int y0 = static_cast<int>(rng.uniformInt(0, w.sizeY() - 20));
    const int sx = static_cast<int>(rng.uniformInt(1, 19)), sy = static_cast<int>(rng.uniformInt(1, 19));
    for (int iy = y0; iy < y0 + sy; ++iy)
      for (int ix = x0; ix < x0 + sx; ++ix) w.setVoid(ix, iy);
  }
  return w;
}

Vec3 randomDirection(Rng& rng) {
  switch (rng.uniformInt(0, 19)) {  // a few degenerate directions among the random ones
    case 0: return Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);  // level
    case 1: return Vec3(0.0, 0.0, rng.uniform01() < 0.5 ? -1.0 : 1.0);  // vertical
    case 2: return Vec3(rng.uniform01() < 0.5 ? -1.0 : 1.0, 0.0, rng.uniform(-0.5, 0.5));  // along x
    case 3: return Vec3(0.0, rng.uniform01() < 0.5 ? -1.0 : 1.0, rng.uniform(-0.5, 0.5));  // along y
    default: {
      Vec3 d;
      do d = Vec3(rng.gaussian(), rng.gaussian(), rng.gaussian()); while (d.norm() < 1e-3);
      return d * rng.uniform(0.1, 3.0);  // not unit
    }
  }
}

std::string describe(int i, const Vec3& o, const Vec3& d, double range) {
  std::ostringstream s;
  s.precision(17);
  s << "ray " << i << " origin " << o.transpose() << " direction " << d.transpose() << " range " << range;
  return s.str();
}

void expectSameHit(const RayHit& expected, const RayHit& actual) {
  ASSERT_EQ(expected.hit, actual.hit) << "ranges " << expected.range_m << " " << actual.range_m;
  if (!expected.hit) return;
  EXPECT_NEAR(expected.range_m, actual.range_m, 1e-9);
  EXPECT_NEAR((expected.point_W - actual.point_W).norm(), 0.0, 1e-9);
}

}  // namespace

TEST(HeightFieldRayCaster, PyramidHoldsBlockMaxima) {
  const std::uint64_t seed = 11;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = randomWorld(seed);
  const HeightFieldRayCaster caster(w);
  ASSERT_EQ(caster.levels(), 9);  // 219 cells -> 110, 55, 28, 14, 7, 4, 2, 1
  for (int k = 0; k < caster.levels(); ++k) {
    const int n = 1 << k;
    for (int by = 0; by * n < w.sizeY(); by += std::max(1, 7 >> k))
      for (int bx = 0; bx * n < w.sizeX(); bx += std::max(1, 5 >> k)) {
        float expected = -std::numeric_limits<float>::infinity();
        for (int iy = by * n; iy < std::min(w.sizeY(), (by + 1) * n); ++iy)
          for (int ix = bx * n; ix < std::min(w.sizeX(), (bx + 1) * n); ++ix)
            if (!w.isVoid(ix, iy)) expected = std::max(expected, w.top(ix, iy));
        ASSERT_EQ(caster.blockMax(k, bx, by), expected) << "level " << k << " block " << bx << "," << by;
      }
  }
  EXPECT_EQ(caster.blockMax(caster.levels() - 1, 0, 0), static_cast<float>(w.maxTop()));
  EXPECT_THROW(caster.blockMax(0, w.sizeX(), 0), hitmap::Error);
}

TEST(HeightFieldRayCaster, AgreesWithReferenceOnRandomRays) {
  const std::uint64_t seed = 20240611;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = randomWorld(seed);
  const HeightFieldRayCaster caster(w);
  Rng rng(Rng::derive(seed, 1));
  const hitmap::Bounds2 b = w.bounds();
  int hits = 0;
  for (int i = 0; i < 100000; ++i) {
    // Origins mostly inside, some outside the bounds; heights from under the ground to above everything.
    const Vec3 o(rng.uniform(b.min_x - 0.5, b.max_x + 0.5), rng.uniform(b.min_y - 0.5, b.max_y + 0.5),
                 rng.uniform(-0.6, 3.0));
    const Vec3 d = randomDirection(rng);
    const double range = rng.uniformInt(0, 49) == 0 ? std::numeric_limits<double>::infinity() : rng.uniform(0.0, 15.0);
    const RayHit expected = w.castRay(o, d, range);
    const RayHit actual = caster.castRay(o, d, range);
    SCOPED_TRACE(describe(i, o, d, range));
    expectSameHit(expected, actual);
    if (::testing::Test::HasFatalFailure()) return;
    hits += expected.hit;
  }
  // Both outcomes are well represented.
  EXPECT_GT(hits, 30000);
  EXPECT_LT(hits, 90000);
}

// Sensor-like rays from cell centres and corners at 45-degree and lidar-grid azimuths graze cell corners
// exactly; the fast walk still visits the same cells as the cell-by-cell World::castRay (bit-identical ranges).
TEST(HeightFieldRayCaster, CornerGrazingRaysMatchACellByCellWalkExactly) {
  const std::uint64_t seed = 5;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = randomWorld(seed);
  const HeightFieldRayCaster caster(w);
  Rng rng(Rng::derive(seed, 3));
  int hits = 0;
  for (int i = 0; i < 40000; ++i) {
    const int ix = static_cast<int>(rng.uniformInt(0, w.sizeX() - 1));
    const int iy = static_cast<int>(rng.uniformInt(0, w.sizeY() - 1));
    Vec2 c = w.cellCenter(ix, iy);
    if (i % 2) c -= Vec2(0.025, 0.025);  // a cell corner
    const double az = i % 4 < 2 ? (2 * rng.uniformInt(0, 3) + 1) * M_PI / 4 : rng.uniformInt(0, 1799) * 2 * M_PI / 1800;
    const double el = (rng.uniformInt(0, 31) * (41.34 / 31) - 30.67) * M_PI / 180;
    const Vec3 o(c.x(), c.y(), rng.uniform(0.0, 2.0));
    const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const RayHit expected = w.castRay(o, d, 15.0);
    const RayHit actual = caster.castRay(o, d, 15.0);
    SCOPED_TRACE(describe(i, o, d, 15.0));
    ASSERT_EQ(expected.hit, actual.hit);
    ASSERT_EQ(expected.range_m, actual.range_m);
    hits += expected.hit;
  }
  EXPECT_GT(hits, 10000);
  EXPECT_LT(hits, 39000);
}

TEST(HeightFieldRayCaster, FanAgreesWithReferencePerRay) {
  const std::uint64_t seed = 77;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const World w = randomWorld(seed);
  const HeightFieldRayCaster caster(w);
  Rng rng(Rng::derive(seed, 2));
  const hitmap::Bounds2 b = w.bounds();
  int hits = 0, rays = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 o(rng.uniform(b.min_x, b.max_x), rng.uniform(b.min_y, b.max_y), rng.uniform(0.0, 2.0));
    const double az = rng.uniform(-M_PI, M_PI);
    const Vec2 heading = rng.uniformInt(0, 9) == 0 ? Vec2(1.0, 0.0) : Vec2(std::cos(az), std::sin(az)) * 2.0;
    const auto n = static_cast<std::size_t>(rng.uniformInt(1, 40));
    std::vector<double> slopes(n), max_ranges(n);
    for (std::size_t j = 0; j < n; ++j) {
      slopes[j] = std::tan(rng.uniform(-1.4, 1.0));
      max_ranges[j] = rng.uniform(0.0, 12.0);  // unrelated limits: rays stop in any order
    }
    if (rng.uniformInt(0, 4) == 0) slopes.back() = slopes.front();  // equal slopes
    std::sort(slopes.begin(), slopes.end());
    const HeightFieldRayCaster::Fan fan(slopes, max_ranges);
    std::vector<double> range(n);
    caster.castFan(o, heading, fan, range.data());
    const Vec2 h = heading.normalized();
    for (std::size_t j = 0; j < n; ++j) {
      const RayHit expected = w.castRay(o, Vec3(h.x(), h.y(), slopes[j]), max_ranges[j]);
      SCOPED_TRACE("fan " + std::to_string(i) + " ray " + std::to_string(j));
      ASSERT_EQ(expected.hit, range[j] >= 0.0);
      if (expected.hit) {
        EXPECT_NEAR(expected.range_m, range[j], 1e-9);
      }
      hits += expected.hit;
      ++rays;
    }
  }
  EXPECT_GT(hits, rays / 5);
  EXPECT_LT(hits, rays * 4 / 5);
}

TEST(HeightFieldRayCaster, FlatFloorAndWallAnalytic) {
  World w("flat", "test", -5.0, -5.0, 200, 200, 0.05);
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 140; ix < 144; ++ix) w.setCell(ix, iy, 0.0f, 1.0f);  // wall face at x = 2.0
  const HeightFieldRayCaster caster(w);
  const double a = -M_PI / 6.0;
  const RayHit floor = caster.castRay(Vec3(0.01, 0.02, 0.5), Vec3(std::cos(a), 0.0, std::sin(a)), 10.0);
  ASSERT_TRUE(floor.hit);
  EXPECT_NEAR(floor.range_m, 1.0, 1e-9);
  const RayHit face = caster.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0), 10.0);
  ASSERT_TRUE(face.hit);
  EXPECT_NEAR(face.range_m, 2.0, 1e-9);
  const RayHit top = caster.castRay(Vec3(1.1, 0.0, 2.0), Vec3(1, 0, -1), 10.0);
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.range_m, std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(caster.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0), 1.99).hit);
  EXPECT_FALSE(caster.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0.5), 10.0).hit);
  EXPECT_FALSE(caster.castRay(Vec3(9.0, 0.0, 0.3), Vec3(-1, 0, 0), 10.0).hit);  // starts outside
  EXPECT_FALSE(caster.castRay(Vec3(0.0, 0.0, 0.3), Vec3(0, 0, 0), 10.0).hit);   // no direction
}

TEST(HeightFieldRayCaster, RaysPassThroughVoid) {
  World w("void", "test", 0.0, 0.0, 100, 10, 0.1);
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 20; ix < 60; ++ix) w.setVoid(ix, iy);
  for (int iy = 0; iy < w.sizeY(); ++iy) w.setCell(80, iy, 0.0f, 1.0f);
  const HeightFieldRayCaster caster(w);
  // Level ray at 0.5 m crosses the void and stops on the wall at x = 8.0; a steep ray into the void
  // finds no floor there and goes on down to nothing.
  const RayHit wall = caster.castRay(Vec3(0.55, 0.55, 0.5), Vec3(1, 0, 0), 20.0);
  ASSERT_TRUE(wall.hit);
  EXPECT_NEAR(wall.range_m, 8.0 - 0.55, 1e-9);
  EXPECT_FALSE(caster.castRay(Vec3(3.05, 0.55, 0.5), Vec3(0, 0, -1), 20.0).hit);
  EXPECT_TRUE(caster.castRay(Vec3(1.05, 0.55, 0.5), Vec3(0, 0, -1), 20.0).hit);
  // All-void world: nothing at all to hit.
  World empty("empty", "test", 0.0, 0.0, 30, 30, 0.1);
  for (int iy = 0; iy < 30; ++iy)
    for (int ix = 0; ix < 30; ++ix) empty.setVoid(ix, iy);
  const HeightFieldRayCaster empty_caster(empty);
  EXPECT_FALSE(empty_caster.castRay(Vec3(1.5, 1.5, 0.5), Vec3(1, 0.3, -0.4), 20.0).hit);
}

TEST(HeightFieldRayCaster, FanRejectsBadInput) {
  const World w("flat", "test", 0.0, 0.0, 20, 20, 0.1);
  const HeightFieldRayCaster caster(w);
  auto messageOf = [](const std::vector<double>& slopes, const std::vector<double>& ranges) -> std::string {
    try {
      HeightFieldRayCaster::Fan fan(slopes, ranges);
    } catch (const hitmap::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(messageOf({0.1, -0.1}, {5, 5}).find("slopes must be non-decreasing (ray 1)"), std::string::npos);
  EXPECT_NE(messageOf({0.1, NAN}, {5, 5}).find("ray 1 has a non-finite slope"), std::string::npos);
  EXPECT_NE(messageOf({0.1}, {5, 5}).find("1 slopes but 2 max ranges"), std::string::npos);
  const HeightFieldRayCaster::Fan fan({-1.0, 0.2}, {5, 5});
  std::vector<double> range(2);
  try {
    caster.castFan(Vec3(1, 1, 0.5), Vec2(0, 0), fan, range.data());
    FAIL() << "zero heading accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("heading"), std::string::npos) << e.what();
  }
  caster.castFan(Vec3(1, 1, 0.5), Vec2(0, 3), fan, range.data());
  EXPECT_NEAR(range[0], 0.5 * std::sqrt(2.0), 1e-9);  // the floor, 0.5 m out
  EXPECT_EQ(range[1], -1.0);
}
