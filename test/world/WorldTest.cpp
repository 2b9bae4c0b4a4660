#include "hitmap/world/World.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hitmap/common/Error.h"
#include "hitmap/common/Rng.h"

using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::world::World;

namespace {

World flatWorld() { return World("flat", "test", -5.0, -5.0, 200, 200, 0.05); }

}  // namespace

TEST(World, IndexMathRoundTrips) {
  const World w = flatWorld();
  int ix = -1, iy = -1;
  ASSERT_TRUE(w.cellOf(-5.0, -5.0, ix, iy));
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 0);
  ASSERT_TRUE(w.cellOf(0.026, -0.001, ix, iy));
  EXPECT_EQ(ix, 100);
  EXPECT_EQ(iy, 99);
  EXPECT_FALSE(w.cellOf(5.0, 0.0, ix, iy));  // the max edge is outside
  EXPECT_FALSE(w.cellOf(0.0, -5.0001, ix, iy));
  const Vec2 c = w.cellCenter(100, 99);
  EXPECT_NEAR(c.x(), 0.025, 1e-12);
  EXPECT_NEAR(c.y(), -0.025, 1e-12);
  EXPECT_DOUBLE_EQ(w.bounds().max_x, 5.0);
  EXPECT_EQ(w.cellCount(), 40000u);
}

TEST(World, RejectsImpossibleGeometry) {
  EXPECT_THROW(World("w", "src", 0, 0, 10, 10, -0.1), hitmap::Error);
  EXPECT_THROW(World("w", "src", 0, 0, 0, 10, 0.1), hitmap::Error);
  EXPECT_THROW(World("w", "src", NAN, 0, 10, 10, 0.1), hitmap::Error);
}

TEST(World, RayHitsFlatFloorAtAnalyticRange) {
  const World w = flatWorld();
  // From 0.5 m height, 30 degrees down: the floor is at 0.5 / sin(30 deg) = 1.0 m.
  const double a = -M_PI / 6.0;
  const auto hit = w.castRay(Vec3(0.01, 0.02, 0.5), Vec3(std::cos(a), 0.3 * std::cos(a), std::sin(a)).normalized()
                                                         * 1.0, 10.0);
  ASSERT_TRUE(hit.hit);
  const Vec3 d = Vec3(std::cos(a), 0.3 * std::cos(a), std::sin(a)).normalized();
  EXPECT_NEAR(hit.range_m, 0.5 / -d.z(), 1e-9);
  EXPECT_NEAR(hit.point_W.z(), 0.0, 1e-9);
}

TEST(World, RayHitsWallFaceAndTopExactly) {
  World w = flatWorld();
  // A wall of height 1 m whose near face is at x = 2.0 (cells from x = 2.0 to 2.2).
  for (int iy = 0; iy < w.sizeY(); ++iy)
    for (int ix = 140; ix < 144; ++ix) w.setCell(ix, iy, 0.0f, 1.0f);
  const auto face = w.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0), 10.0);
  ASSERT_TRUE(face.hit);
  EXPECT_NEAR(face.range_m, 2.0, 1e-9);
  // Looking down onto the top from 2 m height: z = 2 - t sin(45) reaches 1 m at t = sqrt(2).
  const auto top = w.castRay(Vec3(1.1, 0.0, 2.0), Vec3(1, 0, -1), 10.0);
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.range_m, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(top.point_W.x(), 2.1, 1e-9);
  // Upward ray: nothing to hit.
  EXPECT_FALSE(w.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0.5), 10.0).hit);
  // Max range shorter than the wall.
  EXPECT_FALSE(w.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, 0), 1.99).hit);
}

TEST(World, DiscCollisionFollowsStepLimit) {
  World w = flatWorld();
  w.setCell(100, 100, 0.0f, 0.04f);  // below the default 0.05 m step: passable
  EXPECT_FALSE(w.collidesDisc(w.cellCenter(100, 100), 0.2));
  w.setCell(100, 100, 0.0f, 0.08f);
  EXPECT_TRUE(w.collidesDisc(w.cellCenter(100, 100), 0.2));
  // The disc touches the cell's square only when its edge is closer than the radius.
  const Vec2 c = w.cellCenter(100, 100);
  EXPECT_TRUE(w.collidesDisc(c + Vec2(0.2 + 0.024, 0.0), 0.2));
  EXPECT_FALSE(w.collidesDisc(c + Vec2(0.2 + 0.026, 0.0), 0.2));
  EXPECT_TRUE(w.collidesDisc(Vec2(4.9, 0.0), 0.2));  // leaves the bounds
  EXPECT_EQ(w.blockedCellCount(), 1u);
}

TEST(World, VoidCellsAreBlockedButTransparent) {
  World w = flatWorld();
  for (int iy = 0; iy < w.sizeY(); ++iy) w.setVoid(120, iy);
  EXPECT_TRUE(w.isBlocked(120, 5));
  EXPECT_TRUE(std::isnan(w.surfaceHeight(w.cellCenter(120, 5).x(), 0.0)));
  const auto hit = w.castRay(Vec3(0.0, 0.0, 0.3), Vec3(1, 0, -0.1), 20.0);
  ASSERT_TRUE(hit.hit);  // passes the void column and reaches the floor beyond
  EXPECT_NEAR(hit.range_m, 0.3 / (0.1 / std::sqrt(1.01)), 1e-6);
  EXPECT_EQ(w.voidCellCount(), 200u);
}

TEST(World, RandomRaysNeverPassThroughTallColumns) {
  const std::uint64_t seed = 7;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  World w = flatWorld();
  w.raiseDisc(Vec2(0.0, 0.0), 1.0, 3.0f);
  for (int i = 0; i < 500; ++i) {
    const double yaw = rng.uniform(-M_PI, M_PI);
    const Vec3 origin(4.0 * std::cos(yaw), 4.0 * std::sin(yaw), 1.0);
    const Vec3 dir = (Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 1.0) - origin).normalized();
    const auto hit = w.castRay(origin, dir, 10.0);
    ASSERT_TRUE(hit.hit) << "ray " << i;
    // The ray aims at the column's top: it must stop on the column's side within its radius.
    EXPECT_LE(hit.point_W.head<2>().norm(), 1.0 + 0.05 * std::sqrt(2.0)) << "ray " << i;
  }
}
