#include "hitmap/map/Traversability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/common/Rng.h"
#include "hitmap/world/WorldLoader.h"
#include "hitmap/world/scenes/SlopesScene.h"

using hitmap::Rng;
using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::Traversability;
using hitmap::map::WindowGrid;

namespace {

constexpr double kDeg = M_PI / 180.0;

WindowGrid makeGrid(int size, double res, Vec2 origin = Vec2::Zero()) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = res;
  g.origin_O = origin;
  return g;
}

// Heights from a function of the cell centre.
std::vector<float> field(const WindowGrid& g, const std::function<double(const Vec2&, int, int)>& f) {
  std::vector<float> h(g.cellCount());
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) h[g.index(ix, iy)] = static_cast<float>(f(g.cellCenter(ix, iy), ix, iy));
  return h;
}

struct Config {
  int size;
  double res;
};
const Config kConfigs[] = {{50, 0.1}, {75, 0.2}};  // simulation and real-world-like windows

}  // namespace

TEST(Traversability, FlatFloorWithCentimetreNoiseIsTraversable) {
  for (const Config& c : kConfigs)
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", res " + std::to_string(c.res));
      const WindowGrid g = makeGrid(c.size, c.res, Vec2(-2.0, 7.0));
      Traversability t(Traversability::Params{});
      // Uniform noise within +-1 cm, on a floor 0.3 m above the odometry origin.
      Rng rng(seed);
      t.update(g, field(g, [&](const Vec2&, int, int) { return 0.3 + rng.uniform(-0.01, 0.01); }),
               std::vector<float>(g.cellCount(), 1e-4f));
      EXPECT_EQ(t.counts().traversable, g.cellCount());
      for (std::size_t i = 0; i < g.cellCount(); ++i) {
        EXPECT_LT(t.slope_rad()[i], 5.0 * kDeg);  // corners fit 9 cells only
        EXPECT_LE(t.roughness_m()[i], 0.02f);
        EXPECT_LE(t.step_m()[i], 0.025f);  // two cells within +-1 cm, plus the small fitted tilt
      }
      // Gaussian noise of stddev 0.5 cm (fused-height level): clean. Stddev 1 cm: the single-cell step test
      // fires on a few tenths of a percent of the cells (Traversability.h, "Noise").
      Rng g1(seed), g2(seed + 100);
      t.update(g, field(g, [&](const Vec2&, int, int) { return g1.gaussian(0.0, 0.005); }), {});
      EXPECT_EQ(t.counts().traversable, g.cellCount());
      t.update(g, field(g, [&](const Vec2&, int, int) { return g2.gaussian(0.0, 0.01); }), {});
      EXPECT_GE(t.counts().traversable, static_cast<std::size_t>(0.99 * g.cellCount()));
      EXPECT_EQ(t.counts().non_traversable, t.counts().step_refused);  // only the step, never the score
    }
}

TEST(Traversability, PlanarRampsRecoverTheirSlopeAndClassifyByIt) {
  for (const Config& c : kConfigs)
    for (double deg : {5.0, 10.0, 15.0, 35.0, 40.0, 45.0}) {
      const std::uint64_t seed = 10 + static_cast<std::uint64_t>(deg);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", slope " + std::to_string(deg) + " deg, res " +
                   std::to_string(c.res));
      Rng rng(seed);
      const double azimuth = rng.uniform(-M_PI, M_PI), offset = rng.uniform(-1.0, 1.0);
      const Vec2 dir(std::cos(azimuth), std::sin(azimuth));
      const WindowGrid g = makeGrid(c.size, c.res, Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)));
      Traversability t(Traversability::Params{});
      t.update(g, field(g, [&](const Vec2& p, int, int) { return offset + std::tan(deg * kDeg) * dir.dot(p); }), {});
      const CellClass expected = deg <= 15.0 ? CellClass::Traversable : CellClass::NonTraversable;
      // Every cell, the clipped windows at the border included: a plane is fitted exactly.
      for (std::size_t i = 0; i < g.cellCount(); ++i) {
        ASSERT_NEAR(t.slope_rad()[i], deg * kDeg, 0.5 * kDeg) << "cell " << i;
        ASSERT_EQ(t.classes()[i], expected) << "cell " << i;
        ASSERT_LT(t.step_m()[i], 1e-3f);  // a plane has no step, however steep
        ASSERT_LT(t.roughness_m()[i], 1e-4f);  // the plane at the centre, also in clipped windows
      }
      // Roughness 0, so the score is the slope term plus 0.5 (corner included).
      for (std::size_t i : {std::size_t{0}, g.index(c.size / 2, c.size / 2)})
        EXPECT_NEAR(t.score()[i], 0.5 * (1.0 - deg * kDeg / 0.6) + 0.5, 1e-4);
    }
}

TEST(Traversability, GentleRampBetweenFloorAndPlateauIsTraversableAcrossItsKinks) {
  // Floor, a 15 deg ramp, a plateau: the foot and head are kinks where the window sees two planes.
  for (const Config& c : kConfigs) {
    SCOPED_TRACE("res " + std::to_string(c.res));
    const WindowGrid g = makeGrid(c.size, c.res);
    const double x0 = 0.3 * c.size * c.res, x1 = 0.7 * c.size * c.res;
    Traversability t(Traversability::Params{});
    const double grade = std::tan(15 * kDeg);
    t.update(g, field(g, [&](const Vec2& p, int, int) { return grade * (std::clamp(p.x(), x0, x1) - x0); }), {});
    EXPECT_EQ(t.counts().traversable, g.cellCount());
  }
}

TEST(Traversability, LowWallIsNonTraversableBumpIsNotAndFloorBehindTheWallIsTraversable) {
  for (const Config& c : kConfigs)
    for (int thickness : {1, 2}) {
      const std::uint64_t seed = 40 + thickness;
      SCOPED_TRACE("seed " + std::to_string(seed) + ", wall " + std::to_string(thickness) + " cells, res " +
                   std::to_string(c.res));
      const WindowGrid g = makeGrid(c.size, c.res);
      const int wall_x = c.size / 3;
      // Two bumps of 0.03 m (below the 0.05 m step limit): a single cell and a 3 x 3 patch.
      const int bx = 2 * c.size / 3, by1 = c.size / 4, by2 = 3 * c.size / 4;
      auto isWall = [&](int ix) { return ix >= wall_x && ix < wall_x + thickness; };
      auto isBump = [&](int ix, int iy) {
        return (ix == bx && iy == by1) || (std::abs(ix - bx) <= 1 && std::abs(iy - by2) <= 1);
      };
      Rng rng(seed);
      const auto h = field(g, [&](const Vec2&, int ix, int iy) {
        const double noise = rng.gaussian(0.0, 0.002);
        return noise + (isWall(ix) ? 0.09 : isBump(ix, iy) ? 0.03 : 0.0);
      });
      Traversability t(Traversability::Params{});
      t.update(g, h, {});
      for (int iy = 0; iy < c.size; ++iy)
        for (int ix = 0; ix < c.size; ++ix) {
          const CellClass k = t.classAt(ix, iy);
          if (isWall(ix)) {
            ASSERT_EQ(k, CellClass::NonTraversable) << ix << "," << iy;
          } else if (ix < wall_x - 2 || ix >= wall_x + thickness + 2) {  // floor (and bumps) off the wall's window
            ASSERT_EQ(k, CellClass::Traversable) << ix << "," << iy;
          }
        }
      // The wall is refused by its step: both sides of the edge measure at least 0.7 of its height.
      EXPECT_GE(t.step_m()[g.index(wall_x, c.size / 2)], 0.7 * 0.09 - 0.01);
      EXPECT_GE(t.step_m()[g.index(wall_x - 1, c.size / 2)], 0.7 * 0.09 - 0.01);
      EXPECT_NEAR(t.step_m()[g.index(bx, by1)], 0.03, 0.01);
    }
}

TEST(Traversability, FloorBesideATallWallIsTraversableFromTheSecondCellOnAndThePlainFitRefusesIt) {
  for (const Config& c : kConfigs)
    for (double wall_h : {0.09, 1.0}) {
      const std::uint64_t seed = 60;
      SCOPED_TRACE("seed " + std::to_string(seed) + ", wall " + std::to_string(wall_h) + " m, res " +
                   std::to_string(c.res));
      const WindowGrid g = makeGrid(c.size, c.res);
      const int wall_x = c.size / 2, thickness = 3;
      auto isWall = [&](int ix) { return ix >= wall_x && ix < wall_x + thickness; };
      Rng rng(seed);
      const auto h = field(g, [&](const Vec2&, int ix, int) {
        return rng.gaussian(0.0, 0.002) + (isWall(ix) ? wall_h : 0.0);
      });
      Traversability robust(Traversability::Params{});
      Traversability::Params plain_params;
      plain_params.fit_exclude_above_m = std::numeric_limits<double>::infinity();
      Traversability plain(plain_params);
      robust.update(g, h, {});
      plain.update(g, h, {});
      const int k = Traversability::Params{}.window_radius_cells;
      for (int iy = k; iy < c.size - k; ++iy)
        for (int ix = k; ix < c.size - k; ++ix) {
          const int left = wall_x - ix, right = ix - (wall_x + thickness - 1);  // cells to the wall, per side
          const int gap = std::max(left, right);
          if (isWall(ix)) {
            // The top's edges see the floor below them (never left out); its middle is a flat top the
            // robot cannot reach, judged on its own surface.
            if (ix == wall_x || ix == wall_x + thickness - 1) {
              ASSERT_EQ(robust.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
            }
          } else if (gap == 1) {  // the foot: refused by its step in both
            ASSERT_EQ(robust.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
            ASSERT_EQ(plain.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
          } else {
            ASSERT_EQ(robust.classAt(ix, iy), CellClass::Traversable) << ix << "," << iy;
            if (gap <= k && wall_h > 0.5) {  // a tall wall inside the plain fit's window: sloped, refused
              ASSERT_EQ(plain.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
            }
          }
        }
      if (wall_h > 0.5) {  // a low wall leaves the plain fit's score good: nothing to fit again
        EXPECT_GT(robust.counts().refit, 0u);
      }
      EXPECT_EQ(plain.counts().refit, 0u);
    }
}

TEST(Traversability, DiagonalLowWallIsNonTraversable) {
  for (const Config& c : kConfigs) {
    SCOPED_TRACE("seed 43, res " + std::to_string(c.res));
    const WindowGrid g = makeGrid(c.size, c.res);
    Rng rng(43);
    // 0.09 m high along the diagonal, |ix - iy| <= 1: about 0.2 m thick across at 0.1 m.
    const auto h = field(g, [&](const Vec2&, int ix, int iy) {
      return rng.gaussian(0.0, 0.002) + (std::abs(ix - iy) <= 1 ? 0.09 : 0.0);
    });
    Traversability t(Traversability::Params{});
    t.update(g, h, {});
    for (int iy = 0; iy < c.size; ++iy)
      for (int ix = 0; ix < c.size; ++ix) {
        const int off = std::abs(ix - iy);
        // At the window's corners the wall runs out of the window: its far side is not there to see.
        const bool corner = std::min(ix, iy) < 2 || std::max(ix, iy) >= c.size - 2;
        if (off <= 1 && !corner) {
          ASSERT_EQ(t.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
        } else if (off >= 5) {
          ASSERT_EQ(t.classAt(ix, iy), CellClass::Traversable) << ix << "," << iy;
        }
      }
  }
}

TEST(Traversability, UnknownStaysUnknownAndSparseCellsAreUnknown) {
  const WindowGrid g = makeGrid(30, 0.1);
  std::vector<float> h(g.cellCount(), std::nanf(""));
  std::vector<float> var(g.cellCount(), 1e-4f);
  auto set = [&](int ix, int iy, float z) { h[g.index(ix, iy)] = z; };
  // A 3 x 3 block (9 cells: every cell sees all 9 within its 5 x 5 window) and a 7-cell one (3 x 3 less two
  // corners).
  for (int iy = 5; iy < 8; ++iy)
    for (int ix = 5; ix < 8; ++ix) {
      set(ix, iy, 0.0f);
      if (!(iy == 7 && ix != 6)) set(ix + 15, iy, 0.0f);
    }
  // A straight line of 10 cells: too few per window (5) for min_valid 8, and collinear, so never a plane.
  for (int ix = 5; ix < 15; ++ix) set(ix, 20, 0.0f);
  // A solid 8 x 8 floor with bad cells inside: infinite height, NaN variance, variance above the gate.
  for (int iy = 12; iy < 20; ++iy)
    for (int ix = 18; ix < 26; ++ix) set(ix, iy, 0.1f);
  set(20, 14, INFINITY);
  var[g.index(21, 14)] = std::nanf("");
  var[g.index(22, 14)] = 5.0f;
  Traversability::Params p;
  p.max_variance_m2 = 1.0;
  Traversability t(p);
  t.update(g, h, var);

  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const std::size_t i = g.index(ix, iy);
      const bool blockA = iy >= 5 && iy < 8 && ix >= 5 && ix < 8;
      const bool floorB = iy >= 12 && iy < 20 && ix >= 18 && ix < 26 && !(iy == 14 && ix >= 20 && ix <= 22);
      if (blockA || floorB) {
        EXPECT_EQ(t.classes()[i], CellClass::Traversable) << ix << "," << iy;
        EXPECT_FALSE(std::isnan(t.score()[i]));
      } else {
        EXPECT_EQ(t.classes()[i], CellClass::Unknown) << ix << "," << iy;
        EXPECT_TRUE(std::isnan(t.slope_rad()[i]) && std::isnan(t.roughness_m()[i]) && std::isnan(t.step_m()[i]) &&
                    std::isnan(t.score()[i]));
      }
    }
  EXPECT_EQ(t.counts().sparse, 7u + 10u);  // the 7-cell block and the line: seen, but not judged
  EXPECT_EQ(t.counts().traversable, 9u + 64u - 3u);
  EXPECT_EQ(t.counts().unknown, g.cellCount() - t.counts().traversable);

  // min_valid is the rule: with 3 the small block is judged too; the line still has no plane.
  p.min_valid = 3;
  Traversability t3(p);
  t3.update(g, h, var);
  EXPECT_EQ(t3.counts().sparse, 10u);
  EXPECT_EQ(t3.classAt(20, 5), CellClass::Traversable);
  EXPECT_EQ(t3.classAt(10, 20), CellClass::Unknown);
}

TEST(Traversability, RoughPatchAboveRoughnessCritIsNonTraversable) {
  for (double stddev : {0.21, 0.3}) {
    const std::uint64_t seed = 70 + static_cast<std::uint64_t>(stddev * 100);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", stddev " + std::to_string(stddev));
    const WindowGrid g = makeGrid(50, 0.1);
    Rng rng(seed);
    auto inPatch = [](int ix, int iy) { return ix >= 15 && ix < 35 && iy >= 15 && iy < 35; };
    Traversability t(Traversability::Params{});
    t.update(g, field(g, [&](const Vec2&, int ix, int iy) { return inPatch(ix, iy) ? rng.gaussian(0, stddev) : 0.0; }),
             {});
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        if (inPatch(ix, iy)) {
          ASSERT_EQ(t.classAt(ix, iy), CellClass::NonTraversable) << ix << "," << iy;
        } else if (ix < 12 || ix >= 38 || iy < 12 || iy >= 38) {
          ASSERT_EQ(t.classAt(ix, iy), CellClass::Traversable) << ix << "," << iy;
        }
      }
  }
}

TEST(Traversability, ReusesItsBuffersAndForgetsThePreviousFrame) {
  const WindowGrid g = makeGrid(40, 0.1);
  Rng rng(5);
  const auto rough = field(g, [&](const Vec2&, int, int) { return rng.gaussian(0.0, 0.2); });
  const auto flat = field(g, [&](const Vec2&, int, int) { return 0.0; });
  Traversability t(Traversability::Params{}), fresh(Traversability::Params{});
  t.update(g, rough, {});
  const std::size_t bytes = t.memoryBytes();
  const float* layer = t.score().data();
  t.update(g, flat, {});
  fresh.update(g, flat, {});
  EXPECT_EQ(t.memoryBytes(), bytes);
  EXPECT_EQ(t.score().data(), layer);
  EXPECT_EQ(t.classes(), fresh.classes());
  EXPECT_EQ(t.counts().traversable, g.cellCount());
  EXPECT_GE(bytes, g.cellCount() * (4 * sizeof(float) + sizeof(CellClass)));
}

TEST(Traversability, RefusesBadParamsAndInputNamingThem) {
  auto expectRefused = [](const std::function<void(Traversability::Params&)>& edit, const std::string& name) {
    Traversability::Params p;
    edit(p);
    try {
      Traversability t(p);
      ADD_FAILURE() << "accepted bad " << name;
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find("Traversability: " + name), std::string::npos) << e.what();
    }
  };
  expectRefused([](auto& p) { p.window_radius_cells = 0; }, "window_radius_cells");
  expectRefused([](auto& p) { p.min_valid = 2; }, "min_valid");
  expectRefused([](auto& p) { p.min_valid = 26; }, "min_valid");
  expectRefused([](auto& p) { p.slope_weight = -0.1; }, "slope_weight");
  expectRefused([](auto& p) { p.roughness_weight = NAN; }, "roughness_weight");
  expectRefused([](auto& p) { p.slope_weight = p.roughness_weight = 0.0; }, "slope_weight + roughness_weight");
  expectRefused([](auto& p) { p.slope_crit_rad = 0.0; }, "slope_crit_rad");
  expectRefused([](auto& p) { p.slope_crit_rad = 2.0; }, "slope_crit_rad");
  expectRefused([](auto& p) { p.roughness_crit_m = -0.2; }, "roughness_crit_m");
  expectRefused([](auto& p) { p.score_threshold = 1.5; }, "score_threshold");
  expectRefused([](auto& p) { p.step_max_m = 0.0; }, "step_max_m");
  expectRefused([](auto& p) { p.step_max_m = INFINITY; }, "step_max_m");
  expectRefused([](auto& p) { p.max_variance_m2 = 0.0; }, "max_variance_m2");
  expectRefused([](auto& p) { p.fit_exclude_above_m = -0.1; }, "fit_exclude_above_m");
  expectRefused([](auto& p) { p.fit_exclude_above_m = std::nan(""); }, "fit_exclude_above_m");

  Traversability t(Traversability::Params{});
  auto expectMessage = [&](const WindowGrid& g, std::size_t heights, std::size_t vars, const std::string& what) {
    try {
      t.update(g, std::vector<float>(heights, 0.0f), std::vector<float>(vars, 0.0f));
      ADD_FAILURE() << "accepted " << what;
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectMessage(makeGrid(0, 0.1), 0, 0, "window size");
  expectMessage(makeGrid(10, -0.1), 100, 0, "resolution_m");
  expectMessage(makeGrid(10, 0.1), 99, 0, "heights has 99 cells, the window 100");
  expectMessage(makeGrid(10, 0.1), 100, 3, "variances has 3 cells");
}

// End to end through the simulator's slopes scene: heights are the World's top heights at the window's
// cell centres. The gentle ramps (10, 15 deg) must be traversable, the steep ones (35, 40 deg) not.
TEST(Traversability, SlopesSceneGentleRampsTraversableSteepOnesNot) {
  const hitmap::world::World world = hitmap::world::makeScene("slopes", hitmap::Options("scene:slopes"));
  const auto layout = hitmap::world::scenes::slopesLayout(hitmap::world::scenes::SlopesSceneParams{});
  ASSERT_EQ(layout.ramps.size(), 4u);
  Traversability t(Traversability::Params{});
  const int k = t.params().window_radius_cells;

  auto check = [&](const WindowGrid& g, const hitmap::world::scenes::SlopeRamp& ramp, std::size_t& checked) {
    std::vector<float> h(g.cellCount());
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const Vec2 c = g.cellCenter(ix, iy);
        h[g.index(ix, iy)] = static_cast<float>(world.surfaceHeight(c.x(), c.y()));
      }
    t.update(g, h, {});
    const Vec2 axis = ramp.head - ramp.foot;
    const double length = axis.norm();
    const Vec2 u = axis / length;
    const double margin = (k + 1) * g.resolution_m;  // the window stays off the ramp's cliff sides
    for (int iy = 0; iy < g.size; ++iy)
      for (int ix = 0; ix < g.size; ++ix) {
        const Vec2 d = g.cellCenter(ix, iy) - ramp.foot;
        const double along = d.dot(u), across = std::abs(d.x() * u.y() - d.y() * u.x());
        if (along < 0.0 || along > length) continue;
        const std::size_t i = g.index(ix, iy);
        // The lowest sliver of a steep ramp, less than a step above the floor, is floor to the robot.
        const double rise = along * std::tan(ramp.slope_deg * kDeg);
        if (ramp.steep && across <= 0.5 * ramp.width_m && rise > t.params().step_max_m) {
          ASSERT_EQ(t.classes()[i], CellClass::NonTraversable)
              << "steep " << ramp.slope_deg << " at " << ix << "," << iy;
          ++checked;
        } else if (!ramp.steep && across <= 0.5 * ramp.width_m - margin) {
          ASSERT_EQ(t.classes()[i], CellClass::Traversable) << "gentle " << ramp.slope_deg << " at " << ix << "," << iy;
          if (along >= margin && along <= length - margin) {
            ASSERT_NEAR(t.slope_rad()[i], ramp.slope_deg * kDeg, 0.5 * kDeg) << ix << "," << iy;
          }
          ++checked;
        }
      }
  };

  // The world's cells are 0.05 m from 0: window origins at 0.025 mod 0.05 put every window cell centre on
  // a world cell centre (no sampling on cell edges).
  auto aligned = [](double x, double res) { return std::round((x - 0.025) / res) * res + 0.025; };
  // Simulation config: a 5 m window at 0.1 m centred on each ramp.
  for (const auto& ramp : layout.ramps) {
    SCOPED_TRACE("sim window, ramp " + std::to_string(ramp.slope_deg) + " deg");
    const Vec2 mid = 0.5 * (ramp.foot + ramp.head);
    std::size_t checked = 0;
    check(makeGrid(50, 0.1, Vec2(aligned(mid.x() - 2.5, 0.1), aligned(mid.y() - 2.5, 0.1))), ramp, checked);
    EXPECT_GT(checked, 20u);
  }
  // Real-world-like config: one 15 m window at 0.2 m over the plateau holds all four ramps.
  const WindowGrid big = makeGrid(75, 0.2, Vec2(aligned(7.5, 0.2), aligned(2.5, 0.2)));
  for (const auto& ramp : layout.ramps) {
    SCOPED_TRACE("real window, ramp " + std::to_string(ramp.slope_deg) + " deg");
    std::size_t checked = 0;
    check(big, ramp, checked);
    EXPECT_GT(checked, 5u);
  }
}
