// The gem_costmap and frontier baselines (DESIGN 5.7): their decision rules on hand-made maps, their parameters,
// and episodes in the simulation scenes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "support/NavigationConfig.h"
#include "support/OccupancyMaps.h"
#include "hitmap/common/Error.h"
#include "hitmap/io/ParamTable.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/planners/frontier/FrontierPlanner.h"
#include "hitmap/planners/gem_costmap/GemCostmapPlanner.h"
#include "hitmap/world/WorldLoader.h"

using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::planners::FrontierPlanner;
using hitmap::planners::GemCostmapPlanner;

namespace {

std::string errorOf(void (*f)()) {
  try {
    f();
  } catch (const hitmap::Error& e) {
    return e.what();
  }
  return "";
}

// One frontier cluster of the given window cells, appended to r.
void addCluster(hitmap::frontier::FrontierResult& r, const std::vector<std::uint32_t>& cells) {
  hitmap::frontier::FrontierCluster c;
  c.id = static_cast<int>(r.clusters.size());
  c.first = static_cast<std::uint32_t>(r.cluster_cells.size());
  c.size = static_cast<std::uint32_t>(cells.size());
  for (std::uint32_t i : cells) {
    r.cluster_cells.push_back(i);
    r.flags[i] |= hitmap::frontier::FrontierResult::kFrontier | hitmap::frontier::FrontierResult::kKept |
                  hitmap::frontier::FrontierResult::kReached;
  }
  r.clusters.push_back(c);
}

// Cells (ix, iy0..iy1) of a column.
std::vector<std::uint32_t> column(const hitmap::map::WindowGrid& g, int ix, int iy0, int iy1) {
  std::vector<std::uint32_t> cells;
  for (int iy = iy0; iy <= iy1; ++iy) cells.push_back(static_cast<std::uint32_t>(g.index(ix, iy)));
  return cells;
}

// Forwards to a planner and keeps what each step did (the per-frame times; a trace on stderr with HITMAP_NAV_TRACE set).
class Recorder : public hitmap::planners::ExplorationPlanner {
 public:
  explicit Recorder(std::unique_ptr<hitmap::planners::ExplorationPlanner> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  hitmap::planners::Plan step(const hitmap::planners::PlannerInput& in) override {
    auto plan = inner_->step(in);
    times.push_back(inner_->lastTimes());
    memory.push_back(inner_->memoryBytes());
    if (std::getenv("HITMAP_NAV_TRACE"))
      std::cerr << "frame " << in.frame << " pose " << in.T_O_B.x << " " << in.T_O_B.y << " " << in.T_O_B.yaw << " ctl "
                << static_cast<int>(in.last_control.status) << (in.last_control.cut ? " cut " : " ") << plan.mode << " wp "
                << plan.waypoints_O.size() << " end "
                << (plan.waypoints_O.empty() ? Vec2(0, 0) : plan.waypoints_O.back()).transpose() << "\n";
    return plan;
  }
  void clear() override { inner_->clear(); }
  std::size_t memoryBytes() const override { return inner_->memoryBytes(); }
  hitmap::planners::PlannerTimes lastTimes() const override { return inner_->lastTimes(); }
  const hitmap::map::OccupancyGrid* globalMap() const override { return inner_->globalMap(); }

  std::vector<hitmap::planners::PlannerTimes> times;
  std::vector<std::size_t> memory;

 private:
  std::unique_ptr<hitmap::planners::ExplorationPlanner> inner_;
};

// runQuery with the planner wrapped in a Recorder (owned by *agent).
hitmap::sim::EpisodeResult runRecorded(const hitmap::world::World& world, const std::string& planner, std::uint64_t seed,
                                       int max_frames, Recorder** recorder,
                                       std::unique_ptr<hitmap::navigation::NavigationAgent>* agent) {
  const auto& q = world.queries().front();
  auto rec = std::make_unique<Recorder>(hitmap::planners::makePlanner(planner));
  *recorder = rec.get();
  *agent = std::make_unique<hitmap::navigation::NavigationAgent>(hitmap::test::simAgentConfig(), std::move(rec));
  hitmap::sim::EpisodeParams p;
  p.seed = seed;
  p.max_frames = max_frames;
  return hitmap::sim::runEpisode(world, hitmap::Pose2(q.start.x(), q.start.y(), q.start_yaw), q.goal, **agent, p);
}

}  // namespace

// The cost ordering of explore_lite: 3 * distance - 1 * size (m), with the size, distance and blacklist filters.
TEST(FrontierPlanner, ChoosesTheLeastCostFrontier) {
  // 100 x 100 cells of 0.1 m, all free; path distance = x of the cell centre's column (0.1 * ix, exact in float).
  const auto map = hitmap::test::makeMap(100, 0.1, {0, 0}, [](int, int) { return CellClass::Traversable; });
  const auto& g = map.grid;
  std::vector<float> dist(g.cellCount());
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) dist[g.index(ix, iy)] = static_cast<float>(ix) * 0.1f;
  dist[g.index(40, 50)] = std::numeric_limits<float>::infinity();

  hitmap::frontier::FrontierResult r;
  r.flags.assign(g.cellCount(), 0);
  addCluster(r, column(g, 20, 0, 4));     // A: 2 m away, 0.5 m: cost 6 - 0.5 = 5.5
  addCluster(r, column(g, 30, 10, 39));   // B: 3 m away, 3 m: cost 9 - 3 = 6
  addCluster(r, column(g, 15, 60, 62));   // C: 0.3 m < min_frontier_size_m: skipped (would cost 4.2)
  addCluster(r, column(g, 5, 70, 89));    // D: 0.5 m away < min_frontier_distance_m: skipped (would cost -0.5)
  addCluster(r, column(g, 40, 50, 50));   // E: unreachable
  FrontierPlanner::Params p;

  auto c = FrontierPlanner::chooseFrontier(map, r, dist, {}, p);
  EXPECT_EQ(c.cluster, 0);
  EXPECT_EQ(c.cell, g.index(20, 0));
  EXPECT_NEAR(c.distance_m, 2.0, 1e-6);
  EXPECT_NEAR(c.size_m, 0.5, 1e-9);
  EXPECT_NEAR(c.cost, 5.5, 1e-6);

  // Size weighs more: B wins (9 - 6 = 3 against 6 - 1 = 5).
  FrontierPlanner::Params big_gain = p;
  big_gain.gain_scale = 2.0;
  c = FrontierPlanner::chooseFrontier(map, r, dist, {}, big_gain);
  EXPECT_EQ(c.cluster, 1);
  EXPECT_EQ(c.cell, g.index(30, 10));
  EXPECT_NEAR(c.cost, 3.0, 1e-6);

  // Without the size filter C wins; without the distance filter D does.
  FrontierPlanner::Params small = p;
  small.min_frontier_size_m = 0.0;
  EXPECT_EQ(FrontierPlanner::chooseFrontier(map, r, dist, {}, small).cluster, 2);
  small.min_frontier_distance_m = 0.0;
  c = FrontierPlanner::chooseFrontier(map, r, dist, {}, small);
  EXPECT_EQ(c.cluster, 3);
  EXPECT_NEAR(c.cost, 1.5 - 2.0, 1e-6);

  // Blacklisting A's target removes A (all its cells lie within 0.5 m); a point by B's end removes B's cells
  // iy 10..14 (centres 0.05 .. 0.45 m away): B is left with 25 cells, 9 - 2.5 = 6.5, its nearest cell now iy 15.
  const std::vector<Vec2> blacklist{g.cellCenter(20, 0), Vec2(3.05, 1.0)};
  c = FrontierPlanner::chooseFrontier(map, r, dist, blacklist, p);
  EXPECT_EQ(c.cluster, 1);
  EXPECT_NEAR(c.size_m, 2.5, 1e-9);
  EXPECT_NEAR(c.cost, 6.5, 1e-6);
  // Everything blacklisted or filtered: no choice.
  const std::vector<Vec2> all{g.cellCenter(20, 0), g.cellCenter(30, 12), g.cellCenter(30, 20), g.cellCenter(30, 28),
                              g.cellCenter(30, 36)};
  EXPECT_EQ(FrontierPlanner::chooseFrontier(map, r, dist, all, p).cluster, -1);
  // A distance field of the wrong size: no choice.
  EXPECT_EQ(FrontierPlanner::chooseFrontier(map, r, std::vector<float>(3, 1.0f), {}, p).cluster, -1);
}

// GEM's rule: A* to the goal with unknown counted as free; no path when known obstacles wall the goal in.
TEST(GemCostmapPlanner, PlansThroughUnknownSpaceToTheGoal) {
  // 60 x 60 cells of 0.1 m: known free for x < 2 m, unknown beyond, a known wall at x in [2.0, 2.3) for y < 4.5 m.
  const auto open = hitmap::test::makeMap(60, 0.1, {0, 0}, [](int ix, int iy) {
    if (ix >= 20 && ix < 23 && iy < 45) return CellClass::NonTraversable;
    return ix < 20 ? CellClass::Traversable : CellClass::Unknown;
  });
  hitmap::planners::GridSearch search;
  const Vec2 robot(1.0, 1.0), goal(5.0, 1.0);
  auto plan = GemCostmapPlanner::planOn(search, open, nullptr, robot, goal, 0.5, 0.3);
  EXPECT_EQ(plan.mode, "goal");
  ASSERT_GE(plan.waypoints_O.size(), 3u);
  EXPECT_EQ(plan.waypoints_O.front(), robot);
  EXPECT_LT((plan.waypoints_O.back() - goal).norm(), 0.08);  // the goal cell's centre
  // Round the wall's end (y >= 4.5 m plus the 0.2 m radius), through unknown cells.
  double max_y = 0.0;
  bool through_unknown = false;
  for (const Vec2& w : plan.waypoints_O) {
    max_y = std::max(max_y, w.y());
    int ix = 0, iy = 0;
    if (open.grid.cellOf(w, ix, iy) && open.classes[open.grid.index(ix, iy)] == CellClass::Unknown) through_unknown = true;
  }
  EXPECT_GT(max_y, 4.65);
  EXPECT_TRUE(through_unknown);
  // The strict mask would find nothing: the goal is unknown.
  EXPECT_TRUE(search.shortestPath(open, hitmap::map::FreeMask::Strict, robot, goal).empty());

  // The wall closed to the window's top: no path, an empty plan.
  const auto closed = hitmap::test::makeMap(60, 0.1, {0, 0}, [](int ix, int) {
    if (ix >= 20 && ix < 23) return CellClass::NonTraversable;
    return ix < 20 ? CellClass::Traversable : CellClass::Unknown;
  });
  plan = GemCostmapPlanner::planOn(search, closed, nullptr, robot, goal, 0.5, 0.3);
  EXPECT_EQ(plan.mode, "none");
  EXPECT_TRUE(plan.waypoints_O.empty());
}

// global_planner's default_tolerance: a goal inside an inflated margin is planned to the nearest free cell within
// goal_radius_m, and the goal itself is appended (the controller goes as far as the local map allows).
TEST(GemCostmapPlanner, PlansToTheNearestFreeCellOfAGoalInsideAMargin) {
  // 40 x 40 cells of 0.1 m, all known traversable but for an obstacle cell at (20, 20): inflated by the 0.2 m
  // radius, the cells whose centres lie within 0.2 m of it are not free.
  const auto map = hitmap::test::makeMap(40, 0.1, {0, 0}, [](int ix, int iy) {
    return ix == 20 && iy == 20 ? CellClass::NonTraversable : CellClass::Traversable;
  });
  hitmap::planners::GridSearch search;
  const Vec2 robot(0.55, 2.05), goal(2.05, 2.25);  // goal: the centre of cell (20, 22), 0.2 m above the obstacle's
  ASSERT_FALSE(map.isFree(goal, hitmap::map::FreeMask::Optimistic));
  auto plan = GemCostmapPlanner::planOn(search, map, nullptr, robot, goal, 0.5, 0.3);
  EXPECT_EQ(plan.mode, "goal");
  ASSERT_GE(plan.waypoints_O.size(), 3u);
  EXPECT_EQ(plan.waypoints_O.back(), goal);
  const Vec2 last_free = plan.waypoints_O[plan.waypoints_O.size() - 2];
  EXPECT_TRUE(map.isFree(last_free, hitmap::map::FreeMask::Optimistic));
  EXPECT_NEAR((last_free - goal).norm(), 0.1, 1e-9);  // the free cell (20, 23) or a side neighbour, 0.1 m away
  // No tolerance: no plan.
  plan = GemCostmapPlanner::planOn(search, map, nullptr, robot, goal, 0.5, 0.0);
  EXPECT_EQ(plan.mode, "none");
}

// Where the controller stopped a plan at the robot (Reached at a cut), the local map's cells near the cut that it
// does not show cautious-free become obstacles in the planner's grid, until the local map shows them cautious-free
// or hold_frames pass; cells by the robot are never painted.
TEST(BaselinePlanners, BlockedSpotsBlockWhereTheControllerStoppedThePlan) {
  using hitmap::planners::BlockedSpots;
  using hitmap::planners::ControlFeedback;
  BlockedSpots::Params bp;
  bp.radius_m = 0.4;
  bp.hold_frames = 5;
  BlockedSpots spots(bp);
  // 40 x 40 cells of 0.1 m. The planner's grid: all known free. The local map: known for x < 1.5 m only (every
  // Unknown cell hidden, so not cautious-free within 0.3 m of x = 1.5 either).
  const auto known = hitmap::test::makeMap(40, 0.1, {0, 0}, [](int, int) { return CellClass::Traversable; });
  const auto local = hitmap::test::makeMap(40, 0.1, {0, 0}, [](int ix, int) {
    return ix < 15 ? CellClass::Traversable : CellClass::Unknown;
  });
  const Vec2 robot(1.05, 2.0);
  spots.remember({robot, Vec2(1.5, 2.0), Vec2(3.5, 2.0)});

  ControlFeedback following;
  following.status = ControlFeedback::Status::Following;
  spots.update(1, following, &local);
  EXPECT_FALSE(spots.active());
  EXPECT_EQ(&spots.applyTo(known, robot), &known);  // nothing to paint: the grid itself

  ControlFeedback stopped;
  stopped.status = ControlFeedback::Status::Reached;
  stopped.cut = true;
  stopped.cut_at_O = Vec2(1.1, 2.0);
  spots.update(2, stopped, &local);
  ASSERT_EQ(spots.spots().size(), 1u);
  const Vec2 center(1.3, 2.0);  // radius_m / 2 on along the plan
  EXPECT_NEAR((spots.spots()[0].center_O - center).norm(), 0.0, 1e-9);

  hitmap::map::OccupancyGrid painted = known;
  spots.paint(painted, robot);
  const auto& g = painted.grid;
  int robot_ix = -1, robot_iy = -1;
  ASSERT_TRUE(g.cellOf(robot, robot_ix, robot_iy));
  int blocked = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      const std::size_t i = g.index(ix, iy);
      const Vec2 c = g.cellCenter(ix, iy);
      const bool own_cell = ix == robot_ix && iy == robot_iy;
      const bool taken =
          (c - center).norm() <= 0.4 && !local.free_cautious[i] && !own_cell && (c - robot).norm() > bp.robot_keep_m;
      SCOPED_TRACE(::testing::Message() << "cell " << ix << "," << iy);
      EXPECT_EQ(painted.free_optimistic[i] == 0, taken);
      EXPECT_EQ(painted.free[i] == 0, taken);
      EXPECT_EQ(painted.classes[i], taken ? CellClass::NonTraversable : CellClass::Traversable);
      blocked += taken;
    }
  EXPECT_GT(blocked, 20);
  // applyTo: a painted copy, the grid itself untouched.
  const hitmap::map::OccupancyGrid& applied = spots.applyTo(known, robot);
  EXPECT_NE(&applied, &known);
  EXPECT_EQ(applied.free, painted.free);
  EXPECT_EQ(applied.classes, painted.classes);
  EXPECT_TRUE(known.isFree(center, hitmap::map::FreeMask::Strict));
  EXPECT_TRUE(painted.isFree(Vec2(1.0, 2.0), hitmap::map::FreeMask::Strict));  // cautious-free cells stay

  // Still not seen: kept until hold_frames pass (frame 2 + 5).
  spots.update(6, following, &local);
  EXPECT_TRUE(spots.active());
  spots.update(7, following, &local);
  EXPECT_FALSE(spots.active());

  // Seen free: released at once.
  spots.update(8, stopped, &local);
  ASSERT_TRUE(spots.active());
  spots.update(9, following, &known);
  EXPECT_FALSE(spots.active());

  // A plan that ends at the cut has nothing to go round.
  spots.remember({robot, Vec2(1.1, 2.0)});
  spots.update(10, stopped, &local);
  EXPECT_FALSE(spots.active());

  EXPECT_THROW(BlockedSpots({0.0, 5, 0.15}), hitmap::Error);
  EXPECT_THROW(BlockedSpots({0.3, 0, 0.15}), hitmap::Error);
}

// A robot at the edge of its cell, the next cell inside the hidden cells' margin: the controller cut the plan at
// the robot, clipping that cell's corner. Only the robot's own cell is kept out of the spot (until stop 25 every cell
// within 0.15 m, that one too: `frontier` then planned the same path again and stood in a rooms door for good).
TEST(BaselinePlanners, BlockedSpotsKeepOnlyTheRobotsOwnCell) {
  using hitmap::planners::BlockedSpots;
  using hitmap::planners::ControlFeedback;
  // 40 x 40 cells of 0.1 m; the local map hidden for x >= 1.5 m, so cells with centres from x = 1.25 m on are not
  // cautious-free (within 0.27 + 0.1 m of the hidden cells' centres at 1.55 m); the planner's grid all free.
  const auto known = hitmap::test::makeMap(40, 0.1, {0, 0}, [](int, int) { return CellClass::Traversable; });
  const auto local = hitmap::test::makeMap(
      40, 0.1, {0, 0}, [](int ix, int) { return ix < 15 ? CellClass::Traversable : CellClass::Unknown; });
  const Vec2 robot(1.199, 2.05);  // in cell (11, 20), 0.051 m from the centre of cell (12, 20)
  ASSERT_TRUE(local.isFree(robot, hitmap::map::FreeMask::Cautious));
  ASSERT_FALSE(local.isFree(Vec2(1.25, 2.05), hitmap::map::FreeMask::Cautious));
  ControlFeedback stopped;
  stopped.status = ControlFeedback::Status::Reached;
  stopped.cut = true;
  stopped.cut_at_O = robot;
  const auto paintedWith = [&](const BlockedSpots::Params& bp) {
    BlockedSpots spots(bp);
    spots.remember({robot, Vec2(3.5, 2.05)});
    spots.update(1, stopped, &local);
    hitmap::map::OccupancyGrid painted = known;
    spots.paint(painted, robot);
    return painted;
  };
  const auto g = known.grid;
  const auto defaults = paintedWith(BlockedSpots::Params{});
  EXPECT_EQ(BlockedSpots::Params{}.robot_keep_m, 0.0);
  EXPECT_EQ(defaults.classes[g.index(12, 20)], CellClass::NonTraversable);
  EXPECT_EQ(defaults.classes[g.index(11, 20)], CellClass::Traversable);  // the robot's own cell
  EXPECT_TRUE(defaults.isFree(robot, hitmap::map::FreeMask::Strict));
  // The old behaviour, as a parameter: robot_keep_m 0.15 keeps the next cell too.
  BlockedSpots::Params keep;
  keep.robot_keep_m = 0.15;
  const auto old = paintedWith(keep);
  EXPECT_EQ(old.classes[g.index(12, 20)], CellClass::Traversable);
  EXPECT_EQ(old.classes[g.index(13, 20)], CellClass::NonTraversable);
}

// The baselines' path clearance: free cells within one 8-neighbour step of an inflated obstacle (or of the window's
// edge) are removed from every mask; unknown space does not grow.
TEST(BaselinePlanners, KeepClearOfObstaclesGrowsOnlyTheInflatedObstacles) {
  // 20 x 20 cells: an obstacle cell at (5, 10), unknown for ix >= 12, known free elsewhere.
  const auto in = hitmap::test::makeMap(20, 0.1, {0, 0}, [](int ix, int iy) {
    if (ix == 5 && iy == 10) return CellClass::NonTraversable;
    return ix >= 12 ? CellClass::Unknown : CellClass::Traversable;
  });
  hitmap::map::OccupancyGrid out;
  hitmap::planners::keepClearOfObstacles(in, 1, out);
  const auto& g = in.grid;
  std::size_t removed = 0;
  for (int iy = 0; iy < g.size; ++iy)
    for (int ix = 0; ix < g.size; ++ix) {
      bool near = ix == 0 || iy == 0 || ix == g.size - 1 || iy == g.size - 1;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (g.isInside(ix + dx, iy + dy) && !in.free_optimistic[g.index(ix + dx, iy + dy)]) near = true;
      const std::size_t i = g.index(ix, iy);
      SCOPED_TRACE("cell " + std::to_string(ix) + ", " + std::to_string(iy));
      EXPECT_EQ(out.free_optimistic[i], near ? 0 : in.free_optimistic[i]);
      EXPECT_EQ(out.free[i], near ? 0 : in.free[i]);
      EXPECT_EQ(out.free_cautious[i], near ? 0 : in.free_cautious[i]);
      if (in.free_optimistic[i] && !out.free_optimistic[i]) ++removed;
    }
  // The inflated disc (d^2 <= 4 cells: 13 cells) dilated by a 3 x 3 square: the 5 x 5 square plus 3 cells on each
  // side, 37 cells (24 more), plus the window's border (76 cells); unknown cells next to known ones stay.
  EXPECT_EQ(removed, 24u + 76u);
  EXPECT_EQ(out.free_optimistic[g.index(12, 5)], 1);
  EXPECT_EQ(out.free[g.index(11, 5)], in.free[g.index(11, 5)]);
  hitmap::map::OccupancyGrid same;
  hitmap::planners::keepClearOfObstacles(in, 0, same);
  EXPECT_EQ(same.free_optimistic, in.free_optimistic);
  EXPECT_NE(errorOf([] {
              hitmap::map::OccupancyGrid a, b;
              hitmap::planners::keepClearOfObstacles(a, -1, b);
            }).find("keepClearOfObstacles: cells must be >= 0"),
            std::string::npos);
}

TEST(BaselinePlanners, RefuseBadParamsNamingTheField) {
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.potential_scale = -1.0;
              FrontierPlanner x(p);
            }).find("FrontierPlanner: potential_scale must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.gain_scale = std::nan("");
              FrontierPlanner x(p);
            }).find("FrontierPlanner: gain_scale"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.progress_timeout_s = 0.0;
              FrontierPlanner x(p);
            }).find("FrontierPlanner: progress_timeout_s must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.stand_radius_m = -0.5;
              FrontierPlanner x(p);
            }).find("FrontierPlanner: stand_radius_m must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.start_radius_m = 0.0;
              FrontierPlanner x(p);
            }).find("FrontierPlanner: start_radius_m must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              GemCostmapPlanner::Params p;
              p.start_radius_m = -0.5;
              GemCostmapPlanner x(p);
            }).find("GemCostmapPlanner: start_radius_m must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              GemCostmapPlanner::Params p;
              p.grow_cells = 0;
              GemCostmapPlanner x(p);
            }).find("GemCostmapPlanner: grow_cells must be in 1..4096"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              GemCostmapPlanner::Params p;
              p.goal_radius_m = -0.1;
              GemCostmapPlanner x(p);
            }).find("GemCostmapPlanner: goal_radius_m must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              FrontierPlanner::Params p;
              p.blocked.hold_frames = 0;
              FrontierPlanner x(p);
            }).find("BlockedSpots: hold_frames must be >= 1"),
            std::string::npos);

  // Through the registry: the bound keys reach the fields, and make() refuses the bad value.
  for (const char* name : {"frontier", "gem_costmap"}) {
    SCOPED_TRACE(name);
    auto factory = hitmap::planners::plannerFactory(name);
    hitmap::io::ParamTable table;
    factory->bind(table, name);
    EXPECT_TRUE(table.has(std::string(name) + ".start_radius_m"));
    table.set(std::string(name) + ".start_radius_m=0.7");
    EXPECT_EQ(factory->make()->name(), name);
    table.set(std::string(name) + ".start_radius_m=-1");
    try {
      factory->make();
      ADD_FAILURE() << "start_radius_m = -1 accepted";
    } catch (const hitmap::Error& e) {
      EXPECT_NE(std::string(e.what()).find("start_radius_m must be finite and > 0"), std::string::npos) << e.what();
    }
  }
  hitmap::io::ParamTable table;
  FrontierPlanner::Params p;
  hitmap::planners::bindParams(table, "frontier", p);
  table.set("frontier.progress_timeout_s=inf");
  EXPECT_TRUE(std::isinf(p.progress_timeout_s));
  EXPECT_NO_THROW(FrontierPlanner{p});
}

TEST(BaselinePlanners, AreRegistered) {
  const auto names = hitmap::planners::plannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "gem_costmap"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "frontier"), names.end());
}

// Episodes (runQuery's configuration, the planner wrapped in a Recorder): each baseline reaches the goal without
// collision. In the bug trap, gem_costmap's memory only grows with the explored area; its per-frame costmap times
// are printed (wall clock: not asserted).
// One ctest entry per planner and world, so that ctest spreads them over the cores.
class BaselineEpisode : public testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(BaselineEpisode, ReachesTheGoalWithoutCollision) {
  const std::string planner = std::get<0>(GetParam());
  const std::string uri = std::string("scene:") + std::get<1>(GetParam());
  const std::uint64_t seed = 1;
  SCOPED_TRACE(uri + ", " + planner + ", seed " + std::to_string(seed));
  const auto world = hitmap::world::loadWorld(uri);
  Recorder* rec = nullptr;
  std::unique_ptr<hitmap::navigation::NavigationAgent> agent;
  // frontier explores the open forest nearly whole before the goal is known (about 1600 frames at seed 1).
  const auto r = runRecorded(world, planner, seed, 2500, &rec, &agent);
  std::cout << uri << " " << planner << " seed " << seed << ": " << hitmap::sim::terminationName(r.termination)
            << " in " << r.frames << " frames, " << r.path_length_m << " m, " << r.reversals << " reversals, final distance "
            << r.final_distance_m << " m, last mode " << agent->lastPlan().mode << "\n";
  EXPECT_NE(r.termination, hitmap::sim::Termination::Collision);
  EXPECT_EQ(r.termination, hitmap::sim::Termination::Goal);
  EXPECT_LE(r.final_distance_m, 0.3);
  ASSERT_EQ(rec->times.size(), static_cast<std::size_t>(r.frames));
  for (const auto& t : rec->times) EXPECT_EQ(t.correction_ms, 0.0);  // no loop closures without place recognition
  if (planner == "gem_costmap" && uri == "scene:bugtrap") {
    std::vector<double> map_ms, plan_ms;
    for (const auto& t : rec->times) {
      map_ms.push_back(t.map_ms);
      plan_ms.push_back(t.plan_ms);
    }
    std::sort(map_ms.begin(), map_ms.end());
    std::sort(plan_ms.begin(), plan_ms.end());
    std::cout << "  costmap: median map_ms " << map_ms[map_ms.size() / 2] << ", max " << map_ms.back()
              << "; median plan_ms " << plan_ms[plan_ms.size() / 2] << "; memory " << rec->memory.front()
              << " B at frame 0, " << rec->memory.back() << " B at the end\n";
    EXPECT_TRUE(std::is_sorted(rec->memory.begin(), rec->memory.end()));
    EXPECT_GT(rec->memory.back(), 2 * rec->memory.front());
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, BaselineEpisode,
                         testing::Combine(testing::Values("gem_costmap", "frontier"),
                                          testing::Values("bugtrap", "rooms", "forest", "lowwall")),
                         [](const testing::TestParamInfo<BaselineEpisode::ParamType>& p) {
                           return std::string(std::get<0>(p.param)) + "_" + std::get<1>(p.param);
                         });
