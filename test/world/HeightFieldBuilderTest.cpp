#include "hitmap/world/HeightFieldBuilder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/common/Rng.h"
#include "support/Expect.h"

using hitmap::Vec2;
using hitmap::Vec3;
using hitmap::world::HeightFieldBuilder;
using hitmap::world::World;

using hitmap::test::errorOf;

namespace {

HeightFieldBuilder::Params params(double resolution_m = 0.1, int min_points = 1) {
  HeightFieldBuilder::Params p;
  p.resolution_m = resolution_m;
  p.min_points = min_points;
  return p;
}

// Cell of (x, y) on a grid with the given origin, computed here independently of World::cellOf.
std::pair<int, int> cellAt(double x, double y, double min_x, double min_y, double res) {
  return {static_cast<int>(std::floor((x - min_x) / res)), static_cast<int>(std::floor((y - min_y) / res))};
}


}  // namespace

// A plane z = z0 + a x + b y sampled at random: every cell's ground is the plane at the cell centre within
// res * |grad| (a cell's lowest point lies at most res/2 (|a| + |b|) from it), and nothing is blocked.
TEST(HeightFieldBuilder, TiltedPlaneGroundFollowsThePlane) {
  const std::uint64_t seed = 11;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  const double z0 = 0.37, a = 0.2, b = -0.1, res = 0.1;
  const auto plane = [&](double x, double y) { return z0 + a * x + b * y; };
  HeightFieldBuilder builder(params(res));
  double min_x = 1e9, min_y = 1e9;
  std::set<std::pair<int, int>> occupied;
  std::vector<Vec2> xy;
  for (int i = 0; i < 200000; ++i) {
    const double x = rng.uniform(-3.0, 7.0), y = rng.uniform(2.0, 10.0);
    ASSERT_TRUE(builder.addPoint(x, y, plane(x, y)));
    xy.emplace_back(x, y);
    min_x = std::min(min_x, x);
    min_y = std::min(min_y, y);
  }
  for (const Vec2& p : xy) occupied.insert(cellAt(p.x(), p.y(), min_x, min_y, res));
  const World w = builder.build("plane", "test");
  EXPECT_DOUBLE_EQ(w.bounds().min_x, min_x);
  EXPECT_DOUBLE_EQ(w.bounds().min_y, min_y);

  const double tol = res * std::hypot(a, b);
  std::size_t checked = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      ASSERT_EQ(w.isVoid(ix, iy), occupied.count({ix, iy}) == 0) << ix << "," << iy;
      if (w.isVoid(ix, iy)) continue;
      const Vec2 c = w.cellCenter(ix, iy);
      ASSERT_NEAR(w.ground(ix, iy), plane(c.x(), c.y()), tol) << ix << "," << iy;
      ASSERT_FALSE(w.isBlocked(ix, iy)) << ix << "," << iy;
      ++checked;
    }
  }
  EXPECT_GT(checked, 7900u);  // 80 m^2 at 0.1 m: 8000 cells, 25 points each on average
}

// A box standing on the plane, sampled on its top face and sides, with the plane sampled under it too (as a
// voxel map or a multi-view scan sees it): inside the footprint top = box top and ground = plane.
TEST(HeightFieldBuilder, BoxOnPlaneGivesBoxTopAndPlaneGround) {
  const std::uint64_t seed = 12;
  SCOPED_TRACE("seed " + std::to_string(seed));
  hitmap::Rng rng(seed);
  const double a = 0.1, b = 0.05, res = 0.1, box_top = 1.2;
  const auto plane = [&](double x, double y) { return 0.5 + a * x + b * y; };
  const double bx0 = 2.0, bx1 = 3.0, by0 = 1.0, by1 = 1.6;
  HeightFieldBuilder builder(params(res));
  builder.addPoint(0.0, 0.0, plane(0, 0));  // fixes the origin at (0, 0)
  builder.addPoint(4.99, 2.99, plane(4.99, 2.99));  // 50 x 30 cells
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.uniform(0.0, 5.0), y = rng.uniform(0.0, 3.0);
    builder.addPoint(x, y, plane(x, y));
  }
  for (double x = bx0; x <= bx1 + 1e-9; x += 0.02)
    for (double y = by0; y <= by1 + 1e-9; y += 0.02) builder.addPoint(x, y, box_top);
  for (int i = 0; i < 20000; ++i) {  // the four sides, from the plane up to the top
    const double t = rng.uniform01();
    const double x = (i % 4 < 2) ? bx0 + t * (bx1 - bx0) : (i % 4 == 2 ? bx0 : bx1);
    const double y = (i % 4 < 2) ? (i % 4 == 0 ? by0 : by1) : by0 + t * (by1 - by0);
    builder.addPoint(x, y, rng.uniform(plane(x, y), box_top));
  }
  const World w = builder.build("box", "test");
  ASSERT_DOUBLE_EQ(w.bounds().min_x, 0.0);
  ASSERT_DOUBLE_EQ(w.bounds().min_y, 0.0);

  const double tol = res * std::hypot(a, b);
  int inside = 0, outside = 0;
  for (int iy = 0; iy < w.sizeY(); ++iy) {
    for (int ix = 0; ix < w.sizeX(); ++ix) {
      const double x0 = ix * res, y0 = iy * res;  // the cell's square
      const Vec2 c = w.cellCenter(ix, iy);
      ASSERT_FALSE(w.isVoid(ix, iy));
      // Cells the box's sides cross hold side points just above the plane, within the ground band.
      const bool side = x0 <= bx1 + 1e-9 && x0 + res >= bx0 - 1e-9 && y0 <= by1 + 1e-9 && y0 + res >= by0 - 1e-9 &&
                        !(x0 >= bx0 + 1e-9 && x0 + res <= bx1 - 1e-9 && y0 >= by0 + 1e-9 && y0 + res <= by1 - 1e-9);
      if (!side) {
        EXPECT_NEAR(w.ground(ix, iy), plane(c.x(), c.y()), tol) << ix << "," << iy;
      }
      if (x0 >= bx0 - 1e-9 && x0 + res <= bx1 + 1e-9 && y0 >= by0 - 1e-9 && y0 + res <= by1 + 1e-9) {
        EXPECT_FLOAT_EQ(w.top(ix, iy), static_cast<float>(box_top)) << ix << "," << iy;
        EXPECT_TRUE(w.isBlocked(ix, iy));
        ++inside;
      } else if (x0 + res < bx0 || x0 > bx1 || y0 + res < by0 || y0 > by1) {
        EXPECT_FALSE(w.isBlocked(ix, iy)) << ix << "," << iy;
        ++outside;
      }
    }
  }
  EXPECT_EQ(inside, 10 * 6);
  EXPECT_GT(outside, 1300);
}

// A corridor under a ceiling: floor at z = 0.2, walls 0.2 m thick along y = 0 and y = 2, a ceiling at
// 2.5 m over everything and a beam at 1.3 m across the corridor. With the 1.0 m cut the corridor is free and
// the walls are blocked; with a 3.0 m cut the ceiling counts and the whole corridor is blocked.
TEST(HeightFieldBuilder, CeilingCutKeepsCorridorFree) {
  const std::uint64_t seed = 13;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto build = [&](double ceiling_m) {
    hitmap::Rng rng(seed);
    auto p = params(0.1);
    p.ceiling_m = ceiling_m;
    HeightFieldBuilder builder(p);
    for (int i = 0; i < 60000; ++i) {
      const double x = rng.uniform(0.0, 6.0), y = rng.uniform(0.0, 2.2);
      builder.addPoint(x, y, 0.2);
      builder.addPoint(x, y, 2.7);
      if (y < 0.2 || y >= 2.0) builder.addPoint(x, y, rng.uniform(0.2, 2.7));
      if (x >= 3.0 && x < 3.2) builder.addPoint(x, y, 1.5);
    }
    builder.addPoint(0.0, 0.0, 0.2);
    return builder.build("corridor", "test");
  };
  const World cut = build(1.0);
  const World no_cut = build(3.0);
  ASSERT_EQ(cut.sizeY(), 22);
  for (int iy = 0; iy < cut.sizeY(); ++iy) {
    for (int ix = 0; ix < cut.sizeX(); ++ix) {
      const bool wall = iy < 2 || iy >= 20;
      ASSERT_FALSE(cut.isVoid(ix, iy));
      EXPECT_EQ(cut.isBlocked(ix, iy), wall) << ix << "," << iy;
      if (wall) {  // wall points just above the floor fall into the ground band
        EXPECT_GE(cut.ground(ix, iy), 0.2f);
        EXPECT_LE(cut.ground(ix, iy), 0.3f);
        EXPECT_LT(cut.top(ix, iy), cut.ground(ix, iy) + 1.0f);
        EXPECT_GT(cut.top(ix, iy), 1.0f);
      } else {
        EXPECT_FLOAT_EQ(cut.ground(ix, iy), 0.2f);
        EXPECT_FLOAT_EQ(cut.top(ix, iy), 0.2f);
      }
      EXPECT_TRUE(no_cut.isBlocked(ix, iy)) << ix << "," << iy;
    }
  }
}

// One point 0.8 m under a floor: with min_points = 1 it is the ground (the cell looks like a pit wall);
// with min_points = 3 the dense floor above it is the ground and the outlier is counted as rejected.
TEST(HeightFieldBuilder, IsolatedLowOutlierDoesNotSetGroundWithMinPoints) {
  const std::uint64_t seed = 14;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const auto build = [&](int min_points, HeightFieldBuilder::Stats* stats) {
    hitmap::Rng rng(seed);
    HeightFieldBuilder builder(params(0.1, min_points));
    for (int iy = 0; iy < 10; ++iy)
      for (int ix = 0; ix < 10; ++ix)
        for (int k = 0; k < 20; ++k)
          builder.addPoint((ix + rng.uniform01()) * 0.1, (iy + rng.uniform01()) * 0.1, rng.uniform(-0.01, 0.01));
    builder.addPoint(0.0, 0.0, 0.0);  // origin (0, 0), 10 x 10 cells
    builder.addPoint(0.999, 0.999, 0.0);
    builder.addPoint(0.45, 0.55, -0.8);  // cell (4, 5)
    World w = builder.build("outlier", "test");
    *stats = builder.stats();
    return w;
  };
  HeightFieldBuilder::Stats s1, s3;
  const World w1 = build(1, &s1);
  const World w3 = build(3, &s3);
  EXPECT_FLOAT_EQ(w1.ground(4, 5), -0.8f);
  EXPECT_TRUE(w1.isBlocked(4, 5));
  EXPECT_NEAR(w3.ground(4, 5), 0.0, 0.01);
  EXPECT_FALSE(w3.isBlocked(4, 5));
  EXPECT_EQ(w3.blockedCellCount(), 0u);
  EXPECT_EQ(s3.samples_below_ground, 1u);
  EXPECT_EQ(s1.samples_below_ground, 0u);
  // A cell with fewer points than min_points in any band has no dense surface: void.
  HeightFieldBuilder sparse(params(0.1, 3));
  sparse.addPoint(0.05, 0.05, 0.0);
  sparse.addPoint(0.06, 0.05, 0.5);
  sparse.addPoint(0.07, 0.05, 1.0);
  const World ws = sparse.build("sparse", "test");
  EXPECT_TRUE(ws.isVoid(0, 0));
}

// Two patches of points with a gap: the gap's cells, and cells with no point inside the bounds, are void.
TEST(HeightFieldBuilder, CellsWithoutPointsAreVoid) {
  HeightFieldBuilder builder(params(0.5));
  for (double x = 0.1; x < 1.0; x += 0.2)
    for (double y = 0.1; y < 1.0; y += 0.2) builder.addPoint(x, y, 0.0);  // cells (0..1, 0..1)
  builder.addPoint(4.9, 2.9, 0.3);                                         // cell (9, 5)
  const World w = builder.build("patches", "test");
  ASSERT_EQ(w.sizeX(), 10);
  ASSERT_EQ(w.sizeY(), 6);
  EXPECT_EQ(w.voidCellCount(), 60u - 5u);
  EXPECT_FALSE(w.isVoid(1, 1));
  EXPECT_FALSE(w.isVoid(9, 5));
  EXPECT_FLOAT_EQ(w.ground(9, 5), 0.3f);
  EXPECT_TRUE(w.isVoid(5, 3));
  EXPECT_TRUE(w.isBlocked(5, 3));
  EXPECT_TRUE(std::isnan(w.groundHeight(2.6, 1.7)));
}

// Bounds: origin at the min point; enough cells that the max point falls inside, also when the extent is an
// exact multiple of the resolution (then the max point opens one more cell). A box's max edge is exclusive.
TEST(HeightFieldBuilder, BoundsAreExact) {
  {
    HeightFieldBuilder builder(params(0.25));
    builder.addPoint(-1.0, 2.0, 0.0);
    builder.addPoint(0.0, 2.3, 0.0);  // x extent 1.0 = 4 cells exactly; y extent 0.3 -> 2 cells
    const World w = builder.build("bounds", "test");
    EXPECT_DOUBLE_EQ(w.bounds().min_x, -1.0);
    EXPECT_DOUBLE_EQ(w.bounds().min_y, 2.0);
    EXPECT_EQ(w.sizeX(), 5);
    EXPECT_EQ(w.sizeY(), 2);
    EXPECT_DOUBLE_EQ(w.bounds().max_x, 0.25);
    int ix = -1, iy = -1;
    ASSERT_TRUE(w.cellOf(0.0, 2.3, ix, iy));
    EXPECT_EQ(ix, 4);
    EXPECT_EQ(iy, 1);
    EXPECT_FALSE(w.isVoid(4, 1));
  }
  {
    HeightFieldBuilder builder(params(0.1));
    builder.addBox(Vec3(0.0, 0.0, 0.0), Vec3(0.8, 0.4, 0.1), 0.1);  // ends exactly on a cell edge
    const World w = builder.build("box", "test");
    EXPECT_EQ(w.sizeX(), 8);
    EXPECT_EQ(w.sizeY(), 4);
    EXPECT_EQ(w.voidCellCount(), 0u);
  }
  {
    HeightFieldBuilder builder(params(0.1));
    builder.addPoint(0.5, 0.5, 0.0);  // one point: one cell
    const World w = builder.build("one", "test");
    EXPECT_EQ(w.sizeX(), 1);
    EXPECT_EQ(w.sizeY(), 1);
  }
}

// Voxel boxes: a coarse 0.32 m leaf (4 voxels of 0.08 m a side) gives the same world as its 64 finest voxels,
// covers every cell under its footprint, and on cells finer than the voxel leaves no holes.
TEST(HeightFieldBuilder, BoxesCoverTheirFootprint) {
  const double v = 0.08;
  HeightFieldBuilder coarse(params(0.1)), fine(params(0.1));
  coarse.addBox(Vec3(0.0, 0.0, -0.08), Vec3(0.32, 0.32, 0.24), v);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        fine.addBox(Vec3(i * v, j * v, -0.08 + k * v), Vec3((i + 1) * v, (j + 1) * v, -0.08 + (k + 1) * v), v);
  const World wc = coarse.build("coarse", "test");
  const World wf = fine.build("fine", "test");
  ASSERT_EQ(wc.sizeX(), 4);  // [0, 0.32) needs 4 cells of 0.1
  ASSERT_EQ(wf.sizeX(), 4);
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) {
      // Cell 3 spans [0.3, 0.4): it holds neither a voxel centre (0.04 .. 0.28) nor lies its centre in the box.
      const bool covered = ix < 3 && iy < 3;
      EXPECT_EQ(wc.isVoid(ix, iy), !covered) << ix << "," << iy;
      EXPECT_EQ(wf.isVoid(ix, iy), !covered) << ix << "," << iy;
      if (!covered) continue;
      EXPECT_FLOAT_EQ(wc.ground(ix, iy), 0.04f);  // top of the band [-0.04, 0.06] of voxel centres
      EXPECT_FLOAT_EQ(wc.top(ix, iy), 0.20f);      // highest voxel centre
      EXPECT_FLOAT_EQ(wf.ground(ix, iy), wc.ground(ix, iy));
      EXPECT_FLOAT_EQ(wf.top(ix, iy), wc.top(ix, iy));
    }
  }
  // 0.02 m cells under one 0.08 m voxel: all 16 cells take it, not only the one holding its centre.
  HeightFieldBuilder small(params(0.02));
  small.addBox(Vec3(1.0, 1.0, 0.0), Vec3(1.08, 1.08, 0.08), v);
  const World ws = small.build("small", "test");
  ASSERT_EQ(ws.sizeX(), 4);
  ASSERT_EQ(ws.sizeY(), 4);
  EXPECT_EQ(ws.voidCellCount(), 0u);
  EXPECT_FLOAT_EQ(ws.ground(0, 3), 0.04f);
}

// Hole filling is off by default; fill_holes = 5 fills a single missing floor cell as floor and a gap in a
// wall as wall (lowest neighbouring ground, highest neighbouring top), and leaves the map's edge alone.
TEST(HeightFieldBuilder, HoleFillingIsOptionalAndConservative) {
  const auto build = [](int fill) {
    auto p = params(0.1);
    p.fill_holes = fill;
    HeightFieldBuilder builder(p);
    for (int iy = 0; iy < 10; ++iy) {
      for (int ix = 0; ix < 10; ++ix) {
        if ((ix == 3 && iy == 3) || (ix == 7 && iy == 5) || (ix == 0 && iy == 9)) continue;  // holes
        const double top = ix == 7 ? 0.6 : 0.0;                                               // a wall at ix = 7
        builder.addPoint((ix + 0.5) * 0.1, (iy + 0.5) * 0.1, 0.0);
        builder.addPoint((ix + 0.5) * 0.1, (iy + 0.5) * 0.1, top);
      }
    }
    builder.addPoint(0.0, 0.0, 0.0);
    builder.addPoint(0.99, 0.99, 0.0);
    World w = builder.build("holes", "test");
    return std::make_pair(std::move(w), builder.stats());
  };
  const auto [off, off_stats] = build(0);
  EXPECT_TRUE(off.isVoid(3, 3));
  EXPECT_TRUE(off.isVoid(7, 5));
  EXPECT_EQ(off_stats.cells_filled, 0u);
  const auto [on, on_stats] = build(5);
  EXPECT_FALSE(on.isVoid(3, 3));
  EXPECT_FALSE(on.isBlocked(3, 3));
  EXPECT_FALSE(on.isVoid(7, 5));
  EXPECT_TRUE(on.isBlocked(7, 5));
  EXPECT_FLOAT_EQ(on.top(7, 5), 0.6f);
  EXPECT_TRUE(on.isVoid(0, 9));  // a corner cell has only 3 neighbours
  EXPECT_EQ(on_stats.cells_filled, 2u);
}

TEST(HeightFieldBuilder, OptionsAreCheckedNamingFileAndKey) {
  hitmap::Options ok("f.pcd");
  ok.set("resolution", "0.2");
  ok.set("ceiling", "1.5");
  ok.set("min_points", "4");
  ok.set("ground_band", "0.05");
  ok.set("fill_holes", "6");
  const auto p = HeightFieldBuilder::paramsFromOptions(ok, "f.pcd", 1);
  EXPECT_DOUBLE_EQ(p.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(p.ceiling_m, 1.5);
  EXPECT_EQ(p.min_points, 4);
  EXPECT_DOUBLE_EQ(p.ground_band_m, 0.05);
  EXPECT_EQ(p.fill_holes, 6);
  EXPECT_NO_THROW(ok.requireAllUsed());
  EXPECT_EQ(HeightFieldBuilder::paramsFromOptions(hitmap::Options("f"), "f", 7).min_points, 7);

  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"resolution", "0"}, {"resolution", "-0.1"}, {"ceiling", "0"}, {"min_points", "0"},
           {"ground_band", "-1"}, {"fill_holes", "9"}}) {
    hitmap::Options bad("dir/f.pcd");
    bad.set(key, value);
    const std::string message = errorOf([&] { HeightFieldBuilder::paramsFromOptions(bad, "dir/f.pcd", 1); });
    EXPECT_NE(message.find("dir/f.pcd"), std::string::npos) << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
  }
  HeightFieldBuilder empty(params());
  const std::string message = errorOf([&] { empty.build("e", "dir/e.pcd"); });
  EXPECT_NE(message.find("dir/e.pcd"), std::string::npos) << message;
  EXPECT_NE(message.find("no points"), std::string::npos) << message;
  EXPECT_FALSE(empty.addPoint(NAN, 0.0, 0.0));
  EXPECT_FALSE(empty.addPoint(0.0, INFINITY, 0.0));
  EXPECT_TRUE(empty.empty());
}
