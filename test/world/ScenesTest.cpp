#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <queue>
#include <string>
#include <vector>

#include "hitmap/common/Error.h"
#include "hitmap/common/Options.h"
#include "hitmap/world/WorldLoader.h"
#include "support/Expect.h"
#include "hitmap/world/scenes/SlopesScene.h"

using hitmap::Options;
using hitmap::Vec2;
using hitmap::world::makeScene;
using hitmap::world::sceneNames;
using hitmap::world::World;

using hitmap::test::errorOf;

namespace {

constexpr double kRobotRadius = 0.2;
constexpr double kCameraMount = 0.12;

Options sceneOptions(const std::string& name, int seed) {
  Options o("scene:" + name);
  o.set("seed", std::to_string(seed));
  return o;
}

World scene(const std::string& name, int seed) { return makeScene(name, sceneOptions(name, seed)); }

// Where a 0.2 m disc fits, on a lattice of nodes `step` apart over the world (nodes at cell-aligned
// offsets from the lower-left corner). The test's own oracle: World::collidesDisc at every node.
struct DiscLattice {
  DiscLattice(const World& world, double step_m) : step(step_m) {
    const hitmap::Bounds2 b = world.bounds();
    x0 = b.min_x + 0.5 * step;
    y0 = b.min_y + 0.5 * step;
    nx = static_cast<int>(b.sizeX() / step);
    ny = static_cast<int>(b.sizeY() / step);
    free.resize(static_cast<std::size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) free[id(i, j)] = !world.collidesDisc(at(i, j), kRobotRadius);
  }
  std::size_t id(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  Vec2 at(int i, int j) const { return {x0 + i * step, y0 + j * step}; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny; }
  bool isFree(int i, int j) const { return inside(i, j) && free[id(i, j)]; }
  // The free node nearest to p within one step (the scene's point itself must be free, checked apart).
  std::ptrdiff_t snap(const Vec2& p) const {
    std::ptrdiff_t best = -1;
    double best_d = 1e9;
    const int ci = static_cast<int>(std::lround((p.x() - x0) / step));
    const int cj = static_cast<int>(std::lround((p.y() - y0) / step));
    for (int j = cj - 1; j <= cj + 1; ++j)
      for (int i = ci - 1; i <= ci + 1; ++i) {
        if (!isFree(i, j)) continue;
        const double d = (at(i, j) - p).norm();
        if (d < best_d) best_d = d, best = static_cast<std::ptrdiff_t>(id(i, j));
      }
    return best;
  }
  // Nodes reachable from `from` by 4-connected steps between free nodes.
  std::vector<std::uint8_t> reach(std::size_t from) const {
    std::vector<std::uint8_t> seen(free.size(), 0);
    std::vector<std::size_t> stack = {from};
    seen[from] = 1;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(n % nx), j = static_cast<int>(n / nx);
      for (int k = 0; k < 4; ++k) {
        if (!isFree(i + di[k], j + dj[k])) continue;
        const std::size_t m = id(i + di[k], j + dj[k]);
        if (!seen[m]) seen[m] = 1, stack.push_back(m);
      }
    }
    return seen;
  }
  // Shortest 8-connected path length between two nodes (diagonals only past two free neighbours); -1 if none.
  double shortest(std::size_t from, std::size_t to) const {
    std::vector<double> dist(free.size(), 1e18);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[from] = 0.0;
    open.push({0.0, from});
    while (!open.empty()) {
      const auto [d, n] = open.top();
      open.pop();
      if (n == to) return d;
      if (d > dist[n]) continue;
      const int i = static_cast<int>(n % nx), j = static_cast<int>(n / nx);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if ((di == 0 && dj == 0) || !isFree(i + di, j + dj)) continue;
          if (di != 0 && dj != 0 && (!isFree(i + di, j) || !isFree(i, j + dj))) continue;
          const double nd = d + step * ((di != 0 && dj != 0) ? std::sqrt(2.0) : 1.0);
          const std::size_t m = id(i + di, j + dj);
          if (nd < dist[m]) dist[m] = nd, open.push({nd, m});
        }
    }
    return -1.0;
  }

  double step, x0 = 0.0, y0 = 0.0;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> free;
};

// A lattice fine enough for the scene's narrowest passage and coarse enough to stay fast.
double latticeStep(const World& world) {
  const hitmap::Bounds2 b = world.bounds();
  return std::clamp(std::sqrt(b.sizeX() * b.sizeY() / 200000.0), 0.1, 0.35);
}

// Start and goal of queries()[0] on the lattice; the path length includes the snaps.
struct PathResult {
  bool reachable = false;
  double length_m = -1.0;
};

PathResult discPath(const World& world, const DiscLattice& lattice, bool with_length) {
  const auto& q = world.queries().at(0);
  const std::ptrdiff_t s = lattice.snap(q.start), g = lattice.snap(q.goal);
  PathResult r;
  if (s < 0 || g < 0) return r;
  r.reachable = lattice.reach(static_cast<std::size_t>(s))[static_cast<std::size_t>(g)] != 0;
  if (with_length && r.reachable) {
    const int si = static_cast<int>(s % lattice.nx), sj = static_cast<int>(s / lattice.nx);
    const int gi = static_cast<int>(g % lattice.nx), gj = static_cast<int>(g / lattice.nx);
    r.length_m = lattice.shortest(static_cast<std::size_t>(s), static_cast<std::size_t>(g)) +
                 (lattice.at(si, sj) - q.start).norm() + (lattice.at(gi, gj) - q.goal).norm();
  }
  return r;
}

bool sameCells(const World& a, const World& b) {
  if (a.sizeX() != b.sizeX() || a.sizeY() != b.sizeY()) return false;
  for (int iy = 0; iy < a.sizeY(); ++iy)
    for (int ix = 0; ix < a.sizeX(); ++ix) {
      const bool same_ground = a.ground(ix, iy) == b.ground(ix, iy) || (a.isVoid(ix, iy) && b.isVoid(ix, iy));
      const bool same_top = a.top(ix, iy) == b.top(ix, iy) || (a.isVoid(ix, iy) && b.isVoid(ix, iy));
      if (!same_ground || !same_top) return false;
    }
  return true;
}

// Rise (top - ground) of the cells along the segment a-b, sampled at a quarter cell.
std::vector<double> risesAlong(const World& w, const Vec2& a, const Vec2& b) {
  std::vector<double> rises;
  const int n = static_cast<int>((b - a).norm() / (0.25 * w.resolution())) + 1;
  for (int k = 0; k <= n; ++k) {
    const Vec2 p = a + (b - a) * (static_cast<double>(k) / n);
    int ix, iy;
    if (w.cellOf(p.x(), p.y(), ix, iy)) rises.push_back(w.top(ix, iy) - w.ground(ix, iy));
  }
  return rises;
}

}  // namespace

TEST(Scenes, NamesAreTheDocumentedOnes) {
  const std::vector<std::string> expected = {"bugtrap", "lowwall", "rooms", "campus", "forest", "slopes", "large"};
  EXPECT_EQ(sceneNames(), expected);
}

// The checks every scene passes, one test per scene.
class EveryScene : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, testing::ValuesIn(sceneNames()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST_P(EveryScene, BuildsWithItsNameDefaultQueryAndResolution) {
  const std::string name = GetParam();
  const World w = makeScene(name, Options("scene:" + name));
  EXPECT_EQ(w.name(), "scene:" + name);
  ASSERT_FALSE(w.queries().empty());
  EXPECT_TRUE(w.bounds().contains(w.queries()[0].start.x(), w.queries()[0].start.y()));
  EXPECT_TRUE(w.bounds().contains(w.queries()[0].goal.x(), w.queries()[0].goal.y()));
  EXPECT_DOUBLE_EQ(w.resolution(), name == "large" ? 0.1 : 0.05);
  EXPECT_GT(w.blockedCellCount(), 0u);
  EXPECT_EQ(w.voidCellCount(), 0u);
  EXPECT_TRUE(sameCells(w, scene(name, 0))) << "seed defaults to 0";
}

TEST_P(EveryScene, SameSeedSameCellsOtherSeedOtherScene) {
  const std::string name = GetParam();
  const World a = scene(name, 3), b = scene(name, 3), c = scene(name, 4);
  EXPECT_TRUE(sameCells(a, b));
  EXPECT_EQ(a.queries()[0].start, b.queries()[0].start);
  EXPECT_EQ(a.queries()[0].goal, b.queries()[0].goal);
  EXPECT_FALSE(sameCells(a, c)) << "seed 3 and 4 gave the same scene";
}

TEST_P(EveryScene, UnknownOptionKeysAreLeftToTheLoader) {
  // makeScene reads only the keys it knows; loadWorld() then calls requireAllUsed(), which names the rest.
  const std::string name = GetParam();
  Options o = sceneOptions(name, 1);
  o.set("no_such_key", "1");
  EXPECT_NO_THROW(makeScene(name, o));
  const std::string msg = errorOf([&] { o.requireAllUsed(); });
  EXPECT_NE(msg.find("'no_such_key'"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("'seed'"), std::string::npos) << msg;
}

TEST_P(EveryScene, BadResolutionNamesTheKey) {
  const std::string name = GetParam();
  for (const std::string value : {"0", "-0.05", "2"}) {
    SCOPED_TRACE("resolution=" + value);
    Options o("scene:" + name);
    o.set("resolution", value);
    const std::string msg = errorOf([&] { makeScene(name, o); });
    EXPECT_NE(msg.find("scene:" + name), std::string::npos) << msg;
    EXPECT_NE(msg.find("'resolution'"), std::string::npos) << msg;
  }
}

// Seeds 0..4: start and goal are free for the robot's disc and the goal is reachable from the start.
TEST_P(EveryScene, DefaultQueryIsFreeAndReachableForSeeds0To4) {
  const std::string name = GetParam();
  for (int seed = 0; seed < 5; ++seed) {
    SCOPED_TRACE(name + " seed " + std::to_string(seed));
    const World w = scene(name, seed);
    const auto& q = w.queries().at(0);
    EXPECT_FALSE(w.collidesDisc(q.start, kRobotRadius));
    EXPECT_FALSE(w.collidesDisc(q.goal, kRobotRadius));
    const DiscLattice lattice(w, latticeStep(w));
    const PathResult path = discPath(w, lattice, seed == 0);
    EXPECT_TRUE(path.reachable);
    if (seed == 0) {
      // A path is never shorter than the straight line; print the numbers for the record.
      EXPECT_GE(path.length_m, (q.goal - q.start).norm() - 2.0 * lattice.step);
      const hitmap::Bounds2 b = w.bounds();
      std::cout << "[scene] " << name << ": " << b.sizeX() << " x " << b.sizeY() << " m, " << w.cellCount()
                << " cells, start (" << q.start.x() << ", " << q.start.y() << "), goal (" << q.goal.x() << ", "
                << q.goal.y() << "), disc path " << path.length_m << " m (lattice " << lattice.step << " m)\n";
    }
  }
}

TEST(Scenes, ResolutionOptionSetsTheGrid) {
  Options o("scene:bugtrap");
  o.set("resolution", "0.1");
  const World w = makeScene("bugtrap", o);
  EXPECT_DOUBLE_EQ(w.resolution(), 0.1);
  EXPECT_EQ(w.sizeX(), 150);
  EXPECT_EQ(w.sizeY(), 200);
}

TEST(Scenes, UnknownSceneNamesTheValidOnes) {
  const std::string msg = errorOf([] { makeScene("bugtrapp", Options("scene:bugtrapp")); });
  EXPECT_NE(msg.find("scene:bugtrapp"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown scene"), std::string::npos) << msg;
  for (const std::string& name : sceneNames()) EXPECT_NE(msg.find(name), std::string::npos) << msg;
}

TEST(Scenes, BadValuesNameTheKey) {
  struct Case {
    std::string scene, key, value;
  };
  const std::vector<Case> cases = {{"large", "size_m", "-5"},     {"forest", "size_m", "-5"},
                             {"forest", "clearance", "0.1"}, {"lowwall", "wall_height", "-1"},
                             {"rooms", "cols", "0"},         {"bugtrap", "gap_width", "0.2"},
                             {"slopes", "rough_stddev", "-0.01"}, {"campus", "seed", "-1"},
                             {"bugtrap", "resolution", "abc"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scene + "?" + c.key + "=" + c.value);
    Options o("scene:" + c.scene);
    o.set(c.key, c.value);
    const std::string msg = errorOf([&] { makeScene(c.scene, o); });
    EXPECT_NE(msg.find("scene:" + c.scene), std::string::npos) << msg;
    EXPECT_NE(msg.find("'" + c.key + "'"), std::string::npos) << msg;
  }
}

TEST(Scenes, BugTrapIsADoubleTrapWithAPathOf25To40m) {
  for (int seed = 0; seed < 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const World w = scene("bugtrap", seed);
    const auto& q = w.queries()[0];
    const hitmap::Bounds2 b = w.bounds();
    EXPECT_NEAR(b.sizeX(), 15.0, 1e-9);
    EXPECT_NEAR(b.sizeY(), 20.0, 1e-9);
    EXPECT_NEAR(w.maxTop(), 1.0, 1e-6);  // walls taller than the sensors
    // The straight line crosses three walls: the U's closed side, the dividing wall, the goal box.
    const std::vector<double> rises = risesAlong(w, q.start, q.goal);
    int walls = 0;
    for (std::size_t k = 1; k < rises.size(); ++k)
      if (rises[k] > w.stepMax() && rises[k - 1] <= w.stepMax()) ++walls;
    EXPECT_EQ(walls, 3);
    // Greedy: from the start straight toward the goal the disc hits the U within 2.5 m.
    const Vec2 dir = (q.goal - q.start).normalized();
    double free_run = 0.0;
    while (!w.collidesDisc(q.start + dir * (free_run + 0.05), kRobotRadius)) free_run += 0.05;
    EXPECT_LT(free_run, 2.5);
    const DiscLattice lattice(w, 0.1);
    const PathResult path = discPath(w, lattice, true);
    ASSERT_TRUE(path.reachable);
    EXPECT_GE(path.length_m, 25.0);
    EXPECT_LE(path.length_m, 40.0);
    std::cout << "[scene] bugtrap seed " << seed << ": disc path " << path.length_m << " m\n";
  }
}

TEST(Scenes, LowWallIsClimbableByNoRobotButSeenOverAndTheWayRoundIsLong) {
  for (int seed = 0; seed < 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const World w = scene("lowwall", seed);
    const auto& q = w.queries()[0];
    const std::vector<double> rises = risesAlong(w, q.start, q.goal);
    const double highest = *std::max_element(rises.begin(), rises.end());
    EXPECT_GT(highest, World::kDefaultStepMaxM);  // the robot cannot climb it...
    EXPECT_LT(highest, kCameraMount);             // ...but the camera sees over it
    EXPECT_NEAR(highest, 0.09, 1e-6);
    const DiscLattice lattice(w, 0.1);
    const PathResult path = discPath(w, lattice, true);
    ASSERT_TRUE(path.reachable);
    const double straight = (q.goal - q.start).norm();
    EXPECT_GT(path.length_m, 8.0 * straight) << "straight " << straight << " m, path " << path.length_m << " m";
  }
  Options o("scene:lowwall");
  o.set("wall_height", "0.11");
  const World w = makeScene("lowwall", o);
  const std::vector<double> rises = risesAlong(w, w.queries()[0].start, w.queries()[0].goal);
  EXPECT_NEAR(*std::max_element(rises.begin(), rises.end()), 0.11, 1e-6);
}

// Loops: a region that the robot's reachable free space surrounds (its lattice component does not touch the
// lattice edge) has a drivable loop around it. Building-sized regions count; pillars do not.
TEST(Scenes, CampusIs60By70mWithLoopsAroundSeveralBlocks) {
  for (int seed = 0; seed < 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const World w = scene("campus", seed);
    EXPECT_NEAR(w.bounds().sizeX(), 60.0, 1e-9);
    EXPECT_NEAR(w.bounds().sizeY(), 70.0, 1e-9);
    const DiscLattice lattice(w, 0.25);
    const std::ptrdiff_t s = lattice.snap(w.queries()[0].start);
    ASSERT_GE(s, 0);
    const std::vector<std::uint8_t> reached = lattice.reach(static_cast<std::size_t>(s));
    // 8-connected components of the nodes not reached (the dual of 4-connected reachability).
    std::vector<int> label(reached.size(), -1);
    int enclosed_blocks = 0;
    for (std::size_t n0 = 0; n0 < reached.size(); ++n0) {
      if (reached[n0] || label[n0] >= 0) continue;
      std::vector<std::size_t> stack = {n0};
      label[n0] = 0;
      bool touches_edge = false;
      std::size_t nodes = 0;
      while (!stack.empty()) {
        const std::size_t n = stack.back();
        stack.pop_back();
        ++nodes;
        const int i = static_cast<int>(n % lattice.nx), j = static_cast<int>(n / lattice.nx);
        if (i == 0 || j == 0 || i == lattice.nx - 1 || j == lattice.ny - 1) touches_edge = true;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!lattice.inside(i + di, j + dj)) continue;
            const std::size_t m = lattice.id(i + di, j + dj);
            if (!reached[m] && label[m] < 0) label[m] = 0, stack.push_back(m);
          }
      }
      if (!touches_edge && nodes * lattice.step * lattice.step > 50.0) ++enclosed_blocks;
    }
    EXPECT_GE(enclosed_blocks, 2);
    EXPECT_GE(enclosed_blocks, 8);  // as built: every block but the plaza is a building the streets ring
  }
}

TEST(Scenes, SlopesRampsHaveTheirStatedSlopesAndRoughPatchesTheirStddev) {
  using hitmap::world::scenes::SlopesSceneParams;
  for (int seed = 0; seed < 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const World w = scene("slopes", seed);
    SlopesSceneParams params;
    params.seed = static_cast<std::uint64_t>(seed);
    const auto layout = hitmap::world::scenes::slopesLayout(params);
    ASSERT_EQ(layout.ramps.size(), 4u);
    int gentle = 0, steep = 0;
    for (const auto& ramp : layout.ramps) {
      SCOPED_TRACE("ramp of " + std::to_string(ramp.slope_deg) + " deg");
      if (ramp.steep) {
        ++steep;
        EXPECT_GE(ramp.slope_deg, 35.0);
        EXPECT_LE(ramp.slope_deg, 45.0);
      } else {
        ++gentle;
        EXPECT_GE(ramp.slope_deg, 10.0);
        EXPECT_LE(ramp.slope_deg, 15.0);
      }
      // Finite differences of the ground along the ramp's centre line, away from its ends.
      const Vec2 axis = ramp.head - ramp.foot;
      const Vec2 u = axis.normalized();
      int samples = 0;
      for (double t = 0.1; t + 0.1 <= axis.norm() - 0.1; t += 0.05) {
        int ax, ay, bx, by;
        ASSERT_TRUE(w.cellOf(ramp.foot.x() + u.x() * t, ramp.foot.y() + u.y() * t, ax, ay));
        ASSERT_TRUE(w.cellOf(ramp.foot.x() + u.x() * (t + 0.1), ramp.foot.y() + u.y() * (t + 0.1), bx, by));
        const double run = (w.cellCenter(bx, by) - w.cellCenter(ax, ay)).dot(u);
        if (run <= 0.0) continue;
        const double rise = w.ground(bx, by) - w.ground(ax, ay);
        EXPECT_NEAR(std::atan2(rise, run) * 180.0 / M_PI, ramp.slope_deg, 0.05);
        EXPECT_FALSE(w.isBlocked(ax, ay));  // on a ramp top == ground
        EXPECT_EQ(w.top(ax, ay), w.ground(ax, ay));
        ++samples;
      }
      EXPECT_GE(samples, 5);
    }
    EXPECT_EQ(gentle, 2);
    EXPECT_EQ(steep, 2);
    // The plateau stands at its height, its rim away from the ramps is a cliff wall.
    EXPECT_NEAR(w.groundHeight(15.0, 10.0), 0.6, 1e-6);
    int ix, iy;
    ASSERT_TRUE(w.cellOf(layout.plateau.min_x + 0.01, layout.plateau.min_y + 1.0, ix, iy));
    EXPECT_TRUE(w.isBlocked(ix, iy));
    EXPECT_NEAR(w.top(ix, iy), 0.6, 1e-6);
    EXPECT_NEAR(w.ground(ix, iy), 0.0, 1e-6);

    ASSERT_EQ(layout.patches.size(), 2u);
    for (const auto& patch : layout.patches) {
      EXPECT_DOUBLE_EQ(patch.stddev_m, 0.03);
      double sum = 0.0, sum2 = 0.0;
      std::size_t n = 0;
      for (int jy = 0; jy < w.sizeY(); ++jy)
        for (int jx = 0; jx < w.sizeX(); ++jx) {
          const Vec2 c = w.cellCenter(jx, jy);
          if (!patch.area.contains(c.x(), c.y())) continue;
          sum += w.ground(jx, jy);
          sum2 += w.ground(jx, jy) * w.ground(jx, jy);
          ++n;
        }
      ASSERT_GT(n, 5000u);
      const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
      EXPECT_NEAR(mean, 0.0, 0.003);
      EXPECT_NEAR(stddev, 0.03, 0.0015);
    }
  }
}

TEST(Scenes, ForestDensityAddsTreesAndKeepsClearance) {
  auto treeCells = [](double density) {
    Options o("scene:forest");
    o.set("density", std::to_string(density));
    const World w = makeScene("forest", o);
    return w.blockedCellCount();
  };
  EXPECT_LT(treeCells(2.0), treeCells(10.0));
  EXPECT_LT(treeCells(10.0), treeCells(25.0));
  // Dense forest: still reachable, because every gap between trunks exceeds the robot's diameter.
  Options o("scene:forest");
  o.set("density", "40");
  const World w = makeScene("forest", o);
  const DiscLattice lattice(w, 0.1);
  EXPECT_TRUE(discPath(w, lattice, false).reachable);
}

TEST(Scenes, LargeSizeScalesTheBoundsAndAllFloorIsConnected) {
  for (const double size : {60.0, 120.0}) {
    SCOPED_TRACE("size_m " + std::to_string(size));
    Options o("scene:large");
    o.set("size_m", std::to_string(size));
    const World w = makeScene("large", o);
    EXPECT_NEAR(w.bounds().sizeX(), size, 1e-6);
    EXPECT_NEAR(w.bounds().sizeY(), size, 1e-6);
    EXPECT_NEAR(w.queries()[0].goal.x(), size - 3.0, 1e-9);
    // Every node where the disc fits is reachable from the start: no enclosed floor.
    const DiscLattice lattice(w, 0.25);
    const std::ptrdiff_t s = lattice.snap(w.queries()[0].start);
    ASSERT_GE(s, 0);
    const auto reached = lattice.reach(static_cast<std::size_t>(s));
    std::size_t free_nodes = 0, reached_nodes = 0;
    for (std::size_t n = 0; n < reached.size(); ++n) {
      free_nodes += lattice.free[n];
      reached_nodes += reached[n];
    }
    EXPECT_EQ(reached_nodes, free_nodes);
  }
  const World w = scene("large", 0);
  EXPECT_NEAR(w.bounds().sizeX(), 200.0, 1e-6);
}

TEST(Scenes, LoadWorldTakesSceneUrisAndRefusesUnknownKeys) {
  const World w = hitmap::world::loadWorld("scene:bugtrap?seed=2&step_max=0.06");
  EXPECT_EQ(w.name(), "scene:bugtrap");
  EXPECT_DOUBLE_EQ(w.stepMax(), 0.06);
  EXPECT_TRUE(sameCells(w, scene("bugtrap", 2)));
  const std::string msg = errorOf([] { hitmap::world::loadWorld("scene:forest?densty=3"); });
  EXPECT_NE(msg.find("scene:forest"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'densty'"), std::string::npos) << msg;
}
