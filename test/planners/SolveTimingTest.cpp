// SolveTiming (a planner's own solve() timed without Benchmark's threads) on a hand-made map: a 4 x 4 m room at
// 0.1 m split by a wall (x 1.9-2.1 m, y 0-3 m) with a gap above it, the query (1, 0.5) -> (3, 0.5) on either side.
// HiTMapBacktrace on a graph around the wall has a known path (0.5 + 2.5 + 2 + 2.5 + 0.5 = 8 m, 6 motion checks);
// RRT, RRTConnect and PRM must solve it exactly with paths that pass the checker and are no shorter than the
// shortest way over the wall's top (2 * sqrt(1^2 + 2.5^2) m). SolveTiming's counts and lengths must be the
// planner's own: the same as solve() called directly on the same query. No wall-clock thresholds.
#include "hitmap/planners/ompl_query/SolveTiming.h"

#include <gtest/gtest.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <memory>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"
#include "hitmap/planners/ompl_query/OmplReplanner.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "support/OccupancyMaps.h"
#include "support/WallRoom.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using hitmap::Vec2;
using hitmap::planners::HiTMapBacktrace;
using hitmap::planners::RoadmapGraph;
using hitmap::planners::SolveTiming;

namespace {

constexpr std::uint_fast32_t kSeed = 7;
const Vec2 kStart(1.0, 0.5), kGoal(3.0, 0.5);
constexpr double kGoalThreshold_m = 0.05;

// OMPL's process-wide seed, once, before the first planner or sampler exists.
void seedOnce() {
  static const bool done = [] {
    ompl::RNG::setSeed(kSeed);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return true;
  }();
  (void)done;
}

using hitmap::test::wallRoom;

// n0 (1, 1) - n1 (1, 3.5) - n2 (3, 3.5) - n3 (3, 1) around the wall, and n0 - n3 through it (refused).
RoadmapGraph aroundTheWall() {
  RoadmapGraph g;
  g.nodes = {Vec2(1.0, 1.0), Vec2(1.0, 3.5), Vec2(3.0, 3.5), Vec2(3.0, 1.0)};
  auto edge = [&g](std::uint32_t a, std::uint32_t b) { g.edges.push_back({a, b, (g.nodes[a] - g.nodes[b]).norm()}); };
  edge(0, 1);
  edge(1, 2);
  edge(2, 3);
  edge(0, 3);
  return g;
}

// Checks a run's path: exact, from the start to within the goal threshold, valid on the map, its length the
// run's length.
void expectValidExactPath(const SolveTiming::Run& r) {
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(r.exact);
  ASSERT_TRUE(r.path);
  auto& path = *r.path->as<og::PathGeometric>();
  ASSERT_GE(path.getStateCount(), 2u);
  EXPECT_TRUE(path.check());
  EXPECT_NEAR((hitmap::state_spaces::positionOf(path.getState(0)) - kStart).norm(), 0.0, 1e-12);
  EXPECT_LE((hitmap::state_spaces::positionOf(path.getStates().back()) - kGoal).norm(), kGoalThreshold_m + 1e-12);
  EXPECT_DOUBLE_EQ(r.length_m, path.length());
  EXPECT_TRUE(std::isfinite(r.solve_ms));
  EXPECT_GE(r.solve_ms, 0.0);
}

}  // namespace

TEST(SolveTiming, HiTMapBacktraceRunsMatchItsOwnSolve) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  seedOnce();
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  const SolveTiming timing(si, {});
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("run " + std::to_string(k));
    const SolveTiming::Run r = timing.run(planner, kStart, kGoal, kGoalThreshold_m);
    expectValidExactPath(r);
    EXPECT_NEAR(r.length_m, 8.0, 1e-9);
    EXPECT_EQ(r.path->as<og::PathGeometric>()->getStateCount(), 6u);  // start, n0 n1 n2 n3, goal
    // start - n0, n3 - goal, the refused shortcut n0 - n3, then n0 - n1, n1 - n2, n2 - n3: each run from scratch.
    EXPECT_EQ(r.motion_checks, 6u);
    EXPECT_EQ(r.motion_checks, planner.motionsChecked());
  }
  // The same query through solve() directly, on a planner of its own.
  HiTMapBacktrace direct(si, g);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), goal(si->getStateSpace());
  hitmap::state_spaces::setPosition(s.get(), kStart);
  hitmap::state_spaces::setPosition(goal.get(), kGoal);
  pdef->setStartAndGoalStates(s, goal, kGoalThreshold_m);
  direct.setProblemDefinition(pdef);
  direct.setup();
  ASSERT_EQ(direct.solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_NEAR(pdef->getSolutionPath()->length(), 8.0, 1e-9);
}

TEST(SolveTiming, OmplPlannersSolveExactlyAtLeastTheShortestLength) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  seedOnce();
  const auto si = wallRoom();
  const double shortest_m = 2.0 * std::sqrt(1.0 + 2.5 * 2.5);  // over the wall's top corner (2, 3)
  SolveTiming::Params p;
  p.time_limit_s = 10.0;  // a bound that never decides the outcome on this map
  const SolveTiming timing(si, p);
  for (const std::string name : {"RRT", "RRTConnect", "PRM"}) {
    SCOPED_TRACE(name);
    const ob::PlannerPtr planner = hitmap::planners::makeOmplPlanner(name, si);
    int solved = 0;
    for (int k = 0; k < 5; ++k) {
      SCOPED_TRACE("run " + std::to_string(k));
      const SolveTiming::Run r = timing.run(*planner, kStart, kGoal, kGoalThreshold_m);
      expectValidExactPath(r);
      solved += r.exact ? 1 : 0;
      EXPECT_GE(r.length_m, shortest_m - 1e-9);
      EXPECT_GT(r.motion_checks, 0u);
    }
    EXPECT_EQ(solved, 5);
  }
}

TEST(SolveTiming, FullTimeRunsGiveAnExactPathToo) {
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  seedOnce();
  const auto si = wallRoom();
  SolveTiming::Params p;
  p.first_solution = false;
  p.time_limit_s = 0.3;  // RRTstar finds its first solution here in milliseconds
  const ob::PlannerPtr planner = hitmap::planners::makeOmplPlanner("RRTstar", si);
  const SolveTiming::Run r = SolveTiming(si, p).run(*planner, kStart, kGoal, kGoalThreshold_m);
  expectValidExactPath(r);
  EXPECT_GE(r.length_m, 2.0 * std::sqrt(1.0 + 2.5 * 2.5) - 1e-9);
}

TEST(SolveTiming, FirstSolutionObjectiveIsSatisfiedByAnySolution) {
  seedOnce();
  const auto si = wallRoom();
  SolveTiming::Params first;
  const auto any = SolveTiming(si, first).objective();
  EXPECT_TRUE(any->isSatisfied(ob::Cost(1e12)));
  EXPECT_TRUE(any->isSatisfied(ob::Cost(0.0)));
  SolveTiming::Params full;
  full.first_solution = false;
  const auto never = SolveTiming(si, full).objective();
  EXPECT_FALSE(never->isSatisfied(ob::Cost(0.0)));  // OMPL's default threshold 0: no path length is below it
  EXPECT_FALSE(never->isSatisfied(ob::Cost(5.0)));
}

TEST(SolveTiming, RefusesBadInput) {
  seedOnce();
  const auto si = wallRoom();
  SolveTiming::Params bad;
  bad.time_limit_s = 0.0;
  try {
    SolveTiming t(si, bad);
    FAIL() << "no throw";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("time_limit_s must be finite and > 0"), std::string::npos) << e.what();
  }
  const auto other = wallRoom();
  HiTMapBacktrace planner(other, aroundTheWall());
  try {
    SolveTiming(si, {}).run(planner, kStart, kGoal, kGoalThreshold_m);
    FAIL() << "no throw";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("on another SpaceInformation"), std::string::npos) << e.what();
  }
}
