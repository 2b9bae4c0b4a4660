// HiTMapBacktrace (an ompl::base::Planner over HiTMap's roadmap) on a hand-made map and graph: a 4 x 4 m room
// at 0.1 m split by a wall (x 1.9-2.1 m, y 0-3 m) with a gap above it; the graph goes around the wall, plus one
// shortcut edge straight through it that the lazy edge check must refuse. The expected paths and lengths are
// worked out by hand. Also the OMPL planner factory and the registry's ompl:<Name> entries.
#include "hitmap/planners/ompl_query/HiTMapBacktrace.h"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>

#include <memory>
#include <string>

#include "hitmap/common/Error.h"
#include "hitmap/planners/Registry.h"
#include "hitmap/planners/ompl_query/OmplReplanner.h"
#include "hitmap/state_spaces/LocalMapSpace.h"
#include "support/OccupancyMaps.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using hitmap::Vec2;
using hitmap::planners::HiTMapBacktrace;
using hitmap::planners::RoadmapGraph;

namespace {

ob::SpaceInformationPtr wallRoom() {
  auto map = std::make_shared<const hitmap::map::OccupancyGrid>(hitmap::test::makeMap(
      40, 0.1, hitmap::Vec2i(0, 0), [](int gx, int gy) {
        const bool wall = gx >= 19 && gx <= 20 && gy <= 29;
        return wall ? hitmap::map::CellClass::NonTraversable : hitmap::map::CellClass::Traversable;
      }));
  return hitmap::state_spaces::makeLocalMapSpaceInformation(map, {});
}

// n0 (1, 1) - n1 (1, 3.5) - n2 (3, 3.5) - n3 (3, 1) around the wall; n1 - n4 (2, 3.8) - n2 a longer way over the
// gap; n0 - n3 straight through the wall (shorter, invalid); n5 (3.5, 2.5) alone.
RoadmapGraph aroundTheWall() {
  RoadmapGraph g;
  g.nodes = {Vec2(1.0, 1.0), Vec2(1.0, 3.5), Vec2(3.0, 3.5), Vec2(3.0, 1.0), Vec2(2.0, 3.8), Vec2(3.5, 2.5)};
  auto edge = [&g](std::uint32_t a, std::uint32_t b) { g.edges.push_back({a, b, (g.nodes[a] - g.nodes[b]).norm()}); };
  edge(0, 1);
  edge(1, 2);
  edge(2, 3);
  edge(1, 4);
  edge(4, 2);
  edge(0, 3);
  return g;
}

std::shared_ptr<ob::ProblemDefinition> query(const ob::SpaceInformationPtr& si, const Vec2& a, const Vec2& b) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  hitmap::state_spaces::setPosition(s.get(), a);
  hitmap::state_spaces::setPosition(g.get(), b);
  pdef->setStartAndGoalStates(s, g, 0.05);
  return pdef;
}

struct Outcome {
  ob::PlannerStatus status;
  std::shared_ptr<ob::ProblemDefinition> pdef;
};

Outcome solve(HiTMapBacktrace& planner, const ob::SpaceInformationPtr& si, const Vec2& a, const Vec2& b,
          double time_s = 1.0) {
  Outcome r{ob::PlannerStatus::UNKNOWN, query(si, a, b)};
  planner.clear();
  planner.setProblemDefinition(r.pdef);
  if (!planner.isSetup()) planner.setup();
  r.status = planner.solve(time_s);
  return r;
}

og::PathGeometric& pathOf(const Outcome& r) { return *r.pdef->getSolutionPath()->as<og::PathGeometric>(); }

void expectPath(const og::PathGeometric& path, const std::vector<Vec2>& expected) {
  ASSERT_EQ(path.getStateCount(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const Vec2 p = hitmap::state_spaces::positionOf(path.getState(k));
    EXPECT_NEAR(p.x(), expected[k].x(), 1e-12) << k;
    EXPECT_NEAR(p.y(), expected[k].y(), 1e-12) << k;
  }
}

}  // namespace

TEST(HiTMapBacktrace, FindsTheGraphsShortestValidPath) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_FALSE(r.pdef->hasApproximateSolution());
  // The shortcut n0-n3 (2 m) crosses the wall: refused, then n0 n1 n2 n3 (2.5 + 2 + 2.5), not over n4.
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1], g.nodes[2], g.nodes[3], Vec2(3.0, 0.5)});
  EXPECT_NEAR(pathOf(r).length(), 0.5 + 2.5 + 2.0 + 2.5 + 0.5, 1e-9);
  EXPECT_TRUE(pathOf(r).check());
  EXPECT_EQ(planner.edgesRefused(), 1u);
}

TEST(HiTMapBacktrace, WithoutEdgeValidationTheShortcutMakesAPathOmplRefuses) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  planner.params().setParam("validate_edges", "0");
  EXPECT_FALSE(planner.getValidateEdges());
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[3], Vec2(3.0, 0.5)});
  EXPECT_FALSE(pathOf(r).check());
}

TEST(HiTMapBacktrace, DirectMotionWhenStartAndGoalAreNear) {
  const auto si = wallRoom();
  HiTMapBacktrace planner(si, aroundTheWall());
  const Outcome r = solve(planner, si, Vec2(1.0, 0.6), Vec2(1.2, 1.4));
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  expectPath(pathOf(r), {Vec2(1.0, 0.6), Vec2(1.2, 1.4)});  // 0.82 m straight; via n0 0.4 + 0.45 m
  EXPECT_TRUE(pathOf(r).check());
}

TEST(HiTMapBacktrace, ApproximatesWhenTheGoalJoinsNoReachableNode) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  // The goal joins only n5, which no edge reaches: the path ends at the reachable node nearest to the goal, n3
  // (1.3 m from it; n2 is 1.39 m), around the wall.
  const Vec2 goal(3.5, 2.2);
  const Outcome r = solve(planner, si, Vec2(1.0, 0.5), goal);
  ASSERT_EQ(r.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_TRUE(r.pdef->hasApproximateSolution());
  expectPath(pathOf(r), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1], g.nodes[2], g.nodes[3]});
  EXPECT_NEAR(r.pdef->getSolutionDifference(), (g.nodes[3] - goal).norm(), 1e-9);
  EXPECT_TRUE(pathOf(r).check());

  // A goal no node is near enough to: the same approximation.
  const Outcome far = solve(planner, si, Vec2(1.0, 0.5), Vec2(0.5, 2.3));  // n0 1.39 m, n1 1.30 m away
  ASSERT_EQ(far.status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  expectPath(pathOf(far), {Vec2(1.0, 0.5), g.nodes[0], g.nodes[1]});
}

TEST(HiTMapBacktrace, RefusesWhatItCannotStartFrom) {
  const auto si = wallRoom();
  HiTMapBacktrace planner(si, aroundTheWall());
  // A start no node is within the connection radius of: nothing to go on.
  const Outcome lost = solve(planner, si, Vec2(0.3, 2.2), Vec2(3.0, 0.5));
  EXPECT_EQ(lost.status, ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(lost.pdef->hasSolution());
  // A start or a goal in the wall: invalid (OMPL waits for a valid goal sample until the time is up).
  EXPECT_EQ(solve(planner, si, Vec2(2.0, 1.0), Vec2(3.0, 0.5)).status, ob::PlannerStatus::INVALID_START);
  EXPECT_EQ(solve(planner, si, Vec2(1.0, 0.5), Vec2(2.0, 1.0), 0.05).status, ob::PlannerStatus::INVALID_GOAL);
  // A smaller radius leaves the goal (0.5 m from n3) unconnected: approximate.
  planner.setConnectionRadius(0.4);
  EXPECT_EQ(solve(planner, si, Vec2(1.0, 0.7), Vec2(3.0, 0.5)).status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
}

TEST(HiTMapBacktrace, ExportsTheGraphAsPlannerData) {
  const auto si = wallRoom();
  const RoadmapGraph g = aroundTheWall();
  HiTMapBacktrace planner(si, g);
  solve(planner, si, Vec2(1.0, 0.5), Vec2(3.0, 0.5));
  ob::PlannerData pd(si);
  planner.getPlannerData(pd);
  ASSERT_EQ(pd.numVertices(), g.nodes.size());
  EXPECT_EQ(pd.numEdges(), 2 * g.edges.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    EXPECT_EQ(hitmap::state_spaces::positionOf(pd.getVertex(static_cast<unsigned>(i)).getState()), g.nodes[i]);
  ob::Cost w;
  ASSERT_TRUE(pd.getEdgeWeight(0, 1, &w));
  EXPECT_DOUBLE_EQ(w.value(), 2.5);
  EXPECT_EQ(pd.properties.at("graph nodes INTEGER"), "6");
  EXPECT_EQ(pd.properties.at("edges refused INTEGER"), "1");
}

TEST(HiTMapBacktrace, RefusesABadGraph) {
  const auto si = wallRoom();
  RoadmapGraph g = aroundTheWall();
  g.edges.push_back({0, 9, 1.0});
  try {
    HiTMapBacktrace planner(si, g);
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("HiTMapBacktrace: graph edge 0-9"), std::string::npos) << e.what();
  }
}

TEST(OmplPlanners, FactoryKnowsTheGeometricPlannersAndRefusesOthers) {
  const auto si = wallRoom();
  for (const char* n : {"RRT", "RRTConnect", "RRTstar", "PRM", "PRMstar", "LazyPRM", "BITstar", "KPIECE1", "EST", "SBL"})
    EXPECT_NE(hitmap::planners::makeOmplPlanner(n, si), nullptr) << n;
  try {
    hitmap::planners::makeOmplPlanner("RTT", si);
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown OMPL planner 'RTT'"), std::string::npos) << m;
    EXPECT_NE(m.find("RRTConnect"), std::string::npos) << m;
  }
  const auto names = hitmap::planners::plannerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ompl:RRT"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "ompl:RRTConnect"), names.end());
  EXPECT_EQ(hitmap::planners::makePlanner("ompl:PRMstar")->name(), "ompl:PRMstar");  // any name, not just listed
  try {
    hitmap::planners::makePlanner("ompl:Nope");
    FAIL() << "no error";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown OMPL planner 'Nope'"), std::string::npos) << e.what();
  }
}
